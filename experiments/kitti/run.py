"""KITTI tracking: trackers scored with the multi-object metrics.

Converts the 21 KITTI tracking training sequences (labels, ego poses; detections from a
detector's output files or simulated from the labels), tunes `tracker=lidar_mot` on the
training half only, and runs every configuration on both halves; writes

- ``experiments/kitti/tuning.csv``: every trial of the tuning study (a seeded Optuna TPE
  search, ``definitions.SPACE``), its overrides and pooled metrics on the training half;
- ``experiments/kitti/metrics.csv``: ``config, split, run, metric, value`` for every
  configuration, per sequence and pooled (``run = all``);
- ``experiments/kitti/configs.csv``: each configuration's overrides, the detections
  used, and whether the shipped ``tracker=lidar_mot`` is the tuned point;

then calls ``report.py`` (``RESULTS.md`` from those two tables).

    python experiments/kitti/run.py --kitti /path/to/kitti-tracking      # ~5 min, 2 cores
    TRACKFW_KITTI=/path/to/kitti-tracking python experiments/kitti/run.py
    python experiments/kitti/run.py --kitti K --detections DET_DIR --min-score 0.3

``--kitti`` (or ``$TRACKFW_KITTI``) is a folder with ``label_02/NNNN.txt`` and
``poses/NNNN.txt`` (one 3x4 camera-to-world matrix a line). ``--detections`` is a
folder with a detector's output ``NNNN.txt`` per sequence in the KITTI tracking format
(track id -1, score last); without it, detections are simulated from the labels with the
calibrated lidar model (``trackfw-convert kitti --simulate lidar``, seed = the sequence
number). Nothing here uses what only simulated detections have: the trackers see
``[x, y]`` per detection, and a score only through ``--min-score``.
"""

from __future__ import annotations

import sys as _sys
from pathlib import Path as _Path

if __package__ in (None, ""):     # run as a file: the repository's experiments package
    _sys.path.insert(0, str(_Path(__file__).resolve().parents[2]))

import argparse
import os
import sys
import tempfile
import time
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from experiments.kitti import report
from experiments.kitti.definitions import (
    CONFIGS,
    CONFIRM,
    OBJECTIVE,
    SAMPLER_SEED,
    SPACE,
    SPLITS,
    START,
    STARTUP_TRIALS,
    TRAIN,
    TRIALS,
    overrides,
)
from experiments.search import seeded_study

HERE = Path(__file__).resolve().parent
ENV = "TRACKFW_KITTI"


def kitti_dir(path: str | None) -> Path:
    """The KITTI folder from ``--kitti`` or ``$TRACKFW_KITTI``; exits with one line when
    missing."""
    p = path or os.environ.get(ENV)
    if not p:
        sys.exit(f"kitti/run.py: error: give the KITTI tracking folder (label_02/, "
                 f"poses/) with --kitti PATH or ${ENV}")
    root = Path(p)
    for sub in ("label_02", "poses"):
        if not (root / sub).is_dir():
            sys.exit(f"kitti/run.py: error: {root / sub}: no such folder (the KITTI "
                     f"tracking folder needs label_02/ and poses/)")
    return root


def convert(root: Path, seqs: Sequence[str], work: Path,
            detections: Path | None) -> dict[str, Any]:
    """Each sequence as a recording, converted once into ``work`` (reused when there)."""
    from trackfw.convert.kitti import convert_kitti
    from trackfw.recording import load_recording

    recs = {}
    for seq in seqs:
        out = work / seq
        if not (out / "recording.yaml").is_file():
            opts: dict[str, Any] = {"poses": root / "poses" / f"{seq}.txt"}
            if detections is not None:
                opts["detections"] = detections / f"{seq}.txt"
            else:
                opts.update(simulate="lidar", seed=int(seq))
            convert_kitti(root / "label_02" / f"{seq}.txt", out, **opts)
        recs[seq] = load_recording(out)
    return recs


def compose_tracker(overrides: Sequence[str]) -> Any:
    """The tracker trackfw-run would build from ``overrides``."""
    import trackfw
    from trackfw.cli.compose import tracker_node

    return trackfw.build(tracker_node(overrides))


def score(tracker: Any, recs: dict[str, Any], min_score: float | None) -> pd.DataFrame:
    """Track every recording; the multi-object metrics per sequence and pooled."""
    from trackfw.evaluation.mot import MotConfig, MotScene, mot_metrics, scene_from_recording
    from trackfw.pipeline import drop_low_scores, run_tracker
    from trackfw.recording import iter_frames

    scenes = {}
    for seq, rec in recs.items():
        if min_score is not None:
            rec = drop_low_scores(rec, min_score)
        tracks, out = run_tracker(tracker, list(iter_frames(rec)))
        hyp = (out["t"].to_numpy(), tracks["output_frame"].to_numpy(),
               tracks["track_id"].to_numpy(), tracks[["x", "y"]].to_numpy())
        if rec.has_ground_truth:
            scenes[seq] = scene_from_recording(rec, *hyp, ["lidar"], MotConfig())
        else:        # no object of the class in the sequence (0017 has no car): every
            no = np.zeros(0)              # track is a false one
            scenes[seq] = MotScene.from_arrays(hyp[0], no, no, no.reshape(0, 2), *hyp[1:])
    table, _ = mot_metrics(scenes, MotConfig())
    return table


def pooled(table: pd.DataFrame, metric: str) -> float:
    row = table[(table["run"] == "all") & (table["metric"] == metric)]
    return float(row["value"].iloc[0])


def tune(recs: dict[str, Any], min_score: float | None) -> tuple[pd.DataFrame, list[str]]:
    """The seeded Optuna study on the training sequences (``definitions.SPACE``,
    ``CONFIRM``, ``START`` first, ``TRIALS`` trials); every trial, and the overrides of
    the first trial that reaches the best objective."""
    study = seeded_study("maximize", SAMPLER_SEED, [START], multivariate=True,
                         startup_trials=STARTUP_TRIALS)
    rows: list[dict[str, Any]] = []

    def trial(t: Any) -> float:
        params: dict[str, Any] = {k: float(f"{t.suggest_float(k, lo, hi, log=True):.4g}")
                                  for k, (lo, hi) in SPACE.items()}   # what is written runs
        params["confirm"] = t.suggest_categorical("confirm", CONFIRM)
        over = ["tracker=lidar_mot", "tracker.manager.max_misses=1000", *overrides(params)]
        t0 = time.perf_counter()
        table = score(compose_tracker(over), recs, min_score)
        row: dict[str, Any] = {"trial": t.number, "overrides": " ".join(over[1:])}
        for m in ("mota", "idf1", "hota", "gospa", "idsw", "fp", "fn"):
            row[m] = pooled(table, m)
        row["objective"] = sum(row[m] for m in OBJECTIVE) / len(OBJECTIVE)
        row["seconds"] = round(time.perf_counter() - t0, 1)
        rows.append(row)
        print(f"  {t.number:2d} {row['overrides']}: MOTA {row['mota']:.3f} IDF1 "
              f"{row['idf1']:.3f} ({row['seconds']:.0f} s)", flush=True)
        return float(row["objective"])

    study.optimize(trial, n_trials=TRIALS)
    trials = pd.DataFrame(rows)
    best = int(trials["objective"].idxmax())          # the first trial reaching the best
    return trials, ["tracker=lidar_mot", *str(trials.loc[best, "overrides"]).split()]


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--kitti", help=f"the KITTI tracking folder (default ${ENV})")
    ap.add_argument("--detections", type=Path, default=None,
                    help="a folder of detector output NNNN.txt (default: simulated lidar)")
    ap.add_argument("--min-score", type=float, default=None,
                    help="drop detections below this score (detector files only)")
    ap.add_argument("--work", type=Path,
                    default=Path(tempfile.gettempdir()) / "trackfw-kitti",
                    help="where the converted recordings are kept (default: the temp dir)")
    ap.add_argument("--out", type=Path, default=HERE, help="where the CSV files go")
    ap.add_argument("--reuse-tuning", action="store_true",
                    help="take the chosen point from OUT/tuning.csv instead of re-tuning")
    args = ap.parse_args(argv)
    root = kitti_dir(args.kitti)
    work = args.work / ("simulated-lidar" if args.detections is None
                        else args.detections.resolve().name)
    recs = {split: convert(root, seqs, work, args.detections) for split, seqs in SPLITS.items()}
    if args.reuse_tuning:
        trials = pd.read_csv(args.out / "tuning.csv")
        chosen = ["tracker=lidar_mot",
                  *str(trials.loc[trials["objective"].idxmax(), "overrides"]).split()]
    else:
        print(f"tuning tracker=lidar_mot on {len(TRAIN)} training sequences "
              f"(Optuna TPE, seed {SAMPLER_SEED}, {TRIALS} trials)", flush=True)
        trials, chosen = tune(recs["train"], args.min_score)
        trials.to_csv(args.out / "tuning.csv", index=False)
    same = (compose_tracker(["tracker=lidar_mot"]).model_dump(serialize_as_any=True)
            == compose_tracker(chosen).model_dump(serialize_as_any=True))
    print(f"the shipped tracker=lidar_mot {'is' if same else 'is NOT'} the tuned point",
          flush=True)
    configs = {**CONFIGS, "lidar_mot (tuned on train)": chosen}
    parts = []
    for name, over in configs.items():
        tracker = compose_tracker(over)
        for split in SPLITS:
            table = score(tracker, recs[split], args.min_score)
            table.insert(0, "split", split)
            table.insert(0, "config", name)
            parts.append(table)
        print(f"{name}: validation MOTA {pooled(parts[-1], 'mota'):.3f} "
              f"IDF1 {pooled(parts[-1], 'idf1'):.3f}", flush=True)
    pd.concat(parts, ignore_index=True).to_csv(args.out / "metrics.csv", index=False)
    pd.DataFrame({"config": list(configs), "overrides": [" ".join(o) for o in configs.values()],
                  "detections": ("simulated lidar" if args.detections is None
                                 else str(args.detections)),
                  "min_score": args.min_score, "shipped_is_tuned": same}).to_csv(
        args.out / "configs.csv", index=False)
    print(f"wrote {'' if args.reuse_tuning else 'tuning.csv, '}"
          f"{args.out / 'metrics.csv'} and configs.csv")
    report.main(["--dir", str(args.out)])


if __name__ == "__main__":
    main()
