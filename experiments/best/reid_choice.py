"""Which lost track the re-identification takes (``MOfNManagement.reidentify_choice``),
chosen on seed-1 drives (7 highway and 7 bend runs: never the seed-0 drives the results
report).

What was left on the seed-1 bend with tracker=best_errors (``experiments/best/switches.py
--scenario bend --seed 1 --runs 7 --tracker best_errors``): two identity switches, both
objects back in view with their old track still kept. One is an oncoming car back 17 m
from its lost track after 5.6 s; at the new track's confirmation that lost track lies well
inside the 4-dof gate (d^2 5.8 against 28.5), but so does a second lost track, a car last
seen 17 s earlier and 300 m away, whose gate the manoeuvre's ``a^2 tau^4 / 4`` has widened
to hold it (d^2 21.0), so the rule "the only one in the gate" re-identifies neither. The
Gaussian likelihood ranks them as they should be: ``d^2 + ln det S`` 24.1 against 56.6.
``reidentify_choice="likeliest"`` takes the lost track of least ``d^2 + ln det S`` in the
gate when the new track is also the likeliest for it (mutually likeliest).

Each base (tracker=best, tracker=best_errors) is scored with each choice on the seed-1
drives. The pick, per base, stated before the run: "likeliest" when it gives fewer
identity switches per minute summed over highway and bend than "unique" with HOTA on
neither scenario more than 0.005 below unique's; else "unique". Writes
``reid_choice.csv`` beside this file.

    python experiments/best/reid_choice.py        # about 20 min on one core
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
SEED, RUNS = 1, 7
CHOICES = ("unique", "likeliest")
BASES = ("best", "best_errors")


def score(base: str, choice: str, scenario: str) -> dict[str, Any]:
    """One base with one choice on one scenario's seed-1 drives (simulated again:
    seeded)."""
    from trackfw.simulate import load_scenario, simulate

    recs = simulate(load_scenario(scenario, {"repetitions": RUNS}), SEED)
    row = score_row(f"{base}, {choice}",
                    [*as_of("reid_choice", base), f"++tracker.manager.reidentify_choice={choice}"],
                    scenario, recs, components=True, tracker=base)
    return {"base": base, "choice": choice, **row}


def picks(table: pd.DataFrame) -> pd.DataFrame:
    """Per base, the rule of the module's docstring: one row per base."""
    rows = []
    for base, g in identity_by_knob(table, "choice").groupby(level="base"):
        g = g.droplevel("base")
        u, lk = g.loc["unique"], g.loc["likeliest"]
        rows.append({"base": base, "choice": "likeliest" if fewer_switches(lk, u) else "unique",
                     "idsw_per_min_both_unique": u["idsw_per_min"].sum(),
                     "idsw_per_min_both_likeliest": lk["idsw_per_min"].sum()})
    return pd.DataFrame(rows)


def main(argv: list[str] | None = None) -> int:
    ap = study_parser(__doc__, BASES, str(HERE / "reid_choice.csv"))
    args = ap.parse_args(argv)
    return run_study(score, args.bases, CHOICES, args.jobs, args.out, picks)


if __name__ == "__main__":
    raise SystemExit(main())
