"""The report step of the reliability experiment: faults.csv, faults_run.json and
long_run.json -> RESULTS.md.

    python experiments/reliability/report.py   # or: python -m experiments.reliability.report

Writes nothing but RESULTS.md; the compute steps (run.py: the fault suite, which ends
by calling this; long_run.py: the one-hour drive) write the tables it reads.
"""

from __future__ import annotations

import sys as _sys
from pathlib import Path as _Path

if __package__ in (None, ""):     # run as a file: the repository's experiments package
    _sys.path.insert(0, str(_Path(__file__).resolve().parents[2]))

import json
import platform
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from experiments.reliability import suite
from experiments.reliability.suite import (
    AFTER_S,
    AVAIL_RECOVERY_S,
    BAND,
    CALIBRATION_S,
    IN_BAND_TARGET,
    MEAN_TOLERANCE,
    Q_SCALE,
    RECOVERY_FACTOR,
    RECOVERY_HOLD_S,
    RECOVERY_MARGIN_M2,
    SETTLE_S,
    T0_S,
    TARGET,
    TRAFFIC,
    nan_stat,
)
from experiments.tables import require

HERE = Path(__file__).resolve().parent
SHOWN_TRIALS = 8        # trials of the consistent tracker's search shown, best first

#: What the first run of this suite found, fixed since (a constant note, not regenerated).
FAULT_HISTORY = (
    "History: the first run of this suite (RESULTS.md of commit 4343ea5, on the code before "
    "it) found the robust tracker at 93.8 % in the lidar blackout: `MOfNManagement` counted "
    "each empty frame of the blind lidar as a miss for every track in its coverage, so one "
    "or two radar misses deleted the target's track and a new one could not be confirmed "
    "until the lidar came back. With the manager of that commit (an empty frame counts as a "
    "miss for no track) the same suite, run then as a subclass, gave 99.7 %.")

#: What the first run of the long drive found, fixed since (a constant note, not regenerated).
LONG_HISTORY = (
    "History: the first run (RESULTS.md of commit 4343ea5, on the code before it) found "
    "tentative tracks that never died: outside every sensor's coverage their frames were "
    "never counted and `max_coast_s` applied to confirmed tracks only, so they lived on "
    "unreported with covariance eigenvalues growing to 1.4e9 over the hour (about 10 such "
    "tracks at a time). `MOfNManagement` now deletes a tentative track `max_coast_s` after "
    "its last hit; run then as a subclass over the same hour it kept every eigenvalue "
    "below 1.81.")


def pooled(df: pd.DataFrame) -> pd.DataFrame:
    """Both scenarios together: counts summed, MSEs weighted by frames, recovery worst."""
    out = []
    for (fault, config), g in df.groupby(["fault", "config"], sort=False):
        w = g["frames"].to_numpy(dtype=np.float64)
        row: dict[str, Any] = {"fault": fault, "config": config}
        for c in ("n_frames", "n_found", "nonfinite", "track_rows", "oosm_late",
                  "oosm_duplicate", "frames", "not_recovered"):
            row[c] = int(g[c].sum())
        row["availability"] = row["n_found"] / row["n_frames"] if row["n_frames"] else np.nan
        for c in [c for c in g.columns if c.startswith(("pos_", "vel_"))]:
            v = g[c].to_numpy(dtype=np.float64)
            ok = np.isfinite(v)
            row[c] = float(np.average(v[ok], weights=w[ok])) if ok.any() else np.nan
        row["recovery_median_s"] = nan_stat(np.nanmax, list(g["recovery_median_s"]))
        row["recovery_max_s"] = nan_stat(np.nanmax, list(g["recovery_max_s"]))
        out.append(row)
    return pd.DataFrame(out)




def _f(v: float, digits: int = 2) -> str:
    return "—" if not np.isfinite(v) else f"{v:.{digits}f}"


def _pct(v: float) -> str:
    return "—" if not np.isfinite(v) else f"{100 * v:.1f} %"


def _rec(r: Any) -> str:
    text = _f(r.recovery_max_s)
    return text + (f" (not recovered in {r.not_recovered} drives)" if r.not_recovered else "")


def fault_section(df: pd.DataFrame, command: str, elapsed_s: float,
                  repetitions: int) -> str:
    p = pooled(df)
    get = {(r.fault, r.config): r for r in p.itertuples()}
    faults = ["none", *[f.name for f in suite.faults()]]
    info = {f.name: f for f in suite.faults()}
    lines = [
        "## 1. Sensor, clock and transport faults",
        "",
        f"Drives: `highway` and `bend`, seed 0, {repetitions} repetitions each of 55 s "
        f"({int(p['frames'].max())} frames per tracker and fault at most, counting "
        f"duplicates); every fault starts {T0_S:.0f} s after the first frame. Trackers: "
        "**paper** (`tracker=paper`, default groups: a track is deleted at its first miss) "
        "and **robust** (`management=m_of_n association=gnn_gate_first "
        "gating=chi2_innovation`). **The 99 % availability target applies to robust.** "
        "Each fault is the shipped command-line option (`trackfw-run +faults=OPTION`, "
        "`conf/faults/OPTION.yaml`), built the same way.",
        "",
        "- *availability*: fused target found, over the fused frames (one per frame of any "
        "sensor) in which a healthy sensor's last frame found the target "
        "(`trackfw.evaluation.availability_when_seen`; raw nearest non-static match of "
        "`trackfw.evaluation`), in the fault window plus "
        f"{AVAIL_RECOVERY_S:.0f} s (the whole drive after {SETTLE_S:.0f} s for the faults "
        "that last it). Healthy: the other sensor for a sensor fault, either sensor "
        "otherwise.",
        "- *MSE*: fused position error `(x-x_gt)^2+(y-y_gt)^2`, m^2, over found frames; "
        f"*during* the fault (the 1 s after a clutter burst), *after*: the next "
        f"{AFTER_S:.0f} s; in brackets the fault-free drive in the same window.",
        f"- *recovery*: from the end of the fault to the first frame that starts "
        f"{RECOVERY_HOLD_S:.0f} s in which the fused target is as available as in the "
        "fault-free drive (at most one frame more without it) and its mean position error "
        f"is within max({RECOVERY_FACTOR:g} x, +{RECOVERY_MARGIN_M2} m^2) of the fault-free "
        "drive's over the same second; worst drive. *—*: not applicable (whole-drive "
        "faults).",
        "",
        "| fault (`+faults=`) | what trackfw does | availability paper / robust | pos. MSE during, "
        "paper / robust (fault-free) | pos. MSE after, paper / robust (fault-free) | "
        "recovery s, paper / robust | test |",
        "|---|---|---|---|---|---|---|",
    ]
    for name in faults:
        a, b = get[name, "paper"], get[name, "robust"]
        what = "—" if name == "none" else info[name].does
        if name != "none" and (a.oosm_late or a.oosm_duplicate):
            what += (f"; dropped: {a.oosm_late} late, {a.oosm_duplicate} duplicate "
                     f"of {a.frames + a.oosm_late + a.oosm_duplicate} frames")
        test = "—" if name == "none" else info[name].test
        mark = "" if b.availability >= TARGET else " **(< 99 %)**"
        label = name if name == "none" else f"{name} (`{info[name].option}`)"
        lines.append(
            f"| {label} | {what} | {_pct(a.availability)} / {_pct(b.availability)}{mark} | "
            f"{_f(a.pos_during)} / {_f(b.pos_during)} ({_f(a.pos_during_clean)} / "
            f"{_f(b.pos_during_clean)}) | {_f(a.pos_after)} / {_f(b.pos_after)} "
            f"({_f(a.pos_after_clean)} / {_f(b.pos_after_clean)}) | "
            f"{_rec(a)} / {_rec(b)} | {test} |")
    nonfinite = int(p["nonfinite"].sum())
    rows = int(p["track_rows"].sum())
    lines += [
        "",
        f"**NaN or infinite values in the output**: {nonfinite} in {rows} track rows "
        "(`x, y, vx, vy, var_*` of every tracker and fault).",
        "",
        "Velocity MSE, (m/s)^2, during / after (fault-free in brackets):",
        "",
        "| fault | paper | robust |",
        "|---|---|---|",
    ]
    for name in faults:
        cells = []
        for config in ("paper", "robust"):
            r = get[name, config]
            cells.append(f"{_f(r.vel_during)} ({_f(r.vel_during_clean)}) / {_f(r.vel_after)} "
                         f"({_f(r.vel_after_clean)})")
        lines.append(f"| {name} | {cells[0]} | {cells[1]} |")
    lines += [
        "",
        FAULT_HISTORY,
        "",
        "Per scenario: `faults.csv`. Position error against time for the first highway "
        "drive: `faults.png` (grey: the fault).",
        "",
        f"Fault suite: {elapsed_s / 60:.1f} min (`{command}`).",
        "",
    ]
    return "\n".join(lines)


LONG_PLACEHOLDER = ("## 2. One-hour drive\n\nNot run yet: `python experiments/reliability/"
                    "long_run.py`.\n")


def write_results(fault_md: str, long_md: str, directory: Path = HERE,
                  fault_s: float | None = None, long_s: float | None = None) -> Path:
    """RESULTS.md from its two sections; ``fault_s``, ``long_s``: the last runs' times."""
    times = [f"{label} {t / 60:.0f} min" for label, t in (("fault suite", fault_s),
                                                          ("long run", long_s)) if t]
    head = [
        "# Reliability: faults and a one-hour drive (issue 7, sections 1 and 2)",
        "",
        "Regenerate everything"
        + (f" (last runs: {', '.join(times)} on two shared cores)" if times else "") + ":",
        "",
        "    python experiments/reliability/run.py",
        "",
        "(`--skip-long-run`: the fault suite only; `--skip-faults`: the long run only; "
        "`python experiments/reliability/report.py`: this file again from faults.csv, "
        "faults_run.json and long_run.json, without running anything). The long run's "
        "search needs Optuna (`pip install -e '.[tune]'`).",
        "",
        f"Machine: {platform.machine()}, Python {platform.python_version()}.",
        "",
        "",
    ]
    out = directory / "RESULTS.md"
    out.write_text("\n".join(head) + fault_md + "\n" + long_md)
    return out


def _row(label: str, s: dict[str, Any]) -> str:
    return (f"| {label} | {s['nees_n']} | {s['nees_mean']:.1f} | {s['nees_median']:.2f} | "
            f"{100 * s['nees_in_band']:.1f} % | {100 * s['nees_below']:.1f} % / "
            f"{100 * s['nees_above']:.1f} % | {s['nees_window_mean_range'][0]:.1f} - "
            f"{s['nees_window_mean_range'][1]:.1f} | "
            f"{100 * s['nees_window_in_band_range'][0]:.0f} - "
            f"{100 * s['nees_window_in_band_range'][1]:.0f} % |")


def _cells(m: dict[str, Any]) -> dict[str, str]:
    return {
        "nonfinite": f"{m['nonfinite']}",
        "tracks": f"mean {m['tracks_mean']:.0f}, max {m['tracks_max']}; reported at most "
                  f"{m['reported_max']}",
        "eig": f"{m['eig_min']:.2e} to {m['eig_max']:.2e}",
        "time": f"mean {m['update_us_mean'] / 1e3:.2f} ms, 99th percentile "
                f"{m['update_us_p99'] / 1e3:.2f} ms, max {m['update_us_max'] / 1e3:.0f} ms",
        "trend": f"{m['update_us_first_window'] / 1e3:.2f} ms in the first minute, "
                 f"{m['update_us_last_window'] / 1e3:.2f} ms in the last (trend "
                 f"{m['update_us_slope_per_min']:+.1f} us per minute)",
        "cpu": f"mean {m['cpu_us_mean'] / 1e3:.2f} ms; {m['cpu_us_first_window'] / 1e3:.2f} "
               f"ms in the first minute, {m['cpu_us_last_window'] / 1e3:.2f} ms in the last "
               f"(trend {m['cpu_us_slope_per_min']:+.1f} us per minute)",
        "rss": f"{m['rss_first_mb']:.0f} MB after 1000 frames, {m['rss_last_mb']:.0f} MB at "
               f"the end, max {m['rss_max_mb']:.0f} MB",
        "state": f"max {m['state_kb_max']:.0f} kB, {m['state_kb_last']:.0f} kB at the end",
        "availability": f"{100 * m['availability']:.2f} %",
        "nees": f"mean {m['nees_mean']:.1f}, {100 * m['nees_in_band']:.1f} % in the band",
    }


def section(data: dict[str, Any]) -> str:
    """The long-run section of RESULTS.md, from ``long_run.json``."""
    m, w, c = data["main"], data["white"], data["consistent"]
    trials, search = data["trials"], data["search"]
    chosen = next(row for row in trials if row["chosen"])
    shown = sorted(trials, key=lambda row: row["objective"])[:SHOWN_TRIALS]
    which = (f"The {len(shown)} best of the {len(trials)} trials by the objective"
             if len(shown) < len(trials) else f"The {len(trials)} trials, best first")
    if all(row["trial"] != 0 for row in shown):
        shown.append(next(row for row in trials if row["trial"] == 0))
        which += ", and the first"
    space = ", ".join(f"{name[0]} in [{lo:g}, {hi:g}]"
                      for name, (lo, hi) in search["space"].items())
    consistent = (c["nees_in_band"] >= IN_BAND_TARGET
                  and abs(c["nees_mean"] - 4.0) <= MEAN_TOLERANCE * 4.0)
    verdict = "inside" if consistent else "**not** inside"
    objects = ", ".join(f"{v:.0f} per {k} frame" for k, v in m["objects_per_frame"].items())

    def noise(d: dict[str, Any]) -> str:
        return "; ".join(f"{k}: [{', '.join(f'{x:.3f}' for x in v)}]"
                         for k, v in d["noise"].items())

    a = _cells(m)
    names = {
        "nonfinite": "NaN or infinite values in any track's `x` or `P`",
        "tracks": "live tracks (tentative included)",
        "eig": "eigenvalues of every live track's `P`, every frame (m^2, (m/s)^2)",
        "time": "`Tracker.update` per frame",
        "trend": "per-frame wall-clock time, per-minute mean",
        "cpu": "per-frame CPU time of the thread (`time.thread_time`, less sensitive to the "
               "load of the shared machine)",
        "rss": "resident memory of the process (the recording included)",
        "state": "tracker state (the track table's arrays)",
        "availability": "fused target available (frames with ground truth)",
        "nees": "NEES of the fused target",
    }
    cells = [(names[k], a[k]) for k in names]
    cells.append(("NEES of the fused target, consistent tracker (below)",
                  _cells(c)["nees"]))
    lines = [
        "## 2. One-hour drive",
        "",
        f"`python experiments/reliability/long_run.py` (tracking: {m['elapsed_s'] / 60:.0f} "
        f"min for the hour, {w['elapsed_s'] / 60:.0f} min for the white-noise drive and "
        f"its two trackers in lockstep). `highway`, seed 0, {m['duration_s']:.0f} s, "
        f"{m['frames']} frames, {m['detections']} detections; traffic "
        f"`{json.dumps(TRAFFIC['traffic'])}`: {objects} on average (simulated objects "
        "seen; clutter and ghosts not counted). Tracker: robust (`management=m_of_n "
        "association=gnn_gate_first gating=chi2_innovation`, CV with the paper's `P_S`), "
        "`N_S` matched to the simulation (each raw sensor's MSE on a "
        f"{CALIBRATION_S / 60:.0f}-minute calibration drive, seed 1; x, y, vx, vy): "
        f"{noise(m)}.",
        "",
        "| quantity | result |",
        "|---|---|",
        *(f"| {name} | {value} |" for name, value in cells),
        "",
        LONG_HISTORY,
        "",
        "NEES of the fused target against chi-square(4) (95 % band "
        f"[{BAND[0]:.3f}, {BAND[1]:.2f}], mean 4), per-minute windows:",
        "",
        "| drive | samples | mean | median | in the 95 % band | below / above | per-minute "
        "mean, range | per-minute in band, range |",
        "|---|---|---|---|---|---|---|---|",
        _row(f"realistic errors, {m['duration_s'] / 60:.0f} min, `N_S` = MSE", m),
        _row(f"realistic errors, {m['duration_s'] / 60:.0f} min, consistent tracker", c),
        _row(f"white errors (seed 2), {w['duration_s'] / 60:.0f} min", w),
        _row(f"white errors, `P_S` x {Q_SCALE:g}", data["white_q"]),
        "",
        "Reading. The realistic errors are not white noise: the lidar's reference point "
        "is biased toward the sensor (0.2 of the half-length of the car, about 0.45 m) and "
        "wanders over the box with a 1.5 s correlation time, the lidar's velocities are "
        "held between the updates of its own tracker and jump at each, the radar's "
        "reflection glints over the outline and its velocity errors drift with a 1 s "
        "correlation time. The Kalman filter averages successive detections as if their "
        "errors were independent, so its covariance shrinks faster than the actual error: "
        f"NEES mean {m['nees_mean']:.1f} (4 expected), {100 * m['nees_above']:.0f} % of the "
        "frames above the band. Matching `N_S` to the raw MSE (what this run does) "
        "gives the right variance but not the correlation; a consistent filter would need "
        "the correlated part in the model (a bias or coloured-noise state) or an `N_S` "
        "inflated well beyond the MSE. With white errors of the same size the filter is "
        "on the "
        f"other side, conservative (mean {w['nees_mean']:.1f}, "
        f"{100 * w['nees_below']:.0f} % below the band): the paper's `P_S`, added at every "
        "frame of either sensor (40 times a second), is more process noise than the "
        f"target's motion needs; with `P_S` x {Q_SCALE:g} the NEES is "
        f"{data['white_q']['nees_mean']:.1f} with {100 * data['white_q']['nees_in_band']:.0f}"
        " % in the band.",
        "",
        f"White-noise drive: `N_S` {noise(w)}.",
        "",
        "### The consistent tracker",
        "",
        "What makes the filter consistent with the realistic errors, without a bias or "
        "coloured-noise state: an `N_S` inflated beyond the MSE, as many times as the "
        "correlated errors' effective repetition (how many successive detections share "
        "one error). Searched on the realistic calibration drive (seed "
        f"{search['calibration_seed']}, {search['calibration_s'] / 60:.0f} min, the same "
        "traffic; never the hour): `N_S` = r x MSE and `P_S` x q, log-uniform with "
        f"{space}, by an Optuna study ({search['sampler']}, seed {search['seed']}, "
        f"{search['n_trials']} trials, each one pass over the drive; "
        f"{search['elapsed_s'] / 60:.0f} min) minimising `{search['objective']}` of the "
        "fused target, i.e. the mean NEES nearest to 4 in ratio. Its first trial is r = "
        f"{search['start']['r_scale']:g}, q = {search['start']['q_scale']:g}, the point "
        "the hand-written grid it replaced chose, so the search cannot end worse. The best "
        "trial then runs the hour (seed 0, a different drive) in lockstep with the matched "
        "tracker.",
        "",
        f"{which}; every trial: `long_run_trials.csv`.",
        "",
        "| trial | r (`N_S` = r x MSE) | q (`P_S` x q) | NEES mean | \\|ln(NEES mean / 4)\\| "
        "| in the 95 % band | target position MSE, m^2 | target velocity MSE, (m/s)^2 | "
        "chosen |",
        "|---|---|---|---|---|---|---|---|---|",
        *(f"| {row['trial']} | {row['r_scale']:.3g} | {row['q_scale']:.3g} | "
          f"{row['nees_mean']:.3f} | {row['objective']:.4f} | "
          f"{100 * row['nees_in_band']:.1f} % | {row['pos_mse']:.3f} | {row['vel_mse']:.3f} | "
          f"{'yes' if row['chosen'] else ''} |" for row in shown),
        "",
        f"Over the hour the consistent tracker (r = {chosen['r_scale']:.3g}, q = "
        f"{chosen['q_scale']:.3g}, trial {chosen['trial']}) has NEES mean {c['nees_mean']:.2f} and "
        f"{100 * c['nees_in_band']:.1f} % of the frames in the 95 % band: {verdict} the "
        f"band by this experiment's criterion (at least {100 * IN_BAND_TARGET:.0f} % of the "
        f"frames and the mean within 4 +- {100 * MEAN_TOLERANCE:.0f} %; 95 % is the "
        "expectation for a consistent filter, and the white-noise drive's trackers above "
        f"reach {100 * w['nees_in_band']:.0f} and {100 * data['white_q']['nees_in_band']:.0f} "
        "%; with the biased, correlated errors no trial of the search passes "
        f"{100 * max(row['nees_in_band'] for row in trials):.1f} % on the calibration "
        "drive; per-minute windows "
        f"{100 * c['nees_window_in_band_range'][0]:.0f} - "
        f"{100 * c['nees_window_in_band_range'][1]:.0f} %, per-minute mean "
        f"{c['nees_window_mean_range'][0]:.1f} - {c['nees_window_mean_range'][1]:.1f}). "
        "Accuracy over the hour: target position MSE "
        f"{c['pos_mse']:.3f} m^2 against {m['pos_mse']:.3f} for the matched tracker, "
        f"velocity {c['vel_mse']:.3f} against {m['vel_mse']:.3f} (m/s)^2; availability "
        f"{100 * c['availability']:.2f} %; NaN or infinite values: {c['nonfinite']}; "
        f"eigenvalues of `P` {c['eig_min']:.2e} to {c['eig_max']:.2e}. N_S: {noise(c)}.",
        "",
        "`long_run.png`: per-minute per-frame time, memory, live tracks, covariance "
        "eigenvalues and NEES over the hour; `long_run.csv`: the per-minute table.",
        "",
    ]
    return "\n".join(lines)


def main(directory: Path = HERE) -> Path:
    """RESULTS.md of ``directory`` from its faults.csv, faults_run.json and long_run.json."""
    require(directory, ("faults.csv", "faults_run.json"), "python experiments/reliability/run.py")
    run = json.loads((directory / "faults_run.json").read_text())
    fault_md = fault_section(pd.read_csv(directory / "faults.csv"), run["command"],
                             run["elapsed_s"], run["repetitions"])
    summary = directory / "long_run.json"
    data = json.loads(summary.read_text()) if summary.exists() else None
    long_md = section(data) if data else LONG_PLACEHOLDER
    out = write_results(fault_md, long_md, directory, run["elapsed_s"],
                        data.get("elapsed_s") if data else None)
    print(f"wrote {out}")
    return out


if __name__ == "__main__":
    from experiments.tables import no_arguments
    no_arguments(__doc__)
    main()
