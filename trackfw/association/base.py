"""Bases of the association stage: ``Cost.cost`` and ``Associator.associate``.

Both work on a :class:`~trackfw.association.pairs.PairSet` (the candidate pairs and
their innovations). An association strategy sees only the pairs, their costs and the
gate's verdict; it never touches the track table, the filter or the sensor. That keeps
every strategy interchangeable and testable on bare arrays.
"""

from __future__ import annotations

from abc import abstractmethod
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from trackfw.association.pairs import PairSet
from trackfw.components import Component
from trackfw.kalman import Array


@dataclass(frozen=True)
class Association:
    """The outcome of association for one frame.

    ``track_index[k]`` (a row of the predicted track table) is updated with detection
    ``detection_index[k]``; each track appears at most once. For hard assignments each
    detection also appears at most once. A soft strategy (PDA) also gives ``weights``
    (K, M): the probability that each detection is the track's (rows sum to one with
    ``miss_weight`` (K,), the probability that none is); ``detection_index`` is then the
    most likely detection of each updated track.
    ``used_detections`` are the detections no new track may start from.
    """

    track_index: NDArray[np.intp]
    detection_index: NDArray[np.intp]
    weights: Array | None = None
    miss_weight: Array | None = None
    used: NDArray[np.bool_] | None = None

    @classmethod
    def none(cls) -> Association:
        return cls(np.zeros(0, dtype=np.intp), np.zeros(0, dtype=np.intp))

    def detected(self, min_probability: float = 0.0) -> NDArray[np.bool_]:
        """(K,) whether each updated track counts as detected: always for a hard
        assignment; for a soft one when ``1 - miss_weight >= min_probability``."""
        if self.miss_weight is None:
            return np.ones(self.track_index.size, dtype=bool)
        return np.asarray(1.0 - self.miss_weight >= min_probability)

    def unassigned_detections(self, M: int) -> NDArray[np.intp]:
        mask = np.ones(M, dtype=bool) if self.used is None else ~self.used
        mask[self.detection_index] = False
        return np.flatnonzero(mask)


class Cost(Component):
    """The association cost of every candidate pair."""

    @abstractmethod
    def cost(self, pairs: PairSet) -> Array:
        """(K,) cost of each pair of ``pairs``."""


class Associator(Component):
    """Chooses which detection updates which track."""

    @abstractmethod
    def associate(self, pairs: PairSet, cost: Array, admissible: NDArray[np.bool_]) -> Association:
        """The association from the pairs, their costs (K,) and the gate's mask (K,)."""
