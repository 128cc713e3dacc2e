"""The simulator's polar radar output, tracked by the polar EKF end to end."""

from __future__ import annotations

from pathlib import Path

import numpy as np

import trackfw
from trackfw.pipeline import track_and_score
from trackfw.recording import load_recording, write_recording
from trackfw.simulate import load_scenario, simulate


def polar_tracker() -> trackfw.Tracker:
    from trackfw.cli.compose import compose

    return trackfw.build_tracker(compose(["tracker=polar_radar"]).tracker)


def test_polar_radar_recording_round_trips_and_is_tracked(tmp_path: Path) -> None:
    scen = load_scenario("highway", {"repetitions": 1, "duration_s": 15.0,
                                     "sensors.radar.polar": True})
    rec = simulate(scen, 0)[0]
    assert rec.sensors["radar"].measures == ("range", "azimuth", "range_rate")
    radar = rec.detections[rec.detections["sensor"] == "radar"]
    assert radar[["x", "y", "vx", "vy"]].isna().all().all()
    # inside the field of view, up to the azimuth noise (0.7 deg) of edge detections
    assert np.all(np.abs(radar["azimuth"]) <= np.radians(28.0 + 5 * 0.7))
    back = load_recording(write_recording(rec, tmp_path / "polar"))
    res = track_and_score(polar_tracker(), [back], "highway")
    assert set(res.metrics["source"]) == {"lidar", "fusion"}     # raw polar radar not scored
    av = res.availability.set_index("source")["availability"]
    assert av["fusion"] > 0.9
    radar_rows = res.tracks[res.tracks["sensor"] == "radar"]
    assert len(radar_rows) and np.isfinite(radar_rows[["x", "y", "vx", "vy"]].to_numpy()).all()
