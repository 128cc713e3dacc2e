"""Exact ego-motion compensation: the ego moves on its arc over the step."""

from __future__ import annotations

import numpy as np

from trackfw import kalman
from trackfw.ego.base import EgoCompensation
from trackfw.fast import layout as kernels
from trackfw.fast.spec import KernelSpec, unchanged_verbs
from trackfw.geometry import frame_rotation
from trackfw.kalman import Array


def arc_displacement(speed_mps: float, yaw_rate_rps: float, dt: float) -> tuple[float, float]:
    """Ego displacement over ``dt`` at constant speed and yaw rate, in the old ego frame.

    ``(v/omega sin theta, v/omega (1 - cos theta))``, ``theta = omega dt``; the limit
    ``(v dt, 0)`` for ``omega -> 0`` is evaluated without cancellation.
    """
    theta = yaw_rate_rps * dt
    d = speed_mps * dt
    if abs(theta) < 1e-6:
        return d * (1.0 - theta * theta / 6.0), d * theta / 2.0
    return d * np.sin(theta) / theta, d * (1.0 - np.cos(theta)) / theta


class ExactEgoCompensation(EgoCompensation):
    """``p' = R(-theta) (p^- - D)``, ``v' = R(-theta) v^-`` with the exact arc chord ``D``.

    For a target at constant over-ground velocity and an ego at constant speed and yaw
    rate over the step, the compensated constant-velocity prediction equals the truth
    (tests/test_ego.py checks it to 1e-9). ``P' = T P^- T^T`` (the map is affine, so the
    Jacobian is ``T``).
    """

    def compensate(self, x: Array, P: Array, state_names: tuple[str, ...], speed_mps: float,
                   yaw_rate_rps: float, dt: float) -> tuple[Array, Array]:
        dx, dy = arc_displacement(speed_mps, yaw_rate_rps, dt)
        shift = np.zeros(len(state_names))
        shift[state_names.index("x")] = dx
        shift[state_names.index("y")] = dy
        T = frame_rotation(state_names, -yaw_rate_rps * dt)
        return (x - shift) @ T.T, kalman.symmetrize(kalman.right_matmul(T @ P, T.T))

    def kernel(self) -> KernelSpec | None:
        if not unchanged_verbs(self, ExactEgoCompensation, ("compensate",)):
            return None
        return KernelSpec(kernels.EGO_EXACT)
