"""tracker=best: tuned by search on seed-1 drives, scored on the seed-0 drives.

The compute step (then ``report.py`` writes RESULTS.md from what it wrote):

1. simulates the calibration drives: 2 highway and 2 bend recordings, seed 1 (never the
   seed-0 drives the results report), into ``multirun/tune/best_drives``;
2. runs the Optuna sweep of ``conf/tune/best.yaml`` on them
   (``trackfw-run tune=best data.path=...``: seeded TPE, 20 trials; the sweep directory
   ``multirun/tune/best`` is fixed, so running again resumes it);
3. scores ``tracker=paper``, ``best_white``, ``best`` and ``best_errors`` (as shipped)
   on the seed-0 highway and bend drives (7 runs each) into ``multirun/best_score``;

and writes ``trials.csv`` (every trial: its parameters, objective and terms) and
``scores.csv`` (the seed-0 tables: MSE per source and component, fused multi-object
metrics) beside this file.

    python experiments/best/run.py                 # all three steps, then report.py
    python experiments/best/run.py --skip-sweep    # steps 1 and 3 only (the shipped values)

Needs the tune extra (``pip install -e '.[tune]'``).
"""

from __future__ import annotations

import sys as _sys
from pathlib import Path as _Path

if __package__ in (None, ""):     # run as a file: the repository's experiments package
    _sys.path.insert(0, str(_Path(__file__).resolve().parents[2]))

import argparse
import subprocess
import sys
from pathlib import Path

import pandas as pd
import yaml

from experiments.best import report

ROOT = Path(__file__).resolve().parents[2]
HERE = Path(__file__).resolve().parent
SCENARIOS = ("highway", "bend")
#: the configurations scored on the seed-0 drives (conf/tracker/*.yaml)
TRACKERS = ("paper", "best_white", "best", "best_errors")
CAL_SEED, CAL_REPS = 1, 2
SCORE_METRICS = ("mota", "idf1", "hota", "gospa", "fp", "duration_s", "idsw",
                 "idsw_in_view", "idsw_reentry", "idsw_per_min", "idsw_in_view_per_min",
                 "idsw_reentry_per_min")


def _exe(name: str) -> str:
    exe = Path(sys.executable).parent / name
    return str(exe) if exe.exists() else name


def _call(cmd: list[str]) -> None:
    print("+", " ".join(cmd), flush=True)
    rc = subprocess.call(cmd, cwd=ROOT)
    if rc:
        raise SystemExit(f"run.py: error: {cmd[0]} exited with {rc}")


def simulate_drives(out: Path) -> Path:
    for scen in SCENARIOS:
        if sorted(out.glob(f"{scen}-*/recording.yaml")):
            continue
        _call([_exe("trackfw-simulate"), f"scenario={scen}", f"seed={CAL_SEED}",
               f"scenario.repetitions={CAL_REPS}", f"out={out}"])
    return out


def trials_table(sweep: Path) -> pd.DataFrame:
    """One row per finished trial of the sweep: its swept values, objective and terms."""
    from trackfw.evaluation.objective import TuningConfig, objective, objective_terms

    rows = []
    params = None
    for job in sorted((p for p in sweep.iterdir() if p.name.isdigit()), key=lambda p: int(p.name)):
        if not (job / "metrics.csv").is_file():
            continue
        cfg = yaml.safe_load((job / ".hydra" / "config.yaml").read_text())
        overrides = yaml.safe_load((job / ".hydra" / "overrides.yaml").read_text()) or []
        swept = dict(o.split("=", 1) for o in overrides if o.startswith("tracker."))
        params = params or list(swept)
        tuning = TuningConfig(**{k: cfg["tuning"][k] for k in ("objective", "weights",
                                                                 "mse_reduce")})
        metrics = pd.read_csv(job / "metrics.csv")
        mot = pd.read_csv(job / "mot_metrics.csv")
        terms = objective_terms(metrics, mot, None, tuning)
        pooled = mot[(mot["source"] == "fusion") & (mot["run"] == "all")].set_index(
            "metric")["value"]
        rows.append({"trial": int(job.name), **{k: float(v) for k, v in swept.items()},
                     "objective": objective(metrics, mot, None, tuning),
                     "mse_ratio": terms["mse_ratio"], "idf1": pooled["idf1"],
                     "idsw_in_view_per_min": pooled["idsw_in_view_per_min"],
                     "idsw_per_min": pooled["idsw_per_min"]})
    return pd.DataFrame(rows)


def score(out: Path) -> pd.DataFrame:
    """tracker=paper, best_white, best and best_errors on the seed-0 drives: MSE rows and fused
    multi-object rows, long."""
    parts = []
    for tracker in TRACKERS:
        for scen in SCENARIOS:
            job = out / f"{tracker}_{scen}"
            _call([_exe("trackfw-run"), f"tracker={tracker}", f"scenario={scen}", "seed=0",
                   "figures=false", f"hydra.run.dir={job}"])
            m = pd.read_csv(job / "metrics.csv")
            parts.append(pd.DataFrame({"tracker": tracker, "scenario": scen,
                                       "source": m["source"], "metric": "mse_" + m["component"],
                                       "value": m["mse"]}))
            mot = pd.read_csv(job / "mot_metrics.csv")
            fused = mot[(mot["source"] == "fusion") & (mot["run"] == "all")
                        & mot["metric"].isin(SCORE_METRICS)]
            parts.append(pd.DataFrame({"tracker": tracker, "scenario": scen,
                                       "source": "fusion", "metric": fused["metric"],
                                       "value": fused["value"]}))
    return pd.concat(parts, ignore_index=True)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("--skip-sweep", action="store_true", help="no Optuna sweep (steps 1, 3)")
    ap.add_argument("--trials", type=int, default=None, help="override n_trials")
    args = ap.parse_args(argv)
    drives = simulate_drives(ROOT / "multirun" / "tune" / "best_drives")
    sweep = ROOT / "multirun" / "tune" / "best"
    if not args.skip_sweep:
        cmd = [_exe("trackfw-run"), "tune=best", f"data.path={drives}"]
        if args.trials:
            cmd.append(f"hydra.sweeper.n_trials={args.trials}")
        _call(cmd)
    if sweep.is_dir():
        trials_table(sweep).to_csv(HERE / "trials.csv", index=False)
    score(ROOT / "multirun" / "best_score").to_csv(HERE / "scores.csv", index=False)
    report.main(HERE)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
