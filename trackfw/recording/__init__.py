"""The recording format (docs/recording.md): reading, writing, iteration, ground truth.

::

    from trackfw.recording import load_recording, iter_frames, ground_truth
    rec = load_recording("drives/highway-03")
    for frame in iter_frames(rec):
        ...
    gt = ground_truth(rec, t)          # (T, 4): x, y, vx, vy in the ego frame

Rooms: ``model`` (the in-memory :class:`Recording`, its sensor and target entries),
``schema`` (format constants, ``recording.yaml`` read and written), ``columns`` (one
table under validation: conversions, raise or drop), ``validation`` (the rules of each
table; :func:`validate_recording`), ``reading`` (the loader policy: bounds, stored
types, paths; :class:`LoaderLimits`), ``load`` and ``write`` (the directory on disk;
atomic through :func:`trackfw.atomic.write_atomic`), ``frames`` (iteration, odometry),
``ground_truth``, ``velocity`` (the velocity conventions of detection columns).
"""

from trackfw.recording.frames import iter_frames, odometry_at
from trackfw.recording.ground_truth import ground_truth, ground_truth_table
from trackfw.recording.load import load_recording
from trackfw.recording.model import (
    CARTESIAN_COLUMNS,
    MEASUREMENT_COLUMNS,
    POLAR_COLUMNS,
    Recording,
    SensorInfo,
    TargetInfo,
    VelocityConvention,
)
from trackfw.recording.reading import LoaderLimits
from trackfw.recording.schema import FORMAT_NAME, FORMAT_VERSION, OnInvalidRows
from trackfw.recording.validation import validate_recording
from trackfw.recording.velocity import (
    conversion_requirements,
    from_relative_rate,
    to_relative_rate,
)
from trackfw.recording.write import write_recording

__all__ = [
    "CARTESIAN_COLUMNS",
    "FORMAT_NAME",
    "FORMAT_VERSION",
    "LoaderLimits",
    "MEASUREMENT_COLUMNS",
    "OnInvalidRows",
    "POLAR_COLUMNS",
    "Recording",
    "SensorInfo",
    "TargetInfo",
    "VelocityConvention",
    "conversion_requirements",
    "from_relative_rate",
    "ground_truth",
    "ground_truth_table",
    "iter_frames",
    "load_recording",
    "odometry_at",
    "to_relative_rate",
    "validate_recording",
    "write_recording",
]
