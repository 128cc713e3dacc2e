"""Session set-up shared by the suite.

With numba, the compiled cycle (``trackfw.fast``) is compiled here once, in the process
that starts the session (pytest-xdist's controller, or the only process), before any
test runs: the workers then load it from numba's on-disk cache in about a second
instead of each compiling it at the same time on the same cores (two to three minutes
each on a 2-core machine). Without numba, or with ``NUMBA_DISABLE_JIT=1``, nothing
happens.
"""

from __future__ import annotations

import numpy as np
import pytest


def pytest_configure(config: pytest.Config) -> None:
    if hasattr(config, "workerinput"):      # an xdist worker: the controller compiled it
        return
    from trackfw.fast.jit import available
    if not available():
        return
    import trackfw
    from trackfw.pipeline import run_tracker

    tracker = trackfw.build_tracker(trackfw.CONF_DIR + "/tracker/paper.yaml")
    frame = trackfw.SensorFrame(t=0.0, sensor="lidar", frame=0, z=np.ones((2, 4)),
                                measures=("x", "y", "vx", "vy"), object_id=np.full(2, -1),
                                speed_mps=1.0, yaw_rate_rps=0.0)
    tracker.update(tracker.initial_state(), frame)     # run_cycle
    run_tracker(tracker, [frame])                       # run_frames
