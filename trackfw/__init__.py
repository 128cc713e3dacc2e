"""trackfw: configurable multi-sensor, multi-object tracking.

Library use (``my_drive``: a recording directory, docs/recording.md)::

    from trackfw import CONF_DIR, build_tracker
    from trackfw.recording import iter_frames, load_recording

    tracker = build_tracker(CONF_DIR + "/tracker/paper.yaml")
    state = tracker.initial_state()
    for frame in iter_frames(load_recording("my_drive")):
        state = tracker.update(state, frame)
"""

from typing import TYPE_CHECKING, Any

from trackfw.builder import build, build_tracker
from trackfw.errors import ConfigError, RecordingError, TrackfwError
from trackfw.frames import SensorFrame
from trackfw.resources import CONF_DIR
from trackfw.tracker import Tracker, TrackerState
from trackfw.tracks import TrackTable

if TYPE_CHECKING:
    from trackfw.pipeline import run_tracker

__all__ = ["build", "build_tracker", "ConfigError", "RecordingError", "TrackfwError",
           "SensorFrame", "Tracker", "TrackerState", "run_tracker", "TrackTable", "CONF_DIR"]

__version__ = "0.1.0"


def __getattr__(name: str) -> Any:
    # run_tracker (pandas tables) lives in the pipeline, above the tracker: loaded on first
    # use, so that importing the tracker's hot path loads no pandas and no file format
    if name == "run_tracker":
        from trackfw.pipeline import run_tracker
        return run_tracker
    raise AttributeError(f"module 'trackfw' has no attribute '{name}'")
