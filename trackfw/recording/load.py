"""Reading a recording directory: :func:`load_recording`.

Every table is read as stored (Parquet or CSV) and the whole recording is checked
before it is returned (:mod:`trackfw.recording.schema` for ``recording.yaml``,
:mod:`trackfw.recording.validation` for the tables): every failure raises
:class:`trackfw.errors.RecordingError` naming the file, the column and the first bad
row (a 0-based *data row* index: row 0 is the first row after the CSV header, i.e.
line 2 of the file; for Parquet it is the row position).
``load_recording(path, on_invalid_rows="drop")`` drops invalid rows instead of raising,
with a warning per file and reason (docs/reliability.md).
"""

from __future__ import annotations

import logging
import os
from pathlib import Path

import pandas as pd

from trackfw.errors import RecordingError
from trackfw.recording.columns import DroppedRows
from trackfw.recording.model import Recording
from trackfw.recording.reading import LoaderLimits, inside, read_metadata_file, read_table
from trackfw.recording.schema import (
    EXTENSIONS,
    METADATA_FILE,
    POLICIES,
    REQUIRED_TABLES,
    TABLES,
    OnInvalidRows,
    parse_metadata,
)
from trackfw.recording.validation import build_recording, validate_tables

__all__ = ["load_recording"]

logger = logging.getLogger(__name__)

def _find_table(root: Path, table: str) -> Path | None:
    found = [root / f"{table}.{ext}" for ext in EXTENSIONS if (root / f"{table}.{ext}").exists()]
    if len(found) > 1:
        raise RecordingError(str(found[0]), f"both {found[0].name} and {found[1].name} exist; "
                                            "store each table once, as Parquet or as CSV")
    if not found:
        if table in REQUIRED_TABLES:
            raise RecordingError(str(root / f"{table}.parquet"),
                                 f"missing required file ({table}.parquet or {table}.csv)")
        return None
    if not found[0].is_file():
        raise RecordingError(str(found[0]), "is not a regular file")
    inside(root, found[0])
    return found[0]


def load_recording(path: str | os.PathLike[str], *,
                   on_invalid_rows: OnInvalidRows = "error",
                   limits: LoaderLimits | None = None) -> Recording:
    """Read and validate a recording directory.

    Parameters
    ----------
    path : str or path-like
        The recording directory (holding ``recording.yaml`` and the tables).
    on_invalid_rows : {"error", "drop"}
        What an invalid *row* does. ``"error"`` (the default): the first one raises.
        ``"drop"``: every invalid row is dropped, one warning per file and reason is
        logged with the count and the first dropped row, and the rest is returned,
        valid. Row-level failures are: a non-numeric, empty or infinite value where a
        number is required, an empty or non-integer ``frame``/``target_id``/``object_id``,
        an empty or undeclared ``sensor``, a ``t`` out of order (the fewest rows are
        dropped: a longest non-decreasing subsequence is kept), a second, different
        sample at the same ``t`` in ``ego_rtk``, ``odometry`` or one target's
        ``target_rtk`` (the first is kept), a (sensor, frame) pair listed twice in
        ``frames`` (the first is kept), and detections of a frame missing from
        ``frames`` (including frames dropped there) or with a ``t`` other than their
        frame's. Everything else always raises, whatever the policy: a missing or
        unreadable file, ``recording.yaml`` errors, a missing column, a column of
        booleans, a required table left without rows, a declared sensor left
        without frames.
    limits : LoaderLimits, optional
        The bounds of what is read (default ``LoaderLimits()``: sized for a 10-hour
        drive); see :mod:`trackfw.recording.reading`, the loader policy.

    Returns
    -------
    Recording
        The validated recording. Numeric columns are float64; ``frame``, ``target_id``
        and ``object_id`` are int64 (an empty ``object_id`` is -1); extra columns are
        kept as read.

    Raises
    ------
    RecordingError
        If anything does not follow the format. The message names the file, the
        column and the first bad row (0-based data row index: row 0 is the first row
        after the CSV header).
    ValueError
        If ``on_invalid_rows`` is neither ``"error"`` nor ``"drop"``.
    """
    if on_invalid_rows not in POLICIES:
        raise ValueError(f"on_invalid_rows must be 'error' or 'drop', got {on_invalid_rows!r}")
    root = Path(path)
    if not root.is_dir():
        raise RecordingError(str(root), "recording directory not found" if not root.exists()
                             else "is not a directory (a recording is a directory)")
    limits = limits or LoaderLimits()
    meta_path = root / METADATA_FILE
    if not meta_path.is_file():
        raise RecordingError(str(meta_path), "missing required file")
    inside(root, meta_path)
    try:
        data = read_metadata_file(meta_path, limits)
    except OSError as exc:
        raise RecordingError(str(meta_path), f"cannot read the file ({exc.strerror})") from None
    meta = parse_metadata(data, str(meta_path))

    tables: dict[str, pd.DataFrame | None] = {}
    files: dict[str, str] = {}
    for table in TABLES:
        found = _find_table(root, table)
        files[table] = str(found) if found is not None else str(root / f"{table}.parquet")
        try:
            tables[table] = read_table(found, limits) if found is not None else None
        except OSError as exc:
            raise RecordingError(str(found), f"cannot read the file ({exc.strerror})") from None
    dropped: list[DroppedRows] = []
    checked = validate_tables(meta, tables, files, on_invalid_rows, dropped)
    for d in dropped:
        logger.warning("%s", d)
    rec = build_recording(meta, checked, path=root)
    logger.info("loaded recording '%s' from %s: %d sensors, %d frames, %d detections",
                rec.name, root, len(rec.sensors), len(rec.frames), len(rec.detections))
    return rec
