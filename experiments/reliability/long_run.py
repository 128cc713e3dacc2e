"""One-hour simulated drive with about 50 objects in view (issue 7, section 2).

    python experiments/reliability/long_run.py       # 44 min on two loaded cores

(29 of them simulating the hour, 8 the consistent tracker's 30-trial search) writes
``long_run.csv`` (one row per minute), ``long_run_consistent.csv`` (the same for the
consistent tracker), ``long_run_trials.csv`` (the consistent tracker's search, one row per
trial), ``long_run.json`` (the summary) and ``long_run.png`` here, then RESULTS.md through
the report step (``report.py``, which reads ``long_run.json`` and the fault suite's
files). Needs Optuna (the ``tune`` extra: ``pip install -e '.[tune]'``) for that search.

The drive is the ``highway`` scenario, seed 0, one repetition of 3600 s, with denser
traffic (:data:`TRAFFIC`: roadside posts every 12 m, 20 cars per minute in the other
lanes of the ego's direction, 30 oncoming per minute, 3 followers), which puts about 54
objects in each lidar frame and 45 in each radar frame. The tracker is the robust
configuration of the fault suite (``management=m_of_n association=gnn_gate_first
gating=chi2_innovation``) with its measurement noise ``N_S`` matched to the simulation:
each sensor's raw MSE on ``x, y, vx, vy`` against the ground truth, measured on a
separate 5-minute calibration drive (seed 1) with the same sensor models.

Measured, frame by frame: the wall-clock time of ``Tracker.update`` (per-frame time),
the resident memory (RSS, every 1000 frames), the number of live tracks, the smallest
and largest eigenvalue of every live track's covariance, and the NEES of the fused
target (the nearest non-static reported track within 4 m of the ground truth, the
evaluation's rule) ``e^T P^-1 e`` with ``e`` the error on ``x, y, vx, vy``
(``relative_rate``) and ``P`` the tracker's reported 4x4 covariance, against
chi-square(4).

The simulator's realistic error models are not white (a lidar reference point that is
biased toward the sensor and wanders over the box with a 1.5 s correlation time, lidar
velocities held between the lidar tracker's updates and jumping at each, radar
reflection glint and slowly drifting velocity errors). A Kalman filter that takes them
as white noise cannot be consistent, whatever its ``N_S``. So a second, 10-minute drive
(same traffic, seed 2) runs with :data:`WHITE`: the same error magnitudes, the biases
set to zero, every correlation time set to 1 ms and the lidar velocity updated at every
frame, i.e. white noise; its NEES shows what the filter itself does, with the paper's
``P_S`` and with ``P_S`` scaled by :data:`Q_SCALE`.

The consistent tracker: on the same realistic calibration drive (seed 1, never the hour),
a seeded Optuna study (TPE sampler, :data:`CONSISTENCY_SEED`, :data:`CONSISTENCY_TRIALS`
trials) searches a scale factor on the matched ``N_S`` and one on ``P_S``, log-uniform over
:data:`CONSISTENCY_SPACE`, for the mean NEES of the fused target nearest to 4 in ratio
(``|ln(mean NEES / 4)|``, minimised); its first trial is :data:`CONSISTENCY_START`, the
point the hand-written grid this search replaced chose, so the search cannot end worse.
The best trial runs the hour in lockstep with the matched tracker. Its NEES against the
hour's frames is the issue's check: at least :data:`IN_BAND_TARGET` of the frames inside
the 95 % band and the mean within :data:`MEAN_TOLERANCE` of 4.
"""

from __future__ import annotations

import sys as _sys
from pathlib import Path as _Path

if __package__ in (None, ""):     # run as a file: the repository's experiments package
    _sys.path.insert(0, str(_Path(__file__).resolve().parents[2]))

import argparse
import gc
import json
import logging
import os
import platform
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from experiments.reliability import report
from experiments.reliability.suite import (
    BAND,
    CALIBRATION_S,
    CONSISTENCY_SEED,
    CONSISTENCY_SPACE,
    CONSISTENCY_START,
    CONSISTENCY_TRIALS,
    Q_SCALE,
    ROBUST,
    TRAFFIC,
)
from trackfw.cli.compose import compose

HERE = Path(__file__).resolve().parent
DURATION_S = 3600.0
WHITE_DURATION_S = 600.0
WINDOW_S = 60.0
RSS_EVERY = 1000
WHITE: dict[str, Any] = {"sensors": {
    "lidar": {"reference_depth_bias": 0.0, "reference_wander_time_s": 0.001,
              "velocity_update_interval_s": 0.04, "latency_jitter_s": 0.0},
    "radar": {"reflection_depth_bias": 0.0, "reflection_wander_time_s": 0.001,
              "velocity_error_time_s": 0.001, "latency_jitter_s": 0.0},
}}

log = logging.getLogger("long_run")


def _merge(a: dict[str, Any], b: dict[str, Any]) -> dict[str, Any]:
    out = dict(a)
    for k, v in b.items():
        out[k] = _merge(out[k], v) if isinstance(v, dict) and isinstance(out.get(k), dict) else v
    return out


def scenario(duration_s: float, white: bool) -> Any:
    from trackfw.simulate import load_scenario

    over = _merge({"repetitions": 1, "duration_s": duration_s}, TRAFFIC)
    return load_scenario("highway", _merge(over, WHITE) if white else over)


def rss_mb() -> float:
    with open(f"/proc/{os.getpid()}/statm") as fh:
        return int(fh.read().split()[1]) * os.sysconf("SC_PAGE_SIZE") / 2**20


def sensor_mse(calibration: Any) -> dict[str, list[float]]:
    """Each raw sensor's MSE on ``x, y, vx, vy`` against the ground truth of the
    calibration drive."""
    from trackfw.evaluation import evaluate_sensors, mse_table

    pf = evaluate_sensors(calibration)
    pf["scenario"] = "calibration"
    mse = mse_table(pf)
    return {str(name): [float(v) for v in g.set_index("component")["mse"][["x", "y", "vx", "vy"]]]
            for name, g in mse.groupby("source")}


def matched_tracker(mse: dict[str, list[float]], q_scale: float = 1.0,
                    r_scale: float = 1.0) -> tuple[Any, dict[str, list[float]]]:
    """The robust tracker with ``N_S`` = ``r_scale`` times each raw sensor's calibration
    MSE (:func:`sensor_mse`) and ``P_S`` times ``q_scale``; and its ``N_S``."""
    from trackfw.builder import build_tracker

    base = build_tracker(compose(ROBUST).tracker)
    sensors, noise = {}, {}
    for name, model in base.sensors.items():
        noise[name] = [r_scale * v for v in mse[name]]
        q = [q_scale * v for v in model.process_noise_var]
        sensors[name] = type(model)(**{**model.model_dump(), "measurement_noise_var": noise[name],
                                       "process_noise_var": q})     # validated, unlike model_copy
    return base.model_copy(update={"sensors": sensors}), noise


def consistent_tracker(calibration: Any, mse: dict[str, list[float]],
                       n_trials: int = CONSISTENCY_TRIALS
                       ) -> tuple[tuple[Any, dict[str, list[float]]], list[dict[str, Any]]]:
    """The robust tracker whose NEES on the realistic calibration drive is nearest to
    consistent: an Optuna study (TPE, seed :data:`CONSISTENCY_SEED`, ``n_trials`` trials,
    the first :data:`CONSISTENCY_START`) over the ``N_S`` scale ``r_scale`` and the ``P_S``
    scale ``q_scale`` of :func:`matched_tracker`, log-uniform in :data:`CONSISTENCY_SPACE`,
    minimising ``|ln(mean NEES / 4)|`` of the fused target on ``calibration``. One trial
    is one pass of :func:`track` over the drive with one tracker (TPE is sequential, and
    tracking a batch of trials in lockstep costs the same CPU time per tracker). Returns
    the best trial's tracker (with its ``N_S``) and one row per trial, the best marked
    ``chosen``."""
    from experiments.search import seeded_study

    study = seeded_study("minimize", CONSISTENCY_SEED, [CONSISTENCY_START])
    rows: list[dict[str, Any]] = []

    def objective(trial: Any) -> float:
        r = trial.suggest_float("r_scale", *CONSISTENCY_SPACE["r_scale"], log=True)
        q = trial.suggest_float("q_scale", *CONSISTENCY_SPACE["q_scale"], log=True)
        t0 = time.perf_counter()
        df = track({"trial": matched_tracker(mse, q_scale=q, r_scale=r)[0]}, calibration)["trial"]
        nees = df["nees"].dropna().to_numpy()
        mean = float(nees.mean()) if nees.size else float("nan")
        value = float(abs(np.log(mean / 4.0))) if nees.size else float("inf")
        rows.append({"trial": trial.number, "r_scale": r, "q_scale": q, "nees_mean": mean,
                     "nees_in_band": float(((nees >= BAND[0]) & (nees <= BAND[1])).mean())
                     if nees.size else float("nan"),
                     "pos_mse": float(np.nanmean(df["sq_pos"])),
                     "vel_mse": float(np.nanmean(df["sq_vel"])),
                     "objective": value, "elapsed_s": time.perf_counter() - t0,
                     "chosen": False})
        log.info("trial %d: r %.3g, q %.3g, NEES mean %.3f, objective %.4f (%.0f s)",
                 trial.number, r, q, rows[-1]["nees_mean"], value, rows[-1]["elapsed_s"])
        return value

    study.optimize(objective, n_trials=n_trials)
    best = rows[study.best_trial.number]
    best["chosen"] = True
    return matched_tracker(mse, q_scale=best["q_scale"], r_scale=best["r_scale"]), rows


def _state_kb(tracks: Any) -> float:
    """The memory the track table holds (``TrackTable.nbytes``), kB."""
    return float(tracks.nbytes) / 1024


def fused_target(tracker: Any, shown: Any, frame: Any, g: Any) -> tuple[Any, Any] | None:
    """The error ``x - g`` (4,) and reported covariance (4, 4) of the fused target: the
    nearest non-static reported track of ``shown`` within 4 m of the ground truth ``g``
    (the evaluation's rule), or None."""
    from trackfw.evaluation import over_ground_velocity

    if shown.N == 0 or not np.isfinite(g).all():
        return None
    x, P = tracker.report(shown, frame)
    v = over_ground_velocity(x, np.full(shown.N, frame.speed_mps),
                             np.full(shown.N, frame.yaw_rate_rps))
    d = np.hypot(x[:, 0] - g[0], x[:, 1] - g[1])
    cand = (np.hypot(v[:, 0], v[:, 1]) >= 1.5) & (d <= 4.0)
    if not cand.any():
        return None
    i = int(np.flatnonzero(cand)[np.argmin(d[cand])])
    return x[i] - g, P[i]


def track(trackers: dict[str, Any], rec: Any) -> dict[str, pd.DataFrame]:
    """Run the trackers in lockstep over the frames (alternating which goes first, so
    that the machine's load weighs on all alike); per tracker, one row per frame of
    everything measured. RSS is the process's (shared)."""
    from trackfw.recording import ground_truth, iter_frames
    from trackfw.tracks import TENTATIVE

    ft = np.sort(rec.frames["t"].to_numpy(dtype=np.float64), kind="stable")
    gt = np.asarray(ground_truth(rec, ft), dtype=np.float64)
    F = ft.size
    names = ("t", "update_us", "cpu_us", "n_tracks", "n_reported", "eig_min", "eig_max", "nees",
             "sq_pos", "sq_vel", "rss_mb", "state_kb")
    labels = list(trackers)
    cols = {lb: {name: np.full(F, np.nan) for name in names} for lb in labels}
    found = {lb: np.zeros(F, dtype=bool) for lb in labels}
    nonfinite = dict.fromkeys(labels, 0)
    states = {lb: tr.initial_state() for lb, tr in trackers.items()}
    gc.collect()
    start = time.perf_counter()
    for k, frame in enumerate(iter_frames(rec)):
        for lb in (labels if k % 2 == 0 else labels[::-1]):
            t0, c0 = time.perf_counter(), time.thread_time()
            states[lb] = trackers[lb].update(states[lb], frame)
            cols[lb]["update_us"][k] = 1e6 * (time.perf_counter() - t0)
            cols[lb]["cpu_us"][k] = 1e6 * (time.thread_time() - c0)
        rss = rss_mb() if k % RSS_EVERY == 0 else np.nan
        if k % 20000 == 0:
            log.info("frame %d/%d, %.0f s of drive, %.0f s elapsed, tracks %s", k, F,
                     frame.t - ft[0], time.perf_counter() - start,
                     {lb: st.tracks.N for lb, st in states.items()})
        for lb in labels:
            c = cols[lb]
            tracks = states[lb].tracks
            c["t"][k], c["n_tracks"][k], c["rss_mb"][k] = frame.t, tracks.N, rss
            if k % RSS_EVERY == 0:
                c["state_kb"][k] = _state_kb(tracks)
            if tracks.N == 0:
                continue
            nonfinite[lb] += int((~np.isfinite(tracks.x)).sum() + (~np.isfinite(tracks.P)).sum())
            eig = np.linalg.eigvalsh(0.5 * (tracks.P + np.swapaxes(tracks.P, 1, 2)))
            c["eig_min"][k], c["eig_max"][k] = eig.min(), eig.max()
            shown = tracks.take(tracks.status != TENTATIVE)
            c["n_reported"][k] = shown.N
            found_k = fused_target(trackers[lb], shown, frame, gt[k])
            if found_k is None:
                continue
            e, Pi = found_k
            c["nees"][k] = float(e @ np.linalg.solve(Pi, e))
            c["sq_pos"][k], c["sq_vel"][k] = e[0] ** 2 + e[1] ** 2, e[2] ** 2 + e[3] ** 2
            found[lb][k] = True
    out = {}
    for lb in labels:
        df = pd.DataFrame(cols[lb])
        df["found"] = found[lb]
        df["has_gt"] = np.isfinite(gt).all(axis=1)
        df.attrs["nonfinite"] = nonfinite[lb]
        out[lb] = df
    return out


def windows(per_frame: pd.DataFrame) -> pd.DataFrame:
    """One row per ``WINDOW_S`` of drive."""
    f = per_frame.copy()
    f["window"] = ((f["t"] - f["t"].min()) // WINDOW_S).astype(int)
    rows = []
    for w, g in f.groupby("window"):
        nees = g["nees"].dropna().to_numpy()
        inside = (nees >= BAND[0]) & (nees <= BAND[1])
        rows.append({
            "t_min": float(w * WINDOW_S / 60.0), "frames": len(g),
            "update_us_mean": g["update_us"].mean(),
            "update_us_p99": g["update_us"].quantile(0.99),
            "update_us_max": g["update_us"].max(),
            "cpu_us_mean": g["cpu_us"].mean(),
            "rss_mb": g["rss_mb"].max(), "state_kb": g["state_kb"].max(),
            "tracks_mean": g["n_tracks"].mean(), "tracks_max": g["n_tracks"].max(),
            "reported_mean": g["n_reported"].mean(), "reported_max": g["n_reported"].max(),
            "eig_min": g["eig_min"].min(), "eig_max": g["eig_max"].max(),
            "availability": g.loc[g["has_gt"], "found"].mean(),
            "nees_n": int(nees.size),
            "nees_mean": float(nees.mean()) if nees.size else np.nan,
            "nees_median": float(np.median(nees)) if nees.size else np.nan,
            "nees_in_band": float(inside.mean()) if nees.size else np.nan,
        })
    return pd.DataFrame(rows)


def summary(per_frame: pd.DataFrame, win: pd.DataFrame, rec: Any, noise: dict[str, Any],
            elapsed_s: float) -> dict[str, Any]:
    nees = per_frame["nees"].dropna().to_numpy()
    d = rec.detections
    per_frame_objects = d[d["truth_id"] >= 0].groupby(["sensor", "frame"])["truth_id"].nunique()
    full = win[win["frames"] >= 0.9 * win["frames"].median()]
    slope = np.polyfit(full["t_min"], full["update_us_mean"], 1)[0] if len(full) > 1 else 0.0
    rss = per_frame["rss_mb"].dropna()
    return {
        "duration_s": float(rec.duration_s), "frames": int(len(per_frame)),
        "detections": int(len(d)),
        "objects_per_frame": {s: float(per_frame_objects[s].mean())
                              for s in per_frame_objects.index.levels[0]},
        "noise": noise, "elapsed_s": elapsed_s,
        "nonfinite": int(per_frame.attrs.get("nonfinite", 0)),
        "update_us_mean": float(per_frame["update_us"].mean()),
        "update_us_p99": float(per_frame["update_us"].quantile(0.99)),
        "update_us_max": float(per_frame["update_us"].max()),
        "update_us_slope_per_min": float(slope),
        "cpu_us_mean": float(per_frame["cpu_us"].mean()),
        "cpu_us_first_window": float(full["cpu_us_mean"].iloc[0]),
        "cpu_us_last_window": float(full["cpu_us_mean"].iloc[-1]),
        "cpu_us_slope_per_min": float(np.polyfit(full["t_min"], full["cpu_us_mean"], 1)[0])
        if len(full) > 1 else 0.0,
        "update_us_first_window": float(full["update_us_mean"].iloc[0]),
        "update_us_last_window": float(full["update_us_mean"].iloc[-1]),
        "rss_first_mb": float(rss.iloc[1] if rss.size > 1 else rss.iloc[0]),
        "rss_last_mb": float(rss.iloc[-1]), "rss_max_mb": float(rss.max()),
        "state_kb_max": float(per_frame["state_kb"].max()),
        "state_kb_last": float(per_frame["state_kb"].dropna().iloc[-1]),
        "tracks_max": int(per_frame["n_tracks"].max()),
        "tracks_mean": float(per_frame["n_tracks"].mean()),
        "reported_max": int(per_frame["n_reported"].max()),
        "eig_min": float(per_frame["eig_min"].min()),
        "eig_max": float(per_frame["eig_max"].max()),
        "availability": float(per_frame.loc[per_frame["has_gt"], "found"].mean()),
        "pos_mse": float(np.nanmean(per_frame["sq_pos"])),
        "vel_mse": float(np.nanmean(per_frame["sq_vel"])),
        "nees_n": int(nees.size), "nees_mean": float(nees.mean()),
        "nees_median": float(np.median(nees)),
        "nees_in_band": float(((nees >= BAND[0]) & (nees <= BAND[1])).mean()),
        "nees_above": float((nees > BAND[1]).mean()),
        "nees_below": float((nees < BAND[0]).mean()),
        "nees_window_mean_range": [float(win["nees_mean"].min()),
                                   float(win["nees_mean"].max())],
        "nees_window_in_band_range": [float(win["nees_in_band"].min()),
                                      float(win["nees_in_band"].max())],
        "windows": win.to_dict(orient="list"),
    }


def figure(data: dict[str, Any], path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    runs = {"m_of_n": pd.DataFrame(data["main"]["windows"])}
    ww = pd.DataFrame(data["white"]["windows"])
    fig, ax = plt.subplots(5, 1, figsize=(9, 12), sharex=True)
    for (label, w), color in zip(runs.items(), ("tab:blue",), strict=True):
        ax[0].plot(w["t_min"], w["update_us_mean"] / 1e3, color=color, label=f"{label}: mean")
        ax[0].plot(w["t_min"], w["update_us_p99"] / 1e3, color=color, ls=":",
                   label=f"{label}: 99th percentile")
        ax[0].plot(w["t_min"], w["cpu_us_mean"] / 1e3, color=color, ls="--",
                   label=f"{label}: CPU time, mean")
        ax[1].plot(w["t_min"], w["state_kb"], color=color, label=f"{label}: track table")
        ax[2].plot(w["t_min"], w["tracks_max"], color=color, label=f"{label}: live, max")
        ax[2].plot(w["t_min"], w["reported_mean"], color=color, ls=":",
                   label=f"{label}: reported, mean")
        ax[3].semilogy(w["t_min"], w["eig_min"], color=color, ls=":",
                       label=f"{label}: smallest")
        ax[3].semilogy(w["t_min"], w["eig_max"], color=color, label=f"{label}: largest")
    ax[0].set_ylabel("Tracker.update, ms")
    ax[0].set_ylim(bottom=0)
    ax[1].plot(w["t_min"], w["rss_mb"] * 1024, color="k", label="process RSS (kB)")
    ax[1].set_ylabel("memory, kB")
    ax[1].set_yscale("log")
    ax[2].set_ylabel("tracks")
    ax[3].set_ylabel("eigenvalues of P\n(all live tracks)")
    for a in ax[:4]:
        a.legend(fontsize=7)
    w = runs["m_of_n"]
    ax[4].plot(w["t_min"], w["nees_mean"], "o-", ms=3, color="tab:red",
               label="realistic errors (hour)")
    ax[4].plot(ww["t_min"], ww["nees_mean"], "s-", ms=3, color="tab:green",
               label="white errors (10 min)")
    if "white_q" in data:
        wq = pd.DataFrame(data["white_q"]["windows"])
        ax[4].plot(wq["t_min"], wq["nees_mean"], "^-", ms=3, color="tab:olive",
                   label=f"white errors, P_S x {Q_SCALE:g}")
    if "consistent" in data:
        wc = pd.DataFrame(data["consistent"]["windows"])
        ax[4].plot(wc["t_min"], wc["nees_mean"], "d-", ms=3, color="tab:purple",
                   label="realistic errors (hour), consistent tracker")
        twin_c = wc
    else:
        twin_c = None
    ax[4].axhline(4.0, color="k", lw=0.8, ls="--", label="E = 4")
    ax[4].set_yscale("log")
    ax[4].set_ylabel("mean NEES per minute")
    twin = ax[4].twinx()
    twin.plot(w["t_min"], w["nees_in_band"], color="tab:red", lw=0.8, ls=":")
    twin.plot(ww["t_min"], ww["nees_in_band"], color="tab:green", lw=0.8, ls=":")
    if twin_c is not None:
        twin.plot(twin_c["t_min"], twin_c["nees_in_band"], color="tab:purple", lw=0.8, ls=":")
    twin.axhline(0.95, color="0.5", lw=0.8, ls=":")
    twin.set_ylim(0, 1)
    twin.set_ylabel("fraction in 95 % band (dotted)")
    ax[4].legend(fontsize=7, loc="upper left")
    ax[4].set_xlabel("drive time, min")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def run_drive(rec: Any, trackers: dict[str, tuple[Any, dict[str, Any]]]
              ) -> dict[str, tuple[dict[str, Any], pd.DataFrame]]:
    """Track ``rec`` with every tracker (label -> (tracker, its N_S)); summaries and
    per-minute tables."""
    start = time.perf_counter()
    per_frame = track({lb: tr for lb, (tr, _) in trackers.items()}, rec)
    elapsed = time.perf_counter() - start
    log.info("tracked %s in %.0f s", list(trackers), elapsed)
    out = {}
    for lb, df in per_frame.items():
        win = windows(df)
        out[lb] = summary(df, win, rec, trackers[lb][1], elapsed), win
    return out


def drive(duration_s: float, white: bool, seed: int) -> Any:
    from trackfw.simulate import simulate

    t = time.perf_counter()
    rec = simulate(scenario(duration_s, white), seed=seed)[0]
    log.info("simulated %.0f s (white=%s) in %.0f s, %d detections", duration_s, white,
             time.perf_counter() - t, len(rec.detections))
    return rec


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--duration-s", type=float, default=DURATION_S)
    parser.add_argument("--white-duration-s", type=float, default=WHITE_DURATION_S)
    parser.add_argument("--out", type=Path, default=HERE)
    parser.add_argument("--no-report", action="store_true",
                        help="do not rewrite RESULTS.md (report.py) at the end")
    args = parser.parse_args(argv)
    logging.basicConfig(level=logging.INFO, format="%(asctime)s %(message)s")
    logging.getLogger("alembic").setLevel(logging.WARNING)     # imported by optuna
    args.out.mkdir(parents=True, exist_ok=True)
    t_start = time.perf_counter()
    white_mse = sensor_mse(drive(CALIBRATION_S, True, 1))
    whites = run_drive(drive(args.white_duration_s, True, 2),
                       {"white": matched_tracker(white_mse),
                        "white_q": matched_tracker(white_mse, q_scale=Q_SCALE)})
    white, white_q = whites["white"][0], whites["white_q"][0]
    calibration = drive(CALIBRATION_S, False, 1)
    mse = sensor_mse(calibration)
    t_search = time.perf_counter()
    consistent, trials = consistent_tracker(calibration, mse)
    search = {"space": CONSISTENCY_SPACE, "start": CONSISTENCY_START,
              "sampler": "TPESampler", "seed": CONSISTENCY_SEED, "n_trials": len(trials),
              "objective": "|ln(mean NEES / 4)|", "calibration_s": CALIBRATION_S,
              "calibration_seed": 1, "elapsed_s": time.perf_counter() - t_search}
    del calibration
    rec = drive(args.duration_s, False, 0)
    hour = run_drive(rec, {"hour": matched_tracker(mse), "consistent": consistent})
    del rec
    main_s, win = hour["hour"]
    cons_s, cons_win = hour["consistent"]
    win.to_csv(args.out / "long_run.csv", index=False, float_format="%.6g")
    cons_win.to_csv(args.out / "long_run_consistent.csv", index=False, float_format="%.6g")
    pd.DataFrame(trials).to_csv(args.out / "long_run_trials.csv", index=False,
                                float_format="%.6g")
    data = {"main": main_s, "consistent": cons_s, "search": search, "trials": trials,
            "white": white, "white_q": white_q,
            "machine": platform.machine(),
            "python": platform.python_version(),
            "elapsed_s": time.perf_counter() - t_start}
    (args.out / "long_run.json").write_text(json.dumps(data, indent=1, default=float))
    figure(data, args.out / "long_run.png")
    if args.out == HERE and not args.no_report:
        report.main(HERE)
    return 0


if __name__ == "__main__":
    sys.exit(main())
