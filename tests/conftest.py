"""Session set-up shared by the suite: one compilation of the compiled cycle.

With pytest-xdist and numba, the process that starts the session (xdist's controller)
starts one subprocess that compiles the compiled cycle (``trackfw.fast``: ``run_cycle``
and ``run_frames``) into numba's on-disk cache, and the workers start their tests at
once; a worker's first compiled frame waits for that subprocess and then loads the cycle
from the cache, instead of every worker compiling it at the same time on the same cores
(two to three minutes each on a 2-core machine). Without xdist, without numba or with
``NUMBA_DISABLE_JIT=1``, nothing happens (the one process compiles on first use).
"""

from __future__ import annotations

import os
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import pytest

#: the file that exists while the compiling subprocess runs (its path, for the workers)
_MARKER = "TRACKFW_TEST_COMPILING"
_WAIT_S = 900.0

_COMPILE = """
import os
import numpy as np
try:
    import trackfw
    from trackfw.pipeline import run_tracker
    tracker = trackfw.build_tracker(trackfw.CONF_DIR + "/tracker/paper.yaml")
    frame = trackfw.SensorFrame(t=0.0, sensor="lidar", frame=0, z=np.ones((2, 4)),
                                measures=("x", "y", "vx", "vy"), object_id=np.full(2, -1),
                                speed_mps=1.0, yaw_rate_rps=0.0)
    tracker.update(tracker.initial_state(), frame)     # run_cycle
    run_tracker(tracker, [frame])                       # run_frames
finally:
    os.remove(os.environ["TRACKFW_TEST_COMPILING"])
"""


def _waiting(original: Callable[..., Any], marker: Path) -> Callable[..., Any]:
    """``original``, called after the compiling subprocess has finished."""
    waited = False

    def call(*args: Any, **kwargs: Any) -> Any:
        nonlocal waited
        if not waited:
            deadline = time.monotonic() + _WAIT_S
            while marker.exists() and time.monotonic() < deadline:
                time.sleep(0.2)
            waited = True
        return original(*args, **kwargs)
    return call


def pytest_configure(config: pytest.Config) -> None:
    from trackfw.fast.jit import available
    if not available():
        return
    if hasattr(config, "workerinput"):      # an xdist worker
        marker = os.environ.get(_MARKER)
        if marker:
            from trackfw.fast import path
            path.compiled_update = _waiting(path.compiled_update, Path(marker))  # type: ignore[method-assign]
            path.compiled_frames = _waiting(path.compiled_frames, Path(marker))  # type: ignore[method-assign]
        return
    if getattr(config.option, "dist", "no") == "no":
        return
    fd, name = tempfile.mkstemp(prefix="trackfw-compiling-")
    os.close(fd)
    os.environ[_MARKER] = name              # the workers inherit it
    subprocess.Popen([sys.executable, "-c", _COMPILE], env=dict(os.environ))
