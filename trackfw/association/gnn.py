"""Global nearest neighbour: one optimal assignment, the Hungarian way, per cluster."""

from __future__ import annotations

from typing import Literal

import numpy as np
from numpy.typing import NDArray
from scipy.optimize import linear_sum_assignment

from trackfw.association.base import Association, Associator
from trackfw.fast import layout as kernels
from trackfw.fast.spec import KernelSpec, unchanged_verbs
from trackfw.kalman import Array, all_pair_index
from trackfw.pairs import PairSet


def cluster_labels(N: int, M: int, track: NDArray[np.intp],
                   det: NDArray[np.intp]) -> NDArray[np.intp]:
    """Connected-component label of each pair of the bipartite track/detection graph.

    Min-label propagation, vectorised: each track takes the smallest label among its
    detections and each detection the smallest among its tracks, until nothing changes
    (as many rounds as the longest chain of the graph, a handful in traffic).
    """
    label_t = np.arange(N, dtype=np.intp)
    label_d = np.full(M, N + M, dtype=np.intp)
    while True:
        np.minimum.at(label_d, det, label_t[track])
        new_t = label_t.copy()
        np.minimum.at(new_t, track, label_d[det])
        if np.array_equal(new_t, label_t):
            return label_t[track]
        label_t = new_t


def _solve_dense(track: NDArray[np.intp], det: NDArray[np.intp],
                 cost: Array) -> NDArray[np.intp]:
    """Indices of the chosen pairs among the given ones (one cluster)."""
    ut, ti = np.unique(track, return_inverse=True)
    ud, dj = np.unique(det, return_inverse=True)
    big = 1.0 + 2.0 * float(np.abs(cost).max()) * min(ut.size, ud.size)
    C = np.full((ut.size, ud.size), big)
    C[ti, dj] = cost
    which = np.full(C.shape, -1, dtype=np.intp)
    which[ti, dj] = np.arange(track.size)
    r, c = linear_sum_assignment(C)
    chosen = which[r, c]
    return chosen[chosen >= 0]


def assign_by_clusters(N: int, M: int, track: NDArray[np.intp], det: NDArray[np.intp],
                       cost: Array) -> NDArray[np.intp]:
    """Minimum-cost one-to-one assignment over the given pairs, cluster by cluster.

    Tracks and detections linked by a chain of pairs form a cluster; clusters are
    independent, so each is solved alone (``scipy.optimize.linear_sum_assignment``), and
    a cluster of one pair needs no solver. With every pair present there is one cluster.
    Returns the indices of the chosen pairs into ``track``/``det``. Pairs absent from
    the list cannot be chosen.
    """
    K = track.shape[0]
    if K == 0:
        return np.zeros(0, np.intp)
    if K == N * M:
        every_track, every_det = all_pair_index(N, M)
        if np.array_equal(track, every_track) and np.array_equal(det, every_det):
            # every pair present, in PairSet.all_pairs order: one cluster, no bookkeeping
            r, c = linear_sum_assignment(cost.reshape(N, M))
            return (r * M + c).astype(np.intp)
    if (K == 1 or bool((track[1:] > track[:-1]).all())) and \
            int(np.bincount(det, minlength=M).max()) <= 1:
        # no track and no detection in two pairs (tracks in increasing order): every pair
        # is a cluster of its own, and the clusters come in the order of their labels
        return np.arange(K, dtype=np.intp)
    pair_label = cluster_labels(N, M, track, det)
    order = np.argsort(pair_label, kind="stable")
    sorted_labels = pair_label[order]
    starts = np.flatnonzero(np.r_[True, sorted_labels[1:] != sorted_labels[:-1]])
    sizes = np.diff(np.r_[starts, K])
    chosen = [order[starts[sizes == 1]]]
    for s0, n in zip(starts[sizes > 1].tolist(), sizes[sizes > 1].tolist(), strict=True):
        idx = order[s0:s0 + n]
        chosen.append(idx[_solve_dense(track[idx], det[idx], cost[idx])])
    return np.concatenate(chosen).astype(np.intp)


class GlobalNearestNeighbour(Associator):
    """Minimum-cost one-to-one assignment (Munkres / Hungarian, via scipy).

    ``gate="after"`` is the paper's order: the assignment is solved over all candidate
    pairs, then pairs outside the gate are dropped (a track whose assigned detection falls
    outside its gate is unassociated, even if another gated detection existed).
    ``gate="before"`` solves the assignment over admissible pairs only: it maximises the
    number of gated pairs, then minimises their total cost. Either way the problem is
    split into independent clusters first (with every pair a candidate, ``gate="after"``
    is one cluster: the paper's full Hungarian).
    """

    gate: Literal["after", "before"] = "after"

    def associate(self, pairs: PairSet, cost: Array, admissible: NDArray[np.bool_]) -> Association:
        if pairs.K == 0:
            return Association.none()
        use = np.arange(pairs.K) if self.gate == "after" else np.flatnonzero(admissible)
        chosen = use[assign_by_clusters(pairs.N, pairs.M, pairs.track[use], pairs.det[use],
                                        cost[use])]
        chosen = chosen[admissible[chosen]]
        return Association(pairs.track[chosen], pairs.det[chosen])

    def kernel(self) -> KernelSpec | None:
        """GNN in its gate order (the compiled path assigns cluster by cluster too)."""
        if not unchanged_verbs(self, GlobalNearestNeighbour, ("associate", "required_gate")):
            return None
        order = kernels.ORDER_AFTER if self.gate == "after" else kernels.ORDER_BEFORE
        return KernelSpec(kernels.ASSOC_GNN, ints=(order,))
