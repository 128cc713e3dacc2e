"""Do other motion models remove the deferred-decision trackers' crossing swaps?

    python experiments/crossing/models.py          # writes models.csv, models_map.csv, models.md

Issue 18 asks that ``mht`` and ``pmbm`` swap the principal tracks in at most 1 of the 20
``noisy`` runs of each scenario. run.py's trackers all share one motion model, constant
velocity with ``accel_noise_psd`` 2 m^2/s^3, and under it the likeliest history of the
two targets' detections ends swapped in 9 of the 20 crossing runs (likelihood.py). This
asks whether the bar is a matter of that model. Two measurements, on run.py's ``noisy``
detections (same seeds, same frames):

1. **The likeliest history at other q**: likelihood.py's beam search
   (:func:`~experiments.crossing.likelihood.run_likelihoods`) under constant velocity
   at each ``--map-q``, on the crossing runs: in how many it ends swapped. A tracker
   that reports the likeliest history under that model (the TOMHT's best global
   hypothesis, the PMBM's most likely hypothesis) swaps in those runs, whatever its
   pruning.
2. **The trackers with other models**: ``mht`` and ``pmbm`` (run.py's, with their
   shipped defaults) with each motion model of :data:`MOTIONS`, both scenarios, scored
   by run.py's :func:`~experiments.crossing.run.run_metrics` and
   :func:`~experiments.crossing.run.multi_object_metrics`. The PMBM's hypotheses are
   single Gaussians, so it takes no IMM.
"""

from __future__ import annotations

import sys as _sys
from pathlib import Path as _Path

if __package__ in (None, ""):     # run as a file: the repository's experiments package
    _sys.path.insert(0, str(_Path(__file__).resolve().parents[2]))

import argparse
import shlex
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from experiments.crossing.likelihood import run_likelihoods
from experiments.crossing.run import (
    CONDITIONS,
    SCENARIOS,
    crossing,
    make_frames,
    multi_object_metrics,
    run_metrics,
    side_by_side,
)
from trackfw.motion import ConstantTurn, ConstantVelocity, InteractingMultipleModel, MotionModel
from trackfw.pipeline import run_tracker
from trackfw.rfs import PoissonMultiBernoulliMixture, TrackOrientedMHT
from trackfw.sensors import LinearSensor

HERE = Path(__file__).resolve().parent
CONDITION = "noisy"
GAP_M, OFFSET_M = 2.5, 0.5          # run.py's defaults

# name -> (motion model, what it is); run.py's is "cv 2"
MOTIONS: dict[str, tuple[Any, str]] = {
    "cv 2": (lambda: ConstantVelocity(process_noise="continuous_white_noise",
                                      accel_noise_psd=2.0),
             "constant velocity, q = 2 m^2/s^3 (run.py's)"),
    "cv 0.2": (lambda: ConstantVelocity(process_noise="continuous_white_noise",
                                        accel_noise_psd=0.2),
               "constant velocity, q = 0.2 m^2/s^3"),
    "ct": (lambda: ConstantTurn(process_noise="continuous_white_noise", accel_noise_psd=0.5,
                                turn_rate_noise_psd=0.05),
           "coordinated turn, q = 0.5 m^2/s^3, turn-rate q = 0.05 rad^2/s^3 "
           "(tracker=mht_best's turn model)"),
    "imm cv": (lambda: InteractingMultipleModel(
        models=[ConstantVelocity(process_noise="continuous_white_noise", accel_noise_psd=0.1),
                ConstantVelocity(process_noise="continuous_white_noise", accel_noise_psd=4.0)],
        transition_matrix=[[0.98, 0.02], [0.05, 0.95]]),
        "IMM of constant velocity at q = 0.1 and 4 m^2/s^3, switching 0.02 / 0.05 a frame "
        "(mht only)"),
}
METHODS = ("mht", "pmbm")


def make_tracker(method: str,
                 motion: MotionModel) -> TrackOrientedMHT | PoissonMultiBernoulliMixture:
    """run.py's ``mht`` or ``pmbm`` with the motion model ``motion``."""
    cond = CONDITIONS[CONDITION]
    sensor = LinearSensor(measurement_noise_var=(cond.sigma_x_m ** 2, cond.sigma_y_m ** 2),
                          unmeasured_var=25.0)
    cls = TrackOrientedMHT if method == "mht" else PoissonMultiBernoulliMixture
    return cls(motion=motion, sensors={"lidar": sensor},
               detection_probability=cond.detection_probability,
               clutter_density=cond.clutter_density, gate_probability=cond.gate_probability)


def tracker_run(method: str, motion: str, scenario: str, seed: int) -> dict[str, Any]:
    """One run of run.py's ``noisy`` detections (its seed and scenario) by ``method``
    with the motion model ``motion`` (a key of :data:`MOTIONS`)."""
    scn = side_by_side(GAP_M) if scenario == "side_by_side" else crossing(OFFSET_M)
    rng = np.random.default_rng([seed, SCENARIOS.index(scn.name)])   # as run.py's run_one
    frames, truth = make_frames(scn, CONDITIONS[CONDITION], rng)
    t0 = time.perf_counter()
    tracks, _ = run_tracker(make_tracker(method, MOTIONS[motion][0]()), frames)
    elapsed = time.perf_counter() - t0
    return {"method": method, "motion": motion, "scenario": scenario, "seed": seed,
            **run_metrics(tracks, truth, scn.close_m), **multi_object_metrics(tracks, truth),
            "us_per_frame": 1e6 * elapsed / len(frames)}


def map_run(q: float, seed: int, beam: int) -> dict[str, Any]:
    """Whether the likeliest history of crossing run ``seed`` under constant velocity
    at ``q`` ends swapped (likelihood.py)."""
    row = run_likelihoods("crossing", CONDITION, seed, q, GAP_M, OFFSET_M, beam)
    return {"q": q, "seed": seed, "map_swapped": row["map_swapped"],
            "map_gain": float(row["map_ll"]) - float(row["true_ll"])}  # type: ignore[arg-type]


def _call(task: tuple[Any, ...]) -> dict[str, Any]:
    fn, *args = task
    return fn(*args)  # type: ignore[no-any-return]


def map_table(mp: pd.DataFrame) -> list[str]:
    lines = ["| q (m^2/s^3) | crossing runs | likeliest history swapped | seeds | "
             "median gain (nats) |", "|---|---|---|---|---|"]
    for q, g in mp.groupby("q", sort=True):
        seeds = " ".join(str(s) for s in g.loc[g["map_swapped"].astype(bool), "seed"])
        lines.append(f"| {q:g} | {len(g)} | {int(g['map_swapped'].sum())} | {seeds or '-'} | "
                     f"{g['map_gain'].median():.1f} |")
    return lines


def tracker_table(df: pd.DataFrame) -> list[str]:
    lines = ["| method | motion | scenario | track swap (principal) | both tracks on one "
             "target | frames with a duplicate | principal track lost | HOTA | GOSPA (m) | "
             "us / frame |", "|---|---|---|---|---|---|---|---|---|---|"]
    for (method, motion, scenario), g in df.groupby(["method", "motion", "scenario"],
                                                     sort=False):
        n = len(g)
        lines.append(
            f"| {method} | {motion} | {scenario} | {int(g['principal_swapped'].sum())}/{n} | "
            f"{int(g['principal_merged'].sum())}/{n} | "
            f"{100 * g['duplicate_frac'].mean():.0f} % | {int(g['principal_lost'].sum())}/{n} | "
            f"{g['hota'].mean():.2f} | {g['gospa'].mean():.2f} | "
            f"{g['us_per_frame'].median():,.0f} |")
    return lines


def closeness() -> tuple[float, float]:
    """The crossing's closest approach of the two cars (m) and how long they are within
    the noisy condition's along-track noise (sigma x) of each other (s)."""
    scn = crossing(OFFSET_M)
    t = scn.times()
    truth = scn.ego_frame(t)
    d = np.hypot(*(truth[:, 0, :2] - truth[:, 1, :2]).T)
    within = d < CONDITIONS[CONDITION].sigma_x_m
    return float(d.min()), float(within.sum() * (t[1] - t[0]))


def reading(df: pd.DataFrame, mp: pd.DataFrame) -> list[str]:
    """What the tables say, its numbers taken from them."""
    counts = mp.groupby("q")["map_swapped"].sum()
    n_map = int(mp.groupby("q").size().iloc[0])
    fewest = [f"{q:g}" for q, c in counts.items() if c == counts.min()]
    cross = df[df["scenario"] == "crossing"].groupby(["method", "motion"])["principal_swapped"]
    swaps = cross.sum()
    runs = int(cross.size().iloc[0])
    pairs: list[tuple[str, str]] = swaps.index.tolist()
    best = [f"`{m}` with `{mo}`" for (m, mo), c in zip(pairs, swaps, strict=True)
            if c == swaps.min()]
    met = [f"`{m}` with `{mo}`" for (m, mo), c in zip(pairs, swaps, strict=True) if c <= 1]
    d_min, close_s = closeness()
    sigma = CONDITIONS[CONDITION].sigma_x_m
    first = (f"- Under constant velocity the likeliest history ends swapped in "
             f"{int(counts.min())}-{int(counts.max())} of the {n_map} crossing runs over q in "
             f"{', '.join(f'{q:g}' for q in counts.index)} m^2/s^3, fewest at q = "
             f"{' and '.join(fewest)} ({int(counts.min())}).")
    if counts.min() > 1:
        first += (" No q of these brings it to issue 18's 1 of 20: a tracker that reports "
                  "the likeliest history under its model (the TOMHT's best global "
                  "hypothesis, the PMBM's most likely one) swaps more often than that, "
                  "whatever its N-scan window or number of hypotheses.")
    second = (f"- The trackers themselves, over the {len(swaps)} (method, motion) pairs, swap "
              f"in {int(swaps.min())}-{int(swaps.max())} of the {runs} crossing runs, fewest "
              f"{', '.join(best)} ({int(swaps.min())}); run.py's `mht` and `pmbm` (`cv 2`) "
              f"in {int(swaps[('mht', 'cv 2')])} and {int(swaps[('pmbm', 'cv 2')])}. ")
    second += (f"Within issue 18's 1 of {runs}: {', '.join(met)}." if met else
               f"None is within issue 18's 1 of {runs}.")
    second += (f" The cars come within {d_min:.2f} m of each other and stay within the "
               f"along-track noise ({sigma:g} m) of each other for {close_s:.1f} s: there the "
               "detections do not say which car is which.")
    return [first, second]


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=(__doc__ or "").split("\n\n")[0],
                                formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    p.add_argument("--seeds", type=int, default=20, help="runs per cell (run.py's seeds)")
    p.add_argument("--map-q", type=float, nargs="+", default=[0.05, 0.2, 0.5, 2.0, 8.0],
                   help="accel_noise_psd values of the likeliest-history search, m^2/s^3")
    p.add_argument("--beam", type=int, default=100, help="likelihood.py's beam")
    p.add_argument("--jobs", type=int, default=2, help="worker processes")
    p.add_argument("--out", type=Path, default=HERE, help="output directory")
    args = p.parse_args(argv)
    if args.seeds < 1 or args.beam < 1 or args.jobs < 1 or min(args.map_q) <= 0:
        p.error(f"--seeds, --beam and --jobs must be >= 1 and --map-q > 0, got {args.seeds}, "
                f"{args.beam}, {args.jobs}, {args.map_q}")
    start = time.perf_counter()
    runs: list[tuple[Any, ...]] = [
        (tracker_run, method, motion, scenario, seed)
        for method in METHODS for motion in MOTIONS
        if not (method == "pmbm" and motion.startswith("imm"))
        for scenario in SCENARIOS for seed in range(args.seeds)]
    maps: list[tuple[Any, ...]] = [(map_run, q, seed, args.beam) for q in args.map_q
                                   for seed in range(args.seeds)]
    with ProcessPoolExecutor(args.jobs) as pool:
        rows = list(pool.map(_call, maps + runs, chunksize=4))
    mp = pd.DataFrame(rows[:len(maps)])
    df = pd.DataFrame(rows[len(maps):])
    args.out.mkdir(parents=True, exist_ok=True)
    mp.to_csv(args.out / "models_map.csv", index=False, float_format="%.6g")
    df.to_csv(args.out / "models.csv", index=False, float_format="%.4g")
    cmd = " ".join(["python experiments/crossing/models.py",
                    *(shlex.quote(a) for a in (argv if argv is not None else _sys.argv[1:]))])
    lines = ["# Crossing runs: other motion models for the deferred-decision trackers", "",
             "Written by `experiments/crossing/models.py` (models.csv, models_map.csv, this "
             "file); regenerate with:", "", "```bash", cmd, "```", "",
             f"run.py's `{CONDITION}` condition (sigma x, y 1.2, 0.8 m, P_D 0.9, 0.5 clutter a "
             f"frame, gate P_G 0.999), side-by-side gap {GAP_M:g} m, crossing offset "
             f"{OFFSET_M:g} m, seeds 0-{args.seeds - 1} (run.py's detections); "
             f"{time.perf_counter() - start:.0f} s with {args.jobs} worker processes "
             "(us / frame: the median of the runs, two at a time).", "",
             "## The likeliest history under constant velocity, by q", "",
             "likelihood.py's beam search (beam "
             f"{args.beam}) over who takes which of the two targets' detections, every frame "
             "(clutter left out), at each q. *Gain*: the likeliest history's log-likelihood "
             "above the true labelling's.", "", *map_table(mp), "",
             "## mht and pmbm with other motion models", "",
             *[f"- `{name}`: {what}" for name, (_, what) in MOTIONS.items()], "",
             "Columns as in RESULTS.md (rates: runs with the event; duplicates, HOTA, "
             "GOSPA: means over runs).", "", *tracker_table(df), "", "## Reading", "",
             *reading(df, mp)]
    (args.out / "models.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
