"""The five motion models compared under `tracker=best`, their process-noise grids, and
the tracker configs (shared by tune.py and run.py).

Every model is `tracker=best` (conf/tracker/best.yaml: M-of-N management with coasting,
gate-first GNN on the innovation covariance, exact ego motion, its sensor noise) with
only `tracker.motion` replaced.
"""

from __future__ import annotations

import copy
import itertools
from typing import Any

from omegaconf import OmegaConf

from trackfw.cli.compose import compose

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


def _grid(**axes: list[float]) -> list[dict[str, float]]:
    return [dict(zip(axes, v, strict=True)) for v in itertools.product(*axes.values())]


def _imm_grid(noise: list[dict[str, float]],
              switching: list[tuple[float, float]]) -> list[dict[str, float]]:
    return [{**n, "p_leave_cv": a, "p_leave_m": b} for n in noise for a, b in switching]


#: Process-noise grids (tuned on seed-1 drives by tune.py). Earlier passes (kept in
#: tune_first_pass.csv: CV 0.25-8, CA 0.5-32, CT 0.25-4 x 0.01-1, the IMMs around their
#: shipped values with the shipped switching) put the optima of CV and CT on the grid's
#: edge, and later passes found the IMMs better and better with slower mode switching
#: (the edge moved from 0.01 to 0.001 per frame); these grids extend past every edge
#: found. The IMM grids hold the shipped noise (conf/motion/imm_cv_ca.yaml: CV 0.5,
#: CA 5, switching 0.03 / 0.05; conf/tracker/best.yaml: CV 0.5, CT 0.5 / 0.05,
#: switching 0.05 / 0.05), a noisier CV mode, CT modes near the tuned single CT, and
#: switching probabilities (per frame, about 40 frames/s here) from the shipped ones
#: down to 0.0003.
GRIDS: dict[str, list[dict[str, float]]] = {
    "CV": _grid(cv_psd=[2.0, 4.0, 8.0, 16.0, 32.0, 64.0]),
    "CA": _grid(ca_jerk_psd=[0.5, 1.0, 2.0, 4.0, 8.0]),
    "CT": _grid(ct_psd=[0.03, 0.06, 0.12, 0.25, 0.5], ct_turn_psd=[0.001, 0.003, 0.01, 0.03]),
    "IMM CV+CA": _imm_grid(_grid(cv_psd=[0.5, 2.0], ca_jerk_psd=[2.0, 5.0]),
                           [(0.03, 0.05), (0.01, 0.02), (0.003, 0.006), (0.001, 0.002),
                            (0.0003, 0.0006)]),
    "IMM CV+CT": _imm_grid([{"cv_psd": cv, "ct_psd": a, "ct_turn_psd": w}
                            for cv in (0.5, 2.0)
                            for a, w in ((0.5, 0.05), (0.25, 0.01), (0.12, 0.003))],
                           [(0.05, 0.05), (0.01, 0.01), (0.003, 0.003), (0.001, 0.001),
                            (0.0003, 0.0003)]),
}


def best_tracker_config() -> dict[str, Any]:
    """The composed `tracker=best` node, as a plain dict."""
    cfg = OmegaConf.to_container(compose(["tracker=best"]).tracker, resolve=True)
    assert isinstance(cfg, dict)
    return cfg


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
