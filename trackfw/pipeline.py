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
import os
import time
from collections.abc import Callable, Iterable, Sequence, Sized
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np
import pandas as pd
from numpy.typing import NDArray

from trackfw.errors import ConfigError, RecordingError, announce, clip, one_line
from trackfw.evaluation import EvaluationConfig, availability_table, mse_table
from trackfw.evaluation.consistency import COV_COLUMNS, consistency_table
from trackfw.evaluation.mot import (
    GospaFrames,
    MotScene,
    identified_sensors,
    mot_metrics,
    sensor_scene,
    tracks_scene,
)
from trackfw.evaluation.source import evaluate_sensors, evaluate_source
from trackfw.evaluation.target import evaluation_target
from trackfw.fast.spec import Assembly
from trackfw.frames import SensorFrame
from trackfw.geometry import POLAR_COLUMNS
from trackfw.kalman import Array
from trackfw.physical import MAX_RANGE_M, MAX_SPEED_MPS, MAX_VARIANCE
from trackfw.recording import (
    LoaderLimits,
    OnInvalidRows,
    Recording,
    ground_truth_table,
    iter_frames,
    load_recording,
)
from trackfw.sequencing import OosmConfig, SequenceCounts, sequence_frames
from trackfw.tracker import Tracker, TrackerState
from trackfw.tracks import TrackTable

log = logging.getLogger(__name__)

FUSION = "fusion"


def load_recordings(path: str | Path, *, on_invalid_rows: OnInvalidRows = "error",
                    min_score: float | None = None, limits: LoaderLimits | None = None,
                    strict: bool = False) -> list[Recording]:
    """One recording (a directory with ``recording.yaml``) or every recording directly
    under ``path`` (sorted by name).

    ``on_invalid_rows`` and ``limits`` are passed to
    :func:`trackfw.recording.load_recording`: ``"error"`` (raise at the first invalid
    row) or ``"drop"`` (drop them, with a warning). ``min_score``, when given, drops the
    detections below it (:func:`drop_low_scores`). In a directory of recordings, a
    subdirectory without ``recording.yaml`` is skipped with a warning (an error with
    ``strict``; hidden ones, ``.name``, silently), and two recordings with the same
    ``name`` are refused (the name keys every output table).
    """
    recs = _load_recordings(path, on_invalid_rows, limits, strict)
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


def _load_recordings(path: str | Path, on_invalid_rows: OnInvalidRows,
                     limits: LoaderLimits | None, strict: bool) -> list[Recording]:
    p = Path(path)
    if not p.exists():
        raise RecordingError(str(p), "no such recording directory")
    if (p / "recording.yaml").exists():
        return [load_recording(p, on_invalid_rows=on_invalid_rows, limits=limits)]
    if not p.is_dir():
        raise RecordingError(str(p), "not a directory")
    try:
        entries = sorted(p.iterdir())
    except OSError as exc:
        raise RecordingError(str(p), f"cannot list the directory ({exc.strerror})") from None
    subdirs = [d for d in entries if d.is_dir() and (d / "recording.yaml").is_file()]
    if not subdirs:
        raise RecordingError(str(p), "neither a recording (no recording.yaml) nor a directory "
                                     "of recordings")
    skipped = [d.name for d in entries if d.is_dir() and d not in subdirs
               and not d.name.startswith(".")]
    if skipped:
        announce(log, RecordingError(
            str(p), f"skipped {len(skipped)} of {len(skipped) + len(subdirs)} subdirectories "
                    f"without a usable recording.yaml: {clip(skipped)}"), strict)
    recs = [load_recording(d, on_invalid_rows=on_invalid_rows, limits=limits) for d in subdirs]
    seen: dict[str, Path] = {}
    for d, rec in zip(subdirs, recs, strict=True):
        if rec.name in seen:
            raise RecordingError(str(d / "recording.yaml"), f"name: {clip(rec.name)} is also "
                                 f"the name of {seen[rec.name].name}; the recordings of one "
                                 "directory need distinct names (a name keys every output)")
        seen[rec.name] = d
    return recs


TRACK_COLUMNS = ("t", "sensor", "frame", "output_frame", "track_id", "x", "y", "vx", "vy",
                 *(name for name, _, _ in COV_COLUMNS), "hits", "status")


def run_tracker(tracker: Tracker, frames: Iterable[SensorFrame],
                progress: bool = False) -> tuple[pd.DataFrame, pd.DataFrame]:
    """Run ``tracker`` over ``frames`` and collect its output.

    Returns
    -------
    tracks : DataFrame
        One row per reported (confirmed or coasting) track per output frame: ``t, sensor,
        frame, output_frame, track_id, x, y, vx, vy`` (ego frame, ``relative_rate``
        velocity), ``var_*`` (diagonal of the covariance) and ``cov_*`` (its upper
        off-diagonal terms, :data:`trackfw.evaluation.consistency.COV_COLUMNS`),
        ``hits, status``; with an IMM also ``p_mode<j>_<Model>``, the model probabilities.
    output_frames : DataFrame
        One row per output frame (one per input frame, also when the list is empty):
        ``output_frame, t, sensor, frame``.

    The frames of sensors on the compiled path run many at a time (one compiled call per
    chunk of :data:`_CHUNK_FRAMES`, the same cycle as ``Tracker.update``'s and the same
    output); the others, and every frame of a tracker class that overrides ``update``,
    frame by frame.
    """
    tracks, output_frames, _, dropped = _run_tracker(tracker, frames, progress)
    if dropped.count:
        log.warning("the tracker dropped %d frame(s) it could not process (first: %s)",
                    dropped.count, dropped.first)
    return tracks, output_frames


@dataclass(frozen=True)
class DroppedFrames:
    """Frames the tracker could not process (:func:`run_tracker`): finite but absurd
    input made its update raise; the frame was skipped, the state kept."""

    count: int = 0
    first: str = ""      # the first one: sensor, frame, t and the error


#: frames tracked, untimed, before the first recording's timed run (track_and_score): they
#: load the compiled cycle, whose first use compiles it
WARM_FRAMES = 16
#: frames per compiled call of run_tracker (a chunk that fails runs again frame by frame)
_CHUNK_FRAMES = 512


def _run_tracker(tracker: Tracker, frames: Iterable[SensorFrame], progress: bool = False,
                 ) -> tuple[pd.DataFrame, pd.DataFrame, pd.DataFrame, DroppedFrames]:
    """:func:`run_tracker`, the NIS of every update (``TrackerState.nis``) as a table
    ``output_frame, sensor, nis, dof``, and the frames dropped.

    A frame whose update raises ``ValueError`` or ``ArithmeticError`` (a scipy or
    numpy failure on finite but absurd values: an overflow, a covariance no longer
    positive definite) is dropped: the state stays as it was, the frame has no output
    frame, and it is counted (``runtime.csv: dropped_frames``); the tracks that cannot
    be processed any more (non-finite, or beyond :mod:`trackfw.physical`'s limits: born
    from an absurd detection) are removed then. The guard is a ``try`` around the
    update: nothing on the hot path."""
    state = tracker.initial_state()
    bad = 0
    first_bad = ""
    nis_parts: list[tuple[Array, Array, Array]] = []   # output frame, dof, nis
    # The reported rows, in frame order: each compiled chunk's at once (its table is a
    # view of the driver's reused buffers), the frames tracked one by one since the last
    # chunk together (their lists kept, not copied, until then)
    parts: list[dict[str, np.ndarray]] = []
    pending: list[TrackTable] = []
    pending_rows: list[int] = []
    pending_k0 = 0
    out_t: list[float] = []
    out_sensor: list[str] = []
    out_frame: list[int] = []
    speed: list[float] = []
    yaw_rate: list[float] = []
    iterator: Iterable[SensorFrame] = frames
    bar = None
    if progress:
        from tqdm import tqdm
        bar = tqdm(desc="tracking", unit="frame", leave=False,
                   total=len(frames) if isinstance(frames, Sized) else None)

    def output(chunk: Sequence[SensorFrame]) -> None:
        out_t.extend(f.t for f in chunk)
        out_sensor.extend(f.sensor for f in chunk)
        out_frame.extend(f.frame for f in chunk)
        speed.extend(f.speed_mps for f in chunk)
        yaw_rate.extend(f.yaw_rate_rps for f in chunk)

    def report(table: TrackTable, per_frame: NDArray[np.int64], k0: int) -> None:
        """The rows the manager reports of ``table``, the lists of the output frames
        ``k0, k0 + 1, ...`` (``per_frame`` rows each), at each frame's time and
        odometry (Tracker.report_rows: report's values, batched), into ``parts``. Only
        the reported rows' columns are gathered (a compiled chunk's read where the driver
        wrote them); an IMM's per-model states are not reported, so not copied."""
        if not table.N:
            return
        k1 = k0 + per_frame.size
        local = np.repeat(np.arange(per_frame.size), per_frame)
        shown = np.flatnonzero(tracker.manager.reported(table, np.asarray(out_t[k0:k1])[local]))
        if not shown.size:
            return
        at = local[shown]
        x, P = tracker.report_rows(table, np.asarray(speed[k0:k1])[at],
                                   np.asarray(yaw_rate[k0:k1])[at], shown)
        part: dict[str, np.ndarray] = {
            "k": at + k0, "x": x, "P": P, "track_id": table.track_id[shown],
            "hits": table.hits[shown], "status": table.status[shown]}
        for name, column in tracker.motion.track_columns(table).items():
            part["m:" + name] = column[shown]
        parts.append(part)

    def report_pending() -> None:
        if pending:
            report(type(pending[0]).concatenate(pending, modes=False),
                   np.asarray(pending_rows, np.int64), pending_k0)
            pending.clear()
            pending_rows.clear()

    def one(frame: SensorFrame) -> None:
        nonlocal state, bad, first_bad, pending_k0
        try:
            state = tracker.update(state, frame)
        except (ValueError, ArithmeticError) as err:
            state = _pruned(state)
            if not bad:
                first_bad = (f"sensor {clip(frame.sensor)} frame {frame.frame} at t = "
                             f"{frame.t!r}: {type(err).__name__}: {clip(str(err), 80)}")
            bad += 1
            return
        k = len(out_t)
        if state.nis.size:
            L = state.nis.size
            nis_parts.append((np.full(L, k), np.full(L, len(frame.measures)), state.nis))
        output((frame,))
        if not pending:
            pending_k0 = k
        pending.append(state.tracks)
        pending_rows.append(state.tracks.N)

    # Frames of compiled sensors run many at a time (one compiled call per chunk, the
    # same cycle as Tracker.update's: trackfw.fast.path.compiled_frames); a chunk that
    # fails (a frame the update would drop) runs again frame by frame, as any other.
    batch = type(tracker).update is Tracker.update
    chunk: list[SensorFrame] = []
    lanes: dict[int, int] = {}
    assemblies: list[Assembly] = []
    lane: list[int] = []

    def flush() -> None:
        nonlocal state
        if not chunk:
            return
        times = np.fromiter((f.t for f in chunk), float, len(chunk))
        ordered = bool(np.all(np.diff(times) >= 0)) and (state.t is None
                                                         or times[0] >= state.t)
        result = None
        if ordered:
            from trackfw.fast.path import compiled_frames
            try:
                result = compiled_frames(assemblies, np.asarray(lane), state.tracks, chunk,
                                         state.t)
            except (ValueError, ArithmeticError):
                result = None
        if result is None:
            for frame in chunk:
                one(frame)
        else:
            report_pending()
            k0 = len(out_t)
            output(chunk)
            report(result.reported, result.counts, k0)
            if result.nis.size:
                nc = result.nis_counts
                ks = np.arange(k0, k0 + len(chunk))
                nis_parts.append((np.repeat(ks, nc),
                                  np.repeat([len(f.measures) for f in chunk], nc),
                                  result.nis))
            last = int(result.nis_counts[-1])
            state = TrackerState(tracks=result.tracks, t=chunk[-1].t,
                                 nis=result.nis[result.nis.size - last:])
        if bar is not None:
            bar.update(len(chunk))
        chunk.clear()
        lane.clear()

    for frame in iterator:
        compiled = None
        if batch:
            try:
                compiled = tracker.frame_assembly(frame)
            except Exception:
                flush()   # the update raises it, after the frames before it
                raise
        if compiled is None:
            flush()
            one(frame)
            if bar is not None:
                bar.update(1)
            continue
        g = lanes.setdefault(id(compiled), len(assemblies))
        if g == len(assemblies):
            assemblies.append(compiled)
        chunk.append(frame)
        lane.append(g)
        if len(chunk) == _CHUNK_FRAMES:
            flush()
    flush()
    if bar is not None:
        bar.close()
    output_frames = pd.DataFrame({"output_frame": np.arange(len(out_t)), "t": out_t,
                                  "sensor": out_sensor, "frame": out_frame})
    nis_frame = (np.concatenate([p[0] for p in nis_parts]).astype(np.int64)
                 if nis_parts else np.zeros(0, np.int64))
    nis = pd.DataFrame({   # an update's sensor: its output frame's (taken, as the tracks')
        "output_frame": nis_frame,
        "sensor": _taken(out_sensor, nis_frame) if nis_parts else np.zeros(0, object),
        "nis": np.concatenate([p[2] for p in nis_parts]) if nis_parts else np.zeros(0),
        "dof": (np.concatenate([p[1] for p in nis_parts]).astype(np.int64)
                if nis_parts else np.zeros(0, np.int64))})
    dropped = DroppedFrames(bad, first_bad)
    report_pending()
    if not parts:
        return pd.DataFrame({c: [] for c in TRACK_COLUMNS}), output_frames, nis, dropped
    whole = {key: np.concatenate([part[key] for part in parts]) if len(parts) > 1
             else parts[0][key] for key in parts[0]}
    k_row, x, P = whole["k"], whole["x"], whole["P"]
    t_of = np.asarray(out_t)
    tracks = pd.DataFrame({
        "t": t_of[k_row],
        "sensor": _taken(out_sensor, k_row),
        "frame": np.asarray(out_frame)[k_row],
        "output_frame": k_row,
        "track_id": whole["track_id"],
        "x": x[:, 0], "y": x[:, 1], "vx": x[:, 2], "vy": x[:, 3],
        **{name: P[:, i, j] for name, i, j in COV_COLUMNS},
        "hits": whole["hits"],
        "status": whole["status"],
    })
    for key, column in whole.items():
        if key.startswith("m:"):
            tracks[key[2:]] = column
    return tracks, output_frames, nis, dropped


def _taken(names: list[str], index: NDArray[np.intp]) -> pd.api.extensions.ExtensionArray:
    """``np.asarray(names)[index]`` as the column pandas makes of it, taken from the
    distinct names: pandas converts every string of a column of strings (~10 ms for a
    drive's 40 000 reported rows), a take of its few distinct ones costs ~1 ms."""
    distinct, code = np.unique(np.asarray(names), return_inverse=True)
    return pd.Series(distinct).array.take(code[index])


def _pruned(state: TrackerState) -> TrackerState:
    """``state`` without the tracks that cannot be processed any more: a non-finite state
    or covariance, or a position or velocity beyond the physical limits (a track born
    from an absurd detection makes every later frame fail). Only called after a frame
    failed."""
    tt = state.tracks
    x, P = tt.x, tt.P
    with np.errstate(invalid="ignore", over="ignore"):
        ok = np.isfinite(x).all(axis=1) & np.isfinite(P).all(axis=(1, 2))
        ok &= (np.abs(x[:, :2]) <= MAX_RANGE_M).all(axis=1)
        ok &= (np.abs(x[:, 2:4]) <= MAX_SPEED_MPS).all(axis=1)
        ok &= (np.abs(np.diagonal(P, axis1=1, axis2=2)) <= MAX_VARIANCE).all(axis=1)
    keep = np.asarray(ok, dtype=bool)
    return state if keep.all() else replace(state, tracks=tt.take(keep))


DEFAULT_NOISE_VAR: dict[str, float] = {"x": 0.25, "y": 0.25, "vx": 1.0, "vy": 1.0}
"""Measurement variances (m^2, (m/s)^2: 0.5 m and 1 m/s standard deviations) of a sensor
model that :func:`fit_sensor_models` builds for a Cartesian sensor the tracker has no
model for."""


def _unserved(recording: Recording, name: str, measures: tuple[str, ...],
              why: str) -> ConfigError:
    """The one-line refusal of a sensor no model serves: ``why`` and then the fix, names
    clipped so that the fix stays within the message limit."""
    fix = ("a PolarRadar (as tracker=polar_radar)" if set(measures) <= set(POLAR_COLUMNS)
           else "a LinearSensor with one measurement_noise_var per column")
    return ConfigError(f"recording {clip(recording.name, 20)}: sensor {clip(name, 12)} "
                       f"measures {list(measures)}, {why} {fix}")


def fit_sensor_models(tracker: Tracker, recording: Recording) -> Tracker:
    """The tracker with a sensor model fitting every sensor of the recording.

    For each sensor of ``recording.yaml`` the tracker's model (by name, else by kind) is
    asked for a version handling the sensor's ``measures``
    (:meth:`~trackfw.sensors.SensorModel.adapted_to`; a :class:`~trackfw.sensors.LinearSensor`
    with the four variances of ``x, y, vx, vy`` keeps those of the measured columns, so
    the paper's lidar model serves a position-only lidar). A Cartesian sensor with no
    model gets a ``LinearSensor`` with :data:`DEFAULT_NOISE_VAR` and the process noise of
    the tracker's first model. Each change is logged as a warning. A model with an
    ``error`` that no sensor of the recording uses loses it (its error states would
    never be observed): a recording of one sensor tracks with that sensor's states only.

    Raises
    ------
    ConfigError
        In one line naming the sensor and the fix, when no model can serve it (a polar
        radar and no ``PolarRadar`` model, or a model whose noise does not fit).
    """
    from trackfw.sensors import LinearSensor

    models = dict(tracker.sensors)
    changed = False
    for name, info in recording.sensors.items():
        measures = tuple(info.measures)
        key = name if name in tracker.sensors else info.kind   # the model: by name, else kind
        model = tracker.sensors.get(key)
        if model is None:
            if not set(measures) <= set(DEFAULT_NOISE_VAR):
                raise _unserved(recording, name, measures,
                                f"and tracker.sensors has no model for it; add "
                                f"tracker.sensors.{one_line(name, 12)}:")
            template = next(iter(tracker.sensors.values()))
            models[name] = LinearSensor(
                measurement_noise_var=tuple(DEFAULT_NOISE_VAR[c] for c in measures),
                process_noise_var=template.process_noise_var)
            log.warning("recording %s: no model for sensor '%s' (kind %s); using a "
                        "LinearSensor with measurement variances %s", recording.name, name,
                        info.kind, list(models[name].measurement_noise_var))  # type: ignore[attr-defined]
            changed = True
            continue
        adapted = model.adapted_to(measures)
        if adapted is None:
            raise _unserved(recording, name, measures,
                            f"which tracker.sensors.{one_line(key, 12)} "
                            f"({type(model).__name__}) cannot; give it")
        if adapted is not model:
            log.warning("recording %s: sensor '%s' measures %s; its model is restricted to "
                        "them", recording.name, name, list(measures))
            models[name] = adapted
            changed = True
    used = {name if name in tracker.sensors else info.kind
            for name, info in recording.sensors.items()}
    for key, model in tracker.sensors.items():
        if key not in used and model.error is not None:   # no frame would observe them
            models[key] = model.model_copy(update={"error": None})
            changed = True
    if not changed:
        return tracker
    fields = {k: getattr(tracker, k) for k in type(tracker).model_fields}
    return type(tracker)(**{**fields, "sensors": models})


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
    ``fusion``) with the evaluation target (:func:`trackfw.evaluation.evaluation_target`)
    and its ground truth; ``metrics`` and ``availability`` are the paper's tables;
    ``tracks`` and ``ground_truth`` are long tables with a ``run`` column. ``mot`` holds
    the multi-object metrics of the fusion and of every raw sensor with object ids
    (``source, run, metric, value``; :func:`trackfw.evaluation.mot.mot_metrics`),
    ``gospa`` their per-frame GOSPA, ``consistency`` the NEES and NIS summaries
    (:func:`trackfw.evaluation.consistency.consistency_table`), ``scenes`` the
    :class:`~trackfw.evaluation.mot.MotScene` of every source and run. ``oosm`` holds, per run,
    the frames the sequencer dropped (:func:`trackfw.sequencing.sequence_frames`).
    """

    per_frame: pd.DataFrame
    metrics: pd.DataFrame
    availability: pd.DataFrame
    tracks: pd.DataFrame
    ground_truth: pd.DataFrame
    mot: pd.DataFrame = field(default_factory=pd.DataFrame)
    gospa: pd.DataFrame = field(default_factory=pd.DataFrame)
    consistency: pd.DataFrame = field(default_factory=pd.DataFrame)
    scenes: dict[str, dict[str, MotScene]] = field(default_factory=dict)
    runtime_s: dict[str, float] = field(default_factory=dict)
    frames: dict[str, int] = field(default_factory=dict)
    oosm: dict[str, SequenceCounts] = field(default_factory=dict)
    paths: dict[str, str] = field(default_factory=dict)
    dropped_frames: dict[str, int] = field(default_factory=dict)

    def runtime_table(self, scenario: str) -> pd.DataFrame:
        """``scenario, run, frames, tracking_s, oosm_late, oosm_duplicate, path,
        dropped_frames``: frames tracked, wall-clock time of the tracker alone, frames the
        sequencer dropped, the tracker's path (``compiled``, or ``numpy`` with the reason;
        per sensor when they differ, :meth:`~trackfw.tracker.Tracker.path_for`), and the
        frames the tracker could not process (:func:`run_tracker`)."""
        counts = [self.oosm.get(r, SequenceCounts()) for r in self.runtime_s]
        return pd.DataFrame({"scenario": scenario, "run": list(self.runtime_s),
                             "frames": [self.frames[r] for r in self.runtime_s],
                             "tracking_s": list(self.runtime_s.values()),
                             "oosm_late": [c.late for c in counts],
                             "oosm_duplicate": [c.duplicate for c in counts],
                             "path": [self.paths.get(r, "") for r in self.runtime_s],
                             "dropped_frames": [self.dropped_frames.get(r, 0)
                                                for r in self.runtime_s]})


def track_and_score(tracker: Tracker, recordings: Sequence[Recording], scenario: str,
                    evaluation: EvaluationConfig | None = None,
                    progress: bool = False,
                    sensors: Sequence[str] | None = None,
                    oosm: OosmConfig | None = None,
                    transport: Callable[[list[SensorFrame]], list[SensorFrame]] | None = None,
                    strict: bool = False) -> RunResult:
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

    A recording without detections, one whose ground truth does not overlap its frames
    in time, and frames the tracker dropped are announced as warnings (errors with
    ``strict``): each leaves metrics that are NaN or short, not wrong.
    """
    evaluation = evaluation or EvaluationConfig()
    oosm = oosm or OosmConfig()
    dropped: dict[str, SequenceCounts] = {}
    per_frame, tracks_all, gt_all = [], [], []
    scenes: dict[str, dict[str, MotScene]] = {}
    consistency = []
    runtime: dict[str, float] = {}
    paths: dict[str, str] = {}
    n_frames: dict[str, int] = {}
    bad_frames: dict[str, int] = {}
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
        _announce_empty(rec, strict)
        fitted = fit_sensor_models(tracker, rec)
        if not runtime:     # load (on first use: compile) the compiled cycle untimed
            _announce_compile(fitted, frames)
            t0 = time.perf_counter()
            _run_tracker(fitted, frames[:WARM_FRAMES])
            if time.perf_counter() - t0 > 1.0:
                log.info("compiled cycle loaded in %.1f s (its first use on a machine compiles "
                         "it; numba's cache keeps it), not counted as tracking time",
                         time.perf_counter() - t0)
        t0 = time.perf_counter()
        tracks, out_frames, innovations, bad = _run_tracker(fitted, frames, progress=progress)
        runtime[rec.name] = time.perf_counter() - t0
        bad_frames[rec.name] = bad.count
        if bad.count:
            announce(log, RecordingError(str(rec.path or rec.name), f"the tracker dropped "
                                         f"{bad.count} frame(s) it could not process (first: "
                                         f"{bad.first})"), strict)
        paths[rec.name] = tracker_paths(fitted, frames)
        n_frames[rec.name] = len(frames)
        objects = tracks.rename(columns={"output_frame": "frame_index"})
        target_id = evaluation_target(rec)
        sens = evaluate_sensors(rec, config=evaluation, target_id=target_id)
        fus = evaluate_source(FUSION, out_frames["t"].to_numpy(), objects, rec, evaluation,
                              target_id)
        per_frame += [sens, fus]
        fed = list(sensors) if sensors is not None else list(rec.sensors)
        frame_t = out_frames["t"].to_numpy(dtype=np.float64)
        scenes.setdefault(FUSION, {})[rec.name] = tracks_scene(rec, frame_t, tracks, fed,
                                                               evaluation.mot)
        for name in identified_sensors(rec):
            scenes.setdefault(name, {})[rec.name] = sensor_scene(rec, name, evaluation.mot)
        consistency.append(consistency_table(rec, frame_t, tracks, innovations, fed,
                                             evaluation.mot).assign(run=rec.name))
        tracks.insert(0, "run", rec.name)
        tracks_all.append(tracks)
        gt = ground_truth_table(rec, np.unique(out_frames["t"].to_numpy()), dropna=True)
        gt.insert(0, "run", rec.name)
        gt_all.append(gt)
        log.info("%s: %d frames, %d track rows, %.3f s tracking", rec.name, len(frames),
                 len(tracks), runtime[rec.name])
    pf = pd.concat(per_frame, ignore_index=True)
    pf["scenario"] = scenario
    mot, gospa = _score_objects(scenes, evaluation)
    return RunResult(per_frame=pf, metrics=mse_table(pf), availability=availability_table(pf),
                     tracks=pd.concat(tracks_all, ignore_index=True),
                     ground_truth=pd.concat(gt_all, ignore_index=True),
                     mot=mot.assign(scenario=scenario)[["scenario", *mot.columns]],
                     gospa=gospa.assign(scenario=scenario)[["scenario", *gospa.columns]],
                     consistency=_consistency(consistency, scenario), scenes=scenes,
                     runtime_s=runtime, paths=paths,
                     frames=n_frames, oosm=dropped, dropped_frames=bad_frames)


def _announce_compile(tracker: Tracker, frames: Sequence[SensorFrame]) -> None:
    """Say so before the compiled cycle's first use on a machine compiles it (minutes
    of silence otherwise)."""
    from trackfw.fast import jit

    if not (frames and type(tracker).update is Tracker.update and jit.available()):
        return
    from trackfw.fast.path import frames_driver

    first = tracker.frame_assembly(frames[0])
    if first is None:
        return
    driver = frames_driver([first])     # run_reference_frames: no run_cycle
    reference = driver == "run_reference_frames"
    if not jit.cached(driver):
        log.info("compiling the fast path: its first use on this machine takes %s "
                 "(numba caches it in %s; later runs load it in about a second)",
                 "about a minute" if reference else "a few minutes",
                 os.environ.get("NUMBA_CACHE_DIR") or jit.cache_dir())


def _announce_empty(rec: Recording, strict: bool) -> None:
    """Warn (or with ``strict`` refuse) a recording that can only score NaN."""
    where = str(rec.path or rec.name)
    if len(rec.detections) == 0:
        announce(log, RecordingError(where, "has no detections: every metric of the sensors "
                                            "and of the fusion will be NaN"), strict)
    gt = rec.target_rtk
    if gt is None or not len(gt) or not len(rec.frames):
        return
    t_gt = gt["t"].to_numpy(dtype=np.float64)
    t_fr = rec.frames["t"].to_numpy(dtype=np.float64)
    if t_gt.max() < t_fr.min() or t_gt.min() > t_fr.max():
        announce(log, RecordingError(where, f"the ground truth (target_rtk, t {t_gt.min():.6g} "
                                            f"to {t_gt.max():.6g}) does not overlap the frames "
                                            f"(t {t_fr.min():.6g} to {t_fr.max():.6g}): every "
                                            "metric will be NaN"), strict)


def _score_objects(scenes: dict[str, dict[str, MotScene]], evaluation: EvaluationConfig,
                   ) -> tuple[pd.DataFrame, pd.DataFrame]:
    """``mot_metrics`` of every source (fusion first, then the raw sensors), long tables
    ``source, run, metric, value`` and the per-frame GOSPA ``source, run, t, ...``."""
    tables, frames = [], []
    for source in [FUSION, *(s for s in scenes if s != FUSION)]:
        if source not in scenes:
            continue
        table, gospa = mot_metrics(scenes[source], evaluation.mot)
        tables.append(table.assign(source=source)[["source", "run", "metric", "value"]])
        frames += [_gospa_table(source, run, g) for run, g in gospa.items()]
    return pd.concat(tables, ignore_index=True), pd.concat(frames, ignore_index=True)


def _gospa_table(source: str, run: str, g: GospaFrames) -> pd.DataFrame:
    return pd.DataFrame({"source": source, "run": run, "t": g.t, "gospa": g.distance,
                         "localisation": g.loc, "missed": g.missed, "false": g.false,
                         "n_missed": g.n_missed, "n_false": g.n_false})


def _consistency(parts: list[pd.DataFrame], scenario: str) -> pd.DataFrame:
    table = pd.concat(parts, ignore_index=True)
    return table.assign(scenario=scenario)[["scenario", "run", "source", "quantity", "metric",
                                            "value"]]
