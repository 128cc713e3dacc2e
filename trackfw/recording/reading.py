"""The loader policy: how every file of a recording is read, and within which bounds.

One place decides what :func:`trackfw.recording.load_recording` accepts from the disk
(docs/reliability.md, "The loader policy"):

- files resolve inside the recording directory: a table or ``recording.yaml`` that is a
  symlink to a file outside it is refused (a message must not echo another file);
- ``recording.yaml`` is read within :class:`LoaderLimits` bounds of size, nesting and
  alias expansion (:mod:`trackfw.yamlsafe`);
- a table is refused before it is read when its file is larger than
  ``max_table_bytes``, when it holds more than ``max_table_rows`` rows, or (Parquet)
  when its rows would take more than ``max_expansion`` times the file's size in memory
  (a few KB that decompress to millions of rows);
- a column name appears once (CSV: pandas would silently rename the second ``x`` to
  ``x.1``; Parquet allows duplicates);
- a column of the format stored in Parquet as a timestamp, duration, date, time,
  binary, list or struct is refused naming its type: times are float seconds;
- CSV: only an empty cell is missing in the ``sensor`` column (a sensor named ``NA``,
  ``None``, ``nan`` or ``null`` is a name); other columns read missing values as
  pandas does.
"""

from __future__ import annotations

import csv
import os
from pathlib import Path
from typing import Annotated, Any

import pandas as pd
import pyarrow as pa
import pyarrow.parquet as pq
from pydantic import BaseModel, ConfigDict, Field

from trackfw.errors import RecordingError, clip
from trackfw.recording.model import MEASUREMENT_COLUMNS
from trackfw.yamlsafe import YamlBoundError, YamlLimits, read_yaml_bounded

__all__ = ["FORMAT_COLUMNS", "LoaderLimits", "inside", "read_metadata_file", "read_table"]

# pandas >= 3 parses CSV floats exactly by default and deprecates the option.
CSV_READ_KW: dict[str, Any] = (
    {"float_precision": "round_trip"} if int(pd.__version__.split(".")[0]) < 3 else {}
)

#: pandas' default missing-value strings (``pandas.read_csv``, ``na_values``).
NA_STRINGS = ("", "#N/A", "#N/A N/A", "#NA", "-1.#IND", "-1.#QNAN", "-NaN", "-nan", "1.#IND",
              "1.#QNAN", "<NA>", "N/A", "NA", "NULL", "NaN", "None", "n/a", "nan", "null")

#: The columns the format defines (docs/recording.md), whose stored type is checked.
FORMAT_COLUMNS = frozenset({"t", "east", "north", "v_east", "v_north", "heading", "yaw_rate",
                            "target_id", "speed", "sensor", "frame", "object_id", "score",
                            *MEASUREMENT_COLUMNS})
TEXT_COLUMNS = frozenset({"sensor"})


class LoaderLimits(BaseModel):
    """The bounds of what :func:`~trackfw.recording.load_recording` reads
    (``trackfw-run data.limits.*``).

    The defaults are sized for a 10-hour drive: 36,000 s of a 20 Hz lidar and a 15 Hz
    radar with about 24 objects a frame is 30 M detection rows (about 3 GB in memory);
    a ``recording.yaml`` is a few KB.
    """

    model_config = ConfigDict(frozen=True, extra="forbid")

    max_table_rows: Annotated[int, Field(gt=0)] = 30_000_000
    """Rows of one table."""
    max_table_bytes: Annotated[int, Field(gt=0)] = 4 * 2**30
    """Size of one table's file on disk, bytes."""
    max_expansion: Annotated[float, Field(gt=1)] = 1000.0
    """Parquet: in-memory size (rows x columns x 8 bytes) over the file's size."""
    max_yaml_bytes: Annotated[int, Field(gt=0)] = 1_000_000
    max_yaml_depth: Annotated[int, Field(gt=0)] = 32
    max_yaml_nodes: Annotated[int, Field(gt=0)] = 100_000
    """Nodes of ``recording.yaml`` with every YAML alias expanded."""

    @property
    def yaml(self) -> YamlLimits:
        return YamlLimits(self.max_yaml_bytes, self.max_yaml_depth, self.max_yaml_nodes)


def inside(root: Path, path: Path) -> None:
    """Refuse ``path`` unless it resolves inside the recording directory ``root``."""
    real = path.resolve()
    if not real.is_relative_to(root.resolve()):
        raise RecordingError(str(path), "is a symlink to a file outside the recording "
                                        "directory (refused: a recording is one directory)")


def read_metadata_file(path: Path, limits: LoaderLimits) -> Any:
    """The parsed content of ``recording.yaml`` (bounded; see the module docstring)."""
    try:
        return read_yaml_bounded(path, limits.yaml)
    except YamlBoundError as exc:
        msg = str(exc)
        raise RecordingError(str(path), msg if msg.startswith("not valid YAML")
                             else f"refused: {msg}") from None
    except UnicodeDecodeError as exc:
        raise RecordingError(str(path), f"not valid YAML: not UTF-8 text ({exc.reason} at "
                                        f"byte {exc.start})") from None


def _check_size(path: Path, limits: LoaderLimits) -> int:
    size = os.stat(path).st_size
    if size > limits.max_table_bytes:
        raise RecordingError(str(path), f"the file has {size} bytes, more than the limit "
                                        f"data.limits.max_table_bytes={limits.max_table_bytes}")
    return size


def _check_rows(path: Path, rows: int, limits: LoaderLimits) -> None:
    if rows > limits.max_table_rows:
        raise RecordingError(str(path), f"the table has more than {limits.max_table_rows} "
                                        f"rows (the limit data.limits.max_table_rows)")


def _duplicates(path: Path, names: list[str]) -> None:
    seen: set[str] = set()
    for name in names:
        if name in seen:
            raise RecordingError(str(path), "the column appears twice in the header (each "
                                            "column once)", column=name)
        seen.add(name)


_REFUSED_TYPES = (
    (pa.types.is_timestamp, "a timestamp"), (pa.types.is_duration, "a duration"),
    (pa.types.is_date, "a date"), (pa.types.is_time, "a time of day"),
    (pa.types.is_binary, "binary"), (pa.types.is_large_binary, "binary"),
    (pa.types.is_fixed_size_binary, "binary"), (pa.types.is_list, "a list"),
    (pa.types.is_large_list, "a list"), (pa.types.is_struct, "a struct"),
    (pa.types.is_map, "a map"), (pa.types.is_interval, "an interval"),
)


def _check_parquet_schema(path: Path, schema: pa.Schema) -> None:
    _duplicates(path, [str(n) for n in schema.names])
    for field in schema:
        if field.name not in FORMAT_COLUMNS:
            continue       # extra columns are kept as read
        for test, what in _REFUSED_TYPES:
            if test(field.type):
                unit = ("times are float seconds (for example (t - t[0]) / 1e9 of "
                        "nanoseconds, stored as float64)" if field.name == "t"
                        else "store it as a number" if field.name not in TEXT_COLUMNS
                        else "store it as text")
                raise RecordingError(str(path), f"stored as {what} ({clip(str(field.type))}), "
                                                f"not read as a guess: {unit}",
                                     column=field.name)


def _read_parquet(path: Path, size: int, limits: LoaderLimits) -> pd.DataFrame:
    meta = pq.ParquetFile(path).metadata
    _check_rows(path, meta.num_rows, limits)
    in_memory = meta.num_rows * max(meta.num_columns, 1) * 8
    if in_memory > 64 * 2**20 and in_memory > limits.max_expansion * max(size, 1):
        raise RecordingError(str(path), f"{size} bytes on disk that would decompress to "
                                        f"{meta.num_rows} rows (about {in_memory // 2**20} MB), "
                                        f"more than data.limits.max_expansion="
                                        f"{limits.max_expansion:g} times the file")
    schema = meta.schema.to_arrow_schema()
    _check_parquet_schema(path, schema)
    return pq.read_table(path).to_pandas()


def _csv_header(path: Path) -> list[str]:
    with open(path, newline="", encoding="utf-8") as f:
        row = next(csv.reader(f), None)
    return [] if row is None else row


def _read_csv(path: Path, limits: LoaderLimits) -> pd.DataFrame:
    header = _csv_header(path)
    _duplicates(path, header)
    na = {name: ([""] if name in TEXT_COLUMNS else list(NA_STRINGS)) for name in header}
    df = pd.read_csv(path, dtype={"sensor": str}, low_memory=False, keep_default_na=False,
                     na_values=na, nrows=limits.max_table_rows + 1, **CSV_READ_KW)
    _check_rows(path, len(df), limits)
    return df


def read_table(path: Path, limits: LoaderLimits) -> pd.DataFrame:
    """One table file (Parquet or CSV) as a DataFrame, with string column names, within
    ``limits``; every failure is a :class:`~trackfw.errors.RecordingError`."""
    size = _check_size(path, limits)
    kind = "Parquet" if path.suffix == ".parquet" else "CSV"
    try:
        df = _read_parquet(path, size, limits) if kind == "Parquet" else _read_csv(path, limits)
    except RecordingError:
        raise
    except pd.errors.EmptyDataError:
        raise RecordingError(str(path), "the file is empty (a CSV table needs at least its "
                                        "header row)") from None
    except UnicodeDecodeError as exc:
        raise RecordingError(str(path), f"cannot read the {kind} file (not UTF-8 text: "
                                        f"{exc.reason} at byte {exc.start})") from None
    except Exception as exc:  # pyarrow and the CSV parser raise many types
        raise RecordingError(str(path), f"cannot read the {kind} file "
                                        f"({type(exc).__name__}: {exc})") from None
    if not isinstance(df.index, pd.RangeIndex):  # a pandas index stored in the Parquet file
        df = df.reset_index(drop=all(n is None for n in df.index.names))
    df.columns = [str(c) for c in df.columns]
    _duplicates(path, list(df.columns))
    return df
