"""Building components from configuration: dicts, YAML files or composed Hydra configs.

A node with a ``_target_`` key names a class by its import path (any importable
module, so a user's own component plugs in by subclassing a family's base); its other
keys are the constructor's keyword arguments, built recursively. The library needs no
Hydra for this; the command-line apps pass their composed config here.
"""

from __future__ import annotations

import importlib
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from pydantic import ValidationError

from trackfw.errors import ConfigError, clip
from trackfw.yamlsafe import YamlBoundError, read_yaml_bounded


def _import(path: str, where: str) -> Any:
    module_name, _, attr = path.rpartition(".")
    if not module_name:
        raise ConfigError(f"{where}._target_: '{path}' is not an import path like "
                          f"'package.module.Class'")
    try:
        module = importlib.import_module(module_name)
    except (ImportError, TypeError, ValueError) as err:
        raise ConfigError(f"{where}._target_: cannot import module '{module_name}' "
                          f"({err})") from None
    try:
        return getattr(module, attr)
    except AttributeError:
        raise ConfigError(f"{where}._target_: module '{module_name}' has no '{attr}'") from None


def _format_validation(err: ValidationError, where: str) -> str:
    parts = []
    for e in err.errors():
        loc = ".".join(str(p) for p in e["loc"])
        field = f"{where}.{loc}" if loc else where
        value = e.get("input")
        shown = "" if isinstance(value, Mapping) else f" (got {clip(value)})"
        msg = str(e["msg"]).removeprefix("Value error, ")
        parts.append(f"{field}: {msg}{shown}")
    return "; ".join(parts)


def build(node: Any, where: str = "config") -> Any:
    """Recursively instantiate every ``_target_`` node of ``node``.

    Raises
    ------
    ConfigError
        Naming the dotted path of the bad field and its value.
    """
    if hasattr(node, "_content") or type(node).__name__ in ("DictConfig", "ListConfig"):
        from omegaconf import OmegaConf  # only when given an OmegaConf node
        node = OmegaConf.to_container(node, resolve=True)
    if isinstance(node, Mapping):
        built = {k: build(v, f"{where}.{k}") for k, v in node.items() if k != "_target_"}
        if "_target_" not in node:
            return built
        cls = _import(str(node["_target_"]), where)
        try:
            return cls(**built)
        except ValidationError as err:
            raise ConfigError(_format_validation(err, where)) from None
        except TypeError as err:
            raise ConfigError(f"{where}: {err}") from None
    if isinstance(node, list | tuple):
        return [build(v, f"{where}[{i}]") for i, v in enumerate(node)]
    return node


def load_yaml(path: str | Path) -> Any:
    """Read a YAML file safely (no code execution) and within bounds
    (:mod:`trackfw.yamlsafe`), naming the file on error."""
    p = Path(path)
    try:
        return read_yaml_bounded(p)
    except FileNotFoundError:
        raise ConfigError(f"{p}: no such config file") from None
    except (YamlBoundError, UnicodeDecodeError) as err:
        raise ConfigError(f"{p}: {err}") from None


def build_tracker(config: Any) -> Any:
    """A :class:`trackfw.Tracker` from a dict, a YAML path or a composed Hydra config.

    ``config`` is the tracker node itself (with ``_target_: trackfw.Tracker``); a node
    without ``_target_`` is taken as the keyword arguments of :class:`trackfw.Tracker`.
    """
    from trackfw.tracker import Tracker

    if isinstance(config, str | Path):
        config = load_yaml(config)
    built = build(config, "tracker")
    if isinstance(built, Mapping):
        try:
            built = Tracker(**built)
        except ValidationError as err:
            raise ConfigError(_format_validation(err, "tracker")) from None
    if not isinstance(built, Tracker):
        raise ConfigError(f"tracker._target_: builds {type(built).__name__}, not a Tracker")
    return built
