"""GOSPA (Rahmathullah, Garcia-Fernandez & Svensson 2017), alpha = 2, per frame."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from scipy.optimize import linear_sum_assignment

from trackfw.evaluation.mot.clear import OVERALL
from trackfw.evaluation.mot.scene import MotScene, frame_slices, pair_distances

__all__ = ["GOSPA_METRICS", "GospaFrames", "gospa_frame", "gospa_frames", "gospa_summary"]

GOSPA_METRICS: tuple[str, ...] = ("gospa", "gospa_loc", "gospa_missed", "gospa_false")
"""Names of the averaged GOSPA values (see :func:`gospa_summary`)."""


@dataclass(frozen=True)
class GospaFrames:
    """GOSPA of every frame of one scene (arrays of shape (F,)).

    ``distance`` is ``d_t = (loc + missed + false)^(1/p)`` in m; the three parts are in
    m^p: ``loc`` the sum of ``d^p`` over the assigned pairs closer than ``c``,
    ``missed`` and ``false`` ``c^p / 2`` per missed object and per false track.
    ``n_missed`` and ``n_false`` count them.
    """

    t: NDArray[np.float64]
    distance: NDArray[np.float64]
    loc: NDArray[np.float64]
    missed: NDArray[np.float64]
    false: NDArray[np.float64]
    n_missed: NDArray[np.int64]
    n_false: NDArray[np.int64]


def gospa_frame(truth_xy: NDArray[np.float64], est_xy: NDArray[np.float64], c: float,
                p: float = 2.0) -> tuple[float, float, float, float, int, int]:
    """GOSPA with alpha = 2 between two finite point sets of one frame.

    ``d = (min_gamma sum_{(i,j) in gamma} d(x_i, y_j)^p + c^p/2 (|X| + |Y| - 2|gamma|))^(1/p)``
    over partial assignments ``gamma`` of pairs closer than ``c``. Computed as a
    rectangular assignment (scipy's ``linear_sum_assignment``) on ``min(d, c)^p``; a
    pair assigned at ``d >= c`` counts as one missed object and one false track.

    Returns
    -------
    tuple
        ``(distance, loc, missed, false, n_missed, n_false)``, see :class:`GospaFrames`.
    """
    G, H = truth_xy.shape[0], est_xy.shape[0]
    half = c ** p / 2.0
    if G == 0 or H == 0:
        total = half * (G + H)
        return total ** (1.0 / p), 0.0, half * G, half * H, G, H
    d = pair_distances(truth_xy, est_xy)
    cost = np.minimum(d, c) ** p
    rows, cols = linear_sum_assignment(cost)
    inside = d[rows, cols] < c
    n_pairs = int(inside.sum())
    loc = float(np.sum(cost[rows, cols][inside]))
    n_missed, n_false = G - n_pairs, H - n_pairs
    missed, false = half * n_missed, half * n_false
    return (loc + missed + false) ** (1.0 / p), loc, missed, false, n_missed, n_false


def gospa_frames(scene: MotScene, c: float, p: float = 2.0) -> GospaFrames:
    """:func:`gospa_frame` at every frame of a (scored) scene, ground truth vs the source."""
    F = scene.n_frames
    out = np.zeros((F, 6))
    g_sl = frame_slices(scene.gt_frame, F)
    h_sl = frame_slices(scene.hyp_frame, F)
    for k, (gs, hs) in enumerate(zip(g_sl, h_sl, strict=True)):
        out[k] = gospa_frame(scene.gt_xy[gs], scene.hyp_xy[hs], c, p)
    return GospaFrames(t=scene.frame_t, distance=out[:, 0], loc=out[:, 1], missed=out[:, 2],
                       false=out[:, 3], n_missed=out[:, 4].astype(np.int64),
                       n_false=out[:, 5].astype(np.int64))


def gospa_summary(frames: Mapping[str, GospaFrames]) -> dict[str, dict[str, float]]:
    """Frame averages of GOSPA per run and pooled over runs (every frame weighs the same).

    ``gospa`` is the mean of ``d_t`` (m); ``gospa_loc``, ``gospa_missed``, ``gospa_false``
    are the means of the parts (m^p), so they sum to the mean of ``d_t^p``.
    """
    out: dict[str, dict[str, float]] = {}
    items = list(frames.items())
    if not items:
        return out
    pooled = GospaFrames(*(np.concatenate([getattr(f, k) for _, f in items])
                           for k in ("t", "distance", "loc", "missed", "false", "n_missed",
                                     "n_false")))
    for key, f in [*items, (OVERALL, pooled)]:
        n = f.distance.size
        out[key] = {name: float(np.mean(v)) if n else float("nan")
                    for name, v in zip(GOSPA_METRICS, (f.distance, f.loc, f.missed, f.false),
                                       strict=True)}
    return out
