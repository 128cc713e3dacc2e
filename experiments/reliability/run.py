"""Reliability of trackfw under sensor, clock and transport faults (issue 7, section 1),
and the one-hour drive (section 2, ``long_run.py``).

Regenerate ``RESULTS.md``, ``faults.csv``, ``faults.png`` (and the long run's files)::

    python experiments/reliability/run.py

(the fault suite, 73 min on two loaded cores in its last run, then ``long_run.py``,
44 min; ``--skip-faults``: the long run only, keeping ``faults.csv``).
``--skip-long-run`` reruns the fault suite only and keeps ``long_run.json``;
``--repetitions 1`` is a quick check. This script computes (``faults.csv``,
``faults_run.json``, ``faults.png``; ``long_run.py``'s files); ``report.py``, which it calls
at the end, writes ``RESULTS.md`` from those files alone.

Every fault of ``suite.faults()`` is injected with :mod:`trackfw.faults` into the simulated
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

import sys as _sys
from pathlib import Path as _Path

if __package__ in (None, ""):     # run as a file: the repository's experiments package
    _sys.path.insert(0, str(_Path(__file__).resolve().parents[2]))

import argparse
import json
import logging
import shlex
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from experiments.reliability import long_run, report
from experiments.reliability.suite import (
    AFTER_S,
    AVAIL_RECOVERY_S,
    CONFIGS,
    RECOVERY_FACTOR,
    RECOVERY_HOLD_S,
    RECOVERY_MARGIN_M2,
    SCENARIOS,
    SETTLE_S,
    T0_S,
    Fault,
    faults,
    nan_stat,
    shipped,
)
from trackfw.cli.compose import compose

HERE = Path(__file__).resolve().parent
TRACKED = ("x", "y", "vx", "vy", "var_x", "var_y", "var_vx", "var_vy")

log = logging.getLogger("reliability")


# --------------------------------------------------------------------------- trackers


def trackers() -> dict[str, Any]:
    from trackfw.builder import build_tracker

    return {name: build_tracker(compose(ov).tracker) for name, ov in CONFIGS.items()}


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
        "recovery_median_s": nan_stat(np.nanmedian, rec_s),
        "recovery_max_s": nan_stat(np.nanmax, rec_s),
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
        for k, fault in enumerate(faults()):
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
        fault = next(f for f in faults() if f.name == name)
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


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--repetitions", type=int, default=4)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--skip-long-run", action="store_true",
                        help="keep the long run's long_run.json")
    parser.add_argument("--skip-faults", action="store_true",
                        help="keep the fault suite's faults.csv and faults_run.json")
    args = parser.parse_args(argv)
    logging.basicConfig(level=logging.INFO, format="%(asctime)s %(message)s")
    logging.getLogger("trackfw.pipeline").setLevel(logging.ERROR)
    command = "python experiments/reliability/run.py " + shlex.join(argv or sys.argv[1:])
    if not args.skip_faults:
        start = time.perf_counter()
        df, curves = run_suite(args.repetitions, args.seed)
        df.to_csv(HERE / "faults.csv", index=False, float_format="%.6g")
        figure(curves, HERE / "faults.png")
        run = {"command": command.strip(), "elapsed_s": time.perf_counter() - start,
               "repetitions": args.repetitions}
        (HERE / "faults_run.json").write_text(json.dumps(run, indent=1) + "\n")
    if not args.skip_long_run:
        long_run.main(["--no-report"])
    report.main(HERE)
    return 0


if __name__ == "__main__":
    sys.exit(main())
