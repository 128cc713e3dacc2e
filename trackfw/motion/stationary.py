"""A stationary object: zero velocity, the position a slow random walk."""

from __future__ import annotations

from typing import ClassVar

import numpy as np
from pydantic import Field

from trackfw.fast import layout as kernels
from trackfw.fast.spec import KernelSpec
from trackfw.kalman import Array
from trackfw.motion.base import MotionModel
from trackfw.physical import MAX_VARIANCE


class Stationary(MotionModel):
    """An object that does not move, state ``[x, y, vx, vy]``.

    ``F = diag(1, 1, 0, 0)``: the velocity is reset to zero at every step with variance
    ``velocity_var`` (uncorrelated), and the position is a random walk (a step of
    ``dt = 0``, two sensors' frames at one time, changes nothing):
    ``process_noise="continuous_white_noise"`` gives it ``accel_noise_psd * dt`` per
    axis (here the spectral density of a white velocity, m^2/s),
    ``"discrete_white_noise"`` the variance ``accel_noise_psd`` per step (m^2), and
    ``"sensor"`` the sensor's ``P_S`` on the whole state.

    Meant as a mode of an :class:`~trackfw.motion.InteractingMultipleModel` beside the
    models of moving objects (the stationary model of automotive trackers): posts,
    signs and parked cars keep a zero-velocity prediction while they are out of every
    sensor's coverage, instead of drifting with the velocity noise of a few hits. Zero
    velocity means zero in the tracker's velocity frame, so it is a stationary object
    with ``Tracker.velocity="over_ground"`` (the default) and an ego compensation that
    moves the positions with the ego (:class:`~trackfw.ego.ExactEgoCompensation`).
    """

    state_names: ClassVar[tuple[str, ...]] = ("x", "y", "vx", "vy")
    order: ClassVar[int] = 0
    velocity_var: float = Field(
        default=1e-4, gt=0, le=MAX_VARIANCE,
        description="variance of the (zero) velocity after each step, (m/s)^2")

    def transition(self, dt: float) -> Array:
        return np.diag([1.0, 1.0, 0.0, 0.0]) if dt > 0 else np.eye(4)

    def noise(self, dt: float) -> Array:
        assert self.accel_noise_psd is not None
        if dt <= 0:     # no time passes: nothing changes
            return np.zeros((4, 4))
        q = self.accel_noise_psd * (dt if self.process_noise == "continuous_white_noise" else 1.0)
        Q = np.diag([q, q, self.velocity_var, self.velocity_var])
        Q.flags.writeable = False
        return Q

    def kernel(self, state_names: tuple[str, ...] | None = None) -> KernelSpec | None:
        return self._model_kernel(kernels.MOTION_STATIONARY, Stationary, state_names,
                                  second_noise=self.velocity_var)
