"""The format's rules for each table, and the validation of a whole recording.

:func:`validate_tables` checks every table against the metadata (docs/recording.md,
"Tables" and "Validation") and returns them type-normalised; the loader
(:func:`trackfw.recording.load_recording`) and :func:`validate_recording` (an
in-memory recording, before it is written) share it, so both report a failure the same
way.

Nothing is sorted or repaired silently; the only normalisations are of types: numeric
columns become float64, ``frame``, ``target_id`` and ``object_id`` become int64 (an
empty ``object_id`` becomes -1), ``sensor`` becomes str, a missing ``target_id`` column
is added filled with 0.

Beyond the spec's wording, two readings of "time" are enforced: a declared sensor must
have at least one frame, and in ``ego_rtk``, ``odometry`` and each target of
``target_rtk`` two rows at the same ``t`` must be identical samples (a second,
different sample at one instant makes the interpolated track jump). Equal ``t`` is
normal elsewhere: many detections share their frame's ``t``, several sensors' frames
may share a ``t``; a (sensor, frame) pair is listed once in ``frames``.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
from numpy.typing import NDArray

from trackfw.physical import (
    MAX_POSITION_M,
    MAX_RANGE_M,
    MAX_SPEED_MPS,
    MAX_TIME_S,
    MAX_YAW_RATE_RPS,
)
from trackfw.recording.columns import (
    DroppedRows,
    Table,
    first_true,
    nonfinite,
    show,
)
from trackfw.recording.model import MEASUREMENT_COLUMNS, Recording, SensorInfo, TargetInfo
from trackfw.recording.schema import (
    METADATA_FILE,
    TABLES,
    Metadata,
    OnInvalidRows,
    TableFormat,
    metadata_dict,
    parse_metadata,
)

__all__ = ["build_recording", "validate_recording", "validate_tables"]

#: The numerical guards (:mod:`trackfw.physical`): column -> (limit, unit).
LIMITS: dict[str, tuple[float, str]] = {
    "t": (MAX_TIME_S, "s"), "east": (MAX_POSITION_M, "m"), "north": (MAX_POSITION_M, "m"),
    "v_east": (MAX_SPEED_MPS, "m/s"), "v_north": (MAX_SPEED_MPS, "m/s"),
    "speed": (MAX_SPEED_MPS, "m/s"), "yaw_rate": (MAX_YAW_RATE_RPS, "rad/s"),
    "x": (MAX_RANGE_M, "m"), "y": (MAX_RANGE_M, "m"), "range": (MAX_RANGE_M, "m"),
    "vx": (MAX_SPEED_MPS, "m/s"), "vy": (MAX_SPEED_MPS, "m/s"),
    "range_rate": (MAX_SPEED_MPS, "m/s"),
}


def _guard(tab: Table, cols: tuple[str, ...] | list[str]) -> None:
    """The physical limits of the columns ``cols`` that have one (and are present)."""
    for col in cols:
        if col in LIMITS and col in tab.df.columns:
            tab.bounded(col, *LIMITS[col])


def _validate_ego_rtk(tab: Table) -> pd.DataFrame:
    cols = ("t", "east", "north", "v_east", "v_north", "heading")
    tab.require_columns(cols)
    for col in cols:
        tab.to_float(col)
        tab.finite(col)
    if "yaw_rate" in tab.df.columns:
        tab.to_float("yaw_rate")
        if not np.isnan(tab.col("yaw_rate").astype(np.float64)).all():
            # an entirely empty optional column counts as absent
            tab.finite("yaw_rate", " (yaw_rate is optional, but when given it must be given "
                                   "in every row)")
    _guard(tab, (*cols, "yaw_rate"))
    tab.sorted_t()
    tab.require_rows()
    return tab.df


def _validate_target_rtk(tab: Table, targets: Mapping[int, TargetInfo]) -> pd.DataFrame:
    cols = ("t", "east", "north", "v_east", "v_north")
    tab.require_columns(cols)
    for col in cols:
        tab.to_float(col)
        tab.finite(col)
    if "target_id" in tab.df.columns:
        tab.to_int("target_id")
    else:
        tab.df["target_id"] = np.zeros(len(tab), dtype=np.int64)
    _guard(tab, cols)
    has_heading = "heading" in tab.df.columns
    if has_heading:
        tab.to_float("heading")
        heading = tab.col("heading").astype(np.float64)
        tab.reject(np.isinf(heading), "heading", "infinite value in column 'heading'",
                   lambda i: f"infinite value ({heading[i]})")
    for target, info in sorted(targets.items()):
        if info.reference_offset_m == (0.0, 0.0):
            continue
        tid = tab.col("target_id")
        if not (tid == target).any():
            continue
        why = (f"target {target} has a non-zero reference_offset_m "
               f"{list(info.reference_offset_m)} in recording.yaml, which needs its heading")
        if not has_heading:
            tab.fail(f"missing column: {why}", column="heading")
        tab.finite("heading", f" ({why})", rows=tid == target,
                   reason=f"empty heading of target {target}, which has a reference offset")
    tab.sorted_t()
    return tab.df


def _validate_odometry(tab: Table) -> pd.DataFrame:
    cols = ("t", "speed", "yaw_rate")
    tab.require_columns(cols)
    for col in cols:
        tab.to_float(col)
        tab.finite(col)
    _guard(tab, cols)
    tab.sorted_t()
    tab.require_rows()
    tab.require_rows()
    return tab.df


def _validate_frames(tab: Table, sensors: Mapping[str, SensorInfo]) -> pd.DataFrame:
    tab.require_columns(("t", "sensor", "frame"))
    tab.to_float("t")
    tab.finite("t")
    _guard(tab, ("t",))
    tab.to_text("sensor")
    tab.to_int("frame")
    tab.sorted_t()
    tab.require_rows()
    tab.declared_sensor(sensors)
    sensor, frame = tab.col("sensor"), tab.col("frame")
    dup = pd.MultiIndex.from_arrays([sensor, frame]).duplicated()
    tab.reject(np.asarray(dup, dtype=bool), "frame", "a (sensor, frame) pair already listed",
               lambda i: f"frame {frame[i]} of sensor {show(sensor[i])} appears twice (one row "
                         "per frame)")
    tab.require_rows()
    present = set(tab.col("sensor").tolist())
    for name in sensors:
        if name not in present:
            after = (f" (after dropping {tab.n_dropped} invalid rows)" if tab.n_dropped else "")
            tab.fail(f"sensor '{name}' is declared in recording.yaml but has no frame{after}; "
                     "a sensor that emitted nothing must not be declared (its metrics would "
                     "be silently missing)", column="sensor")
    return tab.df


def _validate_detections(tab: Table, sensors: Mapping[str, SensorInfo],
                         frames: pd.DataFrame, frames_file: str) -> pd.DataFrame:
    tab.require_columns(("t", "sensor", "frame"))
    tab.to_float("t")
    tab.finite("t")
    tab.to_text("sensor")
    tab.to_int("frame")
    measured = [col for col in MEASUREMENT_COLUMNS if col in tab.df.columns]
    for col in measured:
        tab.to_float(col)
    _guard(tab, ["t", *measured])
    if "object_id" in tab.df.columns:
        tab.to_int("object_id", fill=-1)
    if not tab.drop:
        tab.sorted_t()  # when dropping, after the frame checks, which drop most such rows
    tab.declared_sensor(sensors)

    # The measurement columns of each sensor that has rows must exist and be finite there.
    sensor = tab.col("sensor")
    for name, info in sensors.items():
        if (sensor == name).any():
            for col in info.measures:
                if col not in measured:
                    tab.fail(f"missing required column: sensor '{name}' measures "
                             f"{list(info.measures)}", column=col)
    def nan_message(v: NDArray[np.float64], sensor: NDArray[Any]) -> Callable[[int], str]:
        return lambda i: (f"{nonfinite(v[i])} value in a required numeric column (sensor "
                          f"{show(sensor[i])} measures {list(sensors[str(sensor[i])].measures)})")

    first_bad: tuple[int, int, str] | None = None  # (row, position in measures, column)
    for col in measured:
        needs = np.isin(sensor, [n for n, info in sensors.items() if col in info.measures])
        v = tab.col(col).astype(np.float64)
        mask = needs & ~np.isfinite(v)
        if tab.drop:
            tab.reject(mask, col, f"empty (NaN) or infinite value in measured column '{col}'",
                       nan_message(v, sensor))
            sensor = tab.col("sensor")
            continue
        bad = first_true(mask)
        if bad is not None:
            key = (bad, sensors[str(sensor[bad])].measures.index(col), col)
            first_bad = key if first_bad is None else min(first_bad, key)
    if first_bad is not None:
        bad, _, col = first_bad
        tab.fail(nan_message(tab.col(col).astype(np.float64), sensor)(bad), column=col, pos=bad)

    if len(tab) == 0:
        return tab.df
    # Every (sensor, frame) pair is a frame of the frames table, with that frame's t.
    frame_index = pd.MultiIndex.from_arrays(
        [frames["sensor"].to_numpy(dtype=object), frames["frame"].to_numpy()])
    frames_name = Path(frames_file).name

    def positions() -> tuple[NDArray[Any], NDArray[Any], NDArray[np.float64], NDArray[np.int64]]:
        s, f = tab.col("sensor"), tab.col("frame")
        pos = frame_index.get_indexer(pd.MultiIndex.from_arrays([s, f]))
        return s, f, tab.col("t").astype(np.float64), np.asarray(pos, dtype=np.int64)

    sensor, frame, t, pos = positions()
    tab.reject(pos < 0, "frame", f"(sensor, frame) pair missing from {frames_name}",
               lambda i: f"frame {frame[i]} of sensor {show(sensor[i])} is missing from "
                         f"{frames_name}")
    if tab.drop:
        sensor, frame, t, pos = positions()
    if not tab.drop:  # when dropping, frames.t alone decides which rows are wrong
        first_t = pd.Series(t).groupby(pos, sort=False).transform("first").to_numpy()
        tab.reject(first_t != t, "t", "",
                   lambda i: f"rows of frame {frame[i]} of sensor {show(sensor[i])} have "
                             f"different t ({show(t[i])} here, {show(first_t[i])} in the "
                             "frame's first row)")
    frame_t = frames["t"].to_numpy(dtype=np.float64)[pos]
    tab.reject(frame_t != t, "t", f"t differs from the t of its frame in {frames_name}",
               lambda i: f"t = {show(t[i])} differs from t = {show(frame_t[i])} of frame "
                         f"{frame[i]} of sensor {show(sensor[i])} in {frames_name} "
                         f"(row {int(pos[i])})")
    if tab.drop:
        tab.sorted_t()
    return tab.df


def validate_tables(meta: Metadata, tables: Mapping[str, pd.DataFrame | None],
                     files: Mapping[str, str], policy: OnInvalidRows = "error",
                     dropped: list[DroppedRows] | None = None) -> dict[str, pd.DataFrame | None]:
    """Check every table against the metadata; return the type-normalised tables.

    With ``policy="drop"`` the invalid rows are dropped and listed in ``dropped``.
    """
    if dropped is None:
        dropped = []

    def table(name: str) -> Table:
        df = tables[name]
        assert df is not None
        return Table(df, files[name], policy, dropped)

    out: dict[str, pd.DataFrame | None] = {}
    out["ego_rtk"] = _validate_ego_rtk(table("ego_rtk"))
    out["target_rtk"] = (None if tables.get("target_rtk") is None
                         else _validate_target_rtk(table("target_rtk"), meta.targets))
    out["odometry"] = _validate_odometry(table("odometry"))
    frames = _validate_frames(table("frames"), meta.sensors)
    out["frames"] = frames
    out["detections"] = _validate_detections(table("detections"), meta.sensors, frames,
                                             files["frames"])
    return out


def build_recording(meta: Metadata, tables: Mapping[str, pd.DataFrame | None],
                    path: Path | None) -> Recording:
    """The :class:`Recording` of validated metadata and tables."""
    ego, odo, det, frm = (tables[k] for k in ("ego_rtk", "odometry", "detections", "frames"))
    assert ego is not None and odo is not None and det is not None and frm is not None
    return Recording(name=meta.name, sensors=dict(meta.sensors), ego_rtk=ego, odometry=odo,
                     detections=det, frames=frm, target_rtk=tables.get("target_rtk"),
                     description=meta.description, rtk_antenna_m=meta.rtk_antenna_m,
                     targets=dict(meta.targets), path=path, extra_metadata=dict(meta.extra))


def validate_recording(recording: Recording, format: TableFormat = "parquet") -> Recording:
    """Run the loader's checks on an in-memory recording.

    Parameters
    ----------
    recording : Recording
        A recording built in memory (by a simulator or a converter).
    format : {"parquet", "csv"}
        Only used to name the files in error messages (``detections.parquet``).

    Returns
    -------
    Recording
        A new recording with the tables type-normalised as :func:`load_recording`
        returns them.

    Raises
    ------
    RecordingError
        On the first failure, exactly as :func:`load_recording` would report it.
    """
    files = {t: f"{t}.{format}" for t in TABLES}
    meta = parse_metadata(metadata_dict(recording), METADATA_FILE)
    tables: dict[str, pd.DataFrame | None] = {
        "ego_rtk": recording.ego_rtk, "target_rtk": recording.target_rtk,
        "odometry": recording.odometry, "detections": recording.detections,
        "frames": recording.frames}
    checked = validate_tables(meta, tables, files)
    return build_recording(meta, checked, path=recording.path)
