"""The Python side of the notebook widget: traits, defaults, the bundled
front end and what the wheel carries. (The computation itself runs in the
browser and is tested there: tests/notebooks/ in the repository.)"""

import json
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest

import beam_observer
from beam_observer import BUNDLE, BeamObserver

REPO = Path(__file__).resolve().parents[2]


def test_traits_and_defaults():
    w = BeamObserver()
    assert w.scenario == {}, "{} is the paper preset"
    assert w.summary == {}, "empty until a front end has computed"
    assert w.error == ""
    synced = set(w.trait_names(sync=True))
    assert {"scenario", "summary", "error", "_esm"} <= synced


def test_scenario_is_a_dict_both_ways():
    w = BeamObserver(scenario={"modes": 8})
    assert w.scenario == {"modes": 8}
    w.scenario = {"beam": {"l0": 0.9375}}
    assert w.scenario["beam"]["l0"] == 0.9375
    seen = []
    w.observe(lambda change: seen.append(change["new"]), names="scenario")
    w.scenario = {"modes": 3}
    assert seen == [{"modes": 3}]
    with pytest.raises(Exception):
        w.scenario = "not a dict"


def test_state_crosses_the_wire_as_json():
    w = BeamObserver(scenario={"modes": 8, "observer": {"gamma": [3.0]}})
    state = w.get_state()
    assert json.loads(json.dumps(state["scenario"])) == {"modes": 8, "observer": {"gamma": [3.0]}}
    # the front end writes the summary; the shape of contract.md
    summary = {
        "eigenvalues": [767.132573719425],
        "observability": {"observable": True, "rank": 2, "unobservable_modes": []},
        "observer": {"slowest_decay_rate": 1e-7, "slowest_mode": 1},
        "compute_ms": 0.5,
        "error": "",
    }
    w.set_state({"summary": summary, "error": ""})
    assert w.summary["eigenvalues"] == [767.132573719425]
    assert set(w.summary) == set(beam_observer.SUMMARY_KEYS)


def test_the_front_end_is_the_self_contained_bundle():
    w = BeamObserver()
    esm = w._esm
    text = esm if isinstance(esm, str) else Path(esm).read_text()
    assert text == BUNDLE.read_text(), "_esm is the bundle shipped in the package"
    assert len(text) > 100_000, "the wasm core is inside"
    for needle in ("import.meta", "fetch(", "new URL("):
        assert needle not in text, f"the bundle would make a request of its own ({needle})"
    built = REPO / "dist" / "beam-observer.js"
    if built.is_file():
        assert text == built.read_text(), "the installed bundle is the repository's build"


def test_the_wheel_carries_the_bundle_and_no_math(tmp_path):
    subprocess.run(
        [sys.executable, "-m", "pip", "wheel", "--no-deps", "--no-build-isolation", "-q", "-w", str(tmp_path), str(REPO / "python")],
        check=True,
    )
    (wheel,) = tmp_path.glob("beam_observer-*-py3-none-any.whl")
    names = zipfile.ZipFile(wheel).namelist()
    assert "beam_observer/static/beam-observer.js" in names
    assert "beam_observer/__init__.py" in names
    python_files = [n for n in names if n.endswith(".py")]
    assert python_files == ["beam_observer/__init__.py"], "a thin declaration, nothing else"
    assert not [n for n in names if n.endswith((".so", ".pyd", ".wasm"))], "pure Python: the wasm is inside the bundle"
