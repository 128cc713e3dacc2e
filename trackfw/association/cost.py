"""Association costs: Mahalanobis (the paper's section III (b)), and the Gaussian
negative log-likelihood."""

from __future__ import annotations

from trackfw.association.base import Cost
from trackfw.fast import layout as kernels
from trackfw.fast.spec import KernelSpec, unchanged_verbs
from trackfw.kalman import Array
from trackfw.pairs import CovarianceChoice, PairSet


class MahalanobisCost(Cost):
    """``d2_ij = (z_j - H x_i)^T C_i^-1 (z_j - H x_i)``.

    ``covariance="predicted"`` is the paper's choice, ``C_i = H I_i H^T`` with ``I_i`` the
    predicted, ego-compensated covariance ``I^{k-1,t}`` (with ``H = I_4``, ``C = I``).
    ``covariance="innovation"`` uses the innovation covariance ``S_i = H P_i H^T + R``,
    the textbook statistic that is chi-square distributed with ``m`` dof.
    """

    covariance: CovarianceChoice = "predicted"

    def cost(self, pairs: PairSet) -> Array:
        return pairs.d2(self.covariance)

    def kernel(self) -> KernelSpec | None:
        if not unchanged_verbs(self, MahalanobisCost, ("cost",)):
            return None
        return KernelSpec(kernels.COST_MAHALANOBIS,
                          ints=(kernels.COVARIANCE_KINDS[self.covariance],))

class NegLogLikelihoodCost(Cost):
    """``d2_ij + log|C_i|``: twice the negative Gaussian log-likelihood of the pair, up
    to a constant, with ``C_i`` the innovation covariance ``S_i`` (default) or the
    predicted one as in :class:`MahalanobisCost`.

    With ``d2`` alone, a track with a large covariance (newborn, coasting) is "near" to
    everything and wins detections from an established neighbour; the ``log|C_i|`` term
    charges it for its uncertainty (experiments/crossing: fewer lost and swapped tracks
    for gate-first GNN).
    """

    covariance: CovarianceChoice = "innovation"

    def cost(self, pairs: PairSet) -> Array:
        return pairs.d2(self.covariance) + pairs.log_det(self.covariance)[pairs.track]

    def kernel(self) -> KernelSpec | None:
        if not unchanged_verbs(self, NegLogLikelihoodCost, ("cost",)):
            return None
        return KernelSpec(kernels.COST_NLL, ints=(kernels.COVARIANCE_KINDS[self.covariance],))
