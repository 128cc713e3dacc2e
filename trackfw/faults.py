"""Fault injection, and the frame sequencer that defends the tracker against the
transport faults.

Two kinds of fault, at two places:

- **Recording faults** are pure functions ``Recording -> Recording``: the input is not
  changed, the output is a valid recording (docs/recording.md) that a sensor or the CAN
  bus with that fault would have produced: :func:`sensor_blackout`,
  :func:`odometry_gap`, :func:`clock_offset`, :func:`clutter_burst`. Each one appends
  a description of itself to ``extra_metadata["faults"]``, so a faulted recording that
  is written documents its faults.
- **Transport faults** act on the stream of :class:`~trackfw.frames.SensorFrame` between
  the sensors and the tracker (the recording format cannot hold them: it stores each
  ``(sensor, frame)`` once, by time): :func:`duplicate_frames` (a frame delivered twice)
  and :func:`arrival_order` (frames delayed past later ones: out-of-sequence
  measurements).

:func:`sequence_frames` is the pipeline's defence against transport faults
(``data.oosm`` in ``conf/config.yaml``): it turns frames in arrival order into frames
in time order, as :meth:`trackfw.Tracker.update` requires, dropping exact duplicates
and frames that come too late, and counting both.

::

    from trackfw import faults
    rec = faults.sensor_blackout(rec, "radar", t0=20.0, duration_s=10.0)
    frames = faults.arrival_order(list(iter_frames(rec)), 0.2, rng, fraction=0.2)
    frames, counts = faults.sequence_frames(frames, "reorder", latency_s=0.1)

Every random fault takes an explicit :class:`numpy.random.Generator`.

The same faults as configuration (``+faults=radar_blackout`` on the command line,
``conf/faults/``): :class:`RecordingFault` and :class:`TransportFault` are the two
families, frozen pydantic components with one verb each, ``apply``;
:func:`inject` applies a list of them to a run's recordings and returns the transport
for :func:`trackfw.pipeline.track_and_score`::

    plan = [SensorBlackout(sensor="radar", start_s=20.0, duration_s=10.0),
            ArrivalDelay(latency_s=0.2, fraction=0.2)]
    recordings, transport = faults.inject(recordings, plan, seed=0)
"""

from __future__ import annotations

import heapq
from collections import deque
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass, replace
from typing import Any, Literal

import numpy as np
import pandas as pd
from pydantic import BaseModel, ConfigDict, Field

from trackfw.errors import ConfigError
from trackfw.frames import SensorFrame
from trackfw.recording import Recording, from_relative_rate, odometry_at

__all__ = [
    "ArrivalDelay",
    "ClockOffset",
    "ClutterBurst",
    "DuplicateFrames",
    "OdometryGap",
    "OosmConfig",
    "RecordingFault",
    "SensorBlackout",
    "TransportFault",
    "OosmPolicy",
    "SequenceCounts",
    "arrival_order",
    "availability_when_seen",
    "clock_offset",
    "clutter_burst",
    "duplicate_frames",
    "from_config",
    "inject",
    "odometry_gap",
    "sensor_blackout",
    "sequence_frames",
]

OosmPolicy = Literal["drop", "reorder"]

#: Frames per sensor whose keys the sequencer remembers to recognise a duplicate.
DUPLICATE_MEMORY = 256


# --------------------------------------------------------------------------- helpers


def _check_sensor(recording: Recording, sensor: str, where: str) -> None:
    if sensor not in recording.sensors:
        raise ConfigError(f"{where}.sensor: '{sensor}' is not a sensor of recording "
                          f"'{recording.name}' (sensors: {sorted(recording.sensors)})")


def _check_duration(duration_s: float, where: str) -> None:
    if not (np.isfinite(duration_s) and duration_s > 0):
        raise ConfigError(f"{where}.duration_s: must be finite and > 0, got {duration_s!r}")


def _check_finite(value: float, name: str) -> None:
    if not np.isfinite(value):
        raise ConfigError(f"{name}: must be finite, got {value!r}")


def _with(recording: Recording, fault: dict[str, Any], *, frames: pd.DataFrame | None = None,
          detections: pd.DataFrame | None = None,
          odometry: pd.DataFrame | None = None) -> Recording:
    """A copy of ``recording`` with new tables and ``fault`` appended to its fault log."""
    extra = dict(recording.extra_metadata)
    log = extra.get("faults")
    extra["faults"] = [*(log if isinstance(log, list) else []), fault]
    return replace(recording, extra_metadata=extra, path=None,
                   frames=recording.frames if frames is None else frames,
                   detections=recording.detections if detections is None else detections,
                   odometry=recording.odometry if odometry is None else odometry)


def _sort_by_t(df: pd.DataFrame) -> pd.DataFrame:
    order = np.argsort(df["t"].to_numpy(dtype=np.float64), kind="stable")
    return df.iloc[order].reset_index(drop=True)


# --------------------------------------------------------------------------- recording faults


def sensor_blackout(recording: Recording, sensor: str, t0: float,
                    duration_s: float) -> Recording:
    """The sensor keeps emitting frames but reports no object during ``[t0, t0 + duration_s)``.

    Parameters
    ----------
    recording : Recording
        The drive (not changed).
    sensor : str
        The sensor that goes blind.
    t0 : float
        Start of the blackout, s, on the recording's clock.
    duration_s : float
        Length of the blackout, s, > 0.

    Returns
    -------
    Recording
        A copy whose ``detections`` lack that sensor's rows in the interval; its
        ``frames`` are unchanged (the frames arrive, empty).

    Raises
    ------
    ConfigError
        On an unknown sensor or a non-positive duration.
    """
    _check_sensor(recording, sensor, "sensor_blackout")
    _check_duration(duration_s, "sensor_blackout")
    _check_finite(t0, "sensor_blackout.t0")
    det = recording.detections
    t = det["t"].to_numpy(dtype=np.float64)
    gone = (det["sensor"].astype(str).to_numpy() == sensor) & (t >= t0) & (t < t0 + duration_s)
    fault = {"kind": "sensor_blackout", "sensor": sensor, "t0": float(t0),
             "duration_s": float(duration_s), "rows_removed": int(gone.sum())}
    return _with(recording, fault, detections=det[~gone].reset_index(drop=True))


def odometry_gap(recording: Recording, t0: float, duration_s: float) -> Recording:
    """The CAN odometry is missing during ``[t0, t0 + duration_s)``.

    The samples are removed; a frame in the gap then gets the last sample before the
    gap (the format's rule, :func:`trackfw.recording.odometry_at`), which is what an
    on-line tracker has: a speed and yaw rate held for the length of the gap.

    Returns
    -------
    Recording
        A copy without the odometry rows of the interval.

    Raises
    ------
    ConfigError
        On a non-positive duration, or a gap that would remove every sample (the format
        needs at least one).
    """
    _check_duration(duration_s, "odometry_gap")
    _check_finite(t0, "odometry_gap.t0")
    odo = recording.odometry
    t = odo["t"].to_numpy(dtype=np.float64)
    gone = (t >= t0) & (t < t0 + duration_s)
    if gone.all():
        raise ConfigError(f"odometry_gap: [{t0}, {t0 + duration_s}) s removes every odometry "
                          f"sample of '{recording.name}'; the format needs at least one")
    fault = {"kind": "odometry_gap", "t0": float(t0), "duration_s": float(duration_s),
             "rows_removed": int(gone.sum())}
    return _with(recording, fault, odometry=odo[~gone].reset_index(drop=True))


def clock_offset(recording: Recording, sensor: str, offset_s: float) -> Recording:
    """One sensor's clock runs ``offset_s`` ahead of the others (behind if negative).

    Every frame and detection of ``sensor`` is time-stamped ``t + offset_s``; the
    measurements themselves are those of the true time ``t``. The ``frames`` and
    ``detections`` tables are re-sorted by ``t`` (stable), as the format demands.

    Raises
    ------
    ConfigError
        On an unknown sensor or a non-finite offset.
    """
    _check_sensor(recording, sensor, "clock_offset")
    _check_finite(offset_s, "clock_offset.offset_s")
    fault = {"kind": "clock_offset", "sensor": sensor, "offset_s": float(offset_s)}
    return _with(recording, fault, frames=_shifted(recording.frames, sensor, offset_s),
                 detections=_shifted(recording.detections, sensor, offset_s))


def _shifted(df: pd.DataFrame, sensor: str, offset_s: float) -> pd.DataFrame:
    """``df`` with the ``t`` of ``sensor``'s rows shifted, re-sorted by ``t`` (stable)."""
    t = df["t"].to_numpy(dtype=np.float64).copy()
    t[df["sensor"].astype(str).to_numpy() == sensor] += offset_s
    out = df.copy()
    out["t"] = t
    return _sort_by_t(out)


def clutter_burst(recording: Recording, sensor: str, t: float, rng: np.random.Generator,
                  n_objects: int = 500, velocity_std_mps: float = 10.0) -> Recording:
    """One frame of ``sensor`` (its first at or after ``t``) gets ``n_objects`` false objects.

    The false objects are uniform over the sensor's coverage (azimuth uniform in
    ``fov_deg``, uniform in area up to ``max_range_m``) with ``relative_rate``
    velocities drawn from ``N(0, velocity_std_mps^2)`` per component (most are moving
    over ground, so the evaluation's static rule does not discard them). They are
    written in the sensor's own ``measures`` and velocity convention, with ``object_id``
    and ``truth_id`` -1 where those columns exist.

    Parameters
    ----------
    recording : Recording
        The drive (not changed).
    sensor : str
        The sensor whose frame is flooded.
    t : float
        Time, s: the first frame of ``sensor`` at or after it is the one.
    rng : numpy.random.Generator
        Source of the false objects.
    n_objects : int, default 500
        Number of false objects, >= 1.
    velocity_std_mps : float, default 10.0
        Standard deviation of each velocity component, m/s.

    Raises
    ------
    ConfigError
        On an unknown sensor, ``n_objects < 1``, or no frame of ``sensor`` at or after ``t``.
    """
    _check_sensor(recording, sensor, "clutter_burst")
    _check_finite(t, "clutter_burst.t")
    if n_objects < 1:
        raise ConfigError(f"clutter_burst.n_objects: must be >= 1, got {n_objects!r}")
    info = recording.sensors[sensor]
    fr = recording.frames
    fr_s = fr[fr["sensor"].astype(str) == sensor]
    after = fr_s[fr_s["t"].to_numpy(dtype=np.float64) >= t]
    if after.empty:
        raise ConfigError(f"clutter_burst.t: sensor '{sensor}' of '{recording.name}' has no "
                          f"frame at or after t={t}")
    k = int(np.argmin(after["t"].to_numpy(dtype=np.float64)))
    t_frame = float(after["t"].iloc[k])
    frame = int(after["frame"].iloc[k])

    lo, hi = (np.radians(a) for a in info.fov_deg)
    az = rng.uniform(lo, hi, n_objects)
    rmin = min(1.0, 0.5 * info.max_range_m)
    rng_m = np.sqrt(rng.uniform(rmin ** 2, info.max_range_m ** 2, n_objects))
    x, y = rng_m * np.cos(az), rng_m * np.sin(az)
    vx, vy = rng.normal(0.0, velocity_std_mps, (2, n_objects))
    full = {"x": x, "y": y, "vx": vx, "vy": vy, "range": rng_m, "azimuth": np.arctan2(y, x),
            "range_rate": (x * vx + y * vy) / rng_m}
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
    return _with(recording, fault, detections=out)


# --------------------------------------------------------------------------- transport faults


def _selected(frames: Sequence[SensorFrame], fraction: float, rng: np.random.Generator,
              sensor: str | None, where: str) -> np.ndarray:
    if not 0.0 <= fraction <= 1.0:
        raise ConfigError(f"{where}.fraction: must be in [0, 1], got {fraction!r}")
    eligible = np.array([sensor is None or f.sensor == sensor for f in frames], dtype=bool)
    return eligible & (rng.random(len(frames)) < fraction)


def duplicate_frames(frames: Sequence[SensorFrame], fraction: float, rng: np.random.Generator,
                     sensor: str | None = None) -> list[SensorFrame]:
    """Deliver a random ``fraction`` of the frames twice (a repeated transmission).

    The copy (the same frame: same sensor, counter, time and objects) comes right after
    the original; combine with :func:`arrival_order` to delay copies as well.

    Parameters
    ----------
    frames : sequence of SensorFrame
        Frames in the order they are sent.
    fraction : float
        Probability, in [0, 1], that a frame is duplicated (independently per frame).
    rng : numpy.random.Generator
        Source of the draw.
    sensor : str, optional
        Only frames of this sensor are duplicated; all sensors when None.

    Returns
    -------
    list of SensorFrame
        ``len(frames) + number duplicated`` frames.
    """
    dup = _selected(frames, fraction, rng, sensor, "duplicate_frames")
    out: list[SensorFrame] = []
    for f, twice in zip(frames, dup, strict=True):
        out.append(f)
        if twice:
            out.append(f)
    return out


def arrival_order(frames: Sequence[SensorFrame], latency_s: float, rng: np.random.Generator,
                  fraction: float = 1.0, sensor: str | None = None) -> list[SensorFrame]:
    """The order in which frames reach the tracker when some are delayed in transit.

    A selected frame (probability ``fraction``, of ``sensor`` only if given) arrives at
    ``t + d`` with ``d`` uniform in ``[0, latency_s]``; the others at ``t``. Frames are
    returned sorted by arrival time (stable: ties keep the input order), so a delayed
    frame comes after frames time-stamped later than itself: an out-of-sequence
    measurement.

    Parameters
    ----------
    frames : sequence of SensorFrame
        Frames in time order (:func:`trackfw.recording.iter_frames`).
    latency_s : float
        Largest transport delay, s, >= 0.
    rng : numpy.random.Generator
        Source of the selection and of the delays.
    fraction : float, default 1.0
        Probability, in [0, 1], that a frame is delayed.
    sensor : str, optional
        Only frames of this sensor are delayed; all sensors when None.

    Returns
    -------
    list of SensorFrame
        The same frames, in arrival order.
    """
    if not (np.isfinite(latency_s) and latency_s >= 0):
        raise ConfigError(f"arrival_order.latency_s: must be finite and >= 0, got {latency_s!r}")
    late = _selected(frames, fraction, rng, sensor, "arrival_order")
    delay = np.where(late, rng.uniform(0.0, latency_s, len(frames)), 0.0)
    arrival = np.array([f.t for f in frames], dtype=np.float64) + delay
    return [frames[i] for i in np.argsort(arrival, kind="stable")]


# --------------------------------------------------------------------------- as configuration


def _within(recording: Recording, start_s: float, what: str) -> float:
    """``start_s`` after the first frame, on the recording's clock; refused if the
    recording has ended by then (the fault would silently do nothing)."""
    t = recording.frames["t"].to_numpy(dtype=np.float64)
    first, last = (float(t.min()), float(t.max())) if t.size else (0.0, 0.0)
    if first + start_s > last:
        raise ConfigError(f"{what}: {start_s!r} s after the first frame is after the end of "
                          f"recording '{recording.name}' ({last - first:.3f} s long)")
    return first + start_s


class RecordingFault(BaseModel):
    """Base of the faults a sensor or the CAN bus puts into a recording.

    Verb: ``apply(recording, rng) -> Recording`` (the input is not changed). Times are
    counted from the recording's first frame, so one config fits every run.
    """

    model_config = ConfigDict(frozen=True, extra="forbid")

    def apply(self, recording: Recording, rng: np.random.Generator) -> Recording:
        raise NotImplementedError


class TransportFault(BaseModel):
    """Base of the faults between the sensors and the tracker.

    Verb: ``apply(frames, rng) -> frames`` (the order in which the frames arrive).
    """

    model_config = ConfigDict(frozen=True, extra="forbid")

    def apply(self, frames: Sequence[SensorFrame],
              rng: np.random.Generator) -> list[SensorFrame]:
        raise NotImplementedError


class SensorBlackout(RecordingFault):
    """:func:`sensor_blackout` from ``start_s`` after the first frame, for ``duration_s``."""

    sensor: str
    start_s: float = Field(ge=0.0, allow_inf_nan=False)
    duration_s: float = Field(gt=0.0, allow_inf_nan=False)

    def apply(self, recording: Recording, rng: np.random.Generator) -> Recording:
        _check_sensor(recording, self.sensor, "sensor_blackout")
        return sensor_blackout(recording, self.sensor,
                               _within(recording, self.start_s, "start_s"), self.duration_s)


class OdometryGap(RecordingFault):
    """:func:`odometry_gap` from ``start_s`` after the first frame, for ``duration_s``."""

    start_s: float = Field(ge=0.0, allow_inf_nan=False)
    duration_s: float = Field(gt=0.0, allow_inf_nan=False)

    def apply(self, recording: Recording, rng: np.random.Generator) -> Recording:
        return odometry_gap(recording, _within(recording, self.start_s, "start_s"),
                            self.duration_s)


class ClockOffset(RecordingFault):
    """:func:`clock_offset`: ``sensor``'s time stamps run ``offset_s`` ahead."""

    sensor: str
    offset_s: float = Field(allow_inf_nan=False)

    def apply(self, recording: Recording, rng: np.random.Generator) -> Recording:
        return clock_offset(recording, self.sensor, self.offset_s)


class ClutterBurst(RecordingFault):
    """:func:`clutter_burst`: ``n_objects`` false objects in ``sensor``'s first frame at
    or after ``at_s`` from the first frame."""

    sensor: str
    at_s: float = Field(ge=0.0, allow_inf_nan=False)
    n_objects: int = Field(default=500, ge=1)
    velocity_std_mps: float = Field(default=10.0, ge=0.0, allow_inf_nan=False)

    def apply(self, recording: Recording, rng: np.random.Generator) -> Recording:
        _check_sensor(recording, self.sensor, "clutter_burst")
        return clutter_burst(recording, self.sensor, _within(recording, self.at_s, "at_s"),
                             rng, self.n_objects, self.velocity_std_mps)


class DuplicateFrames(TransportFault):
    """:func:`duplicate_frames`: a ``fraction`` of the frames (of ``sensor``, or all)
    delivered twice."""

    fraction: float = Field(ge=0.0, le=1.0)
    sensor: str | None = None

    def apply(self, frames: Sequence[SensorFrame],
              rng: np.random.Generator) -> list[SensorFrame]:
        return duplicate_frames(frames, self.fraction, rng, self.sensor)


class ArrivalDelay(TransportFault):
    """:func:`arrival_order`: a ``fraction`` of the frames (of ``sensor``, or all) delayed
    by up to ``latency_s``: out-of-sequence measurements for ``data.oosm`` to handle."""

    latency_s: float = Field(ge=0.0, allow_inf_nan=False)
    fraction: float = Field(default=1.0, ge=0.0, le=1.0)
    sensor: str | None = None

    def apply(self, frames: Sequence[SensorFrame],
              rng: np.random.Generator) -> list[SensorFrame]:
        return arrival_order(frames, self.latency_s, rng, self.fraction, self.sensor)


Transport = Callable[[list[SensorFrame]], list[SensorFrame]]


def from_config(spec: Any) -> dict[str, RecordingFault | TransportFault]:
    """Build the faults of a config node ``{NAME: {_target_: ..., field: value}}`` (what
    ``+faults=NAME`` composes from ``conf/faults/NAME.yaml``).

    Raises
    ------
    ConfigError
        Naming ``faults.NAME`` and its bad field, or a class that is not a fault.
    """
    from trackfw.config import build

    if not isinstance(spec, Mapping):
        raise ConfigError(f"faults: expected a mapping of name -> fault, got {spec!r}")
    plan: dict[str, RecordingFault | TransportFault] = {}
    for key, item in spec.items():
        name = str(key)
        if not isinstance(item, Mapping) or "_target_" not in item:
            raise ConfigError(f"faults.{name}: expected a mapping with a _target_ (a class "
                              f"of trackfw.faults, e.g. trackfw.faults.SensorBlackout), "
                              f"got {item!r}")
        fault = build(dict(item), f"faults.{name}")
        if not isinstance(fault, RecordingFault | TransportFault):
            raise ConfigError(f"faults.{name}._target_: {item['_target_']} is not a "
                              "trackfw.faults.RecordingFault or TransportFault")
        plan[name] = fault
    return plan


def inject(recordings: Sequence[Recording],
           faults: Mapping[str, RecordingFault | TransportFault]
           | Sequence[RecordingFault | TransportFault], seed: int
           ) -> tuple[list[Recording], Transport | None]:
    """Apply ``faults`` (a list, or a mapping name -> fault as in ``conf/faults/``) to
    every recording, in the order given.

    Recording faults are applied here; transport faults are returned as one function
    ``frames -> frames`` (``None`` when there is none) for the pipeline to apply to
    each run's frames. Every draw comes from ``numpy.random.SeedSequence(seed)`` (one
    generator for the recording faults, one for the transport, in run order).

    Raises
    ------
    ConfigError
        On a fault that is neither kind, or one that does not fit a recording (an
        unknown sensor, a gap that removes all odometry, ...), naming it
        (``faults.NAME`` or ``faults[i]``).
    """
    named = (list(faults.items()) if isinstance(faults, Mapping)
             else [(f"[{i}]", f) for i, f in enumerate(faults)])
    rec_rng, transport_rng = (np.random.default_rng(s)
                              for s in np.random.SeedSequence(seed).spawn(2))
    recording_faults, transport_faults = [], []
    for name, f in named:
        where = f"faults.{name}" if not name.startswith("[") else f"faults{name}"
        if isinstance(f, RecordingFault):
            recording_faults.append((where, f))
        elif isinstance(f, TransportFault):
            transport_faults.append((where, f))
        else:
            raise ConfigError(f"{where}: {f!r} is neither a RecordingFault nor a "
                              "TransportFault (trackfw.faults)")
    out = []
    for rec in recordings:
        for where, tf in transport_faults:
            sensor = getattr(tf, "sensor", None)
            if sensor is not None:
                _check_sensor(rec, sensor, where)
        for where, rf in recording_faults:
            try:
                rec = rf.apply(rec, rec_rng)
            except ConfigError as err:
                raise ConfigError(f"{where}: {err}") from None
        out.append(rec)
    if not transport_faults:
        return out, None

    def transport(frames: list[SensorFrame]) -> list[SensorFrame]:
        for _, tf in transport_faults:
            frames = tf.apply(frames, transport_rng)
        return frames

    return out, transport


# --------------------------------------------------------------------------- the sequencer


class OosmConfig(BaseModel):
    """The out-of-sequence policy of the pipeline (``data.oosm`` in ``conf/config.yaml``).

    Parameters
    ----------
    policy : {"drop", "reorder"}, default "drop"
        ``drop``: a frame older than the last one processed is skipped (and counted).
        ``reorder``: frames wait in a buffer for ``latency_s`` and are released in time
        order; a frame older than the last one released is skipped (and counted).
    latency_s : float, default 0.1
        Reorder window, s (used by ``reorder`` only): a frame is released once a frame
        time-stamped ``latency_s`` later has arrived, or at the end of the stream. The
        tracker's output lags the newest frame by this much.
    """

    model_config = ConfigDict(frozen=True, extra="forbid")

    policy: OosmPolicy = "drop"
    latency_s: float = Field(default=0.1, ge=0.0, le=10.0)


@dataclass(frozen=True)
class SequenceCounts:
    """What :func:`sequence_frames` dropped.

    Attributes
    ----------
    late : int
        Frames older than the last frame processed (``drop``) or released (``reorder``).
    duplicate : int
        Exact duplicates (same sensor, frame counter and time as a frame received among
        that sensor's last :data:`DUPLICATE_MEMORY` frames).
    """

    late: int = 0
    duplicate: int = 0

    @property
    def dropped(self) -> int:
        return self.late + self.duplicate


class _Recent:
    """Keys of the last ``DUPLICATE_MEMORY`` frames received, per sensor (bounded memory)."""

    def __init__(self) -> None:
        self._keys: set[tuple[str, int, float]] = set()
        self._order: dict[str, deque[tuple[str, int, float]]] = {}

    def seen(self, frame: SensorFrame) -> bool:
        """Whether ``frame`` repeats a remembered one; remember it otherwise."""
        key = (frame.sensor, int(frame.frame), float(frame.t))
        if key in self._keys:
            return True
        q = self._order.setdefault(frame.sensor, deque())
        if len(q) == DUPLICATE_MEMORY:
            self._keys.discard(q.popleft())
        q.append(key)
        self._keys.add(key)
        return False


def sequence_frames(frames: Iterable[SensorFrame], policy: OosmPolicy = "drop",
                    latency_s: float = 0.1) -> tuple[list[SensorFrame], SequenceCounts]:
    """Frames in arrival order to frames in time order, for :meth:`trackfw.Tracker.update`.

    Exact duplicates (same sensor, frame counter and time as a frame already received)
    never reach the tracker, so a frame delivered twice does not update the tracks
    twice. Then, with

    - ``policy="drop"``: every frame is passed on at once; a frame older than the last
      one passed on is skipped (the paper's tracker has no out-of-sequence update);
    - ``policy="reorder"``: frames are buffered and released in time order once the
      newest time stamp received is ``latency_s`` ahead of them (all at the end of the
      stream); a frame older than the last one released arrived too late and is
      skipped.

    Frames with equal times keep their arrival order, so frames already in time order
    come out unchanged under both policies.

    Parameters
    ----------
    frames : iterable of SensorFrame
        Frames in the order they arrive.
    policy : {"drop", "reorder"}, default "drop"
        The out-of-sequence policy.
    latency_s : float, default 0.1
        The reorder window, s, >= 0 (``reorder`` only).

    Returns
    -------
    frames : list of SensorFrame
        The frames to process, in non-decreasing time order.
    counts : SequenceCounts
        Frames skipped as late and as duplicates.

    Raises
    ------
    ConfigError
        On an unknown policy or a negative or non-finite ``latency_s``.
    """
    if policy not in ("drop", "reorder"):
        raise ConfigError(f"data.oosm.policy: expected 'drop' or 'reorder', got {policy!r}")
    if not (np.isfinite(latency_s) and latency_s >= 0):
        raise ConfigError(f"data.oosm.latency_s: must be finite and >= 0, got {latency_s!r}")
    recent = _Recent()
    out: list[SensorFrame] = []
    late = duplicate = 0
    last = -np.inf
    if policy == "drop":
        for f in frames:
            if recent.seen(f):
                duplicate += 1
            elif f.t < last:
                late += 1
            else:
                out.append(f)
                last = f.t
        return out, SequenceCounts(late=late, duplicate=duplicate)

    heap: list[tuple[float, int, SensorFrame]] = []
    newest = -np.inf
    for seq, f in enumerate(frames):
        if recent.seen(f):
            duplicate += 1
            continue
        if f.t < last:
            late += 1
            continue
        heapq.heappush(heap, (f.t, seq, f))
        newest = max(newest, f.t)
        while heap and heap[0][0] <= newest - latency_s:
            last, _, g = heapq.heappop(heap)
            out.append(g)
    while heap:
        last, _, g = heapq.heappop(heap)
        out.append(g)
    return out, SequenceCounts(late=late, duplicate=duplicate)


# --------------------------------------------------------------------------- scoring


def availability_when_seen(per_frame: pd.DataFrame, healthy: Sequence[str],
                           t0: float = -np.inf, t1: float = np.inf,
                           source: str = "fusion") -> tuple[int, int]:
    """Availability of ``source`` in the frames in which a healthy sensor sees the target.

    A frame of ``source`` at time ``t`` in ``[t0, t1]`` counts when, for at least one
    sensor of ``healthy``, that sensor's last frame at or before ``t`` found the target
    (its raw nearest non-static match, :func:`trackfw.evaluation.evaluate_sensors`).
    Runs (column ``run``) and targets (``target_id``) are matched separately.

    Parameters
    ----------
    per_frame : DataFrame
        Per-frame evaluation of the raw sensors and of ``source``
        (:attr:`trackfw.pipeline.RunResult.per_frame`): ``source, t, found``, and
        ``run``, ``target_id`` when there are several.
    healthy : sequence of str
        The raw sensors taken as the reference (the ones the fault leaves intact).
    t0, t1 : float
        Time interval of the frames of ``source`` that count, s (closed).
    source : str, default "fusion"
        The source scored.

    Returns
    -------
    n_frames : int
        Frames of ``source`` in the interval in which a healthy sensor sees the target.
    n_found : int
        Of those, frames in which ``source`` found the target.
    """
    keys = [c for c in ("run", "target_id") if c in per_frame.columns]
    groups = per_frame.groupby(keys, sort=False) if keys else [((), per_frame)]
    n_frames = n_found = 0
    for _, g in groups:
        src = g[g["source"].astype(str) == source]
        t = src["t"].to_numpy(dtype=np.float64)
        inside = (t >= t0) & (t <= t1)
        seen = np.zeros(t.size, dtype=bool)
        for name in healthy:
            h = g[g["source"].astype(str) == name].sort_values("t", kind="stable")
            ht = h["t"].to_numpy(dtype=np.float64)
            hf = h["found"].to_numpy(dtype=bool)
            if ht.size == 0:
                continue
            k = np.searchsorted(ht, t, side="right") - 1
            seen |= (k >= 0) & hf[np.clip(k, 0, None)]
        mask = inside & seen
        n_frames += int(mask.sum())
        n_found += int((mask & src["found"].to_numpy(dtype=bool)).sum())
    return n_frames, n_found
