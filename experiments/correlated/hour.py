"""The one-hour drive with error states (issue 17: "NEES mean within 4 +- 10 % and at
least 94 % of frames in the 95 % band, with noise parameters from trackfw-calibrate on
a separate drive, no manual inflation").

    python experiments/correlated/hour.py            # writes hour.json beside this file

The drive, the traffic, the separate 5-minute calibration drive (seed 1) and the NEES
(the fused target: the nearest non-static reported track within 4 m of its ground
truth, ``e^T P^-1 e`` on x, y, vx, vy against chi-square(4)) are those of
experiments/reliability/long_run.py. The tracker is its robust configuration
(``management=m_of_n association=gnn_gate_first gating=chi2_innovation``, CV with the
sensor's P_S) with every noise from :func:`trackfw.calibration.estimate_noise` on the
calibration drive, ``inflation=1``: ``P_S``, the white ``N_S`` and the Gauss-Markov error
states (``errors=True``, ``error_frame="line_of_sight"``), and, for the components
without an error state, the white variance of the same low-frequency power
(``equivalent_white=True``; ``--mean-square``: their mean square): the same estimate
``trackfw-calibrate errors=true error_frame=line_of_sight equivalent_white=true
inflation=1`` writes.
``--minutes`` runs a shorter drive (the report says which). ``--process-steps fused``
estimates ``P_S`` over the fusing tracker's own prediction steps (each from the frame
before, of either sensor: ``trackfw-calibrate process_steps=fused``) instead of the
sensor's frame period; ``--every-error`` gives every correlated component an error
state, the lidar's held-and-redrawn velocities included (``min_increment_shape=0
min_time_constant_periods=1``: a random hold redrawn at exponential times has the
exponential autocorrelation of a Gauss-Markov error, which is all a linear filter uses).
``--process-horizon memory`` estimates ``P_S`` per step over the filter's memory
(``trackfw-calibrate process_horizon=memory``: the white noise per step that moves the
state as far as the residuals do over the steps a steady-state filter averages over)
instead of from single steps (writes hour_memory.json).
"""

from __future__ import annotations

import sys as _sys
from pathlib import Path as _Path

if __package__ in (None, ""):     # run as a file: the repository's experiments package
    _sys.path.insert(0, str(_Path(__file__).resolve().parents[2]))

import argparse
import json
import platform
import time
from pathlib import Path
from typing import Any

from experiments.reliability.long_run import drive, summary, track, windows
from experiments.reliability.suite import CALIBRATION_S, ROBUST
from trackfw.cli.compose import compose

HERE = Path(__file__).resolve().parent


def calibrated_tracker(calibration: Any, error_frame: str = "line_of_sight",
                       error_objects: str = "target", equivalent_white: bool = True,
                       process_steps: str = "sensor", every_error: bool = False,
                       process_horizon: str = "step") -> tuple[Any, dict[str, Any]]:
    """The robust tracker with every noise estimated on ``calibration`` (inflation 1)."""
    from trackfw.builder import build_tracker
    from trackfw.calibration import estimate_noise
    from trackfw.sensors import GaussMarkovError

    cal = estimate_noise([calibration], inflation=1.0, errors=True,
                         error_frame=error_frame, error_objects=error_objects,
                         equivalent_white=equivalent_white, process_steps=process_steps,
                         process_horizon=process_horizon,
                         min_increment_shape=0.0 if every_error else 0.5,
                         min_time_constant_periods=1.0 if every_error else 5.0)
    base = build_tracker(compose(ROBUST).tracker)
    sensors, noise = {}, {}
    for name, model in base.sensors.items():
        values = cal.noise_values()[name]
        err = cal.error_values(name)
        error = None if err is None else GaussMarkovError(frame=error_frame, **err)
        sensors[name] = type(model)(**{**model.model_dump(), **values, "error": error})
        noise[name] = {**values, "error": err}
    return type(base).model_validate({**base.fields(), "sensors": sensors}), noise


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("--minutes", type=float, default=60.0, help="drive length (default 60)")
    ap.add_argument("--error-frame", default="line_of_sight",
                    help="trackfw-calibrate error_frame (default line_of_sight)")
    ap.add_argument("--error-objects", default="target",
                    help="trackfw-calibrate error_objects (default target)")
    ap.add_argument("--mean-square", action="store_true",
                    help="N_S of the components without error states: their mean square "
                         "(equivalent_white=False) instead of the equivalent white variance")
    ap.add_argument("--process-steps", default="sensor", choices=("sensor", "fused"),
                    help="trackfw-calibrate process_steps (default sensor)")
    ap.add_argument("--process-horizon", default="step", choices=("step", "memory"),
                    help="trackfw-calibrate process_horizon (default step)")
    ap.add_argument("--every-error", action="store_true",
                    help="an error state for every correlated component, the lidar's held "
                         "velocities included (min_increment_shape=0 "
                         "min_time_constant_periods=1)")
    ap.add_argument("--out", default=None,
                    help="file beside this one (default hour.json; hour_mean_square.json "
                         "with --mean-square, hour_fused_every.json with --process-steps "
                         "fused --every-error, hour_memory.json with --process-horizon "
                         "memory)")
    args = ap.parse_args(argv)
    t0 = time.perf_counter()
    tracker, noise = calibrated_tracker(drive(CALIBRATION_S, False, 1), args.error_frame,
                                        args.error_objects, not args.mean_square,
                                        args.process_steps, args.every_error,
                                        args.process_horizon)
    rec = drive(60.0 * args.minutes, False, 0)
    per_frame = track({"error states": tracker}, rec)["error states"]
    win = windows(per_frame)
    elapsed = time.perf_counter() - t0
    options = [f"--minutes {args.minutes:g}"] if args.minutes != 60 else []
    options += [f"--error-frame {args.error_frame}"] if args.error_frame != "line_of_sight" \
        else []
    options += [f"--error-objects {args.error_objects}"] if args.error_objects != "target" \
        else []
    options += ["--mean-square"] if args.mean_square else []
    options += [f"--process-steps {args.process_steps}"] if args.process_steps != "sensor" \
        else []
    options += ["--every-error"] if args.every_error else []
    options += [f"--process-horizon {args.process_horizon}"] \
        if args.process_horizon != "step" else []
    out = {"command": " ".join(["python experiments/correlated/hour.py", *options]),
           "machine": f"{platform.machine()}, Python {platform.python_version()}",
           "path": tracker.path_for("lidar", "lidar", ("x", "y", "vx", "vy")),
           **summary(per_frame, win, rec, noise, elapsed)}
    out["equivalent_white"] = not args.mean_square
    out["process_steps"] = args.process_steps
    out["every_error"] = args.every_error
    out["process_horizon"] = args.process_horizon
    stem = "hour" + ("_mean_square" if args.mean_square else "") + \
        ("_fused" if args.process_steps == "fused" else "") + \
        ("_every" if args.every_error else "") + \
        ("_memory" if args.process_horizon == "memory" else "")
    name = args.out or f"{stem}.json"
    (HERE / name).write_text(json.dumps(out, indent=1) + "\n")
    print(json.dumps({k: v for k, v in out.items() if k != "noise"}, indent=1))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
