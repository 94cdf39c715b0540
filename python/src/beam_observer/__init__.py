"""The beam-observer widget for notebooks (Jupyter, JupyterLab, Notebook 7,
VS Code, Colab, marimo).

`BeamObserver` declares the synced traits and nothing else: the front end,
its worker and the WebAssembly core that does every computation travel in
one file, ``static/beam-observer.js``, built from the repository's www/ and
shipped inside the wheel.
"""

from importlib.metadata import PackageNotFoundError, version
from pathlib import Path

import anywidget
import traitlets

try:
    __version__ = version("beam-observer")
except PackageNotFoundError:  # running from a source tree
    __version__ = "0.0.0"

__all__ = ["BeamObserver", "BUNDLE"]

#: the self-contained front end (ES module with the wasm core inside)
BUNDLE = Path(__file__).parent / "static" / "beam-observer.js"

#: the keys of `BeamObserver.summary` (the project's contract.md)
SUMMARY_KEYS = ("eigenvalues", "observability", "observer", "compute_ms", "error")


class BeamObserver(anywidget.AnyWidget):
    """The observer-design widget of a hinged beam with a shaker.

    scenario: the scenario JSON (every field optional; ``{}`` is the
        paper's section 7 setup). Set it from Python and the figures
        follow; edits made in the widget come back here.
    summary: written by the widget after each computation:
        ``eigenvalues`` (1/s^2), ``observability`` (``observable``,
        ``rank``, ``unobservable_modes``), ``observer``
        (``slowest_decay_rate``, ``slowest_mode``), ``compute_ms`` and
        ``error``. For a refused scenario the numbers are ``None``.
        Empty until a front end has rendered the widget.
    error: the message of a refused scenario, naming the field; empty
        when the scenario is valid.
    """

    _esm = BUNDLE
    scenario = traitlets.Dict().tag(sync=True)
    summary = traitlets.Dict().tag(sync=True)
    error = traitlets.Unicode("").tag(sync=True)

    def __init__(self, scenario=None, **kwargs):
        if scenario is not None:
            kwargs["scenario"] = scenario
        super().__init__(**kwargs)
