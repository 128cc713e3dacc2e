"""A user's own soft association, written outside trackfw (used by test_plugins.py).

Each track's gated detections are weighted by their Gaussian likelihood against a
constant miss likelihood (a PDA with a fixed clutter term). It declares what the tracker
needs to know: that it is soft (its weights go to the PDA update) and the gate its
weights assume, which the tracker then uses; nothing in trackfw knows it.
"""

from __future__ import annotations

from typing import ClassVar

import numpy as np
from pydantic import Field

from trackfw.association import Association, Associator, PairSet
from trackfw.gating import ChiSquareGate


class LikelihoodWeighted(Associator):
    """``beta_ij ∝ N(nu_ij; 0, S_i)`` over the gated detections, ``beta_i0 ∝
    miss_likelihood``."""

    soft: ClassVar[bool] = True

    gate_probability: float = Field(default=0.99, gt=0.0, lt=1.0)
    miss_likelihood: float = Field(default=1e-3, gt=0.0)

    def required_gate(self) -> ChiSquareGate:
        return ChiSquareGate(probability=self.gate_probability, covariance="innovation")

    def associate(self, pairs: PairSet, cost: np.ndarray, admissible: np.ndarray) -> Association:
        if pairs.K == 0 or not admissible.any():
            return Association.none()
        idx = np.flatnonzero(admissible)
        track, det = pairs.track[idx], pairs.det[idx]
        lik = np.exp(-0.5 * (pairs.d2("innovation")[idx] + pairs.log_det("innovation")[track]
                             + pairs.m * np.log(2 * np.pi)))
        hit, row = np.unique(track, return_inverse=True)
        denom = np.full(hit.size, self.miss_likelihood)
        np.add.at(denom, row, lik)
        weights = np.zeros((hit.size, pairs.M))
        weights[row, det] = lik / denom[row]
        used = np.zeros(pairs.M, dtype=bool)
        used[det] = True
        return Association(track_index=hit.astype(np.intp),
                           detection_index=weights.argmax(axis=1).astype(np.intp),
                           weights=weights, miss_weight=self.miss_likelihood / denom, used=used)
