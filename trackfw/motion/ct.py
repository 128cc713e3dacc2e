"""Constant-turn (coordinated turn) motion with unknown turn rate."""

from __future__ import annotations

from functools import lru_cache
from typing import ClassVar

import numpy as np
from pydantic import Field, model_validator

from trackfw import kalman
from trackfw.fast import layout as kernels
from trackfw.fast.spec import KernelSpec
from trackfw.kalman import Array
from trackfw.motion.base import MotionModel, white_noise_block
from trackfw.physical import MAX_VARIANCE

#: below this |omega dt| the turn coefficients come from their Taylor series
_SERIES_BELOW = 0.1


def turn_coefficients(u: Array) -> tuple[Array, Array, Array, Array]:
    """``sin(u)/u``, ``(1 - cos u)/u`` and their derivatives in ``u``, elementwise.

    Exact formulas for ``|u| >= 0.1`` (``1 - cos u`` as ``2 sin^2(u/2)``, without
    cancellation), Taylor series to ``u^8`` below (truncation under 1e-15 relative), so
    ``omega -> 0`` is continuous and free of division by zero.
    """
    u = np.asarray(u, float)
    small = np.abs(u) < _SERIES_BELOW
    us = np.where(small, 1.0, u)          # a safe divisor where the exact form is not used
    u2 = u * u
    sinc = np.where(small, 1 - u2 / 6 * (1 - u2 / 20 * (1 - u2 / 42 * (1 - u2 / 72))),
                    np.sin(us) / us)
    cosc = np.where(small, u / 2 * (1 - u2 / 12 * (1 - u2 / 30 * (1 - u2 / 56 * (
        1 - u2 / 90)))), 2 * np.sin(us / 2) ** 2 / us)
    # d/du sin(u)/u = (u cos u - sin u) / u^2 ; d/du (1 - cos u)/u = (u sin u - (1 - cos u)) / u^2
    dsinc = np.where(small, u * (-1 / 3 + u2 * (1 / 30 + u2 * (-1 / 840 + u2 * (
        1 / 45360 - u2 / 3991680)))), (us * np.cos(us) - np.sin(us)) / us ** 2)
    dcosc = np.where(small, 0.5 + u2 * (-1 / 8 + u2 * (1 / 144 + u2 * (-1 / 5760 + u2 / 403200))),
                     (us * np.sin(us) - 2 * np.sin(us / 2) ** 2) / us ** 2)
    return sinc, cosc, dsinc, dcosc


Terms = tuple[Array, Array, Array, Array, Array, Array]


def _turn_terms(x: Array, dt: float) -> Terms:
    """``sinc, cosc, dsinc, dcosc`` of ``u = omega dt`` and ``cos u, sin u``, per row."""
    u = x[:, 4] * dt
    sinc, cosc, dsinc, dcosc = turn_coefficients(u)
    return sinc, cosc, dsinc, dcosc, np.cos(u), np.sin(u)


def _propagate(x: Array, dt: float, sinc: Array, cosc: Array, dsinc: Array, dcosc: Array,
               c: Array, s: Array) -> Array:
    vx, vy = x[:, 2], x[:, 3]
    out = x.copy()
    out[:, 0] = x[:, 0] + dt * (sinc * vx - cosc * vy)
    out[:, 1] = x[:, 1] + dt * (cosc * vx + sinc * vy)
    out[:, 2] = c * vx - s * vy
    out[:, 3] = s * vx + c * vy
    return out


def _jacobian(x: Array, dt: float, sinc: Array, cosc: Array, dsinc: Array, dcosc: Array,
              c: Array, s: Array) -> Array:
    N = x.shape[0]
    vx, vy = x[:, 2], x[:, 3]
    F = np.zeros((N, 5, 5))
    F[:, 0, 0] = F[:, 1, 1] = F[:, 4, 4] = 1.0
    F[:, 0, 2], F[:, 0, 3] = dt * sinc, -dt * cosc
    F[:, 1, 2], F[:, 1, 3] = dt * cosc, dt * sinc
    F[:, 2, 2], F[:, 2, 3] = c, -s
    F[:, 3, 2], F[:, 3, 3] = s, c
    # d/domega = dt * d/du
    F[:, 0, 4] = dt * dt * (dsinc * vx - dcosc * vy)
    F[:, 1, 4] = dt * dt * (dcosc * vx + dsinc * vy)
    F[:, 2, 4] = dt * (-s * vx - c * vy)
    F[:, 3, 4] = dt * (c * vx - s * vy)
    return F


@lru_cache(maxsize=64)
def _turn_noise(dt: float, accel_psd: float, turn_psd: float, continuous: bool) -> Array:
    """:meth:`ConstantTurn.noise` (cached by value: read only)."""
    block = white_noise_block(1, dt, accel_psd, continuous)
    Q = np.zeros((5, 5))
    Q[:4, :4] = np.kron(block, np.eye(2))
    Q[4, 4] = turn_psd * (dt if continuous else dt * dt)
    Q.flags.writeable = False
    return Q


class ConstantTurn(MotionModel):
    """Coordinated turn in the plane, state ``[x, y, vx, vy, omega]`` (Bar-Shalom, Li &
    Kirubarajan 2001, sec. 11.7.2).

    The velocity turns at the constant rate ``omega`` (rad/s, counter-clockwise
    positive) at constant speed. Over a step ``T`` with ``u = omega T``::

        x'  = x + T (sinc(u) vx - cosc(u) vy)      sinc(u) = sin(u)/u
        y'  = y + T (cosc(u) vx + sinc(u) vy)      cosc(u) = (1 - cos u)/u
        v'  = R(u) v,  omega' = omega

    which is exact for a target on a circle (and the constant-velocity model at
    ``omega = 0``, reached through series without division blow-up). The covariance is
    propagated with the Jacobian ``F = df/dx`` at the prior mean (EKF), batched over
    the tracks: ``P' = F P F^T + Q``.

    Process noise: ``process_noise="sensor"`` takes the sensor's five-entry ``P_S``
    (``x, y, vx, vy, omega``). The white-noise options put the constant-velocity
    white-noise acceleration block (``accel_noise_psd`` per axis, as
    :class:`~trackfw.motion.ConstantVelocity`) on ``x, y, vx, vy`` and independent noise
    on the turn rate: ``Q_omega = turn_rate_noise_psd * T`` for
    ``continuous_white_noise`` (a random walk of the turn rate, spectral density in
    (rad/s^2)^2/Hz) and ``turn_rate_noise_psd * T^2`` for ``discrete_white_noise`` (a
    turn-rate increment ``T nu`` per step, ``nu`` of variance ``turn_rate_noise_psd`` in
    (rad/s^2)^2, Bar-Shalom's ``Gamma``).

    Ego compensation rotates the ``(x, y)`` and ``(vx, vy)`` pairs and leaves ``omega``:
    the rotation rate of the over-ground velocity vector is the same in any frame
    rotated by a constant angle, so with the tracker's ``over_ground`` velocity omega is
    the target's turn rate over ground. With ``velocity="relative_rate"`` the
    model assumes the *relative* velocity turns at a constant rate instead.

    Tracks are born with ``omega = 0`` and variance ``birth_var['omega']`` if set (in
    (rad/s)^2), else the sensor's ``unmeasured_var`` (the unmeasured velocity's, far
    too wide for a turn rate when the velocity prior is wide).
    """

    state_names: ClassVar[tuple[str, ...]] = ("x", "y", "vx", "vy", "omega")
    order: ClassVar[int] = 1

    turn_rate_noise_psd: float | None = Field(
        default=None, ge=0, le=MAX_VARIANCE,
        description="turn-rate noise: spectral density, (rad/s^2)^2/Hz "
                    "(continuous_white_noise), or per-step variance of the turn-rate "
                    "acceleration, (rad/s^2)^2 (discrete_white_noise)")

    @model_validator(mode="after")
    def _check_turn_noise(self) -> ConstantTurn:
        if self.process_noise != "sensor" and self.turn_rate_noise_psd is None:
            raise ValueError(f"process_noise={self.process_noise!r} needs turn_rate_noise_psd")
        return self

    def transition(self, dt: float) -> Array:
        """Not defined: the transition is non-linear. :meth:`predict` uses
        :meth:`propagate` (``f``) and :meth:`jacobian` (``F`` at a state)."""
        raise NotImplementedError("ConstantTurn has a state-dependent transition: use "
                                  "propagate(x, dt) and jacobian(x, dt)")

    def propagate(self, x: Array, dt: float) -> Array:
        """``f(x)``: the states ``x`` (N, 5) after ``dt`` seconds of coordinated turn."""
        return _propagate(x, dt, *_turn_terms(x, dt))

    def jacobian(self, x: Array, dt: float) -> Array:
        """``df/dx`` at ``x`` (N, 5), shape (N, 5, 5)."""
        return _jacobian(x, dt, *_turn_terms(x, dt))

    def noise(self, dt: float) -> Array:
        """The (5, 5) white-noise process covariance of a step of ``dt`` seconds (cached
        by value: read only)."""
        assert self.accel_noise_psd is not None and self.turn_rate_noise_psd is not None
        return _turn_noise(dt, self.accel_noise_psd, self.turn_rate_noise_psd,
                           self.process_noise == "continuous_white_noise")

    def predict(self, x: Array, P: Array, dt: float, Q: Array | None) -> tuple[Array, Array]:
        """EKF prediction of ``N`` states by ``dt`` seconds: ``x' = f(x)``,
        ``P' = F P F^T + Q`` with ``F`` the Jacobian at each prior mean.

        Parameters
        ----------
        x : ndarray, shape (N, 5)
        P : ndarray, shape (N, 5, 5)
        dt : float
            Time step, s (>= 0).
        Q : ndarray, shape (5, 5), or None
            The sensor's ``P_S``, used when ``process_noise="sensor"``.
        """
        if self.uses_sensor_noise:
            if Q is None:
                raise ValueError("process_noise='sensor' needs the sensor's P_S")
            Qk = Q
        else:
            Qk = self.noise(dt)
        terms = _turn_terms(x, dt)      # the turn coefficients once, for f and F
        F = _jacobian(x, dt, *terms)
        P_pred = F @ P @ np.swapaxes(F, -1, -2) + Qk
        return _propagate(x, dt, *terms), kalman.symmetrize(P_pred)

    def kernel(self, state_names: tuple[str, ...] | None = None) -> KernelSpec | None:
        return self._model_kernel(kernels.MOTION_CT, ConstantTurn, state_names,
                                  self.turn_rate_noise_psd or 0.0)
