"""Wide object-list CSV exports (CAN loggers) as a recording.

A CAN logger writes one row per bus cycle and each object slot of the sensor's list in
its own columns, e.g. ``aObject[17].Kinematic.fDistX``. A *map file* (YAML) says how to
read such a table::

    time: {column: tTimestamp, unit: us}          # the time column and its unit
    slots: 'aObject\\[(\\d+)\\]\\.'                  # regex; group 1 is the slot index
    fields:                                       # a column template per field ({slot})
      x:  {column: 'aObject[{slot}].Kinematic.fDistX', unit: m}
      y:  {column: 'aObject[{slot}].Kinematic.fDistY', unit: m, sign: -1}   # y to the right
      vx: {column: 'aObject[{slot}].Kinematic.fVrelX', unit: km/h}
      vy: {column: 'aObject[{slot}].Kinematic.fVrelY', unit: km/h}
    extra:                                        # optional: more columns kept per object
      exist_prob: {column: 'aObject[{slot}].Attributes.fProbOfExist'}
    empty:                                        # the rule for an empty slot (optional)
      column: 'aObject[{slot}].General.eMaintenanceState'
      values: [0]                                 # an empty slot has one of these values
    sensor: {name: radar, kind: radar, rate_hz: 15.0, fov_deg: [-60, 60],
             max_range_m: 250.0, velocity: relative}
    odometry:                                     # optional: the ego's CAN speed, yaw rate
      speed: {column: fEgoSpeed, unit: km/h}
      yaw_rate: {column: fEgoYawRate, unit: deg/s}

Values are converted as ``value * unit * sign`` (:data:`trackfw.convert.common.UNITS`).
A slot is empty when its ``empty`` column holds one of ``values``, or when any of its
``fields`` is empty (NaN) in that row; an empty slot emits no detection. ``measures``
are the keys of ``fields`` among ``x, y, vx, vy`` (or ``range, azimuth, range_rate``).
Each row of the table is one sensor frame (empty frames included), ``t`` is the time
column in seconds from its first value, and the slot index is kept as ``object_id``.

Without ``odometry``, the ego is taken at rest at the origin; with it, ``odometry`` holds
the CAN speed and yaw rate and ``ego_rtk`` is their dead reckoning from the origin
(no RTK in such a log: the recording has no ``target_rtk``, so it can be tracked, not
scored). The shipped map for the Continental ARS object-list export is
``trackfw/convert/maps/ars_objectlist.yaml`` (``--map ars``).
"""

from __future__ import annotations

import os
import re
from pathlib import Path
from typing import Literal

import numpy as np
import pandas as pd
from pydantic import BaseModel, ConfigDict, Field, field_validator

from trackfw.convert.common import UNITS, dead_reckoning, ego_tables, load_map_file
from trackfw.errors import RecordingError
from trackfw.recording import (
    CARTESIAN_COLUMNS,
    POLAR_COLUMNS,
    Recording,
    SensorInfo,
    write_recording,
)

MAPS_DIR = Path(__file__).parent / "maps"
#: shipped map files, by the short name ``--map`` accepts
SHIPPED_MAPS = {"ars": MAPS_DIR / "ars_objectlist.yaml"}


class _Strict(BaseModel):
    model_config = ConfigDict(frozen=True, extra="forbid")


class ColumnSpec(_Strict):
    """One column (a template with ``{slot}`` for a per-slot field) and its conversion."""

    column: str
    unit: str = "1"
    sign: Literal[1, -1] = 1

    @field_validator("unit")
    @classmethod
    def _unit(cls, v: str) -> str:
        if v not in UNITS:
            raise ValueError(f"unknown unit {v!r} (known: {', '.join(UNITS)})")
        return v

    @property
    def factor(self) -> float:
        return UNITS[self.unit] * self.sign


class EmptyRule(_Strict):
    """An empty slot: its ``column`` holds one of ``values``."""

    column: str
    values: list[float] = Field(min_length=1)


class OdometrySpec(_Strict):
    speed: ColumnSpec
    yaw_rate: ColumnSpec


class SensorSpec(_Strict):
    name: str = "radar"
    kind: Literal["lidar", "radar", "camera", "other"] = "radar"
    rate_hz: float = Field(gt=0)
    fov_deg: tuple[float, float]
    max_range_m: float = Field(gt=0)
    velocity: Literal["relative_rate", "relative", "over_ground"] = "relative"


class ObjectListMap(_Strict):
    """A map file (see the module docstring)."""

    time: ColumnSpec
    slots: str
    fields: dict[str, ColumnSpec]
    extra: dict[str, ColumnSpec] = Field(default_factory=dict)
    empty: EmptyRule | None = None
    sensor: SensorSpec
    odometry: OdometrySpec | None = None

    @field_validator("slots")
    @classmethod
    def _regex(cls, v: str) -> str:
        try:
            rx = re.compile(v)
        except re.error as err:
            raise ValueError(f"not a regular expression: {err}") from None
        if rx.groups < 1:
            raise ValueError("needs a group for the slot index, e.g. 'aObject\\[(\\d+)\\]'")
        return v

    @field_validator("fields")
    @classmethod
    def _fields(cls, v: dict[str, ColumnSpec]) -> dict[str, ColumnSpec]:
        names = set(v)
        if not (names <= set(CARTESIAN_COLUMNS) or names <= set(POLAR_COLUMNS)) or not names:
            raise ValueError(f"keys must be a non-empty subset of {list(CARTESIAN_COLUMNS)} or "
                             f"of {list(POLAR_COLUMNS)}, got {sorted(names)}")
        for name, spec in v.items():
            if "{slot}" not in spec.column:
                raise ValueError(f"{name}.column {spec.column!r} has no {{slot}}")
        return v

    @property
    def measures(self) -> tuple[str, ...]:
        order = CARTESIAN_COLUMNS if set(self.fields) <= set(CARTESIAN_COLUMNS) else POLAR_COLUMNS
        return tuple(c for c in order if c in self.fields)


def load_map(path: str | os.PathLike[str]) -> ObjectListMap:
    """Read and validate a map file (or a shipped map by name, :data:`SHIPPED_MAPS`)."""
    return load_map_file(SHIPPED_MAPS.get(str(path), Path(path)), ObjectListMap,
                         "time, slots, fields, sensor")


def _numeric(df: pd.DataFrame, column: str, file: str) -> np.ndarray:
    values = pd.to_numeric(df[column], errors="coerce").to_numpy(np.float64)
    bad = np.flatnonzero(np.isnan(values) & df[column].notna().to_numpy())
    if bad.size:
        raise RecordingError(file, f"value {df[column].iloc[bad[0]]!r} is not a number",
                             column=column, row=int(bad[0]))
    return values


def objectlist_recording(path: str | os.PathLike[str], map_file: str | os.PathLike[str], *,
                         name: str | None = None) -> Recording:
    """The export at ``path`` read with the map ``map_file`` (see the module docstring).

    Raises :class:`~trackfw.errors.RecordingError` naming the file and the column for a
    slot pattern that matches no column, a field template missing for a slot, a
    non-numeric value (with its row), a time column going backwards, or a bad map file.
    """
    spec = load_map(map_file)
    file = str(path)
    try:
        df = pd.read_csv(path, low_memory=False)
    except (OSError, pd.errors.ParserError, pd.errors.EmptyDataError, UnicodeDecodeError) as err:
        raise RecordingError(file, f"cannot read the CSV export: {err}") from None
    columns = [str(c) for c in df.columns]
    if spec.time.column not in df:
        raise RecordingError(file, f"no time column {spec.time.column!r} (map "
                                   f"{map_file}: time.column)")
    rx = re.compile(spec.slots)
    slots = sorted({int(m.group(1)) for c in columns if (m := rx.search(c))})
    if not slots:
        raise RecordingError(file, f"the slot pattern '{spec.slots}' (map {map_file}: slots) "
                                   f"matches no column; columns start "
                                   f"{', '.join(repr(c) for c in columns[:4])}")
    if not len(df):
        raise RecordingError(file, "the export has no row")
    t_raw = _numeric(df, spec.time.column, file)
    if np.isnan(t_raw).any():
        row = int(np.flatnonzero(np.isnan(t_raw))[0])
        raise RecordingError(file, "empty time value", column=spec.time.column, row=row)
    if (np.diff(t_raw) < 0).any():
        row = int(np.flatnonzero(np.diff(t_raw) < 0)[0]) + 1
        raise RecordingError(file, "the time goes backwards", column=spec.time.column, row=row)
    t = (t_raw - t_raw[0]) * spec.time.factor   # the difference first: exact for us epochs
    n = len(df)

    parts: list[pd.DataFrame] = []
    for slot in slots:
        values: dict[str, np.ndarray] = {}
        for key, col in {**spec.fields, **spec.extra}.items():
            column = col.column.replace("{slot}", str(slot))
            if column not in df:
                group = "fields" if key in spec.fields else "extra"
                raise RecordingError(file, f"slot {slot} has no column {column!r} (map "
                                           f"{map_file}: {group}.{key}.column)")
            values[key] = _numeric(df, column, file) * col.factor
        present = np.ones(n, bool)
        for key in spec.fields:
            present &= ~np.isnan(values[key])
        if spec.empty is not None:
            column = spec.empty.column.replace("{slot}", str(slot))
            if column not in df:
                raise RecordingError(file, f"slot {slot} has no column {column!r} (map "
                                           f"{map_file}: empty.column)")
            present &= ~np.isin(_numeric(df, column, file), spec.empty.values)
        rows = np.flatnonzero(present)
        parts.append(pd.DataFrame({"row": rows, "object_id": slot,
                                   **{k: v[rows] for k, v in values.items()}}))
    det = pd.concat(parts, ignore_index=True).sort_values(["row", "object_id"],
                                                          kind="stable")
    sensor = spec.sensor.name
    detections = pd.DataFrame({"t": t[det["row"].to_numpy()], "sensor": sensor,
                               "frame": det["row"].to_numpy(np.int64),
                               **{c: det[c].to_numpy() for c in spec.measures},
                               "object_id": det["object_id"].to_numpy(np.int64),
                               **{c: det[c].to_numpy() for c in spec.extra}})
    frames = pd.DataFrame({"t": t, "sensor": sensor, "frame": np.arange(n, dtype=np.int64)})
    if spec.odometry is not None:
        speed = _numeric(df, spec.odometry.speed.column, file) * spec.odometry.speed.factor \
            if spec.odometry.speed.column in df else None
        yaw = _numeric(df, spec.odometry.yaw_rate.column, file) * spec.odometry.yaw_rate.factor \
            if spec.odometry.yaw_rate.column in df else None
        for c, v in ((spec.odometry.speed.column, speed), (spec.odometry.yaw_rate.column, yaw)):
            if v is None:
                raise RecordingError(file, f"no odometry column {c!r} (map {map_file}: odometry)")
            if np.isnan(v).any():
                raise RecordingError(file, "empty odometry value", column=c,
                                     row=int(np.flatnonzero(np.isnan(v))[0]))
        assert speed is not None and yaw is not None
        east, north, heading = dead_reckoning(t, speed, yaw)
        ego_rtk, odometry = ego_tables(t, east, north, heading, yaw_rate=yaw, speed=speed)
        motion = "ego motion dead-reckoned from the CAN speed and yaw rate"
    else:
        z = np.zeros(n)
        ego_rtk, odometry = ego_tables(t, z, z, z, v_east=z, v_north=z, yaw_rate=z, speed=z)
        motion = "no ego motion in the export: the ego at rest"
    s = spec.sensor
    info = SensorInfo(kind=s.kind, rate_hz=s.rate_hz, fov_deg=s.fov_deg,
                      max_range_m=s.max_range_m, measures=spec.measures, velocity=s.velocity)
    return Recording(
        name=name or Path(path).stem,
        description=f"object-list export {Path(path).name}, {len(slots)} slots; {motion}; "
                    f"converted by trackfw-convert objectlist",
        sensors={sensor: info}, ego_rtk=ego_rtk, odometry=odometry, detections=detections,
        frames=frames, target_rtk=None,
        extra_metadata={"time_origin_s": float(t_raw[0]) * spec.time.factor,
                        "map": str(map_file)})


def convert_objectlist(path: str | os.PathLike[str], out_dir: str | os.PathLike[str],
                       map_file: str | os.PathLike[str],
                       format: Literal["parquet", "csv"] = "parquet", *,
                       overwrite: bool = False, name: str | None = None) -> Path:
    """:func:`objectlist_recording` written to ``out_dir`` (validated, atomic)."""
    return write_recording(objectlist_recording(path, map_file, name=name), out_dir, format,
                           overwrite=overwrite)
