"""Probabilistic data association (Bar-Shalom & Tse 1975; Bar-Shalom & Fortmann 1988)."""

from __future__ import annotations

from typing import ClassVar

import numpy as np
from numpy.typing import NDArray
from pydantic import Field

from trackfw.association.base import Association, Associator
from trackfw.fast import layout as kernels
from trackfw.fast.spec import KernelSpec, unchanged_verbs
from trackfw.gating import ChiSquareGate
from trackfw.kalman import Array
from trackfw.pairs import PairSet


class ProbabilisticDataAssociation(Associator):
    """Every gated detection weighted by its association probability.

    With ``d2_ij`` on the innovation covariance ``S_i`` (whatever the gate uses), the
    parametric PDA weights are (Bar-Shalom, Daum & Huang 2009, eq. 37-39)::

        e_ij  = exp(-d2_ij / 2)
        b_i   = clutter_density (2 pi)^(m/2) sqrt|S_i| (1 - P_D P_G) / P_D
        beta_ij = e_ij / (b_i + sum_j e_ij),   beta_i0 = b_i / (b_i + sum_j e_ij)

    over the detections inside track ``i``'s gate. The gate is the associator's own
    (:meth:`required_gate`: chi-square on ``S_i`` at ``gate_probability`` ``P_G``), so
    the weights and the gate agree by construction.
    Tracks with no gated detection are missed; detections inside any gate start no track.
    The update (``trackfw.kalman.update_pda``) adds the spread-of-innovations term.
    """

    soft: ClassVar[bool] = True

    detection_probability: float = Field(default=0.9, gt=0.0, le=1.0)
    gate_probability: float = Field(default=0.99, gt=0.0, lt=1.0)
    clutter_density: float = Field(gt=0.0, description="false detections per unit volume "
                                                        "of measurement space")

    def required_gate(self) -> ChiSquareGate:
        """The chi-square gate on the innovation covariance at ``gate_probability``: the
        gate whose probability ``P_G`` the weights assume."""
        return ChiSquareGate(probability=self.gate_probability, covariance="innovation")

    def associate(self, pairs: PairSet, cost: Array, admissible: NDArray[np.bool_]) -> Association:
        if pairs.K == 0 or not admissible.any():
            return Association.none()
        idx = np.flatnonzero(admissible)
        track, det = pairs.track[idx], pairs.det[idx]
        d2 = pairs.d2("innovation")[idx]
        m = pairs.m
        log_b = (np.log(self.clutter_density) + 0.5 * m * np.log(2 * np.pi)
                 + 0.5 * pairs.log_det("innovation")
                 + np.log(1 - self.detection_probability * self.gate_probability)
                 - np.log(self.detection_probability)) if self.detection_probability * \
            self.gate_probability < 1 else np.full(pairs.N, -np.inf)
        tracks_hit = np.unique(track)
        row = np.searchsorted(tracks_hit, track)
        # log-sum-exp per track for numerical safety
        log_e = -0.5 * d2
        log_b_t = log_b[tracks_hit]
        top = np.maximum(log_b_t, np.full(tracks_hit.size, -np.inf))
        np.maximum.at(top, row, log_e)
        e = np.exp(log_e - top[row])
        b = np.exp(log_b_t - top)
        denom = b.copy()
        np.add.at(denom, row, e)
        weights = np.zeros((tracks_hit.size, pairs.M))
        weights[row, det] = e / denom[row]
        miss = b / denom
        used = np.zeros(pairs.M, dtype=bool)
        used[det] = True
        return Association(track_index=tracks_hit.astype(np.intp),
                           detection_index=weights.argmax(axis=1).astype(np.intp),
                           weights=weights, miss_weight=miss, used=used)

    def kernel(self) -> KernelSpec | None:
        """The compiled PDA (``trackfw.fast.cycle``): ``clutter_density``,
        ``detection_probability`` and ``gate_probability``; None for a subclass that
        changes :meth:`associate` or :meth:`required_gate`."""
        if not unchanged_verbs(self, ProbabilisticDataAssociation,
                               ("associate", "required_gate")):
            return None
        return KernelSpec(kernels.ASSOC_PDA, floats=(self.clutter_density,
                                                     self.detection_probability,
                                                     self.gate_probability))
