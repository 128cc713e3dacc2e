"""Base of the track managers: one verb, ``manage``."""

from __future__ import annotations

from abc import abstractmethod
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from trackfw.association.base import Association
from trackfw.components import Component
from trackfw.fast.spec import KernelSpec
from trackfw.geometry import in_coverage
from trackfw.kalman import Array
from trackfw.tracks import TENTATIVE, TrackTable


@dataclass(frozen=True)
class FrameOutcome:
    """Everything a track manager needs to build the new track table.

    Attributes
    ----------
    t : float
        Frame time, s.
    predicted : TrackTable
        The N tracks predicted to ``t`` and expressed in the current ego frame.
    association : Association
        The K pairs kept after gating.
    x_updated, P_updated : ndarray, shapes (K, n), (K, n, n)
        Kalman-corrected states of ``predicted.take(association.track_index)``.
    x_birth, P_birth : ndarray, shapes (B, n), (B, n, n)
        Initial states of the B detections that no track took.
    fov_deg, max_range_m :
        The reporting sensor's azimuth interval (deg) and range (m).
    n_detections : int
        The frame's number of detections (-1 if unknown). A frame with none at all is no
        evidence against any track (a blind or blacked-out sensor reports empty frames).
    in_coverage : ndarray of bool, shape (N,), optional
        Whether each predicted track lies inside that coverage; computed on demand by
        :meth:`coverage` when not given (a miss outside it is no evidence against it).
    """

    t: float
    predicted: TrackTable
    association: Association
    x_updated: Array
    P_updated: Array
    x_birth: Array
    P_birth: Array
    fov_deg: tuple[float, float] = (-180.0, 180.0)
    max_range_m: float = float("inf")
    in_coverage: NDArray[np.bool_] | None = None
    n_detections: int = -1

    def coverage(self) -> NDArray[np.bool_]:
        """(N,) whether each predicted track lies inside the sensor's coverage."""
        if self.in_coverage is not None:
            return self.in_coverage
        return in_coverage(self.predicted.x, self.fov_deg, self.max_range_m)


class TrackManager(Component):
    """Confirms, keeps, deletes and starts tracks."""

    @abstractmethod
    def manage(self, outcome: FrameOutcome) -> TrackTable:
        """The track table after this frame."""

    def reported(self, tracks: TrackTable, t: float | NDArray[np.float64]
                 ) -> NDArray[np.bool_]:
        """(N,) which tracks the tracker outputs at time ``t`` (``run_tracker``'s table):
        the confirmed and coasting ones, not the tentative ones. ``t`` may also be (N,),
        the time of each row (``run_tracker`` asks once for the rows of every frame)."""
        return tracks.status != TENTATIVE

    def kernel(self) -> KernelSpec | None:
        """The compiled kernel of this manager (:mod:`trackfw.fast`), or None."""
        return None
