"""The five motion models compared under `tracker=best`, their process-noise search spaces, and
the tracker configs (shared by tune.py and run.py).

Every model is `tracker=best` (conf/tracker/best.yaml: M-of-N management with coasting,
gate-first GNN on the innovation covariance, exact ego motion, its sensor noise) with
only `tracker.motion` replaced, as it was when this experiment ran (no gate cap, the
coast of 14.6 s: :func:`best_tracker_config`).
"""

from __future__ import annotations

import copy
from typing import Any

from experiments.best.earlier import with_earlier_stages
from trackfw.cli.compose import tracker_node

CWN = "continuous_white_noise"
MODELS = ("CV", "CA", "CT", "IMM CV+CA", "IMM CV+CT")
SCENARIO = "bend"
TUNE_SEED = 1
TUNE_REPS = 3


def _cv(psd: float) -> dict[str, Any]:
    return {"_target_": "trackfw.motion.ConstantVelocity", "process_noise": CWN,
            "accel_noise_psd": psd}


def _ca(psd: float) -> dict[str, Any]:
    return {"_target_": "trackfw.motion.ConstantAcceleration", "process_noise": CWN,
            "accel_noise_psd": psd}


def _ct(psd: float, turn_psd: float) -> dict[str, Any]:
    return {"_target_": "trackfw.motion.ConstantTurn", "process_noise": CWN,
            "accel_noise_psd": psd, "turn_rate_noise_psd": turn_psd}


def motion(model: str, p: dict[str, float]) -> dict[str, Any]:
    """The `tracker.motion` node of ``model`` with the process-noise parameters ``p``."""
    if model == "CV":
        return _cv(p["cv_psd"])
    if model == "CA":
        return _ca(p["ca_jerk_psd"])
    if model == "CT":
        return _ct(p["ct_psd"], p["ct_turn_psd"])
    if model in ("IMM CV+CA", "IMM CV+CT"):
        a, b = p["p_leave_cv"], p["p_leave_m"]   # per-frame switching probabilities
        second = _ca(p["ca_jerk_psd"]) if model == "IMM CV+CA" else \
            _ct(p["ct_psd"], p["ct_turn_psd"])
        # priors and unmodelled variance: conf/motion/imm_cv_ca.yaml, conf/tracker/best.yaml
        prior, unmodelled = ([0.8, 0.2], 1.0) if model == "IMM CV+CA" else ([0.5, 0.5], 0.01)
        return {"_target_": "trackfw.motion.InteractingMultipleModel",
                "models": [_cv(p["cv_psd"]), second],
                "transition_matrix": [[1 - a, a], [b, 1 - b]],
                "initial_probabilities": prior, "unmodelled_var": unmodelled}
    raise ValueError(f"unknown model {model!r}; expected one of {MODELS}")


#: The search space of each model's process noise (log-uniform ranges; tune.py runs one
#: seeded TPE study per model on seed-1 drives). The ranges hold every earlier grid of
#: this experiment and extend past the edges where those grids found their optima (CV
#: 8-16, CT 0.06 / 0.01, the IMMs' slowest switching 0.0003 per frame, about 40
#: frames/s here): psd in (m/s^2)^2/Hz (CA: jerk), turn-rate psd in (rad/s^2)^2/Hz,
#: switching probabilities per frame.
SPACES: dict[str, dict[str, tuple[float, float]]] = {
    "CV": {"cv_psd": (0.5, 128.0)},
    "CA": {"ca_jerk_psd": (0.1, 32.0)},
    "CT": {"ct_psd": (0.005, 2.0), "ct_turn_psd": (1e-4, 0.1)},
    "IMM CV+CA": {"cv_psd": (0.1, 16.0), "ca_jerk_psd": (0.25, 32.0),
                  "p_leave_cv": (1e-5, 0.1), "p_leave_m": (1e-5, 0.1)},
    "IMM CV+CT": {"cv_psd": (0.1, 16.0), "ct_psd": (0.005, 2.0), "ct_turn_psd": (1e-4, 0.1),
                  "p_leave_cv": (1e-5, 0.1), "p_leave_m": (1e-5, 0.1)},
}
#: Trials per study: 8 for one parameter, 8 per parameter beyond (80 in all, about the
#: 81 points of the grids this search replaced).
TRIALS: dict[str, int] = {"CV": 8, "CA": 8, "CT": 16, "IMM CV+CA": 24, "IMM CV+CT": 24}
#: The first trial of each study: the choice of the last grid search (tune.csv at commit
#: 459bf85), so that the search cannot end worse than it.
STARTS: dict[str, dict[str, float]] = {
    "CV": {"cv_psd": 8.0},
    "CA": {"ca_jerk_psd": 2.0},
    "CT": {"ct_psd": 0.06, "ct_turn_psd": 0.01},
    "IMM CV+CA": {"cv_psd": 2.0, "ca_jerk_psd": 2.0, "p_leave_cv": 0.0003, "p_leave_m": 0.0006},
    "IMM CV+CT": {"cv_psd": 2.0, "ct_psd": 0.12, "ct_turn_psd": 0.003, "p_leave_cv": 0.0003,
                  "p_leave_m": 0.0003},
}


def best_tracker_config() -> dict[str, Any]:
    """The composed `tracker=best` node, as a plain dict, as this experiment studied it
    (:func:`experiments.best.earlier.with_earlier_stages`: the IMM of CV and CT is the
    `IMM CV+CT shipped` reference, no gate cap, `max_coast_s` 14.6); a question about
    moving targets in bends is answered without tracker=best's later re-entry changes."""
    return with_earlier_stages(tracker_node(["tracker=best_white"]))


def tracker_config(base: dict[str, Any], model: str, p: dict[str, float]) -> dict[str, Any]:
    """``base`` (tracker=best) with its motion replaced by ``model`` with noise ``p``."""
    c = copy.deepcopy(base)
    c["motion"] = motion(model, p)
    return c


# -- the experiment (run.py computes, report.py writes RESULTS.md) -------------------------

SEED = 0
COMPONENTS = ("x", "y", "vx", "vy")
SINGLE = ("CV", "CA", "CT")
IMMS = ("IMM CV+CA", "IMM CV+CT")
#: A reference, not a contender: CV with the quiet noise of the tuned IMM CV+CT's CV mode
#: (what the IMM switches away from in a bend), to show the lag a CV filter has when it
#: is not given the large noise that tuning on the bend gives it.
QUIET_CV = "CV quiet"
#: A second reference: tracker=best exactly as shipped (its IMM CV+CT with the switching
#: probabilities 0.05 per frame), the IMM that keeps switching.
SHIPPED_IMM = "IMM CV+CT shipped"
REFERENCES = (QUIET_CV, SHIPPED_IMM)
ALL = (*MODELS, *REFERENCES)
FIGURE_MODELS = ("CV", QUIET_CV, "CT", "IMM CV+CT", SHIPPED_IMM)
#: The manoeuvre: |target yaw rate over ground| at or above this (rad/s). The curves of
#: the bend scenario hold 0.2-0.5 rad/s (radius 30-55 m at 40-60 km/h); on the straights
#: the measured rate stays within +-0.01 rad/s.
BEND_YAW_RATE = 0.05
SMOOTH_S = 0.5          # moving average of the yaw rate derived from the RTK heading, s
WINDOW_S = 2.0          # entry / exit windows: the first 2 s after a bend's start / end
ALIGN = (-1.0, 4.0)     # time around a bend's start / end for the aligned curves, s
BIN_S = 0.1
PEAK_SEARCH = (0.0, 3.0)  # where the velocity-error peak after a start / end is sought
PHASES = ("all", "straight", "bend", "entry", "exit")
