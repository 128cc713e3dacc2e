"""Session set-up shared by the suite: one compilation of the compiled cycle, and the
tests that do not need it first.

With pytest-xdist and numba, the process that starts the session (xdist's controller)
starts two subprocesses that compile the compiled drivers (``trackfw.fast``) into
numba's on-disk cache while the workers start their tests: one ``run_cycle`` and then
``run_frames`` (some 200-250 s), the other the reference combination's
``run_reference_cycle`` and ``run_reference_frames`` (some 35-55 s), each under its
family's compile lock (``trackfw.fast.jit.compile_lock``: every process compiling a
family into one cache waits for the one that is). A test that reaches a compiled
driver meanwhile, in a worker or in a command-line run it starts, waits for that
family's subprocess and then loads the drivers from the cache, instead of compiling
them once more on the same cores: a tracker=paper run waits about a minute, not the
four of ``run_cycle``. The workers run at a lower priority (``os.nice``), so that the
compilation, on which the last tests wait, has a core of its own (four workers instead
of one per core, tried: 9.6 minutes instead of 7.5 on this machine). So that the
workers have other work meanwhile, the tests of the modules in ``_COMPILED_MODULES``
run after all others (the order within each group kept). Without xdist, without numba
or with ``NUMBA_DISABLE_JIT=1``, nothing of it happens (the one process compiles on
first use, the order is pytest's).
"""

from __future__ import annotations

import os
import subprocess
import sys

import pytest

_TRACKER = """
import numpy as np
import trackfw
tracker = trackfw.build_tracker(trackfw.CONF_DIR + "/tracker/paper.yaml")
frame = trackfw.SensorFrame(t=0.0, sensor="lidar", frame=0, z=np.ones((2, 4)),
                            measures=("x", "y", "vx", "vy"), object_id=np.full(2, -1),
                            speed_mps=1.0, yaw_rate_rps=0.0)
"""

#: run_cycle and run_frames, under the compile lock
_COMPILE_GENERAL = _TRACKER + """
from trackfw.fast.jit import compile_lock
from trackfw.management import MOfNManagement
from trackfw.pipeline import run_tracker
general = tracker.model_copy(update={"manager": MOfNManagement()})   # not the reference
with compile_lock():        # both drivers in one hold
    general.update(general.initial_state(), frame)     # run_cycle
    run_tracker(general, [frame])                       # run_frames
"""

#: run_reference_cycle and run_reference_frames beside it, under the reference drivers'
#: compile lock
_COMPILE_REFERENCE = _TRACKER + """
from trackfw.fast.jit import compile_lock
from trackfw.pipeline import run_tracker
with compile_lock("reference"):
    tracker.update(tracker.initial_state(), frame)      # run_reference_cycle
    run_tracker(tracker, [frame])                       # run_reference_frames
"""

#: the test modules that reach the compiled cycle (a process's first compiled frame):
#: measured by logging each test that called trackfw.fast.path's drivers in one run of the
#: suite. A module missing here only waits for the compilation sooner; one listed
#: needlessly only runs later.
_COMPILED_MODULES = frozenset(
    "test_calibration test_cli_bad_input test_cli_help test_config test_consistency "
    "test_convert_udacity test_ct test_docs test_docs_site test_external_recording "
    "test_fast test_faults test_hardening test_imm test_interop test_kalman_oracle "
    "test_long_run test_many_targets test_plugins test_polar_simulation test_properties "
    "test_range_noise test_runtime_bench test_sensor_errors test_stationary test_sweep "
    "test_tracker test_tuning test_udacity test_viz".split())


def _distributed(config: pytest.Config) -> bool:
    """Whether this session runs under xdist with numba compiling."""
    from trackfw.fast.jit import available
    return available() and (hasattr(config, "workerinput")
                            or getattr(config.option, "dist", "no") != "no")


def pytest_configure(config: pytest.Config) -> None:
    if not _distributed(config):
        return
    if hasattr(config, "workerinput"):
        if hasattr(os, "nice"):
            os.nice(5)      # below the compiling subprocesses
        return
    for source in (_COMPILE_GENERAL, _COMPILE_REFERENCE):
        subprocess.Popen([sys.executable, "-c", source], env=dict(os.environ))


def pytest_collection_modifyitems(config: pytest.Config, items: list[pytest.Item]) -> None:
    if _distributed(config):
        items.sort(key=lambda item: item.path.stem in _COMPILED_MODULES)
