"""What the KITTI experiment's compute and report steps share: the split, the
configurations, the tuning grid and its objective."""

from __future__ import annotations

from typing import Any

TRAIN = ["0000", "0002", "0003", "0004", "0005", "0007", "0009", "0011", "0017", "0020"]
VAL = ["0001", "0006", "0008", "0010", "0012", "0013", "0014", "0015", "0016", "0018",
       "0019"]
SPLITS = {"train": TRAIN, "val": VAL}

#: the paper's calibrated lidar noise on x and y (conf/tracker/paper.yaml), for the
#: configurations that keep the paper's sensor model on a position-only lidar
PAPER_LIDAR_XY = "tracker.sensors.lidar.measurement_noise_var=[0.8277,0.2111]"
#: the configurations reported; `lidar_mot` is the tuned one (its overrides are added
#: from the tuning)
CONFIGS: dict[str, list[str]] = {
    "paper": ["tracker=paper", PAPER_LIDAR_XY],
    "paper + m_of_n": ["tracker=paper", PAPER_LIDAR_XY, "management=m_of_n"],
    "best": ["tracker=best", PAPER_LIDAR_XY],
    "paper + pda + m_of_n": ["tracker=paper", PAPER_LIDAR_XY, "association=pda",
                             "management=m_of_n", "tracker.manager.min_hit_probability=0.5"],
}
#: the tuning grid on the training half (overrides of tracker=lidar_mot)
GRID: dict[str, list[Any]] = {
    "tracker.sensors.lidar.measurement_noise_var": [[0.5, 0.5], [1.0, 1.0]],
    "tracker.gate.probability": [0.99, 0.9999],
    "tracker.manager.confirm_hits,tracker.manager.confirm_window": [(1, 1), (2, 3)],
    "tracker.manager.max_coast_s": [0.1, 0.2, 0.5, 1.0],
}
#: the score the tuning maximises: pooled (MOTA + IDF1) / 2 on the training half
OBJECTIVE = ("mota", "idf1")
#: the name of the tuned configuration in metrics.csv, and the paper's
CHOSEN = "lidar_mot (tuned on train)"
PAPER = "paper"
