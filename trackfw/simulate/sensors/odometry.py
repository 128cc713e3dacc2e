"""The CAN odometry: its parameters (:class:`OdometryConfig`) and error model
(:class:`OdometryModel`).

Speed and yaw rate of the ego with a constant bias and white noise, time-stamped on a
regular clock with a latency.
"""

from __future__ import annotations

import numpy as np
from pydantic import Field, NonNegativeFloat, PositiveFloat

from trackfw.simulate.params import Frozen
from trackfw.simulate.sensors.base import FloatArray, frame_times, measurement_times
from trackfw.simulate.trajectory import VehicleStates

__all__ = ["OdometryConfig", "OdometryModel"]


class OdometryConfig(Frozen):
    """CAN-bus odometry of the ego: speed and yaw rate.

    Its error model is :class:`OdometryModel` (this module).

    Attributes
    ----------
    rate_hz : float
        Sample rate, Hz.
    start_offset_s : float
        Time of the first sample, s.
    speed_noise_mps, speed_bias_mps : float
        Standard deviation of the speed noise, and constant speed bias, m/s.
    yaw_rate_noise_deg_s, yaw_rate_bias_deg_s : float
        Standard deviation of the yaw-rate noise, and constant yaw-rate bias, degrees/s.
    latency_s, latency_jitter_s : float
        A sample describes the ego at ``stamp - latency``, ``latency = max(0, latency_s
        + latency_jitter_s * N(0, 1))`` drawn per sample, s.
    """

    rate_hz: PositiveFloat = 50.0
    start_offset_s: NonNegativeFloat = 0.005
    latency_s: float = Field(default=0.0, ge=0.0, le=1.0)
    latency_jitter_s: float = Field(default=0.002, ge=0.0, le=1.0)
    speed_noise_mps: NonNegativeFloat = 0.05
    speed_bias_mps: float = 0.03
    yaw_rate_noise_deg_s: NonNegativeFloat = 0.1
    yaw_rate_bias_deg_s: float = 0.05


class OdometryModel:
    """CAN odometry: ``speed + speed_bias + N(0, speed_noise^2)`` and the same for yaw rate.

    The biases are constant over a run (as configured); the noise is white. The samples
    are time-stamped on a regular clock and describe the instant ``stamp - latency``
    (:meth:`measurement_times`).

    Parameters
    ----------
    config : OdometryConfig
        The parameters (:class:`OdometryConfig`, above).
    """

    def __init__(self, config: OdometryConfig) -> None:
        self.config = config

    def sample_times(self, duration_s: float) -> FloatArray:
        """Sample time stamps ``start_offset_s + k / rate_hz`` before ``duration_s``, s."""
        return frame_times(self.config.rate_hz, self.config.start_offset_s, duration_s)

    def measurement_times(self, stamps: FloatArray, rng: np.random.Generator) -> FloatArray:
        """The instants the samples describe (see :func:`measurement_times`)."""
        return measurement_times(stamps, self.config.latency_s, self.config.latency_jitter_s,
                                 rng)

    def measure(self, states: VehicleStates,
                rng: np.random.Generator) -> tuple[FloatArray, FloatArray]:
        """Measured ``(speed, yaw_rate)`` (m/s, rad/s) from the ego's true states."""
        c = self.config
        e = rng.standard_normal((2, states.speed.size))
        speed = states.speed + c.speed_bias_mps + c.speed_noise_mps * e[0]
        yaw = (states.yaw_rate + np.deg2rad(c.yaw_rate_bias_deg_s)
               + np.deg2rad(c.yaw_rate_noise_deg_s) * e[1])
        return speed, yaw
