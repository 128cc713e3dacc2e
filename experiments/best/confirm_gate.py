"""The confirmation gate (``MOfNManagement.confirm_gate``), chosen on seed-1 drives (20
highway and 20 bend runs: never the seed-0 drives the results report).

What was left on the seed-1 bend with tracker=best_errors and the roadside
re-identification (``experiments/best/switches.py --scenario bend --seed 1 --runs 20
--tracker best_errors``): 9 identity switches, most of them posts and parked cars whose
old track was still kept. Traced (bend-16, tracks 158 and 165): a second track is born at
a stray radar detection ~19 m from the post, outside the birth gate; the post's next
detections update it (its covariance is wide: the Mahalanobis cost is small), it
converges to within 2-4 m of the post's track and is confirmed while that track is still
hit; the two are then hit in turn and the match moves from one to the other. With
``confirm_gate`` a tentative track that reaches ``confirm_hits`` inside the birth gate
(the same 2-dof position gate and cap) of a kept confirmed or coasting track is deleted
instead of confirmed: it was never output, so deleting it costs no identity. (Deleting
the younger of two kept slow confirmed tracks within 2 or 3 m instead, a scratch
prototype of session 16, gave 9 -> 11 switches: when the younger one is the one matched,
deleting it moves the match back.)

Each base (tracker=best, tracker=best_errors) is scored without and with it on the
seed-1 drives. The pick, per base, stated before the run: on, when it gives fewer
identity switches per minute summed over highway and bend than off with HOTA on neither
scenario more than 0.005 below (``scoring.fewer_switches``); else off. Writes
``confirm_gate.csv`` beside this file.

    python experiments/best/confirm_gate.py --jobs 2     # about 10 min on two cores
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
VALUES = ("off", "on")
BASES = ("best", "best_errors")


def score(base: str, value: str, scenario: str) -> dict[str, Any]:
    """One base with the gate off or on on one scenario's seed-1 drives (simulated again:
    seeded)."""
    from trackfw.simulate import load_scenario, simulate

    recs = simulate(load_scenario(scenario, {"repetitions": RUNS}), SEED)
    overrides = [*as_of("confirm_gate", base),
                 f"++tracker.manager.confirm_gate={'true' if value == 'on' else 'false'}"]
    row = score_row(f"{base}, confirm gate {value}", overrides, scenario, recs,
                    components=True, tracker=base)
    return {"base": base, "confirm_gate": value, **row}


def picks(table: pd.DataFrame) -> pd.DataFrame:
    """Per base, the rule of the module's docstring: one row per base."""
    rows = []
    for base, g in identity_by_knob(table, "confirm_gate").groupby(level="base"):
        g = g.droplevel("base")
        on = "on" in g.index and fewer_switches(g.loc["on"], g.loc["off"])
        rows.append({"base": base, "confirm_gate": "on" if on else "off",
                     **{f"idsw_per_min_both_{v}": g.loc[v]["idsw_per_min"].sum()
                        for v in VALUES if v in g.index},
                     **{f"hota_{s}_{v}": g.loc[v]["hota"][s]
                        for v in VALUES if v in g.index for s in ("highway", "bend")}})
    return pd.DataFrame(rows)


def main(argv: list[str] | None = None) -> int:
    ap = study_parser(__doc__, BASES, str(HERE / "confirm_gate.csv"))
    args = ap.parse_args(argv)
    return run_study(score, args.bases, VALUES, args.jobs, args.out, picks)


if __name__ == "__main__":
    raise SystemExit(main())
