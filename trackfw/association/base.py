"""Bases of the association stage: ``Cost.cost`` and ``Associator.associate``.

Both work on a :class:`~trackfw.pairs.PairSet` (the candidate pairs and
their innovations). An association strategy sees only the pairs, their costs and the
gate's verdict; it never touches the track table, the filter or the sensor. That keeps
every strategy interchangeable and testable on bare arrays.
"""

from __future__ import annotations

from abc import abstractmethod
from dataclasses import dataclass
from typing import ClassVar

import numpy as np
from numpy.typing import NDArray

from trackfw.components import Component
from trackfw.fast.spec import KernelSpec
from trackfw.gating import Gate
from trackfw.kalman import Array
from trackfw.pairs import PairSet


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

    def kernel(self) -> KernelSpec | None:
        """The compiled kernel of this cost (:mod:`trackfw.fast`), or None."""
        return None

class Associator(Component):
    """Chooses which detection updates which track.

    An associator declares what the rest of the tracker needs to know about it, so that
    the tracker never asks what it is:

    - ``soft``: whether its :class:`Association` carries ``weights`` over several
      detections per track (PDA, JPDA) rather than one detection per track; the tracker
      refuses a soft associator with a motion model that cannot correct with one
      (:attr:`trackfw.motion.MotionModel.accepts_soft_association`).
    - :meth:`required_gate`: the gate its weights assume, if any.
    """

    soft: ClassVar[bool] = False

    def required_gate(self) -> Gate | None:
        """The gate this associator needs (its probabilities assume that gate), which the
        tracker then uses instead of its own ``gate``; ``None`` (the default) leaves the
        tracker's gate in use."""
        return None

    @abstractmethod
    def associate(self, pairs: PairSet, cost: Array, admissible: NDArray[np.bool_]) -> Association:
        """The association from the pairs, their costs (K,) and the gate's mask (K,)."""

    def kernel(self) -> KernelSpec | None:
        """The compiled kernel of this associator (:mod:`trackfw.fast`), or None."""
        return None
