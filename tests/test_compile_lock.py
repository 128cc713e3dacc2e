"""trackfw.fast.jit.compile_lock: processes compiling into one numba cache wait for the
one that is."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

from trackfw.fast.jit import available


@pytest.mark.skipif(not available(), reason="numba absent or disabled")
def test_compile_lock_keeps_other_processes_waiting(tmp_path: Path,
                                                   monkeypatch: pytest.MonkeyPatch) -> None:
    """``jit.compile_lock`` (a process's first compiled call): while one process holds it
    another cannot take it (it would wait, then load the cache the first one wrote), a
    nested use in the holder does not wait for itself, and it is free again after."""
    from trackfw.fast import jit

    probe = """
import fcntl, sys
with open(sys.argv[1], "a") as f:
    try:
        fcntl.flock(f, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except BlockingIOError:
        print("held")
    else:
        print("free")
"""
    monkeypatch.setenv("NUMBA_CACHE_DIR", str(tmp_path))    # not the suite's own cache
    lock = tmp_path / ".trackfw-compile.lock"

    def other() -> str:
        return subprocess.run([sys.executable, "-c", probe, str(lock)], capture_output=True,
                              text=True, timeout=60, check=True).stdout.strip()

    with jit.compile_lock():
        assert lock.is_file()
        with jit.compile_lock():           # nested: no second lock
            assert other() == "held"
        assert other() == "held"
    assert other() == "free"
    # the reference drivers' family has a lock of its own: holding one leaves the other
    # free, and inside the general one the reference one is taken (not taken as held)
    reference = tmp_path / ".trackfw-compile-reference.lock"

    def other_reference() -> str:
        return subprocess.run([sys.executable, "-c", probe, str(reference)],
                              capture_output=True, text=True, timeout=60,
                              check=True).stdout.strip()

    with jit.compile_lock("reference"):
        assert other_reference() == "held"
        assert other() == "free"
    with jit.compile_lock():
        with jit.compile_lock("reference"):
            assert other_reference() == "held"
            assert other() == "held"
        assert other_reference() == "free"
    assert other() == "free"


def test_cached_says_whether_a_drivers_index_is_in_the_cache(tmp_path: Path) -> None:
    """``jit.cached``: a driver's numba index (``<module>.<driver>-<line>.py3x.nbi``, in the
    cache's per-source subdirectory) present or not, or no cache directory at all."""
    from trackfw.fast import jit

    assert not jit.cached("run_frames", tmp_path / "absent")
    sub = tmp_path / "fast_0123"
    sub.mkdir()
    (sub / "cycle.run_cycle-1387.py311.nbi").write_bytes(b"")
    assert jit.cached("run_cycle", tmp_path)
    assert not jit.cached("run_frames", tmp_path)


def test_a_run_says_before_it_compiles_the_fast_path(monkeypatch: pytest.MonkeyPatch,
                                                     caplog: pytest.LogCaptureFixture) -> None:
    """``track_and_score`` logs that the first use compiles (minutes) when the cache has
    no driver and the tracker takes the compiled path, and nothing when it has one."""
    import logging

    import trackfw
    from trackfw.cli.compose import tracker_node
    from trackfw.fast import jit
    from trackfw.pipeline import _announce_compile
    from trackfw.recording import iter_frames
    from trackfw.simulate import load_scenario, simulate

    rec = simulate(load_scenario("highway", {"repetitions": 1, "duration_s": 1.0}), 0)[0]
    frames = list(iter_frames(rec))[:4]
    monkeypatch.setattr(jit, "available", lambda: True)
    # tracker=paper runs run_reference_frames (no run_cycle: about a minute to compile)
    for name, driver, how_long in (("paper", "run_reference_frames", "about a minute"),
                                   ("best", "run_frames", "a few minutes")):
        tracker = trackfw.build_tracker(tracker_node([f"tracker={name}"]))
        for cached, said in ((False, True), (True, False)):
            asked = []
            monkeypatch.setattr(jit, "cached", lambda driver, directory=None, c=cached,
                                asked=asked: asked.append(driver) or c)
            caplog.clear()
            with caplog.at_level(logging.INFO, logger="trackfw.pipeline"):
                _announce_compile(tracker, frames)
            assert asked == [driver]
            assert ("compiling the fast path" in caplog.text) is said
            assert (how_long in caplog.text) is said
