"""Tests of trackfw.plotting: the figures are written, non-empty, of the expected size."""

from __future__ import annotations

from pathlib import Path

import matplotlib.image as mpimg
import numpy as np
import pandas as pd
import pytest

from trackfw.plotting import plot_components, plot_ego_trajectory
from trackfw.recording.model import Recording, SensorInfo


def _per_frame_one_run() -> pd.DataFrame:
    rng = np.random.default_rng(3)
    parts = []
    for source, rate in (("radar", 15.0), ("lidar", 25.0), ("fusion", 25.0), ("other", 10.0)):
        t = 100.0 + np.arange(0.0, 20.0, 1.0 / rate)
        gt = np.column_stack([20 + np.sin(t / 3), 0.5 * np.cos(t / 2), np.cos(t / 3) / 3,
                              -np.sin(t / 2) / 4])
        found = rng.random(t.size) > 0.2
        est = np.where(found[:, None], gt + rng.normal(0, 0.3, gt.shape), np.nan)
        parts.append(pd.DataFrame({
            "source": source, "t": t, "target_id": 0, "found": found,
            "x": est[:, 0], "y": est[:, 1], "vx": est[:, 2], "vy": est[:, 3],
            "gt_x": gt[:, 0], "gt_y": gt[:, 1], "gt_vx": gt[:, 2], "gt_vy": gt[:, 3],
            "run": "r1",
        }))
    return pd.concat(parts, ignore_index=True)


def _recording() -> Recording:
    t = np.linspace(0.0, 30.0, 301)
    ego = pd.DataFrame({"t": t, "east": 500 + 100 * np.sin(t / 10), "north": -20 + 30 * t,
                        "v_east": 10 * np.cos(t / 10), "v_north": 30.0, "heading": 1.2})
    empty = pd.DataFrame({"t": [], "sensor": [], "frame": []})
    return Recording(
        name="unit", ego_rtk=ego,
        sensors={"radar": SensorInfo(kind="radar", rate_hz=15.0, fov_deg=(-28.0, 28.0),
                                     max_range_m=200.0)},
        odometry=pd.DataFrame({"t": t, "speed": 30.0, "yaw_rate": 0.0}),
        detections=empty, frames=empty,
    )


def _check_png(path: Path, width: int, height: int) -> None:
    assert path.is_file() and path.stat().st_size > 10_000
    img = mpimg.imread(path)
    assert img.shape[:2] == (height, width)
    assert np.ptp(img[..., :3]) > 0  # not a blank image


def test_plot_components_writes_png(tmp_path: Path) -> None:
    out = plot_components(_per_frame_one_run(), tmp_path / "figs" / "components.png",
                          offsets={"x": 5.0})
    assert out == tmp_path / "figs" / "components.png"
    _check_png(out, 1200, 800)


def test_plot_components_size_and_rejects_two_runs(tmp_path: Path) -> None:
    pf = _per_frame_one_run()
    out = plot_components(pf[pf["source"] == "lidar"], tmp_path / "c.png", figsize=(8, 6),
                          dpi=50)
    _check_png(out, 400, 300)
    with pytest.raises(ValueError, match="one run"):
        plot_components(pd.concat([pf, pf.assign(run="r2")]), tmp_path / "bad.png")
    with pytest.raises(ValueError, match="lacks"):
        plot_components(pf.drop(columns="gt_vy"), tmp_path / "bad.png")


def test_plot_ego_trajectory_writes_png(tmp_path: Path) -> None:
    out = plot_ego_trajectory(_recording(), tmp_path / "ego.png")
    assert out == tmp_path / "ego.png"
    _check_png(out, 600, 600)


def test_ego_trajectory_of_a_static_sensor_shows_the_targets(tmp_path: Path) -> None:
    """A static sensor's log (the ego does not move): the figure draws the targets' paths
    and says the sensor is static, instead of one dot."""
    from dataclasses import replace

    from matplotlib.figure import Figure

    rec = _recording()
    t = rec.ego_rtk["t"].to_numpy()
    rec = replace(rec, target_rtk=pd.DataFrame({
        "t": t, "target_id": 0, "east": 480 + 2 * t, "north": -10 - 0.5 * t, "v_east": 2.0,
        "v_north": -0.5, "heading": 0.0}))
    still = rec.ego_rtk.copy()
    still[["east", "north"]] = still[["east", "north"]].iloc[0].to_numpy()
    drawn: list[Figure] = []
    import trackfw.plotting as plotting
    save = plotting._save

    def keep(fig: Figure, path: Path, dpi: int) -> Path:
        drawn.append(fig)
        return save(fig, path, dpi)

    plotting._save = keep          # type: ignore[assignment]
    try:
        plot_ego_trajectory(replace(rec, ego_rtk=still), tmp_path / "static.png")
        plot_ego_trajectory(rec, tmp_path / "moving.png")
    finally:
        plotting._save = save      # type: ignore[assignment]
    static_ax, moving_ax = (f.axes[0] for f in drawn)
    assert "static sensor" in static_ax.get_title()
    assert "static" not in moving_ax.get_title()
    assert not any(ln.get_label().startswith("targets") for ln in moving_ax.get_lines())
    labels = [ln.get_label() for ln in static_ax.get_lines()]
    assert any(lb.startswith("targets (RTK)") for lb in labels)
    target_line = static_ax.get_lines()[labels.index(next(lb for lb in labels
                                                          if lb.startswith("targets")))]
    assert np.ptp(target_line.get_xydata(), axis=0).max() > 5.0    # a path, not a dot
