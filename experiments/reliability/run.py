"""Reliability of trackfw under sensor, clock and transport faults (issue 7, section 1),
and the one-hour drive (section 2, ``long_run.py``).

Regenerate ``RESULTS.md``, ``faults.csv``, ``faults.png`` (and the long run's files)::

    python experiments/reliability/run.py

(the fault suite, about 15 min on two shared cores, then ``long_run.py``, about 25 min).
``--skip-long-run`` reruns the fault suite only and keeps the long-run section from
``long_run.json``; ``--repetitions 1`` is a quick check.

Every fault of ``FAULTS`` is injected with :mod:`trackfw.faults` into the simulated
drives of ``highway`` and ``bend`` (seed 0, ``--repetitions`` each, 55 s), 20 s after
the first frame, and the drives are tracked by ``trackfw.pipeline.track_and_score``
exactly as ``trackfw-run`` does, with two trackers:

``paper``
    ``tracker=paper`` with the default groups (a track is deleted at its first miss).
``robust``
    ``management=m_of_n association=gnn_gate_first gating=chi2_innovation``; the 99 %
    availability target applies to this one.

Measured per fault (pooled over the drives of both scenarios): the availability of the
fused target in the frames in which a healthy sensor sees it
(:func:`trackfw.evaluation.availability_when_seen`), the fused MSE of position
(``(x - x_gt)^2 + (y - y_gt)^2``, m^2) and velocity during and after the fault next to
the fault-free drive's in the same windows, the recovery time, and any NaN or infinite
value in the output.
"""

from __future__ import annotations

import argparse
import json
import logging
import platform
import shlex
import sys
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

HERE = Path(__file__).resolve().parent
SCENARIOS = ("highway", "bend")
T0_S = 20.0            # fault start, s after the first frame
SETTLE_S = 5.0         # frames before this (s after the first) are not scored
AFTER_S = 10.0         # length of the "after" window, s
AVAIL_RECOVERY_S = 5.0  # availability window: the fault plus this, s
RECOVERY_HOLD_S = 1.0  # recovered: 1 s as available as fault-free (+1 frame) and ...
RECOVERY_FACTOR = 2.0  # ... its mean position error within 2x the fault-free drive's (+0.25 m^2)
RECOVERY_MARGIN_M2 = 0.25
TARGET = 0.99
#: What the first run of this suite found, fixed since (a constant note, not regenerated).
HISTORY = (
    "History: the first run of this suite (RESULTS.md of commit 4343ea5, on the code before "
    "it) found the robust tracker at 93.8 % in the lidar blackout: `MOfNManagement` counted "
    "each empty frame of the blind lidar as a miss for every track in its coverage, so one "
    "or two radar misses deleted the target's track and a new one could not be confirmed "
    "until the lidar came back. With the manager of that commit (an empty frame counts as a "
    "miss for no track) the same suite, run then as a subclass, gave 99.7 %.")
TRACKED = ("x", "y", "vx", "vy", "var_x", "var_y", "var_vx", "var_vy")
CONFIGS = {
    "paper": [],
    "robust": ["management=m_of_n", "association=gnn_gate_first", "gating=chi2_innovation"],
}

log = logging.getLogger("reliability")


# --------------------------------------------------------------------------- the faults


@dataclass(frozen=True)
class Fault:
    """One fault of the suite.

    ``option`` names the shipped fault (``conf/faults/OPTION.yaml``, the one
    ``trackfw-run +faults=OPTION`` injects), built by :func:`shipped`; ``duration_s`` is
    None for a fault that lasts the whole drive (scored from ``SETTLE_S``, no recovery).
    """

    name: str
    does: str
    test: str
    option: str                        # conf/faults/OPTION.yaml: `trackfw-run +faults=OPTION`
    healthy: tuple[str, ...] = ("lidar", "radar")
    duration_s: float | None = None
    oosm: dict[str, Any] | None = None
    during_s: float | None = None      # length of the "during" window when not duration_s


def shipped(option: str) -> Any:
    """``conf/faults/OPTION.yaml`` built into its component (a RecordingFault or a
    TransportFault), as ``trackfw-run +faults=OPTION`` builds it."""
    import yaml

    from trackfw import CONF_DIR
    from trackfw.faults import from_config

    node = yaml.safe_load((Path(CONF_DIR) / "faults" / f"{option}.yaml").read_text())
    fault = from_config({option: node})[option]
    start = getattr(fault, "start_s", getattr(fault, "at_s", T0_S))
    if start != T0_S:
        raise ValueError(f"conf/faults/{option}.yaml starts at {start} s, the suite at {T0_S}")
    return fault


def _faults() -> list[Fault]:
    def test(case: str) -> str:
        return f"`test_faults.py::test_robust_configuration_keeps_the_target_available[{case}]`"

    fin = "test_faults.py::test_tracker_output_is_finite_under_every_fault"
    return [
        Fault("radar blackout 10 s",
              "radar frames arrive empty; paper: every empty radar frame empties the track "
              "list (an unassociated track is deleted, in view or not) and the next lidar "
              "frame starts it again from its detections; robust: an empty frame is a miss "
              "for no track, and lidar hits keep the target's track confirmed",
              f"{test('radar blackout 10 s')}, `{fin}`", healthy=("lidar",),
              duration_s=10.0, option="radar_blackout"),
        Fault("lidar blackout 5 s",
              "lidar frames arrive empty; paper: as above, each empty lidar frame empties "
              "the list; robust: a frame without any detection counts as a miss for no "
              "track (M-of-N), so the radar alone keeps the target's track confirmed",
              f"{test('lidar blackout 5 s')}, `{fin}`", healthy=("radar",),
              duration_s=5.0, option="lidar_blackout"),
        Fault("CAN odometry missing 2 s",
              "the last speed and yaw rate before the gap are held (format rule) for the ego "
              "compensation and the velocity conversion",
              f"{test('odometry gap 2 s')}, `{fin}`", duration_s=2.0, option="odometry_gap"),
        Fault("radar clock +50 ms",
              "nothing detects it: the radar's measurements are taken as 50 ms later than "
              "they are (a position error of 50 ms of relative motion)",
              f"{test('radar clock +50 ms')}, `{fin}`", healthy=("lidar",),
              option="radar_clock"),
        Fault("lidar clock +50 ms",
              "as for the radar, on the lidar",
              f"{test('lidar clock +50 ms')}, `{fin}`", healthy=("radar",),
              option="lidar_clock"),
        Fault("10 % of frames duplicated",
              "the sequencer drops exact duplicates (same sensor, frame, t) with a count; "
              "the tracks are updated once",
              "`test_faults.py::test_a_duplicated_frame_does_not_update_the_tracks_twice`, "
              f"{test('duplicated frames 10 %')}", option="duplicates"),
        Fault("out of sequence (20 % of frames up to 200 ms late), policy drop",
              "`data.oosm.policy=drop`: a frame older than the last one processed is "
              "dropped, with a count",
              "`test_faults.py::test_drop_policy_counts_every_frame_older_than_the_last_one`, "
              f"{test('out of sequence, drop')}",
              option="out_of_sequence", oosm={"policy": "drop"}),
        Fault("out of sequence (20 % of frames up to 200 ms late), policy reorder 0.1 s",
              "`data.oosm.policy=reorder latency_s=0.1`: frames wait 0.1 s and are released "
              "in time order; later ones are dropped, with a count",
              "`test_faults.py::test_reorder_policy_restores_time_order_within_its_window`, "
              f"{test('out of sequence, reorder 0.1 s')}",
              option="out_of_sequence", oosm={"policy": "reorder", "latency_s": 0.1}),
        Fault("out of sequence (20 % of frames up to 200 ms late), policy reorder 0.25 s",
              "as above with a window longer than the largest delay: nothing is dropped, "
              "the output lags by 0.25 s",
              "`test_faults.py::test_reorder_policy_restores_time_order_within_its_window`",
              option="out_of_sequence", oosm={"policy": "reorder", "latency_s": 0.25}),
        Fault("500 clutter objects in one lidar frame",
              "every clutter object is a new track (paper: reported at once, deleted at the "
              "next frame; robust: tentative, never reported); the Hungarian assignment "
              "takes the 500 columns",
              f"{test('500 clutter objects, lidar')}, `{fin}`", during_s=1.0,
              option="lidar_clutter"),
        Fault("500 clutter objects in one radar frame",
              "as for the lidar, 500 objects in the radar's 56 degree cone",
              f"{test('500 clutter objects, radar')}, `{fin}`", during_s=1.0,
              option="radar_clutter"),
    ]


# --------------------------------------------------------------------------- trackers


def _compose(overrides: list[str]) -> Any:
    from hydra import compose, initialize_config_dir

    from trackfw import CONF_DIR
    from trackfw.cli.simulate import register_configs

    register_configs()
    with initialize_config_dir(config_dir=CONF_DIR, version_base=None):
        return compose(config_name="config", overrides=overrides)


def trackers() -> dict[str, Any]:
    from trackfw.config import build_tracker

    return {name: build_tracker(_compose(ov).tracker) for name, ov in CONFIGS.items()}


# --------------------------------------------------------------------------- scoring


def _fused(per_frame: pd.DataFrame) -> pd.DataFrame:
    f = per_frame[per_frame["source"] == "fusion"].copy()
    f["e_pos"] = (f["x"] - f["gt_x"]) ** 2 + (f["y"] - f["gt_y"]) ** 2
    f["e_vel"] = (f["vx"] - f["gt_vx"]) ** 2 + (f["vy"] - f["gt_vy"]) ** 2
    return f


def _mse(f: pd.DataFrame, lo: float, hi: float, column: str) -> float:
    sel = f["found"] & (f["t_rel"] >= lo) & (f["t_rel"] < hi) & np.isfinite(f[column])
    return float(f.loc[sel, column].mean()) if sel.any() else float("nan")


def recovery_s(f: pd.DataFrame, clean: pd.DataFrame, t_end: float) -> float:
    """Time from ``t_end`` to the first fused frame that starts ``RECOVERY_HOLD_S`` in
    which the target is as available as in the fault-free drive (at most one more frame
    without it) and its mean position error is within
    ``max(RECOVERY_FACTOR x, + RECOVERY_MARGIN_M2)`` of the fault-free drive's over the
    same interval; NaN if that never happens."""
    g = f[f["t_rel"] >= t_end].sort_values("t_rel")
    t = g["t_rel"].to_numpy()
    if t.size == 0:
        return float("nan")

    def sums(df: pd.DataFrame) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """Misses, found frames and summed error of ``df`` over each [t_i, t_i + hold]."""
        df = df.sort_values("t_rel")
        tt = df["t_rel"].to_numpy()
        found = df["found"].to_numpy(dtype=bool)
        e = np.where(found, df["e_pos"].to_numpy(dtype=np.float64), 0.0)
        c_miss, c_hit = np.r_[0, np.cumsum(~found)], np.r_[0, np.cumsum(found)]
        c_e = np.r_[0.0, np.cumsum(e)]
        a = np.searchsorted(tt, t, side="left")
        b = np.searchsorted(tt, t + RECOVERY_HOLD_S, side="right")
        return c_miss[b] - c_miss[a], c_hit[b] - c_hit[a], c_e[b] - c_e[a], b - a

    miss, hit, err, _ = sums(g)
    miss_c, hit_c, err_c, n_c = sums(clean)
    with np.errstate(invalid="ignore", divide="ignore"):
        mean_e, ref = err / hit, err_c / hit_c
    threshold = np.nan_to_num(np.maximum(RECOVERY_FACTOR * ref, ref + RECOVERY_MARGIN_M2),
                              nan=np.inf)
    complete = (t + RECOVERY_HOLD_S <= t[-1]) & (n_c > 0)
    ok = complete & (miss <= miss_c + 1) & (hit > 0) & (mean_e <= threshold)
    hits = np.flatnonzero(ok)
    return float(t[hits[0]] - t_end) if hits.size else float("nan")


def _nan_stat(fn: Callable[[Any], Any], values: list[float]) -> float:
    v = np.asarray(values, dtype=np.float64)
    return float(fn(v)) if np.isfinite(v).any() else float("nan")


def score(fault: Fault | None, result: Any, clean: Any, recordings: list[Any]) -> dict[str, Any]:
    """The numbers of one fault under one tracker, pooled over the drives."""
    from trackfw.evaluation import availability_when_seen

    start = {r.name: float(r.frames["t"].min()) for r in recordings}
    f = _fused(result.per_frame)
    c = _fused(clean.per_frame)
    for df in (f, c):
        df["t_rel"] = df["t"] - df["run"].map(start)
    whole = fault is None or (fault.duration_s is None and fault.during_s is None)
    if whole:
        during = avail = (SETTLE_S, np.inf)
        after = None
        t_end = None
    else:
        assert fault is not None
        length = fault.duration_s if fault.duration_s is not None else fault.during_s
        assert length is not None
        t_end = T0_S + (fault.duration_s or 0.0)
        during = (T0_S, T0_S + length)
        after = (T0_S + length, T0_S + length + AFTER_S)
        avail = (T0_S, t_end + AVAIL_RECOVERY_S)
    healthy = fault.healthy if fault is not None else ("lidar", "radar")
    n, k = 0, 0
    for run, s in start.items():
        pf = result.per_frame[result.per_frame["run"] == run]
        dn, dk = availability_when_seen(pf, healthy, s + avail[0], s + avail[1])
        n, k = n + dn, k + dk
    rec_s = []
    if t_end is not None:
        for run in start:
            rec_s.append(recovery_s(f[f["run"] == run], c[c["run"] == run], t_end))
    values = result.tracks[list(TRACKED)].to_numpy(dtype=np.float64)
    counts = list(result.oosm.values())
    row: dict[str, Any] = {
        "n_frames": n, "n_found": k, "availability": k / n if n else float("nan"),
        "pos_during": _mse(f, *during, "e_pos"), "pos_during_clean": _mse(c, *during, "e_pos"),
        "vel_during": _mse(f, *during, "e_vel"), "vel_during_clean": _mse(c, *during, "e_vel"),
        "pos_after": _mse(f, *after, "e_pos") if after else float("nan"),
        "pos_after_clean": _mse(c, *after, "e_pos") if after else float("nan"),
        "vel_after": _mse(f, *after, "e_vel") if after else float("nan"),
        "vel_after_clean": _mse(c, *after, "e_vel") if after else float("nan"),
        "recovery_median_s": _nan_stat(np.nanmedian, rec_s),
        "recovery_max_s": _nan_stat(np.nanmax, rec_s),
        "not_recovered": int(np.sum(np.isnan(rec_s))),
        "nonfinite": int((~np.isfinite(values)).sum()),
        "track_rows": len(values),
        "oosm_late": sum(x.late for x in counts),
        "oosm_duplicate": sum(x.duplicate for x in counts),
        "frames": sum(result.frames.values()),
    }
    return row


# --------------------------------------------------------------------------- the suite


def run_suite(repetitions: int, seed: int) -> tuple[pd.DataFrame, dict[str, Any]]:
    from trackfw.evaluation import EvaluationConfig
    from trackfw.faults import RecordingFault, TransportFault
    from trackfw.pipeline import track_and_score
    from trackfw.sequencing import OosmConfig
    from trackfw.simulate import load_scenario, simulate

    trs = trackers()
    rows = []
    curves: dict[str, Any] = {}
    for scenario in SCENARIOS:
        recs = simulate(load_scenario(scenario, {"repetitions": repetitions}), seed)
        clean = {name: track_and_score(tr, recs, scenario, EvaluationConfig())
                 for name, tr in trs.items()}
        for name in trs:
            rows.append({"scenario": scenario, "fault": "none", "config": name,
                         **score(None, clean[name], clean[name], recs)})
        for k, fault in enumerate(_faults()):
            t_start = time.perf_counter()
            for name, tr in trs.items():
                rng = np.random.default_rng([seed, k, 0])
                comp = shipped(fault.option)
                faulted = [comp.apply(r, np.random.default_rng([seed, k, i]))
                           if isinstance(comp, RecordingFault) else r
                           for i, r in enumerate(recs)]
                transport = ((lambda fr, c=comp, g=rng: c.apply(fr, g))
                             if isinstance(comp, TransportFault) else None)
                res = track_and_score(tr, faulted, scenario, EvaluationConfig(),
                                      oosm=OosmConfig(**(fault.oosm or {})),
                                      transport=transport)
                rows.append({"scenario": scenario, "fault": fault.name, "config": name,
                             **score(fault, res, clean[name], faulted)})
                if scenario == "highway" and (fault.duration_s or fault.during_s):
                    first = faulted[0].name
                    g = _fused(res.per_frame[res.per_frame["run"] == first])
                    g["t_rel"] = g["t"] - float(faulted[0].frames["t"].min())
                    curves.setdefault(fault.name, {})[name] = g[["t_rel", "found", "e_pos"]]
            log.info("%s / %s: %.0f s", scenario, fault.name, time.perf_counter() - t_start)
    return pd.DataFrame(rows), curves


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
        row["recovery_median_s"] = _nan_stat(np.nanmax, list(g["recovery_median_s"]))
        row["recovery_max_s"] = _nan_stat(np.nanmax, list(g["recovery_max_s"]))
        out.append(row)
    return pd.DataFrame(out)


# --------------------------------------------------------------------------- report


def _f(v: float, digits: int = 2) -> str:
    return "—" if not np.isfinite(v) else f"{v:.{digits}f}"


def _pct(v: float) -> str:
    return "—" if not np.isfinite(v) else f"{100 * v:.1f} %"


def _rec(r: Any) -> str:
    text = _f(r.recovery_max_s)
    return text + (f" (not recovered in {r.not_recovered} drives)" if r.not_recovered else "")


def figure(curves: dict[str, Any], path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    names = list(curves)
    fig, axes = plt.subplots(len(names), 1, figsize=(9, 2.2 * len(names)), sharex=True)
    colors = {"paper": "tab:red", "robust": "tab:blue"}
    for ax, name in zip(np.atleast_1d(axes), names, strict=True):
        for config, g in curves[name].items():
            e = np.sqrt(g["e_pos"].to_numpy())
            ax.plot(g["t_rel"], np.where(g["found"], e, np.nan), lw=0.8,
                    color=colors.get(config, "k"), label=config)
            lost = g["t_rel"][~g["found"].to_numpy(dtype=bool)]
            ax.plot(lost, np.full(lost.size, -0.2 - 0.2 * list(colors).index(config)), "|",
                    color=colors.get(config, "k"), ms=4)
        fault = next(f for f in _faults() if f.name == name)
        length = fault.duration_s or fault.during_s or 0.0
        ax.axvspan(T0_S, T0_S + length, color="0.85", zorder=0)
        ax.set_ylabel("pos. error, m")
        ax.set_title(name + " (highway-00; ticks below 0: target not found)", fontsize=9)
        ax.set_ylim(-0.9, 3.0)
    np.atleast_1d(axes)[0].legend(fontsize=8, loc="upper right")
    np.atleast_1d(axes)[-1].set_xlabel("time after the first frame, s")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def fault_section(df: pd.DataFrame, command: str, elapsed_s: float,
                  repetitions: int) -> str:
    p = pooled(df)
    get = {(r.fault, r.config): r for r in p.itertuples()}
    faults = ["none", *[f.name for f in _faults()]]
    info = {f.name: f for f in _faults()}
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
        HISTORY,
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


def write_results(fault_md: str, long_md: str) -> None:
    head = [
        "# Reliability: faults and a one-hour drive (issue 7, sections 1 and 2)",
        "",
        "Regenerate everything (fault suite about 15 min, long run about 25 min on two "
        "shared cores):",
        "",
        "    python experiments/reliability/run.py",
        "",
        f"Machine: {platform.machine()}, Python {platform.python_version()}.",
        "",
        "",
    ]
    (HERE / "RESULTS.md").write_text("\n".join(head) + fault_md + "\n" + long_md)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--repetitions", type=int, default=4)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--skip-long-run", action="store_true",
                        help="keep the long-run section from long_run.json")
    parser.add_argument("--skip-faults", action="store_true",
                        help="keep the fault section from faults.md")
    args = parser.parse_args(argv)
    logging.basicConfig(level=logging.INFO, format="%(asctime)s %(message)s")
    logging.getLogger("trackfw.pipeline").setLevel(logging.ERROR)
    command = "python experiments/reliability/run.py " + shlex.join(argv or sys.argv[1:])
    if args.skip_faults:
        fault_md = (HERE / "faults.md").read_text()
    else:
        start = time.perf_counter()
        df, curves = run_suite(args.repetitions, args.seed)
        df.to_csv(HERE / "faults.csv", index=False, float_format="%.6g")
        figure(curves, HERE / "faults.png")
        fault_md = fault_section(df, command.strip(), time.perf_counter() - start,
                                 args.repetitions)
        (HERE / "faults.md").write_text(fault_md)
    if not args.skip_long_run:
        sys.path.insert(0, str(HERE))
        import long_run

        long_run.main([])
    summary = HERE / "long_run.json"
    if summary.exists():
        sys.path.insert(0, str(HERE))
        import long_run

        long_md = long_run.section(json.loads(summary.read_text()))
    else:
        long_md = LONG_PLACEHOLDER
    write_results(fault_md, long_md)
    print(f"wrote {HERE / 'RESULTS.md'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
