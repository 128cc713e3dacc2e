"""Evaluation of a source (a sensor or a tracker) against RTK ground truth.

The method of Hajri & Rahal, section IV (see ``docs/evaluation.md``): per frame, the
target is the nearest non-static object to the ground truth (:func:`match_target`);
errors are summarised as pooled MSE of x, y, vx, vy (:func:`mse_table`) and by the
availability of the target (:func:`availability_table`; in the frames in which a
healthy sensor sees it, :func:`availability_when_seen`).
"""

from trackfw.evaluation.availability import availability_when_seen
from trackfw.evaluation.config import EvaluationConfig
from trackfw.evaluation.matching import match_target, over_ground_velocity
from trackfw.evaluation.source import (
    OBJECT_COLUMNS,
    PER_FRAME_COLUMNS,
    cartesian_sensors,
    evaluate_sensors,
    evaluate_source,
    sensor_objects,
)
from trackfw.evaluation.tables import (
    COMPONENTS,
    PAPER_SOURCE_ORDER,
    availability_table,
    format_mse_table,
    format_significant,
    mse_table,
    order_sources,
)
from trackfw.evaluation.target import evaluation_target

__all__ = [
    "COMPONENTS",
    "OBJECT_COLUMNS",
    "PAPER_SOURCE_ORDER",
    "PER_FRAME_COLUMNS",
    "EvaluationConfig",
    "availability_table",
    "availability_when_seen",
    "cartesian_sensors",
    "evaluate_sensors",
    "evaluate_source",
    "evaluation_target",
    "format_mse_table",
    "format_significant",
    "match_target",
    "mse_table",
    "order_sources",
    "over_ground_velocity",
    "sensor_objects",
]
