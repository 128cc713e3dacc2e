"""Ground truth of every object of a recording at a source's frames, with the counting
rules of the multi-object evaluation (coverage, RTK gaps, moving objects)."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import pandas as pd
from numpy.typing import ArrayLike, NDArray

from trackfw.errors import TrackfwError
from trackfw.evaluation.mot.config import MotConfig
from trackfw.evaluation.mot.scene import MotScene
from trackfw.recording import ground_truth
from trackfw.recording.model import Recording, SensorInfo

__all__ = ["TruthRows", "in_coverage", "rtk_gap_ok", "scene_from_recording", "target_ids",
           "truth_rows"]


def target_ids(recording: Recording) -> list[int]:
    """The ``target_rtk.target_id`` values of a recording, ascending (empty without RTK)."""
    tr = recording.target_rtk
    if tr is None or len(tr) == 0:
        return []
    if "target_id" not in tr.columns:
        return [0]
    return sorted(int(i) for i in pd.unique(tr["target_id"]))


def in_coverage(xy: NDArray[np.float64], sensors: Sequence[SensorInfo]) -> NDArray[np.bool_]:
    """Whether each ego-frame point lies in the declared coverage of at least one sensor:
    range ``hypot(x, y) <= max_range_m`` and azimuth ``atan2(y, x)`` (deg) within
    ``fov_deg`` (taken modulo 360)."""
    r = np.hypot(xy[:, 0], xy[:, 1])
    az = np.degrees(np.arctan2(xy[:, 1], xy[:, 0]))
    ok = np.zeros(xy.shape[0], dtype=bool)
    for s in sensors:
        lo, hi = s.fov_deg
        inside = np.zeros_like(ok)
        for shift in (-360.0, 0.0, 360.0):
            inside |= (az + shift >= lo) & (az + shift <= hi)
        ok |= inside & (r <= s.max_range_m)
    return ok


def rtk_gap_ok(rtk_t: NDArray[np.float64], t: NDArray[np.float64],
               max_gap_s: float) -> NDArray[np.bool_]:
    """Whether each time ``t`` has an RTK sample at or before and at or after it, at most
    ``max_gap_s`` apart (a time equal to a sample is always covered)."""
    ts = np.sort(rtk_t)
    if ts.size == 0:
        return np.zeros(t.size, dtype=bool)
    after = np.searchsorted(ts, t, side="left")
    before = np.searchsorted(ts, t, side="right") - 1
    inside = (before >= 0) & (after < ts.size)
    gap = np.where(inside, ts[np.minimum(after, ts.size - 1)] - ts[np.maximum(before, 0)],
                   np.inf)
    return inside & (gap <= max_gap_s)


@dataclass(frozen=True)
class TruthRows:
    """Ground-truth rows of every target at a source's frames (see :func:`truth_rows`):
    ``frame (G,)`` index into the frame times, ``target_id (G,)``, ``state (G, 4)``
    ``x, y, vx, vy`` (ego frame, ``relative_rate``), ``scored (G,)``; in target order,
    then frame order."""

    frame: NDArray[np.int64]
    target_id: NDArray[np.int64]
    state: NDArray[np.float64]
    scored: NDArray[np.bool_]


def truth_rows(recording: Recording, frame_t: ArrayLike, sensors: Sequence[str],
               config: MotConfig | None = None) -> TruthRows:
    """Every target's ground truth at the frame times, with the counting rules.

    At each frame time every target of ``target_rtk`` with a ground truth
    (:func:`trackfw.recording.ground_truth`, NaN outside its RTK span) is a row; it is
    *scored* when it lies in the coverage of one of ``sensors``
    (:func:`in_coverage`), its RTK track has no gap longer than ``max_gt_gap_s`` around
    the frame (:func:`rtk_gap_ok`) and, with ``moving_only``, its RTK over-ground speed is
    at least ``static_speed_mps``; otherwise it is ignored (see
    :func:`trackfw.evaluation.mot.scored_scene`).

    Raises
    ------
    TrackfwError
        If a sensor is not in the recording or the recording has no ground truth.
    """
    cfg = config or MotConfig()
    unknown = [s for s in sensors if s not in recording.sensors]
    if unknown:
        raise TrackfwError(f"recording '{recording.name}': no sensor(s) {unknown} (sensors: "
                           f"{sorted(recording.sensors)})")
    ids = target_ids(recording)
    if not ids:
        raise TrackfwError(f"recording '{recording.name}': no target_rtk table, so no ground "
                           "truth to score against")
    t = np.asarray(frame_t, dtype=np.float64).reshape(-1)
    tr = recording.target_rtk
    assert tr is not None
    tid = tr["target_id"].to_numpy(dtype=np.int64) if "target_id" in tr.columns \
        else np.zeros(len(tr), dtype=np.int64)
    rtk_t = tr["t"].to_numpy(dtype=np.float64)
    speed = np.hypot(tr["v_east"].to_numpy(dtype=np.float64),
                     tr["v_north"].to_numpy(dtype=np.float64))
    infos = [recording.sensors[s] for s in sensors]
    frames, rows_id, states, scored = [], [], [], []
    for i in ids:
        sel = tid == i
        gt = ground_truth(recording, t, i)
        valid = np.flatnonzero(np.isfinite(gt[:, :2]).all(axis=1))
        if valid.size == 0:
            continue
        ok = in_coverage(gt[valid, :2], infos) & rtk_gap_ok(rtk_t[sel], t[valid],
                                                             cfg.max_gt_gap_s)
        if cfg.moving_only:
            ts, vs = rtk_t[sel], speed[sel]
            order = np.argsort(ts, kind="stable")
            ok &= np.interp(t[valid], ts[order], vs[order]) >= cfg.static_speed_mps
        frames.append(valid)
        rows_id.append(np.full(valid.size, i, dtype=np.int64))
        states.append(gt[valid])
        scored.append(ok)
    return TruthRows(_cat(frames, 0, np.int64), _cat(rows_id, 0, np.int64),
                     _cat(states, (0, 4), np.float64), _cat(scored, 0, np.bool_))


def scene_from_recording(recording: Recording, frame_t: ArrayLike, hyp_frame: ArrayLike,
                         hyp_id: ArrayLike, hyp_xy: ArrayLike, sensors: Sequence[str],
                         config: MotConfig | None = None) -> MotScene:
    """The :class:`MotScene` of one source on one recording: the ground truth of
    :func:`truth_rows` against the source's objects.

    Parameters
    ----------
    recording : Recording
        The drive, with ``target_rtk``.
    frame_t : array_like, shape (F,)
        Every frame time of the source, s.
    hyp_frame, hyp_id, hyp_xy : array_like, shapes (H,), (H,), (H, 2)
        The source's objects: frame index, track (or object) id, ego-frame position.
    sensors : sequence of str
        The sensors whose coverage counts (the sensors the source saw).
    config : MotConfig, optional
        Counting rules; defaults to ``MotConfig()``.

    Raises
    ------
    TrackfwError
        If a sensor is not in the recording or the recording has no ground truth.
    """
    rows = truth_rows(recording, frame_t, sensors, config)
    return MotScene.from_arrays(frame_t, rows.frame, rows.target_id, rows.state[:, :2],
                                hyp_frame, hyp_id, hyp_xy, rows.scored)


def _cat(parts: list[NDArray], shape: int | tuple[int, int], dtype: type) -> NDArray:
    return np.concatenate(parts) if parts else np.zeros(shape, dtype=dtype)
