"""A motion model over a state extended by the sensors' error states (state augmentation).

The tracker builds it (:meth:`~trackfw.motion.MotionModel.with_error_states`) when a
sensor model has an ``error`` (:mod:`trackfw.sensors.errors`); a user does not configure
it. With the kinematic state ``k`` (the wrapped model's, ``n0`` components) and the error
states ``e`` (``d``), one prediction over ``dt`` is::

    k' = f(k)                     P_kk' = F P_kk F^T + Q     (the wrapped model's predict)
    e' = mu + a (e - mu)          P_ee' = A P_ee A + diag(q),  A = diag(a)
                                  P_ke' = F P_ke A

``F`` is the wrapped model's :meth:`~trackfw.motion.MotionModel.jacobian` at the prior
mean, ``(a, q)`` each error's :meth:`~trackfw.sensors.SensorError.transition`. The
ego compensation (applied after, on the whole state) leaves the error states alone: they
live in the sensor's frame, fixed to the vehicle. The correction is the base model's,
generic in the state: the tracker's prediction of the measurement adds the error states
of the reporting sensor (docs/algorithm.md, "Correlated sensor errors").
"""

from __future__ import annotations

from functools import cached_property

import numpy as np
from pydantic import model_validator

from trackfw import kalman
from trackfw.fast.spec import KernelSpec, unchanged_verbs
from trackfw.kalman import Array
from trackfw.motion.base import MotionModel
from trackfw.sensors.errors import SensorError


class ErrorAugmented(MotionModel):
    """``model`` with the error states ``error_names`` appended, one per column of each
    of ``errors`` in order (see the module notes); the compiled cycle runs it when the
    wrapped model has a kernel (:meth:`kernel`)."""

    model: MotionModel
    error_names: tuple[str, ...]
    errors: tuple[SensorError, ...]

    @model_validator(mode="after")
    def _check_layout(self) -> ErrorAugmented:
        d = sum(e.d for e in self.errors)
        if d != len(self.error_names):
            raise ValueError(f"error_names has {len(self.error_names)} entries for {d} error "
                             f"states")
        clash = set(self.error_names) & set(self.model.state_names)
        if clash:
            raise ValueError(f"error state names {sorted(clash)} are state components of "
                             f"{self.model.label}")
        if self.model.initial_tracks().mode_prob is not None:
            raise ValueError(f"{self.model.label} is a multiple-model filter: extend each of "
                             f"its models (its with_error_states)")
        return self

    @cached_property
    def _names(self) -> tuple[str, ...]:
        return (*self.model.state_names, *self.error_names)

    @property  # type: ignore[misc,override]
    def state_names(self) -> tuple[str, ...]:  # type: ignore[override]
        return self._names

    @property
    def uses_sensor_noise(self) -> bool:
        return self.model.uses_sensor_noise

    @property
    def label(self) -> str:
        return self.model.label

    @cached_property
    def prior_mean(self) -> Array:
        """``mu`` (d,) of every error state."""
        return np.concatenate([e.prior_mean for e in self.errors])

    def dynamics(self, dt: float) -> tuple[Array, Array]:
        """``(a, q)`` (d,) of every error state over ``dt``."""
        aq = [e.transition(dt) for e in self.errors]
        return np.concatenate([a for a, _ in aq]), np.concatenate([q for _, q in aq])

    def transition(self, dt: float) -> Array:
        a, _ = self.dynamics(dt)
        n0, d = self.model.n, len(a)
        F = np.zeros((n0 + d, n0 + d))
        F[:n0, :n0] = self.model.transition(dt)
        F[n0:, n0:] = np.diag(a)
        return F

    def jacobian(self, x: Array, dt: float) -> Array:
        n0 = self.model.n
        a, _ = self.dynamics(dt)
        Fk = np.broadcast_to(self.model.jacobian(x[:, :n0], dt), (x.shape[0], n0, n0))
        F = np.zeros((x.shape[0], n0 + len(a), n0 + len(a)))
        F[:, :n0, :n0] = Fk
        F[:, n0:, n0:] = np.diag(a)
        return F

    def predict(self, x: Array, P: Array, dt: float, Q: Array | None) -> tuple[Array, Array]:
        """The wrapped model's prediction of the kinematic block, the errors' law on the
        error block, and ``F P_ke A`` between them (module notes). ``Q``, the sensor's
        ``P_S`` when ``process_noise="sensor"``, covers the kinematic block (any further
        rows are ignored)."""
        n0 = self.model.n
        Qk = None if Q is None else Q[:n0, :n0]
        xk, Pkk = self.model.predict(x[:, :n0], P[:, :n0, :n0], dt, Qk)
        F = self.model.jacobian(x[:, :n0], dt)
        a, q = self.dynamics(dt)
        mu = self.prior_mean
        out_x = np.empty_like(x)
        out_P = np.empty_like(P)
        out_x[:, :n0] = xk
        out_x[:, n0:] = mu + a * (x[:, n0:] - mu)
        Pke = np.matmul(F, P[:, :n0, n0:]) * a
        out_P[:, :n0, :n0] = Pkk
        out_P[:, :n0, n0:] = Pke
        out_P[:, n0:, :n0] = np.swapaxes(Pke, 1, 2)
        out_P[:, n0:, n0:] = P[:, n0:, n0:] * np.outer(a, a) + np.diag(q)
        return out_x, kalman.symmetrize(out_P)

    def kernel(self, state_names: tuple[str, ...] | None = None) -> KernelSpec | None:
        """The wrapped model's kernel over its components of ``state_names`` (default:
        this model's): the compiled cycle predicts the error states itself, with the
        laws the tracker hands it (:class:`~trackfw.fast.spec.ErrorStates`), and the
        cross-covariance with the wrapped model's Jacobian, as :meth:`predict`."""
        if not unchanged_verbs(self, ErrorAugmented,
                               (*self._KERNEL_VERBS, "jacobian", "dynamics")):
            return None
        return self.model.kernel(state_names or self.state_names)
