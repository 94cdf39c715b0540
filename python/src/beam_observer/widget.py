"""The notebook widget: synced traits over the front end (one ES module
with the worker and the wasm core inside), with the kernel computing the
same analysis as the browser, so that a notebook reads every number
without a front end ("Run All", nbclient, ``nbconvert --execute``)."""

import copy
import time
from pathlib import Path

import anywidget
import traitlets

from ._core import ScenarioError, analyze
from .export import BUNDLE, page

__all__ = ["BeamObserver", "SUMMARY_KEYS"]

#: the keys of `BeamObserver.summary` (the project's contract.md)
SUMMARY_KEYS = ("eigenvalues", "observability", "observer", "compute_ms", "error")


def merged(base, patch):
    """``base`` with ``patch`` deep-merged in: dicts merge key by key, any
    other value (a list, a number, ``False``) replaces what was there."""
    out = copy.deepcopy(base)
    for key, value in patch.items():
        if isinstance(value, dict) and isinstance(out.get(key), dict):
            out[key] = merged(out[key], value)
        else:
            out[key] = copy.deepcopy(value)
    return out


def summary_of(analysis, ms, error=""):
    """The small, fixed summary of contract.md ("Notebook hosts"): the same
    numbers as the analysis; for a refused scenario only ``error``, the
    numbers None."""
    if analysis is None:
        return {"eigenvalues": None, "observability": None, "observer": None, "compute_ms": None, "error": error}
    o, obs = analysis["observability"], analysis["observer"]
    return {
        "eigenvalues": [float(x) for x in analysis["eigenvalues"]],
        "observability": {"observable": o["observable"], "rank": o["rank"], "unobservable_modes": list(o["unobservable_modes"])},
        "observer": {"slowest_decay_rate": float(obs["slowest_decay_rate"]), "slowest_mode": obs["slowest_mode"]},
        "compute_ms": ms,
        "error": error,
    }


class BeamObserver(anywidget.AnyWidget):
    """The observer-design widget of a hinged beam with a shaker.

    scenario: the scenario (contract.md; every field optional, ``{}`` is
        the paper's section 7 setup). Assigning replaces it (Python's
        rule); :meth:`update` deep-merges a partial one into it. An edit
        in the widget comes back as the scenario that was set with the
        edited field changed, never as the widget's full form of it.
    summary: ``eigenvalues`` (1/s^2), ``observability`` (``observable``,
        ``rank``, ``unobservable_modes``), ``observer``
        (``slowest_decay_rate``, ``slowest_mode``), ``compute_ms`` and
        ``error``; for a refused scenario the numbers are None. Set by the
        kernel when the widget is made and on every change of
        ``scenario``, before the statement returns.
    error: the refusal message, naming the field (empty when valid).
    analysis: the whole analysis of the current scenario (read-only;
        None when refused), computed in the kernel by the browser's core.

    The browser computes everything it draws itself, so the widget stays
    live in a page without a kernel (:meth:`to_html`).
    """

    _esm = BUNDLE
    scenario = traitlets.Dict().tag(sync=True)
    summary = traitlets.Dict(read_only=True).tag(sync=True)
    error = traitlets.Unicode("", read_only=True).tag(sync=True)

    def __init__(self, scenario=None, **kwargs):
        if scenario is not None:
            kwargs["scenario"] = scenario
        self._analysis = None
        self._made = False
        super().__init__(**kwargs)
        self._made = True
        self._compute()

    @traitlets.observe("scenario")
    def _scenario_changed(self, change):
        # the scenario given to __init__ is computed once, after it
        if self._made:
            self._compute()

    def _compute(self):
        start = time.perf_counter()
        try:
            analysis, error = analyze(self.scenario), ""
        except ScenarioError as refused:
            analysis, error = None, str(refused)
        ms = 1e3 * (time.perf_counter() - start)
        self._analysis = analysis
        self.set_trait("summary", summary_of(analysis, ms, error))
        self.set_trait("error", error)

    @property
    def analysis(self):
        """The whole analysis of the current scenario (None when refused)."""
        return self._analysis

    def update(self, patch):
        """Deep-merges the partial scenario ``patch`` into ``scenario``
        (``w.update({"beam": {"l0": 0.9}})`` keeps every other field)."""
        if not isinstance(patch, dict):
            raise TypeError(f"update takes a dict (got {type(patch).__name__})")
        self.scenario = merged(self.scenario, patch)

    def to_html(self, path, *, title="beam-observer"):
        """Writes one standalone HTML page with this widget's scenario, live
        and offline (the front end and the core inline); returns its path."""
        path = Path(path)
        path.write_text(page(self.scenario, title=title), encoding="utf-8")
        return path
