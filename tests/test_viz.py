"""The scene viewer (trackfw.viz): a small run written as a rerun recording and read
back with the rerun SDK (skipped without it: the viz extra)."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from trackfw.viz.rrd import _ellipses


def read_rrd(path: Path) -> dict[str, int]:
    """Rows per entity path of an .rrd file."""
    rerun = pytest.importorskip("rerun")
    try:
        from rerun.chunk import RrdReader
    except ImportError:
        RrdReader = rerun.experimental.RrdReader  # noqa: N806
    rows: dict[str, int] = {}
    for chunk in RrdReader(path).stream().to_chunks():
        name = str(chunk.entity_path)
        rows[name] = rows.get(name, 0) + chunk.num_rows
    return rows


def app(name: str, *args: str, cwd: Path) -> subprocess.CompletedProcess[str]:
    exe = Path(sys.executable).parent / name
    return subprocess.run([str(exe), *args], capture_output=True, text=True, timeout=600,
                          cwd=cwd)


def test_covariance_ellipse_is_the_sigma_contour() -> None:
    # var 4 along a 30-degree axis, var 1 across: points at 2 sigma satisfy d^2 = 4
    a = np.deg2rad(30.0)
    R = np.array([[np.cos(a), -np.sin(a)], [np.sin(a), np.cos(a)]])
    C = R @ np.diag([4.0, 1.0]) @ R.T
    pts = _ellipses(np.array([1.0]), np.array([-2.0]), np.array([C[0, 0]]),
                    np.array([C[1, 1]]), np.array([C[0, 1]]), 2.0)[0]
    d = pts - [1.0, -2.0]
    d2 = np.einsum("ki,ij,kj->k", d, np.linalg.inv(C), d)
    np.testing.assert_allclose(d2, 4.0, rtol=1e-12)
    np.testing.assert_allclose(pts[0], pts[-1], atol=1e-12)      # closed
    assert np.ptp(d @ R[:, 0]) == pytest.approx(8.0)              # 2 x 2 sigma, major axis


def test_run_writes_a_scene_that_reads_back(tmp_path: Path) -> None:
    pytest.importorskip("rerun")
    out = tmp_path / "run"
    proc = app("trackfw-run", "viz=rerun", "scenario.repetitions=1", "scenario.duration_s=3",
               "figures=false", f"hydra.run.dir={out}", cwd=tmp_path)
    assert proc.returncode == 0, proc.stderr[-2000:]
    rows = read_rrd(out / "scene.rrd")
    tracks = pd.read_parquet(out / "tracks.parquet")
    truth = pd.read_parquet(out / "ground_truth.parquet")
    frames = tracks["output_frame"].nunique()
    for entity in ("/scene/tracks", "/scene/tracks/velocity", "/scene/tracks/covariance",
                   "/metrics/tracks", "/world/ego"):
        assert rows[entity] == frames, entity
    assert rows["/scene/truth"] == truth["t"].nunique()
    assert rows["/world/ego_path"] == 1
    assert rows["/metrics/gospa"] > 0
    assert {"/scene/detections/lidar", "/scene/detections/radar"} <= set(rows)
    # trackfw-view rebuilds the same scene from the run directory (the simulation again)
    again = app("trackfw-view", str(out), "--out", str(tmp_path / "again.rrd"), cwd=tmp_path)
    assert again.returncode == 0, again.stderr
    assert read_rrd(tmp_path / "again.rrd") == rows


def test_view_refuses_what_is_not_a_run(tmp_path: Path) -> None:
    pytest.importorskip("rerun")
    proc = app("trackfw-view", str(tmp_path), cwd=tmp_path)
    assert proc.returncode == 2
    assert proc.stderr.startswith("trackfw-view: error: ")
    assert "config.yaml: no such file" in proc.stderr
    assert len(proc.stderr.strip().splitlines()) == 1


def test_missing_sdk_is_one_clear_message(monkeypatch: pytest.MonkeyPatch) -> None:
    from trackfw.errors import TrackfwError
    from trackfw.viz import require_rerun

    monkeypatch.setitem(sys.modules, "rerun", None)          # import rerun -> ImportError
    with pytest.raises(TrackfwError, match=r"pip install -e '\.\[viz\]'"):
        require_rerun()
