"""tracker=best's stationary mode: a seeded study of its two free values on seed-1 drives.

tracker=best's motion is an IMM of a coordinated turn and a
:class:`~trackfw.motion.Stationary` model (conf/tracker/best.yaml). This study chooses
the stationary model's position random walk (``accel_noise_psd``, m^2/s) and its
probability at birth, on the calibration drives of ``run.py`` (2 highway and 2 bend
recordings, seed 1: never the seed-0 drives the results report), with the objective of
``conf/tune/best.yaml`` (1 - IDF1 over every scored object + the mean over x, y, vx, vy of
fused MSE / the better raw sensor's, pooled over the four recordings). The rest of
tracker=best stays as shipped. Every trial goes to ``stationary_trials.csv`` beside this
file; the pick is printed (copy it into conf/tracker/best.yaml).

    python experiments/best/stationary.py            # 16 trials, about 10 min
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path
from typing import Any

import pandas as pd

from experiments.best.run import ROOT, simulate_drives

HERE = Path(__file__).resolve().parent
SPACE = {"psd": (1e-3, 1.0), "p0": (0.02, 0.6)}
START = {"psd": 0.01, "p0": 0.2}     # the values first tried (on the same drives)


def candidate(psd: float, p0: float) -> dict[str, Any]:
    from omegaconf import OmegaConf

    from trackfw.cli.compose import compose
    node = OmegaConf.to_container(compose(["tracker=best"]).tracker, resolve=True)
    assert isinstance(node, dict)
    node["motion"]["models"][1]["accel_noise_psd"] = psd
    node["motion"]["initial_probabilities"] = [1.0 - p0, p0]
    return node


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("--trials", type=int, default=16)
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
        psd = trial.suggest_float("psd", *SPACE["psd"], log=True)
        p0 = trial.suggest_float("p0", *SPACE["p0"])
        t0 = time.perf_counter()
        res = track_and_score(trackfw.build(candidate(psd, p0)), recordings, "calibration")
        value = objective(res.metrics, res.mot, None, tuning)
        terms = objective_terms(res.metrics, res.mot, None, tuning)
        pooled = res.mot[(res.mot["source"] == "fusion") & (res.mot["run"] == "all")
                         ].set_index("metric")["value"]
        rows.append({"trial": trial.number, "psd": psd, "p0": p0, "objective": value,
                     "mse_ratio": terms["mse_ratio"], "idf1": pooled["idf1"],
                     "hota": pooled["hota"], "idsw_per_min": pooled["idsw_per_min"],
                     "seconds": time.perf_counter() - t0})
        print(f"trial {trial.number}: {value:.4f} psd {psd:.4g} p0 {p0:.3f} idf1 "
              f"{pooled['idf1']:.4f} idsw/min {pooled['idsw_per_min']:.2f}", flush=True)
        return value

    study = seeded_study("minimize", 0, [START])
    study.optimize(run_trial, n_trials=args.trials)
    pd.DataFrame(rows).to_csv(HERE / "stationary_trials.csv", index=False)
    best = study.best_trial
    print(f"pick: trial {best.number}, objective {best.value:.4f}, "
          + ", ".join(f"{k} {v:.4g}" for k, v in best.params.items()))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
