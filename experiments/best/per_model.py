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
and bend with HOTA on neither more than 0.005 below off's; else off. It was off: more
switches on both scenarios (bend 0.55 -> 2.78 a minute, 1.91 of them re-entries): a
moving car's stationary model, all but impossible (probability ~1e-6) yet kept where the
car was last seen, took what stood there. The second variant, stated before its run with
the same rule, lets only the models of probability 0.1 or more take part
(``per_model_min_probability``); rejected too (bend 1.26 switches a minute, highway 0.82
against 0.71), its in-view switches up too (0.16 -> 0.66 on the bend). The third,
stated before its run with the same rule, keeps the in-view traffic on the mixture: only
lost tracks (last hit 0.89 s ago or more, tracker=best's ``report_coast_s``) associate
per model (``per_model_after_s``); rejected too (bend 0.55 -> 0.71 switches a minute,
highway unchanged at 0.71). Writes ``per_model.csv`` beside this file (a run of some
``--variants`` replaces only their rows).

    python experiments/best/per_model.py        # about 45 min on one core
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
BASES = ("best_errors",)
#: variant -> overrides of the base's tracker
VARIANTS = {
    "off": ["++tracker.motion.per_model_association=false"],
    "on": ["++tracker.motion.per_model_association=true"],
    "on, p >= 0.1": ["++tracker.motion.per_model_association=true",
                     "++tracker.motion.per_model_min_probability=0.1"],
    "on, p >= 0.1, lost": ["++tracker.motion.per_model_association=true",
                           "++tracker.motion.per_model_min_probability=0.1",
                           "++tracker.motion.per_model_after_s=0.89"],
}


def score(base: str, variant: str, scenario: str) -> dict[str, Any]:
    """One base with one variant on one scenario's seed-1 drives (simulated again:
    seeded)."""
    from trackfw.simulate import load_scenario, simulate

    recs = simulate(load_scenario(scenario, {"repetitions": RUNS}), SEED)
    row = score_row(f"{base}, per-model {variant}", [*as_of("per_model", base),
                                                      *VARIANTS[variant]], scenario, recs,
                    components=True, tracker=base)
    return {"base": base, "variant": variant, **row}


def picks(table: pd.DataFrame) -> pd.DataFrame:
    """Per base, the rule of the module's docstring: one row per base."""
    rows = []
    for base, g in identity_by_knob(table, "variant").groupby(level="base"):
        g = g.droplevel("base")
        off = g.loc["off"]
        for variant in (v for v in VARIANTS if v != "off" and v in g.index):
            on = g.loc[variant]
            rows.append({"base": base, "variant": variant, "pick": fewer_switches(on, off),
                         "idsw_per_min_both_off": off["idsw_per_min"].sum(),
                         "idsw_per_min_both": on["idsw_per_min"].sum()})
    return pd.DataFrame(rows)


def main(argv: list[str] | None = None) -> int:
    ap = study_parser(__doc__, BASES, str(HERE / "per_model.csv"))
    ap.add_argument("--variants", nargs="*", default=list(VARIANTS), choices=list(VARIANTS))
    args = ap.parse_args(argv)
    return run_study(score, args.bases, args.variants, args.jobs, args.out, picks,
                     keep_other="variant")   # the rows of the variants not run now


if __name__ == "__main__":
    raise SystemExit(main())
