"""``trackfw-run``: track recordings (or a simulated scenario) and score them as the paper.

Writes into the Hydra run directory: ``metrics.csv``, ``availability.csv``,
``mot_metrics.csv``, ``gospa.parquet``, ``consistency.csv``, ``runtime.csv``,
``tracks.parquet``, ``ground_truth.parquet`` and the figures ``components.png``,
``ego_trajectory.png``, ``birds_eye.png`` and ``track_identity.png``. Every file is
written atomically, after all the work succeeded, and ``manifest.json`` last: the
output policy of :mod:`trackfw.manifest` (an earlier run's manifest and ``metrics.csv``
are removed first; ``skip_done`` trusts only a manifest of the same config, input and
trackfw code).
"""

from __future__ import annotations

import logging
from pathlib import Path
from typing import TYPE_CHECKING, Any

import hydra
import numpy as np
from hydra.core.hydra_config import HydraConfig
from omegaconf import DictConfig, OmegaConf

from trackfw.atomic import write_atomic
from trackfw.builder import build, build_tracker
from trackfw.cli.common import (
    CONF_DIR,
    report_errors,
    run_hydra,
    wants_help,
    write_csv,
    write_parquet,
)
from trackfw.errors import ConfigError, TrackfwError
from trackfw.manifest import code_digest, input_digest, invalidate, verify, write_manifest

if TYPE_CHECKING:
    from trackfw.faults import RecordingFault, TransportFault
    from trackfw.pipeline import RunResult

log = logging.getLogger("trackfw.run")


def _recordings(cfg: DictConfig) -> tuple[str, list]:  # type: ignore[type-arg]
    from trackfw.pipeline import load_recordings

    policy = cfg.data.get("on_invalid_rows", "error")
    if policy not in ("error", "drop"):
        raise ConfigError(f"data.on_invalid_rows: expected 'error' or 'drop', got {policy!r}")
    if cfg.data.path:
        path = Path(str(cfg.data.path))
        min_score = cfg.data.get("min_score")
        if min_score is not None and (isinstance(min_score, bool)
                                      or not isinstance(min_score, int | float)):
            raise ConfigError(f"data.min_score: expected a number or null, got {min_score!r}")
        node = cfg.data.get("limits")
        bounds = {} if node is None else (OmegaConf.to_container(node, resolve=True)
                                          if OmegaConf.is_config(node) else node)
        if not isinstance(bounds, dict):
            raise ConfigError(f"data.limits: expected a mapping, got {bounds!r}")
        limits = build({"_target_": "trackfw.recording.LoaderLimits",
                        **{k: v for k, v in bounds.items() if v is not None}}, "data.limits")
        recs = load_recordings(path, on_invalid_rows=policy, min_score=min_score,
                               limits=limits, strict=_strict(cfg))
        return path.resolve().name, recs
    from trackfw.simulate import scenario_from_config, simulate

    node = OmegaConf.to_container(cfg.scenario, resolve=True)
    if not isinstance(node, dict):
        raise ConfigError(f"scenario: expected a mapping, got {node!r}")
    scenario = scenario_from_config({str(k): v for k, v in node.items()})
    name = HydraConfig.get().runtime.choices.get("scenario", "scenario")
    return str(name), simulate(scenario, _seed(cfg))


def _strict(cfg: DictConfig) -> bool:
    strict = cfg.data.get("strict", False)
    if not isinstance(strict, bool):
        raise ConfigError(f"data.strict: expected true or false, got {strict!r}")
    return strict


def _sensors(cfg: DictConfig) -> list[str] | None:
    node = cfg.data.get("sensors")
    if not node:
        return None
    return [str(node)] if isinstance(node, str | int) else [str(s) for s in node]


def _seed(cfg: DictConfig) -> int:
    seed = cfg.seed
    if isinstance(seed, bool) or not isinstance(seed, int):
        raise ConfigError(f"seed: expected an integer, got {seed!r}")
    return seed


def _faults(cfg: DictConfig) -> dict[str, RecordingFault | TransportFault]:
    """``faults.NAME`` nodes (``+faults=radar_blackout``, conf/faults/), built and checked.

    :mod:`trackfw.faults` is imported only when ``+faults=`` is given."""
    node = cfg.get("faults")
    if node is None:
        return {}
    from trackfw.faults import from_config

    return from_config(OmegaConf.to_container(node, resolve=True)
                       if OmegaConf.is_config(node) else node)


def run(cfg: DictConfig) -> float:
    """One run; returns its tuning objective (``cfg.tuning``, docs/tuning.md): the value
    a sweeper (``hydra/sweeper=optuna``) minimises."""
    from trackfw.cli.tuning import scaled_tracker, tuning_config
    from trackfw.evaluation import EvaluationConfig, format_mse_table
    from trackfw.evaluation.mot import format_mot_table
    from trackfw.evaluation.objective import objective, objective_from_dir
    from trackfw.pipeline import track_and_score

    out = Path(HydraConfig.get().runtime.output_dir)
    config_text = OmegaConf.to_yaml(cfg)
    input_sha = input_digest(str(cfg.data.path) if cfg.data.path else None)
    tuning, scales = tuning_config(cfg)
    if cfg.skip_done and verify(out, config_text, input_sha, code_digest()):
        print(f"already done (skip_done=true): {out}")
        return _objective(lambda: objective_from_dir(out, tuning), tuning.objective)
    _preflight(out)
    invalidate(out, OUTPUTS)
    viz = _viz(cfg)
    tracker_node = OmegaConf.to_container(cfg.tracker, resolve=True)
    if scales:
        tracker_node = scaled_tracker(tracker_node, scales)
    tracker = build_tracker(tracker_node)
    evaluation = build({"_target_": "trackfw.evaluation.EvaluationConfig",
                        **OmegaConf.to_container(cfg.evaluation, resolve=True)},  # type: ignore[dict-item]
                       "evaluation")
    if not isinstance(evaluation, EvaluationConfig):
        raise ConfigError("evaluation: not an EvaluationConfig")
    oosm = build({"_target_": "trackfw.sequencing.OosmConfig",
                  **OmegaConf.to_container(cfg.data.oosm, resolve=True)},  # type: ignore[dict-item]
                 "data.oosm")
    plan = _faults(cfg)
    scenario, recordings = _recordings(cfg)
    transport = None
    if plan:
        from trackfw.faults import inject

        recordings, transport = inject(recordings, plan, seed=_seed(cfg))
        print(f"faults injected: {', '.join(plan)}")
    result = track_and_score(tracker, recordings, scenario, evaluation, progress=_progress(cfg),
                             sensors=_sensors(cfg), oosm=oosm, transport=transport,
                             strict=_strict(cfg))
    write_parquet(result.tracks, out / "tracks.parquet")
    write_parquet(result.ground_truth, out / "ground_truth.parquet")
    write_csv(result.availability, out / "availability.csv")
    write_csv(result.mot, out / "mot_metrics.csv")
    write_parquet(result.gospa, out / "gospa.parquet")
    write_csv(result.consistency, out / "consistency.csv")
    write_csv(result.runtime_table(scenario), out / "runtime.csv")
    write_atomic(out / "config.yaml", lambda p: p.write_text(config_text))
    extra = []
    if scales:   # the tracker the scales made, ready to be a conf/tracker/ option
        write_atomic(out / "tuned_tracker.yaml",
                     lambda p: p.write_text(OmegaConf.to_yaml(OmegaConf.create(tracker_node))))
        extra.append("tuned_tracker.yaml")
    figures = (_figures(result, recordings, out, evaluation.mot.max_distance_m)
               if cfg.figures else [])
    if viz == "rerun":
        print(f"scene: {_scene(result, recordings[0], out / 'scene.rrd')}")
        extra.append("scene.rrd")
    write_csv(result.metrics, out / "metrics.csv")
    write_manifest(out, [*DATA_OUTPUTS, *extra, *(p.name for p in figures), "metrics.csv"],
                   config_text, input_sha, code_digest())   # last: a complete run
    total_s = sum(r.duration_s for r in recordings)
    print(f"{scenario}: {len(recordings)} run(s), {total_s:.0f} s of drive, "
          f"tracking {sum(result.runtime_s.values()):.2f} s")
    print(format_mse_table(result.metrics))
    print(result.availability.to_string(index=False))
    print("multi-object metrics (every scored object; mot_metrics.csv):")
    print(format_mot_table(result.mot))
    value = _objective(lambda: objective(result.metrics, result.mot, result.consistency,
                                         tuning), tuning.objective)
    print(f"outputs: {out}")
    return value


def _figures(result: RunResult, recordings: list, out: Path,  # type: ignore[type-arg]
             max_distance_m: float) -> list[Path]:
    """The figures of the first run; a figure that cannot be drawn is reported in one
    line and the others are still drawn."""
    from trackfw.evaluation.consistency import match_pairs
    from trackfw.evaluation.mot import scored_scene
    from trackfw.pipeline import FUSION
    from trackfw.plotting import (
        plot_birds_eye,
        plot_components,
        plot_ego_trajectory,
        plot_track_identity,
    )

    rec = recordings[0]
    first = rec.name

    def identity(path: Path) -> Path:
        scene = scored_scene(result.scenes[FUSION][first], max_distance_m)
        gi, hi = match_pairs(scene.gt_frame, scene.gt_xy, scene.hyp_frame, scene.hyp_xy,
                             max_distance_m)
        held = np.full(scene.gt_id.size, -1, dtype=np.int64)
        held[gi] = scene.hyp_id[hi]
        return plot_track_identity(scene.frame_t[scene.gt_frame], scene.gt_id, held, path)

    max_range = max(s.max_range_m for s in rec.sensors.values())
    steps = [
        ("components.png", lambda p: plot_components(
            result.per_frame[result.per_frame["run"] == first], path=p)),
        ("ego_trajectory.png", lambda p: plot_ego_trajectory(rec, p)),
        ("birds_eye.png", lambda p: plot_birds_eye(
            result.tracks[result.tracks["run"] == first],
            result.ground_truth[result.ground_truth["run"] == first], p,
            max_range_m=min(max_range, 120.0))),
        ("track_identity.png", identity),
    ]
    written = []
    for name, draw in steps:
        try:
            written.append(draw(out / name))
        except (ValueError, KeyError, TrackfwError) as err:
            print(f"figure {name} not drawn: {err}")
    return written


DATA_OUTPUTS = ("tracks.parquet", "ground_truth.parquet", "availability.csv",
                "mot_metrics.csv", "gospa.parquet", "consistency.csv", "runtime.csv",
                "config.yaml")
FIGURES = ("components.png", "ego_trajectory.png", "birds_eye.png", "track_identity.png")
OPTIONAL_OUTPUTS = ("tuned_tracker.yaml", "scene.rrd")   # with tuning.scale, viz=rerun
OUTPUTS = (*DATA_OUTPUTS, *FIGURES, *OPTIONAL_OUTPUTS, "metrics.csv")
"""Every file a run may write, but its manifest."""


def _preflight(out: Path) -> None:
    """Refuse, before any work, a run directory where an output cannot be written: a
    directory (or anything but a file) in place of an output file."""
    if out.exists() and not out.is_dir():
        raise TrackfwError(f"{out}: the run directory is not a directory")
    for name in (*OUTPUTS, "manifest.json"):
        p = out / name
        if p.exists() and not p.is_file():
            raise TrackfwError(f"{p}: an output of the run, but not a regular file there "
                               "(remove it or choose another hydra.run.dir)")


def _objective(compute: Any, name: str) -> float:
    """The run's tuning objective, printed; NaN (a failed trial for a sweeper, never a
    failed run) when this run's tables cannot give it, e.g. ``mse_ratio`` without a
    Cartesian raw sensor to compare the fusion with."""
    try:
        value = float(compute())
    except TrackfwError as err:
        print(f"tuning objective ({name}): n/a ({err})")
        return float("nan")
    why = (" (undefined on this run: a term of it lacks scored frames, e.g. no frame of the "
           "followed target, or a raw sensor that measures a component; docs/tuning.md)"
           if value == float("inf") else "")
    print(f"tuning objective ({name}): {value:.4g}{why}")
    return value


def _viz(cfg: DictConfig) -> str | None:
    """``viz``: null, or ``rerun`` (the first run's scene as ``scene.rrd``, docs/viewer.md);
    the rerun SDK is checked before anything runs."""
    value = cfg.get("viz")
    if value is None:
        return None
    if value != "rerun":
        raise ConfigError(f"viz: expected null or 'rerun', got {value!r}")
    from trackfw.viz import require_rerun

    require_rerun()
    return "rerun"


def _progress(cfg: DictConfig) -> bool:
    """``progress``: true/false, or null (the default): on when stderr is a terminal."""
    import sys

    value = cfg.get("progress")
    if value is None:
        return sys.stderr.isatty()
    if not isinstance(value, bool):
        raise ConfigError(f"progress: expected true, false or null, got {value!r}")
    return value


def _scene(result: RunResult, rec: Any, path: Path) -> Path:
    """The scene of the run of ``rec`` as a rerun recording (trackfw.viz)."""
    from trackfw.viz import write_scene

    g = result.gospa
    return write_scene(path, result.tracks[result.tracks["run"] == rec.name],
                       result.ground_truth[result.ground_truth["run"] == rec.name], rec,
                       g[(g["run"] == rec.name) & (g["source"] == "fusion")])


@hydra.main(version_base=None, config_path=CONF_DIR, config_name="config")
def _main(cfg: DictConfig) -> float:
    return float(report_errors("trackfw-run", lambda: run(cfg)))


def main(argv: list[str] | None = None) -> None:
    """Console entry point (``trackfw-run``); ``argv`` are Hydra overrides."""
    from trackfw.cli.simulate import register_configs

    register_configs(help_only=wants_help(argv))
    run_hydra("trackfw-run", _main, argv, config_name="config")


if __name__ == "__main__":
    main()
