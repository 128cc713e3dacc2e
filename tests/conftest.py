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
workers have other work meanwhile, the suite runs first the tests that reach no
compiled driver, then those that reach only the reference combination's, then those
that reach ``run_cycle`` or ``run_frames`` (tests/driver_use.txt, measured by
``python tests/driver_use.py``; the order within each rank kept, and the tests that
share a module-scoped fixture kept together). Without xdist, without numba or with
``NUMBA_DISABLE_JIT=1``, nothing of it happens (the one process compiles on first use,
the order is pytest's).
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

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

#: the rank of each family's tests in the suite's order: those that need no compiled
#: driver (rank 0), then those of the reference combination's drivers, then those of
#: run_cycle and run_frames, whose compilation takes longest
_RANKS = {"reference": 1, "general": 2}

#: tests/driver_use.txt: which test functions reach which family of drivers, measured by
#: ``python tests/driver_use.py`` (a run of the suite that logs every driver call). A
#: test missing there only waits for the compilation sooner; one listed needlessly only
#: runs later.
_DRIVER_USE = Path(__file__).with_name("driver_use.txt")


def _driver_ranks() -> dict[str, int]:
    """Test function id (``tests/test_x.py::test_y``) -> its rank (:data:`_RANKS`)."""
    ranks: dict[str, int] = {}
    if not _DRIVER_USE.exists():
        return ranks
    for line in _DRIVER_USE.read_text().splitlines():
        family, _, test = line.partition("\t")
        if family in _RANKS and test:
            ranks[test] = _RANKS[family]
    return ranks


def _suite_order(items: list[pytest.Item], ranks: dict[str, int]) -> dict[int, int]:
    """Each item's rank (by ``id``): its function's (tests/driver_use.txt), raised to the
    highest among the items that share a module- or class-scoped fixture with it, so
    that such a fixture is still set up once per worker (a contiguous run of its tests)."""
    rank = {id(item): ranks.get(item.nodeid.split("[")[0], 0) for item in items}
    sharing: dict[tuple[str, str], list[pytest.Item]] = {}
    for item in items:
        info = getattr(item, "_fixtureinfo", None)
        for name, defs in (getattr(info, "name2fixturedefs", None) or {}).items():
            if defs and str(getattr(defs[-1], "scope", "function")) in ("module", "class"):
                sharing.setdefault((str(item.path), name), []).append(item)
    changed = True
    while changed:      # to a fixed point: a test may share two fixtures with others
        changed = False
        for group in sharing.values():
            top = max(rank[id(item)] for item in group)
            for item in group:
                if rank[id(item)] < top:
                    rank[id(item)] = top
                    changed = True
    return rank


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
        rank = _suite_order(items, _driver_ranks())
        items.sort(key=lambda item: rank[id(item)])
