"""Tune the noise of the candidate `tracker=best` on seed-1 drives (not the seed-0 drives
the results report), a small grid; writes experiments/best/tune.csv.

    python experiments/best/tune.py
"""

from __future__ import annotations

import copy
import itertools
from pathlib import Path

import pandas as pd
from omegaconf import OmegaConf

import trackfw
from trackfw.cli.compose import compose
from trackfw.pipeline import track_and_score
from trackfw.simulate import load_scenario, simulate

HERE = Path(__file__).resolve().parent
BASE = ["tracker=best"]
SEED = 1
REPS = 3


def base_config() -> dict:
    """tracker=best with the calibrated sensor noise of tracker=paper (the grid scales
    those, so re-running gives the same table whatever best.yaml ships)."""
    best = OmegaConf.to_container(compose(BASE).tracker, resolve=True)
    paper = OmegaConf.to_container(compose().tracker, resolve=True)
    assert isinstance(best, dict) and isinstance(paper, dict)
    best["sensors"] = paper["sensors"]
    return best


GRID = {"radar_y": [1.0], "radar_v": [1.0, 0.5], "lidar_v": [3.0, 10.0, 30.0],
        "accel_psd": [0.5]}


def variant(cfg: dict, radar_y: float, radar_v: float, lidar_v: float, psd: float) -> dict:
    """Scale the calibrated N_S entries (radar y, radar vx and vy, lidar vx and vy) and
    set the IMM models' acceleration noise."""
    c = copy.deepcopy(cfg)
    r = c["sensors"]["radar"]["measurement_noise_var"]
    r[1] *= radar_y
    r[2] *= radar_v
    r[3] *= radar_v
    lv = c["sensors"]["lidar"]["measurement_noise_var"]
    lv[2] *= lidar_v
    lv[3] *= lidar_v
    for m in c["motion"]["models"]:
        m["accel_noise_psd"] = psd
    return c


def main() -> None:
    cfg = base_config()
    drives = {s: simulate(load_scenario(s, {"repetitions": REPS}), SEED)
              for s in ("highway", "bend")}
    rows = []
    for radar_y, radar_v, lidar_v, psd in itertools.product(*GRID.values()):
        tracker = trackfw.build_tracker(variant(cfg, radar_y, radar_v, lidar_v, psd))
        row = {"radar_y": radar_y, "radar_v": radar_v, "lidar_v": lidar_v, "accel_psd": psd}
        margin = []
        for scen, recs in drives.items():
            m = track_and_score(tracker, recs, scen).metrics
            piv = m.pivot(index="source", columns="component", values="mse")
            for comp in ("x", "y", "vx", "vy"):
                best = min(piv.loc[s, comp] for s in piv.index if s != "fusion")
                row[f"{scen}_{comp}"] = piv.loc["fusion", comp]
                margin.append(piv.loc["fusion", comp] / best)
        row["worst_ratio_to_best_sensor"] = max(margin)
        rows.append(row)
        print(row, flush=True)
    pd.DataFrame(rows).to_csv(HERE / "tune.csv", index=False)


if __name__ == "__main__":
    main()
