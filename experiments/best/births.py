"""The birth gate and the stationary mode's birth probability of tracker=best_white, compared on
seed-1 drives (7 highway and 7 bend runs: never the seed-0 drives the results report).

After the stationary mode and the gate's cap, most identity switches left on the seed-1
bend were duplicates (experiments/best/switches.py): a track in the wrong mode of its
IMM (a post believed moving at 1 m/s) misses its full gate once, the detection starts a
second track, and the identity switches when the first one stops being output.
``MOfNManagement.birth_gate_probability`` keeps such a detection from starting a track;
with it, a stationary mode more likely at birth no longer costs duplicates. This script
scores each candidate below (every one tracker=best_white plus the overrides listed) on the
seed-1 drives and writes ``births.csv`` beside it: per scenario, the fused multi-object
metrics over every scored object and the paper's MSE ratio (fused / the better raw
sensor's, the mean over x, y, vx, vy). The first candidate is tracker=best_white as reentry.py
chose it; the last is tracker=best_white as shipped (conf/tracker/best_white.yaml), the one this
comparison chose: the fewest switches per minute on the bend without more on the highway.

    python experiments/best/births.py        # about 10 min on two cores
"""

from __future__ import annotations

import sys as _sys
from pathlib import Path as _Path

if __package__ in (None, ""):     # run as a file: the repository's experiments package
    _sys.path.insert(0, str(_Path(__file__).resolve().parents[2]))

import argparse
from pathlib import Path

import pandas as pd

from experiments.best.scoring import score_row

HERE = Path(__file__).resolve().parent
SEED, RUNS = 1, 7
#: tracker=best_white as reentry.py chose it, before the birth gate
BEFORE = ["tracker.manager.birth_gate_probability=null",
          "tracker.manager.birth_gate_max_m=null",
          "tracker.motion.initial_probabilities=[0.97839,0.02161]",
          "tracker.manager.max_coast_s=16.89"]
GATE = ["tracker.manager.birth_gate_probability=0.99", "tracker.manager.birth_gate_max_m=9.34"]
#: name -> Hydra overrides of tracker=best_white (each later one overrides the earlier)
CANDIDATES: dict[str, list[str]] = {
    "before (reentry.py's pick)": BEFORE,
    "gate": [*BEFORE, *GATE],
    "gate, p0 0.3": [*BEFORE, *GATE, "tracker.motion.initial_probabilities=[0.7,0.3]"],
    "gate, p0 0.5": [*BEFORE, *GATE, "tracker.motion.initial_probabilities=[0.5,0.5]"],
    "gate, p0 0.7": [*BEFORE, *GATE, "tracker.motion.initial_probabilities=[0.3,0.7]"],
    "gate, p0 0.5, coast 20 s (shipped)": [],
}


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--only", nargs="*", help="candidate names (default: all)")
    args = ap.parse_args(argv)
    from trackfw.simulate import load_scenario, simulate

    recordings = {s: simulate(load_scenario(s, {"repetitions": RUNS}), SEED)
                  for s in ("highway", "bend")}
    rows = [score_row(name, overrides, scenario, recs)
            for name, overrides in CANDIDATES.items() if not args.only or name in args.only
            for scenario, recs in recordings.items()]
    pd.DataFrame(rows).to_csv(HERE / "births.csv", index=False)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
