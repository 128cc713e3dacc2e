"""What the converters share: ego tables from a pose track, per-object velocities, units.

Every converter ends in a :class:`~trackfw.recording.Recording` validated and written by
:func:`trackfw.recording.write_recording`; these helpers build the parts that do not
depend on the source format.
"""

from __future__ import annotations

import os
from collections.abc import Mapping
from pathlib import Path
from typing import TypeVar

import numpy as np
import numpy.typing as npt
import pandas as pd
import yaml
from pydantic import BaseModel, ValidationError

from trackfw.errors import RecordingError

FloatArray = npt.NDArray[np.float64]
IntArray = npt.NDArray[np.int64]
M = TypeVar("M", bound=BaseModel)

#: scale factors to SI of the units a map file may name (value_SI = value * factor)
UNITS: dict[str, float] = {
    "m": 1.0, "cm": 0.01, "mm": 0.001, "km": 1000.0,
    "m/s": 1.0, "km/h": 1.0 / 3.6, "kph": 1.0 / 3.6, "mph": 0.44704, "cm/s": 0.01,
    "rad": 1.0, "deg": np.pi / 180.0,
    "rad/s": 1.0, "deg/s": np.pi / 180.0,
    "s": 1.0, "ms": 1e-3, "us": 1e-6, "ns": 1e-9,
    "1": 1.0,
}


def derivative(t: FloatArray, v: FloatArray) -> FloatArray:
    """dv/dt by central differences (one-sided at the ends, ``numpy.gradient`` on the
    uneven times ``t``); zero for fewer than two samples or a zero time span."""
    t = np.asarray(t, dtype=np.float64)
    v = np.asarray(v, dtype=np.float64)
    if v.size < 2 or not np.all(np.diff(t) > 0):
        if v.size >= 2 and np.all(np.diff(t) >= 0) and t[-1] > t[0]:
            # repeated times: differentiate on the unique times, broadcast back
            tu, idx = np.unique(t, return_inverse=True)
            vu = np.array([v[idx == k].mean() for k in range(tu.size)])
            return derivative(tu, vu)[idx]
        return np.zeros_like(v)
    return np.gradient(v, t)


def per_object_derivative(t: FloatArray, ids: IntArray, v: FloatArray) -> FloatArray:
    """:func:`derivative` of ``v`` along ``t`` within each object of ``ids`` (rows of one
    object in time order; objects interleaved in any order)."""
    out = np.zeros(len(v))
    order = np.lexsort((t, ids))
    ids_o = ids[order]
    bounds = np.flatnonzero(np.r_[True, ids_o[1:] != ids_o[:-1], True])
    for a, b in zip(bounds[:-1], bounds[1:], strict=True):
        rows = order[a:b]
        out[rows] = derivative(t[rows], v[rows])
    return out


def ego_tables(t: FloatArray, east: FloatArray, north: FloatArray, heading: FloatArray, *,
               v_east: FloatArray | None = None, v_north: FloatArray | None = None,
               yaw_rate: FloatArray | None = None,
               speed: FloatArray | None = None) -> tuple[pd.DataFrame, pd.DataFrame]:
    """``ego_rtk`` and ``odometry`` tables from an ego pose track.

    ``heading`` is unwrapped; velocities, yaw rate and speed that are not given are
    derived: ``v_east, v_north`` and ``yaw_rate`` by :func:`derivative`, ``speed`` as the
    velocity along the heading, ``v_east cos(heading) + v_north sin(heading)``.
    """
    heading = np.unwrap(np.asarray(heading, dtype=np.float64))
    ve = derivative(t, east) if v_east is None else np.asarray(v_east, np.float64)
    vn = derivative(t, north) if v_north is None else np.asarray(v_north, np.float64)
    om = derivative(t, heading) if yaw_rate is None else np.asarray(yaw_rate, np.float64)
    s = (ve * np.cos(heading) + vn * np.sin(heading)) if speed is None else np.asarray(
        speed, np.float64)
    ego_rtk = pd.DataFrame({"t": t, "east": east, "north": north, "v_east": ve,
                            "v_north": vn, "heading": heading, "yaw_rate": om})
    odometry = pd.DataFrame({"t": t, "speed": s, "yaw_rate": om})
    return ego_rtk, odometry


def dead_reckoning(t: FloatArray, speed: FloatArray,
                   yaw_rate: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray]:
    """East, north and heading integrated from speed and yaw rate (trapezoidal rule),
    starting at the origin with heading 0."""
    dt = np.diff(t)
    heading = np.r_[0.0, np.cumsum(0.5 * (yaw_rate[1:] + yaw_rate[:-1]) * dt)]
    ve, vn = speed * np.cos(heading), speed * np.sin(heading)
    east = np.r_[0.0, np.cumsum(0.5 * (ve[1:] + ve[:-1]) * dt)]
    north = np.r_[0.0, np.cumsum(0.5 * (vn[1:] + vn[:-1]) * dt)]
    return east, north, heading


def rotate(angle: FloatArray, x: FloatArray, y: FloatArray) -> tuple[FloatArray, FloatArray]:
    """``R(angle) (x, y)``: the counter-clockwise rotation of the vectors by ``angle``."""
    c, s = np.cos(angle), np.sin(angle)
    return c * x - s * y, s * x + c * y


def load_map_file(path: str | os.PathLike[str], model: type[M], keys: str) -> M:
    """A YAML map file validated as ``model``; :class:`~trackfw.errors.RecordingError`
    naming the file and the field (``keys`` lists the top-level keys, for the message of
    a file that is not a mapping)."""
    file = str(path)
    try:
        raw = yaml.safe_load(Path(path).read_text())
    except OSError as err:
        raise RecordingError(file, f"cannot read the map file: {err.strerror or err}") from None
    except yaml.YAMLError as err:
        raise RecordingError(file, f"not YAML: {str(err).splitlines()[0]}") from None
    if not isinstance(raw, Mapping):
        raise RecordingError(file, f"the map file must be a mapping ({keys})")
    try:
        return model(**raw)
    except ValidationError as err:
        e = err.errors()[0]
        where = ".".join(str(x) for x in e["loc"])
        msg = str(e["msg"]).removeprefix("Value error, ")
        got = f" (got {e['input']!r})" if e["type"] != "missing" else ""
        raise RecordingError(file, f"{where}: {msg}{got}") from None
