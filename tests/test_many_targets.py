"""A recording written by a plain script (no trackfw code): 50 labelled cars, most of
them parked, seen by one position-only lidar (x, y at 10 Hz) with its own object ids.
Every shipped tracker config runs on it through ``trackfw-run data.path=...`` and
writes every output, the multi-object metrics included."""

from __future__ import annotations

import sys
from dataclasses import replace
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml
from test_cli_bad_input import run_cli

TRACKERS = sorted(p.stem for p in (Path(__file__).resolve().parent.parent / "conf" /
                                   "tracker").glob("*.yaml"))
OUTPUTS = ("metrics.csv", "availability.csv", "mot_metrics.csv", "consistency.csv",
           "gospa.parquet", "tracks.parquet", "ground_truth.parquet", "runtime.csv",
           "components.png", "ego_trajectory.png", "birds_eye.png", "track_identity.png")


def write_city_drive(root: Path, seed: int = 0, duration_s: float = 6.0) -> Path:
    """Ego on a straight street at 8 m/s; 35 parked cars on both kerbs, 15 moving cars
    (both directions); lidar x, y with 0.1 m noise and 95 % detection, object_id = the
    car's label plus 1000; RTK 10 Hz; CSV tables and a recording.yaml."""
    rng = np.random.default_rng(seed)
    t = np.round(np.arange(0.0, duration_s + 1e-9, 0.1), 6)
    ego = pd.DataFrame({"t": t, "east": 8.0 * t, "north": 0.0, "v_east": 8.0,
                        "v_north": 0.0, "heading": 0.0, "yaw_rate": 0.0})
    cars = []
    for k in range(35):                        # parked
        cars.append((k, rng.uniform(-20, 90), rng.choice([-4.0, 4.0]), 0.0))
    for k in range(35, 50):                    # moving, both directions
        lane, v = (1.5, rng.uniform(9, 14)) if k % 2 else (-1.5, -rng.uniform(8, 14))
        cars.append((k, rng.uniform(-10, 60), lane, v))
    rtk, det = [], []
    for label, e0, n0, v in cars:
        east = e0 + v * t
        rtk.append(pd.DataFrame({"t": t, "target_id": label, "east": east, "north": n0,
                                 "v_east": v, "v_north": 0.0}))
        x, y = east - 8.0 * t, np.full(t.size, n0)
        seen = (np.hypot(x, y) <= 60.0) & (rng.uniform(size=t.size) < 0.95)
        det.append(pd.DataFrame({"t": t[seen], "sensor": "lidar",
                                 "frame": np.flatnonzero(seen),
                                 "x": x[seen] + rng.normal(0, 0.1, seen.sum()),
                                 "y": y[seen] + rng.normal(0, 0.1, seen.sum()),
                                 "object_id": label + 1000}))
    d = root / "city-00"
    d.mkdir(parents=True)
    pd.concat(rtk).sort_values("t", kind="stable").to_csv(d / "target_rtk.csv", index=False)
    pd.concat(det).sort_values("t", kind="stable").to_csv(d / "detections.csv", index=False)
    ego.to_csv(d / "ego_rtk.csv", index=False)
    pd.DataFrame({"t": t, "speed": 8.0, "yaw_rate": 0.0}).to_csv(d / "odometry.csv",
                                                                 index=False)
    pd.DataFrame({"t": t, "sensor": "lidar", "frame": np.arange(t.size)}).to_csv(
        d / "frames.csv", index=False)
    meta = {"format": "trackfw-recording", "version": 1, "name": "city-00",
            "sensors": {"lidar": {"kind": "lidar", "rate_hz": 10.0,
                                  "fov_deg": [-180.0, 180.0], "max_range_m": 60.0,
                                  "measures": ["x", "y"]}}}
    (d / "recording.yaml").write_text(yaml.safe_dump(meta))
    return d


@pytest.fixture(scope="module")
def city(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return write_city_drive(tmp_path_factory.mktemp("city"))


@pytest.mark.parametrize("tracker", TRACKERS)
def test_every_tracker_config_runs_on_a_many_target_recording(
        city: Path, tmp_path: Path, tracker: str, capfd: pytest.CaptureFixture[str]) -> None:
    proc, out = run_cli(tmp_path, f"data.path={city}", f"tracker={tracker}", capfd=capfd,
                        figures=True)
    stdout, stderr = proc.stdout, proc.stderr
    assert proc.returncode == 0, stderr
    assert "Traceback" not in stderr + stdout
    assert "not drawn" not in stdout
    for name in OUTPUTS:
        assert (out / name).is_file(), name
    mot = pd.read_csv(out / "mot_metrics.csv")
    assert set(mot["source"]) == {"fusion", "lidar"}      # the lidar reports object ids
    pooled = mot[mot["run"] == "all"].set_index(["source", "metric"])["value"]
    assert pooled[("lidar", "n_gt_objects")] == 50
    assert pooled[("lidar", "idf1")] > 0.9                # the sensor's own ids are right
    assert np.isfinite(pooled[("fusion", "hota")])
    assert "multi-object metrics" in stdout and "idf1" in stdout
    cons = pd.read_csv(out / "consistency.csv")
    assert "nees" in set(cons["quantity"])   # NIS only where the numpy path ran (not compiled)
    tracks = pd.read_parquet(out / "tracks.parquet")
    assert len(tracks) and np.isfinite(tracks[["x", "y"]].to_numpy()).all()


def test_polar_sensor_without_a_model_is_refused_in_one_line(city: Path) -> None:
    """A sensor no model can serve: one line naming the sensor and the fix."""
    import trackfw
    from trackfw.builder import build_tracker
    from trackfw.errors import ConfigError
    from trackfw.pipeline import fit_sensor_models
    from trackfw.recording import SensorInfo, load_recording

    rec = load_recording(city)
    polar = SensorInfo(kind="other", rate_hz=10.0, fov_deg=(-30.0, 30.0), max_range_m=80.0,
                       measures=("range", "azimuth"))
    rec.sensors["sonar"] = polar
    tracker = build_tracker(trackfw.CONF_DIR + "/tracker/paper.yaml")
    with pytest.raises(ConfigError, match="sensor 'sonar'.*PolarRadar") as err:
        fit_sensor_models(tracker, rec)
    assert "\n" not in str(err.value)
    assert str(err.value).endswith("add tracker.sensors.sonar: a PolarRadar (as "
                                   "tracker=polar_radar)")
    # a polar radar whose kind finds the paper's (linear) radar model: named, and the fix
    # whole within the one-line limit (not cut off)
    rec.sensors["sonar"] = SensorInfo(kind="radar", rate_hz=10.0, fov_deg=(-30.0, 30.0),
                                      max_range_m=80.0,
                                      measures=("range", "azimuth", "range_rate"))
    with pytest.raises(ConfigError) as err:
        fit_sensor_models(tracker, rec)
    assert str(err.value).endswith("give it a PolarRadar (as tracker=polar_radar)")
    assert "tracker.sensors.radar (LinearSensor)" in str(err.value)
    # long names are clipped before the fix is
    rec.sensors["a_very_long_sensor_name_x"] = rec.sensors.pop("sonar")
    with pytest.raises(ConfigError) as err:
        fit_sensor_models(tracker, replace(rec, name="r" * 80))
    assert str(err.value).endswith("give it a PolarRadar (as tracker=polar_radar)")
    del rec.sensors["a_very_long_sensor_name_x"]
    rec.sensors["sonar"] = polar
    # the position-only lidar: the paper's lidar model keeps its x and y variances
    del rec.sensors["sonar"]
    fitted = fit_sensor_models(tracker, rec)
    assert fitted.sensors["lidar"].measurement_noise_var == \
        tracker.sensors["lidar"].measurement_noise_var[:2]


if __name__ == "__main__":  # the plain script: write the recording
    print(write_city_drive(Path(sys.argv[1])))
