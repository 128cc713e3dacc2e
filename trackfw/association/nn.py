"""Nearest neighbour: greedy, cheapest pair first."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from trackfw.association.base import Association, Associator
from trackfw.fast import layout as kernels
from trackfw.fast.spec import KernelSpec, unchanged_verbs
from trackfw.kalman import Array
from trackfw.pairs import PairSet


class NearestNeighbour(Associator):
    """Each track takes its nearest gated detection, cheapest pairs first.

    Gated pairs are taken in increasing cost; a pair is kept unless its track or its
    detection was already taken (so a detection updates at most one track). Cheaper than
    GNN and equal to it whenever gates do not overlap; with overlapping gates it can lose
    the globally best assignment (Blackman & Popoli 1999, sec. 6.2).
    """

    def associate(self, pairs: PairSet, cost: Array, admissible: NDArray[np.bool_]) -> Association:
        idx = np.flatnonzero(admissible)
        if idx.size == 0:
            return Association.none()
        idx = idx[np.argsort(cost[idx], kind="stable")]
        track, det = pairs.track[idx], pairs.det[idx]
        free_t = np.ones(pairs.N, dtype=bool)
        free_d = np.ones(pairs.M, dtype=bool)
        rows, cols = [], []
        for i, j in zip(track.tolist(), det.tolist(), strict=True):
            if free_t[i] and free_d[j]:
                free_t[i] = free_d[j] = False
                rows.append(i)
                cols.append(j)
        return Association(np.array(rows, dtype=np.intp), np.array(cols, dtype=np.intp))

    def kernel(self) -> KernelSpec | None:
        if not unchanged_verbs(self, NearestNeighbour, ("associate", "required_gate")):
            return None
        return KernelSpec(kernels.ASSOC_NN)
