"""One table under validation: type conversions and row checks that raise or drop.

A :class:`Table` holds the rows of one file kept so far and converts its columns in
place (``to_float``, ``to_int``, ``to_text``) while checking them (``finite``,
``sorted_t``, ``declared_sensor``, ...). An invalid row raises a
:class:`~trackfw.errors.RecordingError` naming the file, the column and the row, or,
with ``on_invalid_rows="drop"``, is dropped and counted in a :class:`DroppedRows`.
The rules of each table of the format are in :mod:`trackfw.recording.validation`.
"""

from __future__ import annotations

import bisect
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any, NoReturn

import numpy as np
import pandas as pd
from numpy.typing import NDArray

from trackfw.errors import RecordingError, clip
from trackfw.recording.model import SensorInfo
from trackfw.recording.schema import OnInvalidRows

__all__ = ["DroppedRows", "Table", "first_true", "nonfinite", "show"]


def show(value: object) -> str:
    """repr of a cell value, numpy scalars shown as plain Python numbers, bounded
    (:func:`trackfw.errors.clip`)."""
    return clip(value.item() if isinstance(value, np.generic) else value)


def first_true(mask: NDArray[np.bool_]) -> int | None:
    """Index of the first True of ``mask``, None if there is none."""
    idx = np.flatnonzero(mask)
    return int(idx[0]) if idx.size else None


def nonfinite(v: float) -> str:
    """How a non-finite value is named in messages."""
    return "empty (NaN)" if np.isnan(v) else f"infinite ({v})"


def _longest_non_decreasing(t: NDArray[np.float64]) -> NDArray[np.bool_]:
    """Mask of a longest non-decreasing subsequence of ``t``: the fewest rows to drop.

    Patience sorting, O(n log n); ties go to the earliest rows.
    """
    n = len(t)
    tails: list[float] = []      # smallest tail value of a subsequence of each length
    tail_idx: list[int] = []
    prev = np.full(n, -1, dtype=np.int64)
    for i, v in enumerate(t.tolist()):
        k = bisect.bisect_right(tails, v)
        if k == len(tails):
            tails.append(v)
            tail_idx.append(i)
        else:
            tails[k] = v
            tail_idx[k] = i
        prev[i] = tail_idx[k - 1] if k else -1
    keep = np.zeros(n, dtype=bool)
    i = tail_idx[-1] if tail_idx else -1
    while i >= 0:
        keep[i] = True
        i = int(prev[i])
    return keep


@dataclass(frozen=True)
class DroppedRows:
    """Rows that ``load_recording(..., on_invalid_rows="drop")`` dropped for one reason."""

    file: str
    column: str | None
    reason: str
    count: int
    first_row: int          # 0-based data row in the file, as in error messages
    first_message: str      # what the error would have said about that first row

    def __str__(self) -> str:
        col = f"column '{self.column}', " if self.column is not None else ""
        return (f"{self.file}: dropped {self.count} invalid row(s): {self.reason} "
                f"(first: {col}row {self.first_row}: {self.first_message})")


class Table:
    """One table under validation, and what to do with its invalid rows.

    ``df`` holds the rows kept so far, with the converted columns in place of the read
    ones; ``row[i]`` is the 0-based data row in the file of ``df`` row ``i`` (the row
    that messages name). With ``policy="error"`` the first invalid row raises; with
    ``"drop"`` every invalid row of a check is dropped and recorded in ``dropped``.
    """

    def __init__(self, df: pd.DataFrame, file: str, policy: OnInvalidRows,
                 dropped: list[DroppedRows]) -> None:
        self.df = df.copy()
        self.file = file
        self.drop = policy == "drop"
        self.row = np.arange(len(df), dtype=np.int64)
        self.dropped = dropped
        self.n_dropped = 0

    def __len__(self) -> int:
        return len(self.df)

    def col(self, name: str) -> NDArray[Any]:
        return np.asarray(self.df[name].to_numpy())

    def fail(self, message: str, *, column: str | None = None,
             pos: int | None = None) -> NoReturn:
        """Raise an error that no policy can drop (``pos`` is a row of ``df``)."""
        raise RecordingError(self.file, message, column=column,
                             row=None if pos is None else int(self.row[pos]))

    def reject(self, mask: NDArray[np.bool_], column: str | None, reason: str,
               message: Callable[[int], str]) -> None:
        """The rows of ``mask`` are invalid: raise naming the first, or drop them all.

        ``message(i)`` describes row ``i`` of ``df``; ``reason`` sums up the check.
        """
        bad = first_true(mask)
        if bad is None:
            return
        if not self.drop:
            self.fail(message(bad), column=column, pos=bad)
        count = int(np.count_nonzero(mask))
        self.dropped.append(DroppedRows(self.file, column, reason, count, int(self.row[bad]),
                                        message(bad)))
        self.n_dropped += count
        keep = ~np.asarray(mask, dtype=bool)
        self.df = self.df[keep].reset_index(drop=True)
        self.row = self.row[keep]

    # ----------------------------------------------------------------- checks

    def require_columns(self, columns: Sequence[str]) -> None:
        for col in columns:
            if col not in self.df.columns:
                self.fail(f"missing required column (columns present: "
                          f"{[str(c) for c in self.df.columns]})", column=col)

    def require_rows(self) -> None:
        if len(self.df) == 0:
            after = (f" (all {self.n_dropped} rows were invalid and dropped)"
                     if self.n_dropped else "")
            self.fail(f"the table has no rows; at least one is required{after}")

    def to_float(self, col: str) -> None:
        """Column ``col`` as float64; a value that is not a number makes its row invalid."""
        s = self.df[col]
        if pd.api.types.is_bool_dtype(s.dtype):  # a whole column of booleans: not a row
            self.fail("boolean values where numbers are expected", column=col,
                      pos=0 if len(s) else None)
        if not pd.api.types.is_numeric_dtype(s.dtype):
            cells = s.to_numpy(dtype=object)
            coerced = pd.to_numeric(s, errors="coerce")
            self.reject((s.notna() & coerced.isna()).to_numpy(dtype=bool), col,
                        f"non-numeric value in column '{col}'",
                        lambda i: f"non-numeric value {show(cells[i])} in a numeric column")
            s = self.df[col]
            cells = s.to_numpy(dtype=object)
            bools = np.array([isinstance(v, bool | np.bool_) for v in cells], dtype=bool)
            self.reject(bools, col, f"non-numeric value in column '{col}'",
                        lambda i: f"non-numeric value {show(cells[i])} in a numeric column")
            s = pd.to_numeric(self.df[col], errors="coerce")
        self.df[col] = np.asarray(s.to_numpy(dtype=np.float64, na_value=np.nan),
                                  dtype=np.float64)

    def finite(self, col: str, why: str = "", rows: NDArray[np.bool_] | None = None,
               reason: str | None = None) -> None:
        """Every value of ``col`` (in ``rows``, if given) is finite."""
        v = self.col(col).astype(np.float64)
        mask = ~np.isfinite(v)
        if rows is not None:
            mask &= rows
        self.reject(mask, col, reason or f"empty (NaN) or infinite value in column '{col}'",
                    lambda i: f"{nonfinite(v[i])} value in a required numeric column{why}")

    def to_int(self, col: str, fill: int | None = None) -> None:
        """Column ``col`` as int64: integral numbers; empty cells become ``fill`` if given."""
        s = self.df[col]
        exact = pd.api.types.is_integer_dtype(s.dtype) and not s.hasnans
        cells = s.to_numpy(dtype=object)
        before = self.row

        def cell(i: int) -> str:  # the cell as read, for row i of the current df
            return show(cells[int(np.searchsorted(before, self.row[i]))])

        self.to_float(col)
        values = self.col(col).astype(np.float64)
        empty = np.isnan(values)
        if fill is not None:
            self.df[col] = values = np.where(empty, float(fill), values)
        else:
            self.reject(empty, col, f"empty value in integer column '{col}'",
                        lambda i: "empty value in a required integer column")
            values = self.col(col).astype(np.float64)
        bad = ~np.isfinite(values) | (values != np.round(values)) | (np.abs(values) > 2**62)
        self.reject(bad, col, f"non-integer value in column '{col}'",
                    lambda i: f"non-integer value {cell(i)} in an integer column")
        values = self.col(col).astype(np.float64)
        if exact:  # exact beyond 2**53
            kept = np.searchsorted(before, self.row)
            self.df[col] = np.asarray(s.to_numpy(dtype=np.int64)[kept], dtype=np.int64)
        else:
            self.df[col] = values.astype(np.int64)

    def to_text(self, col: str) -> None:
        s = self.df[col]
        empty = s.isna().to_numpy(dtype=bool) | (s.astype(str).str.len() == 0).to_numpy(dtype=bool)
        self.reject(empty, col, "empty sensor name", lambda i: "empty sensor name")
        self.df[col] = self.df[col].astype(str)

    def sorted_t(self) -> None:
        """``t`` is non-decreasing; ``drop`` keeps a longest non-decreasing subsequence."""
        t = self.col("t").astype(np.float64)
        dec = np.diff(t) < 0
        bad = first_true(dec)
        if bad is None:
            return
        if not self.drop:
            self.fail(f"t decreases ({show(t[bad + 1])} after {show(t[bad])}); every table "
                      "must be non-decreasing in t (the loader sorts nothing)",
                      column="t", pos=bad + 1)
        keep = _longest_non_decreasing(t)
        before = np.maximum.accumulate(np.where(keep, t, -np.inf))
        after = np.minimum.accumulate(np.where(keep, t, np.inf)[::-1])[::-1]

        def message(i: int) -> str:
            if before[i] > t[i]:
                return f"t decreases ({show(t[i])} after {show(before[i])})"
            return f"t = {show(t[i])} is later than the rows after it ({show(after[i])})"

        self.reject(~keep, "t", "t out of order (the fewest rows whose removal leaves t "
                                "non-decreasing)", message)

    def bounded(self, col: str, limit: float, unit: str) -> None:
        """Every finite value of ``col`` is within ``[-limit, limit]`` (the numerical guards
        of :mod:`trackfw.physical`); a value beyond makes its row invalid."""
        v = self.col(col).astype(np.float64)
        with np.errstate(invalid="ignore"):
            mask = np.isfinite(v) & (np.abs(v) > limit)   # non-finite: the finite check's
        self.reject(mask, col, f"value beyond the physical limit in column '{col}'",
                    lambda i: f"value {show(v[i])} beyond the physical limit |{col}| <= "
                              f"{limit:g} {unit}")

    def declared_sensor(self, sensors: Mapping[str, SensorInfo]) -> None:
        sensor = self.col("sensor")
        known = np.isin(sensor, np.asarray(list(sensors), dtype=object))
        self.reject(~known, "sensor", "sensor not declared in recording.yaml",
                    lambda i: f"sensor {show(sensor[i])} is not declared in recording.yaml "
                              f"(declared: {show(list(sensors))})")
