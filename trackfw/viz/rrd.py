"""A run as a rerun recording (``.rrd``): detections, tracks, truth, ego path, metrics.

Entities (:data:`ENTITIES`), on the timeline ``t`` (s, the recording's clock):

- ``scene/detections/SENSOR``: every detection of the sensor's frame, in the ego frame
  (x forward, y left, m; polar detections at ``range (cos, sin) azimuth``);
- ``scene/tracks``: every reported track at each output frame, labelled with its id
  (one colour per id), ``scene/tracks/velocity`` its velocity arrow (the vector covered
  in ``arrow_s`` seconds) and ``scene/tracks/covariance`` its ``sigma``-sigma position
  ellipse (from ``var_x, var_y, cov_x_y``, an exact rotated contour);
- ``scene/truth``: the ground truth of every target at the output frame, a white 3 m
  square centred on it (a marker, not the target's size; drawn beneath the tracks, their
  ellipses and arrows and the detections), labelled ``gt ID`` (the labels always shown,
  under the square);
- ``world/ego_path`` (static): the ego's RTK path, east/north relative to its first
  sample, and ``world/ego`` its position at ``t``;
- ``metrics/gospa``, ``metrics/gospa_missed``, ``metrics/gospa_false``,
  ``metrics/tracks``: time series (the per-frame GOSPA of ``gospa.parquet``, the number
  of reported tracks).
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from trackfw.errors import TrackfwError

if TYPE_CHECKING:
    import pandas as pd

    from trackfw.recording import Recording

__all__ = ["ENTITIES", "require_rerun", "write_scene"]

ENTITIES: tuple[str, ...] = ("scene/tracks", "scene/tracks/velocity", "scene/tracks/covariance",
                             "scene/truth", "world/ego_path", "world/ego", "metrics/gospa",
                             "metrics/gospa_missed", "metrics/gospa_false", "metrics/tracks")
"""The entities every scene has (besides one ``scene/detections/SENSOR`` per sensor)."""

_N_ELLIPSE = 33
_TRUTH_COLOR = (255, 255, 255)      # white: no track's colour (rerun's class-id palette)
_TRUTH_HALF_SIZE = 1.5              # m: a 3 m square, not the target's size (not in the table)


def require_rerun() -> Any:
    """The ``rerun`` module, or a :class:`TrackfwError` saying how to install it."""
    try:
        import rerun
    except ImportError:
        raise TrackfwError("the scene viewer needs the rerun SDK: pip install -e '.[viz]' "
                           "(or pip install rerun-sdk)") from None
    return rerun


def _ellipses(x: np.ndarray, y: np.ndarray, vxx: np.ndarray, vyy: np.ndarray,
              vxy: np.ndarray, sigma: float) -> np.ndarray:
    """(N, _N_ELLIPSE, 2) closed contours of ``sigma`` standard deviations."""
    cov = np.stack([np.stack([vxx, vxy], -1), np.stack([vxy, vyy], -1)], -2)   # (N, 2, 2)
    w, v = np.linalg.eigh(cov)
    w = np.sqrt(np.clip(w, 0.0, None)) * sigma
    a = np.linspace(0.0, 2.0 * np.pi, _N_ELLIPSE)
    unit = np.stack([np.cos(a), np.sin(a)], -1)                                  # (K, 2)
    pts = np.einsum("nij,nj,kj->nki", v, w, unit)
    return pts + np.stack([x, y], -1)[:, None, :]


def _detections_xy(det: pd.DataFrame) -> np.ndarray:
    if {"x", "y"} <= set(det.columns) and det[["x", "y"]].notna().all(axis=None):
        return det[["x", "y"]].to_numpy(dtype=np.float64)
    if {"range", "azimuth"} <= set(det.columns):
        r = det["range"].to_numpy(dtype=np.float64)
        az = det["azimuth"].to_numpy(dtype=np.float64)
        return np.stack([r * np.cos(az), r * np.sin(az)], -1)
    return det[["x", "y"]].to_numpy(dtype=np.float64)


def write_scene(path: str | Path, tracks: pd.DataFrame, ground_truth: pd.DataFrame,
                recording: Recording, gospa: pd.DataFrame | None = None, *,
                sigma: float = 2.0, arrow_s: float = 1.0) -> Path:
    """Write the scene of one run as a rerun recording at ``path`` (module docstring).

    Parameters
    ----------
    path : str or Path
        The ``.rrd`` file (parents created); open it with ``rerun PATH``.
    tracks, ground_truth : DataFrame
        The run's rows of ``tracks.parquet`` and ``ground_truth.parquet``.
    recording : Recording
        The run's recording (its detections and ego RTK path).
    gospa : DataFrame, optional
        The run's rows of ``gospa.parquet`` (the fusion's per-frame GOSPA).
    sigma : float, default 2.0
        The covariance ellipses' size, standard deviations.
    arrow_s : float, default 1.0
        Velocity arrows show the distance covered in this time, s.

    Returns
    -------
    Path
    """
    rr = require_rerun()
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    rec = rr.RecordingStream("trackfw", recording_id=f"trackfw-{recording.name}")
    rec.save(path)                       # the file sink first: nothing is buffered in memory
    ego = recording.ego_rtk
    if len(ego):
        en = ego[["east", "north"]].to_numpy(dtype=np.float64)
        en = en - en[0]
        rec.log("world/ego_path", rr.LineStrips2D([en]), static=True)
    det = recording.detections
    for (sensor, _frame), d in det.groupby(["sensor", "frame"], sort=False, observed=True):
        rec.set_time("t", duration=float(d["t"].iloc[0]))
        rec.log(f"scene/detections/{sensor}", rr.Points2D(_detections_xy(d), radii=0.25))
    for _k, tr in tracks.groupby("output_frame", sort=True):
        t = float(tr["t"].iloc[0])
        rec.set_time("t", duration=t)
        ids = tr["track_id"].to_numpy(dtype=np.int64)
        xy = tr[["x", "y"]].to_numpy(dtype=np.float64)
        v = tr[["vx", "vy"]].to_numpy(dtype=np.float64)
        rec.log("scene/tracks", rr.Points2D(xy, radii=0.4, class_ids=ids,
                                            labels=[str(i) for i in ids]))
        rec.log("scene/tracks/velocity", rr.Arrows2D(origins=xy, vectors=v * arrow_s,
                                                     class_ids=ids))
        rec.log("scene/tracks/covariance", rr.LineStrips2D(
            _ellipses(xy[:, 0], xy[:, 1], tr["var_x"].to_numpy(dtype=np.float64),
                      tr["var_y"].to_numpy(dtype=np.float64),
                      tr["cov_x_y"].to_numpy(dtype=np.float64), sigma), class_ids=ids))
        rec.log("metrics/tracks", rr.Scalars(float(len(tr))))
        if len(ego):
            i = min(int(np.searchsorted(ego["t"].to_numpy(dtype=np.float64), t)), len(ego) - 1)
            rec.log("world/ego", rr.Points2D(en[i:i + 1], radii=1.0))
    for t_gt, g in ground_truth.groupby("t", sort=True):
        rec.set_time("t", duration=float(t_gt))  # type: ignore[arg-type]
        gid = g["target_id"].to_numpy(dtype=np.int64)
        rec.log("scene/truth", rr.Boxes2D(
            centers=g[["x", "y"]].to_numpy(dtype=np.float64),
            half_sizes=np.full((len(g), 2), _TRUTH_HALF_SIZE), colors=[_TRUTH_COLOR],
            labels=[f"gt {i}" for i in gid], show_labels=True))
    if gospa is not None:
        for t, total, missed, false in zip(*(gospa[c].to_numpy(dtype=np.float64) for c in
                                             ("t", "gospa", "missed", "false")), strict=True):
            rec.set_time("t", duration=float(t))
            rec.log("metrics/gospa", rr.Scalars(float(total)))
            rec.log("metrics/gospa_missed", rr.Scalars(float(missed)))
            rec.log("metrics/gospa_false", rr.Scalars(float(false)))
    rec.flush()
    rec.disconnect()
    return path
