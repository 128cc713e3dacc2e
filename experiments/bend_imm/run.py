"""Does an IMM beat the best single motion model on the bend, and where? (issue 6)

    python experiments/bend_imm/tune.py   # once: the process-noise studies, seed 1 -> tune.csv
    python experiments/bend_imm/run.py    # seed 0 -> RESULTS.md, mse.csv, lag.csv, figure

Every model runs under `tracker=best` (conf/tracker/best.yaml) with only its motion
replaced, each with the process noise that scored best on the seed-1 drives (tune.csv),
on the 7 repetitions of the bend scenario, seed 0. The fused target's per-frame errors
are split by the target's ground-truth over-ground yaw rate into straights and bends,
aligned on every bend's start and end to measure the manoeuvre lag, and joined to the
IMM's mode probabilities.
"""

from __future__ import annotations

import sys as _sys
from pathlib import Path as _Path

if __package__ in (None, ""):     # run as a file: the repository's experiments package
    _sys.path.insert(0, str(_Path(__file__).resolve().parents[2]))

import json
import time
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
from scipy.ndimage import uniform_filter1d

import trackfw
from experiments.bend_imm import report
from experiments.bend_imm.models import (
    ALIGN,
    ALL,
    BEND_YAW_RATE,
    BIN_S,
    COMPONENTS,
    FIGURE_MODELS,
    MODELS,
    PEAK_SEARCH,
    PHASES,
    QUIET_CV,
    REFERENCES,
    SCENARIO,
    SEED,
    SHIPPED_IMM,
    SMOOTH_S,
    WINDOW_S,
    best_tracker_config,
    tracker_config,
)
from experiments.provenance import environment
from trackfw.evaluation.matching import over_ground_velocity
from trackfw.pipeline import track_and_score
from trackfw.recording import odometry_at
from trackfw.recording.model import Recording
from trackfw.simulate import load_scenario, simulate

HERE = Path(__file__).resolve().parent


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
    mse_df.to_csv(HERE / "mse.csv", index=False)
    lag_df.to_csv(HERE / "lag.csv", index=False)
    runs_df.to_csv(HERE / "runs.csv", index=False)
    plot(curves, imm_curves, HERE / "bend_velocity_error.png")
    assert raw is not None
    raw.to_csv(HERE / "raw.csv", index=False)
    run = {"environment": environment(), "elapsed_s": time.perf_counter() - t_start,
           "params": params, "imm_probs": imm_probs, "track_counts": track_counts,
           "seconds": seconds, "n_bends": n_bends, "bend_len": bend_len, "hold": hold}
    (HERE / "run.json").write_text(json.dumps(run, indent=1) + "\n")
    report.main(HERE)


def crossing(b: pd.DataFrame, col: str) -> dict[str, float]:
    """First bin time at or after 0 where the binned ``col`` is above 0.5 / below 0.5."""
    after = b.loc[b.index >= 0, col]
    up = after[after > 0.5]
    down = after[after < 0.5]
    return {"first_above_half_s": float(up.index[0]) if len(up) else float("nan"),
            "first_below_half_s": float(down.index[0]) if len(down) else float("nan")}


if __name__ == "__main__":
    from experiments.tables import no_arguments
    no_arguments(__doc__)
    main()
