"""beam-observer: observer design for a hinged beam with a shaker (Zuyev &
Kalosha), in Python and in notebooks (Jupyter, JupyterLab, Notebook 7,
VS Code, Colab, marimo).

- :func:`analyze`: the whole analysis of a scenario (contract.md), computed
  in this process by the project's core compiled to WebAssembly (run by
  wasmtime): numpy arrays, the command line's names and numbers.
- :class:`ScenarioError`: a refused scenario, the field's path first.
- :func:`to_control`: the observer's Galerkin model as a python-control
  ``StateSpace`` (``pip install beam-observer[control]``).
- :class:`BeamObserver`: the widget; its ``summary``, ``error`` and
  ``analysis`` are computed in the kernel, its figures in the browser.

The package holds no mathematics: every number comes from the core, the
same source the page runs.
"""

from importlib.metadata import PackageNotFoundError, version

from ._core import CORE, ScenarioError, analyze, validate
from .export import BUNDLE, page, to_control
from .widget import SUMMARY_KEYS, BeamObserver

try:
    __version__ = version("beam-observer")
except PackageNotFoundError:  # running from a source tree
    __version__ = "0.0.0"

__all__ = ["BUNDLE", "CORE", "SUMMARY_KEYS", "BeamObserver", "ScenarioError", "analyze", "page", "to_control", "validate"]
