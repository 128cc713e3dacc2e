"""Recording faults: what a sensor or the CAN bus with a fault would have recorded.

Each is a :class:`~trackfw.faults.base.RecordingFault`: ``apply(recording, rng)``
returns a valid copy (docs/recording.md) and leaves its input alone; the copy's
``extra_metadata["faults"]`` gains a description of the fault, so a faulted recording
that is written documents its faults. Times are counted from the recording's first
frame (``start_s``, ``at_s``), so one config fits every drive.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pandas as pd
from pydantic import Field

from trackfw.errors import ConfigError
from trackfw.faults.base import RecordingFault, after_first_frame, check_sensor, with_fault
from trackfw.recording import Recording, from_relative_rate, odometry_at

__all__ = ["ClockOffset", "ClutterBurst", "OdometryGap", "SensorBlackout"]


class SensorBlackout(RecordingFault):
    """The sensor keeps emitting frames but reports no object for ``duration_s``.

    Parameters
    ----------
    sensor : str
        The sensor that goes blind.
    start_s : float
        Start of the blackout, s after the recording's first frame, >= 0.
    duration_s : float
        Length of the blackout, s, > 0.

    Notes
    -----
    ``apply`` returns a copy whose ``detections`` lack that sensor's rows in the
    interval; its ``frames`` are unchanged (the frames arrive, empty). It raises
    :class:`~trackfw.errors.ConfigError` on an unknown sensor or a start after the end
    of the recording.
    """

    sensor: str
    start_s: float = Field(ge=0.0, allow_inf_nan=False)
    duration_s: float = Field(gt=0.0, allow_inf_nan=False)

    def apply(self, recording: Recording, rng: np.random.Generator) -> Recording:
        check_sensor(recording, self.sensor, "sensor_blackout")
        t0 = after_first_frame(recording, self.start_s, "start_s")
        det = recording.detections
        t = det["t"].to_numpy(dtype=np.float64)
        gone = ((det["sensor"].astype(str).to_numpy() == self.sensor) & (t >= t0)
                & (t < t0 + self.duration_s))
        fault = {"kind": "sensor_blackout", "sensor": self.sensor, "t0": float(t0),
                 "duration_s": float(self.duration_s), "rows_removed": int(gone.sum())}
        return with_fault(recording, fault, detections=det[~gone].reset_index(drop=True))


class OdometryGap(RecordingFault):
    """The CAN odometry is missing for ``duration_s``.

    The samples are removed; a frame in the gap then gets the last sample before the
    gap (the format's rule, :func:`trackfw.recording.odometry_at`), which is what an
    on-line tracker has: a speed and yaw rate held for the length of the gap.

    Parameters
    ----------
    start_s : float
        Start of the gap, s after the recording's first frame, >= 0.
    duration_s : float
        Length of the gap, s, > 0.

    Notes
    -----
    ``apply`` raises :class:`~trackfw.errors.ConfigError` on a gap that would remove
    every sample (the format needs at least one) or a start after the end.
    """

    start_s: float = Field(ge=0.0, allow_inf_nan=False)
    duration_s: float = Field(gt=0.0, allow_inf_nan=False)

    def apply(self, recording: Recording, rng: np.random.Generator) -> Recording:
        t0 = after_first_frame(recording, self.start_s, "start_s")
        odo = recording.odometry
        t = odo["t"].to_numpy(dtype=np.float64)
        gone = (t >= t0) & (t < t0 + self.duration_s)
        if gone.all():
            raise ConfigError(f"odometry_gap: [{t0}, {t0 + self.duration_s}) s removes every "
                              f"odometry sample of '{recording.name}'; the format needs at "
                              "least one")
        fault = {"kind": "odometry_gap", "t0": float(t0), "duration_s": float(self.duration_s),
                 "rows_removed": int(gone.sum())}
        return with_fault(recording, fault, odometry=odo[~gone].reset_index(drop=True))


class ClockOffset(RecordingFault):
    """One sensor's clock runs ``offset_s`` ahead of the others (behind if negative).

    Every frame and detection of ``sensor`` is time-stamped ``t + offset_s``; the
    measurements themselves are those of the true time ``t``. The ``frames`` and
    ``detections`` tables are re-sorted by ``t`` (stable), as the format demands.

    Parameters
    ----------
    sensor : str
        The sensor whose clock is off.
    offset_s : float
        The clock's error, s (finite).
    """

    sensor: str
    offset_s: float = Field(allow_inf_nan=False)

    def apply(self, recording: Recording, rng: np.random.Generator) -> Recording:
        check_sensor(recording, self.sensor, "clock_offset")
        fault = {"kind": "clock_offset", "sensor": self.sensor, "offset_s": float(self.offset_s)}
        return with_fault(recording, fault,
                          frames=_shifted(recording.frames, self.sensor, self.offset_s),
                          detections=_shifted(recording.detections, self.sensor, self.offset_s))


def _shifted(df: pd.DataFrame, sensor: str, offset_s: float) -> pd.DataFrame:
    """``df`` with the ``t`` of ``sensor``'s rows shifted, re-sorted by ``t`` (stable)."""
    t = df["t"].to_numpy(dtype=np.float64).copy()
    t[df["sensor"].astype(str).to_numpy() == sensor] += offset_s
    out = df.copy()
    out["t"] = t
    order = np.argsort(out["t"].to_numpy(dtype=np.float64), kind="stable")
    return out.iloc[order].reset_index(drop=True)


class ClutterBurst(RecordingFault):
    """One frame of ``sensor`` (its first at or after ``at_s``) gets ``n_objects`` false
    objects.

    The false objects are uniform over the sensor's coverage (azimuth uniform in
    ``fov_deg``, uniform in area up to ``max_range_m``) with ``relative_rate``
    velocities drawn from ``N(0, velocity_std_mps^2)`` per component (most are moving
    over ground, so the evaluation's static rule does not discard them). They are
    written in the sensor's own ``measures`` and velocity convention, with ``object_id``
    and ``truth_id`` -1 where those columns exist. Every draw comes from the ``rng``
    given to ``apply``.

    Parameters
    ----------
    sensor : str
        The sensor whose frame is flooded.
    at_s : float
        Time, s after the recording's first frame, >= 0: the first frame of ``sensor``
        at or after it is the one.
    n_objects : int, default 500
        Number of false objects, >= 1.
    velocity_std_mps : float, default 10.0
        Standard deviation of each velocity component, m/s.

    Notes
    -----
    ``apply`` raises :class:`~trackfw.errors.ConfigError` on an unknown sensor or no
    frame of ``sensor`` at or after ``at_s``.
    """

    sensor: str
    at_s: float = Field(ge=0.0, allow_inf_nan=False)
    n_objects: int = Field(default=500, ge=1)
    velocity_std_mps: float = Field(default=10.0, ge=0.0, allow_inf_nan=False)

    def apply(self, recording: Recording, rng: np.random.Generator) -> Recording:
        sensor, n_objects = self.sensor, self.n_objects
        check_sensor(recording, sensor, "clutter_burst")
        t = after_first_frame(recording, self.at_s, "at_s")
        info = recording.sensors[sensor]
        fr = recording.frames
        fr_s = fr[fr["sensor"].astype(str) == sensor]
        after = fr_s[fr_s["t"].to_numpy(dtype=np.float64) >= t]
        if after.empty:
            raise ConfigError(f"clutter_burst.t: sensor '{sensor}' of '{recording.name}' has "
                              f"no frame at or after t={t}")
        k = int(np.argmin(after["t"].to_numpy(dtype=np.float64)))
        t_frame = float(after["t"].iloc[k])
        frame = int(after["frame"].iloc[k])

        lo, hi = (np.radians(a) for a in info.fov_deg)
        az = rng.uniform(lo, hi, n_objects)
        rmin = min(1.0, 0.5 * info.max_range_m)
        rng_m = np.sqrt(rng.uniform(rmin ** 2, info.max_range_m ** 2, n_objects))
        x, y = rng_m * np.cos(az), rng_m * np.sin(az)
        vx, vy = rng.normal(0.0, self.velocity_std_mps, (2, n_objects))
        full = {"x": x, "y": y, "vx": vx, "vy": vy, "range": rng_m,
                "azimuth": np.arctan2(y, x), "range_rate": (x * vx + y * vy) / rng_m}
        measures = list(info.measures)
        z = np.stack([full[m] for m in measures], axis=1)
        speed, yaw = odometry_at(recording, np.full(n_objects, t_frame))
        z = from_relative_rate(z, measures, info.velocity, speed, yaw)

        det = recording.detections
        columns: dict[str, Any] = {}
        for c in det.columns:
            if c == "t":
                columns[c] = np.full(n_objects, t_frame)
            elif c == "sensor":
                columns[c] = np.full(n_objects, sensor, dtype=object)
            elif c == "frame":
                columns[c] = np.full(n_objects, frame, dtype=np.int64)
            elif c in measures:
                columns[c] = z[:, measures.index(c)]
            elif c in ("object_id", "truth_id"):
                columns[c] = np.full(n_objects, -1, dtype=np.int64)
            elif pd.api.types.is_numeric_dtype(det[c].dtype):
                columns[c] = np.full(n_objects, np.nan)
            else:
                columns[c] = np.full(n_objects, None, dtype=object)
        rows = pd.DataFrame(columns)
        # the new rows go after the frame's own rows (the table stays sorted by t)
        t_det = det["t"].to_numpy(dtype=np.float64)
        at = int(np.searchsorted(t_det, t_frame, side="right"))
        out = pd.concat([det.iloc[:at], rows, det.iloc[at:]], ignore_index=True)
        fault = {"kind": "clutter_burst", "sensor": sensor, "t": t_frame, "frame": frame,
                 "n_objects": int(n_objects)}
        return with_fault(recording, fault, detections=out)
