"""Interacting multiple models (Blom & Bar-Shalom 1988; Bar-Shalom, Li & Kirubarajan
2001, sec. 11.6.6)."""

from __future__ import annotations

from dataclasses import replace
from functools import cached_property
from typing import ClassVar

import numpy as np
from numpy.typing import NDArray
from pydantic import Field, field_validator, model_validator

from trackfw import kalman
from trackfw.association.base import Association
from trackfw.fast import layout as kernels
from trackfw.fast.spec import KernelSpec, unchanged_verbs
from trackfw.kalman import Array
from trackfw.motion.base import Compensate, Measure, MotionModel, PredictedMeasurement
from trackfw.physical import MAX_VARIANCE
from trackfw.sensors.errors import SensorError
from trackfw.tracks import TrackTable

_REQUIRED = ("x", "y", "vx", "vy")


def gaussian_log_likelihood(y: Array, S: Array) -> Array:
    """(K,) ``log N(y; 0, S)`` of innovations ``y`` (K, m) with covariances ``S``
    (K, m, m)."""
    L = np.asarray(np.linalg.cholesky(S), float)
    d2 = kalman.whitened_sq(y, L)
    return np.asarray(-0.5 * (d2 + 2 * np.log(np.diagonal(L, axis1=1, axis2=2)).sum(axis=1)
                              + y.shape[1] * np.log(2 * np.pi)))


class InteractingMultipleModel(MotionModel):
    """An IMM over any set of motion models, with a Markov transition matrix.

    The common state holds every component of every model (for example CV and CA give
    ``[x, y, vx, vy, ax, ay]``). A model predicts its own components; the components it
    does not have are reset after its prediction to zero mean with ``unmodelled_var``
    and no correlation (so a CV mode asserts nothing about acceleration). Every model must
    have ``x, y, vx, vy``: an IMM over states that need a conversion (a polar velocity,
    say) is refused at build time.

    The whole cycle lives here, in the motion family's verbs: :meth:`predict_tracks`
    mixes with ``transition_matrix`` (``p_ij = P(model j at k | model i at k-1)``),
    predicts every model and applies the ego compensation to each of them;
    :meth:`correct_tracks` corrects every model with the associated detection, updates
    the model probabilities from the per-model likelihoods, and both give the
    moment-matched mixture as the track's ``x, P``. The per-model states live in the
    track table (``mode_x, mode_P, mode_prob``). The correction takes one detection per
    track: a soft association (PDA, JPDA) is refused at build time
    (``accepts_soft_association = False``).

    ``birth_var`` (the variance at birth of the components no sensor initialises, such
    as a constant-turn mode's ``omega``) is the IMM's own, over the common state; its
    models may not set one.
    """

    accepts_soft_association: ClassVar[bool] = False

    models: list[MotionModel]
    transition_matrix: list[list[float]]
    initial_probabilities: list[float] | None = None
    unmodelled_var: float = Field(default=1.0, gt=0, le=MAX_VARIANCE)
    per_model_association: bool = Field(
        default=False,
        description="the cost and the gate of a pair from the likeliest of the track's "
                    "per-model predictions (admitted if any model's gate admits it; its "
                    "least cost among those) instead of from their mixture: a post whose "
                    "mixture drifted with the turn model's velocity while unseen is still "
                    "where its stationary model keeps it. The numpy path only")
    per_model_min_probability: float = Field(
        default=0.0, ge=0, le=0.5,
        description="with per_model_association: only the models of a track whose "
                    "probability is at least this take part (at most 1/r, so that one "
                    "always does): a moving car's all but impossible stationary model does "
                    "not take the detections of what stands where it was last seen")
    per_model_after_s: float = Field(
        default=0.0, ge=0,
        description="with per_model_association: only tracks whose last hit is at least "
                    "this old (s) associate per model; the others by their mixture (an "
                    "object back in view, not the traffic in view)")

    @field_validator("models")
    @classmethod
    def _check_models(cls, v: list[MotionModel]) -> list[MotionModel]:
        if len(v) < 2:
            raise ValueError(f"an IMM needs at least two models, got {len(v)}")
        for m in v:
            if isinstance(m, InteractingMultipleModel):
                raise ValueError("an IMM cannot contain another IMM")
            missing = [c for c in _REQUIRED if c not in m.state_names]
            if missing:
                raise ValueError(f"model {type(m).__name__} with state {list(m.state_names)} "
                                 f"lacks {missing}: an IMM needs every model in x, y, vx, vy "
                                 f"(a state that needs a conversion is not supported)")
            if m.birth_var:
                raise ValueError(f"model {type(m).__name__} sets birth_var {m.birth_var}: "
                                 f"tracks are born in the IMM's common state, so set birth_var "
                                 f"on the InteractingMultipleModel")
        return v

    @model_validator(mode="after")
    def _check_matrix(self) -> InteractingMultipleModel:
        r = len(self.models)
        if self.per_model_min_probability > 1.0 / r:
            raise ValueError(f"per_model_min_probability ({self.per_model_min_probability}) "
                             f"must be at most 1/{r} (one of the {r} models always takes part)")
        Pi = np.asarray(self.transition_matrix, dtype=float)
        if Pi.shape != (r, r):
            raise ValueError(f"transition_matrix must be {r}x{r} for {r} models, got shape "
                             f"{list(Pi.shape)}")
        if np.any(Pi < 0) or not np.allclose(Pi.sum(axis=1), 1.0, atol=1e-9):
            raise ValueError(f"transition_matrix rows must be probabilities summing to one, "
                             f"got row sums {Pi.sum(axis=1).round(12).tolist()}")
        if self.initial_probabilities is not None:
            mu = np.asarray(self.initial_probabilities, float)
            if mu.shape != (r,) or np.any(mu < 0) or abs(mu.sum() - 1) > 1e-9:
                raise ValueError(f"initial_probabilities must be {r} probabilities summing "
                                 f"to one, got {self.initial_probabilities}")
        return self

    # -- the common state -------------------------------------------------------------
    @cached_property
    def _names(self) -> tuple[str, ...]:
        names: list[str] = []
        for m in self.models:
            names += [c for c in m.state_names if c not in names]
        return tuple(names)

    @property  # type: ignore[misc,override]
    def state_names(self) -> tuple[str, ...]:  # type: ignore[override]
        return self._names

    @property
    def r(self) -> int:
        return len(self.models)

    @property
    def uses_sensor_noise(self) -> bool:
        return any(m.uses_sensor_noise for m in self.models)

    @property
    def associates_per_model(self) -> bool:
        return self.per_model_association

    @property
    def association_min_probability(self) -> float:
        return self.per_model_min_probability

    @property
    def association_after_s(self) -> float:
        return self.per_model_after_s

    @cached_property
    def Pi(self) -> Array:
        return np.asarray(self.transition_matrix, dtype=float)

    @cached_property
    def mu0(self) -> Array:
        if self.initial_probabilities is None:
            return np.full(self.r, 1.0 / self.r)
        return np.asarray(self.initial_probabilities, dtype=float)

    @cached_property
    def _index(self) -> list[NDArray[np.intp]]:
        return [np.array([self._names.index(c) for c in m.state_names], dtype=np.intp)
                for m in self.models]

    def transition(self, dt: float) -> Array:  # pragma: no cover - not used for an IMM
        raise NotImplementedError("an IMM has one transition per model")

    # -- the cycle over a track table ----------------------------------------------------
    def initial_tracks(self) -> TrackTable:
        """An empty multiple-model table; new tracks start with ``initial_probabilities``."""
        return TrackTable.empty(self.n, self.mu0)

    def predict_tracks(self, tracks: TrackTable, dt: float, Q: Array | None,
                       compensate: Compensate) -> TrackTable:
        """Mixing, per-model prediction, ego compensation of every model, mixture."""
        assert tracks.mode_x is not None and tracks.mode_P is not None
        assert tracks.mode_prob is not None
        x0, P0, c = self.mix(tracks.mode_x, tracks.mode_P, tracks.mode_prob)
        mx, mP = self.predict(x0, P0, dt, Q)
        N, r, n = mx.shape
        fx, fP = compensate(mx.reshape(N * r, n), mP.reshape(N * r, n, n))
        mx, mP = fx.reshape(N, r, n), fP.reshape(N, r, n, n)
        x, P = self.combine(mx, mP, c)
        return replace(tracks, x=x, P=P, mode_x=mx, mode_P=mP, mode_prob=c)

    def correct_tracks(self, tracks: TrackTable, association: Association, z: Array,
                       predicted: PredictedMeasurement,
                       measure: Measure) -> tuple[TrackTable, Array, Array]:
        """Every model of each associated track corrected with its detection (the
        sensor's prediction of the models from ``measure``), model probabilities from the
        per-model likelihoods (:meth:`posterior`), and the mixture (:meth:`combine`).
        Returns the table with the corrected models and probabilities, and the mixture
        of the ``K`` associated tracks."""
        ti, di = association.track_index, association.detection_index
        if not len(ti):
            return tracks, tracks.x[:0], tracks.P[:0]
        if association.weights is not None:
            raise ValueError("InteractingMultipleModel.correct_tracks takes one detection "
                             "per track, got a soft association (weights)")
        assert tracks.mode_x is not None and tracks.mode_P is not None
        assert tracks.mode_prob is not None
        K, r, n = len(ti), self.r, tracks.n
        mx = tracks.mode_x[ti].reshape(K * r, n)
        mP = tracks.mode_P[ti].reshape(K * r, n, n)
        pm = measure(mx, mP)
        y = kalman.wrap_angles(np.repeat(z[di], r, axis=0) - pm.z_pred, pm.angular)
        xu, Pu = kalman.gain_update(mx, mP, y, pm.Pzz, pm.Pxz, pm.R, pm.H)
        log_lik = gaussian_log_likelihood(y, pm.Pzz + pm.R)
        mu = self.posterior(tracks.mode_prob[ti], log_lik.reshape(K, r))
        xu, Pu = xu.reshape(K, r, n), Pu.reshape(K, r, n, n)
        x_upd, P_upd = self.combine(xu, Pu, mu)
        mode_x, mode_P, mode_prob = (tracks.mode_x.copy(), tracks.mode_P.copy(),
                                     tracks.mode_prob.copy())
        mode_x[ti], mode_P[ti], mode_prob[ti] = xu, Pu, mu
        return (replace(tracks, mode_x=mode_x, mode_P=mode_P, mode_prob=mode_prob),
                x_upd, P_upd)

    def track_columns(self, tracks: TrackTable) -> dict[str, Array]:
        """``p_mode<j>_<Model>``: the probability of each model, (N,) each."""
        assert tracks.mode_prob is not None
        return {f"p_mode{j}_{model.label}": tracks.mode_prob[:, j]
                for j, model in enumerate(self.models)}

    def with_error_states(self, names: tuple[str, ...],
                          errors: tuple[SensorError, ...]) -> InteractingMultipleModel:
        """The IMM of its models each extended by the error states (every mode carries
        them: they are never reset as unmodelled components)."""
        return type(self).model_validate(
            {**self.fields(), "models": [m.with_error_states(names, errors) for m in self.models]})

    # -- the IMM cycle ------------------------------------------------------------------
    def mix(self, mode_x: Array, mode_P: Array, mode_prob: Array) -> tuple[Array, Array, Array]:
        """Mixing (interaction) step.

        Returns the mixed initial conditions ``x0`` (N, r, n), ``P0`` (N, r, n, n) of each
        model and the predicted model probabilities ``c`` (N, r).
        """
        c = mode_prob @ self.Pi                                        # (N, r)
        w = mode_prob[:, :, None] * self.Pi[None] / np.maximum(c[:, None, :], 1e-300)
        x0 = np.einsum("nij,nik->njk", w, mode_x)                       # (N, r, n)
        d = mode_x[:, :, None, :] - x0[:, None, :, :]                   # (N, i, j, n)
        P0 = np.einsum("nij,nikl->njkl", w, mode_P) + np.einsum(
            "nij,nijk,nijl->njkl", w, d, d)
        return x0, kalman.symmetrize(P0), c

    def predict(self, x: Array, P: Array, dt: float, Q: Array | None) -> tuple[Array, Array]:
        """Predict per-model states: ``x`` (N, r, n), ``P`` (N, r, n, n)."""
        N, r, n = x.shape
        out_x, out_P = np.empty_like(x), np.empty_like(P)
        for j, (model, idx) in enumerate(zip(self.models, self._index, strict=True)):
            sub = np.ix_(idx, idx)
            Qj = None if Q is None else Q[sub]
            xj, Pj = model.predict(x[:, j][:, idx], P[:, j][:, sub[0], sub[1]], dt, Qj)
            out_x[:, j] = 0.0
            out_P[:, j] = 0.0
            out_P[:, j, np.arange(n), np.arange(n)] = self.unmodelled_var
            out_x[:, j][:, idx] = xj
            out_P[:, j, sub[0], sub[1]] = Pj
        return out_x, out_P

    @staticmethod
    def combine(mode_x: Array, mode_P: Array, mode_prob: Array) -> tuple[Array, Array]:
        """The moment-matched mixture ``x`` (N, n), ``P`` (N, n, n)."""
        x = np.einsum("nj,njk->nk", mode_prob, mode_x)
        d = mode_x - x[:, None, :]
        P = np.einsum("nj,njkl->nkl", mode_prob, mode_P) + np.einsum("nj,njk,njl->nkl",
                                                                      mode_prob, d, d)
        return x, kalman.symmetrize(P)

    @staticmethod
    def posterior(c: Array, log_likelihood: Array) -> Array:
        """Model probabilities after an update: ``mu_j ∝ c_j Lambda_j`` (N, r)."""
        logw = np.log(np.maximum(c, 1e-300)) + log_likelihood
        logw -= logw.max(axis=1, keepdims=True)
        w = np.exp(logw)
        return w / w.sum(axis=1, keepdims=True)

    def kernel(self, state_names: tuple[str, ...] | None = None) -> KernelSpec | None:
        """The compiled IMM cycle when every model has a kernel: ``unmodelled_var``,
        the transition matrix and the initial probabilities; the models as parts."""
        verbs = (*self._KERNEL_VERBS, "mix", "combine", "posterior")
        if self.per_model_association or not unchanged_verbs(self, InteractingMultipleModel,
                                                             verbs):
            return None
        parts = tuple(m.kernel(self.state_names) for m in self.models)
        if any(p is None for p in parts):
            return None
        return KernelSpec(kernels.MOTION_IMM,
                          floats=(self.unmodelled_var, *self.Pi.ravel(), *self.mu0),
                          parts=tuple(p for p in parts if p is not None))
