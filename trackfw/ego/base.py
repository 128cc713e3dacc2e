"""Base of the ego-motion compensations: one verb, ``compensate``."""

from __future__ import annotations

from abc import abstractmethod
from typing import ClassVar

from trackfw.components import Component
from trackfw.fast.spec import KernelSpec
from trackfw.geometry import VelocityFrame
from trackfw.kalman import Array


class EgoCompensation(Component):
    """Maps predicted states from the ego frame at ``t_{k-1}`` to the frame at ``t_k``.

    Applied by the tracker after :meth:`trackfw.motion.MotionModel.predict`. It sees the
    state names of the motion model so that it can rotate every planar vector.

    ``state_velocity`` declares the velocity frame of the states it is made for (the
    tracker's ``velocity`` must match it): ``over_ground`` for a compensation of the ego's
    displacement and turn, ``relative_rate`` for states that live in the moving ego frame
    already.
    """

    state_velocity: ClassVar[VelocityFrame] = "over_ground"

    @abstractmethod
    def compensate(self, x: Array, P: Array, state_names: tuple[str, ...], speed_mps: float,
                   yaw_rate_rps: float, dt: float) -> tuple[Array, Array]:
        """Express ``N`` states of the old ego frame in the new one.

        Parameters
        ----------
        x : ndarray, shape (N, n)
        P : ndarray, shape (N, n, n)
        state_names : tuple of str
            Names of the ``n`` state components (pairs ``x, y``; ``vx, vy``; ``ax, ay``
            are rotated together).
        speed_mps, yaw_rate_rps : float
            Ego speed and yaw rate from the CAN odometry at the new frame time.
        dt : float
            Time elapsed since the previous frame, s.
        """

    def kernel(self) -> KernelSpec | None:
        """The compiled kernel of this compensation (:mod:`trackfw.fast`), or None."""
        return None
