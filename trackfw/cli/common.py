"""Shared pieces of the command-line apps (the only modules that import Hydra)."""

from __future__ import annotations

import os
import sys
from collections.abc import Callable
from pathlib import Path
from typing import Any

import pandas as pd

import trackfw
from trackfw.atomic import write_atomic
from trackfw.errors import TrackfwError, clip, one_line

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


def run_hydra(prog: str, hydra_main: Callable[[], Any], argv: list[str] | None = None) -> None:
    """Run a ``@hydra.main`` function; Hydra's own errors (unknown option, bad override)
    become one line on stderr and exit status 2. ``HYDRA_FULL_ERROR=1`` keeps Hydra's
    traceback for debugging."""
    import yaml
    from hydra.errors import HydraException
    from omegaconf.errors import OmegaConfBaseException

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
