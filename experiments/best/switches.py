"""Every identity switch of a tracker on a drive, with what the object and its old track
were doing: is the object static, how long was it unscored, was its previous track still
alive and how far from it.

    python experiments/best/switches.py --scenario bend --seed 0 --runs 1 --tracker best
    python experiments/best/switches.py --scenario bend --seed 1 --runs 2 \\
        --tracker best tracker.motion=...   # any further Hydra override of the tracker

Prints one row per switch and a summary (switches of static objects; re-entries: the
object unscored for at least 1 s before the switch, as ``idsw_reentry``). With an IMM,
also the distance from the object to each mode's position of its old track, and that
mode's probability (``mode<k>_distance_m``, ``p_mode<k>``; k in the config's order).
"""

from __future__ import annotations

import sys as _sys
from pathlib import Path as _Path

if __package__ in (None, ""):     # run as a file: the repository's experiments package
    _sys.path.insert(0, str(_Path(__file__).resolve().parents[2]))

import argparse
import sys
from typing import Any

import numpy as np
import pandas as pd

from experiments.best.scoring import build_tracker


def switches(tracker: Any, rec: Any, max_distance_m: float, reentry_s: float) -> pd.DataFrame:
    """One row per identity switch of the fused output of ``tracker`` on ``rec``."""
    from trackfw.evaluation.config import EvaluationConfig
    from trackfw.evaluation.mot.clear import _accumulator
    from trackfw.evaluation.mot.scene import scored_scene
    from trackfw.pipeline import fit_sensor_models, track_and_score
    from trackfw.recording import iter_frames

    res = track_and_score(tracker, [rec], "switches", EvaluationConfig())
    scene = scored_scene(res.scenes["fusion"][rec.name], max_distance_m)
    fitted = fit_sensor_models(tracker, rec)
    state = fitted.initial_state()
    alive = []      # every frame's whole track table (reported or not): ids and positions
    for frame in iter_frames(rec):
        state = fitted.update(state, frame)
        tracks = state.tracks
        alive.append((tracks.track_id.copy(), tracks.x[:, :2].copy(),
                      None if tracks.mode_x is None else tracks.mode_x[:, :, :2].copy(),
                      None if tracks.mode_prob is None else tracks.mode_prob.copy()))
    gt = rec.target_rtk
    speed = np.hypot(gt["v_east"], gt["v_north"]).groupby(gt["target_id"]).max()
    ev = _accumulator(scene, max_distance_m).events
    ev = ev[ev["Type"].isin(["MATCH", "SWITCH"])].reset_index().sort_values(["OId", "FrameId"])
    rows = []
    for oid, g in ev.groupby("OId"):
        frames, kinds, hyps = (g["FrameId"].to_numpy(), g["Type"].to_numpy(),
                               g["HId"].to_numpy())
        for a in np.nonzero(kinds == "SWITCH")[0]:
            if a == 0:
                continue
            f0, f1 = int(frames[a - 1]), int(frames[a])
            gap = float(scene.frame_t[f1] - scene.frame_t[f0])
            at = (scene.gt_frame == f1) & (scene.gt_id == oid)
            xy = scene.gt_xy[at][0]
            ids, pos, mode_pos, mode_prob = alive[f1]
            old = np.nonzero(ids == hyps[a - 1])[0]
            row = {"run": rec.name, "t": float(scene.frame_t[f1]), "object": int(oid),
                   "static": bool(speed.get(int(oid), np.inf) < 0.5),
                   "unscored_s": gap, "reentry": gap >= reentry_s,
                   "old_track": int(hyps[a - 1]), "new_track": int(hyps[a]),
                   "old_alive": bool(old.size),
                   "old_distance_m": float(np.hypot(*(pos[old[0]] - xy))) if old.size
                   else np.nan,
                   "x": float(xy[0]), "y": float(xy[1])}
            if old.size and mode_pos is not None and mode_prob is not None:
                for k in range(mode_pos.shape[1]):     # an IMM's old track, mode by mode
                    row[f"mode{k}_distance_m"] = float(np.hypot(*(mode_pos[old[0], k] - xy)))
                    row[f"p_mode{k}"] = float(mode_prob[old[0], k])
            rows.append(row)
    return pd.DataFrame(rows)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--scenario", default="bend")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--runs", type=int, default=1)
    ap.add_argument("--tracker", default="best")
    ap.add_argument("overrides", nargs="*", help="Hydra overrides of the tracker")
    args = ap.parse_args(argv)
    from trackfw.evaluation.mot.config import MotConfig
    from trackfw.simulate import load_scenario, simulate

    tracker = build_tracker(args.tracker, args.overrides)
    cfg = MotConfig()
    recs = simulate(load_scenario(args.scenario, {"repetitions": args.runs}), args.seed)
    table = pd.concat([switches(tracker, r, cfg.max_distance_m, cfg.reentry_s) for r in recs],
                      ignore_index=True)
    pd.set_option("display.width", 200)
    pd.set_option("display.max_rows", 500)
    print(table.round(2).to_string(index=False) if len(table) else "no identity switch")
    if len(table):
        both = int((table["reentry"] & table["static"]).sum())
        print(f"\n{len(table)} switches: {int(table['static'].sum())} of static objects, "
              f"{int(table['reentry'].sum())} re-entries ({both} static); old track alive "
              f"at the switch: {int(table['old_alive'].sum())}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
