"""Chi-square validation gate (the paper's: gamma = 0.9 quantile, 4 dof)."""

from __future__ import annotations

from functools import lru_cache

import numpy as np
from numpy.typing import NDArray
from pydantic import Field

from trackfw.fast import layout as kernels
from trackfw.fast.spec import KernelSpec, unchanged_verbs
from trackfw.gating.base import Gate
from trackfw.kalman import Array
from trackfw.pairs import CovarianceChoice, PairSet


@lru_cache(maxsize=64)
def chi2_threshold(probability: float, dof: int) -> float:
    """``gamma`` such that ``P(chi2_dof < gamma) = probability``.

    ``2 * gammaincinv(dof / 2, probability)``: what ``scipy.stats.chi2.ppf`` computes, to
    the last bit, without importing ``scipy.stats`` (0.75 s at start-up); ``scipy.special``
    is imported on the first call."""
    from scipy.special import gammaincinv

    return float(2.0 * gammaincinv(dof / 2.0, probability))


class ChiSquareGate(Gate):
    """Admit a pair when ``d2 < gamma``, ``P(chi2_dof < gamma) = probability``.

    ``d2`` is the squared Mahalanobis distance with ``covariance`` (``predicted``:
    ``H P H^T``, the paper's; ``innovation``: ``S``). ``dof`` defaults to the measurement
    dimension (4 for the paper's ``[x, y, vx, vy]``, giving ``gamma = 7.779``).
    ``max_distance_m`` also caps the position distance (none by default).
    """

    probability: float = Field(default=0.9, gt=0.0, lt=1.0)
    covariance: CovarianceChoice = "predicted"
    dof: int | None = Field(default=None, ge=1)
    max_distance_m: float | None = Field(
        default=None, gt=0.0,
        description="also refuse a detection farther than this from the predicted position "
                    "(the measured x, y), m; None: no cap. A track whose covariance has "
                    "grown over a long coast has a gate of tens of metres that takes the "
                    "next object of a row")

    def threshold(self, dof: int) -> float:
        return chi2_threshold(self.probability, self.dof or dof)

    def admit(self, pairs: PairSet) -> NDArray[np.bool_]:
        ok = pairs.d2(self.covariance) < self.threshold(pairs.m)
        if self.max_distance_m is not None:
            distance = pairs.position_distance()
            if distance is not None:
                ok &= distance <= self.max_distance_m
        return np.asarray(ok)

    def search_radius(self, HPHt: Array, R: Array, measures: tuple[str, ...]) -> Array | None:
        """``sqrt(gamma lambda_max(C_pos))``: ``d2 >= |y_pos|^2 / lambda_max(C_pos)`` since the
        position block's inverse is dominated by the full inverse's, so a detection farther
        than this cannot pass (with a 1e-9 relative margin)."""
        if "x" not in measures or "y" not in measures:
            return None
        i, j = measures.index("x"), measures.index("y")
        C = HPHt + R if self.covariance == "innovation" else HPHt
        a, b, c = C[:, i, i], C[:, i, j], C[:, j, j]
        lam = 0.5 * (a + c) + np.sqrt(0.25 * (a - c) ** 2 + b * b)
        radius = np.sqrt(self.threshold(len(measures)) * lam) * (1 + 1e-9)
        if self.max_distance_m is not None:
            radius = np.where(radius <= self.max_distance_m, radius, self.max_distance_m)
        return np.asarray(radius)

    def kernel(self, m: int) -> KernelSpec | None:
        """The covariance and the threshold ``gamma`` for ``m`` columns."""
        if not unchanged_verbs(self, ChiSquareGate, ("admit", "search_radius", "threshold")):
            return None
        return KernelSpec(kernels.GATE_CHI2, ints=(kernels.COVARIANCE_KINDS[self.covariance],),
                          floats=(self.threshold(m), self.max_distance_m or 0.0))

class EuclideanGate(Gate):
    """Admit a pair when the detection lies within ``max_distance_m`` of the predicted
    position (the measured ``x, y`` columns)."""

    max_distance_m: float = Field(gt=0.0)

    def search_radius(self, HPHt: Array, R: Array, measures: tuple[str, ...]) -> Array | None:
        if "x" not in measures or "y" not in measures:
            return None
        return np.full(HPHt.shape[0], self.max_distance_m * (1 + 1e-9))

    def admit(self, pairs: PairSet) -> NDArray[np.bool_]:
        distance = pairs.position_distance()
        if distance is None:
            return np.ones(pairs.K, dtype=bool)
        return np.asarray(distance <= self.max_distance_m)

    def kernel(self, m: int) -> KernelSpec | None:
        if not unchanged_verbs(self, EuclideanGate, ("admit", "search_radius")):
            return None
        return KernelSpec(kernels.GATE_EUCLIDEAN, floats=(self.max_distance_m,))
