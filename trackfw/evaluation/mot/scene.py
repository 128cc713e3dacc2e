"""One source's objects and the ground truth of one run, frame by frame (long arrays)."""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.optimize import linear_sum_assignment

__all__ = ["MotScene", "frame_slices", "pair_distances", "scored_scene"]


@dataclass(frozen=True)
class MotScene:
    """Ground-truth objects and a source's objects (tracks) of one run.

    Every row is one object at one frame. Frames are indices into ``frame_t``.

    Attributes
    ----------
    frame_t : ndarray, shape (F,)
        Time of every frame of the source (empty frames included), s, non-decreasing.
    gt_frame, gt_id : ndarray of int, shape (G,)
        Frame index and object id of each ground-truth row.
    gt_xy : ndarray, shape (G, 2)
        Ego-plane position of each ground-truth row, m.
    gt_scored : ndarray of bool, shape (G,)
        Whether the row is scored. An unscored row (outside every sensor's coverage,
        across a long RTK gap, or static under ``moving_only``) is *ignored*: a track
        matched to it is dropped from its frame instead of counting as false
        (:func:`scored_scene`).
    hyp_frame, hyp_id : ndarray of int, shape (H,)
        Frame index and track id of each of the source's objects.
    hyp_xy : ndarray, shape (H, 2)
        Ego-plane position of each of the source's objects, m.
    """

    frame_t: NDArray[np.float64]
    gt_frame: NDArray[np.int64]
    gt_id: NDArray[np.int64]
    gt_xy: NDArray[np.float64]
    gt_scored: NDArray[np.bool_]
    hyp_frame: NDArray[np.int64]
    hyp_id: NDArray[np.int64]
    hyp_xy: NDArray[np.float64]

    @classmethod
    def from_arrays(cls, frame_t: ArrayLike, gt_frame: ArrayLike, gt_id: ArrayLike,
                    gt_xy: ArrayLike, hyp_frame: ArrayLike, hyp_id: ArrayLike,
                    hyp_xy: ArrayLike, gt_scored: ArrayLike | None = None) -> MotScene:
        """Validate and sort (by frame, stable) the arrays of a scene.

        Raises
        ------
        ValueError
            On inconsistent lengths, a frame index outside ``[0, F)``, a non-finite
            position, or an id repeated within one frame.
        """
        ft = np.asarray(frame_t, dtype=np.float64).reshape(-1)
        F = ft.size
        gf = np.asarray(gt_frame, dtype=np.int64).reshape(-1)
        gi = np.asarray(gt_id, dtype=np.int64).reshape(-1)
        gx = np.asarray(gt_xy, dtype=np.float64).reshape(-1, 2)
        gs = (np.ones(gf.size, dtype=bool) if gt_scored is None
              else np.asarray(gt_scored, dtype=bool).reshape(-1))
        hf = np.asarray(hyp_frame, dtype=np.int64).reshape(-1)
        hi = np.asarray(hyp_id, dtype=np.int64).reshape(-1)
        hx = np.asarray(hyp_xy, dtype=np.float64).reshape(-1, 2)
        for what, f, i, x, extra in (("ground truth", gf, gi, gx, gs), ("objects", hf, hi, hx, hi)):
            if not (f.size == i.size == x.shape[0] == extra.size):
                raise ValueError(f"MotScene: {what} arrays differ in length "
                                 f"({f.size}, {i.size}, {x.shape[0]}, {extra.size})")
            if f.size and (f.min() < 0 or f.max() >= F):
                raise ValueError(f"MotScene: {what} frame index outside [0, {F})")
            if not np.isfinite(x).all():
                raise ValueError(f"MotScene: {what} has a non-finite position")
            if f.size and np.unique(np.stack([f, i], 1), axis=0).shape[0] != f.size:
                raise ValueError(f"MotScene: {what} repeats an id within one frame")
        og = np.argsort(gf, kind="stable")
        oh = np.argsort(hf, kind="stable")
        return cls(ft, gf[og], gi[og], gx[og], gs[og], hf[oh], hi[oh], hx[oh])

    @property
    def n_frames(self) -> int:
        """Number of frames ``F``."""
        return int(self.frame_t.size)

    @property
    def duration_s(self) -> float:
        """Time from the first to the last frame, s (0 for fewer than two frames)."""
        return float(self.frame_t[-1] - self.frame_t[0]) if self.frame_t.size > 1 else 0.0


def frame_slices(frame: NDArray[np.int64], n_frames: int) -> Iterator[slice]:
    """Slices of the rows of each frame ``0 .. n_frames - 1`` of a frame-sorted array."""
    bounds = np.searchsorted(frame, np.arange(n_frames + 1))
    for k in range(n_frames):
        yield slice(int(bounds[k]), int(bounds[k + 1]))


def pair_distances(a: NDArray[np.float64], b: NDArray[np.float64]) -> NDArray[np.float64]:
    """Euclidean distances ``(len(a), len(b))`` between two sets of 2-D points."""
    return np.hypot(a[:, None, 0] - b[None, :, 0], a[:, None, 1] - b[None, :, 1])


def scored_scene(scene: MotScene, max_distance_m: float) -> MotScene:
    """The scene as the metrics see it: scored ground truth only, tracks on ignored
    objects removed.

    In each frame, tracks are matched to *all* ground-truth rows (scored and ignored)
    by a minimum-distance assignment among pairs at most ``max_distance_m`` apart
    (scipy's ``linear_sum_assignment``); a track matched to an ignored row is removed
    from that frame. The ignored rows are then dropped. Without ignored rows the scene
    is returned unchanged.
    """
    if scene.gt_scored.all():
        return scene
    keep = np.ones(scene.hyp_frame.size, dtype=bool)
    big = 1e6 * max(max_distance_m, 1.0)
    g_sl = frame_slices(scene.gt_frame, scene.n_frames)
    h_sl = frame_slices(scene.hyp_frame, scene.n_frames)
    for gs, hs in zip(g_sl, h_sl, strict=True):
        ignored = ~scene.gt_scored[gs]
        if gs.stop == gs.start or hs.stop == hs.start or not ignored.any():
            continue
        d = pair_distances(scene.gt_xy[gs], scene.hyp_xy[hs])
        ok = d <= max_distance_m
        rows, cols = linear_sum_assignment(np.where(ok, d, big))
        hit = ok[rows, cols] & ignored[rows]
        keep[hs.start + cols[hit]] = False
    s = scene.gt_scored
    return MotScene(scene.frame_t, scene.gt_frame[s], scene.gt_id[s], scene.gt_xy[s],
                    scene.gt_scored[s], scene.hyp_frame[keep], scene.hyp_id[keep],
                    scene.hyp_xy[keep])
