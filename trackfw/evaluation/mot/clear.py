"""CLEAR MOT with py-motmetrics; identity metrics (IDF1) by a sparse global assignment
(the motmetrics definition, tested equal to it)."""

from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING

import numpy as np
from scipy.optimize import linear_sum_assignment

from trackfw.evaluation.mot.scene import MotScene, frame_slices, pair_distances

if TYPE_CHECKING:
    import pandas as pd

__all__ = ["CLEAR_METRICS", "OVERALL", "candidate_pairs", "clear_mot", "identity_counts",
           "reentry_switches"]

OVERALL = "all"
"""Key of the values pooled over every run."""

CLEAR_METRICS: dict[str, str] = {
    "mota": "mota",
    "motp_m": "motp",
    "fp": "num_false_positives",
    "fn": "num_misses",
    "idsw": "num_switches",
    "frag": "num_fragmentations",
    "mt": "mostly_tracked",
    "pt": "partially_tracked",
    "ml": "mostly_lost",
    "recall": "recall",
    "precision": "precision",
    "n_gt": "num_objects",
    "n_gt_objects": "num_unique_objects",
    "n_hyp": "num_predictions",
    "n_matches": "num_detections",
}
"""trackfw's CLEAR metric names and the motmetrics metrics they are."""

_SUMMED = ("fp", "fn", "idsw", "idsw_reentry", "frag", "mt", "pt", "ml", "n_gt",
           "n_gt_objects", "n_hyp", "n_matches", "idtp", "idfp", "idfn")


def reentry_switches(scene: MotScene, events: pd.DataFrame, reentry_s: float) -> int:
    """How many of the identity switches in motmetrics' ``events`` are re-entries: the
    object was not scored (outside every sensor's coverage, or absent) for at least
    ``reentry_s`` seconds in a row between its previous match and the switch.

    ``scene`` is the scored scene the events come from (its rows are the scored ones).
    """
    ev = events[events["Type"].isin(["MATCH", "SWITCH"])]
    if not len(ev):
        return 0
    frame = ev.index.get_level_values("FrameId").to_numpy(dtype=np.int64)
    oid = ev["OId"].to_numpy(dtype=np.int64)
    switch = (ev["Type"] == "SWITCH").to_numpy()
    order = np.lexsort((frame, oid))
    frame, oid, switch = frame[order], oid[order], switch[order]
    prev_frame = np.r_[-1, frame[:-1]]
    same = np.r_[False, oid[1:] == oid[:-1]]
    cand = np.nonzero(switch & same)[0]
    if not len(cand):
        return 0
    # every scored row of each object, sorted by (object, frame): the longest unscored
    # stretch between two matches is the largest time step between consecutive rows
    g_order = np.lexsort((scene.gt_frame, scene.gt_id))
    g_id, g_frame = scene.gt_id[g_order], scene.gt_frame[g_order]
    t = scene.frame_t
    n = 0
    for k in cand:
        o, f0, f1 = oid[k], prev_frame[k], frame[k]
        lo = np.searchsorted(g_id, o, "left")
        hi = np.searchsorted(g_id, o, "right")
        fr = g_frame[lo:hi]
        fr = fr[(fr >= f0) & (fr <= f1)]
        times = t[np.r_[f0, fr, f1]]
        if np.max(np.diff(times)) >= reentry_s:
            n += 1
    return n


def candidate_pairs(scene: MotScene, max_distance_m: float) -> tuple[np.ndarray, np.ndarray]:
    """Row indices ``(gt_rows, hyp_rows)`` of every same-frame pair at most
    ``max_distance_m`` apart."""
    gs_all, hs_all = [], []
    g_sl = frame_slices(scene.gt_frame, scene.n_frames)
    h_sl = frame_slices(scene.hyp_frame, scene.n_frames)
    for gs, hs in zip(g_sl, h_sl, strict=True):
        if gs.stop == gs.start or hs.stop == hs.start:
            continue
        i, j = np.nonzero(pair_distances(scene.gt_xy[gs], scene.hyp_xy[hs]) <= max_distance_m)
        gs_all.append(gs.start + i)
        hs_all.append(hs.start + j)
    if not gs_all:
        return np.zeros(0, np.intp), np.zeros(0, np.intp)
    return np.concatenate(gs_all), np.concatenate(hs_all)


def identity_counts(scene: MotScene, max_distance_m: float) -> tuple[int, int, int]:
    """``(IDTP, IDFP, IDFN)`` of the best one-to-one assignment of object ids to track ids
    (Ristani et al. 2016).

    An (object, track) pair of ids scores one for every frame in which both are present
    at most ``max_distance_m`` apart; the assignment maximising the total
    (``linear_sum_assignment`` on the objects x candidate tracks matrix: tracks never
    within reach of an object cannot be assigned and are left out of the matrix) gives
    ``IDTP``; ``IDFN = |ground truth rows| - IDTP``, ``IDFP = |track rows| - IDTP``. This
    is the problem motmetrics solves on its (objects + tracks) square matrix, without its
    memory: a tracker with tens of thousands of short tracks fits.
    """
    gi, hi = candidate_pairs(scene, max_distance_m)
    n_g, n_h = int(scene.gt_id.size), int(scene.hyp_id.size)
    if gi.size == 0:
        return 0, n_h, n_g
    g_u, g_code = np.unique(scene.gt_id[gi], return_inverse=True)
    h_u, h_code = np.unique(scene.hyp_id[hi], return_inverse=True)
    overlap = np.zeros((g_u.size, h_u.size))
    np.add.at(overlap, (g_code, h_code), 1.0)
    rows, cols = linear_sum_assignment(overlap, maximize=True)
    idtp = int(round(overlap[rows, cols].sum()))
    return idtp, n_h - idtp, n_g - idtp


def _accumulator(scene: MotScene, max_distance_m: float):  # type: ignore[no-untyped-def]
    import motmetrics as mm

    acc = mm.MOTAccumulator(auto_id=False)
    g_sl = frame_slices(scene.gt_frame, scene.n_frames)
    h_sl = frame_slices(scene.hyp_frame, scene.n_frames)
    for k, (gs, hs) in enumerate(zip(g_sl, h_sl, strict=True)):
        d = pair_distances(scene.gt_xy[gs], scene.hyp_xy[hs])
        d[d > max_distance_m] = np.nan
        acc.update(scene.gt_id[gs], scene.hyp_id[hs], d, frameid=k)
    return acc


def _ratios(v: dict[str, float]) -> None:
    """The ratio metrics of a set of summed counts (in place)."""
    n_gt, n_hyp, m = v["n_gt"], v["n_hyp"], v["n_matches"]
    v["idsw_in_view"] = v["idsw"] - v["idsw_reentry"]
    v["mota"] = 1.0 - (v["fn"] + v["fp"] + v["idsw"]) / n_gt if n_gt else np.nan
    v["recall"] = m / n_gt if n_gt else np.nan
    v["precision"] = m / n_hyp if n_hyp else np.nan
    tp, fp, fn = v["idtp"], v["idfp"], v["idfn"]
    v["idf1"] = 2 * tp / (2 * tp + fp + fn) if (2 * tp + fp + fn) else np.nan
    v["idp"] = tp / (tp + fp) if (tp + fp) else np.nan
    v["idr"] = tp / (tp + fn) if (tp + fn) else np.nan


def clear_mot(scenes: Mapping[str, MotScene], max_distance_m: float,
              reentry_s: float = 1.0) -> dict[str, dict[str, float]]:
    """CLEAR MOT (Bernardin & Stiefelhagen 2008) and IDF1 (Ristani et al. 2016).

    CLEAR MOT: one ``motmetrics.MOTAccumulator`` per scene, fed frame by frame with the
    Euclidean centre distances of the ground-truth x source pairs, NaN beyond
    ``max_distance_m`` (no match). motmetrics keeps a previous frame's match while it
    stays within the distance and assigns the rest by minimum total distance. MOTP is
    therefore the mean centre distance of the matched pairs, in m (not its square).
    Identity metrics: :func:`identity_counts`. ``idsw_reentry`` counts the switches that
    follow at least ``reentry_s`` s without the object being scored
    (:func:`reentry_switches`: an object that left every sensor's coverage and came back;
    a tracker without re-identification cannot keep those), ``idsw_in_view`` the others.
    Pooled over runs (ids of different runs
    never meet): counts are summed and the ratios recomputed, MOTP weighted by the
    matches (motmetrics' ``OVERALL``).

    Parameters
    ----------
    scenes : mapping of str to MotScene
        One scene per run, already reduced by
        :func:`trackfw.evaluation.mot.scored_scene`.
    max_distance_m : float
        Matching distance, m.

    Returns
    -------
    dict
        ``{run: {metric: value}}`` with the keys of :data:`CLEAR_METRICS` and ``idf1, idp,
        idr, idtp, idfp, idfn``, plus :data:`OVERALL` pooled over the runs. Undefined
        ratios (no object, no track) are NaN.
    """
    import motmetrics as mm

    names = list(scenes)
    if not names:
        return {}
    mh = mm.metrics.create()
    out: dict[str, dict[str, float]] = {}
    for name in names:
        acc = _accumulator(scenes[name], max_distance_m)
        row = mh.compute(acc, metrics=list(CLEAR_METRICS.values()), name=name).loc[name]
        v = {ours: float(row[theirs]) for ours, theirs in CLEAR_METRICS.items()}
        v["idsw_reentry"] = float(reentry_switches(scenes[name], acc.events, reentry_s))
        v["idtp"], v["idfp"], v["idfn"] = (float(c) for c in
                                           identity_counts(scenes[name], max_distance_m))
        _ratios(v)
        out[name] = v
    pooled = {k: float(sum(out[n][k] for n in names)) for k in _SUMMED}
    m = pooled["n_matches"]
    pooled["motp_m"] = (sum(out[n]["motp_m"] * out[n]["n_matches"] for n in names
                            if out[n]["n_matches"]) / m if m else np.nan)
    _ratios(pooled)
    out[OVERALL] = pooled
    return out
