"""The paper's ego-motion compensation (section III (a)), in the physically right direction."""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from trackfw import kalman
from trackfw.ego.base import EgoCompensation
from trackfw.fast import layout as kernels
from trackfw.fast.spec import KernelSpec, unchanged_verbs
from trackfw.geometry import frame_rotation
from trackfw.kalman import Array


@lru_cache(maxsize=64)
def _paper_map(state_names: tuple[str, ...], speed_mps: float, yaw_rate_rps: float,
               dt: float) -> tuple[Array, Array]:
    """``(shift, T)`` of :class:`PaperEgoCompensation` (cached by value: read only)."""
    theta = yaw_rate_rps * dt
    d = speed_mps * dt
    shift = np.zeros(len(state_names))
    shift[state_names.index("x")] = d * np.cos(theta)
    shift[state_names.index("y")] = d * np.sin(theta)
    T = frame_rotation(state_names, -theta)
    shift.flags.writeable = T.flags.writeable = False
    return shift, T


class PaperEgoCompensation(EgoCompensation):
    """``theta = omega * dt``, ``d = v * dt``; subtract the ego displacement, then rotate.

    With the predicted state ``x^-`` (CV prediction in the old frame)::

        p' = R(-theta) (p^- - d (cos theta, sin theta)),   v' = R(-theta) v^-,
        P' = T P^- T^T,   T = blockdiag(R(-theta), R(-theta)).

    The paper writes ``R_theta``. A world-fixed point is seen rotated by ``-theta`` when the
    ego turns by ``+theta`` (counter-clockwise), so the rotation is ``R(-theta)``; with
    ``R(+theta)`` a turning ego would see a fixed post swing the wrong way. The ego
    displacement ``d (cos theta, sin theta)`` is the paper's approximation of the chord of
    the arc (whose direction is ``theta / 2``); see ``trackfw.ego`` for the exact model.
    """

    def compensate(self, x: Array, P: Array, state_names: tuple[str, ...], speed_mps: float,
                   yaw_rate_rps: float, dt: float) -> tuple[Array, Array]:
        shift, T = _paper_map(state_names, speed_mps, yaw_rate_rps, dt)
        x_new = (x - shift) @ T.T
        P_new = kalman.symmetrize(kalman.right_matmul(T @ P, T.T))
        return x_new, P_new

    def kernel(self) -> KernelSpec | None:
        if not unchanged_verbs(self, PaperEgoCompensation, ("compensate",)):
            return None
        return KernelSpec(kernels.EGO_PAPER)
