"""Constant-velocity motion (the paper's model, section II)."""

from __future__ import annotations

from typing import ClassVar

import numpy as np

from trackfw.fast import layout as kernels
from trackfw.fast.spec import KernelSpec
from trackfw.kalman import Array
from trackfw.motion.base import MotionModel


class ConstantVelocity(MotionModel):
    """Constant velocity in the plane, state ``[x, y, vx, vy]``.

    ``F = [[1, 0, dt, 0], [0, 1, 0, dt], [0, 0, 1, 0], [0, 0, 0, 1]]``.
    """

    state_names: ClassVar[tuple[str, ...]] = ("x", "y", "vx", "vy")
    order: ClassVar[int] = 1

    def transition(self, dt: float) -> Array:
        F = np.eye(4)
        F[0, 2] = F[1, 3] = dt
        return F

    def kernel(self, state_names: tuple[str, ...] | None = None) -> KernelSpec | None:
        return self._model_kernel(kernels.MOTION_CV, ConstantVelocity, state_names)
