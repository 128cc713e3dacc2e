"""Multi-object evaluation: every object of the scene, every track of the source.

The matching and counting rules and every metric are defined in docs/evaluation.md.

::

    from trackfw.evaluation.mot import MotConfig, scene_from_recording, mot_metrics
    scene = scene_from_recording(rec, frame_t, hyp_frame, hyp_id, hyp_xy, ["lidar", "radar"])
    table, gospa = mot_metrics({rec.name: scene}, MotConfig())

CLEAR MOT and IDF1 come from py-motmetrics, HOTA from TrackEval; GOSPA is computed here
(tested equal to Stone Soup's ``GOSPAMetric``).
"""

from trackfw.evaluation.mot.clear import CLEAR_METRICS, OVERALL, clear_mot
from trackfw.evaluation.mot.config import MotConfig
from trackfw.evaluation.mot.gospa import (
    GOSPA_METRICS,
    GospaFrames,
    gospa_frame,
    gospa_frames,
    gospa_summary,
)
from trackfw.evaluation.mot.hota import HOTA_METRICS, hota, trackeval_data
from trackfw.evaluation.mot.scene import MotScene, frame_slices, pair_distances, scored_scene
from trackfw.evaluation.mot.summary import (
    MOT_COLUMNS,
    SUMMARY_METRICS,
    format_mot_table,
    mot_metrics,
)
from trackfw.evaluation.mot.truth import (
    in_coverage,
    rtk_gap_ok,
    scene_from_recording,
    target_ids,
)

__all__ = [
    "CLEAR_METRICS",
    "GOSPA_METRICS",
    "HOTA_METRICS",
    "MOT_COLUMNS",
    "OVERALL",
    "SUMMARY_METRICS",
    "GospaFrames",
    "MotConfig",
    "MotScene",
    "clear_mot",
    "format_mot_table",
    "frame_slices",
    "gospa_frame",
    "gospa_frames",
    "gospa_summary",
    "hota",
    "in_coverage",
    "mot_metrics",
    "pair_distances",
    "rtk_gap_ok",
    "scene_from_recording",
    "scored_scene",
    "target_ids",
    "trackeval_data",
]
