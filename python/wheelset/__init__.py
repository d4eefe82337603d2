"""wheelset: non-linear railway wheelset dynamics and derailment prediction, from Python.

The functions here run the same C++ code as the command-line tool ``wheelset`` and give the same numbers: a case
file loaded with overrides (the tool's ``--set``), a run's time series as a NumPy structured array (a pandas
DataFrame with :meth:`Result.frame` where pandas is installed) and its summary as a dict, the contact table, steady
states, the linear stability, limit cycles, creep forces and Hertz patches. Errors are the tool's messages, raised
as :class:`InputError` (bad input, a ``ValueError``) or :class:`IoError` (a file, an ``OSError``). Each computation
releases the GIL, so threads run cases in parallel. Reference: docs/python.md.

Example::

    import wheelset
    case = wheelset.load_case("cases/haque1996/cg_load.toml", {"simulation.speed": 30.0})
    result = wheelset.run(case)
    print(result.summary["termination"], result.series["y [m]"].max())
"""

from __future__ import annotations

import csv as _csv
import io as _io
import json as _json
import math as _math
import os as _os
from dataclasses import dataclass as _dataclass
from typing import Any, Mapping, Sequence

import numpy as np

from . import _core
from ._core import InputError, IoError

__version__ = _core.version
__all__ = ["Case", "InputError", "IoError", "Result", "load_case", "run", "stability", "steady", "limit_cycle",
           "contact_table", "creep", "creep_laws", "hertz", "curvatures", "toml_value"]


def toml_value(value: Any) -> str:
    """A Python value as the TOML literal that ``--set key=VALUE`` takes: bool, int, float, str, or a list of them."""
    if isinstance(value, (bool, np.bool_)):
        return "true" if value else "false"
    if isinstance(value, (int, np.integer)):
        return str(int(value))
    if isinstance(value, (float, np.floating)):
        v = float(value)
        if _math.isnan(v):
            return "nan"
        if _math.isinf(v):
            return "inf" if v > 0 else "-inf"
        return repr(v)
    if isinstance(value, str):
        return _json.dumps(value)  # a TOML basic string: the same escapes as JSON's for what json.dumps writes
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(toml_value(v) for v in value) + "]"
    raise TypeError(f"cannot write {type(value).__name__} {value!r} as a case-file value (bool, int, float, str, list)")


def _assignments(overrides: Mapping[str, Any] | None) -> list[str]:
    if overrides is None:
        return []
    if not isinstance(overrides, Mapping):
        raise TypeError("overrides must be a dict of case-file keys to values, e.g. {'simulation.speed': 30.0}")
    return [f"{key}={toml_value(value)}" for key, value in overrides.items()]


class Case:
    """A case file read with its overrides, its contact table built (or loaded from the cache) once: run it, or
    analyse it, as often as needed."""

    def __init__(self, file: str | _os.PathLike, overrides: Mapping[str, Any] | None = None):
        self.file = _os.fspath(file)
        self.overrides = _assignments(overrides)  # as `--set key=value` strings, as summary.json records them
        self._native = _core.load_case(self.file, self.overrides)

    title = property(lambda self: self._native.title)
    speed = property(lambda self: self._native.speed, doc="simulation.speed [m/s]")
    contact_model = property(lambda self: self._native.contact_model, doc='contact.normal: "rigid" or "elastic"')
    flexible_rails = property(lambda self: self._native.flexible_rails)
    end_time = property(lambda self: self._native.end_time, doc="simulation.end_time [s]")
    output_interval = property(lambda self: self._native.output_interval, doc="simulation.output_interval [s]")

    def __repr__(self) -> str:
        return f"wheelset.Case({self.file!r}, overrides={self.overrides!r})"


def load_case(file: str | _os.PathLike, overrides: Mapping[str, Any] | None = None) -> Case:
    """Reads a case file, with ``overrides`` {dotted key: value} applied as the tool's ``--set`` would."""
    return Case(file, overrides)


def _case(case: Case | str | _os.PathLike, overrides: Mapping[str, Any] | None) -> Case:
    if isinstance(case, Case):
        if overrides:
            raise InputError("overrides apply when a case is loaded: wheelset.load_case(file, overrides)")
        return case
    return Case(case, overrides)


def _criteria_columns(text: str) -> dict[str, np.ndarray]:
    rows = list(_csv.reader(_io.StringIO(text)))
    if not rows:
        return {}
    header, body = rows[0], rows[1:]
    return {name: np.array([float(r[k]) if r[k] else np.nan for r in body]) for k, name in enumerate(header)}


@_dataclass
class Result:
    """One run: what ``wheelset run`` writes as summary.json, timeseries.npy and criteria.csv."""

    summary: dict
    """termination, events, maxima, counts and the running-safety criteria (docs/outputs.md)"""
    series: np.ndarray
    """the time series: a structured array with one float64 field per column, named as in timeseries.csv"""
    criteria: dict[str, np.ndarray]
    """each criterion's processed signal and limit over time (criteria.csv; NaN where not compared)"""
    line: str
    """the run in one line, as the tool prints it"""

    @property
    def termination(self) -> str:
        return self.summary["termination"]

    def columns(self) -> dict[str, np.ndarray]:
        """The time series as {column name without its unit: array}, e.g. columns()["y"] for "y [m]"."""
        return {name.partition(" [")[0]: self.series[name] for name in self.series.dtype.names}

    def frame(self):
        """The time series as a pandas DataFrame (needs pandas: python3-pandas)."""
        try:
            import pandas
        except ImportError as e:
            raise ImportError("Result.frame() needs pandas (Debian: python3-pandas); Result.series has the same "
                              "columns as a NumPy structured array") from e
        return pandas.DataFrame.from_records(self.series)


def run(case: Case | str | _os.PathLike, overrides: Mapping[str, Any] | None = None) -> Result:
    """Runs a case (a loaded :class:`Case`, or a file with ``overrides``) on its contact model.

    A run that ends early (a wheel lift on the rigid model, an integrator failure) is a result, not an exception:
    see ``result.termination``; bad input raises :class:`InputError`."""
    c = _case(case, overrides)
    summary_text, npy, criteria_text, line = _core.run(c._native)
    summary = _json.loads(summary_text)
    summary.update({"case": c.file, "title": c.title, "overrides": c.overrides})  # as `wheelset run` records them
    series = np.load(_io.BytesIO(npy), allow_pickle=False)
    return Result(summary, series, _criteria_columns(criteria_text), line)


def stability(case: Case | str | _os.PathLike, speeds: Sequence[float], method: str = "classical",
              overrides: Mapping[str, Any] | None = None) -> dict:
    """Linear stability over ``speeds`` [m/s] (``wheelset stability --json``): critical speed [m/s] and frequency
    [Hz], the hunting mode at each speed, and under "modes" every eigenvalue (speed, mode, real, imag, frequency,
    damping_ratio, hunting) as NumPy arrays."""
    c = _case(case, overrides)
    text, table = _core.stability(c._native, [float(v) for v in speeds], method)
    out = _json.loads(text)
    lines = [l for l in table.splitlines() if not l.startswith("#")]
    names = [h.split(" [")[0] for h in lines[0].split(",")]
    values = np.array([[float(x) for x in l.split(",")] for l in lines[1:]]).reshape(-1, len(names))
    out["modes"] = {n: values[:, k] for k, n in enumerate(names)}
    return out


def steady(case: Case | str | _os.PathLike, y: float = 0.0, yaw: float = 0.0, station: float = 0.0,
           two_point: str | None = None, lateral_force: float = 0.0,
           overrides: Mapping[str, Any] | None = None) -> dict:
    """The steady state at lateral displacement ``y`` [m] and yaw [rad] (``wheelset steady --json``). With
    ``two_point`` "left" or "right" on rigid rails the wheelset sits at that wheel's contact jump and
    ``lateral_force`` [N] is applied."""
    c = _case(case, overrides)
    return _json.loads(_core.steady(c._native, float(y), float(yaw), float(station), two_point or "", float(lateral_force)))


def limit_cycle(case: Case | str | _os.PathLike, speed: float, initial_y: float, distance: float = 0.0,
                overrides: Mapping[str, Any] | None = None) -> dict:
    """One run classified (``wheelset limit-cycle``, one entry of limit_cycles.json): outcome, amplitude [m],
    frequency [Hz] and the list of cycles. ``distance`` [m] > 0 sets the end time to distance / speed."""
    c = _case(case, overrides)
    return _json.loads(_core.limit_cycle(c._native, float(speed), float(initial_y), float(distance)))


def contact_table(case: Case | str | _os.PathLike, y: Sequence[float] | np.ndarray, psi: float = 0.0,
                  overrides: Mapping[str, Any] | None = None) -> dict[str, np.ndarray]:
    """The case's rigid contact constraint at each lateral displacement ``y`` [m] and yaw ``psi`` [rad]: z [m],
    phi [rad], their y-derivatives, and per wheel the rolling radius r [m], contact angle delta [rad], axial
    distance [m] and flange flag (docs/model.md §3)."""
    c = _case(case, overrides)
    ys = np.asarray(y, dtype=float).ravel()
    cols = _core.contact_table(c._native, ys.tolist(), float(psi))
    out = {"y": ys}
    out.update({k: np.asarray(v) for k, v in cols.items()})
    return out


def creep_laws() -> list[str]:
    """The creep laws' names (``wheelset creep --law``)."""
    return list(_core.creep_laws())


def creep(law: str = "mvj", xi=0.0, eta=0.0, spin=0.0, *, load: float, a: float, b: float, G: float = 8.0e10,
          nu: float = 0.28, mu: float = 0.3, speed: float = 0.0) -> dict[str, np.ndarray | float]:
    """Creep forces Fx, Fy [N] and spin moment Mz [N m] on the wheel (``wheelset creep``) for creepages ``xi``,
    ``eta`` [-] and ``spin`` [1/m], scalars or arrays (broadcast), at normal load [N] and semi-axes a, b [m]."""
    x, e, s = np.broadcast_arrays(np.asarray(xi, float), np.asarray(eta, float), np.asarray(spin, float))
    Fx, Fy, Mz = _core.creep(law, x.ravel().tolist(), e.ravel().tolist(), s.ravel().tolist(), float(load), float(a),
                             float(b), float(G), float(nu), float(mu), float(speed))
    shape = x.shape
    out = {k: np.asarray(v).reshape(shape) for k, v in (("Fx", Fx), ("Fy", Fy), ("Mz", Mz))}
    return {k: (float(v) if shape == () else v) for k, v in out.items()}


def curvatures(wheel_radius: float, wheel_transverse_radius: float, rail_transverse_radius: float) -> tuple[float, float]:
    """Gap coefficients A, B [1/m] from the radii [m] (convex > 0, concave < 0, inf = flat): ``wheelset hertz``."""
    return _core.curvatures(float(wheel_radius), float(wheel_transverse_radius), float(rail_transverse_radius))


def hertz(load: float, A: float, B: float, G: float = 8.0e10, nu: float = 0.28) -> dict[str, float]:
    """The Hertz patch (``wheelset hertz --json``): semi-axes a (rolling), b (lateral) [m], maximum pressure p0 [Pa],
    approach [m] for normal load [N] and gap coefficients A, B [1/m]."""
    return _json.loads(_core.hertz(float(load), float(A), float(B), float(G), float(nu)))
