"""What decides an object's re-entry in tracker=best_white: a seeded study on seed-1 drives.

tracker=best_white's motion is an IMM of a coordinated turn and a
:class:`~trackfw.motion.Stationary` model (conf/tracker/best.yaml), so that a post keeps
its prediction while it is out of every sensor's coverage; whether it comes back on its
track then depends on how long the track is kept and how far its gate reaches. This study
chooses four values together: the stationary model's position random walk
(``accel_noise_psd``, m^2/s) and probability at birth, the gate's distance cap
(``ChiSquareGate.max_distance_m``) and ``MOfNManagement.max_coast_s``, on the
calibration drives of ``run.py`` (2 highway and 2 bend recordings, seed 1: never the
seed-0 drives the results report), with the objective of ``conf/tune/best.yaml`` (1 -
IDF1 over every scored object + the mean over x, y, vx, vy of fused MSE / the better raw
sensor's, pooled over the four recordings). The rest of tracker=best_white stays as shipped,
but for M-of-N's birth gate, which came after (births.py chose it, and the stationary
mode's probability at birth and max_coast_s with it): the candidates have none.
Every trial goes to ``reentry_trials.csv`` beside this file; the pick is printed (copy it
into conf/tracker/best.yaml).

    python experiments/best/reentry.py            # 20 trials, about 15 min
"""

from __future__ import annotations

import sys as _sys
from pathlib import Path as _Path

if __package__ in (None, ""):     # run as a file: the repository's experiments package
    _sys.path.insert(0, str(_Path(__file__).resolve().parents[2]))

import argparse
import time
from pathlib import Path
from typing import Any

import pandas as pd

from experiments.best.run import ROOT, simulate_drives

HERE = Path(__file__).resolve().parent
SPACE = {"psd": (1e-3, 1.0), "p0": (0.02, 0.6), "max_distance_m": (4.0, 40.0),
         "max_coast_s": (8.0, 30.0)}
#: first tried: the stationary mode's first values without a cap (40 m: beyond every gate
#: of tracker=best_white in view) and the coast of the CV + CT tuning; then the values a look at
#: one seed-1 bend run suggested (experiments/best/switches.py)
STARTS = [{"psd": 0.01, "p0": 0.2, "max_distance_m": 40.0, "max_coast_s": 14.6},
          {"psd": 0.004429, "p0": 0.02458, "max_distance_m": 10.0, "max_coast_s": 22.0}]


def candidate(psd: float, p0: float, max_distance_m: float,
              max_coast_s: float) -> dict[str, Any]:
    from trackfw.cli.compose import tracker_node
    node = tracker_node(["tracker=best_white"])
    node["motion"]["models"][1]["accel_noise_psd"] = psd
    node["motion"]["initial_probabilities"] = [1.0 - p0, p0]
    node["gate"]["max_distance_m"] = max_distance_m
    node["manager"]["max_coast_s"] = max_coast_s
    # the study ran before the birth gate (births.py): its candidates have none
    node["manager"]["birth_gate_probability"] = node["manager"]["birth_gate_max_m"] = None
    return node


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("--trials", type=int, default=20)
    args = ap.parse_args(argv)
    import trackfw
    from experiments.search import seeded_study
    from trackfw.evaluation.objective import TuningConfig, objective, objective_terms
    from trackfw.pipeline import load_recordings, track_and_score

    recordings = load_recordings(simulate_drives(ROOT / "multirun" / "tune" / "best_drives"))
    tuning = TuningConfig(objective="weighted", mse_reduce="mean",
                          weights={"mse_ratio": 1.0, "idf1": 1.0, "nees_band": 0.0})
    rows = []

    def run_trial(trial: Any) -> float:
        values = {k: trial.suggest_float(k, lo, hi, log=k == "psd")
                  for k, (lo, hi) in SPACE.items()}
        t0 = time.perf_counter()
        res = track_and_score(trackfw.build(candidate(**values)), recordings, "calibration")
        value = objective(res.metrics, res.mot, None, tuning)
        terms = objective_terms(res.metrics, res.mot, None, tuning)
        pooled = res.mot[(res.mot["source"] == "fusion") & (res.mot["run"] == "all")
                         ].set_index("metric")["value"]
        rows.append({"trial": trial.number, **values, "objective": value,
                     "mse_ratio": terms["mse_ratio"], "idf1": pooled["idf1"],
                     "hota": pooled["hota"], "idsw_per_min": pooled["idsw_per_min"],
                     "seconds": time.perf_counter() - t0})
        print(f"trial {trial.number}: {value:.4f} {values} idf1 {pooled['idf1']:.4f} "
              f"idsw/min {pooled['idsw_per_min']:.2f}", flush=True)
        return value

    study = seeded_study("minimize", 0, STARTS)
    study.optimize(run_trial, n_trials=args.trials)
    pd.DataFrame(rows).to_csv(HERE / "reentry_trials.csv", index=False)
    best = study.best_trial
    print(f"pick: trial {best.number}, objective {best.value:.4f}, "
          + ", ".join(f"{k} {v:.4g}" for k, v in best.params.items()))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
