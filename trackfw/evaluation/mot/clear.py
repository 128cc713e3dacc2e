"""CLEAR MOT and identity metrics (IDF1) with py-motmetrics."""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from trackfw.evaluation.mot.scene import MotScene, frame_slices, pair_distances

__all__ = ["CLEAR_METRICS", "OVERALL", "clear_mot"]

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
    "idf1": "idf1",
    "idp": "idp",
    "idr": "idr",
    "recall": "recall",
    "precision": "precision",
    "n_gt": "num_objects",
    "n_gt_objects": "num_unique_objects",
    "n_hyp": "num_predictions",
    "n_matches": "num_matches",
}
"""trackfw's metric names and the motmetrics metrics they are."""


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


def clear_mot(scenes: Mapping[str, MotScene],
              max_distance_m: float) -> dict[str, dict[str, float]]:
    """CLEAR MOT (Bernardin & Stiefelhagen 2008) and IDF1 (Ristani et al. 2016).

    One ``motmetrics.MOTAccumulator`` per scene, fed frame by frame with the Euclidean
    centre distances of the ground-truth x source pairs, NaN beyond ``max_distance_m``
    (no match). motmetrics keeps a previous frame's match while it stays within the
    distance and assigns the rest by minimum total distance. MOTP is therefore the mean
    centre distance of the matched pairs, in m (not its square). The values pooled over
    runs are motmetrics' ``OVERALL`` (counts summed, IDF1 from the pooled ID counts).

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
        ``{run: {metric: value}}`` with the keys of :data:`CLEAR_METRICS`, plus
        :data:`OVERALL` pooled over the runs. Undefined ratios (no object) are NaN.
    """
    import motmetrics as mm

    names = list(scenes)
    if not names:
        return {}
    accs = [_accumulator(scenes[n], max_distance_m) for n in names]
    mh = mm.metrics.create()
    table = mh.compute_many(accs, names=names, metrics=list(CLEAR_METRICS.values()),
                            generate_overall=True)
    out: dict[str, dict[str, float]] = {}
    for row_name, key in [*((n, n) for n in names), ("OVERALL", OVERALL)]:
        row = table.loc[row_name]
        out[key] = {ours: float(row[theirs]) for ours, theirs in CLEAR_METRICS.items()}
    return out
