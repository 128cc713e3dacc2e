"""Candidate track/detection pairs and their innovations: what association works on.

Association, gating and costs all operate on a list of ``K`` candidate pairs rather
than on dense (N, M) matrices, so that a spatial pre-gate can keep ``K`` near-linear in
the number of objects. For small problems every pair is a candidate
(``K = N * M``), and the dense matrices can be recovered with :meth:`PairSet.dense`.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property
from typing import Literal

import numpy as np
from numpy.typing import NDArray

from trackfw import kalman
from trackfw.kalman import Array, all_pair_index

CovarianceChoice = Literal["predicted", "innovation"]


@dataclass(frozen=True, eq=False)
class PairSet:
    """``K`` candidate pairs of ``N`` predicted tracks and ``M`` detections.

    Attributes
    ----------
    N, M : int
        Numbers of tracks and detections.
    track, det : ndarray of intp, shape (K,)
        Track row and detection row of each pair, sorted by track then detection.
    y : ndarray, shape (K, m)
        Innovations ``z_det - H x_track``.
    HPHt : ndarray, shape (N, m, m)
        Predicted covariances in measurement space, ``H P H^T`` (the paper's
        ``I^{k-1,t}`` for ``H = I_4``).
    R : ndarray, shape (m, m) or (N, m, m)
        Measurement noise ``N_S``, shared by every track or one per track (a noise that
        depends on the track's position).
    measures : tuple of str
        Names of the ``m`` measurement columns.
    """

    N: int
    M: int
    track: NDArray[np.intp]
    det: NDArray[np.intp]
    y: Array
    HPHt: Array
    R: Array
    measures: tuple[str, ...]

    @property
    def K(self) -> int:
        return int(self.track.shape[0])

    @property
    def m(self) -> int:
        return int(self.R.shape[-1])

    def covariance(self, which: CovarianceChoice) -> Array:
        """(N, m, m): ``H P H^T`` (predicted) or ``S = H P H^T + R`` (innovation)."""
        return self.HPHt if which == "predicted" else self.S

    @cached_property
    def S(self) -> Array:
        return self.HPHt + self.R

    @cached_property
    def _chol(self) -> dict[str, Array]:
        return {}

    def cholesky(self, which: CovarianceChoice) -> Array:
        if which not in self._chol:
            self._chol[which] = np.asarray(np.linalg.cholesky(self.covariance(which)), float)
        return self._chol[which]

    def d2(self, which: CovarianceChoice) -> Array:
        """(K,) squared Mahalanobis distance of each pair with the chosen covariance."""
        key = f"d2_{which}"
        cache = self._chol
        if key not in cache:
            cache[key] = kalman.mahalanobis_pairs(self.y, self.cholesky(which), self.track)
        return cache[key]

    def log_det(self, which: CovarianceChoice) -> Array:
        """(N,) ``log |C|`` of each track's covariance."""
        L = self.cholesky(which)
        return 2.0 * np.log(np.diagonal(L, axis1=1, axis2=2)).sum(axis=1)

    def dense(self, values: Array, fill: float = np.inf) -> Array:
        """Scatter per-pair ``values`` (K,) into an (N, M) matrix."""
        out = np.full((self.N, self.M), fill, dtype=np.result_type(values, np.float64))
        out[self.track, self.det] = values
        return out

    def position_columns(self) -> list[int]:
        return [self.measures.index(c) for c in ("x", "y") if c in self.measures]

    def position_distance(self) -> Array | None:
        """(K,) the distance between detection and predicted position over the measured
        ``x, y`` columns, m; None when the sensor measures neither."""
        cols = self.position_columns()
        if not cols:
            return None
        return np.asarray(np.sqrt((self.y[:, cols] ** 2).sum(axis=1)))

    @classmethod
    def all_pairs(cls, z_pred: Array, HPHt: Array, z: Array, R: Array,
                  measures: tuple[str, ...], angular: tuple[int, ...] = ()) -> PairSet:
        """Every track with every detection (``K = N M``); ``angular`` columns of the
        innovations are wrapped to [-pi, pi)."""
        N, M = z_pred.shape[0], z.shape[0]
        m = z.shape[1]
        track, det = all_pair_index(N, M)
        # Column-major (K, m): each innovation component is one contiguous (N, M) block,
        # which is what the broadcast whitening reads; the values are those of
        # ``(z[None] - z_pred[:, None]).reshape(N * M, m)``.
        yT = np.ascontiguousarray(z.T)[:, None, :] - z_pred.T[:, :, None]     # (m, N, M)
        y = kalman.wrap_angles(yT.reshape(m, N * M).T, angular)
        return cls(N=N, M=M, track=track, det=det, y=y, HPHt=HPHt, R=R, measures=measures)

    @classmethod
    def near_pairs(cls, z_pred: Array, HPHt: Array, z: Array, R: Array,
                   measures: tuple[str, ...], radius_m: Array,
                   angular: tuple[int, ...] = ()) -> PairSet:
        """Pairs whose detection lies within ``radius_m[i]`` (m) of track ``i``'s predicted
        position: a spatial pre-gate by k-d tree (``scipy.spatial.cKDTree``), so ``K``
        grows with the number of nearby objects rather than with ``N M``."""
        from scipy.spatial import cKDTree

        N, M = z_pred.shape[0], z.shape[0]
        cols = [measures.index(c) for c in ("x", "y") if c in measures]
        if N == 0 or M == 0 or len(cols) < 2:
            return cls.all_pairs(z_pred, HPHt, z, R, measures, angular)
        # all pairs within the largest radius (in C), then each track's own radius
        near = cKDTree(z_pred[:, cols]).sparse_distance_matrix(
            cKDTree(z[:, cols]), float(np.max(radius_m)), output_type="ndarray")
        i, j = near["i"], near["j"]
        keep = near["v"] <= radius_m[i]
        i, j = i[keep], j[keep]
        order = np.argsort(i * M + j)     # by track, then detection (the keys are unique)
        track = i[order].astype(np.intp)
        det = j[order].astype(np.intp)
        y = kalman.wrap_angles(z[det] - z_pred[track], angular)
        return cls(N=N, M=M, track=track, det=det, y=y, HPHt=HPHt, R=R, measures=measures)
