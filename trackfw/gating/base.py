"""Base of the gates: one verb, ``admit``."""

from __future__ import annotations

from abc import abstractmethod

import numpy as np
from numpy.typing import NDArray

from trackfw.components import Component
from trackfw.fast.spec import KernelSpec
from trackfw.kalman import Array
from trackfw.pairs import PairSet


class Gate(Component):
    """Decides which candidate pairs may be associated."""

    @abstractmethod
    def admit(self, pairs: PairSet) -> NDArray[np.bool_]:
        """(K,) bool: whether each pair of ``pairs`` lies inside the gate."""

    def search_radius(self, HPHt: Array, R: Array, measures: tuple[str, ...]) -> Array | None:
        """(N,) position distance (m) beyond which no detection can pass the gate, or None
        if the gate cannot bound it. Used by the tracker's spatial pre-gate for large
        problems; a gate that returns None always gets every pair."""
        return None

    def kernel(self, m: int) -> KernelSpec | None:
        """The compiled kernel of this gate for ``m`` measured columns
        (:mod:`trackfw.fast`), or None."""
        return None
