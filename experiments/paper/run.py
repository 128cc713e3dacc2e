"""Reproduce the experiment of Hajri & Rahal (Tables I and II, the figures of section IV).

    python experiments/paper/run.py                   # writes RESULTS.md and figures/ here
    python experiments/paper/run.py --check-seeds 1 2 --no-variants

For each scenario (``highway``, ``bend``: 7 repetitions each, seed 0) it runs exactly what
``trackfw-run scenario=NAME`` runs -- the same composed Hydra config (conf/config.yaml:
the reference tracker ``tracker=paper`` with its calibrated noise matrices), the same
simulator, the same scoring -- and writes ``RESULTS.md`` with:

1. the raw Radar and Lidar MSE against the paper's, with the ratio (the simulator's
   calibration target: within +-35 %), for seed 0 and for the check seeds;
2. Tables I and II: Radar / Lidar / Fusion MSE on x, y, vx, vy, the paper's alongside;
3. availability and longest outage of each source;
4. whether Fusion lands between Radar and Lidar and stays available when a sensor drops
   out, and the numbers that explain what the reference tracker does (track births,
   association and management variants run with the framework's own components);
5. the noise matrices: the calibration drive re-estimated and compared with
   conf/tracker/paper.yaml.

Figures (``figures/``): per scenario, the paper's four panels for the first repetition
(``plot_components``; offsets as in the paper) and the ego trajectory
(``plot_ego_trajectory``).
"""

from __future__ import annotations

import sys as _sys
from pathlib import Path as _Path

if __package__ in (None, ""):     # run as a file: the repository's experiments package
    _sys.path.insert(0, str(_Path(__file__).resolve().parents[2]))

import argparse
import json
import shlex
import sys
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
import yaml

from experiments.paper import report
from trackfw.cli.compose import compose

ROOT = Path(__file__).resolve().parents[2]
HERE = Path(__file__).resolve().parent
COMPONENTS = ("x", "y", "vx", "vy")
SCENARIOS = ("highway", "bend")
#: The paper's figure offsets (bend x: 5; every other panel: 4).
OFFSETS = {"highway": {"x": 4.0, "y": 4.0, "vx": 4.0, "vy": 4.0},
           "bend": {"x": 5.0, "y": 4.0, "vx": 4.0, "vy": 4.0}}
#: Variants of the reference tracker built from the framework's own components (the
#: reference itself is not changed): what changes when one step of the paper differs.
VARIANTS = {
    "reference (paper)": [],
    "gate before assignment": ["association=gnn_gate_first"],
    "innovation covariance S in cost and gate": ["tracker.cost.covariance=innovation",
                                                 "tracker.gate.covariance=innovation"],
    "M-of-N management (tracks coast 1 s)": ["management=m_of_n"],
    "larger P_S (the former hand-set values)": [
        "tracker.sensors.lidar.process_noise_var=[0.05,0.05,0.1,0.1]",
        "tracker.sensors.radar.process_noise_var=[0.08,0.08,0.15,0.15]"],
}


def recordings_of(cfg: Any) -> list[Any]:
    from omegaconf import OmegaConf

    from trackfw.simulate import scenario_from_config, simulate

    node = OmegaConf.to_container(cfg.scenario, resolve=True)
    return simulate(scenario_from_config(node), int(cfg.seed))  # type: ignore[arg-type]


def evaluation_of(cfg: Any) -> Any:
    from omegaconf import OmegaConf

    from trackfw.evaluation import EvaluationConfig

    return EvaluationConfig(**OmegaConf.to_container(cfg.evaluation, resolve=True))  # type: ignore[arg-type]


@dataclass
class ScenarioRun:
    name: str
    recordings: list[Any]
    result: Any          # trackfw.pipeline.RunResult
    variants: dict[str, Any]   # label -> RunResult of a variant (the reference included)
    elapsed_s: float


def run_scenario(name: str, seed: int, variants: bool) -> ScenarioRun:
    from trackfw.builder import build_tracker
    from trackfw.pipeline import track_and_score

    start = time.perf_counter()
    cfg = compose([f"scenario={name}", f"seed={seed}"])
    recordings = recordings_of(cfg)
    evaluation = evaluation_of(cfg)
    result = track_and_score(build_tracker(cfg.tracker), recordings, name, evaluation)
    other: dict[str, Any] = {}
    if variants:
        for label, overrides in VARIANTS.items():
            if not overrides:
                other[label] = result
                continue
            vcfg = compose([f"scenario={name}", f"seed={seed}", *overrides])
            other[label] = track_and_score(build_tracker(vcfg.tracker), recordings, name,
                                           evaluation)
    return ScenarioRun(name, recordings, result, other, time.perf_counter() - start)


def raw_mse(name: str, seed: int) -> pd.DataFrame:
    """Raw-sensor MSE of a scenario and seed (no tracking)."""
    from trackfw.evaluation import evaluate_sensors, mse_table

    cfg = compose([f"scenario={name}", f"seed={seed}"])
    evaluation = evaluation_of(cfg)
    pf = pd.concat([evaluate_sensors(r, config=evaluation) for r in recordings_of(cfg)],
                   ignore_index=True)
    pf["scenario"] = name
    return mse_table(pf)


def pooled_mse(per_frame: pd.DataFrame) -> np.ndarray:
    f = per_frame[per_frame["found"].to_numpy(dtype=bool)]
    return np.array([np.nanmean((f[c] - f[f"gt_{c}"]) ** 2) for c in COMPONENTS])


# --------------------------------------------------------------------------- diagnostics


def _last_found(raw: pd.DataFrame, t: np.ndarray) -> np.ndarray:
    """Whether the raw source found the target in its last frame at or before ``t``."""
    raw = raw.sort_values("t", kind="stable")
    rt = raw["t"].to_numpy()
    i = np.searchsorted(rt, t, side="right") - 1
    found = raw["found"].to_numpy(dtype=bool)
    return np.where(i >= 0, found[np.maximum(i, 0)], False)


def fusion_diagnostics(result: Any, recordings: list[Any]) -> dict[str, float]:
    """Numbers behind the Fusion behaviour of one tracker run (a RunResult).

    ``birth_fraction``: share of the frames where Fusion reports the target in which the
    fused target track is newborn (hits = 1: its state is that frame's raw detection);
    ``lost_while_seen``: share of those frames where Fusion had reported the target in
    the previous output frame too (so a live target track was not associated with the
    target's detection: it was assigned elsewhere or gated out); ``switch_fraction``:
    share of successive reported frames where the target's fused track changes (also
    meaningful when newborn tracks are not reported, as with M-of-N); availability at the
    lidar's and the radar's frames, and while each sensor has lost the target (its last
    frame did not report it).
    """
    pf = result.per_frame
    tracks = result.tracks
    births, lost, total, with_gt, restarts, pairs = 0, 0, 0, 0, 0, 0
    ages: list[float] = []
    at_sensor: dict[str, list[int]] = {"lidar": [0, 0], "radar": [0, 0]}
    during: dict[str, list[int]] = {"radar out": [0, 0], "lidar out": [0, 0],
                                    "both in": [0, 0]}
    duration = 0.0
    for rec in recordings:
        fus = pf[(pf["source"] == "fusion") & (pf["run"] == rec.name)].reset_index(drop=True)
        tr = tracks[tracks["run"] == rec.name]
        # the fused object chosen as the target in each output frame (output_frame = row)
        fus["output_frame"] = np.arange(len(fus))
        found = fus["found"].to_numpy(dtype=bool)
        chosen = fus[found].merge(
            tr[["output_frame", "x", "y", "vx", "vy", "track_id", "hits"]],
            on=["output_frame", "x", "y", "vx", "vy"], how="left")
        chosen = chosen.drop_duplicates("output_frame")
        newborn = chosen["hits"].to_numpy() == 1
        prev = chosen["output_frame"].to_numpy() - 1
        prev_found = np.where(prev >= 0, found[np.maximum(prev, 0)], False)
        births += int(newborn.sum())
        lost += int((newborn & prev_found).sum())
        total += len(chosen)
        ages.extend(chosen["hits"].to_numpy(dtype=float))
        ids = chosen["track_id"].to_numpy()
        restarts += int(np.sum(ids[1:] != ids[:-1]))
        pairs += max(len(ids) - 1, 0)
        duration += rec.duration_s
        gt_ok = np.all(np.isfinite(fus[[f"gt_{c}" for c in COMPONENTS]].to_numpy()), axis=1)
        with_gt += int(gt_ok.sum())
        out = pf[pf["run"] == rec.name]
        frame_sensor = np.array([str(s) for s in _fusion_frame_sensors(rec)])
        for s in at_sensor:
            m = gt_ok & (frame_sensor == s)
            at_sensor[s][0] += int(found[m].sum())
            at_sensor[s][1] += int(m.sum())
        t = fus["t"].to_numpy()
        radar_in = _last_found(out[out["source"] == "radar"], t)
        lidar_in = _last_found(out[out["source"] == "lidar"], t)
        for key, m in (("radar out", ~radar_in), ("lidar out", ~lidar_in),
                       ("both in", radar_in & lidar_in)):
            m = m & gt_ok
            during[key][0] += int(found[m].sum())
            during[key][1] += int(m.sum())
    out_d = {
        "birth_fraction": births / max(total, 1),
        "lost_while_seen": lost / max(total, 1),
        "median_hits": float(np.median(ages)) if ages else float("nan"),
        "mean_hits": float(np.mean(ages)) if ages else float("nan"),
        "restarts_per_min": restarts / (duration / 60.0),
        "switch_fraction": restarts / max(pairs, 1),
        "reports_newborn": float(bool(births)),
        "n_found": float(total), "n_with_gt": float(with_gt),
    }
    for s, (f, n) in at_sensor.items():
        out_d[f"avail_at_{s}_frames"] = f / max(n, 1)
    for key, (f, n) in during.items():
        out_d[f"avail_{key}"] = f / max(n, 1)
        out_d[f"frames_{key}"] = float(n)
    return out_d


def _fusion_frame_sensors(rec: Any) -> list[str]:
    from trackfw.recording import iter_frames

    return [f.sensor for f in iter_frames(rec)]


def calibration_table() -> tuple[pd.DataFrame, bool]:
    """The calibration drive re-estimated (``trackfw-calibrate scenario=calibration seed=0
    inflation=1.5``): one row per sensor and quantity, and whether
    conf/tracker/paper.yaml holds these values."""
    from trackfw.calibration import estimate_noise

    cfg = compose(["scenario=calibration", "seed=0"])
    cal = estimate_noise(recordings_of(cfg), evaluation_of(cfg), inflation=1.5)
    shipped = yaml.safe_load((ROOT / "conf" / "tracker" / "paper.yaml").read_text())["sensors"]
    values = cal.noise_values()
    same = all(np.allclose(values[s][k], shipped[s][k], rtol=1e-3)
               for s in values for k in ("process_noise_var", "measurement_noise_var"))
    rows = []
    for s, n in cal.sensors.items():
        for quantity, v in (("N_S raw (mean square)", n.measurement_var),
                            ("bias", n.measurement_bias),
                            ("N_S x 1.5", values[s]["measurement_noise_var"]),
                            ("P_S raw", n.process_var),
                            ("P_S x 1.5", values[s]["process_noise_var"])):
            rows.append({"sensor": s, "quantity": quantity,
                         **dict(zip(COMPONENTS, map(float, v), strict=True))})
    return pd.DataFrame(rows), bool(same)


def variant_row(name: str, label: str, res: Any, recordings: list[Any]) -> dict[str, Any]:
    """One row of diagnostics.csv: a tracker run's pooled fused MSE, availability and
    :func:`fusion_diagnostics`."""
    fpf = res.per_frame[res.per_frame["source"] == "fusion"]
    gt_ok = np.all(np.isfinite(fpf[[f"gt_{c}" for c in COMPONENTS]].to_numpy()), axis=1)
    return {"scenario": name, "variant": label,
            **dict(zip(COMPONENTS, map(float, pooled_mse(fpf)), strict=True)),
            "availability": float(fpf["found"].to_numpy(dtype=bool)[gt_ok].mean()),
            **fusion_diagnostics(res, recordings)}


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--seed", type=int, default=0, help="seed of the evaluation runs")
    ap.add_argument("--check-seeds", type=int, nargs="*", default=[1],
                    help="further seeds for the raw-sensor check (no tracking)")
    ap.add_argument("--no-variants", action="store_true",
                    help="skip the tracker variants of section 4")
    ap.add_argument("--out", type=Path, default=HERE, help="directory of RESULTS.md")
    args = ap.parse_args(argv)
    from trackfw.plotting import plot_components, plot_ego_trajectory

    command = "python experiments/paper/run.py" + ("" if argv is None and len(sys.argv) == 1
                                                   else " " + " ".join(
        shlex.quote(a) for a in (argv if argv is not None else sys.argv[1:])))
    out_dir: Path = args.out
    fig_dir = out_dir / "figures"
    runs: dict[str, ScenarioRun] = {}
    checks: dict[str, dict[int, pd.DataFrame]] = {}
    figures: list[Path] = []
    for name in SCENARIOS:
        print(f"{name}: tracking 7 runs (seed {args.seed}) ...", flush=True)
        run = run_scenario(name, args.seed, not args.no_variants)
        runs[name] = run
        checks[name] = {s: raw_mse(name, s) for s in args.check_seeds}
        first = run.recordings[0].name
        one = run.result.per_frame[run.result.per_frame["run"] == first]
        figures.append(plot_components(one, fig_dir / f"{name}_components.png",
                                       OFFSETS[name]))
        figures.append(plot_ego_trajectory(run.recordings[0],
                                           fig_dir / f"{name}_ego_trajectory.png"))
        from trackfw.evaluation import format_mse_table
        print(format_mse_table(run.result.metrics), flush=True)
    metrics, availability, diagnostics = [], [], []
    for name, run in runs.items():
        metrics.append(run.result.metrics.assign(scenario=name, seed=args.seed, tracked=True))
        for s, m in checks[name].items():
            metrics.append(m.assign(scenario=name, seed=s, tracked=False))
        availability.append(run.result.availability.assign(scenario=name))
        variants = run.variants or {"reference (paper)": run.result}
        diagnostics += [variant_row(name, label, res, run.recordings)
                        for label, res in variants.items()]
    cols = ["scenario", "seed", "tracked", "source", "component", "mse"]
    pd.concat(metrics)[cols].to_csv(out_dir / "metrics.csv", index=False)
    pd.concat(availability).to_csv(out_dir / "availability.csv", index=False)
    pd.DataFrame(diagnostics).to_csv(out_dir / "diagnostics.csv", index=False)
    cal, same = calibration_table()
    cal.to_csv(out_dir / "calibration.csv", index=False)
    meta = {"command": command, "seed": args.seed, "check_seeds": args.check_seeds,
            "variants": not args.no_variants,
            "tracking_s": sum(r.elapsed_s for r in runs.values()),
            "calibration_matches_paper_yaml": same,
            "figures": [str(p.relative_to(out_dir)) for p in figures]}
    (out_dir / "run.json").write_text(json.dumps(meta, indent=1) + "\n")
    report.main(out_dir)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
