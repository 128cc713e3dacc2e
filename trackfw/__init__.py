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

from trackfw.errors import ConfigError, RecordingError, TrackfwError
from trackfw.resources import CONF_DIR

if TYPE_CHECKING:
    from trackfw.builder import build, build_tracker
    from trackfw.frames import SensorFrame
    from trackfw.pipeline import run_tracker
    from trackfw.tracker import Tracker, TrackerState
    from trackfw.tracks import TrackTable

__all__ = ["build", "build_tracker", "ConfigError", "RecordingError", "TrackfwError",
           "SensorFrame", "Tracker", "TrackerState", "run_tracker", "TrackTable", "CONF_DIR"]

__version__ = "0.1.0"

# Loaded on first use (PEP 562), so that `import trackfw` and the command-line apps'
# start-up (`trackfw-run --help`) load no scipy, numba or pandas. run_tracker (pandas
# tables) lives in the pipeline, above the tracker: importing the tracker's hot path
# loads no pandas and no file format.
_LAZY = {"build": "trackfw.builder", "build_tracker": "trackfw.builder",
         "SensorFrame": "trackfw.frames", "Tracker": "trackfw.tracker",
         "TrackerState": "trackfw.tracker", "TrackTable": "trackfw.tracks",
         "run_tracker": "trackfw.pipeline"}


def __getattr__(name: str) -> Any:
    module = _LAZY.get(name)
    if module is None:
        raise AttributeError(f"module 'trackfw' has no attribute '{name}'")
    import importlib

    value = getattr(importlib.import_module(module), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(__all__))
