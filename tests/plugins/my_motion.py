"""A user's own multiple-model motion model, written outside trackfw (used by
test_plugins.py).

A static multiple-model estimator (Magill 1965; Bar-Shalom, Li & Kirubarajan 2001, sec.
11.6.4): a bank of models over ``[x, y, vx, vy]`` that run side by side without
switching (no mixing, unlike an IMM); each model's probability follows its likelihood,
floored at ``min_probability`` so that no model is locked out, and the track's state is
the moment-matched mixture. It subclasses :class:`trackfw.motion.MotionModel` and
implements the cycle's verbs on the track table's mode arrays; nothing in trackfw knows
it.
"""

from __future__ import annotations

from dataclasses import replace
from typing import ClassVar

import numpy as np
from pydantic import Field, field_validator, model_validator

from trackfw import kalman
from trackfw.association import Association
from trackfw.motion import Compensate, Measure, MotionModel, PredictedMeasurement
from trackfw.tracks import TrackTable

Array = np.ndarray
STATE = ("x", "y", "vx", "vy")


def _mixture(mode_x: Array, mode_P: Array, mu: Array) -> tuple[Array, Array]:
    x = np.einsum("nj,njk->nk", mu, mode_x)
    d = mode_x - x[:, None, :]
    P = np.einsum("nj,njkl->nkl", mu, mode_P) + np.einsum("nj,njk,njl->nkl", mu, d, d)
    return x, 0.5 * (P + np.swapaxes(P, -1, -2))


class StaticMultipleModel(MotionModel):
    """Models run in parallel; probabilities from their likelihoods; the mixture."""

    state_names: ClassVar[tuple[str, ...]] = STATE
    order: ClassVar[int] = 1
    accepts_soft_association: ClassVar[bool] = False   # one detection per track

    models: list[MotionModel]
    initial_probabilities: list[float]
    min_probability: float = Field(default=1e-3, ge=0.0, lt=0.5)

    @field_validator("models")
    @classmethod
    def _same_state(cls, v: list[MotionModel]) -> list[MotionModel]:
        if len(v) < 2 or any(m.state_names != STATE for m in v):
            raise ValueError(f"needs at least two models over {list(STATE)}")
        return v

    @model_validator(mode="after")
    def _probabilities(self) -> StaticMultipleModel:
        mu = np.asarray(self.initial_probabilities, float)
        if mu.shape != (len(self.models),) or abs(mu.sum() - 1.0) > 1e-9 or np.any(mu < 0):
            raise ValueError(f"initial_probabilities must be {len(self.models)} probabilities "
                             f"summing to one, got {self.initial_probabilities}")
        return self

    @property
    def uses_sensor_noise(self) -> bool:
        return any(m.uses_sensor_noise for m in self.models)

    def transition(self, dt: float) -> Array:
        raise NotImplementedError("one transition per model")

    def initial_tracks(self) -> TrackTable:
        return TrackTable.empty(4, np.asarray(self.initial_probabilities, float))

    def predict_tracks(self, tracks: TrackTable, dt: float, Q: Array | None,
                       compensate: Compensate) -> TrackTable:
        assert tracks.mode_x is not None and tracks.mode_P is not None
        assert tracks.mode_prob is not None
        N, r, n = tracks.mode_x.shape
        mx, mP = np.empty_like(tracks.mode_x), np.empty_like(tracks.mode_P)
        for j, model in enumerate(self.models):
            mx[:, j], mP[:, j] = model.predict(tracks.mode_x[:, j], tracks.mode_P[:, j], dt, Q)
        fx, fP = compensate(mx.reshape(N * r, n), mP.reshape(N * r, n, n))
        mx, mP = fx.reshape(N, r, n), fP.reshape(N, r, n, n)
        x, P = _mixture(mx, mP, tracks.mode_prob)
        return replace(tracks, x=x, P=P, mode_x=mx, mode_P=mP)

    def correct_tracks(self, tracks: TrackTable, association: Association, z: Array,
                       predicted: PredictedMeasurement,
                       measure: Measure) -> tuple[TrackTable, Array, Array]:
        ti, di = association.track_index, association.detection_index
        if not len(ti):
            return tracks, tracks.x[:0], tracks.P[:0]
        assert tracks.mode_x is not None and tracks.mode_P is not None
        assert tracks.mode_prob is not None
        K, r, n = len(ti), len(self.models), tracks.n
        mx = tracks.mode_x[ti].reshape(K * r, n)
        mP = tracks.mode_P[ti].reshape(K * r, n, n)
        pm = measure(mx, mP)
        y = kalman.wrap_angles(np.repeat(z[di], r, axis=0) - pm.z_pred, pm.angular)
        xu, Pu = kalman.gain_update(mx, mP, y, pm.Pzz, pm.Pxz, pm.R, pm.H)
        S = pm.Pzz + pm.R
        _, logdet = np.linalg.slogdet(S)
        d2 = np.einsum("ki,ki->k", y, np.linalg.solve(S, y[..., None])[..., 0])
        log_lik = (-0.5 * (d2 + logdet)).reshape(K, r)
        logw = np.log(tracks.mode_prob[ti]) + log_lik
        w = np.exp(logw - logw.max(axis=1, keepdims=True))
        mu = np.maximum(w / w.sum(axis=1, keepdims=True), self.min_probability)
        mu /= mu.sum(axis=1, keepdims=True)
        xu, Pu = xu.reshape(K, r, n), Pu.reshape(K, r, n, n)
        x_upd, P_upd = _mixture(xu, Pu, mu)
        mode_x, mode_P, mode_prob = (tracks.mode_x.copy(), tracks.mode_P.copy(),
                                     tracks.mode_prob.copy())
        mode_x[ti], mode_P[ti], mode_prob[ti] = xu, Pu, mu
        return (replace(tracks, mode_x=mode_x, mode_P=mode_P, mode_prob=mode_prob),
                x_upd, P_upd)

    def track_columns(self, tracks: TrackTable) -> dict[str, Array]:
        assert tracks.mode_prob is not None
        return {f"p_model{j}": tracks.mode_prob[:, j] for j in range(len(self.models))}
