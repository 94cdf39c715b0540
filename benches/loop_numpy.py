"""numpy's dense eigenvalues of the feedback loop's matrix (plant P, N = 20,
LQR) for BENCHMARKS.md, beside benches/loop.mjs: the loop assembled in the
modal coordinates (as tests/fixtures/loop_reference.py does) from the CLI's
numbers, then the median of np.linalg.eigvals over repeated runs, and of
scipy's expm plus 2001 products for the simulation's comparison.
Usage: .venv/bin/python benches/loop_numpy.py (needs numpy, scipy)"""

import json
import statistics
import subprocess
import time
from pathlib import Path

import numpy as np
from scipy.linalg import expm

ROOT = Path(__file__).resolve().parents[1]
PATCH = [{"kind": "piezo_patch", "from": 0.2, "to": 0.9}]


def analyze(s):
    out = subprocess.run(["cargo", "run", "--quiet", "--release", "--", "analyze", "-"], input=json.dumps(s), capture_output=True, text=True, cwd=ROOT, check=True)
    return json.loads(out.stdout)


def loop_matrix(n, p):
    base = {"actuators": PATCH, "input": {"torques": [{"kind": "zero"}]}, "observer": {"gamma": 3e5}}
    a = analyze({**base, "modes": n, "control": {"kind": "lqr", "state_weight": 1e4, "input_weight": 1e-4}, "simulation": {"horizon": 0.1, "samples": 2, "plant_modes": p}})
    # the plant's modes (gamma does not change them; a small one keeps the observer solvable at 400 modes)
    plant = analyze({**base, "observer": {"gamma": 1}, "modes": p, "simulation": False, "output": {"galerkin": False}})["modes"]
    K, F = np.array(a["control"]["K"]), np.array(a["observer"]["F"])
    lam = np.array([m["lambda"] for m in plant])
    B = np.array([m["b"] for m in plant])
    C = np.array([m["c"] for m in plant])
    d = 2 * p + 2 * n
    m = np.zeros((d, d))
    for j in range(p):
        m[2 * j, 2 * j + 1] = 1
        m[2 * j + 1, 2 * j] = -lam[j]
        m[2 * j + 1, 2 * p:] -= B[j] @ K
    for j in range(n):
        m[2 * p + 2 * j, 2 * p + 2 * j + 1] += 1
        m[2 * p + 2 * j + 1, 2 * p + 2 * j] -= lam[j]
        m[2 * p + 2 * j + 1, 2 * p:] -= B[j] @ K
    for j in range(p):
        m[2 * p:, 2 * j] += F @ C[j]
    for j in range(n):
        m[2 * p:, 2 * p + 2 * j] -= F @ C[j]
    return m


def median(f, repeat):
    times = []
    for _ in range(repeat):
        t = time.perf_counter()
        f()
        times.append(time.perf_counter() - t)
    return statistics.median(times) * 1e3


for p in (100, 200, 400):
    m = loop_matrix(20, p)
    print(f"numpy eigvals, N = 20, plant {p} ({m.shape[0]} x {m.shape[0]}): median {median(lambda: np.linalg.eigvals(m), 7):.1f} ms")
m = loop_matrix(20, 400)
h = 1.0 / 2000


def simulate():
    e = expm(m * h)
    x = np.ones(m.shape[0])
    for _ in range(2000):
        x = e @ x


print(f"scipy expm + 2001 products, N = 20, plant 400: median {median(simulate, 5):.1f} ms")
