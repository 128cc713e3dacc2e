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
instead of confirmed, unless both were hit in this frame (two detections in one scan are
two objects; a duplicate and its object's track are hit in turn): it was never output,
so deleting it costs no identity. (Deleting the younger of two kept slow confirmed
tracks within 2 or 3 m instead, a scratch prototype of session 16, gave 9 -> 11
switches: when the younger one is the one matched, deleting it moves the match back.)
``confirm_gate_max_speed_mps`` limits it to tracks slower than that.

How the rule came about (so that the numbers can be weighed). The study's first version
had no exception: off and on, with the rule below, it picked on for both bases (1.20 ->
0.82 switches a minute summed, for each), tracker=best_errors shipped it and seed 0 was
scored with it (bend 7 -> 4 switches, highway 5 -> 2). Tried on a drive of neither set
(tests/test_many_targets.py's dense city street, seed 11, 30 s, one lidar, by
``trackfw-run``), it cost tracker=best_errors MOTA 0.946 -> 0.917 and 6 -> 18 switches a
minute: parked cars 1-2 m apart (the tracker's lidar noise makes its gates metres wide),
the second confirmed a frame after the first, were deleted. Exempting tracks born in the
same frame (the second version, its CSV overwritten) kept 0.936 and 10; with a 3 m/s
speed limit too, 0.945 and 6, and it picked that slow variant on seed 1 (1.20 -> 0.98),
but on seed 2 (``switches.py --seed 2 --runs 7``) it removed none of the unrestricted
version's gain there (bend 12 switches, as off, against 7): those duplicates were born in
the same frame as their object's track. Exempting tracks hit in the same frame instead
(this version): the city drive as without the gate (0.946, 6), seed 2's bend 7 and
highway 3 (numpy path, scratch runs). Seed 2 has therefore been looked at for this rule;
seed 3 is the one neither tuned, designed nor scored on.

Each base (tracker=best, tracker=best_errors) is scored without it, with it, and with it
for slow tracks only (3 m/s, M-of-N's re-identification floor) on the seed-1 drives. The
pick, per base, stated before the run: of "on" and "on, slow", those that give fewer
identity switches per minute summed over highway and bend than off with HOTA on neither
scenario more than 0.005 below (``scoring.fewer_switches``), the one with the fewest
(ties: "on, slow", the narrower); none such: off. Writes ``confirm_gate.csv`` beside
this file.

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
VALUES = ("off", "on", "on, slow")
#: variant -> overrides of the base's tracker
VARIANTS = {
    "off": ["++tracker.manager.confirm_gate=false",
            "++tracker.manager.confirm_gate_max_speed_mps=null"],
    "on": ["++tracker.manager.confirm_gate=true",
           "++tracker.manager.confirm_gate_max_speed_mps=null"],
    "on, slow": ["++tracker.manager.confirm_gate=true",
                 "++tracker.manager.confirm_gate_max_speed_mps=3.0"],
}
BASES = ("best", "best_errors")


def score(base: str, value: str, scenario: str) -> dict[str, Any]:
    """One base with one variant of the gate on one scenario's seed-1 drives (simulated
    again: seeded)."""
    from trackfw.simulate import load_scenario, simulate

    recs = simulate(load_scenario(scenario, {"repetitions": RUNS}), SEED)
    overrides = [*as_of("confirm_gate", base), *VARIANTS[value]]
    row = score_row(f"{base}, confirm gate {value}", overrides, scenario, recs,
                    components=True, tracker=base)
    return {"base": base, "confirm_gate": value, **row}


def picks(table: pd.DataFrame) -> pd.DataFrame:
    """Per base, the rule of the module's docstring: one row per base."""
    rows = []
    for base, g in identity_by_knob(table, "confirm_gate").groupby(level="base"):
        g = g.droplevel("base")
        better = [(g.loc[v]["idsw_per_min"].sum(), v != "on, slow", v)
                  for v in ("on", "on, slow")
                  if v in g.index and fewer_switches(g.loc[v], g.loc["off"])]
        rows.append({"base": base, "confirm_gate": min(better)[2] if better else "off",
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
