"""The command-line apps' help pages, --version, the progress default and the sweep
summary."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

import trackfw


def app(name: str, *args: str, cwd: Path | None = None) -> subprocess.CompletedProcess[str]:
    exe = Path(sys.executable).parent / name
    return subprocess.run([str(exe), *args], capture_output=True, text=True, timeout=600,
                          cwd=cwd)


def test_run_help_names_groups_overrides_and_docs() -> None:
    proc = app("trackfw-run", "--help", "association=pda")
    assert proc.returncode == 0, proc.stderr
    out = proc.stdout
    assert out.startswith(f"trackfw-run (trackfw {trackfw.__version__})")
    assert "  association  gnn, gnn_gate_first, gnn_nll, jpda, nn, pda" in out
    assert "  tune         best, imm_noise, noise" in out
    assert "association=pda" in out and "tracker=paper" in out     # the chosen options
    assert "data.path=DIR" in out and "docs/usage.md" in out
    assert "powered by Hydra" not in out


def test_help_with_a_bad_option_is_one_line() -> None:
    proc = app("trackfw-run", "--help", "association=foo")
    assert proc.returncode == 2
    assert proc.stderr.startswith("trackfw-run: error: ")
    assert len(proc.stderr.strip().splitlines()) == 1


def test_simulate_help_shows_only_its_own_group() -> None:
    proc = app("trackfw-simulate", "--help")
    assert proc.returncode == 0, proc.stderr
    assert "scenario     bend, calibration, highway" in proc.stdout
    for other in ("tracker", "association", "gating", "motion"):
        assert other not in proc.stdout


@pytest.mark.parametrize("name", ["trackfw-run", "trackfw-simulate", "trackfw-calibrate"])
def test_version_is_trackfw_s(name: str) -> None:
    proc = app(name, "--version")
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.startswith(f"{name} (trackfw {trackfw.__version__}, Hydra ")


def test_import_trackfw_loads_no_scipy_pandas_or_numba() -> None:
    code = ("import sys, trackfw; trackfw.CONF_DIR; "
            "print(sorted(m for m in ('scipy', 'pandas', 'numba', 'numpy') if m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         timeout=120)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == "[]"
    assert trackfw.Tracker.__name__ == "Tracker"          # loaded on first use
    assert "Tracker" in dir(trackfw)
    with pytest.raises(AttributeError, match="no attribute 'nope'"):
        trackfw.nope  # noqa: B018


def test_progress_default_follows_the_terminal(tmp_path: Path) -> None:
    from omegaconf import OmegaConf

    from trackfw.cli.run import _progress
    from trackfw.errors import ConfigError

    assert _progress(OmegaConf.create({"progress": True})) is True
    assert _progress(OmegaConf.create({"progress": False})) is False
    assert _progress(OmegaConf.create({"progress": None})) is sys.stderr.isatty()
    with pytest.raises(ConfigError, match="progress: expected true, false or null"):
        _progress(OmegaConf.create({"progress": "yes"}))


def test_a_sweep_ends_with_one_summary_table(tmp_path: Path) -> None:
    out = tmp_path / "sweep"
    proc = app("trackfw-run", "-m", "gating=chi2,euclidean", "scenario.repetitions=1",
               "scenario.duration_s=4", "figures=false", f"hydra.sweep.dir={out}",
               cwd=tmp_path)
    assert proc.returncode == 0, proc.stderr[-2000:]
    tail = proc.stdout[proc.stdout.index("sweep summary"):].splitlines()
    assert tail[1].split()[:7] == ["config", "scenario", "x", "y", "vx", "vy", "availability"]
    assert [line.split()[0] for line in tail[2:]] == ["gating=chi2", "gating=euclidean"]
    x = tail[2].split()[2]
    assert len(x.replace("0.", "", 1).lstrip("0").replace(".", "")) == 4   # 4 significant
