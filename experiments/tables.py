"""What every report step checks first: the tables its compute step writes are there."""

from __future__ import annotations

import shlex
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    import pandas as pd


def require(directory: Path, names: tuple[str, ...], command: str) -> None:
    """Exit with one line naming the first missing table of ``directory`` and the compute
    command that writes it."""
    for name in names:
        if not (directory / name).is_file():
            raise SystemExit(f"report.py: error: {directory / name} is missing: run "
                             f"{command} first")


def markdown_table(df: pd.DataFrame, float_format: str = ".3f") -> str:
    """``df`` as a Markdown table; floats with ``float_format``."""
    cols = list(df.columns)
    lines = ["| " + " | ".join(cols) + " |", "|" + "---|" * len(cols)]
    for _, row in df.iterrows():
        lines.append("| " + " | ".join(f"{v:{float_format}}" if isinstance(v, float) else str(v)
                                       for v in (row[c] for c in cols)) + " |")
    return "\n".join(lines)


ANALYSIS_MARKER = "<!-- analysis -->"


def write_keeping_analysis(out: Path, text: str) -> Path:
    """Write ``text`` to ``out``, keeping the hand-written analysis after the
    :data:`ANALYSIS_MARKER` of the file already there (the marker included)."""
    if out.is_file() and ANALYSIS_MARKER in out.read_text():
        text += ANALYSIS_MARKER + out.read_text().split(ANALYSIS_MARKER, 1)[1]
    out.write_text(text)
    return out


def no_arguments(doc: str | None) -> None:
    """The command line of a script that takes no argument: ``--help`` prints ``doc``
    (its module docstring) and exits; any argument is refused (exit 2), so that a
    mistyped option never starts the run it was meant to change."""
    import argparse

    argparse.ArgumentParser(description=doc,
                            formatter_class=argparse.RawDescriptionHelpFormatter).parse_args()


def command_line(script: str, argv: Sequence[str] | None) -> str:
    """The command that regenerates a table: ``python SCRIPT`` and its arguments
    (``argv``, else this process's), quoted for a shell."""
    args = argv if argv is not None else sys.argv[1:]
    return f"python {script}" + "".join(f" {shlex.quote(a)}" for a in args)


def publish(text: str, path: Path | None) -> int:
    """``text`` written to ``path`` (when given) and printed; 0, a script's exit code."""
    if path is not None:
        path.write_text(text)
    print(text)
    return 0
