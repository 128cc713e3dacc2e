"""``trackfw-calibrate``: estimate the noise matrices from drives with ground truth.

::

    trackfw-calibrate                                            # simulated calibration drive
    trackfw-calibrate data.path=drives/ out=calib/tracker/mycar.yaml inflation=2
    trackfw-run --config-dir=calib tracker=mycar

A Hydra app (``conf/calibration.yaml``). From the recordings under ``data.path`` (or the
simulated ``scenario`` with ``seed``), :func:`trackfw.calibration.estimate_noise`
estimates each sensor's measurement noise ``N_S`` and process noise ``P_S`` (diagonals),
multiplied by ``inflation``; the result is written to ``out`` as a tracker config
(``defaults: [BASE]`` plus the ``sensors`` block). ``out`` must be
``DIR/tracker/NAME.yaml``, so that ``trackfw-run --config-dir=DIR tracker=NAME`` finds
it. Prints the estimates and that command. A user error (a recording without ground
truth, a bad value) prints ``trackfw-calibrate: error: <message>`` on one line and
exits with status 2, before anything is written.
"""

from __future__ import annotations

import time
from pathlib import Path
from typing import Any

import hydra
from omegaconf import DictConfig, OmegaConf

from trackfw.builder import build
from trackfw.cli.common import CONF_DIR, report_errors, run_hydra, wants_help
from trackfw.errors import ConfigError

PROG = "trackfw-calibrate"


def _recordings(cfg: DictConfig) -> list[Any]:
    from trackfw.pipeline import load_recordings

    if cfg.data.path:
        return load_recordings(Path(str(cfg.data.path)))
    from trackfw.simulate import scenario_from_config, simulate

    node = OmegaConf.to_container(cfg.scenario, resolve=True)
    if not isinstance(node, dict):
        raise ConfigError(f"scenario: expected a mapping, got {node!r}")
    seed = cfg.seed
    if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
        raise ConfigError(f"seed: must be a non-negative integer, got {seed!r}")
    return simulate(scenario_from_config({str(k): v for k, v in node.items()}), seed)


def _out_path(cfg: DictConfig) -> Path:
    out = cfg.get("out")
    if out in (None, ""):
        raise ConfigError("out: required, a file DIR/tracker/NAME.yaml")
    path = Path(str(out))
    if path.suffix != ".yaml" or path.parent.name != "tracker" or path.stem in ("", "."):
        raise ConfigError(f"out: must be a file DIR/tracker/NAME.yaml (so that trackfw-run "
                          f"--config-dir=DIR tracker=NAME finds it), got {str(out)!r}")
    if path.exists() and (path.is_dir() or not cfg.overwrite):
        raise ConfigError(f"out: {path} exists already (choose another file, or "
                          f"overwrite=true)")
    return path


def run(cfg: DictConfig) -> str:
    """Estimate, write ``out``; return the report printed by the app."""
    from trackfw.calibration import estimate_noise, write_tracker_config
    from trackfw.evaluation import EvaluationConfig

    out = _out_path(cfg)
    inflation = cfg.inflation
    if isinstance(inflation, bool) or not isinstance(inflation, int | float):
        raise ConfigError(f"inflation: must be a number >= 1, got {inflation!r}")
    base = str(cfg.base)
    if not (Path(CONF_DIR) / "tracker" / f"{base}.yaml").is_file():
        raise ConfigError(f"base: no tracker config conf/tracker/{base}.yaml")
    evaluation = build({"_target_": "trackfw.evaluation.EvaluationConfig",
                        **OmegaConf.to_container(cfg.evaluation, resolve=True)},  # type: ignore[dict-item]
                       "evaluation")
    if not isinstance(evaluation, EvaluationConfig):
        raise ConfigError("evaluation: not an EvaluationConfig")
    sensors = cfg.get("sensors")
    names = None if sensors is None else [str(s) for s in sensors]
    start = time.perf_counter()
    recordings = _recordings(cfg)
    errors = cfg.get("errors", False)
    equivalent_white = cfg.get("equivalent_white", False)
    for key, flag in (("errors", errors), ("equivalent_white", equivalent_white)):
        if not isinstance(flag, bool):
            raise ConfigError(f"{key}: must be true or false, got {flag!r}")
    numbers = {key: cfg.get(key, default) for key, default in (
        ("max_lag_s", 3.0), ("min_correlated_fraction", 0.1),
        ("min_time_constant_periods", 5.0), ("min_increment_shape", 0.5))}
    for key, value in numbers.items():
        if isinstance(value, bool) or not isinstance(value, int | float):
            raise ConfigError(f"{key}: must be a number, got {value!r}")
    calibration = estimate_noise(recordings, evaluation, float(inflation), names,
                                 errors=errors, error_frame=str(cfg.get("error_frame",
                                                                        "sensor")),
                                 error_objects=str(cfg.get("error_objects", "target")),
                                 equivalent_white=equivalent_white,
                                 process_steps=str(cfg.get("process_steps", "sensor")),
                                 process_horizon=str(cfg.get("process_horizon", "step")),
                                 max_lag_s=float(numbers["max_lag_s"]),
                                 min_correlated_fraction=float(numbers["min_correlated_fraction"]),
                                 min_time_constant_periods=float(
                                     numbers["min_time_constant_periods"]),
                                 min_increment_shape=float(
                                     numbers["min_increment_shape"]))
    write_tracker_config(calibration, out, base)
    elapsed = time.perf_counter() - start
    table = calibration.table()
    lines = [f"{PROG}: {len(recordings)} drive(s), "
             f"{sum(d for _, d in calibration.recordings):.0f} s with ground truth, "
             f"inflation {calibration.inflation:g}, {elapsed:.1f} s"]
    lines.append(table.to_string(index=False, float_format=lambda v: f"{v:.4g}"))
    lines.append(f"wrote {out}")
    lines.append(f"use it: trackfw-run --config-dir={out.parent.parent} tracker={out.stem}")
    return "\n".join(lines)


@hydra.main(version_base=None, config_path=CONF_DIR, config_name="calibration")
def _main(cfg: DictConfig) -> None:
    print(report_errors(PROG, lambda: run(cfg)))


def main(argv: list[str] | None = None) -> None:
    """Console entry point (``trackfw-calibrate``); ``argv`` are Hydra overrides."""
    from trackfw.cli.simulate import register_configs

    register_configs(help_only=wants_help(argv))
    run_hydra(PROG, _main, argv, config_name="calibration")


if __name__ == "__main__":
    main()
