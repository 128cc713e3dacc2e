"""The hostile-input corpus (``tests/hostile/cases/``, made by tests/hostile/make_corpus.py).

Every case runs ``trackfw-run`` on its input in a child process limited to 10 CPU
seconds and 1 GB of memory beyond what it inherits (tests/hostile/runner.py) and must:
exit with the status it states (0: valid but odd, 2: refused, 130: interrupted), print
no traceback and at most one line of message (the error on stderr, or one warning
logged; Hydra's INFO log lines aside) holding the case's fragment, and leave an output
directory that looks complete (a manifest that matches every output) exactly when it
exits 0.
docs/reliability.md lists the corpus.
"""

from __future__ import annotations

import os
import re
import shutil
import sys
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pandas as pd
import pyarrow.parquet as pq
import pytest
import yaml
from hostile_runner import CPU_S, MEMORY, Runner

from trackfw.manifest import verify

HOSTILE = Path(__file__).resolve().parent / "hostile"
CASES = sorted(p for p in (HOSTILE / "cases").iterdir() if (p / "case.yaml").is_file())
LOG_LINE = re.compile(r"^\[[^\]]*\]\[[^\]]*\]\[(INFO|DEBUG)\] - ")
WARNING_LINE = re.compile(r"^\[[^\]]*\]\[[^\]]*\]\[(WARNING|ERROR|CRITICAL)\] - ")
IS_ROOT = hasattr(os, "geteuid") and os.geteuid() == 0


@pytest.fixture(scope="module")
def runner() -> Iterator[Runner]:
    r = Runner()
    yield r
    r.close()


def _argv(argv: list[str], tmp: Path) -> list[str]:
    out = [a.replace("{tmp}", str(tmp)) for a in argv]
    keys = {a.split("=", 1)[0].lstrip("+~") for a in out}
    base = [f"data.path={tmp / 'input'}"]
    if "hydra.run.dir" not in keys:
        base.append(f"hydra.run.dir={tmp / 'out'}")
    if "figures" not in keys:
        base.append("figures=false")
    return [*base, *out]


def _setup(step: dict[str, Any], tmp: Path, runner: Runner) -> None:
    (verb, arg), = step.items()
    if verb == "write":
        (tmp / arg[0]).parent.mkdir(parents=True, exist_ok=True)
        (tmp / arg[0]).write_text(arg[1])
    elif verb == "symlink":
        (tmp / arg[0]).unlink(missing_ok=True)
        (tmp / arg[0]).symlink_to(arg[1])
    elif verb == "move":
        (tmp / arg[1]).parent.mkdir(parents=True, exist_ok=True)
        (tmp / arg[0]).rename(tmp / arg[1])
    elif verb == "mkdir":
        (tmp / arg).mkdir(parents=True)
    elif verb == "chmod":
        (tmp / arg[0]).chmod(arg[1])
    elif verb == "fifo":
        os.mkfifo(tmp / arg)
    elif verb == "remove":
        (tmp / arg).unlink()
    elif verb == "pad":
        with open(tmp / arg[0], "a") as f:
            f.write("# " + "x" * (arg[1] - 3) + "\n")
    elif verb == "edit-cell":
        path, row, col, value = arg
        df = pd.read_csv(tmp / path, dtype=str, keep_default_na=False)
        df.loc[row, col] = value
        df.to_csv(tmp / path, index=False)
    elif verb == "run":                  # a complete run first, in the same directory
        res = runner.run(_argv(list(arg), tmp), tmp)
        assert res["code"] == 0, res["stderr"]
        assert verify(tmp / "out")
    else:
        raise AssertionError(f"unknown set-up step {verb!r}")


def _restore_permissions(tmp: Path) -> None:
    for p in [tmp, *tmp.rglob("*")]:
        if p.is_dir() and not p.is_symlink():
            p.chmod(0o755)


def test_the_corpus_is_large_and_regenerated_by_the_script(tmp_path: Path) -> None:
    """At least 60 cases; the committed files are what the script makes."""
    assert len(CASES) >= 60
    sys.path.insert(0, str(HOSTILE))
    try:
        import make_corpus
    finally:
        sys.path.remove(str(HOSTILE))
    made = make_corpus.generate(tmp_path / "cases")
    assert [p.name for p in made] == [p.name for p in CASES]
    for case in CASES:
        for f in sorted(p for p in case.rglob("*") if p.is_file()):
            twin = tmp_path / "cases" / f.relative_to(HOSTILE / "cases")
            assert twin.is_file(), f
            assert _content(twin) == _content(f), f


def _content(path: Path) -> object:
    """A file's bytes, except for what pyarrow wrote: its bytes name the pyarrow version
    that wrote it and differ between versions (pyarrow 27 writes other bytes than 26
    did). A file that starts as Parquet, whatever its name: a valid one's row count and
    schema; one that is not (the truncated case) its length."""
    data = path.read_bytes()
    if data[:4] == b"PAR1":
        try:
            meta = pq.ParquetFile(path).metadata
            return meta.num_rows, meta.schema.to_arrow_schema()
        except Exception:
            return "not a complete Parquet file", len(data)
    return data


@pytest.mark.parametrize("case", CASES, ids=[p.name for p in CASES])
def test_hostile_case(case: Path, tmp_path: Path, runner: Runner) -> None:
    spec = yaml.safe_load((case / "case.yaml").read_text())
    if spec["root_skips"] and IS_ROOT:
        pytest.skip("permissions do not apply to root")
    shutil.copytree(case / "input", tmp_path / "input", symlinks=True)
    try:
        for step in spec["setup"]:
            _setup(step, tmp_path, runner)
        res = runner.run(_argv(spec["argv"], tmp_path), tmp_path, spec["interrupt"])
    finally:
        _restore_permissions(tmp_path)
    both = res["stdout"] + res["stderr"]
    assert res["code"] == spec["exit"], both[-3000:]
    assert "Traceback" not in both, both[-3000:]
    assert res["cpu_s"] <= CPU_S and res["rss_growth_kb"] * 1024 <= MEMORY, res
    lines = [line for line in res["stderr"].splitlines()
             if line.strip() and not LOG_LINE.match(line)]
    lines += [line for line in res["stdout"].splitlines() if WARNING_LINE.match(line)]
    assert len(lines) <= 1, lines
    if spec["exit"] != 0:
        assert len(lines) == 1, res["stderr"]
        assert lines[0].startswith("trackfw-run: error: ") or \
            lines[0] == "trackfw-run: interrupted", lines[0]
    if spec["message"] is not None:
        assert lines and spec["message"] in lines[0], (spec["message"], lines)
    if lines:
        assert len(lines[0].replace(str(tmp_path), "D")) <= 300, lines[0]
    for text in spec["absent"]:
        assert text not in both
    if spec["stdout"] is not None:
        assert spec["stdout"] in res["stdout"]
    if spec["stdout_absent"] is not None:
        assert spec["stdout_absent"] not in res["stdout"]
    out = tmp_path / "out"
    if spec["exit"] == 0:
        assert verify(out), "a valid run must leave a complete, verified output directory"
    else:
        assert not (out.is_dir() and verify(out)), "a refused run left outputs that look complete"
        assert not (out / "metrics.csv").is_file()
