"""The report step of the bend experiment: mse.csv, runs.csv, lag.csv, raw.csv and
run.json -> RESULTS.md (keeping the analysis after its ``<!-- analysis -->`` marker).

    python experiments/bend_imm/report.py     # or: python -m experiments.bend_imm.report

``run.py`` (the compute step) writes those files and ends by calling this.
"""

from __future__ import annotations

import sys as _sys
from pathlib import Path as _Path

if __package__ in (None, ""):     # run as a file: the repository's experiments package
    _sys.path.insert(0, str(_Path(__file__).resolve().parents[2]))

import json
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from experiments.bend_imm.models import (
    ALL,
    BEND_YAW_RATE,
    BIN_S,
    COMPONENTS,
    IMMS,
    MODELS,
    PEAK_SEARCH,
    PHASES,
    QUIET_CV,
    SEED,
    SHIPPED_IMM,
    SINGLE,
    SMOOTH_S,
    SPACES,
    TRIALS,
    TUNE_REPS,
    TUNE_SEED,
    WINDOW_S,
)
from experiments.tables import require

HERE = Path(__file__).resolve().parent


def md_table(df: pd.DataFrame, floatfmt: str = ".3f") -> str:
    cols = list(df.columns)
    lines = ["| " + " | ".join(str(c) for c in cols) + " |",
             "|" + "|".join("---" for _ in cols) + "|"]
    for _, r in df.iterrows():
        cells = [format(v, floatfmt) if isinstance(v, float) else str(v) for v in r]
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines)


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
                  hold: list[float], elapsed_s: float, environment: str,
                  tune_best: dict[str, float]) -> None:
    L: list[str] = []
    L += ["# Motion models on the bend under `tracker=best`: does the IMM beat the best "
          "single model, and where?", "",
          "Written by `experiments/bend_imm/run.py` (its tables `mse.csv`, `lag.csv`, `runs.csv`, "
          "`raw.csv`, `run.json`, then this file through `report.py`, and "
          "`bend_velocity_error.png`) from the process noise chosen by "
          "`experiments/bend_imm/tune.py` (`tune.csv`); regenerate with:", "",
          "```bash",
          "python experiments/bend_imm/tune.py   # Optuna studies on seed-1 drives, 15-40 min",
          "python experiments/bend_imm/run.py    # seed 0, "
          f"{elapsed_s / 60:.1f} min here",
          "```", "",
          f"{environment}; run.py {elapsed_s / 60:.1f} min on 2 shared cores.", ""]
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
          f"- Fairness: every model, single or IMM, gets its own process noise, the best "
          f"trial of its own Optuna study on the bend scenario, seed {TUNE_SEED} "
          f"({TUNE_REPS} repetitions, drives not used below) by the score mean over x, y, "
          "vx, vy of fused MSE / better raw sensor's MSE (`tune.py`, every trial in "
          "`tune.csv`): multivariate TPE, sampler seed 0, log-uniform ranges, the first "
          "trial the choice of the grid search this replaced. Searched:", "",
          md_table(pd.DataFrame([{"model": m, "parameters and ranges": ", ".join(
              f"{k} {lo:g}-{hi:g}" for k, (lo, hi) in SPACES[m].items()),
              "trials": TRIALS[m], "best score (seed 1)": f"{tune_best[m]:.4f}"}
              for m in MODELS])), "", "Chosen:", ""]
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
    L += ["## Answer (computed by report.py from the tables above)", "",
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


def main(directory: Path = HERE) -> Path:
    """RESULTS.md of ``directory`` from the tables beside it."""
    require(directory, ("tune.csv",), "python experiments/bend_imm/tune.py")
    require(directory, ("run.json", "mse.csv", "runs.csv", "lag.csv", "raw.csv"),
            "python experiments/bend_imm/run.py")
    tune = pd.read_csv(directory / "tune.csv")
    tune_best = {str(m): float(v) for m, v in tune.groupby("model")["score"].min().items()}
    run = json.loads((directory / "run.json").read_text())
    write_results(run["params"], pd.read_csv(directory / "mse.csv"),
                  pd.read_csv(directory / "runs.csv"), pd.read_csv(directory / "lag.csv"),
                  pd.read_csv(directory / "raw.csv"), run["imm_probs"],
                  {k: tuple(v) for k, v in run["track_counts"].items()}, run["seconds"],
                  run["n_bends"], run["bend_len"], run["hold"], run["elapsed_s"],
                  run["environment"], tune_best)
    return directory / "RESULTS.md"


if __name__ == "__main__":
    from experiments.tables import no_arguments
    no_arguments(__doc__)
    main()
