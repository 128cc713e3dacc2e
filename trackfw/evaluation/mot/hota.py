"""HOTA (Luiten et al. 2021) on centre-distance similarity.

The computation is TrackEval's ``HOTA.eval_sequence`` and ``combine_sequences``, step
for step, with the (objects x tracks) accumulators kept sparse (only pairs that ever
come within the matching distance): TrackEval's dense arrays do not fit a tracker that
starts tens of thousands of short tracks. ``tests/test_mot_metrics.py`` checks every
value equal to TrackEval's to 1e-9.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np
from numpy.typing import NDArray
from scipy.optimize import linear_sum_assignment

from trackfw.evaluation.mot.clear import OVERALL
from trackfw.evaluation.mot.scene import MotScene, frame_slices, pair_distances

__all__ = ["ALPHAS", "HOTA_METRICS", "hota", "hota_sequence", "trackeval_data"]

ALPHAS: NDArray[np.float64] = np.arange(0.05, 0.99, 0.05)
"""HOTA's localisation thresholds, TrackEval's ``array_labels`` (0.05 ... 0.95)."""

HOTA_METRICS: dict[str, str] = {
    "hota": "HOTA", "deta": "DetA", "assa": "AssA", "detre": "DetRe", "detpr": "DetPr",
    "assre": "AssRe", "asspr": "AssPr", "loca": "LocA",
}
"""trackfw's metric names and the HOTA fields (TrackEval's names) they average over alpha."""

_EPS = np.finfo("float").eps


def _similarity(scene: MotScene, gs: slice, hs: slice, max_distance_m: float) -> NDArray:
    d = pair_distances(scene.gt_xy[gs], scene.hyp_xy[hs])
    return np.maximum(0.0, 1.0 - d / max_distance_m)


def trackeval_data(scene: MotScene, max_distance_m: float) -> dict[str, Any]:
    """One scene as TrackEval's per-sequence data dictionary (ids renumbered ``0 .. n-1``
    in order of value, similarity ``max(0, 1 - d / max_distance_m)``): the input of
    TrackEval's metrics, for cross-checks."""
    _, gt_c = np.unique(scene.gt_id, return_inverse=True)
    _, hy_c = np.unique(scene.hyp_id, return_inverse=True)
    gt_ids, tr_ids, sims = [], [], []
    g_sl = frame_slices(scene.gt_frame, scene.n_frames)
    h_sl = frame_slices(scene.hyp_frame, scene.n_frames)
    for gs, hs in zip(g_sl, h_sl, strict=True):
        sims.append(_similarity(scene, gs, hs, max_distance_m))
        gt_ids.append(gt_c[gs].astype(int))
        tr_ids.append(hy_c[hs].astype(int))
    return {"num_tracker_dets": int(scene.hyp_id.size), "num_gt_dets": int(scene.gt_id.size),
            "num_tracker_ids": int(np.unique(scene.hyp_id).size),
            "num_gt_ids": int(np.unique(scene.gt_id).size), "num_timesteps": scene.n_frames,
            "gt_ids": gt_ids, "tracker_ids": tr_ids, "similarity_scores": sims}


def _final(res: dict[str, Any]) -> dict[str, Any]:
    """TrackEval's ``HOTA._compute_final_fields``."""
    tp, fn, fp = res["HOTA_TP"], res["HOTA_FN"], res["HOTA_FP"]
    res["DetRe"] = tp / np.maximum(1, tp + fn)
    res["DetPr"] = tp / np.maximum(1, tp + fp)
    res["DetA"] = tp / np.maximum(1, tp + fn + fp)
    res["HOTA"] = np.sqrt(res["DetA"] * res["AssA"])
    return res


def hota_sequence(scene: MotScene, max_distance_m: float) -> dict[str, NDArray[np.float64]]:
    """HOTA of one scene: arrays over :data:`ALPHAS` named as TrackEval's fields
    (``HOTA, DetA, AssA, DetRe, DetPr, AssRe, AssPr, LocA, HOTA_TP, HOTA_FN, HOTA_FP``).

    Similarity of a pair at centre distance ``d``: ``S = max(0, 1 - d / max_distance_m)``.
    As TrackEval: a global alignment score per (object, track) pair from the per-frame
    normalised similarities; per frame, the assignment maximising alignment x similarity
    (``linear_sum_assignment``); at each alpha the assigned pairs with ``S >= alpha`` are
    true positives; AssA from the per-pair match counts.
    """
    A = ALPHAS.size
    zeros = np.zeros(A)
    res: dict[str, NDArray[np.float64]] = {k: zeros.copy() for k in
                                           ("HOTA_TP", "HOTA_FN", "HOTA_FP", "LocA", "AssA",
                                            "AssRe", "AssPr")}
    n_g, n_h = scene.gt_id.size, scene.hyp_id.size
    if n_h == 0 or n_g == 0:
        res["HOTA_FN"] = np.full(A, float(n_g))
        res["HOTA_FP"] = np.full(A, float(n_h))
        res["LocA"] = np.ones(A)
        return _final(res)
    gt_u, gt_c = np.unique(scene.gt_id, return_inverse=True)
    hy_u, hy_c = np.unique(scene.hyp_id, return_inverse=True)
    n_hy = np.int64(hy_u.size)
    gt_count = np.bincount(gt_c, minlength=gt_u.size).astype(np.float64)
    hy_count = np.bincount(hy_c, minlength=hy_u.size).astype(np.float64)
    slices = list(zip(frame_slices(scene.gt_frame, scene.n_frames),
                      frame_slices(scene.hyp_frame, scene.n_frames), strict=True))
    # pass 1: potential matches (sparse, keyed by gt_code * n_hy + hyp_code)
    keys, vals, sims = [], [], []
    for gs, hs in slices:
        sim = _similarity(scene, gs, hs, max_distance_m)
        sims.append(sim)
        if sim.size == 0:
            continue
        denom = sim.sum(0)[None, :] + sim.sum(1)[:, None] - sim
        mask = denom > 0 + _EPS
        sim_iou = np.zeros_like(sim)
        sim_iou[mask] = sim[mask] / denom[mask]
        i, j = np.nonzero(sim_iou)
        keys.append(gt_c[gs][i] * n_hy + hy_c[hs][j])
        vals.append(sim_iou[i, j])
    all_keys = np.concatenate(keys) if keys else np.zeros(0, np.int64)
    pair_keys, inv = np.unique(all_keys, return_inverse=True)
    potential = np.bincount(inv, weights=np.concatenate(vals) if vals else None,
                            minlength=pair_keys.size)
    pg, ph = pair_keys // n_hy, pair_keys % n_hy
    alignment = potential / (gt_count[pg] + hy_count[ph] - potential)
    # pass 2: per-frame assignment and per-alpha counts
    m_keys, m_sims = [], []
    for (gs, hs), sim in zip(slices, sims, strict=True):
        n_gt_t, n_hy_t = gs.stop - gs.start, hs.stop - hs.start
        if n_gt_t == 0 or n_hy_t == 0:
            res["HOTA_FP"] += n_hy_t
            res["HOTA_FN"] += n_gt_t
            continue
        key = gt_c[gs][:, None] * n_hy + hy_c[hs][None, :]
        pos = np.searchsorted(pair_keys, key)
        pos_ok = np.minimum(pos, max(pair_keys.size - 1, 0))
        known = (pair_keys.size > 0) & (pair_keys[pos_ok] == key)
        score = np.where(known, alignment[pos_ok], 0.0) * sim
        rows, cols = linear_sum_assignment(-score)
        s = sim[rows, cols]
        matched = s[None, :] >= ALPHAS[:, None] - _EPS          # (A, K)
        n_match = matched.sum(axis=1)
        res["HOTA_TP"] += n_match
        res["HOTA_FN"] += n_gt_t - n_match
        res["HOTA_FP"] += n_hy_t - n_match
        res["LocA"] += (matched * s[None, :]).sum(axis=1)
        m_keys.append(key[rows, cols])
        m_sims.append(s)
    mk = np.concatenate(m_keys) if m_keys else np.zeros(0, np.int64)
    ms = np.concatenate(m_sims) if m_sims else np.zeros(0)
    for a, alpha in enumerate(ALPHAS):
        sel = ms >= alpha - _EPS
        u, mc = np.unique(mk[sel], return_counts=True)
        mc = mc.astype(np.float64)
        gc, hc = gt_count[u // n_hy], hy_count[u % n_hy]
        tp = np.maximum(1, res["HOTA_TP"][a])
        res["AssA"][a] = np.sum(mc * mc / np.maximum(1, gc + hc - mc)) / tp
        res["AssRe"][a] = np.sum(mc * mc / np.maximum(1, gc)) / tp
        res["AssPr"][a] = np.sum(mc * mc / np.maximum(1, hc)) / tp
    res["LocA"] = np.maximum(1e-10, res["LocA"]) / np.maximum(1e-10, res["HOTA_TP"])
    return _final(res)


def _combine(all_res: list[dict[str, NDArray[np.float64]]]) -> dict[str, NDArray[np.float64]]:
    """TrackEval's ``HOTA.combine_sequences``."""
    res = {k: np.sum([r[k] for r in all_res], axis=0) for k in ("HOTA_TP", "HOTA_FN",
                                                                  "HOTA_FP")}
    w = np.maximum(1.0, res["HOTA_TP"])
    for k in ("AssRe", "AssPr", "AssA"):
        res[k] = np.sum([r[k] * r["HOTA_TP"] for r in all_res], axis=0) / w
    loca = np.sum([r["LocA"] * r["HOTA_TP"] for r in all_res], axis=0)
    res["LocA"] = np.maximum(1e-10, loca) / np.maximum(1e-10, res["HOTA_TP"])
    return _final(res)


def hota(scenes: Mapping[str, MotScene], max_distance_m: float) -> dict[str, dict[str, float]]:
    """HOTA, DetA, AssA (and their recall/precision parts, LocA) per run and pooled.

    :func:`hota_sequence` per run; at threshold alpha a pair matches when its similarity
    is at least alpha, i.e. ``d <= (1 - alpha) max_distance_m``; every value reported is
    the mean over the 19 thresholds, as TrackEval's summary. Runs are pooled as
    TrackEval's ``combine_sequences`` (counts summed, association scores weighted by the
    true positives).

    Returns
    -------
    dict
        ``{run: {metric: value}}`` with the keys of :data:`HOTA_METRICS`, plus ``"all"``.
    """
    res = {name: hota_sequence(s, max_distance_m) for name, s in scenes.items()}
    if not res:
        return {}
    pooled = _combine(list(res.values()))
    return {key: {ours: float(np.mean(r[theirs])) for ours, theirs in HOTA_METRICS.items()}
            for key, r in [*res.items(), (OVERALL, pooled)]}
