"""A run's tracks and ground truth as a MATLAB ``.mat`` file (``scipy.io.savemat``).

The file holds two structs of column vectors, one element per row of the tables:

- ``tracks``: ``run`` (cell of char), ``t``, ``track_id``, ``x``, ``y``, ``vx``, ``vy``,
  ``hits``, ``status`` and ``P`` (N x 4 x 4, the covariance of ``[x y vx vy]``);
- ``truth``: ``run``, ``t``, ``target_id``, ``x``, ``y``, ``vx``, ``vy``.

In MATLAB: ``s = load('run.mat'); plot(s.tracks.x, s.tracks.y, '.')``.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

if TYPE_CHECKING:
    import pandas as pd

__all__ = ["read_mat", "write_mat"]

_STATE = ("x", "y", "vx", "vy")


def _covariance(tracks: pd.DataFrame) -> np.ndarray:
    P = np.empty((len(tracks), 4, 4))
    for i, a in enumerate(_STATE):
        P[:, i, i] = tracks[f"var_{a}"].to_numpy(dtype=np.float64)
        for j in range(i + 1, 4):
            P[:, i, j] = P[:, j, i] = tracks[f"cov_{a}_{_STATE[j]}"].to_numpy(dtype=np.float64)
    return P


def _column(df: pd.DataFrame, name: str) -> np.ndarray:
    if name == "run":
        return np.array(df["run"].astype(str).tolist(), dtype=object).reshape(-1, 1)
    return df[name].to_numpy().reshape(-1, 1)


def write_mat(path: str | Path, tracks: pd.DataFrame, ground_truth: pd.DataFrame) -> Path:
    """Write ``tracks`` and ``ground_truth`` (rows of ``tracks.parquet`` and
    ``ground_truth.parquet``) to ``path`` (MATLAB 5 format, compressed)."""
    from scipy.io import savemat

    from trackfw.atomic import write_atomic

    cols = [c for c in ("run", "t", "track_id", *_STATE, "hits", "status") if c in tracks]
    tr: dict[str, Any] = {c: _column(tracks, c) for c in cols}
    tr["P"] = _covariance(tracks)
    gt = {c: _column(ground_truth, c)
          for c in ("run", "t", "target_id", *_STATE) if c in ground_truth}
    path = Path(path)
    write_atomic(path, lambda p: savemat(p, {"tracks": tr, "truth": gt},
                                         do_compression=True, oned_as="column",
                                         appendmat=False))
    return path


def read_mat(path: str | Path) -> dict[str, dict[str, np.ndarray]]:
    """The ``tracks`` and ``truth`` structs of a file :func:`write_mat` wrote, as dicts
    of arrays (``run`` as an array of str)."""
    from scipy.io import loadmat

    raw = loadmat(str(path), squeeze_me=True, struct_as_record=False)
    out = {}
    for name in ("tracks", "truth"):
        s = raw[name]
        out[name] = {f: np.atleast_1d(getattr(s, f)) for f in s._fieldnames}
        if "run" in out[name]:
            out[name]["run"] = np.array([str(v) for v in out[name]["run"]])
    return out
