"""Correlated sensor errors (issue 17): error states calibrated and tuned on seed-1
drives, scored on the seed-0 drives against tracker=best_white (tracker=best when it ran).

The compute step (then ``report.py`` writes RESULTS.md from what it wrote):

1. simulates the calibration drives: 2 highway and 2 bend recordings, seed 1 (the drives
   experiments/best tuned tracker=best_white on; never the seed-0 drives reported), into
   ``multirun/correlated/drives``;
2. ``trackfw-calibrate data.path=... errors=true error_frame=line_of_sight inflation=1
   base=best_white``: each sensor's white N_S and Gauss-Markov error states (mean, variance,
   time constant per component, along / across the line of sight) from the target's
   residuals, into ``multirun/correlated/conf/tracker/calibrated.yaml``;
3. builds the candidate: tracker=best_white with those error states and, on their columns, the
   white N_S; the columns without an error state keep tracker=best_white's N_S; then a seeded
   Optuna TPE study (``--trials``, default 16; the first trial is the calibration as
   written) over four scale factors: the error variances, their time constants, the
   lidar's velocity variance (no error state: a held-and-redrawn value) and the
   association margin, minimising, per scenario and averaged, the largest of the four
   fused / better-raw-sensor MSE ratios plus (1 - IDF1); writes ``trials.csv`` and the
   pick into ``conf/tracker/correlated.yaml`` (shipped: ``tracker=correlated``);
4. scores, on the seed-0 highway and bend drives (7 runs each), tracker=best_white, the
   shipped tracker=correlated and two ablations of it (association margin 0; error
   states in the sensor's own axes instead of the line of sight); writes ``scores.csv``
   (MSE per source and component, NEES / NIS, fused multi-object metrics, tracking time
   per frame).

    python experiments/correlated/run.py              # all steps, then report.py
    python experiments/correlated/run.py --skip-tune  # steps 1, 2, 4 with the shipped config
"""

from __future__ import annotations

import sys as _sys
from pathlib import Path as _Path

if __package__ in (None, ""):     # run as a file: the repository's experiments package
    _sys.path.insert(0, str(_Path(__file__).resolve().parents[2]))

import argparse
import copy
import time
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
import yaml

from experiments.best.earlier import earlier_stages, with_earlier_stages
from experiments.best.run import _call, _exe, simulate_drives
from experiments.correlated import report

ROOT = Path(__file__).resolve().parents[2]
HERE = Path(__file__).resolve().parent
WORK = ROOT / "multirun" / "correlated"
SHIPPED = ROOT / "conf" / "tracker" / "correlated.yaml"
SCENARIOS = ("highway", "bend")
COMPONENTS = ("x", "y", "vx", "vy")
MOT_KEPT = ("mota", "idf1", "hota", "gospa", "fp_per_min", "idsw_per_min",
            "idsw_in_view_per_min", "idsw_reentry_per_min")
SPACE = {"error_var_scale": (0.5, 2.0), "time_constant_scale": (0.5, 2.0),
         "lidar_velocity_var_scale": (0.3, 3.0), "association_margin": (0.0, 20.0)}
NEUTRAL = {"error_var_scale": 1.0, "time_constant_scale": 1.0,
           "lidar_velocity_var_scale": 1.0, "association_margin": 1.0}


def calibrate(drives: Path, frame: str = "line_of_sight") -> Path:
    out = WORK / "conf" / "tracker" / f"calibrated_{frame}.yaml"
    _call([_exe("trackfw-calibrate"), f"data.path={drives}", "errors=true",
           f"error_frame={frame}", "inflation=1", "base=best_white", f"out={out}"])
    return out


def best_node() -> dict[str, Any]:
    from trackfw.cli.compose import tracker_node
    return tracker_node(["tracker=best_white"])


def candidate(calibrated: Path, scales: dict[str, float]) -> dict[str, Any]:
    """tracker=best's node with the calibrated error states, scaled, on the stages it was
    studied with (:func:`experiments.best.earlier.with_earlier_stages`)."""
    node = with_earlier_stages(best_node())
    cal = yaml.safe_load(calibrated.read_text())["sensors"]
    for name, sensor in node["sensors"].items():
        err = cal.get(name, {}).get("error")
        white = cal.get(name, {}).get("measurement_noise_var")
        var = list(sensor["measurement_noise_var"])
        if name == "lidar":
            for c in ("vx", "vy"):
                if err is None or c not in err["columns"]:
                    var[COMPONENTS.index(c)] *= scales["lidar_velocity_var_scale"]
        if err is not None:
            err = copy.deepcopy(err)
            err["variance"] = [_g(v * scales["error_var_scale"]) for v in err["variance"]]
            err["time_constant_s"] = [_g(t * scales["time_constant_scale"])
                                      for t in err["time_constant_s"]]
            err["association_margin"] = _g(scales["association_margin"])
            for c in err["columns"]:
                var[COMPONENTS.index(c)] = white[COMPONENTS.index(c)]
            sensor["error"] = err
        sensor["measurement_noise_var"] = [_g(v) for v in var]
    return node


def _g(v: float) -> float:
    """Four significant digits (the calibration's)."""
    return float(f"{v:.4g}")


def track(node: dict[str, Any], recordings: dict[str, list[Any]]) -> dict[str, Any]:
    from trackfw.builder import build_tracker
    from trackfw.pipeline import track_and_score
    tracker = build_tracker(node)
    return {scen: track_and_score(tracker, recs, scen) for scen, recs in recordings.items()}


def objective(results: dict[str, Any]) -> tuple[float, dict[str, float]]:
    from trackfw.evaluation.objective import TuningConfig, objective_terms
    cfg = TuningConfig(objective="weighted", mse_reduce="max",
                       weights={"mse_ratio": 1.0, "idf1": 1.0, "nees_band": 0.0})
    terms = {scen: objective_terms(r.metrics, r.mot, None, cfg) for scen, r in results.items()}
    out = {f"{scen}_{k}": float(v) for scen, t in terms.items() for k, v in t.items()
           if k in ("mse_ratio", "idf1")}
    value = float(np.mean([t["mse_ratio"] + t["idf1"] for t in terms.values()]))
    return value, out


def tune(calibrated: Path, drives: Path, n_trials: int) -> dict[str, float]:
    from experiments.search import seeded_study
    from trackfw.pipeline import load_recordings
    recordings = {scen: [r for r in load_recordings(drives) if r.name.startswith(scen)]
                  for scen in SCENARIOS}
    rows = []

    def run_trial(trial: Any) -> float:
        scales = {k: trial.suggest_float(k, lo, hi, log=k != "association_margin")
                  for k, (lo, hi) in SPACE.items()}
        t0 = time.perf_counter()
        value, terms = objective(track(candidate(calibrated, scales), recordings))
        rows.append({"trial": trial.number, **scales, "objective": value, **terms,
                     "seconds": time.perf_counter() - t0})
        print(f"trial {trial.number}: {value:.4f} {scales}", flush=True)
        return value

    study = seeded_study("minimize", 0, [NEUTRAL])
    study.optimize(run_trial, n_trials=n_trials)
    pd.DataFrame(rows).to_csv(HERE / "trials.csv", index=False)
    return {k: float(v) for k, v in study.best_params.items()}


def write_shipped(node: dict[str, Any], scales: dict[str, float]) -> None:
    lines = [
        "# tracker=best_white with correlated sensor errors (issue 17, docs/algorithm.md",
        "# \"Correlated sensor errors\"): per track, Gauss-Markov error states of the lidar's",
        "# and the radar's reference point along / across the line of sight, from",
        "# trackfw-calibrate errors=true error_frame=line_of_sight on seed-1 drives, scaled by",
        "# the pick of a seeded Optuna study on the same drives. Written by",
        "#   python experiments/correlated/run.py     (experiments/correlated/RESULTS.md)",
        "# scales: " + ", ".join(f"{k} {v:.6g}" for k, v in scales.items()),
        "defaults:",
        "  - best_white",
        "  - _self_",
    ]
    body = {**earlier_stages(), "sensors": node["sensors"]}
    SHIPPED.write_text("\n".join(lines) + "\n" + yaml.safe_dump(body, sort_keys=False))


def shipped_scales() -> dict[str, float]:
    text = SHIPPED.read_text().splitlines()
    line = next(x for x in text if x.startswith("# scales: "))
    return {k: float(v) for k, v in (p.split(" ") for p in line[10:].split(", "))}


def score(calibrated: dict[str, Path]) -> pd.DataFrame:
    from trackfw.cli.compose import tracker_node
    from trackfw.simulate import load_scenario, simulate
    recordings = {scen: simulate(load_scenario(scen), seed=0) for scen in SCENARIOS}
    shipped = tracker_node(["tracker=correlated"])
    scales = shipped_scales()
    trackers: dict[str, dict[str, Any]] = {
        "best": best_node(), "correlated": shipped,
        "correlated, margin 0": candidate(calibrated["line_of_sight"],
                                          {**scales, "association_margin": 0.0}),
        "correlated, sensor axes": candidate(calibrated["sensor"], scales)}
    parts = []
    for label, node in trackers.items():
        results = track(node, recordings)
        for scen, r in results.items():
            base = {"tracker": label, "scenario": scen}
            m = r.metrics
            parts.append(pd.DataFrame({**base, "source": m["source"],
                                       "metric": "mse_" + m["component"], "value": m["mse"]}))
            c = r.consistency
            c = c[c["metric"].isin(["mean", "in_band"])]
            parts.append(pd.DataFrame({**base, "source": c["source"],
                                       "metric": c["quantity"] + "_" + c["metric"],
                                       "value": c["value"]}).groupby(
                ["tracker", "scenario", "source", "metric"], as_index=False)["value"].mean())
            mot = r.mot[(r.mot["source"] == "fusion") & (r.mot["run"] == "all")
                        & r.mot["metric"].isin(MOT_KEPT)]
            parts.append(pd.DataFrame({**base, "source": "fusion", "metric": mot["metric"],
                                       "value": mot["value"]}))
            us = 1e6 * sum(r.runtime_s.values()) / sum(r.frames.values())
            parts.append(pd.DataFrame([{**base, "source": "fusion", "metric": "us_per_frame",
                                        "value": us}]))
        print(f"scored {label}", flush=True)
    return pd.concat(parts, ignore_index=True)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("--skip-tune", action="store_true",
                    help="keep the shipped conf/tracker/correlated.yaml (steps 1, 2, 4)")
    ap.add_argument("--trials", type=int, default=16, help="Optuna trials (default 16)")
    args = ap.parse_args(argv)
    drives = simulate_drives(WORK / "drives")
    calibrated = {frame: calibrate(drives, frame) for frame in ("line_of_sight", "sensor")}
    if not args.skip_tune:
        scales = tune(calibrated["line_of_sight"], drives, args.trials)
        write_shipped(candidate(calibrated["line_of_sight"], scales), scales)
    score(calibrated).to_csv(HERE / "scores.csv", index=False)
    report.main(HERE)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
