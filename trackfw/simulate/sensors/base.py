"""What the object-list sensors share: frame times, the truth they see, misses, clutter.

:class:`ObjectSensorConfig` holds the parameters of every object-list sensor (frames,
latency, coverage, misses, clutter) and :class:`ObjectSensorModel` uses them; a sensor
(:mod:`~trackfw.simulate.sensors.lidar`, :mod:`~trackfw.simulate.sensors.radar`)
adds its parameters to the config and its error model
(:meth:`ObjectSensorModel.corrupt`) to the model. A sensor sees a whole run at once (a
:class:`FrameTruth` in long format: one row per frame and object near the ego) and
reports :class:`Detections`.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from dataclasses import dataclass
from typing import ClassVar, Generic, TypeVar

import numpy as np
from numpy.typing import ArrayLike, NDArray
from pydantic import Field, NonNegativeFloat, PositiveFloat, model_validator

from trackfw.recording.model import CARTESIAN_COLUMNS, SensorInfo
from trackfw.simulate.params import FieldOfView, Frozen, Probability
from trackfw.simulate.sensors.processes import burst_dropouts

__all__ = [
    "CLUTTER_ID",
    "GHOST_ID",
    "Detections",
    "FrameTruth",
    "ObjectSensorConfig",
    "ObjectSensorModel",
    "Rows",
    "frame_times",
    "line_of_sight",
    "measurement_times",
    "object_key",
]

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]
BoolArray = NDArray[np.bool_]

#: ``truth_id`` of a clutter detection (a false object with no cause in the scene).
CLUTTER_ID = -1
#: ``truth_id`` of a ghost (a false moving object caused by a roadside object).
GHOST_ID = -2


def frame_times(rate_hz: float, start_s: float, duration_s: float) -> FloatArray:
    """Times ``start_s + k / rate_hz`` for ``k = 0, 1, ...`` strictly before ``duration_s``."""
    n = max(int(np.ceil((duration_s - start_s) * rate_hz - 1e-9)), 0)
    return start_s + np.arange(n) / rate_hz


def measurement_times(stamps: FloatArray, latency_s: float, jitter_s: float,
                      rng: np.random.Generator) -> FloatArray:
    """The instants a sensor's samples describe: ``stamp - latency``.

    ``latency = max(0, latency_s + jitter_s * N(0, 1))``, drawn per sample: the
    recorded time stamps are regular, the data they carry is a little older, by a
    varying amount.
    """
    lat = np.maximum(latency_s + jitter_s * rng.standard_normal(stamps.size), 0.0)
    return np.asarray(stamps - lat, dtype=np.float64)


@dataclass(frozen=True)
class FrameTruth:
    """True objects at a sensor's frames, in the ego frame, one row per (frame, object).

    Only objects that exist and are near the ego are listed (the simulator keeps those
    within the sensor's range plus a margin). :meth:`from_dense` builds one from
    (frames x objects) arrays.

    Attributes
    ----------
    t : ndarray, shape (K,)
        Measurement instant of each frame, s (the frame's time stamp minus its latency).
    frame : ndarray of int64, shape (N,)
        Frame of each row (index into ``t``).
    x, y : ndarray, shape (N,)
        Ego-frame position of the object's reference point (the ground truth), m.
    vx, vy : ndarray, shape (N,)
        Ego-frame ``relative_rate`` velocity, m/s.
    truth_id : ndarray of int64, shape (N,)
        Identity of the object (0 the target).
    heading : ndarray, shape (N,)
        Object heading relative to the ego's x axis, rad (0 for static objects).
    length, width : ndarray, shape (N,)
        Size of the object's box, m (0 for point-like objects: posts, signs).
    static : ndarray of bool, shape (N,)
        Whether the object is fixed in the world.
    ego_velocity : ndarray, shape (K, 2)
        The ego's own velocity over ground, in the ego frame, m/s.
    yaw_rate : ndarray, shape (K,)
        Ego yaw rate, rad/s.
    ego_heading : ndarray, shape (K,)
        Ego heading in the world, rad (continuous).
    """

    t: FloatArray
    frame: IntArray
    x: FloatArray
    y: FloatArray
    vx: FloatArray
    vy: FloatArray
    truth_id: IntArray
    heading: FloatArray
    length: FloatArray
    width: FloatArray
    static: BoolArray
    ego_velocity: FloatArray
    yaw_rate: FloatArray
    ego_heading: FloatArray

    @property
    def K(self) -> int:
        """Number of frames."""
        return int(self.t.size)

    @classmethod
    def from_dense(cls, t: ArrayLike, x: ArrayLike, y: ArrayLike,
                   vx: ArrayLike | None = None, vy: ArrayLike | None = None, *,
                   exists: ArrayLike | None = None, truth_id: ArrayLike | None = None,
                   heading: ArrayLike | None = None, size_m: tuple[float, float] = (0.0, 0.0),
                   static: ArrayLike | None = None, ego_velocity: ArrayLike | None = None,
                   yaw_rate: ArrayLike | None = None,
                   ego_heading: ArrayLike | None = None) -> FrameTruth:
        """Build from arrays of shape (K, J) (K frames, J objects); omitted ones are zero.

        ``truth_id`` (J,) defaults to ``0..J-1``; ``exists`` (K, J) to all True;
        ``static`` (J,) to False; every object gets the box ``size_m`` (length, width).
        """
        xa = np.atleast_2d(np.asarray(x, dtype=np.float64))
        K, J = xa.shape

        def dense(v: ArrayLike | None) -> FloatArray:
            return (np.zeros((K, J)) if v is None
                    else np.broadcast_to(np.asarray(v, dtype=np.float64), (K, J)))

        ok = np.ones((K, J), bool) if exists is None else np.asarray(exists, bool)
        k_idx, j_idx = np.nonzero(ok)
        ids = np.arange(J, dtype=np.int64) if truth_id is None else np.asarray(truth_id,
                                                                                np.int64)
        st = np.zeros(J, bool) if static is None else np.asarray(static, bool)
        return cls(
            t=np.asarray(t, dtype=np.float64).reshape(K), frame=k_idx.astype(np.int64),
            x=xa[k_idx, j_idx], y=dense(y)[k_idx, j_idx], vx=dense(vx)[k_idx, j_idx],
            vy=dense(vy)[k_idx, j_idx], truth_id=ids[j_idx],
            heading=dense(heading)[k_idx, j_idx],
            length=np.full(k_idx.size, float(size_m[0])),
            width=np.full(k_idx.size, float(size_m[1])), static=st[j_idx],
            ego_velocity=(np.zeros((K, 2)) if ego_velocity is None
                          else np.asarray(ego_velocity, np.float64).reshape(K, 2)),
            yaw_rate=np.zeros(K) if yaw_rate is None else np.asarray(yaw_rate,
                                                                      np.float64).reshape(K),
            ego_heading=(np.zeros(K) if ego_heading is None
                         else np.asarray(ego_heading, np.float64).reshape(K)))

    def over_ground_velocity(self) -> tuple[FloatArray, FloatArray]:
        """Each row's velocity over ground, in the ego frame: ``v_rr - omega (y, -x) + v_E``."""
        om = self.yaw_rate[self.frame]
        ev = self.ego_velocity[self.frame]
        return self.vx - om * self.y + ev[:, 0], self.vy + om * self.x + ev[:, 1]


@dataclass(frozen=True)
class Detections:
    """A sensor's reports over a run, one row per detection (M rows).

    Attributes
    ----------
    frame : ndarray of int64, shape (M,)
        Frame index (into ``FrameTruth.t``); rows are sorted by frame, in random
        order within a frame.
    x, y, vx, vy : ndarray, shape (M,)
        Measured ego-frame position (m) and ``relative_rate`` velocity (m/s).
    truth_id : ndarray of int64, shape (M,)
        The true object; :data:`CLUTTER_ID` (-1) for clutter, :data:`GHOST_ID` (-2) for
        a ghost.
    """

    frame: IntArray
    x: FloatArray
    y: FloatArray
    vx: FloatArray
    vy: FloatArray
    truth_id: IntArray


@dataclass(frozen=True)
class Rows:
    """Rows to corrupt: true values and what the error models need to know of them."""

    frame: IntArray
    x: FloatArray
    y: FloatArray
    vx: FloatArray
    vy: FloatArray
    truth_id: IntArray
    heading: FloatArray
    length: FloatArray
    width: FloatArray
    real: BoolArray    # a detection of a real object (not clutter or ghost)


def line_of_sight(r: Rows) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Azimuth of each row, the half-depth of its box along the line of sight, and the
    side's share of the visible outline.

    With ``b`` the aspect angle (the direction of the sensor seen from the object, in the
    object's body frame; ``pi`` from straight behind), the half-depth is
    ``h_d = L/2 |cos b| + W/2 |sin b|`` and the outline seen by the sensor is the end
    face, ``W |cos b|`` wide, and the side, ``L |sin b|`` wide: the side's share is
    ``v = L |sin b| / (L |sin b| + W |cos b|)`` (0 for a point object).
    """
    az = np.arctan2(r.y, r.x)
    b = az + np.pi - r.heading
    cb, sb = np.abs(np.cos(b)), np.abs(np.sin(b))
    h_d = 0.5 * r.length * cb + 0.5 * r.width * sb
    side_w, end_w = r.length * sb, r.width * cb
    total = side_w + end_w
    v = np.divide(side_w, total, out=np.zeros_like(total), where=total > 0)
    return az, h_d, v


class ObjectSensorConfig(Frozen):
    """Parameters shared by the object-list sensors (lidar, radar).

    Attributes
    ----------
    enabled : bool
        Whether the sensor is simulated (and listed in the recording).
    rate_hz : float
        Frame rate, Hz; frames are time-stamped ``start_offset_s + k / rate_hz``.
    start_offset_s : float
        Time stamp of the first frame, s.
    latency_s, latency_jitter_s : float
        A frame describes the scene at ``stamp - latency``, ``latency = max(0,
        latency_s + latency_jitter_s * N(0, 1))`` drawn per frame, s.
    fov_deg : [lo, hi]
        Azimuth interval covered, degrees in the ego frame (0 ahead, positive left).
    min_range_m, max_range_m : float
        Range interval covered, m.
    detection_probability : float
        Probability that an object in view (and not in a dropout) is reported in a
        frame; the misses it makes are independent.
    dropout_fraction : float
        Fraction of the time an object is in a dropout (not reported at all), in [0, 1).
    dropout_mean_s : float
        Mean duration of a dropout, s: the misses come in bursts.
    clutter_per_frame : float
        Mean number of false objects per frame (Poisson), uniform over the covered area,
        static.
    """

    enabled: bool = True
    rate_hz: PositiveFloat
    start_offset_s: NonNegativeFloat
    latency_s: float = Field(default=0.0, ge=0.0, le=1.0)
    latency_jitter_s: float = Field(default=0.0, ge=0.0, le=1.0)
    fov_deg: FieldOfView
    min_range_m: NonNegativeFloat
    max_range_m: PositiveFloat
    detection_probability: Probability
    dropout_fraction: float = Field(default=0.0, ge=0.0, lt=1.0)
    dropout_mean_s: PositiveFloat = 0.5
    clutter_per_frame: NonNegativeFloat

    @model_validator(mode="after")
    def _ranges(self) -> ObjectSensorConfig:
        if self.min_range_m >= self.max_range_m:
            raise ValueError(f"min_range_m ({self.min_range_m}) must be below max_range_m "
                             f"({self.max_range_m})")
        return self


C = TypeVar("C", bound=ObjectSensorConfig)


class ObjectSensorModel(ABC, Generic[C]):
    """An object-list sensor: frames, field of view, misses, clutter, error model.

    Parameters
    ----------
    config : LidarConfig or RadarConfig
        The sensor's parameters.
    """

    kind: ClassVar[str]

    def __init__(self, config: C) -> None:
        self.config = config

    def frame_times(self, duration_s: float) -> FloatArray:
        """Frame time stamps ``start_offset_s + k / rate_hz`` before ``duration_s``, s."""
        return frame_times(self.config.rate_hz, self.config.start_offset_s, duration_s)

    def measurement_times(self, stamps: FloatArray, rng: np.random.Generator) -> FloatArray:
        """The instants the frames describe (see :func:`measurement_times`)."""
        return measurement_times(stamps, self.config.latency_s, self.config.latency_jitter_s,
                                 rng)

    def sensor_info(self) -> SensorInfo:
        """The sensor's entry of ``recording.yaml: sensors``."""
        c = self.config
        return SensorInfo(kind=self.kind, rate_hz=c.rate_hz, fov_deg=c.fov_deg,  # type: ignore[arg-type]
                          max_range_m=c.max_range_m, measures=CARTESIAN_COLUMNS,
                          velocity="relative_rate")

    def in_view(self, x: FloatArray, y: FloatArray) -> BoolArray:
        """Whether ego-frame points lie inside the field of view and range interval."""
        lo, hi = np.deg2rad(self.config.fov_deg)
        rng_ = np.hypot(x, y)
        rel = np.mod(np.arctan2(y, x) - lo, 2.0 * np.pi)
        in_az = (rel <= hi - lo) | (hi - lo >= 2.0 * np.pi - 1e-12)
        return in_az & (rng_ >= self.config.min_range_m) & (rng_ <= self.config.max_range_m)

    def detected(self, truth: FrameTruth, rng: np.random.Generator) -> BoolArray:
        """Which rows of ``truth`` the sensor reports.

        A row is reported when its true position is inside the field of view and range
        interval, its object is not in a dropout (:func:`burst_dropouts` with
        ``dropout_fraction``, ``dropout_mean_s``), and a Bernoulli draw of
        ``detection_probability`` succeeds (independent misses).
        """
        c = self.config
        n = truth.x.size
        drop = burst_dropouts(truth.truth_id, truth.t[truth.frame], c.dropout_fraction,
                              c.dropout_mean_s, rng)
        hit = rng.random(n) < c.detection_probability
        return self.in_view(truth.x, truth.y) & ~drop & hit

    def clutter(self, truth: FrameTruth, rng: np.random.Generator) -> Rows:
        """``Poisson(clutter_per_frame)`` false static points per frame, uniform over the
        covered area."""
        c = self.config
        K = truth.K
        n_clutter = rng.poisson(c.clutter_per_frame, K) if K else np.zeros(0, np.int64)
        kc = np.repeat(np.arange(K), n_clutter).astype(np.int64)
        r0, r1 = c.min_range_m, c.max_range_m
        rc = np.sqrt(rng.uniform(r0 * r0, r1 * r1, kc.size))
        lo, hi = np.deg2rad(c.fov_deg)
        az = rng.uniform(lo, hi, kc.size)
        xc, yc = rc * np.cos(az), rc * np.sin(az)
        om = truth.yaw_rate[kc]
        z = np.zeros(kc.size)
        return Rows(frame=kc, x=xc, y=yc, vx=-truth.ego_velocity[kc, 0] + om * yc,
                     vy=-truth.ego_velocity[kc, 1] - om * xc,
                     truth_id=np.full(kc.size, CLUTTER_ID, np.int64), heading=z, length=z,
                     width=z, real=np.zeros(kc.size, bool))

    def false_objects(self, truth: FrameTruth, rng: np.random.Generator) -> Rows:
        """False objects (clutter; the radar adds ghosts)."""
        return self.clutter(truth, rng)

    def measure(self, truth: FrameTruth, rng: np.random.Generator) -> Detections:
        """Simulate the sensor's object lists over a run.

        :meth:`detected` selects the reported rows of ``truth``, :meth:`false_objects`
        adds clutter (and ghosts), :meth:`corrupt` applies the error model to them all.

        Parameters
        ----------
        truth : FrameTruth
            True objects at the frames of the run.
        rng : numpy.random.Generator
            Source of all draws.

        Returns
        -------
        Detections
        """
        seen = self.detected(truth, rng)
        real = Rows(frame=truth.frame[seen], x=truth.x[seen], y=truth.y[seen],
                     vx=truth.vx[seen], vy=truth.vy[seen], truth_id=truth.truth_id[seen],
                     heading=truth.heading[seen], length=truth.length[seen],
                     width=truth.width[seen], real=np.ones(int(seen.sum()), bool))
        false = self.false_objects(truth, rng)
        rows = Rows(**{f: np.concatenate((getattr(real, f), getattr(false, f)))
                        for f in Rows.__dataclass_fields__})
        x, y, vx, vy = self.corrupt(rows, truth, rng)
        order = np.lexsort((rng.random(rows.frame.size), rows.frame))
        return Detections(frame=rows.frame[order], x=x[order], y=y[order], vx=vx[order],
                          vy=vy[order], truth_id=rows.truth_id[order])

    @abstractmethod
    def corrupt(self, rows: Rows, truth: FrameTruth,
                rng: np.random.Generator) -> tuple[FloatArray, FloatArray, FloatArray,
                                                   FloatArray]:
        """The error model: measured ``(x, y, vx, vy)`` of the reported rows."""


def object_key(rows: Rows) -> IntArray:
    """An id per row for the per-object processes: the object, or a unique negative id
    for each false object (which has no history)."""
    key = rows.truth_id.copy()
    false = ~rows.real
    key[false] = -1 - np.arange(int(false.sum()))
    return key
