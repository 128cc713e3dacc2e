"""What the reliability experiment is: the faults, the windows they are scored in, the
trackers, the one-hour drive's traffic and its consistency criterion.

Shared by the compute steps (run.py: the fault suite; long_run.py: the one-hour drive)
and the report step (report.py), which import it and not each other.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

SCENARIOS = ("highway", "bend")
T0_S = 20.0            # fault start, s after the first frame
SETTLE_S = 5.0         # frames before this (s after the first) are not scored
AFTER_S = 10.0         # length of the "after" window, s
AVAIL_RECOVERY_S = 5.0  # availability window: the fault plus this, s
RECOVERY_HOLD_S = 1.0  # recovered: 1 s as available as fault-free (+1 frame) and ...
RECOVERY_FACTOR = 2.0  # ... its mean position error within 2x the fault-free drive's (+0.25 m^2)
RECOVERY_MARGIN_M2 = 0.25
TARGET = 0.99
CONFIGS = {
    "paper": [],
    "robust": ["management=m_of_n", "association=gnn_gate_first", "gating=chi2_innovation"],
}

# one-hour drive (long_run.py)
CALIBRATION_S = 300.0
TRAFFIC: dict[str, Any] = {"traffic": {
    "statics": {"spacing_m": 12.0},
    "same_direction": {"per_min": 20.0},
    "oncoming": {"per_min": 30.0},
    "followers": {"count": 3},
}}
ROBUST = CONFIGS["robust"]
BAND = (0.484419, 11.143287)     # chi2.ppf([0.025, 0.975], 4)
Q_SCALE = 0.05                   # P_S scale of the second white-noise tracker
#: The consistent tracker's search on the calibration drive (long_run.consistent_tracker):
#: log-uniform ranges of the N_S scale r (N_S = r x raw MSE) and the P_S scale q, ...
CONSISTENCY_SPACE = {"r_scale": (2.0, 32.0), "q_scale": (0.25, 2.0)}
#: ... the first trial (the point the hand-written grid r 4..16 x q 0.5, 1 of commit
#: f96d32f chose), Optuna's TPE sampler with this seed, and the number of trials
CONSISTENCY_START = {"r_scale": 11.0, "q_scale": 0.5}
CONSISTENCY_SEED = 0
CONSISTENCY_TRIALS = 30
IN_BAND_TARGET = 0.90            # fraction of frames in the 95 % band called consistent
MEAN_TOLERANCE = 0.25            # ... with the mean NEES within 4 x (1 +- this)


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


def faults() -> list[Fault]:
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


def nan_stat(fn: Callable[[Any], Any], values: list[float]) -> float:
    v = np.asarray(values, dtype=np.float64)
    return float(fn(v)) if np.isfinite(v).any() else float("nan")
