"""Multi-object evaluation: every object of the scene, every track of the source.

The matching and counting rules and every metric are defined in docs/evaluation.md.

::

    from trackfw.evaluation.mot import MotConfig, scene_from_recording, mot_metrics
    scene = scene_from_recording(rec, frame_t, hyp_frame, hyp_id, hyp_xy, ["lidar", "radar"])
    table, gospa = mot_metrics({rec.name: scene}, MotConfig())

CLEAR MOT comes from py-motmetrics; IDF1, HOTA and GOSPA are computed here with sparse
accumulators (a tracker may start tens of thousands of tracks in a run) and tested equal
to motmetrics, TrackEval and Stone Soup's ``GOSPAMetric``.
"""

from trackfw.evaluation.mot.clear import (
    CLEAR_METRICS,
    OVERALL,
    candidate_pairs,
    clear_mot,
    identity_counts,
)
from trackfw.evaluation.mot.config import MotConfig
from trackfw.evaluation.mot.gospa import (
    GOSPA_METRICS,
    GospaFrames,
    gospa_frame,
    gospa_frames,
    gospa_summary,
)
from trackfw.evaluation.mot.hota import ALPHAS, HOTA_METRICS, hota, hota_sequence, trackeval_data
from trackfw.evaluation.mot.scene import MotScene, frame_slices, pair_distances, scored_scene
from trackfw.evaluation.mot.sources import identified_sensors, sensor_scene, tracks_scene
from trackfw.evaluation.mot.summary import (
    MOT_COLUMNS,
    SUMMARY_METRICS,
    format_mot_table,
    mot_metrics,
)
from trackfw.evaluation.mot.truth import (
    TruthRows,
    in_coverage,
    rtk_gap_ok,
    scene_from_recording,
    target_ids,
    truth_rows,
)

__all__ = [
    "ALPHAS",
    "CLEAR_METRICS",
    "GOSPA_METRICS",
    "HOTA_METRICS",
    "MOT_COLUMNS",
    "OVERALL",
    "SUMMARY_METRICS",
    "GospaFrames",
    "TruthRows",
    "MotConfig",
    "MotScene",
    "candidate_pairs",
    "clear_mot",
    "format_mot_table",
    "frame_slices",
    "gospa_frame",
    "gospa_frames",
    "gospa_summary",
    "hota",
    "hota_sequence",
    "identified_sensors",
    "identity_counts",
    "in_coverage",
    "mot_metrics",
    "pair_distances",
    "rtk_gap_ok",
    "scene_from_recording",
    "scored_scene",
    "sensor_scene",
    "target_ids",
    "trackeval_data",
    "tracks_scene",
    "truth_rows",
]
