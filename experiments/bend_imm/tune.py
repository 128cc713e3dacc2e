"""Tune each motion model's process noise under `tracker=best` on seed-1 bend drives (not
the seed-0 drives run.py reports): one seeded Optuna study per model; writes
experiments/bend_imm/tune.csv (every trial).

    python experiments/bend_imm/tune.py                       # every model, about 15-25 min
    python experiments/bend_imm/tune.py --models "IMM CV+CT"  # re-tune some, keep the rest

Objective of a trial (lower is better): the mean over x, y, vx, vy of the fused MSE
divided by the better raw sensor's MSE, on 3 repetitions of the bend scenario, seed 1.
Search: ``models.SPACES`` (log-uniform ranges), ``models.TRIALS`` trials per model, the
first trial ``models.STARTS`` (the choice of the grid search this replaced); sampler:
Optuna's multivariate TPE, seed 0, the first 4 trials of a study (the start included)
before it models the objective. Deterministic: the same drives, sampler seed and trial
order give the same trials.
"""

from __future__ import annotations

import sys as _sys
from pathlib import Path as _Path

if __package__ in (None, ""):     # run as a file: the repository's experiments package
    _sys.path.insert(0, str(_Path(__file__).resolve().parents[2]))

import argparse
import json
import time
from pathlib import Path
from typing import Any

import pandas as pd

import trackfw
from experiments.bend_imm.models import (
    MODELS,
    SCENARIO,
    SPACES,
    STARTS,
    TRIALS,
    TUNE_REPS,
    TUNE_SEED,
    best_tracker_config,
    tracker_config,
)
from experiments.search import seeded_study
from trackfw.pipeline import track_and_score
from trackfw.simulate import load_scenario, simulate

HERE = Path(__file__).resolve().parent
COMPONENTS = ("x", "y", "vx", "vy")
SAMPLER_SEED = 0
STARTUP_TRIALS = 4


def score(base: dict[str, Any], recs: list[Any], model: str, p: dict[str, float]
          ) -> dict[str, object]:
    """One trial: ``model`` with process noise ``p`` under tracker=best on ``recs``; its
    fused MSE per component and the score (mean of fused / better raw sensor)."""
    tracker = trackfw.build_tracker(tracker_config(base, model, p))
    m = track_and_score(tracker, recs, SCENARIO).metrics
    piv = m.pivot(index="source", columns="component", values="mse")
    row: dict[str, object] = {}
    ratios = []
    for c in COMPONENTS:
        best_raw = min(piv.loc[s, c] for s in piv.index if s != "fusion")
        row[c] = round(float(piv.loc["fusion", c]), 5)
        ratios.append(piv.loc["fusion", c] / best_raw)
    row["score"] = round(float(sum(ratios) / len(ratios)), 5)
    return row


def study(base: dict[str, Any], recs: list[Any], model: str) -> list[dict[str, object]]:
    """The Optuna study of ``model``: its trials, in order."""
    st = seeded_study("minimize", SAMPLER_SEED, [STARTS[model]], multivariate=True,
                      startup_trials=STARTUP_TRIALS)
    rows: list[dict[str, object]] = []

    def trial(t: Any) -> float:
        p = {k: t.suggest_float(k, lo, hi, log=True) for k, (lo, hi) in SPACES[model].items()}
        p = {k: float(f"{v:.4g}") for k, v in p.items()}     # the values written and used
        t0 = time.perf_counter()
        row = {"model": model, "trial": t.number, "params": json.dumps(p, sort_keys=True),
               **score(base, recs, model, p), "seconds": round(time.perf_counter() - t0, 1)}
        rows.append(row)
        print(row, flush=True)
        return float(row["score"])    # type: ignore[arg-type]

    st.optimize(trial, n_trials=TRIALS[model])
    return rows


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--models", nargs="+", choices=MODELS, default=list(MODELS),
                    help="models to (re-)tune; the rows of the others are kept from tune.csv")
    args = ap.parse_args()
    t_start = time.perf_counter()
    base = best_tracker_config()
    recs = simulate(load_scenario(SCENARIO, {"repetitions": TUNE_REPS}), TUNE_SEED)
    out = HERE / "tune.csv"
    rows: list[dict[str, object]] = []
    if out.exists() and set(args.models) != set(MODELS):
        old = pd.read_csv(out).drop(columns="chosen")
        rows = old[~old["model"].isin(args.models)].to_dict("records")
    for model in args.models:
        rows += study(base, recs, model)
    df = pd.DataFrame(rows)
    df["model"] = pd.Categorical(df["model"], MODELS, ordered=True)
    df = df.sort_values(["model", "trial"], kind="stable")
    df = df.reset_index(drop=True)
    df["chosen"] = False          # the first trial of a study that reaches its minimum
    df.loc[df.groupby("model", observed=True)["score"].idxmin(), "chosen"] = True
    df.to_csv(out, index=False)
    print(f"wrote {out} in {time.perf_counter() - t_start:.0f} s")


if __name__ == "__main__":
    main()
