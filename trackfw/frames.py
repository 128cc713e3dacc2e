"""The unit of work of a tracker: one sensor frame, as arrays.

Produced by :func:`trackfw.recording.iter_frames` (or by a user's own source) and
consumed by :meth:`trackfw.Tracker.update`.
"""

from __future__ import annotations

import math
import numbers
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from trackfw.errors import FrameError, clip


@dataclass(frozen=True)
class SensorFrame:
    """One frame of one sensor, validated at construction.

    ``z`` and ``object_id`` are taken as float64 and int64 arrays (converted if given
    otherwise); a wrong shape, a non-finite value in ``z``, ``t``, ``speed_mps`` or
    ``yaw_rate_rps``, or a bad coverage raises :class:`~trackfw.errors.FrameError` in
    one line naming the field. A frame that gets through is one the tracker can process.

    Attributes
    ----------
    t : float
        Frame time, s.
    sensor : str
        Sensor name (key of ``recording.yaml: sensors``).
    frame : int
        The sensor's frame counter.
    z : ndarray, shape (M, m)
        Measurements, columns in the order of ``measures``. Velocities are already in the
        ``relative_rate`` convention (converted from the sensor's own convention).
    measures : tuple of str
        Column names of ``z`` (for example ``("x", "y", "vx", "vy")``).
    object_id : ndarray of int64, shape (M,)
        The sensor's own object ids, -1 where unknown.
    speed_mps : float
        Ego speed along x from the CAN odometry (last sample at or before ``t``).
    yaw_rate_rps : float
        Ego yaw rate from the CAN odometry (last sample at or before ``t``).
    kind : str
        The sensor's kind from ``recording.yaml`` (``lidar``, ``radar``, ...).
    fov_deg : (float, float)
        Azimuth interval the sensor covers, degrees, ego frame.
    max_range_m : float
        The sensor's maximum range, m.
    """

    t: float
    sensor: str
    frame: int
    z: NDArray[np.float64]
    measures: tuple[str, ...]
    object_id: NDArray[np.int64]
    speed_mps: float
    yaw_rate_rps: float
    kind: str = "other"
    fov_deg: tuple[float, float] = (-180.0, 180.0)
    max_range_m: float = float("inf")

    def __post_init__(self) -> None:
        where = f"SensorFrame(sensor {clip(self.sensor)}, frame {clip(self.frame)})"
        z, oid = self.z, self.object_id
        if not (isinstance(z, np.ndarray) and z.dtype == np.float64):
            try:
                z = np.asarray(z, dtype=np.float64)
            except (TypeError, ValueError):
                raise FrameError(f"{where}.z: expected an (M, m) array of numbers, got "
                                 f"{clip(self.z)}") from None
            object.__setattr__(self, "z", z)
        m = len(self.measures)
        if z.ndim != 2 or z.shape[1] != m:
            raise FrameError(f"{where}.z: expected shape (M, {m}) for measures "
                             f"{clip(list(self.measures))}, got {z.shape}")
        if not np.isfinite(z).all():
            i, j = np.argwhere(~np.isfinite(z))[0]
            raise FrameError(f"{where}.z: non-finite value {z[i, j]} at row {i}, column "
                             f"{clip(self.measures[j])}")
        if not (isinstance(oid, np.ndarray) and oid.dtype == np.int64):
            try:
                oid = np.asarray(oid)
                if oid.size and not np.issubdtype(oid.dtype, np.integer):
                    raise TypeError
                oid = oid.astype(np.int64)
            except (TypeError, ValueError):
                raise FrameError(f"{where}.object_id: expected an (M,) array of integers, "
                                 f"got {clip(self.object_id)}") from None
            object.__setattr__(self, "object_id", oid)
        if oid.shape != (z.shape[0],):
            raise FrameError(f"{where}.object_id: expected shape ({z.shape[0]},), got "
                             f"{oid.shape}")
        for name in ("t", "speed_mps", "yaw_rate_rps"):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, numbers.Real) \
                    or not math.isfinite(value):
                raise FrameError(f"{where}.{name}: expected a finite number, got {clip(value)}")
        lo, hi = self.fov_deg
        if not (-360.0 <= lo < hi <= 360.0) or not self.max_range_m > 0:
            raise FrameError(f"{where}.fov_deg: expected lo < hi within [-360, 360] and "
                             f"max_range_m > 0, got {clip(self.fov_deg)}, "
                             f"{clip(self.max_range_m)}")

    @property
    def M(self) -> int:
        return int(self.z.shape[0])
