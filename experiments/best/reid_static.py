"""Re-identification of lost roadside objects (``MOfNManagement.reidentify_static_max_m``),
chosen on seed-1 drives (20 highway and 20 bend runs: never the seed-0 drives the results
report).

What was left on the seed-1 bend with tracker=best_errors (``experiments/best/switches.py
--scenario bend --seed 1 --runs 20 --tracker best_errors``): 10 identity switches, 7 of
them a static object back in view; of the 6 whose old track was still kept, 3 had that
track in its stationary mode (probability 1.00) only 1.5-2.6 m from the object, and 1 had
the stationary mode 0.96 m from it under a turn-mode mixture 16 m off. The moving
objects' re-identification leaves them out (below ``reidentify_min_speed_mps``). With
``reidentify_static_max_m`` a slow track confirmed in this frame takes the identity of
the nearest slow lost track (the mixture, or one of its IMM models, below the speed)
within that distance, when it is also the nearest such new track for it.

Each base (tracker=best, tracker=best_errors) is scored without it and with 2 and 3 m on
the seed-1 drives. (The study's first run, on the 7 seed-1 runs of the other studies and
with 5 m too, changed nothing for either base at any distance: 1.09 and 0.78 identity
switches a minute, highway and bend summed, its CSV overwritten by this one; those runs
hold one switch on the bend for tracker=best_errors. On the 20 runs
``switches.py`` counts 10 for it, 9 with 3 m: bend-11's post, its stationary model
0.96 m away.) The pick, per base, stated before the run: of the distances that
give fewer identity switches per minute summed over highway and bend than without it
with HOTA on neither scenario more than 0.005 below (``scoring.fewer_switches``), the one
with the fewest (ties: the smaller distance); none such: without it. Writes
``reid_static.csv`` beside this file.

    python experiments/best/reid_static.py --jobs 2     # about 10 min on two cores
"""

from __future__ import annotations

import sys as _sys
from pathlib import Path as _Path

if __package__ in (None, ""):     # run as a file: the repository's experiments package
    _sys.path.insert(0, str(_Path(__file__).resolve().parents[2]))

from pathlib import Path
from typing import Any

import pandas as pd

from experiments.best.scoring import (
    as_of,
    fewer_switches,
    identity_by_knob,
    run_study,
    score_row,
    study_parser,
)

HERE = Path(__file__).resolve().parent
SEED, RUNS = 1, 20
DISTANCES = ("none", "2.0", "3.0")
BASES = ("best", "best_errors")


def score(base: str, distance: str, scenario: str) -> dict[str, Any]:
    """One base with one distance (``"none"``: off) on one scenario's seed-1 drives
    (simulated again: seeded)."""
    from trackfw.simulate import load_scenario, simulate

    recs = simulate(load_scenario(scenario, {"repetitions": RUNS}), SEED)
    overrides = [*as_of("reid_static", base),
                 "++tracker.manager.reidentify_static_max_m="
                 + ("null" if distance == "none" else distance)]
    row = score_row(f"{base}, {distance}", overrides, scenario, recs, components=True,
                    tracker=base)
    return {"base": base, "static_max_m": distance, **row}


def picks(table: pd.DataFrame) -> pd.DataFrame:
    """Per base, the rule of the module's docstring: one row per base."""
    table = table.assign(static_max_m=table["static_max_m"].astype(str))
    rows = []
    for base, g in identity_by_knob(table, "static_max_m").groupby(level="base"):
        g = g.droplevel("base")
        off = g.loc["none"]
        better = [(g.loc[d]["idsw_per_min"].sum(), float(d)) for d in DISTANCES[1:]
                  if d in g.index and fewer_switches(g.loc[d], off)]
        pick = f"{min(better)[1]:.1f}" if better else "none"
        rows.append({"base": base, "static_max_m": pick,
                     **{f"idsw_per_min_both_{d}": g.loc[d]["idsw_per_min"].sum()
                        for d in DISTANCES if d in g.index}})
    return pd.DataFrame(rows)


def main(argv: list[str] | None = None) -> int:
    ap = study_parser(__doc__, BASES, str(HERE / "reid_static.csv"))
    args = ap.parse_args(argv)
    return run_study(score, args.bases, DISTANCES, args.jobs, args.out, picks)


if __name__ == "__main__":
    raise SystemExit(main())
