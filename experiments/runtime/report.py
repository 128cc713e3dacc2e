"""The report step of the runtime benchmark: cycles.csv, drives.csv, hour.csv and run.json
-> RESULTS.md (with the hand-written analysis.md appended).

    python experiments/runtime/report.py [--markdown experiments/runtime/RESULTS.md]

``run.py --markdown PATH`` (the compute step) writes the tables beside ``PATH`` and ends by
calling this on ``PATH``.
"""

from __future__ import annotations

import sys as _sys
from pathlib import Path as _Path

if __package__ in (None, ""):     # run as a file: the repository's experiments package
    _sys.path.insert(0, str(_Path(__file__).resolve().parents[2]))

import argparse
import json
import math
from pathlib import Path
from typing import Any

import pandas as pd

from experiments.tables import require

HERE = Path(__file__).resolve().parent


def _fmt(v: float | None, digits: int = 3) -> str:
    if v is None or not math.isfinite(v):
        return "-"
    return f"{v:.{digits}g}" if abs(v) < 10 ** digits else f"{v:,.0f}"


def _value(v: object) -> float | None:
    """A cell of cycles.csv as a number; None when empty (written from None)."""
    if v is None:
        return None
    f = float(v)  # type: ignore[arg-type]
    return None if math.isnan(f) else f


def _skip(v: object) -> str | None:
    return None if v is None or (isinstance(v, float) and math.isnan(v)) else str(v)


def table_rows(rows_in: list[dict[str, object]]) -> list[list[str]]:
    """The results table's rows from cycles.csv's rows (or run.py's ``cycle_rows``)."""
    def ratio(us: float | None, base: float | None) -> float | None:
        return us / base if us is not None and base else None

    ref = {r["N"]: _value(r["us_per_cycle"]) for r in rows_in if r["impl"] == "trackfw"}
    # (a table written before the back-to-back column has none: "-")
    ref_b2b = {r["N"]: _value(r.get("us_back_to_back")) for r in rows_in
               if r["impl"] == "trackfw"}
    rows = []
    for r in rows_in:
        us = _value(r["us_per_cycle"])
        b2b = _value(r.get("us_back_to_back"))
        n = int(r["N"])  # type: ignore[call-overload]
        rows.append([
            str(r["impl"]), str(n), str(int(r["M"])),  # type: ignore[call-overload]
            _fmt(us), _fmt(us / n if us is not None else None),
            _fmt(ratio(us, ref.get(r["N"]))), _fmt(b2b), _fmt(ratio(b2b, ref_b2b.get(r["N"]))),
            _fmt(_value(r["peak_mb"])), _fmt(_value(r["inputs_mb"])),
            str(int(r["reps"])) if _skip(r["skip"]) is None  # type: ignore[call-overload]
            else "skipped",
        ])
    return rows


#: the deferred-decision trackers' implementations (impls.py: DeferredImpl)
DEFERRED = ("trackfw_mht", "trackfw_mht_best", "trackfw_pmbm", "trackfw_gmphd")
HEADER = ["impl", "N", "M", "median us/cycle", "us/object", "x trackfw",
          "back to back us/cycle", "x trackfw back to back", "peak MB", "of which inputs MB",
          "reps"]


def _md(df: object) -> list[str]:
    import pandas as pd
    assert isinstance(df, pd.DataFrame)
    cols = list(df.columns)
    out = ["| " + " | ".join(cols) + " |", "|" + "|".join("---" for _ in cols) + "|"]
    for _, row in df.iterrows():
        out.append("| " + " | ".join(f"{v:.3g}" if isinstance(v, float) else str(v)
                                     for v in row) + " |")
    return out


def drives_section(drives: object, hour: object, start_up: dict[str, float] | None = None
                   ) -> list[str]:
    import pandas as pd
    assert isinstance(drives, pd.DataFrame) and isinstance(hour, pd.DataFrame)
    by = ["tracker", "scenario"] if "tracker" in drives.columns else ["scenario"]
    per = drives.groupby(by)[["duration_s", "frames", "tracking_s"]].sum()
    per["x_real_time"] = per["duration_s"] / per["tracking_s"]
    per["us_per_frame"] = 1e6 * per["tracking_s"] / per["frames"]
    lines = [
        "## Whole drives (`tracker=paper`, `tracker=best_white`, `tracker=best` and "
        "`tracker=polar_radar`)",
        "",
        "Each scenario's 7 simulated drives, frames in memory, through `run_tracker` with "
        "every sensor (which runs a compiled sensor's frames 512 at a time through one "
        "compiled call); each drive tracked three times by each tracker, the trackers in "
        "turn, `tracking_s` the median of the three (`tracking_s_min`, `tracking_s_max`: "
        "their range; a scenario's row sums its drives' medians), in an interpreter of "
        "their own (`drives.py: drive_times`, run by run.py's `in_fresh_interpreter`; "
        "`path`: which path the tracker took, compiled or numpy; `best` adds the "
        "radar's angular error states and the re-identification to `best_white`; "
        "`polar_radar` tracks the same drives with the radar reporting range, azimuth "
        "and range rate, `scenario.sensors.radar.polar=true`, by the polar EKF, and "
        "`polar_radar_numpy` is it on the numpy path, `Tracker(path=\"numpy\")`):",
        "",
        *_md(per.reset_index()),
        "",
        "Per drive:",
        "",
        *_md(drives),
        "",
        "A one-hour highway drive (`tracker=paper`, `Tracker.update` frame by frame, in an "
        "interpreter of its own), in six-minute windows (`drives.py: hour_drive`): per-frame "
        "time, live tracks, Python heap in use (tracemalloc, started once the compiled cycle "
        "is loaded) and "
        "the process's maximum RSS (tracemalloc's own bookkeeping is included in the RSS):",
        "",
        *_md(hour),
        "",
    ]
    if start_up:
        lines += [
            "Start-up of the compiled path (`drives.py: start_up_times`: a fresh "
            "interpreter importing trackfw, building the tracker and tracking one "
            "frame with `Tracker.update`, then a second, then one frame with `run_tracker`, "
            "whose many-frame driver (`run_reference_frames` for tracker=paper, "
            "`run_frames` for tracker=best) compiles or loads on first use; with an "
            "empty numba cache of its own per tracker, then again with the cache it wrote):",
            "",
            "| tracker | numba cache | first frame done after (s) | second frame (s) | "
            "first run_tracker (s) |",
            "|---|---|---|---|---|",
            *[f"| {name} | {label} | {_fmt(start_up[f'{prefix}{label}_start_s'])} | "
              f"{_fmt(start_up[f'{prefix}{label}_second_frame_s'])} | "
              f"{_fmt(start_up.get(f'{prefix}{label}_first_run_tracker_s', float('nan')))} |"
              for name, prefix in (("paper", ""), ("best", "best_"))
              for label in ("cold", "cached") if f"{prefix}{label}_start_s" in start_up],
            "",
        ]
    return lines


def kitti_section(kitti: pd.DataFrame) -> list[str]:
    """Frames per second on KITTI (``drives.py: kitti_fps``): per configuration over
    every sequence, then per sequence."""
    per = kitti.groupby("tracker")[["frames", "tracking_s"]].sum()
    per["fps"] = per["frames"] / per["tracking_s"]
    return [
        "## Frames per second on KITTI",
        "",
        "Every KITTI tracking sequence (`--kitti` / `$TRACKFW_KITTI`: its cars, with the "
        "simulated position-only lidar of experiments/kitti, converted in memory), frames "
        "in memory, through `run_tracker` in an interpreter of its own (`drives.py: "
        "kitti_fps`; the configurations of experiments/kitti: `tracker=paper` and "
        "`tracker=best` with the paper's lidar noise on x and y). All sequences:",
        "",
        *_md(per.reset_index()),
        "",
        "Per sequence:",
        "",
        *_md(kitti),
        "",
    ]


def write_markdown(path: Path, run: dict[str, Any], cycles: list[dict[str, object]],
                   extra: list[str] | None = None) -> None:
    cmd = run["command"]
    args = argparse.Namespace(**{k: run[k] for k in ("seed", "covariance", "budget_s",
                                                      "min_reps")})
    covariance = "H P H^T" if args.covariance == "predicted" else "S = H P H^T + R"
    impls = list(dict.fromkeys(str(r["impl"]) for r in cycles))
    lines = [
        "# Runtime of one fusion cycle: " + ", ".join(f"`{name}`" for name in impls),
        "",
        "Written by `experiments/runtime/run.py`; regenerate with:",
        "",
        "```bash",
        cmd,
        "```",
        "",
        "## Environment",
        "",
        *[f"- {k}: {v}" for k, v in run["environment"].items()],
        f"- scene seed {args.seed}; cost and gate covariance `{args.covariance}`; timing "
        f"budget {args.budget_s:g} s per implementation and size, at least "
        f"{args.min_reps} turns (of two cycles each)",
        "",
        "## Results",
        "",
        "| " + " | ".join(HEADER) + " |",
        "|" + "|".join("---" for _ in HEADER) + "|",
        *["| " + " | ".join(row) + " |" for row in table_rows(cycles)],
        "",
    ]
    lines += extra or []
    skipped = [r for r in cycles if _skip(r["skip"]) is not None]
    if skipped:
        lines += ["Skipped:", "", *[f"- {r['impl']} at N={r['N']}: {r['skip']}"
                                    for r in skipped], ""]
    lines += [
        "## The common configuration",
        "",
        "`trackfw` is `Tracker.update` on its compiled path (`trackfw.fast`, numba), "
        "`trackfw_numpy` the same tracker with `path=\"numpy\"`. `trackfw_best` and "
        "`trackfw_best_numpy` run a `tracker=best` cycle (IMM of CV and CT, exact ego "
        "compensation, gate-first GNN on `S` with a 0.99 gate, M-of-N management; lidar "
        "only) on the same scene, its tracks entering as confirmed IMM tracks (both models "
        "at the scene's state, turn rate 0); the two are checked equal to each other, "
        "not to the others (a different tracker). `x trackfw` divides by `trackfw`."
        + (" `trackfw_mht`, `trackfw_mht_best`, `trackfw_pmbm`, `trackfw_gmphd` (when "
           "present) run a frame of `tracker=mht`, `mht_best`, `pmbm`, `gmphd` from a state "
           "built by warm-up frames "
           "(`impls.py: DeferredImpl`); each is compared with nothing (another "
           "algorithm), so 'checked equal' below is about the reference implementations."
           if any(str(r["impl"]) in DEFERRED for r in cycles) else ""),
        "",
        "What the reference implementations compute identically (see `impls.py`):",
        "",
        "- Constant velocity with `F(dt)`, `dt = 0.1 s`, and the constant process noise "
        "`Q = P_S` of the lidar of `conf/tracker/paper.yaml`; the ego is at rest (speed 0, "
        "yaw rate 0), so trackfw's ego compensation and velocity conversion are identities "
        "(it still runs them) and the other two have none. Stone Soup: "
        "`LinearGaussianTimeInvariantTransitionModel(F(dt), Q)` (its `ConstantVelocity` "
        "model has the white-noise-acceleration `Q(dt)`, not the paper's `P_S`).",
        f"- Cost and gate on `d2 = y^T C^-1 y` with `C = {covariance}`"
        f" (`--covariance {args.covariance}`). Stone Soup's `DistanceHypothesiser` measures "
        "against the measurement prediction, whose covariance is `S` by default; "
        "`associate(..., measurement_noise=False)` reaches "
        "`KalmanUpdater.predict_measurement` and gives `H P H^T`, and the update then uses "
        "a fresh `SingleHypothesis` so that its gain is built with `S`. Its measure is "
        "`SquaredMahalanobis` (the sum of `Mahalanobis` distances would be a different "
        "assignment objective from trackfw's sum of `d2`).",
        "- Gate `d2 < chi2.ppf(0.9, 4)` before the assignment, then the maximum number of "
        "gated pairs at the minimum total `d2` (trackfw `GlobalNearestNeighbour(gate="
        "\"before\")`; the paper's own order, assign then gate, is not timed here). "
        "Stone Soup's `GNNWith2DAssignment` minimises the chosen distances plus "
        "`missed_distance` per missed track, so `missed_distance` is set above "
        "`gamma * min(N, M)` and the gate is a `DistanceGater`; the filterpy loop gives the "
        "non-gated pairs that cost in a dense matrix for `linear_sum_assignment`.",
        "- Kalman update (Joseph form) of every assigned track, deletion of every "
        "unassigned track (Stone Soup: `UpdateTimeStepsDeleter(1)`), a new track "
        "`x = z, P = R` per unassigned detection (Stone Soup: "
        "`SimpleMeasurementInitiator`).",
        "",
        "## What is measured",
        "",
        "- One cycle: tracks at step k-1 and the detections of step k of the same seeded "
        "dense-traffic scene (`scene.py`) through prediction, (identity) ego compensation, "
        "Mahalanobis cost, chi-square gate (0.9), max-cardinality min-cost assignment over "
        "gated pairs, Kalman update, deletion of unassigned tracks and a new track per "
        "unassigned detection (`impls.py` gives the common configuration and how each "
        "implementation expresses it). All outputs are checked equal (same tracks, states "
        "and covariances within 1e-6) before timing.",
        "- Scene: N vehicles on max(2, ceil(sqrt(N / 8))) lanes 3.5 m apart, bumper-to-"
        "bumper gaps of 2 m plus an exponential of mean 6 m, 8-16 m/s; a track per vehicle "
        "with its error drawn from its covariance; a detection per vehicle (5 % missed) "
        "with the lidar's noise `N_S`, plus 5 % clutter, in random order.",
        "- Time: median wall time (`time.perf_counter`) of the cycle alone; building each "
        "implementation's inputs (track table, Stone Soup tracks, filterpy filters) is not "
        "timed; the compiled path's track table enters packed, as a tracker's state holds "
        "it between two compiled frames. The implementations of a size are timed "
        "interleaved (one turn each per round). A turn times two cycles on fresh inputs: "
        "the first after the other implementations' turns, which leave their own code and "
        "data in the CPU caches (`median us/cycle`, the interleaved time), the second right "
        "after it (`back to back us/cycle`: as when one tracker runs frame after frame; "
        "`experiments/runtime/cold.py` measures what the difference is made of, and "
        "`experiments/runtime/floor.py` the interleaved time of a cycle with no tracking "
        "in it; `experiments/runtime/perf_profile.py` profiles a tracker's compiled frames with "
        "perf, perf_profile.md). Garbage "
        "collection stays on (collected before each cycle; the objects alive before the "
        "timing phase are frozen out of it). `reps`: turns.",
        "- Memory: `tracemalloc` peak of building the inputs plus the cycle, in a separate "
        "pass (Python and numpy allocations; native buffers of LAPACK and of scipy's "
        "assignment solver are not traced). MB = 10^6 bytes.",
        "- `x trackfw`: the median time divided by trackfw's at the same size (`x trackfw "
        "back to back`: the back-to-back times').",
        "",
    ]
    analysis = path.parent / "analysis.md"
    if analysis.is_file():   # the hand-written reading of the numbers (profile, gaps)
        lines += ["", analysis.read_text()]
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text("\n".join(lines))


def main(markdown: Path = HERE / "RESULTS.md") -> Path:
    """``markdown`` from the tables beside it."""
    d = markdown.parent
    require(d, ("run.json", "cycles.csv"), "the benchmark (the command at the top of "
            "RESULTS.md)")
    run = json.loads((d / "run.json").read_text())
    cycles = [{str(k): v for k, v in row.items()} for row in pd.read_csv(
        d / "cycles.csv").astype(object).where(lambda df: df.notna(), None).to_dict(
        orient="records")]
    extra = None
    if (d / "drives.csv").exists() and (d / "hour.csv").exists():
        extra = drives_section(pd.read_csv(d / "drives.csv"), pd.read_csv(d / "hour.csv"),
                               run.get("start_up"))
        if (d / "kitti.csv").exists():
            extra += kitti_section(pd.read_csv(d / "kitti.csv", dtype={"sequence": str}))
    write_markdown(markdown, run, cycles, extra)
    print(f"wrote {markdown}")
    return markdown


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description="RESULTS.md of the runtime benchmark from its "
                                             "tables")
    ap.add_argument("--markdown", type=Path, default=HERE / "RESULTS.md")
    main(ap.parse_args().markdown)
