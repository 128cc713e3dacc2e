"""Shared pieces of the command-line apps (the only modules that import Hydra)."""

from __future__ import annotations

import os
import sys
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING, Any

import trackfw
from trackfw.atomic import write_atomic
from trackfw.errors import TrackfwError, clip, one_line

if TYPE_CHECKING:
    import pandas as pd

CONF_DIR = trackfw.CONF_DIR


def hydra_message(err: BaseException) -> str:
    """Hydra's (multi-line) message on one line, without the config search path."""
    out = ""
    item = False
    for raw in str(err).splitlines():
        line = raw.strip()
        if line.startswith("Config search path"):
            break
        if line:
            is_item = raw.startswith("\t")
            out = line if not out else out + (", " if item and is_item else " ") + line
            item = is_item
    out = out or type(err).__name__
    override = getattr(err, "override", None)
    if isinstance(override, str) and override not in out:
        out = f"cannot parse override {override!r}: {out}"
    cause: Any = err.__cause__
    if cause is not None and str(cause).strip():
        first = str(cause).strip().splitlines()[0]
        if first not in out:
            out += f" ({first})"
    return out


HELP_FLAGS = ("--help", "-h", "--hydra-help")


def wants_help(argv: list[str] | None = None) -> bool:
    """Whether the command line only asks for a help page or the version (nothing is
    run, no config is composed with the simulator's defaults)."""
    args = sys.argv[1:] if argv is None else argv
    return any(a in (*HELP_FLAGS, "--version") for a in args)


def group_options(group: str) -> str:
    """The options of a config group of the shipped configs, ``a, b, c`` (the help
    pages' ``${trackfw_options:GROUP}``)."""
    return ", ".join(sorted(p.stem for p in (Path(CONF_DIR) / group).glob("*.yaml")))


def print_help(prog: str, config_name: str, overrides: list[str]) -> None:
    """The app's help page: its config's ``hydra.help.template``, composed with
    ``overrides`` (so that it names the options chosen).

    Hydra's own ``--help`` lists every group of every plugin by composing the config
    once per group (over a second here); this page names the groups itself."""
    import string

    from hydra import compose, initialize_config_dir
    from omegaconf import OmegaConf

    with initialize_config_dir(config_dir=CONF_DIR, version_base=None, job_name=prog):
        cfg = compose(config_name, overrides=overrides, return_hydra_config=True)
    template = string.Template(str(cfg.hydra.help.template))
    print(template.safe_substitute(CONFIG=OmegaConf.to_yaml(cfg, resolve=False)))


def run_hydra(prog: str, hydra_main: Callable[[], Any], argv: list[str] | None = None,
              config_name: str | None = None) -> None:
    """Run a ``@hydra.main`` function; Hydra's own errors (unknown option, bad override)
    become one line on stderr and exit status 2. ``HYDRA_FULL_ERROR=1`` keeps Hydra's
    traceback for debugging. ``--version`` prints trackfw's version (not Hydra's);
    ``--help`` / ``-h`` print the app's page (:func:`print_help` of ``config_name``)."""
    import yaml
    from hydra.errors import HydraException
    from omegaconf import OmegaConf
    from omegaconf.errors import OmegaConfBaseException

    args = sys.argv[1:] if argv is None else argv
    if "--version" in args:
        import hydra

        print(f"{prog} (trackfw {trackfw.__version__}, Hydra {hydra.__version__})")
        return
    OmegaConf.register_new_resolver("trackfw_options", group_options, replace=True)
    OmegaConf.register_new_resolver("trackfw_version", lambda: trackfw.__version__,
                                    replace=True)
    if config_name is not None and any(a in ("--help", "-h") for a in args):
        try:
            print_help(prog, config_name, [a for a in args if not a.startswith("-")])
        except (HydraException, OmegaConfBaseException) as err:
            print(f"{prog}: error: {hydra_message(err)}", file=sys.stderr)
            sys.exit(2)
        return
    saved_argv = sys.argv
    if argv is not None:
        sys.argv = [sys.argv[0] if sys.argv else prog, *argv]
    full = os.environ.get("HYDRA_FULL_ERROR") == "1"
    os.environ["HYDRA_FULL_ERROR"] = "1"   # let composition errors reach us
    try:
        hydra_main()
    except (HydraException, OmegaConfBaseException, yaml.YAMLError) as err:
        if full:
            raise
        print(f"{prog}: error: {one_line(hydra_message(err))}", file=sys.stderr)
        sys.exit(2)
    except OSError as err:       # Hydra creating the run directory (a file there, no rights)
        if full:
            raise
        print(f"{prog}: error: {os_message(err)}", file=sys.stderr)
        sys.exit(2)
    except KeyboardInterrupt:
        print(f"{prog}: interrupted", file=sys.stderr)
        sys.exit(130)
    finally:
        sys.argv = saved_argv
        if not full:
            os.environ.pop("HYDRA_FULL_ERROR", None)


def os_message(err: OSError) -> str:
    """An ``OSError`` of the file system (a file where a directory goes, no permission,
    a full disk) as one line naming the path."""
    where = f"{clip(str(err.filename))}: " if err.filename is not None else ""
    return one_line(f"{where}{err.strerror or type(err).__name__}")


def report_errors(prog: str, fn: Callable[[], Any]) -> Any:
    """Run ``fn``: the message policy of the command-line apps (docs/reliability.md).

    A :class:`TrackfwError` or an ``OSError`` (the file system: an output directory that
    is a file, a directory that cannot be read or written) becomes one line on stderr
    and exit status 2; Ctrl-C one line and exit status 130. No traceback.
    """
    try:
        return fn()
    except TrackfwError as err:
        print(f"{prog}: error: {err}", file=sys.stderr)
        sys.exit(2)
    except OSError as err:
        print(f"{prog}: error: {os_message(err)}", file=sys.stderr)
        sys.exit(2)
    except KeyboardInterrupt:
        print(f"{prog}: interrupted", file=sys.stderr)
        sys.exit(130)


def write_csv(df: pd.DataFrame, path: Path) -> None:
    """``df`` as CSV at ``path``, atomically (a run killed midway leaves no file that
    looks complete)."""
    write_atomic(path, lambda p: df.to_csv(p, index=False))


def write_parquet(df: pd.DataFrame, path: Path) -> None:
    """``df`` as Parquet at ``path``, atomically."""
    write_atomic(path, lambda p: df.to_parquet(p, index=False))
