"""The Udacity lidar/radar fusion log (CarND EKF/UKF projects) as a recording.

The log (``data/udacity/obj_pose-laser-radar-synthetic-input.txt``, MIT licence, see
``data/udacity/README.md``) is tab-separated text, one measurement per line::

    L  x  y                 t_us  x_gt  y_gt  vx_gt  vy_gt  yaw_gt  yawrate_gt
    R  rho  phi  rho_dot    t_us  x_gt  y_gt  vx_gt  vy_gt  yaw_gt  yawrate_gt

Two variants exist: the *current* one above (L lines 10 fields, R lines 11), and an
*earlier* one whose lines end after ``vy_gt`` (L lines 8 fields, R lines 9): no yaw or
yaw-rate ground truth. The variant is taken from the first line; every line must follow it.

Both sensors sit at the origin of a fixed frame. The recording: the ego at rest at the
origin with heading 0 (``ego_rtk`` and ``odometry`` rows at every time of the log, all
zero), so the world frame is the ego frame and every velocity convention is the same;
a ``lidar`` sensor measuring ``[x, y]`` and a ``radar`` measuring
``[range, azimuth, range_rate]``, one frame per line (frame counters per sensor from 0);
the ground truth of each line as ``target_rtk`` of target 0 (``heading`` = ``yaw_gt``,
and the extra column ``yaw_rate``; both absent for the earlier variant). The variant is
kept in ``recording.yaml`` as ``udacity_variant`` (``current`` or ``earlier``). ``t`` is in
seconds from the first timestamp of the
log, ``(t_us - t_us[0]) / 1e6``; the origin is kept in ``recording.yaml`` as
``time_origin_us``. Bearings are kept as logged (three lie slightly outside [-pi, pi]).
"""

from __future__ import annotations

import math
import os
from pathlib import Path
from typing import Literal

import numpy as np
import pandas as pd

from trackfw.errors import RecordingError
from trackfw.recording import Recording, SensorInfo, write_recording

#: columns of :func:`read_udacity`
UDACITY_COLUMNS = ("sensor", "t_us", "t", "x", "y", "range", "azimuth", "range_rate", "x_gt",
                   "y_gt", "vx_gt", "vy_gt", "yaw_gt", "yawrate_gt")
_GT = ("x_gt", "y_gt", "vx_gt", "vy_gt", "yaw_gt", "yawrate_gt")
#: the ground-truth fields of each variant (``read_udacity(...).attrs["variant"]``)
VARIANTS = {"current": _GT, "earlier": _GT[:4]}
_LAYOUT = {"L": ("lidar", ("x", "y")), "R": ("radar", ("range", "azimuth", "range_rate"))}
_MAX_RANGE_M = 1000.0


def read_udacity(path: str | os.PathLike[str]) -> pd.DataFrame:
    """The log as a table, one row per line, columns :data:`UDACITY_COLUMNS`.

    ``sensor`` is ``lidar`` or ``radar``; the measurement columns the line does not
    have are NaN, and so are ``yaw_gt`` and ``yawrate_gt`` in the earlier variant.
    ``attrs["variant"]`` says which variant the file is (``current`` or ``earlier``,
    :data:`VARIANTS`; decided by the first line). Raises
    :class:`~trackfw.errors.RecordingError` naming the file and the line (1-based) for an
    unknown sensor letter, a wrong number of fields (or a line of another variant than the
    first line's), a
    non-numeric or non-finite value, or a timestamp going backwards.
    """
    file = str(path)
    try:
        text = Path(path).read_text()
    except OSError as err:
        raise RecordingError(file, f"cannot read the Udacity log: {err.strerror or err}") from None
    rows: list[dict[str, object]] = []
    last_t: int | None = None
    variant: str | None = None
    for n, line in enumerate(text.splitlines(), start=1):
        if not line.strip():
            continue
        fields = line.split()
        letter = fields[0]
        if letter not in _LAYOUT:
            raise RecordingError(file, f"line {n}: unknown sensor {letter!r} (expected L for "
                                       f"lidar or R for radar)")
        sensor, measured = _LAYOUT[letter]
        sizes = {v: 1 + len(measured) + 1 + len(gt) for v, gt in VARIANTS.items()}
        found = next((v for v, size in sizes.items() if len(fields) == size), None)
        if variant is None and found is not None:
            variant = found
        if found is None or found != variant:
            want = (f"{sizes[variant]} ({variant} variant, as line 1)" if variant
                    else " or ".join(f"{k} ({v} variant)" for v, k in sizes.items()))
            raise RecordingError(file, f"line {n}: {letter} line has {len(fields)} fields, "
                                       f"expected {want}")
        gt_names = VARIANTS[variant]
        try:
            t_us = int(fields[1 + len(measured)])
        except ValueError:
            raise RecordingError(file, f"line {n}: timestamp {fields[1 + len(measured)]!r} is "
                                       f"not an integer number of microseconds") from None
        values = fields[1:1 + len(measured)] + fields[2 + len(measured):]
        names = measured + gt_names
        row: dict[str, object] = {"sensor": sensor, "t_us": t_us}
        for name, v in zip(names, values, strict=True):
            try:
                f = float(v)
            except ValueError:
                raise RecordingError(file, f"line {n}: {name} {v!r} is not a number") from None
            if not math.isfinite(f):
                raise RecordingError(file, f"line {n}: {name} is {v}, expected a finite number")
            row[name] = f
        if last_t is not None and t_us < last_t:
            raise RecordingError(file, f"line {n}: timestamp {t_us} goes back in time (after "
                                       f"{last_t})")
        last_t = t_us
        rows.append(row)
    if not rows:
        raise RecordingError(file, "the Udacity log has no measurement line")
    df = pd.DataFrame(rows)
    df["t"] = (df["t_us"] - df["t_us"].iloc[0]) / 1e6
    for c in UDACITY_COLUMNS:
        if c not in df:
            df[c] = np.nan
    out = df[list(UDACITY_COLUMNS)].astype({"t_us": "int64"})
    out.attrs["variant"] = variant
    return out


def udacity_recording(path: str | os.PathLike[str], name: str | None = None) -> Recording:
    """The log at ``path`` as an in-memory :class:`~trackfw.recording.Recording` (see the
    module docstring for the mapping)."""
    log = read_udacity(path)
    t = log["t"].to_numpy()
    sensors: dict[str, SensorInfo] = {}
    for sensor, measured in _LAYOUT.values():
        if (log["sensor"] == sensor).any():
            sensors[sensor] = SensorInfo(kind=sensor, rate_hz=_rate_hz(log, sensor),  # type: ignore[arg-type]
                                         fov_deg=(-180.0, 180.0), max_range_m=_MAX_RANGE_M,
                                         measures=measured)
    frame = log.groupby("sensor").cumcount().to_numpy()
    frames = pd.DataFrame({"t": t, "sensor": log["sensor"], "frame": frame})
    detections = pd.DataFrame({"t": t, "sensor": log["sensor"], "frame": frame,
                               **{c: log[c] for c in ("x", "y", "range", "azimuth",
                                                      "range_rate")}})
    zeros = np.zeros(len(log))
    ego_rtk = pd.DataFrame({"t": t, "east": zeros, "north": zeros, "v_east": zeros,
                            "v_north": zeros, "heading": zeros, "yaw_rate": zeros})
    odometry = pd.DataFrame({"t": t, "speed": zeros, "yaw_rate": zeros})
    variant = log.attrs["variant"]
    target_rtk = pd.DataFrame({"t": t, "target_id": np.zeros(len(log), dtype=np.int64),
                               "east": log["x_gt"], "north": log["y_gt"],
                               "v_east": log["vx_gt"], "v_north": log["vy_gt"]})
    if variant == "current":
        target_rtk["heading"] = log["yaw_gt"]
        target_rtk["yaw_rate"] = log["yawrate_gt"]
    return Recording(
        name=name or Path(path).stem,
        description="Udacity CarND lidar/radar fusion log (simulated, one target, sensors "
                    "at rest at the origin); converted by trackfw-convert udacity",
        sensors=sensors, ego_rtk=ego_rtk, odometry=odometry, detections=detections,
        frames=frames, target_rtk=target_rtk,
        extra_metadata={"time_origin_us": int(log["t_us"].iloc[0]), "udacity_variant": variant,
                        "source": "github.com/udacity/CarND-Extended-Kalman-Filter-Project, "
                                  "data/obj_pose-laser-radar-synthetic-input.txt (MIT)"},
    )


def _rate_hz(log: pd.DataFrame, sensor: str) -> float:
    """The sensor's mean frame rate (1 Hz for a single frame)."""
    t = log.loc[log["sensor"] == sensor, "t"].to_numpy()
    if len(t) < 2 or t[-1] <= t[0]:
        return 1.0
    return float((len(t) - 1) / (t[-1] - t[0]))


def convert_udacity(path: str | os.PathLike[str], out_dir: str | os.PathLike[str],
                    format: Literal["parquet", "csv"] = "parquet", *, overwrite: bool = False,
                    name: str | None = None) -> Path:
    """Convert the log at ``path`` into the recording directory ``out_dir``.

    Validated and written atomically by :func:`trackfw.recording.write_recording`;
    returns the written directory. Raises :class:`~trackfw.errors.RecordingError` for a
    bad log or an existing non-empty ``out_dir`` without ``overwrite``.
    """
    return write_recording(udacity_recording(path, name), out_dir, format, overwrite=overwrite)
