"""Track and score recordings: the work behind ``trackfw-run``, usable from Python.

:func:`run_tracker` runs a tracker over frames and returns its output as tables (the
tracker itself knows no pandas); :func:`track_and_score` does it for every recording and
scores the result::

    from trackfw.pipeline import load_recordings, track_and_score
    result = track_and_score(tracker, load_recordings("drives/"), scenario="my-drives")
    print(result.metrics)
"""

from __future__ import annotations

import logging
import time
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np
import pandas as pd

from trackfw.errors import ConfigError, RecordingError
from trackfw.evaluation import EvaluationConfig, availability_table, mse_table
from trackfw.evaluation.source import evaluate_sensors, evaluate_source
from trackfw.frames import SensorFrame
from trackfw.recording import (
    OnInvalidRows,
    Recording,
    ground_truth_table,
    iter_frames,
    load_recording,
)
from trackfw.sequencing import OosmConfig, SequenceCounts, sequence_frames
from trackfw.tracker import Tracker
from trackfw.tracks import TENTATIVE, TrackTable

log = logging.getLogger(__name__)

FUSION = "fusion"


def load_recordings(path: str | Path, *, on_invalid_rows: OnInvalidRows = "error",
                    min_score: float | None = None) -> list[Recording]:
    """One recording (a directory with ``recording.yaml``) or every recording directly
    under ``path`` (sorted by name).

    ``on_invalid_rows`` is passed to :func:`trackfw.recording.load_recording`:
    ``"error"`` (raise at the first invalid row) or ``"drop"`` (drop them, with a warning).
    ``min_score``, when given, drops the detections below it (:func:`drop_low_scores`).
    """
    recs = _load_recordings(path, on_invalid_rows)
    if min_score is None:
        return recs
    return [drop_low_scores(r, min_score) for r in recs]


def drop_low_scores(rec: Recording, min_score: float) -> Recording:
    """``rec`` without the detections whose ``score`` column is below ``min_score``
    (``trackfw-run data.min_score``: a detector's confidence threshold chosen at run
    time). Rows with an empty score are kept; the frames stay. A recording without a
    ``score`` column is a :class:`~trackfw.errors.ConfigError`."""
    det = rec.detections
    if "score" not in det:
        raise ConfigError(f"data.min_score: recording {rec.name!r} has no detection column "
                          f"'score' (got min_score={min_score})")
    keep = ~(det["score"].to_numpy(np.float64) < min_score)
    return replace(rec, detections=det[keep].reset_index(drop=True))


def _load_recordings(path: str | Path, on_invalid_rows: OnInvalidRows) -> list[Recording]:
    p = Path(path)
    if not p.exists():
        raise RecordingError(str(p), "no such recording directory")
    if (p / "recording.yaml").exists():
        return [load_recording(p, on_invalid_rows=on_invalid_rows)]
    if not p.is_dir():
        raise RecordingError(str(p), "not a directory")
    subdirs = sorted(d for d in p.iterdir() if (d / "recording.yaml").is_file())
    if not subdirs:
        raise RecordingError(str(p), "neither a recording (no recording.yaml) nor a directory "
                                     "of recordings")
    return [load_recording(d, on_invalid_rows=on_invalid_rows) for d in subdirs]


TRACK_COLUMNS = ("t", "sensor", "frame", "output_frame", "track_id", "x", "y", "vx", "vy",
                 "var_x", "var_y", "var_vx", "var_vy", "hits", "status")


def run_tracker(tracker: Tracker, frames: Iterable[SensorFrame],
                progress: bool = False) -> tuple[pd.DataFrame, pd.DataFrame]:
    """Run ``tracker`` over ``frames`` and collect its output.

    Returns
    -------
    tracks : DataFrame
        One row per reported (confirmed or coasting) track per output frame: ``t, sensor,
        frame, output_frame, track_id, x, y, vx, vy`` (ego frame, ``relative_rate``
        velocity), ``var_*`` (diagonal of the covariance), ``hits, status``; with an IMM
        also ``p_mode<j>_<Model>``, the model probabilities.
    output_frames : DataFrame
        One row per output frame (one per input frame, also when the list is empty):
        ``output_frame, t, sensor, frame``.
    """
    state = tracker.initial_state()
    chunks: list[tuple[int, SensorFrame, TrackTable]] = []
    out_t: list[float] = []
    out_sensor: list[str] = []
    out_frame: list[int] = []
    iterator: Iterable[SensorFrame] = frames
    if progress:
        from tqdm import tqdm
        iterator = tqdm(frames, desc="tracking", unit="frame", leave=False)
    for k, frame in enumerate(iterator):
        state = tracker.update(state, frame)
        out_t.append(frame.t)
        out_sensor.append(frame.sensor)
        out_frame.append(frame.frame)
        reported = state.tracks.take(state.tracks.status != TENTATIVE)
        if reported.N:
            chunks.append((k, frame, reported))
    output_frames = pd.DataFrame({"output_frame": np.arange(len(out_t)), "t": out_t,
                                  "sensor": out_sensor, "frame": out_frame})
    if not chunks:
        return pd.DataFrame({c: [] for c in TRACK_COLUMNS}), output_frames
    counts = np.array([tt.N for _, _, tt in chunks])
    reports = [tracker.report(tt, f) for _, f, tt in chunks]
    x = np.concatenate([xr for xr, _ in reports])
    var = np.concatenate([np.diagonal(Pr, axis1=1, axis2=2) for _, Pr in reports])
    tracks = pd.DataFrame({
        "t": np.repeat([f.t for _, f, _ in chunks], counts),
        "sensor": np.repeat([f.sensor for _, f, _ in chunks], counts),
        "frame": np.repeat([f.frame for _, f, _ in chunks], counts),
        "output_frame": np.repeat([k for k, _, _ in chunks], counts),
        "track_id": np.concatenate([tt.track_id for _, _, tt in chunks]),
        "x": x[:, 0], "y": x[:, 1], "vx": x[:, 2], "vy": x[:, 3],
        "var_x": var[:, 0], "var_y": var[:, 1], "var_vx": var[:, 2], "var_vy": var[:, 3],
        "hits": np.concatenate([tt.hits for _, _, tt in chunks]),
        "status": np.concatenate([tt.status for _, _, tt in chunks]),
    })
    extra = [tracker.motion.track_columns(tt) for _, _, tt in chunks]
    for name in extra[0]:
        tracks[name] = np.concatenate([cols[name] for cols in extra])
    return tracks, output_frames


def tracker_paths(tracker: Tracker, frames: Sequence[SensorFrame]) -> str:
    """The path (compiled or numpy) the tracker took for ``frames``: one word when all
    sensors took the same, else ``sensor: path`` per sensor."""
    by_sensor = {f.sensor: tracker.path_for(f.sensor, f.kind, f.measures)
                 for f in {(f.sensor, f.kind, f.measures): f for f in frames}.values()}
    if len(set(by_sensor.values())) <= 1:
        return next(iter(by_sensor.values()), "")
    return "; ".join(f"{s}: {p}" for s, p in sorted(by_sensor.items()))


@dataclass
class RunResult:
    """Outputs of :func:`track_and_score` over several runs (recordings).

    ``per_frame`` has one row per frame of every source (``radar``, ``lidar``, ...,
    ``fusion``) with the matched target and its ground truth; ``metrics`` and
    ``availability`` are the paper's tables; ``tracks`` and ``ground_truth`` are long
    tables with a ``run`` column. ``oosm`` holds, per run, the frames the sequencer
    dropped (:func:`trackfw.sequencing.sequence_frames`).
    """

    per_frame: pd.DataFrame
    metrics: pd.DataFrame
    availability: pd.DataFrame
    tracks: pd.DataFrame
    ground_truth: pd.DataFrame
    runtime_s: dict[str, float] = field(default_factory=dict)
    frames: dict[str, int] = field(default_factory=dict)
    oosm: dict[str, SequenceCounts] = field(default_factory=dict)
    paths: dict[str, str] = field(default_factory=dict)

    def runtime_table(self, scenario: str) -> pd.DataFrame:
        """``scenario, run, frames, tracking_s, oosm_late, oosm_duplicate, path``: frames
        tracked, wall-clock time of the tracker alone, frames the sequencer dropped, and
        the tracker's path (``compiled``, or ``numpy`` with the reason; per sensor when
        they differ, :meth:`~trackfw.tracker.Tracker.path_for`)."""
        counts = [self.oosm.get(r, SequenceCounts()) for r in self.runtime_s]
        return pd.DataFrame({"scenario": scenario, "run": list(self.runtime_s),
                             "frames": [self.frames[r] for r in self.runtime_s],
                             "tracking_s": list(self.runtime_s.values()),
                             "oosm_late": [c.late for c in counts],
                             "oosm_duplicate": [c.duplicate for c in counts],
                             "path": [self.paths.get(r, "") for r in self.runtime_s]})


def track_and_score(tracker: Tracker, recordings: Sequence[Recording], scenario: str,
                    evaluation: EvaluationConfig | None = None,
                    progress: bool = False,
                    sensors: Sequence[str] | None = None,
                    oosm: OosmConfig | None = None,
                    transport: Callable[[list[SensorFrame]], list[SensorFrame]] | None = None,
                    ) -> RunResult:
    """Run ``tracker`` on every recording and score raw sensors and fusion alike.

    ``sensors`` restricts the frames the tracker sees (say ``["lidar"]`` for a
    lidar-only tracker); the raw sensors are scored all the same. ``transport``, when
    given, maps a run's frames (in time order) to the order in which they reach the
    tracker (fault injection, :func:`trackfw.faults.inject`: frames delayed by
    :class:`~trackfw.faults.ArrivalDelay`, repeated by
    :class:`~trackfw.faults.DuplicateFrames`). The frames then go through the
    out-of-sequence policy ``oosm`` (default ``OosmConfig()``: drop late frames), which
    also drops exact duplicates (:func:`trackfw.sequencing.sequence_frames`); what it drops
    is logged and counted in ``RunResult.oosm``.
    """
    evaluation = evaluation or EvaluationConfig()
    oosm = oosm or OosmConfig()
    dropped: dict[str, SequenceCounts] = {}
    per_frame, tracks_all, gt_all = [], [], []
    runtime: dict[str, float] = {}
    paths: dict[str, str] = {}
    n_frames: dict[str, int] = {}
    for rec in recordings:
        if not rec.has_ground_truth:
            raise RecordingError(str(rec.path or rec.name),
                                 "has no target_rtk table: scoring needs the target's ground truth")
        frames = list(iter_frames(rec))
        if sensors is not None:
            unknown = sorted(set(sensors) - set(rec.sensors))
            if unknown:
                raise ConfigError(f"data.sensors: {unknown} not in recording {rec.name} "
                                  f"(sensors: {sorted(rec.sensors)})")
            frames = [f for f in frames if f.sensor in sensors]
        if transport is not None:
            frames = transport(frames)
        frames, dropped[rec.name] = sequence_frames(frames, oosm.policy, oosm.latency_s)
        if dropped[rec.name].dropped:
            log.warning("%s: out-of-sequence policy %r dropped %d late and %d duplicate "
                        "frame(s)", rec.name, oosm.policy, dropped[rec.name].late,
                        dropped[rec.name].duplicate)
        t0 = time.perf_counter()
        tracks, out_frames = run_tracker(tracker, frames, progress=progress)
        runtime[rec.name] = time.perf_counter() - t0
        paths[rec.name] = tracker_paths(tracker, frames)
        n_frames[rec.name] = len(frames)
        objects = tracks.rename(columns={"output_frame": "frame_index"})
        target_ids = sorted(int(i) for i in rec.target_rtk["target_id"].unique())  # type: ignore[index]
        for target_id in target_ids:
            sens = evaluate_sensors(rec, config=evaluation, target_id=target_id)
            fus = evaluate_source(FUSION, out_frames["t"].to_numpy(), objects, rec, evaluation,
                                  target_id)
            per_frame += [sens, fus]
        tracks.insert(0, "run", rec.name)
        tracks_all.append(tracks)
        gt = ground_truth_table(rec, np.unique(out_frames["t"].to_numpy()))
        gt.insert(0, "run", rec.name)
        gt_all.append(gt)
        log.info("%s: %d frames, %d track rows, %.3f s tracking", rec.name, len(frames),
                 len(tracks), runtime[rec.name])
    pf = pd.concat(per_frame, ignore_index=True)
    pf["scenario"] = scenario
    return RunResult(per_frame=pf, metrics=mse_table(pf), availability=availability_table(pf),
                     tracks=pd.concat(tracks_all, ignore_index=True),
                     ground_truth=pd.concat(gt_all, ignore_index=True), runtime_s=runtime,
                     paths=paths,
                     frames=n_frames, oosm=dropped)
