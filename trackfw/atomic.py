"""Atomic writes: a file or a directory appears complete at its path, or not at all.

The one writer of the project (a recording directory, the run outputs of
``trackfw-run``, a calibrated tracker config): the content is written into a temporary
sibling of ``path`` (same directory, so the same file system), flushed to disk, given
the permissions a plain ``open``/``mkdir`` would have given it, and renamed over
``path``. A process killed midway leaves at most a hidden ``.NAME.*.tmp`` sibling,
never a file at ``path`` that looks complete.

::

    from trackfw.atomic import write_atomic
    write_atomic(out / "metrics.csv", lambda p: df.to_csv(p, index=False))
    write_atomic(out / "drive-00", lambda d: fill(d), directory=True)
"""

from __future__ import annotations

import os
import shutil
import tempfile
import uuid
from collections.abc import Callable
from pathlib import Path

__all__ = ["write_atomic"]


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def _fsync(path: Path) -> None:
    fd = os.open(path, os.O_RDONLY)
    try:
        os.fsync(fd)
    finally:
        os.close(fd)


def _fsync_tree(path: Path) -> None:
    """Flush a file, or every file of a directory and the directory itself."""
    if path.is_dir():
        for child in sorted(path.iterdir()):
            _fsync_tree(child)
    _fsync(path)


def write_atomic(path: str | os.PathLike[str], write: Callable[[Path], object], *,
                 directory: bool = False) -> Path:
    """Create ``path`` by ``write(tmp)`` on a temporary sibling, then rename it over ``path``.

    Parameters
    ----------
    path : str or path-like
        The file (or directory) to create; its parent is created if needed.
    write : callable
        ``write(tmp)`` writes the content at ``tmp``: a file path that exists, empty,
        or with ``directory=True`` an empty directory to fill.
    directory : bool, default False
        ``path`` is a directory. An existing non-empty directory at ``path`` is moved
        aside, replaced, then removed (restored if the rename fails); an existing
        empty one is replaced. Whether replacing is allowed is the caller's decision.

    Returns
    -------
    Path
        ``path``, absolute.

    Raises
    ------
    Exception
        Whatever ``write`` raises (the temporary sibling is removed, ``path`` is left
        as it was).
    """
    dest = Path(path).absolute()
    dest.parent.mkdir(parents=True, exist_ok=True)
    prefix = f".{dest.name}."
    if directory:
        tmp = Path(tempfile.mkdtemp(prefix=prefix, suffix=".tmp", dir=dest.parent))
    else:
        fd, name = tempfile.mkstemp(prefix=prefix, suffix=".tmp", dir=dest.parent)
        os.close(fd)
        tmp = Path(name)
    old: Path | None = None
    try:
        write(tmp)
        _fsync_tree(tmp)
        os.chmod(tmp, (0o777 if directory else 0o666) & ~_umask())
        if directory and dest.is_dir() and any(dest.iterdir()):
            old = dest.parent / f".{dest.name}.old-{uuid.uuid4().hex[:12]}"
            os.rename(dest, old)
        os.replace(tmp, dest)      # atomic; for a directory, over an empty one only
    except BaseException:
        if tmp.is_dir():
            shutil.rmtree(tmp, ignore_errors=True)
        elif tmp.exists():
            tmp.unlink()
        if old is not None and not dest.exists():
            os.rename(old, dest)
        raise
    if old is not None:
        shutil.rmtree(old, ignore_errors=True)
    _fsync(dest.parent)
    return dest
