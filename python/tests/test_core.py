"""The core in Python: ``beam_observer.analyze`` against the native command
line (the fixtures and generated scenarios, refusals included), its types,
its refusals, its progress, and the module's reuse of the solved model.

The CLI and the generator are the repository's release builds
(``cargo test --release`` builds both before these tests run)."""

import functools
import json
import math
import re
import subprocess
import sys
import time
import types
from pathlib import Path

import beam_observer
import numpy as np
import pytest
from beam_observer import ScenarioError, _core, analyze
from conftest import PAPER

REPO = Path(__file__).resolve().parents[2]
CLI = REPO / "target" / "release" / "beam-observer"
CASES = REPO / "target" / "release" / "examples" / "case"


def native(scenario_text):
    """The CLI's outcome: ("ok", analysis JSON) or ("refused", message)."""
    assert CLI.is_file(), f"{CLI} is missing: cargo build --release"
    done = subprocess.run([str(CLI), "analyze", "-"], input=scenario_text, capture_output=True, text=True)
    if done.returncode == 0:
        return "ok", json.loads(done.stdout)
    assert done.returncode == 2, done.stderr
    return "refused", done.stderr.strip()


#: how alike the kernel's numbers and the CLI's must be, relative to each
#: array's scale: the same source compiled for wasm32 and x86-64 sums its
#: block products in another order (matrixmultiply natively, a tiled
#: product in wasm), so the numbers differ by roundings, which the
#: simulation's exponentials and products carry on (its propagation is
#: exact to 1e-8 against an adaptive integrator, tests/simulation.rs)
TOLERANCE = {"simulation": 1e-7}
SPECTRAL = 1e-9


def tolerance_of(path):
    return next((t for key, t in TOLERANCE.items() if path.startswith(f"analysis.{key}")), SPECTRAL)


def same(path, mine, theirs, scale=None):
    """The kernel's analysis equals the CLI's: names, integers, strings and
    booleans exactly, real numbers to the tolerance of their place
    (`tolerance_of`) times each array's scale (a scalar's: `scale`, its
    spectrum's largest value where it is read off one, else itself)."""
    tolerance = tolerance_of(path)
    if isinstance(mine, np.ndarray):
        want = np.array([[np.nan if v is None else v for v in row] for row in theirs] if mine.ndim == 2 else [np.nan if v is None else v for v in theirs], dtype=float)
        assert mine.dtype == np.float64, path
        assert mine.shape == want.shape, f"{path}: shape {mine.shape} vs {want.shape}"
        assert np.array_equal(np.isnan(mine), np.isnan(want)), f"{path}: NaN in other places"
        finite = ~np.isnan(want)
        scale = np.abs(want[finite]).max(initial=0.0)
        error = np.abs(mine[finite] - want[finite]).max(initial=0.0)
        assert error <= tolerance * scale + 1e-300, f"{path}: differs by {error:.3e} of {scale:.3e}"
    elif isinstance(mine, dict):
        assert isinstance(theirs, dict) and sorted(mine) == sorted(theirs), f"{path}: keys {sorted(mine)} vs {sorted(theirs)}"
        # a loop's slowest rate is read off its spectrum, to its accuracy
        spectrum = theirs.get("closed_loop_eigenvalues")
        inner = max(abs(v) for pair in spectrum for v in pair) if spectrum else None
        for key in mine:
            same(f"{path}.{key}", mine[key], theirs[key], inner if key == "slowest_decay_rate" else None)
    elif isinstance(mine, list):
        assert isinstance(theirs, list) and len(mine) == len(theirs), f"{path}: {mine!r} vs {theirs!r}"
        for i, (a, b) in enumerate(zip(mine, theirs)):
            same(f"{path}[{i}]", a, b)
    elif isinstance(mine, float) and not isinstance(theirs, bool):
        assert isinstance(theirs, (int, float)), f"{path}: {mine!r} vs {theirs!r}"
        # a Riccati residual is itself a measure of rounding, of a solution
        # whose last bits differ between the builds (their libm's complex
        # square roots, natively matrixmultiply's fused products): both at
        # rounding, alike to 1e-11
        size = scale if scale is not None else max(abs(mine), abs(theirs))
        allowed = 1e-11 if path.endswith(".residual") else tolerance * size + 1e-300
        assert abs(mine - theirs) <= allowed, f"{path}: {mine!r} vs {theirs!r}"
    else:
        assert mine == theirs and type(mine) is type(theirs), f"{path}: {mine!r} vs {theirs!r}"


def compare(text):
    """One scenario through both; returns the outcome kind."""
    kind, expected = native(text)
    scenario = json.loads(text)
    if kind == "refused":
        with pytest.raises(ScenarioError) as refused:
            analyze(scenario, progress=False)
        assert str(refused.value) == expected, text
        return kind
    same("analysis", analyze(scenario, progress=False), expected)
    return kind


def test_the_paper_preset_in_the_kernel():
    a = analyze()
    assert isinstance(a["eigenvalues"], np.ndarray) and a["eigenvalues"].dtype == np.float64
    np.testing.assert_allclose(a["eigenvalues"], PAPER, rtol=1e-12)
    assert a["observer"]["error_eigenvalues"].shape == (12, 2), "[re, im] pairs are n x 2"
    assert a["galerkin"]["A"].shape == (12, 12) and a["galerkin"]["B"].shape == (12, 1) and a["galerkin"]["C"].shape == (1, 12)
    assert a["simulation"]["mode_error_energy"].shape == (6, 2001)
    assert a["simulation"]["t"].shape == (2001,) and a["simulation"]["t"][-1] == 20.0
    assert isinstance(a["observability"]["rank"], int) and a["observability"]["rank"] == 12
    assert a["observability"]["unobservable_modes"] == [], "1-based mode numbers stay lists of int"
    assert isinstance(a["observer"]["slowest_decay_rate"], float)
    assert a["modes"][3]["kind"] == "coupled" and isinstance(a["modes"][3]["c"], np.ndarray)


def test_the_fixtures_give_the_clis_numbers():
    for name in ["parity-scenario.json"]:
        text = (REPO / "tests" / "fixtures" / name).read_text()
        assert compare(text) == "ok"
    assert compare(json.dumps({"actuators": [{"kind": "piezo_patch", "from": 0.2, "to": 0.9}], "modes": 4, "observer": {"gamma": 3e5},
                               "control": {"kind": "lqr", "state_weight": 1e4, "input_weight": 1e-4}, "simulation": {"plant_modes": 12},
                               "output": {"shapes": 21}, "design": {"tuning": {"points": 20}, "placement": {"points": 30}}})) == "ok"
    assert compare(json.dumps({"design": {"kalman": True}})) == "ok"


def generated():
    """The property streams' scenarios (tests/common/generator.rs): 100 of
    the main stream with at most 60 modes and 5001 samples, 20 of the
    feedback stream, valid and broken."""
    assert CASES.is_file(), f"{CASES} is missing: cargo build --release --example case"
    texts = subprocess.run([str(CASES), "list", "100", "3", "1"], capture_output=True, text=True, check=True).stdout.splitlines()
    assert len(texts) == 120
    return texts


def bitwise(path, mine, theirs):
    """Equal to the last bit (NaN where the page has null)."""
    if isinstance(mine, np.ndarray):
        want = np.array(theirs, dtype=float) if mine.ndim == 1 else np.array([[np.nan if v is None else v for v in row] for row in theirs], dtype=float)
        if mine.ndim == 1:
            want = np.array([np.nan if v is None else v for v in theirs], dtype=float)
        assert mine.shape == want.shape and np.array_equal(mine, want, equal_nan=True), f"{path} differs"
    elif isinstance(mine, dict):
        assert sorted(mine) == sorted(theirs), f"{path}: keys"
        for key in mine:
            bitwise(f"{path}.{key}", mine[key], theirs[key])
    elif isinstance(mine, list):
        assert len(mine) == len(theirs), path
        for i, (a, b) in enumerate(zip(mine, theirs)):
            bitwise(f"{path}[{i}]", a, b)
    elif isinstance(mine, float) and isinstance(theirs, int) and not isinstance(theirs, bool):
        # JSON.stringify writes 1.2390547369251473e19 as 12390547369251473000,
        # the shortest digits of the same double, which json reads as an int
        assert mine == float(theirs), f"{path}: {mine!r} vs {theirs!r}"
    else:
        assert mine == theirs, f"{path}: {mine!r} vs {theirs!r}"


def test_the_kernel_computes_the_browsers_bits():
    # the page's build (pkg/, wasm-bindgen, run by node) and the kernel's
    # (--features ffi, run by wasmtime) are one source for one target: the
    # same numbers to the last bit, and the same refusals
    texts = generated()
    done = subprocess.run(["node", str(Path(__file__).with_name("browser_outcomes.mjs"))], input="\n".join(texts), capture_output=True, text=True, check=True)
    outcomes = [json.loads(line) for line in done.stdout.splitlines()]
    assert len(outcomes) == len(texts)
    refused = 0
    for text, page in zip(texts, outcomes):
        if "error" in page:
            refused += 1
            with pytest.raises(ScenarioError) as e:
                analyze(json.loads(text), progress=False)
            assert str(e.value) == page["error"], text
        else:
            bitwise("analysis", analyze(json.loads(text), progress=False), page["analysis"])
    assert 10 <= refused <= 110


#: a refusal at the edge of what double precision resolves: which test
#: trips first may differ between two builds that round differently
EDGE = "double precision"


def test_generated_scenarios_give_the_clis_outcomes():
    # the standard of tests/node.rs (the page against the CLI): the same
    # refusal, or the same spectrum to rounding (eigenvalues 1e-12, the
    # error and loop spectra 1e-9 of their scale, the rank), and here the
    # whole analysis of the same shape and names, types and integers
    texts = generated()
    kinds, edges = [], 0
    for text in texts:
        kind, expected = native(text)
        try:
            mine, mine_kind = analyze(json.loads(text), progress=False), "ok"
        except ScenarioError as e:
            mine, mine_kind = str(e), "refused"
        if mine_kind != kind or (kind == "refused" and mine != expected):
            both = [mine if mine_kind == "refused" else "", expected if kind == "refused" else ""]
            assert all(EDGE in m for m in both), f"{text}: kernel {mine_kind} {both[0]!r}, CLI {kind} {both[1]!r}"
            edges += 1
            continue
        kinds.append(kind)
        if kind == "refused":
            continue
        if solver_at_the_edge(mine, expected):
            edges += 1
            continue
        structure("analysis", mine, expected)
        np.testing.assert_allclose(mine["eigenvalues"], expected["eigenvalues"], rtol=1e-12)
        assert mine["observability"]["rank"] == expected["observability"]["rank"]
        for got, want in [(mine["observer"]["error_eigenvalues"], expected["observer"]["error_eigenvalues"]),
                          *([(mine["control"]["closed_loop_eigenvalues"], expected["control"]["closed_loop_eigenvalues"])] if "control" in mine else [])]:
            want = np.array(want)
            assert np.abs(got - want).max() <= 1e-9 * np.abs(want).max(), text
    assert kinds.count("ok") >= 40 and kinds.count("refused") >= 10, kinds
    assert edges <= 6, f"{edges} of {len(texts)} at the edge of double precision"


def solver_at_the_edge(mine, theirs):
    """The LQR's two solvers (the secular equation, the sign function) both
    within the trusted residual (1e-9) but above the secular one's own bar
    (1e-11), where the better of the two is chosen by residuals that two
    builds rounding differently may order apart (the kernel's sign function
    at 3.6e-10 beside the CLI's secular solution at 3.7e-11): an edge, like
    a refusal at the edge of double precision, not a different loop."""
    a, b = mine.get("control"), theirs.get("control")
    if not (a and b) or a["method"] == b["method"] or {a["method"], b["method"]} != {"secular", "sign"}:
        return False
    return all(1e-11 <= r <= 1e-9 for r in (a["residual"], b["residual"]))


def structure(path, mine, theirs):
    """The same names, shapes, types, integers, strings and booleans (the
    mode a minimum is at, `slowest_mode` and its like, to its type: two
    rates one rounding apart may tie)."""
    if path.rsplit(".", 1)[-1].split("[")[0].endswith("mode"):
        assert type(mine) is type(theirs), path
        return
    if isinstance(mine, np.ndarray):
        assert mine.dtype == np.float64 and mine.shape == np.shape(theirs), f"{path}: {mine.shape} vs {np.shape(theirs)}"
    elif isinstance(mine, dict):
        assert isinstance(theirs, dict) and sorted(mine) == sorted(theirs), f"{path}: keys"
        for key in mine:
            structure(f"{path}.{key}", mine[key], theirs[key])
    elif isinstance(mine, list):
        assert isinstance(theirs, list) and len(mine) == len(theirs), path
        for i, (a, b) in enumerate(zip(mine, theirs)):
            structure(f"{path}[{i}]", a, b)
    elif isinstance(mine, float):
        assert isinstance(theirs, float) or (isinstance(theirs, int) and not isinstance(theirs, bool)), f"{path}: {mine!r} vs {theirs!r}"
    elif isinstance(mine, str):
        # a note quotes numbers (a residual), which round like the others
        assert NUMBER.sub("#", mine) == NUMBER.sub("#", theirs), f"{path}: {mine!r} vs {theirs!r}"
    else:
        assert mine == theirs and type(mine) is type(theirs), f"{path}: {mine!r} vs {theirs!r}"


NUMBER = re.compile(r"-?\d+(\.\d+)?(e[-+]?\d+)?")


def test_refusals_are_value_errors_with_the_clis_message():
    with pytest.raises(ScenarioError) as refused:
        analyze({"beam": {"l0": 2.5}})
    e = refused.value
    assert isinstance(e, ValueError)
    assert str(e) == "beam.l0: must lie strictly between 0 and l (got 2.5; l = 1.875)"
    assert (e.field, e.reason) == ("beam.l0", "must lie strictly between 0 and l (got 2.5; l = 1.875)")
    assert str(e) == native(json.dumps({"beam": {"l0": 2.5}}))[1]
    # what JSON cannot hold is refused by name as the page refuses it
    for value, shown in [(math.nan, "NaN"), (math.inf, "inf"), (-math.inf, "-inf")]:
        with pytest.raises(ScenarioError, match=rf"^beam\.l0: must be a finite number \(got {shown}\)"):
            analyze({"beam": {"l0": value}})
    with pytest.raises(ScenarioError, match=r"^sensors\[0\]\.at: must be a number, string, boolean, list or dict \(got set\)"):
        analyze({"sensors": [{"kind": "strain", "at": {0.5}}]})
    with pytest.raises(ScenarioError, match=r"^scenario: must be a dict"):
        analyze([1, 2])
    assert beam_observer.validate({"modes": 0}).startswith("modes:")
    assert beam_observer.validate({"modes": 3}) is None


def test_every_route_refuses_by_name_and_by_length_first():
    # issue 41, 5: a circular or very deep dict raised RecursionError, a 0-d
    # array was refused as "(got int)", 10**400 named no field, and a list
    # of 5e6 values was read (14 s) before its length was refused
    circular = {"beam": {}}
    circular["beam"]["damping"] = circular
    for scenario in (circular, {"beam": {"damping": functools.reduce(lambda inner, _: {"x": inner}, range(100), {})}}):
        with pytest.raises(ScenarioError, match=r"^beam\.damping(\.\w+)*: is nested deeper than 32 levels"):
            analyze(scenario)
    a = analyze({"beam": {"l0": np.array(0.9375)}, "modes": np.array(3), "simulation": False})
    assert a["eigenvalues"].shape == (3,)
    with pytest.raises(ScenarioError) as refused:
        analyze({"beam": {"m": 10**400}})
    assert refused.value.field == "beam.m"
    with pytest.raises(ScenarioError) as refused:
        analyze({"beam": {"m": 10**200}})
    assert str(refused.value) == "beam.m: must be at most 1e100 in size (got 1e200): beyond the range the core computes with"
    for values in ([0.1] * 5_000_000, np.zeros(50_000_000)):
        start = time.perf_counter()
        with pytest.raises(ScenarioError) as refused:
            analyze({"initial": {"q": values}})
        assert str(refused.value) == f"initial.q: has {len(values)} items, more than any field takes (at most 10000)"
        assert time.perf_counter() - start < 1.0, "refused by its length, not read"
    # the CLI's words for the same list
    assert native(json.dumps({"initial": {"q": [0.1] * 10_001}}))[1] == "initial.q: has 10001 items, more than any field takes (at most 10000)"


def test_numpy_values_are_read_as_numbers():
    gamma = np.array([3.0, 1e-3])
    a = analyze({"modes": np.int64(4), "beam": {"l0": np.float64(0.9375)}, "sensors": ({"kind": "displacement"}, {"kind": "strain", "at": 0.6}),
                 "observer": {"gamma": gamma}, "simulation": False})
    assert len(a["eigenvalues"]) == 4 and a["observability"]["observable"]


def test_progress_is_heard_and_a_kept_model_is_not_solved_again():
    heard = []
    analyze({"modes": 6, "simulation": {"plant_modes": 40}, "design": {"tuning": {"points": 50}}}, progress=heard.append)
    assert len(heard) >= 5 and heard == sorted(heard) and 0.0 <= heard[0] and heard[-1] == 1.0
    assert heard.count(1.0) == 1, "1 once, when the analysis is done"
    analyze({"simulation": False})
    before = _core.solves()
    for gamma in np.logspace(-2, 6, 9):
        analyze({"observer": {"gamma": gamma}, "simulation": False}, progress=False)
    assert _core.solves() == before, "a gain sweep on one beam solves its spectrum once"


def test_a_long_analysis_shows_a_tqdm_bar_where_tqdm_is_installed(monkeypatch, capsys):
    # the bar appears after BAR_AFTER_S (half a second; here at once), runs
    # to 100 % and is closed: tqdm's own, and one that records its calls
    monkeypatch.setattr(_core, "BAR_AFTER_S", 0.0)
    scenario = {"modes": 6, "simulation": {"plant_modes": 40}, "design": {"tuning": {"points": 50}}}
    a = analyze(scenario)
    err = capsys.readouterr().err
    assert "beam-observer" in err and "%" in err, err[-300:]

    class Bar:
        made = []

        def __init__(self, total, **options):
            self.total, self.n, self.closed = total, 0, False
            Bar.made.append(self)

        def update(self, k):
            assert k >= 0, "a bar only moves on"
            self.n += k

        def close(self):
            self.closed = True

    fake = types.ModuleType("tqdm.auto")
    fake.tqdm = Bar
    monkeypatch.setitem(sys.modules, "tqdm.auto", fake)
    analyze(scenario)
    (bar,) = Bar.made
    assert bar.total == 100 and bar.n == 100 and bar.closed
    # no bar where the caller asked for none, or where tqdm is missing
    analyze(scenario, progress=False)
    assert len(Bar.made) == 1
    monkeypatch.setitem(sys.modules, "tqdm.auto", None)
    b = analyze(scenario)
    assert capsys.readouterr().err == ""
    assert np.array_equal(a["observer"]["error_eigenvalues"], b["observer"]["error_eigenvalues"])


def test_a_sweep_in_python_agrees_with_the_cli():
    # the slowest error decay against l0 near the paper's 1.4 m
    for l0 in [0.5, 1.2, 1.4, 1.6]:
        scenario = {"beam": {"l0": l0}, "observer": {"gamma": 3e5}, "simulation": False}
        rate = analyze(scenario)["observer"]["slowest_decay_rate"]
        assert rate == pytest.approx(native(json.dumps(scenario))[1]["observer"]["slowest_decay_rate"], rel=1e-9)


def test_the_models_frequency_response_is_python_controls():
    # the N-mode model's response, damped, two sensors and two inputs,
    # against python-control's frequency_response of the exported model;
    # the exact one against the CLI's
    import control

    scenario = {
        "modes": 8,
        "beam": {"damping": {"alpha": 0.2, "beta": 1e-5}},
        "sensors": [{"kind": "displacement"}, {"kind": "strain_patch", "from": 0.2, "to": 0.5}],
        "actuators": [{"kind": "piezo_patch", "from": 0.3, "to": 0.9}],
        "frequency": {"from": 1, "to": 1e4, "points": 50},
        "simulation": False,
    }
    a = analyze(scenario)
    f = a["frequency"]
    omega = np.asarray(f["omega"])
    assert omega[0] == 1 and omega[-1] == 1e4 and len(omega) == 50
    response = control.frequency_response(beam_observer.to_control(a), omega).complex
    for s in range(2):
        for i in range(2):
            mine = np.asarray(f["galerkin"][s][i]["re"]) + 1j * np.asarray(f["galerkin"][s][i]["im"])
            theirs = response[s, i]
            assert np.max(np.abs(mine - theirs) / np.abs(theirs)) < 1e-9, (s, i)
            cli = native(json.dumps(scenario))[1]["frequency"]["exact"][s][i]
            exact = np.asarray(f["exact"][s][i]["re"]) + 1j * np.asarray(f["exact"][s][i]["im"])
            assert np.max(np.abs(exact - (np.asarray(cli["re"]) + 1j * np.asarray(cli["im"]))) / np.abs(exact)) < 1e-12, (s, i)
    assert [m["zeta"] for m in a["modes"]] == pytest.approx([(0.2 / m["omega"] + 1e-5 * m["omega"]) / 2 for m in a["modes"]], rel=1e-12)
