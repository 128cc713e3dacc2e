"""No ego compensation: for states whose velocity is the relative rate of the ego frame."""

from __future__ import annotations

from typing import ClassVar

from trackfw.ego.base import EgoCompensation
from trackfw.fast import layout as kernels
from trackfw.fast.spec import KernelSpec, unchanged_verbs
from trackfw.geometry import VelocityFrame
from trackfw.kalman import Array


class NoEgoCompensation(EgoCompensation):
    """The identity. With the tracker's ``velocity="relative_rate"`` the state already
    lives in the moving ego frame (``r`` and ``dr/dt``), and the constant-velocity
    assumption is made for the relative motion itself, so nothing is to be compensated."""

    state_velocity: ClassVar[VelocityFrame] = "relative_rate"

    def compensate(self, x: Array, P: Array, state_names: tuple[str, ...], speed_mps: float,
                   yaw_rate_rps: float, dt: float) -> tuple[Array, Array]:
        return x, P

    def kernel(self) -> KernelSpec | None:
        if not unchanged_verbs(self, NoEgoCompensation, ("compensate",)):
            return None
        return KernelSpec(kernels.EGO_NONE)
