"""What every report step checks first: the tables its compute step writes are there."""

from __future__ import annotations

from pathlib import Path


def require(directory: Path, names: tuple[str, ...], command: str) -> None:
    """Exit with one line naming the first missing table of ``directory`` and the compute
    command that writes it."""
    for name in names:
        if not (directory / name).is_file():
            raise SystemExit(f"report.py: error: {directory / name} is missing: run "
                             f"{command} first")
