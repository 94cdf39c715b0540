"""The analysis taken elsewhere: the observer's Galerkin model as a
python-control system, and a scenario as one standalone, offline, live
HTML page. Layout only: the numbers are the core's."""

import html
import json
from pathlib import Path

import numpy as np

__all__ = ["page", "to_control"]

#: the self-contained front end (ES module with the wasm core inside)
BUNDLE = Path(__file__).parent / "static" / "beam-observer.js"


def to_control(analysis):
    """The observer's Galerkin model of ``analysis`` (a dict of
    :func:`beam_observer.analyze`) as python-control's ``StateSpace(A, B,
    C, 0)``: state order (q_1, p_1, ..., q_N, p_N), inputs the shaker force
    then each patch's torque, outputs the sensors. The analysis's
    ``galerkin`` matrices where it has them (``output.galerkin``, the
    default up to 100 modes), else the same matrices laid out from its
    ``modes`` (lambda_j, b_j, c_j; with damping, 2 zeta_j omega_j).

    Needs python-control: ``pip install beam-observer[control]``."""
    try:
        import control
    except ImportError:
        raise ImportError(
            "beam_observer.to_control needs python-control, which is not installed: "
            "pip install 'beam-observer[control]' (or pip install control)"
        ) from None
    a, b, c = _matrices(analysis)
    return control.StateSpace(a, b, c, np.zeros((c.shape[0], b.shape[1])))


def _matrices(analysis):
    galerkin = analysis.get("galerkin")
    if galerkin is not None:
        return np.asarray(galerkin["A"], float), np.asarray(galerkin["B"], float), np.asarray(galerkin["C"], float)
    modes = analysis["modes"]
    n = len(modes)
    inputs, sensors = len(modes[0]["b"]), len(modes[0]["c"])
    a = np.zeros((2 * n, 2 * n))
    b = np.zeros((2 * n, inputs))
    c = np.zeros((sensors, 2 * n))
    for j, mode in enumerate(modes):
        a[2 * j, 2 * j + 1] = 1.0
        a[2 * j + 1, 2 * j] = -mode["lambda"]
        a[2 * j + 1, 2 * j + 1] = -2.0 * mode.get("zeta", 0.0) * mode["omega"]
        b[2 * j + 1] = mode["b"]
        c[:, 2 * j] = mode["c"]
    return a, b, c


PAGE = """<!doctype html>
<html lang="en">
<head>
<meta charset="utf-8">
<meta name="viewport" content="width=device-width, initial-scale=1">
<title>{title}</title>
<style>body {{ margin: 0 auto; max-width: 1400px; padding: 1rem; font: 15px/1.45 system-ui, sans-serif; }}</style>
</head>
<body>
<main>
<h1>{title}</h1>
<p>A live page: every number is computed here, in this browser, by the tool's core (no network, no kernel). Change a field and the figures follow.</p>
<beam-observer-widget scenario="{scenario}"></beam-observer-widget>
</main>
<script type="module">
{bundle}
</script>
</body>
</html>
"""


def page(scenario=None, *, title="beam-observer"):
    """One standalone HTML page that shows ``scenario`` live in the widget:
    the whole front end and the wasm core inline, so it opens offline from
    a file or any static host (a mail attachment, a course site)."""
    bundle = BUNDLE.read_text(encoding="utf-8")
    # nothing inside the module may end its script element
    bundle = bundle.replace("</script", "<\\/script")
    text = json.dumps(scenario or {}, allow_nan=False, default=_plain)
    return PAGE.format(title=html.escape(title), scenario=html.escape(text, quote=True), bundle=bundle)


def _plain(value):
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, np.generic):
        return value.item()
    raise TypeError(f"a scenario holds numbers, strings, booleans, lists and dicts (got {type(value).__name__})")
