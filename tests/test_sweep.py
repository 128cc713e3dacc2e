"""A small ablation sweep through the submitit local executor (the cluster path), its
collect step, and resuming an interrupted sweep."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

SMALL = ["scenario.repetitions=1", "scenario.duration_s=4"]


def trackfw_run(*args: str, cwd: Path) -> subprocess.CompletedProcess[str]:
    exe = Path(sys.executable).parent / "trackfw-run"
    return subprocess.run([str(exe), *args], cwd=cwd, capture_output=True, text=True,
                          timeout=600)


@pytest.fixture(scope="module")
def sweep(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("sweep") / "gating"
    proc = trackfw_run("experiment=gating", "hydra/launcher=submitit_local", *SMALL,
                       f"hydra.sweep.dir={out}", cwd=out.parent)
    assert proc.returncode == 0, proc.stderr[-2000:]
    return out


def test_submitit_sweep_runs_every_job(sweep: Path) -> None:
    jobs = sorted(p.parent.name for p in sweep.rglob("metrics.csv"))
    assert len(jobs) == 4          # 2 scenarios x 2 gates
    assert sum("gating=chi2_innovation" in j for j in jobs) == 2


def test_collect_turns_the_sweep_into_one_table(sweep: Path) -> None:
    from experiments.ablations.report import write_results
    from trackfw.cli.collect import collect, summary_table
    tables = collect([sweep])
    summary = summary_table(tables)
    assert set(summary["config"]) == {"gating=chi2", "gating=chi2_innovation"}
    assert set(summary["scenario"]) == {"highway", "bend"}
    for c in ("x", "y", "vx", "vy", "availability", "us_per_frame", "mota", "idf1", "hota",
              "gospa", "fp_per_min", "idsw_per_min"):
        assert summary[c].notna().all()
    # the pooled multi-object values are the jobs' own mot_metrics.csv rows
    mot = tables["mot"]
    row = summary.iloc[0]
    job = mot[(mot["config"] == row["config"]) & (mot["scenario"] == row["scenario"])
              & (mot["source"] == "fusion") & (mot["run"] == "all")].set_index("metric")["value"]
    assert row["idf1"] == job["idf1"]
    assert row["fp_per_min"] == 60.0 * job["fp"] / job["duration_s"]
    sensors = tables["metrics"][tables["metrics"]["source"] != "fusion"]
    md = write_results(summary, sensors, sweep.parent / "results")
    assert "## gating" in md.read_text()
    assert (sweep.parent / "results" / "figures" / "gating.png").stat().st_size > 1000


def test_trackfw_collect_prints_the_table_and_refuses_a_bad_directory(
        sweep: Path, tmp_path: Path) -> None:
    exe = Path(sys.executable).parent / "trackfw-collect"
    out = tmp_path / "summary.csv"
    proc = subprocess.run([str(exe), str(sweep), "--out", str(out)], capture_output=True,
                          text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr
    header = proc.stdout.splitlines()[0].split()
    assert header[:7] == ["experiment", "config", "scenario", "x", "y", "vx", "vy"]
    assert sum("gating=chi2_innovation" in line for line in proc.stdout.splitlines()) == 2
    assert len(out.read_text().splitlines()) == 5          # header + 2 configs x 2 scenarios
    for bad in (tmp_path / "missing", tmp_path):            # no such directory; no finished job
        proc = subprocess.run([str(exe), str(bad)], capture_output=True, text=True, timeout=120)
        assert proc.returncode == 2
        assert proc.stderr.startswith("trackfw-collect: error: ") and str(bad) in proc.stderr
        assert len(proc.stderr.strip().splitlines()) == 1


def test_rerun_resumes_a_killed_sweep(sweep: Path) -> None:
    """A job without its metrics.csv (killed before the end) reruns; finished ones are
    skipped, so their files stay untouched."""
    jobs = sorted(p.parent for p in sweep.rglob("metrics.csv"))
    victim = jobs[0]
    (victim / "metrics.csv").unlink()
    stamps = {j: (j / "metrics.csv").stat().st_mtime_ns for j in jobs[1:]}
    proc = trackfw_run("experiment=gating", "hydra/launcher=joblib", *SMALL,
                       f"hydra.sweep.dir={sweep}", cwd=sweep.parent)
    assert proc.returncode == 0, proc.stderr[-2000:]
    assert (victim / "metrics.csv").is_file()
    assert all((j / "metrics.csv").stat().st_mtime_ns == t for j, t in stamps.items())
