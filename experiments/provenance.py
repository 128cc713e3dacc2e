"""The line that says which code wrote a results file (shared by the experiments)."""

from __future__ import annotations

import platform
import subprocess
from pathlib import Path

import numpy as np

import trackfw

REPO = Path(__file__).resolve().parents[1]


def environment() -> str:
    """``trackfw VERSION, commit SHA[ (trackfw/ with uncommitted changes)]; Python ...,
    numpy ...``."""
    try:
        commit = subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=REPO,
                                capture_output=True, text=True, check=True).stdout.strip()
        dirty = subprocess.run(["git", "status", "--porcelain", "--", "trackfw"], cwd=REPO,
                               capture_output=True, text=True, check=True).stdout.strip()
        commit += " (trackfw/ with uncommitted changes)" if dirty else ""
    except (OSError, subprocess.CalledProcessError):
        commit = "unknown"
    return (f"trackfw {trackfw.__version__}, commit {commit}; Python "
            f"{platform.python_version()}, numpy {np.__version__}")
