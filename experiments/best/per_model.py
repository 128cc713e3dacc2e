"""The IMM's association on its per-model predictions
(``InteractingMultipleModel.per_model_association``), chosen on seed-1 drives (20 highway
and 20 bend runs: never the seed-0 drives the results report; the first 7 are the
drives of the other studies here, ``simulate`` draws run ``i`` the same whatever the
number of runs).

What was left on the seed-1 bend with tracker=best_errors over 20 runs
(``experiments/best/switches.py --scenario bend --seed 1 --runs 20 --tracker
best_errors``): 10 identity switches, 8 of them posts and parked cars, 7 of those back in
view after 1-16 s unseen. In bend-02 a post 150 m ahead took one lidar hit with a held
velocity; its IMM went 59 % coordinated turn, and while the post was unseen for 9.6 s the
mixture coasted 10+ m away from it while the stationary model's prediction stayed within
about a metre. The gate (capped at 9.34 m) saw only the mixture, so the post's return
started a new track. With ``per_model_association`` each model's prediction is a
candidate of its own and a pair is admitted when some model's gate admits it (the
textbook union of the mode-matched validation regions). It runs the numpy path (no
compiled kernel yet).

tracker=best_errors is scored with and without it on the seed-1 drives. The pick, stated
before the run: on, when it gives fewer identity switches per minute summed over highway
and bend with HOTA on neither more than 0.005 below off's; else off. Writes
``per_model.csv`` beside this file.

    python experiments/best/per_model.py        # about 30 min on one core
"""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

import pandas as pd

from experiments.best.scoring import score_row

HERE = Path(__file__).resolve().parent
SEED, RUNS = 1, 20
BASES = ("best_errors",)


def score(base: str, on: bool, scenario: str) -> dict[str, Any]:
    """One base with the option on or off on one scenario's seed-1 drives (simulated
    again: seeded)."""
    from trackfw.simulate import load_scenario, simulate

    recs = simulate(load_scenario(scenario, {"repetitions": RUNS}), SEED)
    row = score_row(f"{base}, per-model {'on' if on else 'off'}",
                    [f"++tracker.motion.per_model_association={str(on).lower()}"],
                    scenario, recs, components=True, tracker=base)
    return {"base": base, "per_model": on, **row}


def picks(table: pd.DataFrame) -> pd.DataFrame:
    """Per base, the rule of the module's docstring: one row per base."""
    wide = table.pivot_table(index=["base", "per_model"], columns="scenario",
                             values=["idsw_per_min", "hota"])
    rows = []
    for base, g in wide.groupby(level="base"):
        g = g.droplevel("base")
        off, on = g.loc[False], g.loc[True]
        better = (on["idsw_per_min"].sum() < off["idsw_per_min"].sum()
                  and bool((on["hota"] >= off["hota"] - 0.005).all()))
        rows.append({"base": base, "per_model": bool(better),
                     "idsw_per_min_both_off": off["idsw_per_min"].sum(),
                     "idsw_per_min_both_on": on["idsw_per_min"].sum()})
    return pd.DataFrame(rows)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--bases", nargs="*", default=list(BASES), choices=list(BASES))
    ap.add_argument("--out", default=str(HERE / "per_model.csv"))
    ap.add_argument("--jobs", type=int, default=1, help="processes (default 1)")
    args = ap.parse_args(argv)
    from concurrent.futures import ProcessPoolExecutor

    tasks = [(b, on, s) for b in args.bases for on in (False, True) for s in ("highway", "bend")]
    with ProcessPoolExecutor(max_workers=args.jobs) as pool:
        rows = list(pool.map(score, *zip(*tasks, strict=True)))
    table = pd.DataFrame(rows)
    table.to_csv(args.out, index=False)
    print(picks(table).to_string(index=False))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
