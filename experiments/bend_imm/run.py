"""Does an IMM beat the best single motion model on the bend, and where? (issue 6)

    python experiments/bend_imm/tune.py   # once: the process-noise grids, seed 1 -> tune.csv
    python experiments/bend_imm/run.py    # seed 0 -> RESULTS.md, mse.csv, lag.csv, figure

Every model runs under `tracker=best` (conf/tracker/best.yaml) with only its motion
replaced, each with the process noise that scored best on the seed-1 drives (tune.csv),
on the 7 repetitions of the bend scenario, seed 0. The fused target's per-frame errors
are split by the target's ground-truth over-ground yaw rate into straights and bends,
aligned on every bend's start and end to measure the manoeuvre lag, and joined to the
IMM's mode probabilities.
"""

from __future__ import annotations

import json
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
from scipy.ndimage import uniform_filter1d

HERE = Path(__file__).resolve().parent
REPO = HERE.parents[1]
if str(REPO) not in sys.path:  # run as a script: make `experiments.bend_imm` importable
    sys.path.insert(0, str(REPO))

import trackfw  # noqa: E402
from experiments.bend_imm.models import (  # noqa: E402
    MODELS,
    SCENARIO,
    TUNE_REPS,
    TUNE_SEED,
    best_tracker_config,
    tracker_config,
)
from experiments.provenance import environment  # noqa: E402
from trackfw.evaluation.matching import over_ground_velocity  # noqa: E402
from trackfw.pipeline import track_and_score  # noqa: E402
from trackfw.recording import odometry_at  # noqa: E402
from trackfw.recording.model import Recording  # noqa: E402
from trackfw.simulate import load_scenario, simulate  # noqa: E402

SEED = 0
COMPONENTS = ("x", "y", "vx", "vy")
SINGLE = ("CV", "CA", "CT")
IMMS = ("IMM CV+CA", "IMM CV+CT")
#: A reference, not a contender: CV with the quiet noise of the tuned IMM CV+CT's CV mode
#: (what the IMM switches away from in a bend), to show the lag a CV filter has when it
#: is not given the large noise that tuning on the bend gives it.
QUIET_CV = "CV quiet"
#: A second reference: tracker=best exactly as shipped (its IMM CV+CT with the switching
#: probabilities 0.05 per frame), the IMM that keeps switching.
SHIPPED_IMM = "IMM CV+CT shipped"
REFERENCES = (QUIET_CV, SHIPPED_IMM)
ALL = (*MODELS, *REFERENCES)
FIGURE_MODELS = ("CV", QUIET_CV, "CT", "IMM CV+CT", SHIPPED_IMM)
#: The manoeuvre: |target yaw rate over ground| at or above this (rad/s). The curves of
#: the bend scenario hold 0.2-0.5 rad/s (radius 30-55 m at 40-60 km/h); on the straights
#: the measured rate stays within +-0.01 rad/s.
BEND_YAW_RATE = 0.05
SMOOTH_S = 0.5          # moving average of the yaw rate derived from the RTK heading, s
WINDOW_S = 2.0          # entry / exit windows: the first 2 s after a bend's start / end
ALIGN = (-1.0, 4.0)     # time around a bend's start / end for the aligned curves, s
BIN_S = 0.1
PEAK_SEARCH = (0.0, 3.0)  # where the velocity-error peak after a start / end is sought
PHASES = ("all", "straight", "bend", "entry", "exit")


# -- ground truth of the manoeuvre ---------------------------------------------------------
def target_yaw_rate(rec: Recording) -> tuple[np.ndarray, np.ndarray]:
    """RTK time and the target's over-ground yaw rate (rad/s): the derivative of its
    unwrapped RTK heading, averaged over SMOOTH_S."""
    g = rec.target_rtk
    g = g[g["target_id"] == 0]
    t = g["t"].to_numpy(float)
    h = np.unwrap(g["heading"].to_numpy(float))
    w = np.gradient(h, t)
    n = max(1, int(round(SMOOTH_S / np.median(np.diff(t)))))
    return t, uniform_filter1d(w, n, mode="nearest")


def bend_events(t: np.ndarray, w: np.ndarray) -> tuple[list[tuple[float, float]], np.ndarray]:
    """Bends as (start, end, direction) from the yaw rate: maximal runs with
    |w| >= BEND_YAW_RATE. Returns the list of (start, end) and the direction of each
    (+1 left, -1 right), leaving out runs that touch the drive's ends."""
    on = np.abs(w) >= BEND_YAW_RATE
    edges = np.flatnonzero(np.diff(on.astype(int)))
    starts = [i + 1 for i in edges if not on[i]]
    ends = [i for i in edges if on[i]]
    bends, dirs = [], []
    for s in starts:
        later = [e for e in ends if e >= s]
        if not later:
            continue
        e = later[0]
        bends.append((float(t[s]), float(t[e])))
        dirs.append(float(np.sign(np.mean(w[s:e + 1]))))
    return bends, np.asarray(dirs)


def label_frames(pf: pd.DataFrame, truth: dict[str, dict[str, Any]]) -> pd.DataFrame:
    """Phase of each fused frame (straight / bend, entry / exit windows) and the signed
    turn direction of the bend it is in or has just left."""
    out = []
    for run, part in pf.groupby("run", sort=False):
        tr = truth[str(run)]
        t = part["t"].to_numpy(float)
        w = np.interp(t, tr["t"], tr["w"])
        part = part.copy()
        part["yaw_rate_true"] = w
        part["bend"] = np.abs(w) >= BEND_YAW_RATE
        part["entry"] = False
        part["exit"] = False
        part["turn_dir"] = 0.0
        for (s, e), d in zip(tr["bends"], tr["dirs"], strict=True):
            part.loc[(t >= s) & (t <= e), "turn_dir"] = d
            part.loc[(t >= s) & (t < s + WINDOW_S) & (t <= e), "entry"] = True
            ex = (t > e) & (t < e + WINDOW_S) & ~part["bend"].to_numpy()
            part.loc[ex, "exit"] = True
            part.loc[ex, "turn_dir"] = d
        out.append(part)
    return pd.concat(out)


# -- errors --------------------------------------------------------------------------------
def fused_errors(res: Any, recs: dict[str, Recording]) -> pd.DataFrame:
    """Per fused frame with the target found: errors in the paper's convention, the
    over-ground velocity error and its cross-track part, and the matched track's id and
    mode probabilities."""
    pf = res.per_frame
    pf = pf[(pf["source"] == "fusion") & (pf["target_id"] == 0)].copy()
    pf["output_frame"] = pf.groupby("run").cumcount()
    gt_cols = [f"gt_{c}" for c in COMPONENTS]
    pf = pf[pf["found"] & np.isfinite(pf[gt_cols]).all(axis=1)]
    tracks = res.tracks
    mode_cols = [c for c in tracks.columns if c.startswith("p_mode")]
    pf = pf.merge(tracks[["run", "output_frame", "x", "y", "track_id", *mode_cols]],
                  on=["run", "output_frame", "x", "y"], how="left", validate="one_to_one")
    parts = []
    for run, part in pf.groupby("run", sort=False):
        part = part.copy()
        speed, yaw = odometry_at(recs[str(run)], part["t"].to_numpy(float))
        est = over_ground_velocity(part[list(COMPONENTS)].to_numpy(float), speed, yaw)
        gt = over_ground_velocity(part[gt_cols].to_numpy(float), speed, yaw)
        ev = est - gt
        u = gt / np.linalg.norm(gt, axis=1, keepdims=True)
        n_left = np.stack([-u[:, 1], u[:, 0]], axis=1)
        ep = part[["x", "y"]].to_numpy(float) - part[["gt_x", "gt_y"]].to_numpy(float)
        part["ev_norm"] = np.linalg.norm(ev, axis=1)
        part["ev_cross"] = np.sum(ev * n_left, axis=1)     # + = to the left of the truth
        part["ep_cross"] = np.sum(ep * n_left, axis=1)
        parts.append(part)
    out = pd.concat(parts, ignore_index=True)
    for c in COMPONENTS:
        out[f"se_{c}"] = (out[c] - out[f"gt_{c}"]) ** 2
    return out


def mse_by_phase(e: pd.DataFrame) -> pd.DataFrame:
    rows = []
    masks = {"all": np.ones(len(e), bool), "straight": ~e["bend"].to_numpy(),
             "bend": e["bend"].to_numpy(), "entry": e["entry"].to_numpy(),
             "exit": e["exit"].to_numpy()}
    for phase, m in masks.items():
        for c in COMPONENTS:
            rows.append({"phase": phase, "component": c, "mse": e.loc[m, f"se_{c}"].mean(),
                         "n": int(m.sum())})
    return pd.DataFrame(rows)


def per_run_mse(e: pd.DataFrame) -> pd.DataFrame:
    rows = []
    for run, part in e.groupby("run"):
        for phase in PHASES:
            m = (np.ones(len(part), bool) if phase == "all" else
                 ~part["bend"].to_numpy() if phase == "straight" else
                 part[phase].to_numpy())
            for c in COMPONENTS:
                rows.append({"run": run, "phase": phase, "component": c,
                             "mse": part.loc[m, f"se_{c}"].mean()})
    return pd.DataFrame(rows)


def aligned(e: pd.DataFrame, truth: dict[str, dict[str, Any]], at: str) -> pd.DataFrame:
    """Per-frame rows within ALIGN of every bend's ``at`` (start or end) with ``tau``
    (time since it) and the lag signs: ``v_lag`` / ``p_lag``, the cross-track velocity
    and position errors signed so that + points out of the turn (the side a filter that
    has not yet turned, or has not yet stopped turning the other way, falls to)."""
    parts = []
    for run, part in e.groupby("run", sort=False):
        tr = truth[str(run)]
        t = part["t"].to_numpy(float)
        for k, ((s, en), d) in enumerate(zip(tr["bends"], tr["dirs"], strict=True)):
            t0 = s if at == "start" else en
            m = (t >= t0 + ALIGN[0]) & (t <= t0 + ALIGN[1])
            if not m.any():
                continue
            sel = part.loc[m].copy()
            sel["tau"] = sel["t"] - t0
            sel["event"] = f"{run}/{k}"
            sel["v_lag"] = -d * sel["ev_cross"]
            sel["p_lag"] = -d * sel["ep_cross"]
            sel["abs_yaw_rate"] = np.abs(sel["yaw_rate_true"])
            parts.append(sel)
    return pd.concat(parts, ignore_index=True)


def binned(a: pd.DataFrame, cols: list[str]) -> pd.DataFrame:
    edges = np.arange(ALIGN[0], ALIGN[1] + BIN_S / 2, BIN_S)
    b = pd.cut(a["tau"], edges, labels=(edges[:-1] + BIN_S / 2).round(3), include_lowest=True)
    out = a.groupby(b, observed=False)[cols].mean()
    out.index = out.index.astype(float)
    return out


def lag_summary(a_start: pd.DataFrame, a_end: pd.DataFrame) -> dict[str, float]:
    bs = binned(a_start, ["ev_norm", "v_lag", "p_lag"])
    be = binned(a_end, ["ev_norm", "v_lag", "p_lag"])
    sel_s = bs.loc[(bs.index >= PEAK_SEARCH[0]) & (bs.index <= PEAK_SEARCH[1])]
    sel_e = be.loc[(be.index >= PEAK_SEARCH[0]) & (be.index <= PEAK_SEARCH[1])]
    win_s = a_start[(a_start["tau"] >= 0) & (a_start["tau"] < WINDOW_S)]
    win_e = a_end[(a_end["tau"] >= 0) & (a_end["tau"] < WINDOW_S)]
    before = a_start[a_start["tau"] < 0]
    return {
        "ev_before": before["ev_norm"].mean(),
        "entry_peak": sel_s["ev_norm"].max(), "entry_peak_s": float(sel_s["ev_norm"].idxmax()),
        "entry_ev": win_s["ev_norm"].mean(),
        "entry_v_lag": win_s["v_lag"].mean(), "entry_p_lag": win_s["p_lag"].mean(),
        "exit_peak": sel_e["ev_norm"].max(), "exit_peak_s": float(sel_e["ev_norm"].idxmax()),
        "exit_ev": win_e["ev_norm"].mean(),
        "exit_v_lag": win_e["v_lag"].mean(), "exit_p_lag": win_e["p_lag"].mean(),
    }


# -- output --------------------------------------------------------------------------------

def md_table(df: pd.DataFrame, floatfmt: str = ".3f") -> str:
    cols = list(df.columns)
    lines = ["| " + " | ".join(str(c) for c in cols) + " |",
             "|" + "|".join("---" for _ in cols) + "|"]
    for _, r in df.iterrows():
        cells = [format(v, floatfmt) if isinstance(v, float) else str(v) for v in r]
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines)


def plot(curves: dict[str, tuple[pd.DataFrame, pd.DataFrame]],
         imm_curves: dict[str, tuple[pd.DataFrame, pd.DataFrame]], path: Path) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(3, 2, figsize=(11, 9), sharex=True, sharey="row")
    colors = {"CV": "tab:red", QUIET_CV: "tab:red", "CT": "tab:blue", "IMM CV+CT": "tab:green",
              SHIPPED_IMM: "tab:green"}
    styles = {QUIET_CV: ":", SHIPPED_IMM: ":"}
    labels = {m: f"{m} (reference)" for m in REFERENCES}
    for j, (label, key) in enumerate((("bend start", 0), ("bend end", 1))):
        for model in FIGURE_MODELS:
            b = curves[model][key]
            kw = {"color": colors[model], "ls": styles.get(model, "-"),
                  "label": labels.get(model, model)}
            ax[0, j].plot(b.index, b["ev_norm"], **kw)
            ax[1, j].plot(b.index, b["v_lag"], **kw)
        for model in ("IMM CV+CT", SHIPPED_IMM):
            imm = imm_curves[model][key]
            ax[2, j].plot(imm.index, imm["p_ct"], color=colors[model],
                          ls=styles.get(model, "-"), label=f"{model}: P(CT)")
        tw = ax[2, j].twinx()
        tw.plot(imm.index, imm["abs_yaw_rate"], color="0.4", ls="--",
                label="|target yaw rate| (truth)")
        tw.set_ylim(0, 0.45)
        if j == 1:
            tw.set_ylabel("|yaw rate|, rad/s")
        else:
            tw.set_yticklabels([])
        for i in range(3):
            ax[i, j].axvline(0.0, color="k", lw=0.8)
            ax[i, j].grid(alpha=0.3)
        ax[0, j].set_title(f"aligned on the {label} (t = 0)")
        ax[2, j].set_xlabel(f"time since the {label}, s")
        if j == 0:
            h1, l1 = ax[2, j].get_legend_handles_labels()
            h2, l2 = tw.get_legend_handles_labels()
            ax[2, j].legend(h1 + h2, l1 + l2, loc="lower right", fontsize=8)
    ax[1, 0].axhline(0.0, color="k", lw=0.5)
    ax[1, 1].axhline(0.0, color="k", lw=0.5)
    ax[0, 0].set_ylabel("|over-ground velocity error|, m/s")
    ax[1, 0].set_ylabel("cross-track velocity error,\nm/s (+ = out of the turn)")
    ax[2, 0].set_ylabel("IMM: P(CT)")
    ax[2, 0].set_ylim(0, 1)
    ax[0, 0].legend(fontsize=8)
    fig.suptitle("Bend scenario, seed 0, 7 runs: fused target's velocity error through the "
                 "bends (mean over bends, 0.1 s bins)", fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def chosen_params() -> dict[str, dict[str, float]]:
    path = HERE / "tune.csv"
    if not path.exists():
        raise SystemExit(f"{path} is missing: run python experiments/bend_imm/tune.py first")
    tune = pd.read_csv(path)
    out = {}
    for model in MODELS:
        rows = tune[tune["model"] == model]
        if rows.empty:
            raise SystemExit(f"tune.csv has no row for {model}: re-run tune.py")
        out[model] = json.loads(rows.loc[rows["score"].idxmin(), "params"])
    return out


def main() -> None:
    t_start = time.perf_counter()
    params = chosen_params()
    base = best_tracker_config()
    recs = simulate(load_scenario(SCENARIO), SEED)
    by_name = {r.name: r for r in recs}
    truth = {}
    for r in recs:
        t, w = target_yaw_rate(r)
        bends, dirs = bend_events(t, w)
        truth[r.name] = {"t": t, "w": w, "bends": bends, "dirs": dirs}
    n_bends = sum(len(v["bends"]) for v in truth.values())
    bend_len = [e - s for v in truth.values() for s, e in v["bends"]]
    hold = [float(np.median(np.abs(v["w"][np.abs(v["w"]) >= BEND_YAW_RATE])))
            for v in truth.values()]

    mse, runs, lags, curves, track_counts, seconds = [], [], {}, {}, {}, {}
    raw = None
    imm_curves: dict[str, tuple[pd.DataFrame, pd.DataFrame]] = {}
    imm_probs = {}
    params[QUIET_CV] = {"cv_psd": params["IMM CV+CT"]["cv_psd"]}
    configs = {m: tracker_config(base, m, params[m]) for m in MODELS}
    configs[QUIET_CV] = tracker_config(base, "CV", params[QUIET_CV])
    configs[SHIPPED_IMM] = base
    for model in ALL:
        t0 = time.perf_counter()
        tracker = trackfw.build_tracker(configs[model])
        res = track_and_score(tracker, recs, SCENARIO)
        seconds[model] = time.perf_counter() - t0
        if raw is None:
            raw = res.metrics[res.metrics["source"] != "fusion"]
        e = label_frames(fused_errors(res, by_name), truth)
        track_counts[model] = (int(e.groupby("run")["track_id"].nunique().sum()),
                               int(e["track_id"].isna().sum()))
        m = mse_by_phase(e)
        m.insert(0, "model", model)
        mse.append(m)
        pr = per_run_mse(e)
        pr.insert(0, "model", model)
        runs.append(pr)
        a_s, a_e = aligned(e, truth, "start"), aligned(e, truth, "end")
        lags[model] = lag_summary(a_s, a_e)
        curves[model] = (binned(a_s, ["ev_norm", "v_lag", "p_lag"]),
                         binned(a_e, ["ev_norm", "v_lag", "p_lag"]))
        p_cols = [c for c in e.columns if c.startswith("p_mode1_")]
        if p_cols:
            pc = p_cols[0]
            a_s = a_s.rename(columns={pc: "p_ct"})
            a_e = a_e.rename(columns={pc: "p_ct"})
            imm_curves[model] = (binned(a_s, ["p_ct", "abs_yaw_rate"]),
                                 binned(a_e, ["p_ct", "abs_yaw_rate"]))
            imm_probs[model] = {
                "mode": pc.split("_", 2)[2],
                "before": a_s.loc[a_s["tau"] < 0, "p_ct"].mean(),
                "straight": e.loc[~e["bend"], pc].mean(), "bend": e.loc[e["bend"], pc].mean(),
                "entry": e.loc[e["entry"], pc].mean(), "exit": e.loc[e["exit"], pc].mean(),
                **{f"start_{k}": v for k, v in crossing(imm_curves[model][0], "p_ct").items()},
                **{f"end_{k}": v for k, v in crossing(imm_curves[model][1], "p_ct").items()},
            }
        print(f"{model}: {seconds[model]:.0f} s", flush=True)

    mse_df = pd.concat(mse, ignore_index=True)
    runs_df = pd.concat(runs, ignore_index=True)
    lag_df = pd.DataFrame(lags).T.rename_axis("model").reset_index()
    mse_df.to_csv(HERE / "mse.csv", index=False, float_format="%.5f")
    lag_df.to_csv(HERE / "lag.csv", index=False, float_format="%.4f")
    plot(curves, imm_curves, HERE / "bend_velocity_error.png")
    assert raw is not None
    write_results(params, mse_df, runs_df, lag_df, raw, imm_probs, track_counts, seconds,
                  n_bends, bend_len, hold, time.perf_counter() - t_start)


def crossing(b: pd.DataFrame, col: str) -> dict[str, float]:
    """First bin time at or after 0 where the binned ``col`` is above 0.5 / below 0.5."""
    after = b.loc[b.index >= 0, col]
    up = after[after > 0.5]
    down = after[after < 0.5]
    return {"first_above_half_s": float(up.index[0]) if len(up) else float("nan"),
            "first_below_half_s": float(down.index[0]) if len(down) else float("nan")}


def score_of(mse_df: pd.DataFrame, raw: pd.DataFrame, model: str, phase: str) -> float:
    """Mean over components of the model's MSE / the better raw sensor's (whole drive)."""
    best_raw = raw.groupby("component")["mse"].min()
    m = mse_df[(mse_df["model"] == model) & (mse_df["phase"] == phase)].set_index("component")
    return float(np.mean([m.loc[c, "mse"] / best_raw[c] for c in COMPONENTS]))


PHASE_TEXT = {
    "all": "all found frames",
    "straight": "|yaw rate| < 0.05 rad/s",
    "bend": "|yaw rate| >= 0.05 rad/s",
    "entry": "first 2 s of each bend",
    "exit": "first 2 s after each bend",
}


def write_results(params: dict[str, dict[str, float]], mse_df: pd.DataFrame,
                  runs_df: pd.DataFrame, lag_df: pd.DataFrame, raw: pd.DataFrame,
                  imm_probs: dict[str, dict[str, Any]], track_counts: dict[str, tuple[int, int]],
                  seconds: dict[str, float], n_bends: int, bend_len: list[float],
                  hold: list[float], elapsed_s: float) -> None:
    L: list[str] = []
    L += ["# Motion models on the bend under `tracker=best`: does the IMM beat the best "
          "single model, and where?", "",
          "Written by `experiments/bend_imm/run.py` (this file, `mse.csv`, `lag.csv`, "
          "`bend_velocity_error.png`) from the process noise chosen by "
          "`experiments/bend_imm/tune.py` (`tune.csv`); regenerate with:", "",
          "```bash",
          "python experiments/bend_imm/tune.py   # the grids on seed-1 drives, about 14 min",
          "python experiments/bend_imm/run.py    # seed 0, "
          f"{elapsed_s / 60:.1f} min here",
          "```", "",
          f"{environment()}; run.py {elapsed_s / 60:.1f} min on 2 shared cores.", ""]
    L += ["## Setup", "",
          "- Tracker: `tracker=best` (conf/tracker/best.yaml: M-of-N management with "
          "coasting, gate-first GNN with Mahalanobis cost and 0.99 chi-square gate on the "
          "innovation covariance, exact ego compensation, its sensor noise) with only "
          "`tracker.motion` replaced; built in Python "
          "(`trackfw.build_tracker` on the composed node, `experiments/bend_imm/models.py`).",
          "- Models, each with continuous white-noise process noise: CV (`accel_noise_psd`), "
          "CA (jerk `accel_noise_psd`), CT (`accel_noise_psd`, `turn_rate_noise_psd`), "
          "IMM CV+CA (conf/motion/imm_cv_ca.yaml's transition matrix, priors and "
          "unmodelled variance), IMM CV+CT (conf/tracker/best.yaml's).",
          f"- Fairness: every model, single or IMM, gets its own process noise, the best of "
          f"a small grid on the bend scenario, seed {TUNE_SEED} ({TUNE_REPS} repetitions, "
          "drives not used below) by the score mean over x, y, vx, vy of fused MSE / "
          "better raw sensor's MSE (`tune.py`, `tune.csv`). Chosen:", ""]
    L += [md_table(pd.DataFrame([{"model": m, "process noise (tuned on seed 1)":
                                  ", ".join(f"{k}={v:g}" for k, v in params[m].items())}
                                 for m in (*MODELS, QUIET_CV)]
                                + [{"model": SHIPPED_IMM, "process noise (tuned on seed 1)":
                                    "conf/tracker/best.yaml as shipped: cv_psd=0.5, "
                                    "ct_psd=0.5, ct_turn_psd=0.05, p_leave_cv=0.05, "
                                    "p_leave_m=0.05"}])), "",
          f"`{SHIPPED_IMM}` is a reference: `tracker=best` unchanged. "
          f"`{QUIET_CV}` is a reference, not a contender: CV with the quiet noise of the "
          "tuned IMM CV+CT's CV mode, the filter whose manoeuvre lag an IMM is meant to "
          "remove (tuned on the bend, plain CV takes a large noise instead and pays for it "
          "on the straights). `p_leave_cv`, `p_leave_m`: the IMM's per-frame probability "
          "of leaving the CV mode and the manoeuvre mode (transition matrix "
          "`[[1 - p_leave_cv, p_leave_cv], [p_leave_m, 1 - p_leave_m]]`).", ""]
    L += [f"- Scored on the bend scenario, seed {SEED}, 7 repetitions of 55 s (the drives "
          "of experiments/ablations): the fused target (the paper's nearest-non-static "
          "rule, docs/evaluation.md), MSE of x, y, vx, vy in the paper's convention "
          "(ego frame, `relative_rate` velocity), pooled over the frames of all runs.",
          f"- The manoeuvre is defined from the ground truth: the target's over-ground yaw "
          f"rate, the time derivative of its RTK heading averaged over {SMOOTH_S} s. "
          f"**bend** = |yaw rate| >= {BEND_YAW_RATE} rad/s, **straight** = below. "
          f"The drives have {n_bends} complete bends (each a 12 m curvature ramp, a "
          f"constant-radius arc and a ramp out; duration {min(bend_len):.1f}-"
          f"{max(bend_len):.1f} s, median {np.median(bend_len):.1f} s; median |yaw rate| "
          f"in the bends {min(hold):.2f}-{max(hold):.2f} rad/s per run). **entry** = the "
          f"first {WINDOW_S:g} s of each bend (the turn's start is the first RTK sample "
          f"above the threshold), **exit** = the first {WINDOW_S:g} s after each bend's "
          "end (part of the straights).",
          "- Manoeuvre lag: the over-ground velocity error (estimate and truth converted "
          "with the CAN odometry, `trackfw.evaluation.matching.over_ground_velocity`, so "
          "that the ego's own yaw does not mix the position error into it), aligned on "
          f"every bend's start and end and averaged over bends in {BIN_S:g} s bins: its "
          f"peak within {PEAK_SEARCH[0]:g}-{PEAK_SEARCH[1]:g} s and the delay of that "
          "peak, the mean over the entry / exit window of its magnitude, of its "
          "cross-track part and of the cross-track position error, signed + out of the "
          "turn (where a filter that has not yet turned falls).", ""]

    L += ["## Raw sensors (reference, whole drives)", ""]
    rp = raw.pivot(index="source", columns="component", values="mse")[list(COMPONENTS)]
    L += [md_table(rp.reset_index()), ""]

    L += ["## MSE of the fused target by phase", "",
          "Bold: the lowest of the five contenders in the column (references excluded).",
          ""]
    for phase in PHASES:
        sub = mse_df[mse_df["phase"] == phase]
        piv = sub.pivot(index="model", columns="component", values="mse").loc[
            list(ALL), list(COMPONENTS)]
        n = int(sub["n"].iloc[0])
        rows = []
        for model in ALL:
            r: dict[str, Any] = {"model": model}
            for c in COMPONENTS:
                v = piv.loc[model, c]
                r[c] = f"**{v:.3f}**" if v == piv.loc[list(MODELS), c].min() else f"{v:.3f}"
            r["score"] = f"{score_of(mse_df, raw, model, phase):.3f}"
            rows.append(r)
        L += [f"### {phase} ({PHASE_TEXT[phase]}; {n} fused frames)", "",
              md_table(pd.DataFrame(rows)), ""]
    L += ["`score`: mean over x, y, vx, vy of MSE / the better raw sensor's whole-drive "
          "MSE (the tuning criterion; lower is better).", ""]

    L += ["## Manoeuvre lag (over-ground velocity error aligned on the bends)", ""]
    lag_cols = {"ev_before": "|ev| 1 s before start", "entry_peak": "entry peak |ev|",
                "entry_peak_s": "peak delay, s", "entry_ev": "entry mean |ev|",
                "entry_v_lag": "entry cross-track ev (+out)",
                "entry_p_lag": "entry cross-track ep, m (+out)",
                "exit_peak": "exit peak |ev|", "exit_peak_s": "exit peak delay, s",
                "exit_ev": "exit mean |ev|", "exit_v_lag": "exit cross-track ev (+out)",
                "exit_p_lag": "exit cross-track ep, m (+out)"}
    lt = lag_df.set_index("model").loc[list(ALL), list(lag_cols)].rename(
        columns=lag_cols)
    L += [md_table(lt.reset_index(), ".3f"), "",
          "Velocities in m/s. `peak delay`: time from the bend's start (end) to the bin "
          "where the mean |ev| peaks.", ""]
    L += ["![velocity error through the bends](bend_velocity_error.png)", ""]

    L += ["## IMM model probabilities", ""]
    rows = []
    for model, p in imm_probs.items():
        up, down = p["start_first_above_half_s"], p["end_first_below_half_s"]
        rows.append({"IMM": model, "mode": f"P({p['mode']})", "straight": p["straight"],
                     "1 s before start": p["before"],
                     "bend": p["bend"], "entry": p["entry"], "exit": p["exit"],
                     "> 0.5 after start, s": "above before" if p["before"] > 0.5 else
                     ("never" if np.isnan(up) else f"{up:.2f}"),
                     "< 0.5 after end, s": "never" if np.isnan(down) else f"{down:.2f}"})
    L += [md_table(pd.DataFrame(rows)), "",
          "Mean probability of the manoeuvring mode of the track matched to the target; "
          "the last two columns: first 0.1 s bin after the bend's start (end) where the "
          "mean over bends crosses 0.5.", ""]

    L += ["## Track continuity", ""]
    L += [md_table(pd.DataFrame([{"model": m, "distinct tracks matched as the target "
                                  "(all runs)": track_counts[m][0],
                                  "tracking s (all runs)": f"{seconds[m]:.0f}"}
                                 for m in ALL])), ""]

    # -- the answer, computed -------------------------------------------------------------
    whole = {m: score_of(mse_df, raw, m, "all") for m in MODELS}
    best_single = min(SINGLE, key=lambda m: whole[m])
    n_runs = runs_df["run"].nunique()
    L += ["## Answer (computed by run.py from the tables above)", "",
          f"Best single model on the whole drives by the score: **{best_single}** "
          f"({whole[best_single]:.3f}; " + ", ".join(f"{m} {whole[m]:.3f}" for m in SINGLE)
          + "); " + ", ".join(f"{m} {whole[m]:.3f}" for m in IMMS)
          + f"; the reference {SHIPPED_IMM} {score_of(mse_df, raw, SHIPPED_IMM, 'all'):.3f}.",
          ""]
    for imm in (*IMMS, SHIPPED_IMM):
        sub = mse_df.set_index(["model", "phase", "component"])["mse"]
        pr = runs_df.set_index(["model", "phase", "run", "component"])["mse"]
        run_ids = sorted(runs_df["run"].unique())
        rows, better, worse = [], [], []
        for phase in PHASES:
            r: dict[str, Any] = {"phase": phase}
            for c in COMPONENTS:
                v_imm, v_ref = sub[(imm, phase, c)], sub[(best_single, phase, c)]
                wins = sum(bool(pr[(imm, phase, run, c)] < pr[(best_single, phase, run, c)])
                           for run in run_ids)
                d = 100 * (v_imm / v_ref - 1)
                low = min(SINGLE, key=lambda m, c=c, ph=phase: sub[(m, ph, c)])
                r[c] = (f"{v_imm:.3f} vs {v_ref:.3f}: {d:+.0f} % ({wins}/{n_runs})"
                        + ("" if low == best_single else f"; {low} {sub[(low, phase, c)]:.3f}"))
                if d < 0 and wins >= n_runs - 1:
                    better.append(f"{phase} {c} ({d:+.1f} %, {wins}/{n_runs} runs)")
                elif d > 0 and wins <= 1:
                    worse.append(f"{phase} {c} ({d:+.1f} %, lower in {wins}/{n_runs} runs)")
            rows.append(r)
        L += [f"### {imm} against {best_single}", "",
              md_table(pd.DataFrame(rows)), "",
              f"Lower than {best_single}, pooled and in at least {n_runs - 1} of the "
              f"{n_runs} runs: {', '.join(better) if better else 'nowhere'}. Higher, pooled "
              f"and in at least {n_runs - 1} of the {n_runs} runs: "
              f"{', '.join(worse) if worse else 'nowhere'}.", ""]
    L += [f"Each cell: the IMM's MSE against {best_single}'s, the relative difference, the "
          f"number of the {n_runs} runs in which the IMM's MSE (that run's frames of that "
          "phase) is the lower; after `;` the lowest single model of that cell when it is "
          f"not {best_single}.", ""]
    L += ["<!-- analysis -->"]
    out = HERE / "RESULTS.md"
    kept = ""
    if out.exists():
        old = out.read_text()
        if "<!-- analysis -->" in old:
            kept = old.split("<!-- analysis -->", 1)[1]
    out.write_text("\n".join(L) + (kept if kept else "\n"))
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
