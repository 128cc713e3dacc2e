"""What the KITTI experiment's compute and report steps share: the split, the
configurations, the tuning search and its objective."""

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
    # the deferred-decision trackers (issue 18) with their shipped parameters
    "mht": ["tracker=mht", PAPER_LIDAR_XY],
    "mht_best": ["tracker=mht_best", PAPER_LIDAR_XY],
    "pmbm": ["tracker=pmbm", PAPER_LIDAR_XY],
    # the PMBM reporting every Bernoulli of the best hypothesis above the estimation
    # threshold, however long undetected (before report_coast_s: 1.0 was shipped)
    "pmbm, report_coast_s null": ["tracker=pmbm", PAPER_LIDAR_XY, "tracker.report_coast_s=null"],
    "gmphd": ["tracker=gmphd", PAPER_LIDAR_XY],
    "gmphd, report_coast_s null": ["tracker=gmphd", PAPER_LIDAR_XY,
                                   "tracker.report_coast_s=null"],
}
#: the search on the training half: one seeded Optuna study of `tracker=lidar_mot`
#: (multivariate TPE, seed SAMPLER_SEED, the first STARTUP_TRIALS trials before it models
#: the objective). Log-uniform ranges (lo, hi), each holding every value of the
#: hand-written grid this replaced (noise 0.5 and 1.0, gate 0.99 and 0.9999, coast
#: 0.1..1.0 s); its parameters:
#: - ``noise_var``: the lidar's x and y measurement_noise_var (one factor for both), m^2
#: - ``gate_miss``: 1 - tracker.gate.probability
#: - ``max_coast_s``: tracker.manager.max_coast_s
#: - ``confirm``: (confirm_hits, confirm_window), one of CONFIRM
SPACE: dict[str, tuple[float, float]] = {
    "noise_var": (0.02, 4.0),
    "gate_miss": (1e-8, 0.1),
    "max_coast_s": (0.05, 2.0),
}
CONFIRM: tuple[str, ...] = ("1/1", "2/2", "2/3", "3/4")   # confirm_hits / confirm_window
#: the first trial: the shipped conf/tracker/lidar_mot.yaml before this search (the
#: grid's choice), so the study cannot end worse than it
START: dict[str, Any] = {"noise_var": 0.5, "gate_miss": 1e-4, "max_coast_s": 0.2,
                         "confirm": "1/1"}
#: 64 trials: 3-6 s each on the loaded 2 cores (measured: 233 s in all, run.py 281 s;
#: a slower machine or heavier load can double it)
#: (A first study of 48 trials over noise 0.1..4 and 1 - p 1e-5..0.1 ended near both
#: lower bounds, at 0.15 and 1.2e-5, hence these ranges.)
TRIALS = 64
SAMPLER_SEED = 0
STARTUP_TRIALS = 10


def overrides(params: dict[str, Any]) -> list[str]:
    """The ``tracker=lidar_mot`` overrides of a trial's parameters (already rounded)."""
    hits, window = (int(v) for v in str(params["confirm"]).split("/"))
    v = params["noise_var"]
    gate = float(f"{1 - params['gate_miss']:.10g}")     # 1 - 1e-4 = 0.9999, no float noise
    return [f"tracker.sensors.lidar.measurement_noise_var=[{v:g},{v:g}]",
            f"tracker.gate.probability={gate}",
            f"tracker.manager.confirm_hits={hits}",
            f"tracker.manager.confirm_window={window}",
            f"tracker.manager.max_coast_s={params['max_coast_s']:g}"]


#: the score the tuning maximises: pooled (MOTA + IDF1) / 2 on the training half
OBJECTIVE = ("mota", "idf1")
#: the name of the tuned configuration in metrics.csv, and the paper's
CHOSEN = "lidar_mot (tuned on train)"
PAPER = "paper"
