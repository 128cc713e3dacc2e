"""The ``tuning`` node of ``trackfw-run``: what a run returns to a sweeper, and the scale
factors a sweeper searches (docs/tuning.md).

::

    tuning:
      objective: mse_ratio          # trackfw.evaluation.objective.TuningConfig
      scale:                        # NAME: {paths: [...], index: [...], factor: F}
        radar_N: {paths: [tracker.sensors.radar.measurement_noise_var], factor: 1.0}

Each scale multiplies the tracker fields at ``paths`` (dotted, under ``tracker.``; a
list entry by its position, ``tracker.motion.models.0.accel_noise_psd``) by ``factor``,
before the tracker is built: a number, or the entries ``index`` of a list (default all).
A sweeper searches ``tuning.scale.NAME.factor`` (one number) where the field itself is a
list (a noise matrix's diagonal).
"""

from __future__ import annotations

import copy
import math
from typing import Any

from omegaconf import DictConfig, OmegaConf

from trackfw.builder import build
from trackfw.errors import ConfigError
from trackfw.evaluation.objective import TuningConfig

__all__ = ["scaled_tracker", "tuning_config"]

_SCALE_KEYS = {"paths", "index", "factor"}


def tuning_config(cfg: DictConfig) -> tuple[TuningConfig, dict[str, dict[str, Any]]]:
    """The objective's config and the scales of ``cfg.tuning`` (both empty by default)."""
    node = cfg.get("tuning")
    data = OmegaConf.to_container(node, resolve=True) if node is not None else {}
    if not isinstance(data, dict):
        raise ConfigError(f"tuning: expected a mapping, got {data!r}")
    data = {str(k): v for k, v in data.items()}
    scales = data.pop("scale", None) or {}
    if not isinstance(scales, dict):
        raise ConfigError(f"tuning.scale: expected a mapping NAME: {{paths, index, factor}}, "
                          f"got {scales!r}")
    config = build({"_target_": "trackfw.evaluation.objective.TuningConfig", **data}, "tuning")
    assert isinstance(config, TuningConfig)
    checked = {}
    for name, s in scales.items():
        where = f"tuning.scale.{name}"
        if not isinstance(s, dict) or not set(s) <= _SCALE_KEYS or "paths" not in s:
            raise ConfigError(f"{where}: expected a mapping with paths (and index, factor), "
                              f"got {s!r}")
        factor = s.get("factor", 1.0)
        if isinstance(factor, bool) or not isinstance(factor, int | float) \
                or not (math.isfinite(factor) and factor > 0):
            raise ConfigError(f"{where}.factor: expected a number > 0, got {factor!r}")
        paths = s["paths"]
        if not isinstance(paths, list) or not paths or not all(
                isinstance(p, str) and p.startswith("tracker.") for p in paths):
            raise ConfigError(f"{where}.paths: expected a list of fields under tracker., "
                              f"got {paths!r}")
        index = s.get("index")
        if index is not None and not (isinstance(index, list) and all(
                isinstance(i, int) and not isinstance(i, bool) for i in index)):
            raise ConfigError(f"{where}.index: expected a list of integers or null, "
                              f"got {index!r}")
        checked[str(name)] = {"paths": paths, "index": index, "factor": float(factor)}
    return config, checked


def scaled_tracker(tracker: Any, scales: dict[str, dict[str, Any]]) -> dict[str, Any]:
    """The tracker node (a container) with every scale applied (a copy)."""
    node = copy.deepcopy(tracker)
    for name, s in scales.items():
        for path in s["paths"]:
            where = f"tuning.scale.{name}.paths: {path}"
            parent: Any = {"tracker": node}
            keys: list[Any] = path.split(".")
            for depth, key in enumerate(keys):
                if isinstance(parent, list) and key.isdigit() and int(key) < len(parent):
                    keys[depth] = int(key)
                elif not isinstance(parent, dict) or key not in parent:
                    raise ConfigError(f"{where}: no such field in the composed config")
                if depth < len(keys) - 1:
                    parent = parent[keys[depth]]
            leaf = keys[-1]
            value = parent[leaf]
            if isinstance(value, list):
                picks = range(len(value)) if s["index"] is None else s["index"]
                for i in picks:
                    if not -len(value) <= i < len(value):
                        raise ConfigError(f"tuning.scale.{name}.index: {i} is out of range "
                                          f"for {path} (length {len(value)})")
                    value[i] = _number(value[i], where) * s["factor"]
            else:
                if s["index"] is not None:
                    raise ConfigError(f"tuning.scale.{name}.index: {path} is a number, "
                                      f"not a list")
                parent[leaf] = _number(value, where) * s["factor"]
    return node


def _number(v: Any, where: str) -> float:
    if isinstance(v, bool) or not isinstance(v, int | float):
        raise ConfigError(f"{where}: expected numbers to scale, got {v!r}")
    return float(v)
