"""beam_observer.analyze({}) in the kernel against the pipeline a user would
write for the same work with numpy, scipy and python-control: the paper
preset's spectrum by its 4x4 determinant (`algsys_shaker`: a grid scan of
mu for sign changes, each bracket refined by scipy's brentq), the modes from
the determinant's null vectors (SVD) with their H-norm by quadrature
(scipy.integrate.quad), A, B, C, the Kalman matrix by `control.obsv` and its
numerical rank, Theorem 1's F, and `control.forced_response` of the plant
(F = sin 4t from q = p = 0.1) and of the observer (driven by u and y) over
2001 samples, with the error norm of Fig. 1. Prints medians and checks that
both did the same work (the eigenvalues, the last error norm).

Usage: .venv/bin/python benches/python.py (after scripts/build.sh and the
wheel's install into .venv, as scripts/test.sh does)."""

import os
import platform
import statistics
import time

import beam_observer as bo
import numpy as np
from scipy.integrate import quad
from scipy.optimize import brentq

import control

L, L0, E, I, RHO, M, KAPPA = 1.875, 1.4, 7.1e10, 1.6875e-10, 0.5985, 0.045, 2630.0
EI = E * I
N, GAMMA, SAMPLES, HORIZON = 6, 3.0, 2001, 20.0


def matrix(mu):
    lam = EI * mu ** 4 / RHO
    k = (KAPPA - M * lam) / (EI * mu ** 3)
    a, b = mu * L0, mu * (L0 - L)
    return np.array([
        [np.sin(a), -np.sinh(a), -np.sin(b), np.sinh(b)],
        [np.sin(a), np.sinh(a), -np.sin(b), -np.sinh(b)],
        [np.cos(a), np.cosh(a), -np.cos(b), -np.cosh(b)],
        [np.cos(a) + k * np.sin(a), k * np.sinh(a) - np.cosh(a), -np.cos(b), np.cosh(b)],
    ])


def pipeline():
    det = lambda mu: np.linalg.det(matrix(mu))
    grid = np.linspace(0.05, 12.0, 2400)
    values = np.array([det(mu) for mu in grid])
    roots = [brentq(det, grid[i], grid[i + 1], xtol=1e-14) for i in np.nonzero(np.sign(values[:-1]) != np.sign(values[1:]))[0]][:N]
    lam = np.array([EI * mu ** 4 / RHO for mu in roots])
    shapes = []
    for mu in roots:
        _, _, vt = np.linalg.svd(matrix(mu))
        c1, c2, b1, b2 = vt[-1]
        w = lambda x, mu=mu, c=(c1, c2, b1, b2): (c[0] * np.sin(mu * x) + c[1] * np.sinh(mu * x)) if x <= L0 else (c[2] * np.sin(mu * (x - L)) + c[3] * np.sinh(mu * (x - L)))
        norm2 = quad(lambda x: RHO * w(x) ** 2, 0, L0, limit=200)[0] + quad(lambda x: RHO * w(x) ** 2, L0, L, limit=200)[0] + M * w(L0) ** 2
        slope = c1 * mu + c2 * mu
        scale = np.sign(slope) / np.sqrt(norm2)
        shapes.append(lambda x, w=w, s=scale: s * w(x))
    c = np.array([W(L0) for W in shapes])
    a = np.zeros((2 * N, 2 * N))
    b = np.zeros((2 * N, 1))
    cm = np.zeros((1, 2 * N))
    for j in range(N):
        a[2 * j, 2 * j + 1] = 1.0
        a[2 * j + 1, 2 * j] = -lam[j]
        b[2 * j + 1, 0] = c[j]
        cm[0, 2 * j] = c[j]
    rank = np.linalg.matrix_rank(control.obsv(a, cm))
    f = np.zeros((2 * N, 1))
    f[0::2, 0] = GAMMA * c / lam
    t = np.linspace(0, HORIZON, SAMPLES)
    u = np.sin(4 * t)
    plant = control.ss(a, b, cm, 0)
    z = control.forced_response(plant, t, u, X0=np.full(2 * N, 0.1)).states
    y = cm @ z
    observer = control.ss(a - f @ cm, np.hstack([b, f]), np.eye(2 * N), 0)
    zhat = control.forced_response(observer, t, np.vstack([u, y]), X0=np.zeros(2 * N)).states
    e = z - zhat
    error_norm2 = 0.5 * KAPPA * (e[0::2] ** 2).sum(axis=0) + 0.5 * M * (e[1::2] ** 2).sum(axis=0)
    return lam, rank, error_norm2


def median(body, runs, warm=2):
    for _ in range(warm):
        body()
    times = []
    for _ in range(runs):
        start = time.perf_counter()
        body()
        times.append(time.perf_counter() - start)
    return statistics.median(times)


if __name__ == "__main__":
    print(f"{platform.processor() or platform.machine()}, {os.cpu_count()} cores, Python {platform.python_version()}, "
          f"numpy {np.__version__}, python-control {control.__version__}, beam_observer {bo.__version__}")
    lam, rank, e2 = pipeline()
    a = bo.analyze({})
    print(f"same work: eigenvalues agree to {np.abs(lam / a['eigenvalues'] - 1).max():.1e}; the Kalman matrix's numerical rank {rank} "
          f"(the core's structural rank {a['observability']['rank']}); ||e(T)||^2 {e2[-1]:.6f} vs {a['simulation']['error_norm2'][-1]:.6f}")
    slow = median(pipeline, 7)
    fast = median(lambda: bo.analyze({}, progress=False), 200, warm=20)
    print(f"numpy/scipy/python-control pipeline: median {1e3 * slow:.1f} ms")
    print(f"beam_observer.analyze({{}}) in the kernel: median {1e3 * fast:.2f} ms ({slow / fast:.0f}x faster)")
