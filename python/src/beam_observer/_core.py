"""The project's core, compiled to WebAssembly (``static/core.wasm``, the
crate built with ``--features ffi``: the source and target of the page's
core, so the kernel computes the browser's numbers), run in this process
by wasmtime. Conversion only: scenario dicts to JSON text in, the analysis
JSON and its buffer of doubles out as dicts of numpy arrays (src/ffi.rs
describes the exchange).

The module is compiled once per process and its machine code cached on
disk (``$BEAM_OBSERVER_CACHE``, else ``$XDG_CACHE_HOME/beam-observer`` or
``~/.cache/beam-observer``), so that a later ``import`` only maps it.
"""

import hashlib
import json
import math
import os
import tempfile
import threading
import time
from pathlib import Path

import numpy as np
import wasmtime

__all__ = ["CORE", "ScenarioError", "analyze", "validate"]

#: the core compiled to WebAssembly, shipped in the wheel
CORE = Path(__file__).parent / "static" / "core.wasm"

#: a long analysis shows a tqdm bar (where tqdm is installed) after this long
BAR_AFTER_S = 0.5


class ScenarioError(ValueError):
    """A refused scenario. ``str(error)`` is the command line's message,
    the field's path first (``beam.l0: must lie strictly between 0 and l
    (got 2.1; l = 1.875)``); ``field`` is that path, ``reason`` the rest."""

    def __init__(self, message):
        super().__init__(message)
        field, _, reason = message.partition(": ")
        self.field = field
        self.reason = reason


class _Core:
    """One engine and module per process; an instance, rebuilt after a trap."""

    def __init__(self):
        self.lock = threading.Lock()
        self.engine = wasmtime.Engine()
        self.module = _module(self.engine)
        self.sink = None
        self.instance = None

    def _instantiate(self):
        store = wasmtime.Store(self.engine)
        linker = wasmtime.Linker(self.engine)
        progress = wasmtime.FuncType([wasmtime.ValType.f64()], [])
        linker.define_func("beam_observer", "progress", progress, self._progress)
        instance = linker.instantiate(store, self.module)
        exports = instance.exports(store)
        self.store = store
        self.memory = exports["memory"]
        self.f = {name: exports[name] for name in (
            "bo_alloc", "bo_free", "bo_analyze", "bo_validate", "bo_text_ptr", "bo_text_len",
            "bo_data_ptr", "bo_data_len", "bo_panic_ptr", "bo_panic_len", "bo_solves")}
        self.instance = instance

    def _progress(self, fraction):
        if self.sink is not None:
            self.sink(fraction)

    def _read(self, pointer, length):
        return bytes(self.memory.read(self.store, pointer, pointer + length))

    def call(self, name, text, *extra):
        """Runs ``bo_<name>`` on the scenario text; its status code."""
        if self.instance is None:
            self._instantiate()
        f, store = self.f, self.store
        data = text.encode("utf-8")
        pointer = f["bo_alloc"](store, len(data))
        try:
            self.memory.write(store, data, pointer)
            return f["bo_" + name](store, pointer, len(data), *extra)
        except wasmtime.Trap as trap:
            message = self._read(f["bo_panic_ptr"](store), f["bo_panic_len"](store)).decode("utf-8", "replace")
            self.instance = None
            raise RuntimeError(message or f"beam-observer: the core stopped ({trap})") from None
        finally:
            if self.instance is not None:
                f["bo_free"](store, pointer, len(data))

    def text(self):
        f = self.f
        return self._read(f["bo_text_ptr"](self.store), f["bo_text_len"](self.store)).decode("utf-8")

    def data(self):
        f = self.f
        pointer, length = f["bo_data_ptr"](self.store), f["bo_data_len"](self.store)
        return np.frombuffer(bytearray(self.memory.read(self.store, pointer, pointer + 8 * length)), dtype="<f8")

    def solves(self):
        if self.instance is None:
            self._instantiate()
        return self.f["bo_solves"](self.store)


def _cache_dir():
    given = os.environ.get("BEAM_OBSERVER_CACHE")
    if given:
        return Path(given)
    base = os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache"
    return Path(base) / "beam-observer"


def _module(engine):
    """The compiled module: from the disk cache when it holds this core for
    this wasmtime, else compiled (and cached where the directory allows)."""
    code = CORE.read_bytes()
    key = hashlib.sha256(code).hexdigest()[:20]
    version = getattr(wasmtime, "__version__", None) or _wasmtime_version()
    cached = _cache_dir() / f"core-{key}-wasmtime-{version}.cwasm"
    if cached.is_file():
        try:
            return wasmtime.Module.deserialize_file(engine, str(cached))
        except Exception:  # another wasmtime's or a damaged file: compile afresh
            pass
    module = wasmtime.Module(engine, code)
    try:
        cached.parent.mkdir(parents=True, exist_ok=True)
        with tempfile.NamedTemporaryFile(dir=cached.parent, delete=False) as f:
            f.write(module.serialize())
        os.replace(f.name, cached)
    except OSError:  # a read-only home: compile in every process
        pass
    return module


def _wasmtime_version():
    from importlib.metadata import version

    return version("wasmtime")


_CORE = None
_CORE_LOCK = threading.Lock()


def _core():
    global _CORE
    with _CORE_LOCK:
        if _CORE is None:
            _CORE = _Core()
        return _CORE


# --- the scenario in -------------------------------------------------------

_NON_FINITE = {math.inf: "\u0000inf", -math.inf: "\u0000-inf"}


#: as the core's limits: the deepest nesting a scenario value may have
#: (wasm's too), and the most items an array may hold (docs/scenario.md),
#: refused by its length before it is read
MAX_DEPTH = 32
MAX_ITEMS = 10_000


def _plain(value, path, depth=0):
    """``value`` as JSON-ready Python (numpy scalars and arrays, tuples
    accepted; a non-finite number as the core's own marker, so that it is
    refused by name); a value JSON has no form for, nested deeper than
    MAX_DEPTH (or circular) or an array longer than MAX_ITEMS is refused
    naming its path."""
    if depth > MAX_DEPTH:
        raise ScenarioError(f"{path}: is nested deeper than {MAX_DEPTH} levels (a circular or runaway value?)")
    if isinstance(value, bool) or value is None or isinstance(value, str):
        return value
    if isinstance(value, (int, np.integer)):
        value = int(value)
        try:
            float(value)
        except OverflowError:
            # beyond any double (10**400): the core's marker of an infinity
            return "\u0000inf" if value > 0 else "\u0000-inf"
        return value
    if isinstance(value, (float, np.floating)):
        x = float(value)
        if math.isnan(x):
            return "\u0000nan"
        return _NON_FINITE.get(x, x)
    if isinstance(value, np.bool_):
        return bool(value)
    if isinstance(value, np.ndarray):
        if value.ndim == 0:
            # a 0-d array is its one value
            return _plain(value.item(), path, depth)
        if len(value) > MAX_ITEMS:
            raise _too_long(path, len(value))
        value = value.tolist()
    if isinstance(value, (list, tuple)):
        if len(value) > MAX_ITEMS:
            raise _too_long(path, len(value))
        return [_plain(v, f"{path}[{i}]", depth + 1) for i, v in enumerate(value)]
    if isinstance(value, dict):
        out = {}
        for key, v in value.items():
            if not isinstance(key, str):
                raise ScenarioError(f"{path}: its keys must be strings (got {key!r})")
            out[key] = _plain(v, key if path == "scenario" else f"{path}.{key}", depth + 1)
        return out
    raise ScenarioError(f"{path}: must be a number, string, boolean, list or dict (got {type(value).__name__})")


def _too_long(path, length):
    return ScenarioError(f"{path}: has {length} items, more than any field takes (at most {MAX_ITEMS})")


def _text(scenario):
    if scenario is None:
        scenario = {}
    if not isinstance(scenario, dict):
        raise ScenarioError(f"scenario: must be a dict (got {type(scenario).__name__})")
    return json.dumps(_plain(scenario, "scenario"), allow_nan=False)


# --- the analysis out ------------------------------------------------------


def _arrays(text, data):
    def hook(entries):
        reference = entries.get("__array__")
        if reference is None or len(entries) != 1:
            return entries
        offset, *shape = reference
        size = int(np.prod(shape))
        return data[offset:offset + size].reshape(shape)

    return json.loads(text, object_hook=hook)


class _Bar:
    """The progress a caller asked for: its callback, or a tqdm bar once
    the analysis has run longer than BAR_AFTER_S (where tqdm is installed)."""

    def __init__(self, progress):
        self.callback = progress if callable(progress) else None
        self.auto = progress is None
        self.start = time.perf_counter()
        self.bar = None
        self.last = None

    def __call__(self, fraction):
        self.last = fraction
        if self.callback is not None:
            self.callback(fraction)
        elif self.auto:
            if self.bar is None and time.perf_counter() - self.start > BAR_AFTER_S:
                try:
                    from tqdm.auto import tqdm
                except ImportError:
                    self.auto = False
                    return
                self.bar = tqdm(total=100, desc="beam-observer", unit="%", leave=False)
            if self.bar is not None:
                self.bar.update(round(100 * fraction) - self.bar.n)

    def finish(self):
        """The analysis is done: the callback hears 1 (once), the bar shows 100 %."""
        if self.last != 1.0:
            self(1.0)

    def close(self):
        if self.bar is not None:
            self.bar.close()


def analyze(scenario=None, *, progress=None):
    """The analysis of ``scenario`` (contract.md; ``None`` or ``{}`` is the
    paper preset), computed here by the project's core.

    Arrays of real numbers are float64 ``numpy.ndarray`` (matrices 2-D,
    lists of [re, im] pairs n x 2, null entries NaN); 1-based mode numbers
    stay lists of int; every name is the contract's. A refused scenario
    raises :class:`ScenarioError` with the command line's message.

    progress: ``None`` (a tqdm bar for an analysis that runs longer than
    half a second, where tqdm is installed), ``False`` (none) or a callable
    that hears the fraction done (0 to 1, at most once per percent, and 1
    once the analysis is done).
    """
    text = _text(scenario)
    core = _core()
    bar = _Bar(progress)
    with core.lock:
        core.sink = bar if (progress is not False) else None
        try:
            status = core.call("analyze", text, 1 if core.sink else 0)
            if status == 0 and core.sink is not None:
                bar.finish()
            out = core.text()
            data = core.data() if status == 0 else None
        finally:
            core.sink = None
            bar.close()
    if status != 0:
        raise ScenarioError(out)
    return _arrays(out, data)


def validate(scenario=None):
    """The refusal message of ``scenario`` without computing it, or None."""
    text = _text(scenario)
    core = _core()
    with core.lock:
        status = core.call("validate", text)
        return core.text() if status != 0 else None


def solves():
    """How many times the kept model was solved afresh (tests: a sweep over
    gains solves the spectrum once)."""
    core = _core()
    with core.lock:
        return core.solves()
