"""Base of the sensor models: ``measure`` (state to measurement) and ``initiate``
(measurement to state, for new tracks).

A sensor model sees the Cartesian ego-frame quantities the recording format speaks of:
``s = [x, y, vx, vy]`` with the ``relative_rate`` velocity (what the sensor observes).
The tracker maps its own state to ``s`` (an affine map: the velocity frame's conversion
and the selection of those four components) and back, so a sensor model works with any
motion model and either tracking frame.
"""

from __future__ import annotations

from abc import abstractmethod
from dataclasses import dataclass
from functools import lru_cache

import numpy as np
from pydantic import Field

from trackfw.components import Component
from trackfw.fast.spec import KernelSpec
from trackfw.kalman import Array
from trackfw.physical import MAX_VARIANCE
from trackfw.sensors.errors import SensorError

#: the quantities a sensor model works with, in this order
SENSOR_STATE = ("x", "y", "vx", "vy")


@dataclass(frozen=True)
class MeasurementPrediction:
    """The predicted measurements of ``N`` tracks.

    Attributes
    ----------
    z_pred : (N, m)
        Predicted measurements.
    Pzz : (N, m, m)
        Their covariance without the sensor noise (``H P H^T`` for a linear sensor).
    Psz : (N, 4, m)
        Cross-covariance of ``s = [x, y, vx, vy]`` and the measurement.
    R : (m, m) or (N, m, m)
        Sensor noise, shared by the ``N`` tracks or one per track (a noise that depends
        on where the object is).
    angular : tuple of int
        Columns holding angles (rad): their innovations are wrapped to [-pi, pi).
    H : (m, 4) or None
        The measurement matrix of a linear sensor (in ``s``), None for a non-linear one.
    """

    z_pred: Array
    Pzz: Array
    Psz: Array
    R: Array
    angular: tuple[int, ...] = ()
    H: Array | None = None


@lru_cache(maxsize=64)
def _diagonal(var: tuple[float, ...], n: int) -> Array:
    """``diag(var[:n])`` (cached: read only)."""
    D = np.diag(np.asarray(var, dtype=float)[:n])
    D.flags.writeable = False
    return D


class SensorModel(Component):
    """What the tracker knows about one sensor: its measurement model and noises.

    ``process_noise_var`` is the diagonal of the paper's ``P_S``: the process noise added
    at each prediction to a frame of this sensor, one entry per state component of the
    motion model, in (m)^2 and (m/s)^2 for ``[x, y, vx, vy]``.

    ``error`` (:mod:`trackfw.sensors.errors`) makes the error of some measured columns
    correlated in time (a bias or a Gauss-Markov process) on top of the white noise the
    model itself states; the tracker estimates it per track (state augmentation). The
    model's ``measure`` and ``initiate`` do not see it: the tracker adds the error states
    to the prediction (:meth:`trackfw.Tracker.error_layout`).
    """

    process_noise_var: tuple[float, ...] | None = Field(
        default=None,
        description="diagonal of P_S, one variance per state component (needed when the "
                    "motion model uses process_noise='sensor', the paper's)")
    unmeasured_var: float = Field(
        default=100.0, gt=0, le=MAX_VARIANCE,
        description="variance given at birth to state components the sensor does not measure")
    error: SensorError | None = Field(
        default=None,
        description="correlated error of some measured columns (trackfw.sensors.errors: "
                    "GaussMarkovError, RandomWalkBias): the tracker then carries one error "
                    "state per column and track; None = white noise only (N_S)")

    @abstractmethod
    def measure(self, s: Array, Ps: Array, measures: tuple[str, ...]) -> MeasurementPrediction:
        """Predicted measurements of tracks whose ``s = [x, y, vx, vy]`` is ``s`` (N, 4)
        with covariance ``Ps`` (N, 4, 4), for a frame with columns ``measures``."""

    @abstractmethod
    def initiate(self, z: Array, measures: tuple[str, ...]) -> tuple[Array, Array]:
        """``s`` (K, 4) and its covariance (K, 4, 4) of new tracks started from the
        detections ``z`` (K, m); unobserved components get ``unmeasured_var``."""

    def adapted_to(self, measures: tuple[str, ...]) -> SensorModel | None:
        """This model for a sensor whose frames report ``measures``: itself when it
        handles them, a copy restricted to them, or None when it cannot (the recording is
        then refused, naming the sensor). The default trusts the model: itself."""
        return self

    def process_noise(self, n: int) -> Array:
        """``P_S`` as an (n, n) matrix (read only)."""
        if self.process_noise_var is None:
            raise ValueError("this sensor has no process_noise_var (P_S)")
        return _diagonal(tuple(self.process_noise_var), n)

    def kernel(self, measures: tuple[str, ...]) -> KernelSpec | None:
        """The compiled kernel of this sensor model for frames with columns ``measures``
        (:mod:`trackfw.fast`), or None."""
        return None
