"""Compose the shipped Hydra configs in Python, as the command-line apps do.

``compose(["scenario=bend", "association=pda"])`` is the config that
``trackfw-run scenario=bend association=pda`` runs with (before Hydra's own ``hydra``
node is resolved): the experiments and the tests compose through this one function;
``tracker_node(overrides)`` is its tracker node as a plain dict (``trackfw.build`` takes
it).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from omegaconf import DictConfig, OmegaConf

from trackfw.cli.simulate import register_configs
from trackfw.resources import CONF_DIR


def compose(overrides: Sequence[str] = (), config_name: str = "config",
            config_dir: str = CONF_DIR) -> DictConfig:
    """The composed config ``config_name`` of ``config_dir`` with ``overrides``.

    Parameters
    ----------
    overrides : sequence of str
        Hydra overrides, exactly as on the command line (``"tracker=best"``, ``"seed=3"``).
    config_name : str
        The primary config: ``"config"`` (``trackfw-run``), ``"simulate"``
        (``trackfw-simulate``) or ``"calibration"`` (``trackfw-calibrate``).
    config_dir : str
        The config directory (default: the shipped ``trackfw.CONF_DIR``).
    """
    from hydra import compose as hydra_compose
    from hydra import initialize_config_dir

    register_configs()
    with initialize_config_dir(config_dir=config_dir, version_base=None):
        return hydra_compose(config_name=config_name, overrides=list(overrides))


def tracker_node(overrides: Sequence[str] = ()) -> dict[str, Any]:
    """The resolved ``tracker`` node of ``compose(overrides)`` as a plain dict: the
    tracker ``trackfw-run`` with ``overrides`` builds (``trackfw.build(tracker_node(...))``)."""
    node = OmegaConf.to_container(compose(overrides).tracker, resolve=True)
    assert isinstance(node, dict)
    return node  # type: ignore[return-value]
