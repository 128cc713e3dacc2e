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
