"""trackfw: configurable multi-sensor, multi-object tracking.

Library use::

    from trackfw import build_tracker, load_recording, iter_frames
    tracker = build_tracker("conf/tracker/paper.yaml")
    state = tracker.initial_state()
    for frame in iter_frames(load_recording("my_drive")):
        state = tracker.update(state, frame)
"""

from trackfw.config import build, build_tracker
from trackfw.errors import ConfigError, RecordingError, TrackfwError
from trackfw.frames import SensorFrame
from trackfw.pipeline import run_tracker
from trackfw.tracker import Tracker, TrackerState
from trackfw.tracks import TrackTable

__all__ = ["build", "build_tracker", "ConfigError", "RecordingError", "TrackfwError",
           "SensorFrame", "Tracker", "TrackerState", "run_tracker", "TrackTable"]

__version__ = "0.1.0"

#: The directory of the shipped Hydra configs (``conf/`` of the source tree).
CONF_DIR = str(__import__("pathlib").Path(__file__).resolve().parent / "conf")
