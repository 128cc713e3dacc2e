"""The Udacity lidar/radar fusion benchmark: trackfw against the published RMSE numbers.

    python experiments/udacity/run.py          # experiments/udacity/RESULTS.md and its tables
    python experiments/udacity/run.py --no-sweep --out /tmp/udacity/RESULTS.md   # fixed setups

The compute step: results.csv (every setup and run), ctrv.csv, sweep.csv (every trial of
the two Optuna studies of the tuning) and sensitivity.csv (each tuned parameter a factor
``SENSITIVITY_STEP`` down and up from the choice) and run.json, beside the RESULTS.md it
then writes through the report step (report.py, from those files alone).

The log (data/udacity/, MIT) is converted with ``trackfw.convert.convert_udacity`` into a
recording in a temporary directory, loaded back with ``load_recording`` and run through
``trackfw.Tracker`` (one target: every pair admitted, a track that is never deleted).
Scores as the Udacity projects compute them (their ``main.cpp``): after each measurement
the estimate is compared with the ground truth of that line, and the RMSE of
``px, py, vx, vy`` is the square root of the mean over all the lines the filter used
(the initialising line included). NIS: ``y^T S^-1 y`` of every update before it is
applied; the band is the one the projects quote, 0.352..7.815 for radar (3 dof) and
0.103..5.991 for lidar (2 dof), i.e. the 5th..95th percentiles (90 % of a consistent
filter's updates fall inside).

Docs: docs/nonlinear.md.
"""

from __future__ import annotations

import sys as _sys
from pathlib import Path as _Path

if __package__ in (None, ""):     # run as a file: the repository's experiments package
    _sys.path.insert(0, str(_Path(__file__).resolve().parents[2]))

import argparse
import itertools
import json
import platform
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Literal

import numpy as np
import pandas as pd
from scipy.stats import chi2

import trackfw
from experiments.udacity import report
from experiments.udacity.ctrv import ctrv_ukf
from trackfw import SensorFrame, Tracker, TrackerState, kalman
from trackfw.association import MahalanobisCost
from trackfw.convert import convert_udacity, read_udacity
from trackfw.gating import EuclideanGate
from trackfw.management import MOfNManagement
from trackfw.motion import ConstantTurn, ConstantVelocity, MotionModel
from trackfw.recording import ground_truth, iter_frames, load_recording
from trackfw.sensors import LinearSensor, PolarRadar

ROOT = Path(__file__).resolve().parents[2]

DATA = ROOT / "data" / "udacity" / "obj_pose-laser-radar-synthetic-input.txt"
HERE = Path(__file__).resolve().parent
COMPONENTS = ("px", "py", "vx", "vy")
#: published RMSE on this log (data/udacity/README.md)
CLASSIC_PUBLISHED = np.array([0.0973, 0.0855, 0.4513, 0.4399])
BEST_PUBLISHED = np.array([0.0657, 0.0804, 0.3038, 0.1698])
LIDAR_R = (0.0225, 0.0225)                  # 0.15 m std in x and y
RADAR_R = (0.09, 0.0009, 0.09)              # 0.3 m, 0.03 rad, 0.3 m/s
NIS_BAND = {"radar": (float(chi2.ppf(0.05, 3)), float(chi2.ppf(0.95, 3))),
            "lidar": (float(chi2.ppf(0.05, 2)), float(chi2.ppf(0.95, 2)))}
Method = Literal["ekf", "ukf"]
TRANSIENT_S = 2.0
MODES = {"fused": ("lidar", "radar"), "lidar only": ("lidar",), "radar only": ("radar",)}


@dataclass(frozen=True)
class Setup:
    """One tracker configuration of the benchmark.

    ``birth_var`` overrides the covariance a new track is born with: for each named state
    component, its variance (and no correlation with the rest). The classic Udacity
    initialisation is ``P0 = diag(1, 1, 1000, 1000)``; trackfw's own (the sensors'
    ``initiate``) gives the lidar's ``R`` to the position. The constant-turn setups need
    no override: their turn rate's prior is ``ConstantTurn.birth_var``.
    """

    name: str
    tracker: Tracker
    birth_var: dict[str, float] = field(default_factory=dict)
    note: str = ""


def single_target_tracker(motion: MotionModel, radar_method: Method, velocity_var: float,
                          lidar_var: Sequence[float] = LIDAR_R,
                          radar_var: Sequence[float] = RADAR_R) -> Tracker:
    """A tracker for the one-target log: every track/detection pair admitted (Euclidean
    gate of 1e9 m, innovation-covariance cost, which needs no positive definite ``Pzz``),
    confirmation at the first hit, never deleted; the filter's measurement noises
    (default: the log's)."""
    return Tracker(
        motion=motion,
        sensors={"lidar": LinearSensor(measurement_noise_var=tuple(lidar_var),
                                       unmeasured_var=velocity_var),
                 "radar": PolarRadar(measurement_noise_var=tuple(radar_var),
                                     method=radar_method, unmeasured_var=velocity_var)},
        cost=MahalanobisCost(covariance="innovation"),
        gate=EuclideanGate(max_distance_m=1e9),
        manager=MOfNManagement(confirm_hits=1, confirm_window=1, max_misses=10 ** 9,
                               max_coast_s=1e9),
    )


CLASSIC_BIRTH = {"x": 1.0, "y": 1.0, "vx": 1000.0, "vy": 1000.0}


def classic_cv(method: Method = "ekf") -> Setup:
    """The classic constant-velocity EKF of the Udacity project: discrete white-noise
    acceleration of variance 9 (m/s^2)^2 per axis (``noise_ax = noise_ay = 9``,
    ``Q = G G^T 9``, ``G = [dt^2/2, dt]``), ``P0 = diag(1, 1, 1000, 1000)``, the state
    initialised from the first measurement (lidar: ``(px, py, 0, 0)``)."""
    cv = ConstantVelocity(process_noise="discrete_white_noise", accel_noise_psd=9.0)
    return Setup(f"CV {method.upper()}, classic", single_target_tracker(cv, method, 1000.0),
                 dict(CLASSIC_BIRTH), f"the Udacity EKF's settings (q = 9 (m/s^2)^2, "
                 f"P0 = diag(1, 1, 1000, 1000)), polar radar by {method.upper()}")


@dataclass(frozen=True)
class CTParams:
    """The tuned parameters of the constant-turn setups.

    The defaults are the second study's choice (``tune``, RESULTS.md), used by ``--no-sweep`` and
    written in ``conf/tracker/udacity.yaml`` (``tests/test_udacity.py`` checks that they
    agree). The measurement noises are standard deviations the filter assumes; the
    log's are 0.15 m (lidar) and 0.3 m, 0.03 rad, 0.3 m/s (radar).
    """

    accel_noise_psd: float = 0.04          # (m/s^2)^2/Hz per axis, continuous
    turn_rate_noise_psd: float = 0.007     # (rad/s^2)^2/Hz, continuous
    velocity_var: float = 15.0             # (m/s)^2 at birth (unmeasured velocity)
    turn_rate_var: float = 0.03            # (rad/s)^2 at birth (ConstantTurn.birth_var)
    lidar_std_m: float = 0.15              # m
    range_std_m: float = 0.5               # m
    azimuth_std_rad: float = 0.021         # rad
    range_rate_std_mps: float = 0.25       # m/s

    def label(self) -> str:
        return ", ".join(f"{SHORT[k]}={v:g}" for k, v in self.__dict__.items())

    @property
    def lidar_var(self) -> tuple[float, float]:
        return (self.lidar_std_m ** 2, self.lidar_std_m ** 2)

    @property
    def radar_var(self) -> tuple[float, float, float]:
        return (self.range_std_m ** 2, self.azimuth_std_rad ** 2, self.range_rate_std_mps ** 2)


SHORT = {"accel_noise_psd": "q_a", "turn_rate_noise_psd": "q_w", "velocity_var": "P0_v",
         "turn_rate_var": "P0_w", "lidar_std_m": "sd_lidar", "range_std_m": "sd_r",
         "azimuth_std_rad": "sd_az", "range_rate_std_mps": "sd_rr"}
#: the log's measurement noise (data/udacity/README.md), as CTParams fields
LOG_NOISE = {"lidar_std_m": 0.15, "range_std_m": 0.3, "azimuth_std_rad": 0.03,
             "range_rate_std_mps": 0.3}
PROCESS = ("accel_noise_psd", "turn_rate_noise_psd", "velocity_var", "turn_rate_var")
MEASUREMENT = tuple(LOG_NOISE)
#: the range each parameter is searched in, log-uniform (every value is a PSD, a variance or
#: a standard deviation, a scale whose factor matters, not its difference); each covers the
#: values the hand-written lattice search offered before this study (commit 459bf85)
SPACE: dict[str, tuple[float, float]] = {
    "accel_noise_psd": (0.01, 1.0),
    "turn_rate_noise_psd": (0.002, 0.1),
    "velocity_var": (5.0, 1000.0),
    "turn_rate_var": (0.001, 1.0),
    "lidar_std_m": (0.1, 0.25),
    "range_std_m": (0.2, 0.75),
    "azimuth_std_rad": (0.012, 0.04),
    "range_rate_std_mps": (0.2, 0.5),
}
#: the Optuna studies: stage name, the parameters it searches (the rest as given), trials
STAGES: tuple[tuple[str, tuple[str, ...], int], ...] = (
    ("process noise", PROCESS, 200),
    ("all eight", PROCESS + MEASUREMENT, 800),
)
SAMPLER_SEED = 0
#: the sampled values are rounded to this many significant digits before a run (a value
#: the configuration files can hold as written; 0.1 % is far below what the RMSE resolves)
DIGITS = 3
#: each stage's first trial: the choices of the lattice search that this study replaced
#: (its process-noise stage, at the log's measurement noise; its final choice), so a study
#: cannot end worse than what was shipped before it
LATTICE_PROCESS = CTParams(accel_noise_psd=0.04, turn_rate_noise_psd=0.02, velocity_var=15.0,
                           turn_rate_var=0.03, **LOG_NOISE)
LATTICE_BEST = CTParams(accel_noise_psd=0.04, turn_rate_noise_psd=0.007, velocity_var=15.0,
                        turn_rate_var=0.03, lidar_std_m=0.15, range_std_m=0.5,
                        azimuth_std_rad=0.021, range_rate_std_mps=0.25)
#: the sensitivity table: each parameter of the choice times 1/STEP and STEP, the others kept
SENSITIVITY_STEP = 1.25
#: the first stage's choice (process noise only, the log's measurement noise), used by
#: --no-sweep
PROCESS_ONLY = CTParams(accel_noise_psd=0.0349, turn_rate_noise_psd=0.0129, velocity_var=27.2,
                        turn_rate_var=0.0372, **LOG_NOISE)


def ct_setup(p: CTParams, method: Method = "ukf", name: str = "") -> Setup:
    """Constant turn, continuous white-noise acceleration and turn-rate noise, the polar
    radar by ``method``; trackfw's initiation, ``turn_rate_var`` for omega
    (``ConstantTurn.birth_var``)."""
    ct = ConstantTurn(process_noise="continuous_white_noise", accel_noise_psd=p.accel_noise_psd,
                      turn_rate_noise_psd=p.turn_rate_noise_psd,
                      birth_var={"omega": p.turn_rate_var})
    return Setup(name or f"CT {method.upper()}, tuned",
                 single_target_tracker(ct, method, p.velocity_var, p.lidar_var, p.radar_var),
                 {}, p.label())


@dataclass
class Score:
    """The outcome of one run: RMSE (4,), NIS per sensor, rows used."""

    rmse: np.ndarray
    nis: dict[str, np.ndarray]
    rows: int
    estimates: np.ndarray
    truth: np.ndarray
    t: np.ndarray

    def rmse_after(self, t0: float) -> np.ndarray:
        """RMSE over the lines at ``t >= t0`` (s): without the initial transient."""
        keep = self.t >= t0
        return np.asarray(np.sqrt(np.mean((self.estimates[keep] - self.truth[keep]) ** 2,
                                          axis=0)))

    def nis_inside(self, sensor: str) -> float:
        v = self.nis.get(sensor, np.zeros(0))
        lo, hi = NIS_BAND[sensor]
        return float(np.mean((v > lo) & (v < hi))) if len(v) else float("nan")


def _with_birth_var(state: TrackerState, names: tuple[str, ...],
                    birth_var: dict[str, float]) -> TrackerState:
    tracks = state.tracks
    P = tracks.P.copy()
    for name, var in birth_var.items():
        i = names.index(name)
        P[:, i, :] = 0.0
        P[:, :, i] = 0.0
        P[:, i, i] = var
    return replace(state, tracks=tracks.with_state(tracks.x, P))


def _predicted_update(tracker: Tracker, state: TrackerState, frame: SensorFrame
                      ) -> tuple[float, np.ndarray, np.ndarray]:
    """NIS of the frame's detection against the one track, and the corrected state that
    the tracker's update should reach (computed from the tracker's public components:
    motion prediction, ego compensation, sensor map, sensor model, gain update)."""
    sensor = tracker.sensor_model(frame.sensor, frame.kind)
    tracks = state.tracks
    assert state.t is not None
    dt = frame.t - state.t
    Q = sensor.process_noise(tracks.n) if tracker.motion.uses_sensor_noise else None
    x, P = tracker.motion.predict(tracks.x, tracks.P, dt, Q)
    x, P = tracker.ego.compensate(x, P, tracker.motion.state_names, frame.speed_mps,
                                  frame.yaw_rate_rps, dt)
    T, c = tracker.sensor_map(frame.speed_mps, frame.yaw_rate_rps)
    Ps = T @ P @ T.T
    pred = sensor.measure(x @ T.T + c, Ps, frame.measures)
    y = kalman.wrap_angles(frame.z - pred.z_pred, pred.angular)
    S = pred.Pzz + pred.R
    nis = float(y[0] @ np.linalg.solve(S[0], y[0]))
    if pred.H is not None:
        H = pred.H @ T
        xu, Pu = kalman.gain_update(x, P, y, pred.Pzz, P @ H.T, pred.R, H)
    else:
        xu, Pu = kalman.gain_update(x, P, y, pred.Pzz, P @ T.T @ np.linalg.solve(Ps, pred.Psz),
                                    pred.R)
    return nis, xu[0], Pu[0]


def track(setup: Setup, frames: Sequence[SensorFrame], truth: np.ndarray) -> Score:
    """Run ``setup`` over ``frames`` (one detection each) and score it against ``truth``
    (len(frames), 4), the ground truth at each frame."""
    tracker = setup.tracker
    names = tracker.motion.state_names
    state = tracker.initial_state()
    estimates = np.zeros((len(frames), 4))
    nis: dict[str, list[float]] = {}
    for k, frame in enumerate(frames):
        expect = None
        if state.tracks.N:
            v, x_exp, P_exp = _predicted_update(tracker, state, frame)
            nis.setdefault(frame.sensor, []).append(v)
            expect = (x_exp, P_exp)
        state = tracker.update(state, frame)
        if state.tracks.N != 1 or state.tracks.track_id[0] != 0:
            raise RuntimeError(f"frame {k}: expected the single track 0, got ids "
                               f"{state.tracks.track_id.tolist()}")
        if k == 0 and setup.birth_var:
            state = _with_birth_var(state, names, setup.birth_var)
        if expect is not None:   # the NIS belongs to the update the tracker made
            np.testing.assert_allclose(state.tracks.x[0], expect[0], rtol=1e-9, atol=1e-9)
            np.testing.assert_allclose(state.tracks.P[0], expect[1], rtol=1e-9, atol=1e-9)
        estimates[k] = tracker.report(state.tracks, frame)[0][0]
    err = estimates - truth
    return Score(rmse=np.sqrt(np.mean(err ** 2, axis=0)),
                 nis={s: np.asarray(v) for s, v in nis.items()}, rows=len(frames),
                 estimates=estimates, truth=truth, t=np.array([f.t for f in frames]))


@dataclass
class Benchmark:
    """The converted log: every frame and the ground truth at each."""

    frames: list[SensorFrame]
    truth: np.ndarray

    @classmethod
    def load(cls, data: Path = DATA) -> Benchmark:
        with tempfile.TemporaryDirectory() as tmp:
            rec = load_recording(convert_udacity(data, Path(tmp) / "udacity"))
        frames = list(iter_frames(rec))
        return cls(frames, ground_truth(rec, np.array([f.t for f in frames])))

    def run(self, setup: Setup, sensors: Sequence[str] = ("lidar", "radar")) -> Score:
        keep = [i for i, f in enumerate(self.frames) if f.sensor in sensors]
        return track(setup, [self.frames[i] for i in keep], self.truth[keep])


def worst_ratio(rmse: np.ndarray) -> float:
    """``max_i rmse_i / published_best_i``: below 1 beats the best published on all four."""
    return float(np.max(rmse / BEST_PUBLISHED))


Evaluations = dict[CTParams, dict[str, float]]


def evaluate(bench: Benchmark, p: CTParams, cache: Evaluations) -> dict[str, float]:
    """The CT UKF of ``p`` on the fused log: RMSE, worst ratio, radar NIS in band (cached)."""
    if p not in cache:
        sc = bench.run(ct_setup(p))
        cache[p] = {**dict(zip(COMPONENTS, sc.rmse, strict=True)),
                    "worst_ratio": worst_ratio(sc.rmse),
                    "radar_nis_in_band": sc.nis_inside("radar")}
    return cache[p]


def _round(v: float) -> float:
    return float(f"{v:.{DIGITS}g}")


def tune(bench: Benchmark, stage: str, names: Sequence[str], fixed: CTParams,
         first: Sequence[CTParams], n_trials: int, cache: Evaluations,
         log: Callable[[str], None] = print) -> tuple[CTParams, pd.DataFrame]:
    """An Optuna study (TPE, seed ``SAMPLER_SEED``) minimising the worst ratio of the CT
    UKF's fused run over the parameters ``names``, each log-uniform in its ``SPACE`` range
    and rounded to ``DIGITS`` significant digits; the other parameters as in ``fixed``.
    ``first`` are enqueued as the first trials. Returns the best setting (the earliest of
    the lowest) and every trial, in order."""
    import optuna

    from experiments.search import seeded_study

    rows: list[dict[str, object]] = []

    def objective(trial: optuna.trial.Trial) -> float:
        p = replace(fixed, **{k: _round(trial.suggest_float(k, *SPACE[k], log=True))
                              for k in names})
        r = evaluate(bench, p, cache)
        rows.append({"stage": stage, "trial": trial.number, **p.__dict__, **r})
        log(f"{stage} {trial.number}: {p.label()}: worst ratio {r['worst_ratio']:.4f}")
        return r["worst_ratio"]

    study = seeded_study("minimize", SAMPLER_SEED, [{k: getattr(p, k) for k in names}
                                                    for p in first])
    study.optimize(objective, n_trials=n_trials)
    d = pd.DataFrame(rows)
    best = d.loc[d["worst_ratio"].idxmin()]
    return replace(fixed, **{k: float(best[k]) for k in names}), d


def sensitivity(bench: Benchmark, best: CTParams, names: Sequence[str],
                cache: Evaluations) -> pd.DataFrame:
    """Each parameter of ``names`` times ``1 / SENSITIVITY_STEP`` and ``SENSITIVITY_STEP``
    (rounded as the study rounds), the others at ``best``: one run each, as a table."""
    rows = []
    for name in names:
        for factor in (1 / SENSITIVITY_STEP, SENSITIVITY_STEP):
            value = _round(getattr(best, name) * factor)
            lo, hi = SPACE[name]
            rows.append({"parameter": name, "factor": factor, "value": value,
                         "in_space": lo <= value <= hi,
                         **evaluate(bench, replace(best, **{name: value}), cache)})
    return pd.DataFrame(rows)


BEST_NAME = "CT UKF, tuned"
PROCESS_NAME = "CT UKF, tuned process noise"
CLI_CONFIG = "udacity"          # conf/tracker/udacity.yaml


def empirical_noise(data: Path = DATA) -> dict[str, float]:
    """Standard deviations of the log's measurements about its ground truth."""
    log = read_udacity(data)
    lid, rad = log[log.sensor == "lidar"], log[log.sensor == "radar"]
    r = np.hypot(rad.x_gt, rad.y_gt)
    az = np.arctan2(rad.y_gt, rad.x_gt)
    rr = (rad.x_gt * rad.vx_gt + rad.y_gt * rad.vy_gt) / r
    return {"lidar_x": float(np.std(lid.x - lid.x_gt)), "lidar_y": float(np.std(lid.y - lid.y_gt)),
            "range": float(np.std(rad["range"] - r)),
            "azimuth": float(np.std((rad.azimuth - az + np.pi) % (2 * np.pi) - np.pi)),
            "range_rate": float(np.std(rad.range_rate - rr))}


def _same(a: object, b: object) -> bool:
    """Two dumped configurations agree (numbers to 1e-12 relative: a variance written in a
    YAML file against the square of a standard deviation)."""
    if isinstance(a, dict) and isinstance(b, dict):
        return a.keys() == b.keys() and all(_same(a[k], b[k]) for k in a)
    if isinstance(a, (list, tuple)) and isinstance(b, (list, tuple)):
        return len(a) == len(b) and all(_same(x, y) for x, y in zip(a, b, strict=True))
    if isinstance(a, float | int) and isinstance(b, float | int) and not isinstance(a, bool):
        return bool(np.isclose(a, b, rtol=1e-12, atol=0))
    return a == b


def _cli(tool: str, *args: str) -> None:
    """Run a trackfw console script (``trackfw-convert``, ``trackfw-run``) in a subprocess
    with this interpreter."""
    code = f"from trackfw.cli.{tool} import main; main()"
    done = subprocess.run([sys.executable, "-c", code, *args], capture_output=True, text=True,
                          timeout=600)
    if done.returncode:
        raise RuntimeError(f"trackfw-{tool} {' '.join(args)} failed: {done.stderr[-2000:]}")


def cli_check(bench: Benchmark, best: Score, best_setup: Setup,
              data: Path = DATA) -> dict[str, object]:
    """The best configuration from the command line: ``trackfw-convert udacity`` and
    ``trackfw-run tracker=udacity``; its tracks against ``best`` (the same setup run
    here): whether the config is the same, its rows, RMSE, this run's on the same lines
    and the largest difference."""
    with tempfile.TemporaryDirectory() as tmp:
        rec, out = Path(tmp) / "udacity", Path(tmp) / "run"
        _cli("convert", "udacity", str(data), str(rec))
        _cli("run", f"data.path={rec}", f"tracker={CLI_CONFIG}", f"hydra.run.dir={out}",
             "figures=false")
        tracks = pd.read_parquet(out / "tracks.parquet")
        import yaml
        composed = yaml.safe_load((out / "config.yaml").read_text())["tracker"]
    same_config = _same(trackfw.build(composed).model_dump(serialize_as_any=True),
                        best_setup.tracker.model_dump(serialize_as_any=True))
    if set(tracks.track_id) != {0}:
        raise RuntimeError(f"trackfw-run wrote tracks {sorted(set(tracks.track_id))}")
    k = tracks["output_frame"].to_numpy()
    est = tracks[["x", "y", "vx", "vy"]].to_numpy()
    diff = float(np.max(np.abs(est - best.estimates[k])))
    rmse = np.sqrt(np.mean((est - bench.truth[k]) ** 2, axis=0))
    here = np.sqrt(np.mean((best.estimates[k] - bench.truth[k]) ** 2, axis=0))
    return {"same_config": bool(same_config), "rows": len(tracks),
            "one_per_line": len(tracks) == len(bench.truth), "rmse": [float(v) for v in rmse],
            "here": [float(v) for v in here], "max_difference": diff}


def _environment() -> str:
    try:
        commit = subprocess.run(["git", "-C", str(ROOT), "rev-parse", "--short", "HEAD"],
                                capture_output=True, text=True, timeout=10).stdout.strip()
        dirty = subprocess.run(["git", "-C", str(ROOT), "status", "--porcelain"],
                               capture_output=True, text=True, timeout=10).stdout.strip()
    except (OSError, subprocess.SubprocessError):
        commit, dirty = "unknown", ""
    import scipy
    local = " + local changes" if dirty else ""
    return (f"trackfw {trackfw.__version__} (commit {commit}{local}), "
            f"Python {platform.python_version()}, numpy {np.__version__}, "
            f"scipy {scipy.__version__}, pandas {pd.__version__}")


def _optuna_version() -> str:
    import optuna
    return str(optuna.__version__)


CTRV_P0 = ((0.0225, 0.0225, 1.0, 1.0, 1.0), (0.0225, 0.0225, 25.0, 10.0, 0.01))
CTRV_NOISE = ((0.5, 0.5), (0.8, 0.6), (1.0, 0.5), (1.5, 0.5))


def ctrv_reference(data: Path = DATA) -> pd.DataFrame:
    """RMSE of the numpy CTRV UKF (experiments/udacity/ctrv.py) on the fused log for a
    few noise settings and two initial covariances."""
    log = read_udacity(data)
    truth = log[["x_gt", "y_gt", "vx_gt", "vy_gt"]].to_numpy()
    rows = []
    for P0, (sa, sy) in itertools.product(CTRV_P0, CTRV_NOISE):
        rmse = np.sqrt(np.mean((ctrv_ukf(log, sa, sy, P0) - truth) ** 2, axis=0))
        rows.append({"P0": "diag(" + ", ".join(f"{v:g}" for v in P0) + ")", "std_a": sa,
                     "std_yawdd": sy, **dict(zip(COMPONENTS, rmse, strict=True)),
                     "worst_ratio": worst_ratio(rmse)})
    return pd.DataFrame(rows)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--data", type=Path, default=DATA, help="the Udacity log")
    ap.add_argument("--out", type=Path, default=HERE / "RESULTS.md")
    ap.add_argument("--no-sweep", action="store_true",
                    help="skip the tuning studies and use their choices "
                         "(PROCESS_ONLY, CTParams())")
    args = ap.parse_args(argv)
    if args.no_sweep and args.out.resolve() == (HERE / "RESULTS.md").resolve():
        ap.error("--no-sweep writes RESULTS.md without the search section; give --out "
                 "PATH (the committed RESULTS.md comes from the full run)")
    t0 = time.perf_counter()
    bench = Benchmark.load(args.data)
    tuning = None
    process_only, best = PROCESS_ONLY, CTParams()
    if not args.no_sweep:
        cache: Evaluations = {}
        say: Callable[[str], None] = lambda m: print(m, file=sys.stderr)  # noqa: E731
        (s1, names1, n1), (s2, names2, n2) = STAGES
        process_only, d1 = tune(bench, s1, names1, LATTICE_PROCESS, [LATTICE_PROCESS], n1,
                                cache, say)
        best, d2 = tune(bench, s2, names2, process_only, [LATTICE_BEST, process_only], n2,
                        cache, say)
        evals = pd.concat([d1, d2], ignore_index=True)
        evals.to_csv(args.out.parent / "sweep.csv", index=False)
        tuning = (evals, sensitivity(bench, best, names2, cache))
    trackfw_init = classic_cv("ekf")
    trackfw_init = Setup("CV EKF, trackfw initiation", trackfw_init.tracker, {},
                         "as CV EKF classic, born with the sensors' initiate: "
                         "P0 = diag(R_lidar, 1000, 1000)")
    ekf = ct_setup(best, "ekf")
    ekf = replace(ekf, note=ekf.note + " (the UKF's tuning)")
    proc = ct_setup(process_only, "ukf", PROCESS_NAME)
    proc = replace(proc, note=proc.note + " (the log's measurement noise)")
    setups = [classic_cv("ekf"), trackfw_init, classic_cv("ukf"), proc, ekf,
              ct_setup(best, "ukf", BEST_NAME)]
    results = []
    for setup in setups:
        scores = {}
        for mode, sensors in MODES.items():
            scores[mode] = bench.run(setup, sensors)
            print(f"{setup.name}, {mode}: {np.round(scores[mode].rmse, 4)}", file=sys.stderr)
        results.append((setup, scores))
    cli = cli_check(bench, results[-1][1]["fused"], setups[-1], args.data)
    ctrv = ctrv_reference(args.data)
    tables = args.out.parent
    rows = []
    for setup, scores in results:
        for mode, sc in scores.items():
            rn = sc.nis.get("radar", np.zeros(0))
            rows.append({"setup": setup.name, "run": mode,
                         **dict(zip(COMPONENTS, sc.rmse, strict=True)),
                         **{f"{c}_after": v for c, v in
                            zip(COMPONENTS, sc.rmse_after(TRANSIENT_S), strict=True)},
                         "worst_ratio": worst_ratio(sc.rmse),
                         "radar_nis_in_band": sc.nis_inside("radar"),
                         "lidar_nis_in_band": sc.nis_inside("lidar"),
                         "radar_nis_mean": float(rn.mean()) if len(rn) else float("nan")})
    pd.DataFrame(rows).to_csv(tables / "results.csv", index=False)
    ctrv.to_csv(tables / "ctrv.csv", index=False)
    if tuning is not None:
        tuning[1].to_csv(tables / "sensitivity.csv", index=False)
    run = {
        "environment": _environment(), "elapsed_s": time.perf_counter() - t0,
        "searched": tuning is not None, "best": best.label(),
        "setups": {st.name: st.note for st in setups},
        "classic_published": CLASSIC_PUBLISHED.tolist(),
        "best_published": BEST_PUBLISHED.tolist(), "best_name": BEST_NAME,
        "process_name": PROCESS_NAME, "cli_config": CLI_CONFIG, "cli": cli,
        "empirical_noise": empirical_noise(args.data), "transient_s": TRANSIENT_S,
        "short": SHORT, "log_noise": LOG_NOISE,
        "search": {"space": {k: list(v) for k, v in SPACE.items()},
                   "stages": [{"stage": st, "parameters": list(names), "trials": n}
                              for st, names, n in STAGES],
                   "sampler": f"optuna {_optuna_version()} TPESampler(seed={SAMPLER_SEED})",
                   "digits": DIGITS, "lattice_process": LATTICE_PROCESS.label(),
                   "lattice_best": LATTICE_BEST.label(),
                   "sensitivity_step": SENSITIVITY_STEP},
    }
    (tables / "run.json").write_text(json.dumps(run, indent=1) + "\n")
    report.main(args.out)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
