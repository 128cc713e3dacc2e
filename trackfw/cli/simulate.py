"""``trackfw-simulate``: simulate a scenario into recording directories.

::

    trackfw-simulate scenario=highway seed=0 out=drives/
    trackfw-simulate scenario=bend scenario.repetitions=1 scenario.duration_s=20 out=drives/

A Hydra app (``conf/simulate.yaml``): ``scenario`` selects ``conf/scenario/NAME.yaml``,
any field of :class:`trackfw.simulate.ScenarioConfig` can be overridden as
``scenario.FIELD=VALUE``. Writes ``out/NAME-00``, ``out/NAME-01``, ... and prints a
one-line summary. A user error (bad config value, bad override, existing output)
prints ``trackfw-simulate: error: <message>`` on one line and exits with status 2,
before anything is written.
"""

from __future__ import annotations

import sys
import time
from pathlib import Path
from typing import NoReturn

import hydra
from hydra.core.config_store import ConfigStore
from omegaconf import DictConfig, OmegaConf
from omegaconf.errors import OmegaConfBaseException
from pydantic import ValidationError

from trackfw.cli.common import CONF_DIR, run_hydra, wants_help
from trackfw.errors import TrackfwError

PROG = "trackfw-simulate"


def register_configs(help_only: bool = False) -> None:
    """Register the code defaults of a scenario as the Hydra config ``scenario_defaults``.

    A primary config that lists ``scenario_defaults`` before ``scenario: NAME`` in its
    defaults gets every scenario field, so that ``scenario.FIELD=VALUE`` overrides
    work without ``+`` while the option files state only what differs. ``help_only``
    (a ``--help`` page, which shows no config): an empty node, without importing the
    simulator (its sensor models load pandas and scipy: a second of start-up).
    """
    if help_only:
        ConfigStore.instance().store(name="scenario_defaults", package="scenario", node={})
        return
    from trackfw.simulate import ScenarioConfig

    ConfigStore.instance().store(name="scenario_defaults", package="scenario",
                                 node=ScenarioConfig().model_dump(mode="json"))


def _fail(message: str) -> NoReturn:
    print(f"{PROG}: error: {' '.join(str(message).split())}", file=sys.stderr)
    sys.exit(2)


def run(cfg: DictConfig) -> str:
    """Simulate and write; return the one-line summary."""
    from trackfw.errors import ConfigError
    from trackfw.simulate import scenario_from_config, simulate_to_dir

    if OmegaConf.is_missing(cfg, "out") or cfg.get("out") in (None, ""):
        raise ConfigError(f"out: required, the directory receiving the recordings "
                          f"(e.g. {PROG} scenario=highway out=drives/)")
    data = OmegaConf.to_container(cfg.scenario, resolve=True)
    scenario = scenario_from_config(data if isinstance(data, dict) else None)  # type: ignore[arg-type]
    seed = cfg.seed
    if isinstance(seed, bool) or not isinstance(seed, int):
        raise ConfigError(f"seed: must be a non-negative integer, got {seed!r}")
    start = time.perf_counter()
    paths = simulate_to_dir(scenario, seed, str(cfg.out), format=str(cfg.format),
                            overwrite=bool(cfg.overwrite))
    elapsed = time.perf_counter() - start
    total = scenario.repetitions * scenario.duration_s
    names = paths[0].name if len(paths) == 1 else f"{paths[0].name}..{paths[-1].name}"
    return (f"{PROG}: wrote {len(paths)} recording(s) {names} ({total:.0f} s of drive, "
            f"seed {seed}) to {Path(str(cfg.out))} in {elapsed:.1f} s")


@hydra.main(version_base=None, config_path=CONF_DIR, config_name="simulate")
def _main(cfg: DictConfig) -> None:
    try:
        summary = run(cfg)
    except TrackfwError as err:
        _fail(str(err))
    except ValidationError as err:
        from trackfw.simulate import config_error

        _fail(str(config_error(err, "")))
    except OmegaConfBaseException as err:
        _fail(str(err).splitlines()[0] if str(err) else type(err).__name__)
    print(summary)


def main(argv: list[str] | None = None) -> None:
    """Console entry point (``trackfw-simulate``).

    Parameters
    ----------
    argv : list of str, optional
        Overrides (``["scenario=bend", "out=drives"]``); default ``sys.argv[1:]``.
    """
    register_configs(help_only=wants_help(argv))
    run_hydra(PROG, _main, argv, config_name="simulate")


if __name__ == "__main__":
    main()
