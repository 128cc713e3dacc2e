"""trackfw.atomic.write_atomic: the one atomic writer (files and directories)."""

from __future__ import annotations

import os
import stat
from pathlib import Path

import pytest

from trackfw.atomic import write_atomic


def _mode(path: Path) -> int:
    return stat.S_IMODE(path.stat().st_mode)


def test_a_file_appears_complete_with_the_permissions_of_a_plain_open(tmp_path: Path) -> None:
    umask = os.umask(0o022)
    try:
        out = write_atomic(tmp_path / "sub" / "a.csv", lambda p: p.write_text("x,y\n1,2\n"))
    finally:
        os.umask(umask)
    assert out == (tmp_path / "sub" / "a.csv").absolute()
    assert out.read_text() == "x,y\n1,2\n"
    assert _mode(out) == 0o644                      # not mkstemp's 0600
    write_atomic(out, lambda p: p.write_text("new\n"))  # replaces a file
    assert out.read_text() == "new\n"
    assert [p.name for p in out.parent.iterdir()] == ["a.csv"]


def test_a_failed_write_leaves_the_old_content_and_no_temporary(tmp_path: Path) -> None:
    target = tmp_path / "a.txt"
    target.write_text("old")

    def dying(p: Path) -> None:
        p.write_text("half")
        raise KeyboardInterrupt     # as if killed in the middle

    with pytest.raises(KeyboardInterrupt):
        write_atomic(target, dying)
    assert target.read_text() == "old"
    assert [p.name for p in tmp_path.iterdir()] == ["a.txt"]
    with pytest.raises(KeyboardInterrupt):
        write_atomic(tmp_path / "b.txt", dying)
    assert [p.name for p in tmp_path.iterdir()] == ["a.txt"]


def test_a_directory_replaces_the_old_one_whole(tmp_path: Path) -> None:
    target = tmp_path / "rec"
    umask = os.umask(0o022)
    try:
        write_atomic(target, lambda d: (d / "one").write_text("1"), directory=True)
    finally:
        os.umask(umask)
    assert _mode(target) == 0o755                   # not mkdtemp's 0700
    write_atomic(target, lambda d: (d / "two").write_text("2"), directory=True)
    assert sorted(p.name for p in target.iterdir()) == ["two"]

    def dying(d: Path) -> None:
        (d / "three").write_text("3")
        raise RuntimeError("disk full")

    with pytest.raises(RuntimeError, match="disk full"):
        write_atomic(target, dying, directory=True)
    assert sorted(p.name for p in target.iterdir()) == ["two"]
    assert [p.name for p in tmp_path.iterdir()] == ["rec"]
