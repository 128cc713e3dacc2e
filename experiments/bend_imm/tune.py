"""Tune each motion model's process noise under `tracker=best` on seed-1 bend drives (not
the seed-0 drives run.py reports); writes experiments/bend_imm/tune.csv.

    python experiments/bend_imm/tune.py                       # every grid, about 14 min
    python experiments/bend_imm/tune.py --models "IMM CV+CT"  # re-tune some, keep the rest
    python experiments/bend_imm/tune.py --only-missing        # grid points not in tune.csv

Score of a grid point: the mean over x, y, vx, vy of the fused MSE divided by the better
raw sensor's MSE (lower is better), on 3 repetitions of the bend scenario, seed 1.
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

import numpy as np
import pandas as pd

import trackfw
from experiments.bend_imm.models import (
    GRIDS,
    MODELS,
    SCENARIO,
    TUNE_REPS,
    TUNE_SEED,
    best_tracker_config,
    tracker_config,
)
from trackfw.pipeline import track_and_score
from trackfw.simulate import load_scenario, simulate

HERE = Path(__file__).resolve().parent
COMPONENTS = ("x", "y", "vx", "vy")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--models", nargs="+", choices=MODELS, default=list(MODELS),
                    help="models to (re-)tune; the rows of the others are kept from tune.csv")
    ap.add_argument("--only-missing", action="store_true",
                    help="keep the rows of tune.csv that are on the grids, run the others")
    args = ap.parse_args()
    t_start = time.perf_counter()
    base = best_tracker_config()
    recs = simulate(load_scenario(SCENARIO, {"repetitions": TUNE_REPS}), TUNE_SEED)
    out = HERE / "tune.csv"
    rows = []
    done: set[tuple[str, str]] = set()
    if out.exists() and (args.only_missing or set(args.models) != set(MODELS)):
        old = pd.read_csv(out).drop(columns="chosen")
        keep = ~old["model"].isin(args.models).to_numpy()
        if args.only_missing:
            on_grid = {(m, json.dumps(p, sort_keys=True)) for m in MODELS for p in GRIDS[m]}
            keep |= np.array([(m, p) in on_grid for m, p in zip(old["model"], old["params"],
                                                                strict=True)], dtype=bool)
        rows = old[keep].to_dict("records")
        done = {(str(r["model"]), str(r["params"])) for r in rows}
    for model in args.models:
        for p in GRIDS[model]:
            if (model, json.dumps(p, sort_keys=True)) in done:
                continue
            t0 = time.perf_counter()
            tracker = trackfw.build_tracker(tracker_config(base, model, p))
            m = track_and_score(tracker, recs, SCENARIO).metrics
            piv = m.pivot(index="source", columns="component", values="mse")
            row: dict[str, object] = {"model": model, "params": json.dumps(p, sort_keys=True)}
            ratios = []
            for c in COMPONENTS:
                best_raw = min(piv.loc[s, c] for s in piv.index if s != "fusion")
                row[c] = round(float(piv.loc["fusion", c]), 5)
                ratios.append(piv.loc["fusion", c] / best_raw)
            row["score"] = round(float(sum(ratios) / len(ratios)), 5)
            row["seconds"] = round(time.perf_counter() - t0, 1)
            rows.append(row)
            print(row, flush=True)
    df = pd.DataFrame(rows)
    df["model"] = pd.Categorical(df["model"], MODELS, ordered=True)
    df = df.sort_values("model", kind="stable")
    df["chosen"] = df.groupby("model", observed=True)["score"].transform("min") == df["score"]
    df.to_csv(out, index=False)
    print(f"wrote {out} in {time.perf_counter() - t_start:.0f} s")


if __name__ == "__main__":
    main()
