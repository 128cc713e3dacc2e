"""A trackfw run as Stone Soup objects: :class:`stonesoup.types.track.Track` per track
and :class:`stonesoup.types.groundtruth.GroundTruthPath` per target.

::

    from stonesoup.measures import Euclidean
    from stonesoup.metricgenerator.ospametric import GOSPAMetric
    from trackfw.interop.stonesoup import to_stonesoup, POSITION

    tracks, truths = to_stonesoup(run_tracks, run_truth)
    gospa = GOSPAMetric(c=2.0, p=2.0, measure=Euclidean(mapping=POSITION))
    metric = gospa.compute_over_time(*gospa.extract_states(tracks, truths))

States use Stone Soup's ordering ``[x, vx, y, vy]`` (so its CV transition models and
plotters apply; :data:`POSITION` is the position mapping ``(0, 2)``); a track state is a
:class:`~stonesoup.types.state.GaussianState` with the covariance of ``tracks.parquet``
(``var_*``, ``cov_*``) reordered alike. Times: ``epoch + t`` seconds (Stone Soup needs
datetimes). Needs Stone Soup (``pip install -e '.[bench]'``); without it, a
:class:`~trackfw.errors.TrackfwError` says so.
"""

from __future__ import annotations

import datetime
from typing import TYPE_CHECKING, Any

import numpy as np

from trackfw.errors import TrackfwError

if TYPE_CHECKING:
    import pandas as pd

    from trackfw.evaluation.mot import MotScene

__all__ = ["EPOCH", "POSITION", "STATE_ORDER", "scene_to_stonesoup", "to_stonesoup",
           "tracks_to_stonesoup", "truth_to_stonesoup"]

STATE_ORDER: tuple[str, ...] = ("x", "vx", "y", "vy")
"""The state components of the exported states, in Stone Soup's order."""
POSITION: tuple[int, int] = (0, 2)
"""The position components of :data:`STATE_ORDER` (a measure's ``mapping``)."""
EPOCH = datetime.datetime(2000, 1, 1)
"""``t = 0`` of a run, as a datetime."""


def _import() -> Any:
    try:
        import stonesoup.types.groundtruth as gt
        import stonesoup.types.state as st
        import stonesoup.types.track as tr
    except ImportError:
        raise TrackfwError("the Stone Soup export needs Stone Soup: pip install -e "
                           "'.[bench]' (or pip install stonesoup)") from None
    return gt, st, tr


def _covariances(tracks: pd.DataFrame) -> np.ndarray:
    names = STATE_ORDER
    n = len(tracks)
    P = np.empty((n, 4, 4))
    for i, a in enumerate(names):
        P[:, i, i] = tracks[f"var_{a}"].to_numpy(dtype=np.float64)
        for j in range(i + 1, 4):
            b = names[j]
            col = f"cov_{a}_{b}" if f"cov_{a}_{b}" in tracks.columns else f"cov_{b}_{a}"
            P[:, i, j] = P[:, j, i] = tracks[col].to_numpy(dtype=np.float64)
    return P


def _times(t: np.ndarray, epoch: datetime.datetime) -> list[datetime.datetime]:
    return [epoch + datetime.timedelta(seconds=float(v)) for v in t]


def tracks_to_stonesoup(tracks: pd.DataFrame, epoch: datetime.datetime = EPOCH) -> set[Any]:
    """One Stone Soup ``Track`` per ``track_id`` of ``tracks`` (one run's rows of
    ``tracks.parquet``), its states in time order, ``Track.id`` the track id."""
    _, st, tr = _import()
    if tracks.empty:
        return set()
    rows = tracks.sort_values(["track_id", "t"], kind="stable")
    X = rows[list(STATE_ORDER)].to_numpy(dtype=np.float64)
    P = _covariances(rows)
    when = _times(rows["t"].to_numpy(dtype=np.float64), epoch)
    ids = rows["track_id"].to_numpy(dtype=np.int64)
    out = set()
    starts = np.flatnonzero(np.r_[True, ids[1:] != ids[:-1], True])
    for a, b in zip(starts[:-1], starts[1:], strict=True):
        states = [st.GaussianState(X[k].reshape(4, 1), P[k], timestamp=when[k])
                  for k in range(a, b)]
        out.add(tr.Track(states, id=str(ids[a])))
    return out


def truth_to_stonesoup(ground_truth: pd.DataFrame,
                       epoch: datetime.datetime = EPOCH) -> set[Any]:
    """One Stone Soup ``GroundTruthPath`` per ``target_id`` of ``ground_truth`` (one
    run's rows of ``ground_truth.parquet``), ``GroundTruthPath.id`` the target id."""
    gt, _, _ = _import()
    if ground_truth.empty:
        return set()
    rows = ground_truth.sort_values(["target_id", "t"], kind="stable")
    X = rows[list(STATE_ORDER)].to_numpy(dtype=np.float64)
    when = _times(rows["t"].to_numpy(dtype=np.float64), epoch)
    ids = rows["target_id"].to_numpy(dtype=np.int64)
    out = set()
    starts = np.flatnonzero(np.r_[True, ids[1:] != ids[:-1], True])
    for a, b in zip(starts[:-1], starts[1:], strict=True):
        out.add(gt.GroundTruthPath(
            [gt.GroundTruthState(X[k].reshape(4, 1), timestamp=when[k]) for k in range(a, b)],
            id=str(ids[a])))
    return out


def to_stonesoup(tracks: pd.DataFrame, ground_truth: pd.DataFrame,
                 epoch: datetime.datetime = EPOCH) -> tuple[set[Any], set[Any]]:
    """``(tracks, truths)``: :func:`tracks_to_stonesoup` and :func:`truth_to_stonesoup`
    of one run (a table of several runs is refused: their times overlap)."""
    for name, df in (("tracks", tracks), ("ground_truth", ground_truth)):
        if "run" in df.columns and df["run"].nunique() > 1:
            raise TrackfwError(f"{name}: rows of {df['run'].nunique()} runs; export one "
                               f"run at a time (df[df.run == NAME])")
    return tracks_to_stonesoup(tracks, epoch), truth_to_stonesoup(ground_truth, epoch)


def scene_to_stonesoup(scene: MotScene, epoch: datetime.datetime = EPOCH
                       ) -> tuple[set[Any], set[Any]]:
    """``(tracks, truths)`` of a multi-object scene as trackfw's metrics score it
    (:func:`trackfw.evaluation.mot.scored_scene`: the scored ground truth, the tracks on
    ignored objects removed), positions only: states ``[x, y]`` (mapping ``(0, 1)``).

    Stone Soup's GOSPA over these is trackfw's ``gospa.parquet`` (tests/test_interop.py).
    """
    gt, st, tr = _import()
    when = _times(np.asarray(scene.frame_t, dtype=np.float64), epoch)

    def paths(frame: np.ndarray, ids: np.ndarray, xy: np.ndarray, make: Any) -> set[Any]:
        out = set()
        for i in np.unique(ids):
            k = np.flatnonzero(ids == i)
            k = k[np.argsort(frame[k], kind="stable")]
            out.add(make([xy[j].reshape(2, 1) for j in k], [when[frame[j]] for j in k],
                         str(i)))
        return out

    truths = paths(scene.gt_frame, scene.gt_id, scene.gt_xy, lambda xs, ts, i:
                   gt.GroundTruthPath([gt.GroundTruthState(x, timestamp=t)
                                       for x, t in zip(xs, ts, strict=True)], id=i))
    tracks = paths(scene.hyp_frame, scene.hyp_id, scene.hyp_xy, lambda xs, ts, i:
                   tr.Track([st.State(x, timestamp=t) for x, t in zip(xs, ts, strict=True)],
                            id=i))
    return tracks, truths
