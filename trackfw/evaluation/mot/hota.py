"""HOTA (Luiten et al. 2021) with TrackEval, on centre-distance similarity."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from trackfw.evaluation.mot.clear import OVERALL
from trackfw.evaluation.mot.scene import MotScene, frame_slices, pair_distances

__all__ = ["HOTA_METRICS", "hota", "trackeval_data"]

HOTA_METRICS: dict[str, str] = {
    "hota": "HOTA", "deta": "DetA", "assa": "AssA", "detre": "DetRe", "detpr": "DetPr",
    "assre": "AssRe", "asspr": "AssPr", "loca": "LocA",
}
"""trackfw's metric names and TrackEval's HOTA fields they average over alpha."""


def trackeval_data(scene: MotScene, max_distance_m: float) -> dict[str, Any]:
    """One scene as TrackEval's per-sequence data dictionary.

    Ids are renumbered ``0 .. n-1`` in order of value; the similarity of a pair at
    centre distance ``d`` is ``max(0, 1 - d / max_distance_m)``.
    """
    gt_u, gt_c = np.unique(scene.gt_id, return_inverse=True)
    hy_u, hy_c = np.unique(scene.hyp_id, return_inverse=True)
    gt_ids, tr_ids, sims = [], [], []
    g_sl = frame_slices(scene.gt_frame, scene.n_frames)
    h_sl = frame_slices(scene.hyp_frame, scene.n_frames)
    for gs, hs in zip(g_sl, h_sl, strict=True):
        d = pair_distances(scene.gt_xy[gs], scene.hyp_xy[hs])
        sims.append(np.maximum(0.0, 1.0 - d / max_distance_m))
        gt_ids.append(gt_c[gs].astype(int))
        tr_ids.append(hy_c[hs].astype(int))
    return {"num_tracker_dets": int(scene.hyp_id.size), "num_gt_dets": int(scene.gt_id.size),
            "num_tracker_ids": int(hy_u.size), "num_gt_ids": int(gt_u.size),
            "num_timesteps": scene.n_frames, "gt_ids": gt_ids, "tracker_ids": tr_ids,
            "similarity_scores": sims}


def hota(scenes: Mapping[str, MotScene], max_distance_m: float) -> dict[str, dict[str, float]]:
    """HOTA, DetA, AssA (and their recall/precision parts, LocA) with TrackEval.

    TrackEval's ``HOTA.eval_sequence`` on the similarity ``max(0, 1 - d /
    max_distance_m)`` of the centre distance ``d``: at each threshold alpha in
    0.05, 0.10, ..., 0.95 a pair matches when its similarity is at least alpha, that is
    ``d <= (1 - alpha) max_distance_m``; every value reported is the mean over the 19
    thresholds, as TrackEval's summary. Runs are pooled with ``combine_sequences``.

    Returns
    -------
    dict
        ``{run: {metric: value}}`` with the keys of :data:`HOTA_METRICS`, plus
        ``"all"`` pooled over the runs.
    """
    from trackeval.metrics import HOTA

    metric = HOTA()
    res = {name: metric.eval_sequence(trackeval_data(s, max_distance_m))
           for name, s in scenes.items()}
    if not res:
        return {}
    pooled = metric.combine_sequences(res)
    out = {}
    for key, r in [*res.items(), (OVERALL, pooled)]:
        out[key] = {ours: float(np.mean(r[theirs])) for ours, theirs in HOTA_METRICS.items()}
    return out
