"""The house's floors: the tracker's hot path stands on the ground floor only, and the
tracker asks no component what it is (the components declare it)."""

from __future__ import annotations

import ast
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def test_importing_the_tracker_loads_no_pandas_and_no_file_format() -> None:
    code = ("import sys, trackfw.tracker; print(sorted(m for m in sys.modules if m == 'pandas' "
            "or m.startswith(('trackfw.recording', 'trackfw.pipeline', 'trackfw.faults'))))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True).stdout.strip()
    assert out == "[]"


def test_tracker_asks_no_component_what_it_is() -> None:
    tree = ast.parse((ROOT / "trackfw" / "tracker.py").read_text())
    calls = {node.func.id for node in ast.walk(tree)
             if isinstance(node, ast.Call) and isinstance(node.func, ast.Name)}
    assert not calls & {"isinstance", "issubclass", "hasattr", "getattr"}
    names = {node.attr for node in ast.walk(tree) if isinstance(node, ast.Attribute)}
    assert "gate_probability" not in names
    imported = {node.module for node in ast.walk(tree) if isinstance(node, ast.ImportFrom)}
    assert not {m for m in imported if m and m.startswith(("trackfw.recording", "pandas"))}
