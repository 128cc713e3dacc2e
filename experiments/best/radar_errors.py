"""A Gauss-Markov error state for the radar's velocity in tracker=best_white, fitted and compared
on seed-1 drives (7 highway and 7 bend runs: never the seed-0 drives the results report).

The simulated radar, like a real one, derives the velocity across the line of sight from
angle changes: its error is a slowly varying azimuth rate times the range (1.8 m/s at
150 m for 0.7 deg/s), with a correlation time of its own. tracker=best_white takes it as white
(its ``azimuth_rate_noise_var``, range-dependent), so a post 150 m ahead that the radar
alone sees "moves" sideways for seconds at a time, every frame counted as fresh
evidence: the IMM's coordinated turn wins over its stationary mode, and when the post
leaves the radar's cone in a bend its coasting track drifts 15-75 m before the post comes
back (experiments/best/switches.py lists these re-entries). An error state in the
``angular`` frame (``trackfw.sensors.GaussMarkovError(frame="angular")``: the along
state in m/s, the across state in rad/s times the range) gives that error its law.

The law is fitted here, on the same seed-1 drives, from the radar's residuals of every
object it reports beyond ``--min-range-m`` (100 m: there the angular part dominates the
range-independent one): the along velocity (m/s) and the across velocity divided by the
range (rad/s), each split into white noise and a Gauss-Markov part
(``trackfw.calibration.fit_gauss_markov``). Then each candidate below (tracker=best_white
plus its overrides) is scored on the seed-1 drives: the fused multi-object metrics over
every scored object and the paper's MSE of the followed car per component against the
better raw sensor's. Writes ``radar_errors.csv`` (and the fit, ``radar_errors_fit.csv``)
beside this file.

    python experiments/best/radar_errors.py        # about 25 min on two cores
"""

from __future__ import annotations

import sys as _sys
from pathlib import Path as _Path

if __package__ in (None, ""):     # run as a file: the repository's experiments package
    _sys.path.insert(0, str(_Path(__file__).resolve().parents[2]))

import argparse
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from experiments.best.scoring import score_row

HERE = Path(__file__).resolve().parent
SEED, RUNS = 1, 7


def fit_radar_velocity_error(recordings: list[Any], min_range_m: float) -> pd.DataFrame:
    """The Gauss-Markov fit of the radar's along (m/s) and across-over-range (rad/s)
    velocity residuals of every object beyond ``min_range_m``: one row per component."""
    from trackfw.calibration import fit_gauss_markov, line_of_sight_residuals, object_residuals

    along, across = [], []
    period = []
    for rec in recordings:
        for res in object_residuals(rec, "radar"):
            los = line_of_sight_residuals(res)
            far = los["range"].to_numpy() >= min_range_m
            if far.sum() < 10:
                continue
            t = los["t"].to_numpy()[far]
            along.append((t, los["vx"].to_numpy()[far]))
            across.append((t, los["vy"].to_numpy()[far] / los["range"].to_numpy()[far]))
            if t.size > 1:
                period.append(float(np.median(np.diff(t))))
    if not along:
        raise SystemExit(f"no radar object beyond {min_range_m} m in the seed-{SEED} drives")
    T = float(np.median(period))
    rows = []
    for name, unit, series in (("along", "m/s", along), ("across", "rad/s", across)):
        f = fit_gauss_markov(series, T, max_lag_s=3.0)
        rows.append({"component": name, "unit": unit, "mean": f.mean, "total_var": f.total_var,
                     "correlated_var": f.correlated_var, "time_constant_s": f.time_constant_s,
                     "white_var": f.white_var, "kept": f.kept, "period_s": T,
                     "objects": len(series)})
    return pd.DataFrame(rows)


#: the lidar's reference-point error state of conf/tracker/correlated.yaml (calibrated and
#: tuned on seed-1 drives by experiments/correlated/run.py), with its white N_S on x, y
#: and tracker=best_white's velocity noise
LIDAR_ERRORS = [
    "tracker.sensors.lidar.measurement_noise_var=[0.003284,0.0009152,1.3401,1.2942]",
    "+tracker.sensors.lidar.error={_target_:trackfw.sensors.GaussMarkovError,"
    "frame:line_of_sight,columns:[x,y],mean:[-0.3129,0.05501],variance:[0.1689,0.04706],"
    "time_constant_s:[5.458,3.356],association_margin:17.4}"]


def candidates(fit: pd.DataFrame) -> dict[str, list[str]]:
    """name -> Hydra overrides of tracker=best_white."""
    a, c = fit.iloc[0], fit.iloc[1]

    def error(scale: float, tau_scale: float = 1.0) -> str:
        var = [float(a.correlated_var), float(c.correlated_var) * scale]
        tau = [float(a.time_constant_s) * tau_scale, float(c.time_constant_s) * tau_scale]
        return ("+tracker.sensors.radar.error={_target_:trackfw.sensors.GaussMarkovError,"
                f"frame:angular,columns:[vx,vy],variance:[{var[0]:.4g},{var[1]:.4g}],"
                f"time_constant_s:[{tau[0]:.4g},{tau[1]:.4g}]}}")

    def reid(p: str) -> str:
        return f"+tracker.manager.reidentify_probability={p}"

    return {"shipped": [],
            "angular, fitted": [error(1.0)],
            "angular, across var x0.5": [error(0.5)],
            "angular, across var x2": [error(2.0)],
            "angular, fitted, tau x2": [error(1.0, 2.0)],
            "angular, fitted, re-id 0.999": [error(1.0), reid("0.999")],
            "angular, fitted, re-id 0.99999": [error(1.0), reid("0.99999")],
            "angular, fitted, re-id 1-1e-7": [error(1.0), reid("0.9999999")],
            "re-id 0.99999 (no error state)": [reid("0.99999")],
            "angular, fitted, re-id 0.99999, lidar errors": [error(1.0), reid("0.99999"),
                                                            *LIDAR_ERRORS]}


def score(name: str, overrides: list[str], scenario: str) -> dict[str, Any]:
    """One candidate on one scenario's seed-1 drives (simulated again: seeded), with the
    per-component MSE ratios."""
    from trackfw.simulate import load_scenario, simulate

    recs = simulate(load_scenario(scenario, {"repetitions": RUNS}), SEED)
    return score_row(name, overrides, scenario, recs, components=True)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--only", nargs="*", help="candidate names (default: all)")
    ap.add_argument("--min-range-m", type=float, default=100.0)
    ap.add_argument("--out", default=str(HERE / "radar_errors.csv"))
    ap.add_argument("--jobs", type=int, default=2, help="processes (default 2)")
    args = ap.parse_args(argv)
    from concurrent.futures import ProcessPoolExecutor

    from trackfw.simulate import load_scenario, simulate

    recordings = [r for s in ("highway", "bend")
                  for r in simulate(load_scenario(s, {"repetitions": RUNS}), SEED)]
    fit = fit_radar_velocity_error(recordings, args.min_range_m)
    fit.to_csv(HERE / "radar_errors_fit.csv", index=False)
    print(fit.to_string(index=False), flush=True)
    tasks = [(name, overrides, scenario) for name, overrides in candidates(fit).items()
             if not args.only or name in args.only for scenario in ("highway", "bend")]
    with ProcessPoolExecutor(max_workers=args.jobs) as pool:
        rows = list(pool.map(score, *zip(*tasks, strict=True)))
    pd.DataFrame(rows).to_csv(args.out, index=False)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
