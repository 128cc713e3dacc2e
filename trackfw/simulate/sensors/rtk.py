"""The RTK receivers: their parameters (:class:`RtkConfig`) and error model (:class:`RtkModel`).

RTK receivers of the ego and the target: Gaussian errors on position, velocity,
heading and yaw rate.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from pydantic import NonNegativeFloat, PositiveFloat

from trackfw.simulate.params import Frozen
from trackfw.simulate.sensors.base import FloatArray
from trackfw.simulate.trajectory import VehicleStates

__all__ = ["RtkConfig", "RtkModel", "RtkSamples"]


class RtkConfig(Frozen):
    """RTK receivers of the ego and the target (synchronised, same clock).

    Its error model is :class:`RtkModel` (this module).

    Attributes
    ----------
    rate_hz : float
        Sample rate, Hz; samples at ``k / rate_hz`` from 0 to the scenario duration.
    position_noise_m : float
        Standard deviation of the error on east and on north, m.
    velocity_noise_mps : float
        Standard deviation of the error on v_east and on v_north, m/s.
    heading_noise_deg : float
        Standard deviation of the heading error, degrees.
    yaw_rate_noise_deg_s : float
        Standard deviation of the error on the ego ``yaw_rate`` column, degrees/s.
    """

    rate_hz: PositiveFloat = 50.0
    position_noise_m: NonNegativeFloat = 0.02
    velocity_noise_mps: NonNegativeFloat = 0.02
    heading_noise_deg: NonNegativeFloat = 0.05
    yaw_rate_noise_deg_s: NonNegativeFloat = 0.05


@dataclass(frozen=True)
class RtkSamples:
    """RTK samples of one vehicle (arrays of shape (K,)), columns of ``*_rtk`` tables."""

    east: FloatArray
    north: FloatArray
    v_east: FloatArray
    v_north: FloatArray
    heading: FloatArray
    yaw_rate: FloatArray


class RtkModel:
    """RTK receiver: independent Gaussian errors on each output.

    The receiver measures its antenna, at ``antenna_m`` in the vehicle's body frame:
    ``p_A = p + R(psi) a``, ``v_A = v + psi' (-a_y', a_x')`` with ``a' = R(psi) a``.
    Each output gets white noise: ``position_noise_m`` on east and north,
    ``velocity_noise_mps`` on the velocity components, ``heading_noise_deg`` on the
    heading and ``yaw_rate_noise_deg_s`` on the yaw rate. Ego and target receivers
    share one clock (synchronised, no latency).

    Parameters
    ----------
    config : RtkConfig
        The parameters (:class:`RtkConfig`, above).
    """

    def __init__(self, config: RtkConfig) -> None:
        self.config = config

    def sample_times(self, duration_s: float) -> FloatArray:
        """Sample times ``k / rate_hz`` from 0 up to and including ``duration_s``, s."""
        return np.arange(int(np.floor(duration_s * self.config.rate_hz + 1e-9)) + 1) / (
            self.config.rate_hz)

    def measure(self, states: VehicleStates, rng: np.random.Generator,
                antenna_m: tuple[float, float] = (0.0, 0.0)) -> RtkSamples:
        """Measure a vehicle's true states (at the sample times).

        Parameters
        ----------
        states : VehicleStates
            True states at the sample times.
        rng : numpy.random.Generator
            Source of the noise.
        antenna_m : (float, float)
            Antenna position in the body frame, m.

        Returns
        -------
        RtkSamples
        """
        c = self.config
        n = states.east.size
        e = rng.standard_normal((6, n))
        ch, sh = np.cos(states.heading), np.sin(states.heading)
        ax = ch * antenna_m[0] - sh * antenna_m[1]
        ay = sh * antenna_m[0] + ch * antenna_m[1]
        return RtkSamples(
            east=states.east + ax + c.position_noise_m * e[0],
            north=states.north + ay + c.position_noise_m * e[1],
            v_east=states.v_east - states.yaw_rate * ay + c.velocity_noise_mps * e[2],
            v_north=states.v_north + states.yaw_rate * ax + c.velocity_noise_mps * e[3],
            heading=states.heading + np.deg2rad(c.heading_noise_deg) * e[4],
            yaw_rate=states.yaw_rate + np.deg2rad(c.yaw_rate_noise_deg_s) * e[5],
        )
