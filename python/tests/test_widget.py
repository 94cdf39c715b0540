"""The widget with no front end (the kernel computes its summary, error and
analysis), its scenario's one rule (assignment replaces, update merges),
the exports (python-control, a standalone page), and the wheel: what it
carries, and that it installs and runs with its declared dependencies
alone."""

import json
import subprocess
import sys
import venv
import zipfile
from pathlib import Path

import beam_observer
import numpy as np
import pytest
import traitlets
from beam_observer import BUNDLE, CORE, BeamObserver, analyze, to_control
from conftest import PAPER

REPO = Path(__file__).resolve().parents[2]


def test_the_kernel_sets_summary_and_error_before_the_statement_returns():
    w = BeamObserver()
    assert w.scenario == {}, "{} is the paper preset"
    assert set(w.summary) == set(beam_observer.SUMMARY_KEYS)
    np.testing.assert_allclose(w.summary["eigenvalues"], PAPER, rtol=1e-12)
    assert w.summary["observability"] == {"observable": True, "rank": 12, "unobservable_modes": []}
    assert w.summary["observer"]["slowest_mode"] == 4
    assert w.summary["error"] == "" and w.error == ""
    assert w.summary["compute_ms"] > 0
    # a change of scenario is computed at once
    w.scenario = {"beam": {"l0": 1.875 / 2}}
    assert w.summary["observability"]["unobservable_modes"] == [1, 4, 6]
    # a refused one: the message, and no old number passes for it
    w.scenario = {"beam": {"l0": 2.5}}
    assert w.error == "beam.l0: must lie strictly between 0 and l (got 2.5; l = 1.875)"
    assert w.summary["error"] == w.error and w.summary["eigenvalues"] is None
    assert w.analysis is None
    w.scenario = {"modes": 3}
    assert w.error == "" and len(w.summary["eigenvalues"]) == 3
    with pytest.raises(traitlets.TraitError):
        w.summary = {}
    with pytest.raises(traitlets.TraitError):
        w.error = "set from outside"
    synced = set(w.trait_names(sync=True))
    assert {"scenario", "summary", "error", "_esm"} <= synced


def test_analysis_is_the_whole_analysis_of_the_kernel():
    w = BeamObserver(scenario={"modes": 4, "simulation": {"samples": 101}})
    a = w.analysis
    assert a["simulation"]["t"].shape == (101,)
    reference = analyze({"modes": 4, "simulation": {"samples": 101}})
    np.testing.assert_array_equal(a["simulation"]["lyapunov"], reference["simulation"]["lyapunov"])
    with pytest.raises(AttributeError):
        w.analysis = {}


def test_assignment_replaces_and_update_merges():
    w = BeamObserver(scenario={"modes": 8})
    w.scenario = {"beam": {"l0": 0.9375}}
    assert w.scenario == {"beam": {"l0": 0.9375}}, "assignment replaces, as in Python"
    assert len(w.summary["eigenvalues"]) == 6
    w.update({"modes": 8, "beam": {"m": 0.05}})
    assert w.scenario == {"beam": {"l0": 0.9375, "m": 0.05}, "modes": 8}, "update deep-merges"
    assert len(w.summary["eigenvalues"]) == 8
    w.update({"sensors": [{"kind": "displacement"}, {"kind": "strain", "at": 0.6}], "observer": {"gamma": [3, 1e-3]}})
    w.update({"sensors": [{"kind": "displacement"}], "observer": {"gamma": [3]}})
    assert w.scenario["sensors"] == [{"kind": "displacement"}], "a list is replaced whole"
    before = json.dumps(w.scenario)
    with pytest.raises(TypeError):
        w.update(["not", "a", "dict"])
    assert json.dumps(w.scenario) == before
    seen = []
    w.observe(lambda change: seen.append(change["new"]), names="scenario")
    w.scenario = {"modes": 3}
    assert seen == [{"modes": 3}]
    # the state crosses the wire as JSON, as it was set
    assert json.loads(json.dumps(w.get_state()["scenario"])) == {"modes": 3}
    # an edit from the front end (the same trait) is computed like any change
    w.set_state({"scenario": {"modes": 5, "beam": {"l0": 0.9}}})
    assert w.scenario == {"modes": 5, "beam": {"l0": 0.9}} and len(w.summary["eigenvalues"]) == 5


def test_the_front_end_is_the_self_contained_bundle():
    w = BeamObserver()
    esm = w._esm
    text = esm if isinstance(esm, str) else Path(esm).read_text()
    assert text == BUNDLE.read_text(), "_esm is the bundle shipped in the package"
    assert len(text) > 100_000, "the wasm core is inside"
    for needle in ("import.meta", "fetch(", "new URL("):
        assert needle not in text, f"the bundle would make a request of its own ({needle})"
    built = REPO / "dist" / "beam-observer.js"
    assert built.is_file(), "scripts/build.sh writes dist/beam-observer.js"
    assert text == built.read_text(), "the installed bundle is the repository's build"
    assert CORE.read_bytes() == (REPO / "dist" / "beam-observer-core.wasm").read_bytes(), "the installed core is the repository's build"


def test_to_control_is_the_observers_galerkin_model():
    import control

    a = analyze({"actuators": [{"kind": "piezo_patch", "from": 0.2, "to": 0.9}], "control": {"kind": "lqr", "state_weight": 100, "input_weight": 0.01},
                 "observer": {"gamma": 3e5}, "simulation": False})
    sys_ = to_control(a)
    assert isinstance(sys_, control.StateSpace)
    np.testing.assert_array_equal(sys_.A, a["galerkin"]["A"])
    np.testing.assert_array_equal(sys_.B, a["galerkin"]["B"])
    np.testing.assert_array_equal(sys_.C, a["galerkin"]["C"])
    assert sys_.D.shape == (1, 2) and not sys_.D.any()
    # its poles are the beam's +-i omega_j
    np.testing.assert_allclose(np.sort(np.abs(control.poles(sys_).imag))[::2], np.sqrt(a["eigenvalues"]), rtol=1e-10)
    # python-control's own LQR of the model (Q = s diag(lambda_j, 1), R) is the tool's K
    q = 100 * np.diag(np.repeat(a["eigenvalues"], 2) ** np.tile([1, 0], 6))
    k, _, _ = control.lqr(sys_, q, 0.01 * np.eye(2))
    np.testing.assert_allclose(k, a["control"]["K"], rtol=1e-6, atol=1e-8 * np.abs(k).max())
    # without the dense matrices (more than 100 modes, or output.galerkin false) the same model from the modes
    b = analyze({"actuators": [{"kind": "piezo_patch", "from": 0.2, "to": 0.9}], "simulation": False, "output": {"galerkin": False}})
    assert "galerkin" not in b
    laid_out = to_control(b)
    np.testing.assert_array_equal(laid_out.A, a["galerkin"]["A"])
    np.testing.assert_array_equal(laid_out.B, a["galerkin"]["B"])


def test_to_control_without_python_control_says_how_to_get_it(monkeypatch):
    monkeypatch.setitem(sys.modules, "control", None)
    with pytest.raises(ImportError, match=r"pip install 'beam-observer\[control\]'"):
        to_control(analyze({"simulation": False}))


def test_to_html_writes_one_offline_page(tmp_path):
    w = BeamObserver(scenario={"modes": 4, "beam": {"l0": 0.9}})
    path = w.to_html(tmp_path / "beam.html", title="Four modes <of> the beam")
    text = path.read_text()
    assert text.startswith("<!doctype html>")
    assert "Four modes &lt;of&gt; the beam" in text
    assert "&quot;modes&quot;: 4" in text, "the scenario rides in the element's attribute"
    assert BUNDLE.read_text().replace("</script", "<\\/script") in text, "the whole front end inline"
    assert "src=" not in text.split("<script type=\"module\">")[0], "nothing loaded from elsewhere"
    # opened in chromium offline: tests/hosts/standalone.mjs


def test_the_wheel_carries_the_front_end_and_the_core(tmp_path):
    subprocess.run(
        [sys.executable, "-m", "pip", "wheel", "--no-deps", "--no-build-isolation", "-q", "-w", str(tmp_path), str(REPO / "python")],
        check=True,
    )
    (wheel,) = tmp_path.glob("beam_observer-*-py3-none-any.whl")
    names = zipfile.ZipFile(wheel).namelist()
    assert "beam_observer/static/beam-observer.js" in names
    assert "beam_observer/static/core.wasm" in names
    assert not [n for n in names if n.endswith((".so", ".pyd", ".dylib"))], "pure Python: wasmtime runs the core"
    metadata = zipfile.ZipFile(wheel).read(next(n for n in names if n.endswith("METADATA"))).decode()
    requires = [line for line in metadata.splitlines() if line.startswith("Requires-Dist:") and "extra ==" not in line]
    assert sorted(r.split()[1].split(">")[0] for r in requires) == ["anywidget", "numpy", "wasmtime"]


def test_the_wheel_runs_in_a_fresh_environment_with_its_declared_dependencies(tmp_path):
    wheel = sorted((REPO / "dist").glob("beam_observer-*-py3-none-any.whl"))
    assert wheel, "scripts/build.sh writes the wheel into dist/"
    env = tmp_path / "env"
    venv.create(env, with_pip=True)
    python = env / "bin" / "python"
    subprocess.run([str(python), "-m", "pip", "install", "--quiet", str(wheel[-1])], check=True)
    script = (
        "import json, beam_observer as bo\n"
        "a = bo.analyze({})\n"
        "w = bo.BeamObserver(scenario={'modes': 3})\n"
        "print(json.dumps({'eigenvalues': a['eigenvalues'].tolist(), 'widget': w.summary['eigenvalues']}))\n"
    )
    done = subprocess.run([str(python), "-c", script], capture_output=True, text=True, cwd=tmp_path,
                          env={"HOME": str(tmp_path), "PATH": "/usr/bin:/bin"})
    assert done.returncode == 0, done.stderr
    out = json.loads(done.stdout)
    np.testing.assert_allclose(out["eigenvalues"], PAPER, rtol=1e-12)
    assert len(out["widget"]) == 3
