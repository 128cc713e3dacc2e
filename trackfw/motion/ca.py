"""Constant-acceleration motion."""

from __future__ import annotations

from typing import ClassVar

import numpy as np

from trackfw.fast import layout as kernels
from trackfw.fast.spec import KernelSpec
from trackfw.kalman import Array
from trackfw.motion.base import MotionModel


class ConstantAcceleration(MotionModel):
    """Constant acceleration in the plane, state ``[x, y, vx, vy, ax, ay]``.

    Per axis ``[[1, dt, dt^2/2], [0, 1, dt], [0, 0, 1]]``. Tracks born from a sensor that
    does not measure acceleration start with ``a = 0`` and the sensor's
    ``unmeasured_var``. With ``process_noise="sensor"`` each sensor's ``process_noise_var``
    needs six entries.
    """

    state_names: ClassVar[tuple[str, ...]] = ("x", "y", "vx", "vy", "ax", "ay")
    order: ClassVar[int] = 2

    def transition(self, dt: float) -> Array:
        block = np.array([[1.0, dt, 0.5 * dt * dt], [0.0, 1.0, dt], [0.0, 0.0, 1.0]])
        return np.asarray(np.kron(block, np.eye(2)), float)

    def kernel(self, state_names: tuple[str, ...] | None = None) -> KernelSpec | None:
        return self._model_kernel(kernels.MOTION_CA, ConstantAcceleration, state_names)
