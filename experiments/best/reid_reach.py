"""The re-identification gate's manoeuvre (``MOfNManagement.reidentify_accel_mps2``),
chosen on seed-1 drives (7 highway and 7 bend runs: never the seed-0 drives the results
report).

What was left on the seed-1 bend with tracker=best_reid (today's tracker=best without
this; ``experiments/best/switches.py --scenario bend --seed 1 --runs 7 --tracker best
++tracker.manager.reidentify_accel_mps2=0``): six identity switches, five of
them oncoming cars that left every sensor's coverage for 2-8 s and came back 20-150 m from
their coasting track's prediction. The track coasts straight (in the ground frame) while
the car follows the road's curve, and its covariance, grown by a process noise meant for
frame-to-frame changes, does not hold that. ``reidentify_accel_mps2`` adds to the lost
track's covariance that of an unknown constant acceleration of that standard deviation
per axis over the gap since its last hit (``a^2 tau^4 / 4`` on the positions, ``a^2
tau^2`` on the velocities, ``a^2 tau^3 / 2`` between them): a car that turned has moved
and turned its velocity consistently with such an acceleration, a different car, as a
rule, has not. The gate stays one-to-one (each the other's only candidate), so a wider
one can also lose re-identifications to ambiguity.

Each base configuration (tracker=best_white with re-identification, tracker=best_reid,
tracker=best_errors) is scored with each acceleration on the seed-1 drives. The pick,
per base, stated before the run: the fewest identity switches per minute summed over
highway and bend, ties to the smaller acceleration, among the values whose HOTA on
either scenario is at most 0.005 below the base's own (acceleration 0). Writes
``reid_reach.csv`` beside this file.

    python experiments/best/reid_reach.py        # about 15 min on two cores
"""

from __future__ import annotations

import sys as _sys
from pathlib import Path as _Path

if __package__ in (None, ""):     # run as a file: the repository's experiments package
    _sys.path.insert(0, str(_Path(__file__).resolve().parents[2]))

from pathlib import Path
from typing import Any

import pandas as pd

from experiments.best.scoring import as_of, run_study, score_row, study_parser

HERE = Path(__file__).resolve().parent
SEED, RUNS = 1, 7
ACCELS = (0.0, 0.5, 1.0, 1.5, 2.0, 3.0)
#: base name -> (tracker config, overrides); the names as the study first ran, when
#: tracker=best was today's tracker=best_white and tracker=best_reid today's tracker=best
#: (which ships this study's pick)
BASES = {
    "best + re-id": ("best_white", ["+tracker.manager.reidentify_probability=0.99999"]),
    "best_reid": ("best", []),
    "best_errors": ("best_errors", []),
}


def score(base: str, accel: float, scenario: str) -> dict[str, Any]:
    """One base with one acceleration on one scenario's seed-1 drives (simulated again:
    seeded)."""
    from trackfw.simulate import load_scenario, simulate

    tracker, overrides = BASES[base]
    recs = simulate(load_scenario(scenario, {"repetitions": RUNS}), SEED)
    row = score_row(f"{base}, a {accel:g}",
                    [*as_of("reid_reach", tracker), *overrides,
                     f"++tracker.manager.reidentify_accel_mps2={accel}"],
                    scenario, recs, components=True, tracker=tracker)
    return {"base": base, "accel_mps2": accel, **row}


def picks(table: pd.DataFrame) -> pd.DataFrame:
    """Per base, the rule of the module's docstring: one row per base."""
    wide = table.pivot_table(index=["base", "accel_mps2"], columns="scenario",
                             values=["idsw_per_min", "hota"])
    rows = []
    for base, g in wide.groupby(level="base"):
        g = g.droplevel("base")
        h0 = g.loc[0.0, "hota"]
        ok = g[(g["hota"] >= h0 - 0.005).all(axis=1)]
        total = ok["idsw_per_min"].sum(axis=1)
        best = total[total == total.min()].index.min()
        rows.append({"base": base, "accel_mps2": best, "idsw_per_min_both": total[best],
                     "idsw_per_min_both_at_0": g.loc[0.0, "idsw_per_min"].sum()})
    return pd.DataFrame(rows)


def main(argv: list[str] | None = None) -> int:
    ap = study_parser(__doc__, list(BASES), str(HERE / "reid_reach.csv"), jobs=2)
    ap.add_argument("--accels", nargs="*", type=float, default=list(ACCELS))
    args = ap.parse_args(argv)
    if 0.0 not in args.accels:
        raise SystemExit("--accels must include 0 (each base's own HOTA is the reference)")
    return run_study(score, args.bases, args.accels, args.jobs, args.out, picks)


if __name__ == "__main__":
    raise SystemExit(main())
