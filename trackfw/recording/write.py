"""Writing a recording directory: :func:`write_recording`, validated and atomic."""

from __future__ import annotations

import logging
import os
from pathlib import Path
from typing import Any

import pandas as pd
import yaml

from trackfw.atomic import write_atomic
from trackfw.errors import RecordingError
from trackfw.recording.model import Recording
from trackfw.recording.schema import EXTENSIONS, METADATA_FILE, TABLES, TableFormat, metadata_dict
from trackfw.recording.validation import validate_recording

__all__ = ["write_recording"]

logger = logging.getLogger(__name__)


class _Dumper(yaml.SafeDumper):
    """Safe YAML with short lists of scalars on one line (``fov_deg: [-28.0, 28.0]``)."""


def _represent_list(dumper: yaml.SafeDumper, data: list[Any]) -> yaml.Node:
    flow = len(data) <= 8 and all(isinstance(v, str | int | float | bool) for v in data)
    return dumper.represent_sequence("tag:yaml.org,2002:seq", data, flow_style=flow)


_Dumper.add_representer(list, _represent_list)


def write_recording(recording: Recording, path: str | os.PathLike[str],
                    format: TableFormat = "parquet", *, overwrite: bool = False) -> Path:
    """Write a recording directory that :func:`load_recording` reads back identically.

    The recording is validated first (:func:`validate_recording`), then written into a
    temporary directory next to ``path`` which is renamed to ``path`` once complete
    (:func:`trackfw.atomic.write_atomic`), so an interrupted write never leaves a
    partial recording at ``path``.

    Parameters
    ----------
    recording : Recording
        The recording to write.
    path : str or path-like
        The recording directory to create. Its parent is created if needed.
    format : {"parquet", "csv"}
        Storage of the tables.
    overwrite : bool
        Replace an existing non-empty directory at ``path``; otherwise that is an error.

    Returns
    -------
    Path
        The written directory.

    Raises
    ------
    RecordingError
        If the recording is invalid, or ``path`` exists (and is not an empty directory)
        while ``overwrite`` is false.
    ValueError
        If ``format`` is neither ``"parquet"`` nor ``"csv"``.
    """
    if format not in EXTENSIONS:
        raise ValueError(f"format must be 'parquet' or 'csv', got {format!r}")
    dest = Path(path).absolute()
    rec = validate_recording(recording, format)
    if dest.exists() or dest.is_symlink():
        if not dest.is_dir():
            raise RecordingError(str(dest), "exists and is not a directory")
        if any(dest.iterdir()) and not overwrite:
            raise RecordingError(str(dest), "exists and is not empty; pass overwrite=True to "
                                            "replace it")
    def fill(tmp: Path) -> None:
        for table in TABLES:
            df: pd.DataFrame | None = getattr(rec, table)
            if df is None:
                continue
            file = tmp / f"{table}.{format}"
            if format == "parquet":
                df.to_parquet(file, index=False, engine="pyarrow")
            else:
                df.to_csv(file, index=False)
        # written last: a directory without it never loads
        (tmp / METADATA_FILE).write_text(yaml.dump(metadata_dict(rec), Dumper=_Dumper,
                                                   sort_keys=False, allow_unicode=True),
                                         encoding="utf-8")

    write_atomic(dest, fill, directory=True)
    logger.info("wrote recording '%s' to %s (%s)", rec.name, dest, format)
    return dest
