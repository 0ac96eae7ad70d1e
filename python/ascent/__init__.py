"""ascent: fly a staged launch vehicle from the pad to orbit, from Python.

The Python face of ``ascent-core`` (the native module ``ascent._ascent``):

- :func:`load` / :func:`loads`: a vehicle file (a path, a TOML string, or
  the embedded Z-MAP default) as a :class:`Vehicle`;
- :func:`simulate`: one flight, a :class:`Flight` (its summary with the
  binary's JSON field names, its telemetry as NumPy arrays or a DataFrame);
- :func:`budget`, :func:`tune`, :func:`payload`: the Δv budget and the
  searches of the binary's commands of the same names;
- :func:`sweep`, :func:`montecarlo`: many flights on the core's threads, a
  :class:`Table` of one row per flight (the per-flight CSV's columns).

Errors are :class:`LoadError` (a file that does not load: ``file``,
``line``, ``column``, ``field``, ``value``) and :class:`AscentError`
(anything else refused), both ``ValueError``. The calls that fly release
the GIL. SI units; a field's value is in the unit its key names.

A new call is one native function (python/src/studies.rs) and one wrapper
below, as :func:`optimize` is.
"""

from __future__ import annotations

import json
import os
from typing import Any, Dict, Iterable, Mapping, Optional, Sequence, Tuple, Union

import numpy as np

from . import _ascent
from ._ascent import AscentError, LoadError, Vehicle

__all__ = [
    "AscentError",
    "LoadError",
    "Vehicle",
    "Record",
    "Flight",
    "Table",
    "load",
    "loads",
    "simulate",
    "budget",
    "tune",
    "optimize",
    "payload",
    "sweep",
    "montecarlo",
    "COLUMNS",
    "ZMAP_TOML",
]

#: The telemetry columns, in the CSV's order and under its names.
COLUMNS: Tuple[str, ...] = tuple(_ascent.COLUMNS)
#: The embedded default vehicle file (Z-MAP), as text.
ZMAP_TOML: str = _ascent.ZMAP_TOML
#: The numbers of a batch row after its inputs (the per-flight CSV's).
CAMPAIGN_NUMBERS: Tuple[str, ...] = tuple(_ascent.CAMPAIGN_NUMBERS)

PathLike = Union[str, "os.PathLike[str]"]


class Record(dict):
    """A JSON object as a dict whose keys are also attributes
    (``flight.final_orbit.periapsis_altitude_m``)."""

    def __getattr__(self, name: str) -> Any:
        try:
            return self[name]
        except KeyError:
            raise AttributeError(name) from None

    def __dir__(self) -> Iterable[str]:
        return list(self.keys())


def _parse(text: str) -> Record:
    return json.loads(text, object_hook=Record)


def _to_pandas(columns: Mapping[str, Any]):
    try:
        import pandas as pd
    except ImportError as e:  # pragma: no cover - depends on the machine
        raise ImportError("to_pandas() needs pandas: pip install pandas") from e
    return pd.DataFrame({k: np.asarray(v) for k, v in columns.items()})


def _columns(raw: Mapping[str, Any]) -> Dict[str, np.ndarray]:
    """Text columns (lists of str) as NumPy str arrays, numbers as they are."""
    return {k: v if isinstance(v, np.ndarray) else np.array(v, dtype=str) for k, v in raw.items()}


class Flight:
    """One flight: ``summary`` (the binary's ``simulate --json`` document as
    a :class:`Record`, without its worded ``outcome_description``) and
    ``telemetry`` (column → NumPy array, the CSV's columns). The summary's
    top-level fields are attributes too (``flight.outcome``)."""

    def __init__(self, summary: Union[str, Record], telemetry: Dict[str, np.ndarray]):
        # The document is parsed when first read: parsing is most of a
        # simulate call's cost over the flight itself (BENCHMARKS.md).
        self._summary = summary
        self.telemetry = telemetry

    @property
    def summary(self) -> Record:
        """The binary's ``simulate --json`` document (without ``outcome_description``)."""
        if isinstance(self._summary, str):
            self._summary = _parse(self._summary)
        return self._summary

    def __getattr__(self, name: str) -> Any:
        if name.startswith("_"):
            raise AttributeError(name)
        summary = self.summary
        if name in summary:
            return summary[name]
        raise AttributeError(name)

    def to_pandas(self):
        """The telemetry as a pandas DataFrame (needs pandas)."""
        return _to_pandas(self.telemetry)

    def __repr__(self) -> str:
        return f"<ascent.Flight {self.summary['vehicle']!r}: {self.summary['outcome']}, {len(self.telemetry['t_s'])} samples>"


class Table(dict):
    """The rows of a batch, column by column (column → NumPy array):
    ``index``, one column per field flown (its key path), ``outcome``,
    ``reason``, then the numbers of the per-flight CSV."""

    def to_pandas(self):
        """The rows as a pandas DataFrame (needs pandas)."""
        return _to_pandas(self)

    def __len__(self) -> int:  # the number of rows, not of columns
        return len(self["index"])


def _solver(
    method: str = "dopri5",
    rtol: float = 1e-9,
    step_s: float = 0.1,
    max_step_s: float = 100.0,
    max_time_s: float = 86_400.0,
    sample_interval_s: Optional[float] = 1.0,
) -> Dict[str, Any]:
    """The solver settings with the binary's defaults (``--integrator
    dopri5 --rtol 1e-9 --step 0.1s --sample-interval 1s --max-time 86400s``)."""
    return dict(
        method=method,
        rtol=float(rtol),
        step_s=float(step_s),
        max_step_s=float(max_step_s),
        max_time_s=float(max_time_s),
        sample_interval_s=None if sample_interval_s is None else float(sample_interval_s),
    )


def _search(
    tolerance_m: float = 1000.0,
    max_flights: int = 600,
    reject_dynamic_pressure_pa: Optional[float] = None,
    reject_acceleration_g: Optional[float] = None,
) -> Dict[str, Any]:
    return dict(
        tolerance_m=float(tolerance_m),
        max_flights=int(max_flights),
        reject_dynamic_pressure_pa=reject_dynamic_pressure_pa,
        reject_acceleration_g=reject_acceleration_g,
    )


def loads(text: str, source: str = "<string>") -> Vehicle:
    """A vehicle from the text of a vehicle file; ``source`` names it in
    messages (and in :class:`LoadError`'s ``file``)."""
    return _ascent.loads(text, source)


def load(path: Optional[PathLike] = None) -> Vehicle:
    """A vehicle from a vehicle file (the embedded Z-MAP when ``path`` is
    None). Raises :class:`LoadError` with the binary's message, or OSError."""
    if path is None:
        return _ascent.loads(ZMAP_TOML, "embedded zmap.toml")
    shown = os.fspath(path)
    with open(path, "rb") as f:
        data = f.read()
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError:
        raise _load_error(f"{shown}: not UTF-8 text", shown) from None
    # A motor's .eng file the vehicle names is read beside the vehicle file.
    return _ascent.loads(text, shown, os.path.dirname(shown) or None)


def _load_error(message: str, file: str) -> LoadError:
    """A LoadError made here (no line or field: the whole file is at fault)."""
    e = LoadError(message)
    e.file, e.line, e.column, e.field, e.value, e.reason = file, None, None, None, None, message
    return e


def _vehicle(vehicle: Union[Vehicle, PathLike, None]) -> Vehicle:
    return vehicle if isinstance(vehicle, Vehicle) else load(vehicle)


def simulate(vehicle: Union[Vehicle, PathLike, None] = None, **solver: Any) -> Flight:
    """Fly ``vehicle`` (a :class:`Vehicle`, a path, or None for Z-MAP) on its
    file's mission. Solver keywords: ``method`` (dopri5, rk4, dop853),
    ``rtol``, ``step_s`` (rk4), ``max_step_s``, ``max_time_s``,
    ``sample_interval_s`` (None: events only)."""
    doc, columns = _ascent.simulate(_vehicle(vehicle), _solver(**solver))
    return Flight(doc, _columns(columns))


def budget(
    vehicle: Union[Vehicle, PathLike, None] = None,
    transfer_to_altitude_m: Optional[float] = None,
    inclination_rad: Optional[float] = None,
) -> Record:
    """The textbook Δv budget (the core's fields, as ``ascent budget
    --json`` gives them; its notes typed, not worded)."""
    return _parse(_ascent.budget(_vehicle(vehicle), transfer_to_altitude_m, inclination_rad))


def tune(
    vehicle: Union[Vehicle, PathLike, None] = None,
    tolerance_m: float = 1000.0,
    max_flights: int = 600,
    reject_dynamic_pressure_pa: Optional[float] = None,
    reject_acceleration_g: Optional[float] = None,
    **solver: Any,
) -> Tuple[Vehicle, Flight]:
    """Tune the guidance to the target: the tuned vehicle (its mission the
    tuned one) and the tuned flight (``flight.tuning``: how it was tuned)."""
    search = _search(tolerance_m, max_flights, reject_dynamic_pressure_pa, reject_acceleration_g)
    tuned, doc, columns = _ascent.tune(_vehicle(vehicle), search, _solver(**solver))
    return tuned, Flight(doc, _columns(columns))


def optimize(
    vehicle: Union[Vehicle, PathLike, None] = None,
    vertical_rise_s: float = 5.0,
    knots: int = 12,
    knots_last: int = 8,
    max_iterations: int = 100,
    **solver: Any,
) -> Tuple[Vehicle, Flight]:
    """The optimal ascent to the target (``ascent optimize``): the optimal
    vehicle (its mission the optimum's pitch table by time and its timed
    cut-off) and the optimum's flight (``flight.optimization``: the final
    mass, the SQP's end, iterations and flights, ``reached``, and for a
    target not reached its ``shortfall``). The defaults
    are the command's (``--max-iterations 100``): the same call gives the
    same optimum."""
    optimal, doc, columns = _ascent.optimize(
        _vehicle(vehicle), _solver(**solver), float(vertical_rise_s), int(knots), int(knots_last), int(max_iterations)
    )
    return optimal, Flight(doc, _columns(columns))


def payload(
    vehicle: Union[Vehicle, PathLike, None] = None,
    resolution_kg: Optional[float] = None,
    max_tunes: Optional[int] = None,
    tolerance_m: float = 1000.0,
    max_flights: int = 600,
    reject_dynamic_pressure_pa: Optional[float] = None,
    reject_acceleration_g: Optional[float] = None,
    ascent: str = "optimal",
    **solver: Any,
) -> Record:
    """The largest payload to the target, against the budget's estimate
    (the core's ``PayloadSearch`` fields): every probe the optimal ascent
    (``ascent="optimal"``, as the binary's default) or a tune
    (``ascent="tune"``, the binary's ``--ascent tune``)."""
    search = _search(tolerance_m, max_flights, reject_dynamic_pressure_pa, reject_acceleration_g)
    doc = _ascent.payload(_vehicle(vehicle), search, _solver(**solver), resolution_kg, max_tunes, ascent)
    return _parse(doc)


def _threads(threads: Optional[int]) -> int:
    return int(threads) if threads else (os.cpu_count() or 1)


def sweep(
    vehicle: Union[Vehicle, PathLike, None],
    axes: Mapping[str, Tuple[float, float, int]],
    threads: Optional[int] = None,
    range: Optional[Tuple[int, int]] = None,
    **solver: Any,
) -> Table:
    """A grid sweep: ``axes`` maps a field's key path to (start, stop, n),
    the last axis varying fastest; ``range`` (start, stop) flies part of
    the grid. Telemetry is off."""
    spec = [(str(k), float(a), float(b), int(n)) for k, (a, b, n) in axes.items()]
    return Table(_columns(_ascent.sweep(_vehicle(vehicle), spec, _solver(**solver), _threads(threads), range)))


def montecarlo(
    vehicle: Union[Vehicle, PathLike, None],
    dispersions: Union[str, PathLike],
    n: int,
    seed: int = 0,
    threads: Optional[int] = None,
    range: Optional[Tuple[int, int]] = None,
    **solver: Any,
) -> Table:
    """A Monte Carlo campaign of ``n`` flights: ``dispersions`` is a
    dispersions file's path, or its TOML text when it holds ``[[dispersion]]``."""
    if isinstance(dispersions, str) and "[[dispersion]]" in dispersions:
        text, source = dispersions, "<string>"
    else:
        with open(dispersions, encoding="utf-8") as f:
            text, source = f.read(), os.fspath(dispersions)
    raw = _ascent.montecarlo(_vehicle(vehicle), text, source, int(seed), int(n), _solver(**solver), _threads(threads), range)
    return Table(_columns(raw))
