"""Compose the shipped Hydra configs in Python, as the command-line apps do.

``compose(["scenario=bend", "association=pda"])`` is the config that
``trackfw-run scenario=bend association=pda`` runs with (before Hydra's own ``hydra``
node is resolved): the experiments and the tests compose through this one function.
"""

from __future__ import annotations

from collections.abc import Sequence

from omegaconf import DictConfig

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
