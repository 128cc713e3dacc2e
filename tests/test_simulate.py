"""Tests of the simulator (trackfw.simulate) and of the trackfw-simulate app."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from trackfw.errors import ConfigError
from trackfw.recording import ground_truth, load_recording, validate_recording
from trackfw.simulate import (
    LidarConfig,
    LidarModel,
    RadarConfig,
    RadarModel,
    ScenarioConfig,
    load_scenario,
    scenario_from_config,
    scenario_names,
    simulate,
    simulate_to_dir,
)
from trackfw.simulate.road import build_road
from trackfw.simulate.sensors import FrameTruth
from trackfw.simulate.trajectory import SmoothSignal, SplineMotion, TimeGapMotion, vehicle_states

TABLES = ("ego_rtk", "target_rtk", "odometry", "detections", "frames")


def short(name: str = "highway", **overrides: object) -> ScenarioConfig:
    return load_scenario(name, {"repetitions": 2, "duration_s": 6.0, **overrides})


@pytest.fixture(scope="module")
def highway_short() -> list:
    return simulate(short(), seed=5)


# --------------------------------------------------------------------------- config


def test_shipped_scenarios_validate() -> None:
    assert {"highway", "bend", "calibration"} <= set(scenario_names())
    for name in scenario_names():
        cfg = load_scenario(name)
        assert cfg.name == name
        if name == "calibration":  # the paper's 10-minute drive for the noise matrices
            assert cfg.repetitions == 1 and cfg.duration_s == 600.0
        else:                      # seven repetitions, more than 6 minutes together
            assert cfg.repetitions == 7
            assert cfg.repetitions * cfg.duration_s > 360.0


@pytest.mark.parametrize(("overrides", "field", "value"), [
    ({"sensors.radar.rate_hz": -1}, "scenario.sensors.radar.rate_hz", "-1"),
    ({"repetitions": 0}, "scenario.repetitions", "0"),
    ({"sensors.lidar.fov_deg": [-190, 190]}, "scenario.sensors.lidar.fov_deg", "190"),
    ({"sensors.radar.range_noise_m": -0.1}, "scenario.sensors.radar.range_noise_m", "-0.1"),
    ({"sensors.radar.detection_probability": 1.5},
     "scenario.sensors.radar.detection_probability", "1.5"),
    ({"target.speed_kmh": [100, 90]}, "scenario.target.speed_kmh", "100"),
    ({"sensors.radar.rate": 10}, "scenario.sensors.radar.rate", "10"),
])
def test_config_error_names_field_and_value(overrides: dict, field: str, value: str) -> None:
    with pytest.raises(ConfigError) as info:
        load_scenario("highway", overrides)
    msg = str(info.value)
    assert field in msg and value in msg and "\n" not in msg


def test_config_is_frozen_and_defaults_live_in_code() -> None:
    cfg = scenario_from_config({"name": "x"})
    assert cfg == ScenarioConfig(name="x")
    with pytest.raises(Exception):  # noqa: B017 - pydantic's frozen-instance error
        cfg.repetitions = 3  # type: ignore[misc]
    with pytest.raises(ConfigError, match="unknown scenario"):
        load_scenario("no-such-scenario")


# --------------------------------------------------------------------------- determinism


def test_same_seed_identical_different_seed_differs(highway_short: list) -> None:
    again = simulate(short(), seed=5)
    for a, b in zip(highway_short, again, strict=True):
        assert a.name == b.name
        for table in TABLES:
            pd.testing.assert_frame_equal(getattr(a, table), getattr(b, table))
    alone = simulate(short(repetitions=1), seed=5)  # repetition i ignores how many follow
    for table in TABLES:
        pd.testing.assert_frame_equal(getattr(alone[0], table), getattr(highway_short[0], table))
    other = simulate(short(), seed=6)
    assert not np.allclose(other[0].ego_rtk["east"], highway_short[0].ego_rtk["east"])
    # repetitions differ from one another, but drive the same road from the same start
    r0, r1 = highway_short
    assert not r0.detections["x"].equals(r1.detections["x"])
    assert abs(r0.ego_rtk["heading"].iloc[0] - r1.ego_rtk["heading"].iloc[0]) < 0.05


def test_one_sensor_change_leaves_other_draws_alone(highway_short: list) -> None:
    changed = simulate(short(**{"sensors.radar.range_noise_m": 1.0}), seed=5)
    lid = lambda r: r.detections[r.detections["sensor"] == "lidar"].reset_index(drop=True)  # noqa: E731
    pd.testing.assert_frame_equal(lid(changed[0]), lid(highway_short[0]))
    pd.testing.assert_frame_equal(changed[0].ego_rtk, highway_short[0].ego_rtk)


# --------------------------------------------------------------------------- recordings


def test_recordings_valid_with_configured_rates(highway_short: list) -> None:
    cfg = short()
    assert [r.name for r in highway_short] == ["highway-00", "highway-01"]
    for rec in highway_short:
        validate_recording(rec)
        assert set(rec.sensors) == {"lidar", "radar"}
        for name, sc in (("lidar", cfg.sensors.lidar), ("radar", cfg.sensors.radar)):
            t = rec.frames.loc[rec.frames["sensor"] == name, "t"].to_numpy()
            assert len(t) == int(np.ceil((cfg.duration_s - sc.start_offset_s) * sc.rate_hz))
            assert t[0] == pytest.approx(sc.start_offset_s)
            np.testing.assert_allclose(np.diff(t), 1.0 / sc.rate_hz, rtol=1e-9)
            assert rec.sensors[name].rate_hz == sc.rate_hz
        t_rtk = rec.ego_rtk["t"].to_numpy()
        np.testing.assert_allclose(np.diff(t_rtk), 1.0 / cfg.sensors.rtk.rate_hz)
        assert t_rtk[0] == 0.0 and t_rtk[-1] == pytest.approx(cfg.duration_s)
        target = rec.target_rtk[rec.target_rtk["target_id"] == 0]
        np.testing.assert_array_equal(target["t"], t_rtk)
        assert rec.extra_metadata["evaluation"] == {"target_id": 0}
        assert "yaw_rate" in rec.ego_rtk
        np.testing.assert_allclose(np.diff(rec.odometry["t"]), 1.0 / cfg.sensors.odometry.rate_hz)
        assert rec.duration_s == pytest.approx(cfg.duration_s, abs=0.05)


def test_frames_include_empty_frames() -> None:
    quiet = {"traffic.oncoming.per_min": 0, "traffic.same_direction.per_min": 0,
             "traffic.followers.count": 0, "traffic.statics.lateral_offsets_m": [],
             "sensors.radar.clutter_per_frame": 0.0, "sensors.radar.detection_probability": 0.5}
    rec = simulate(short(**quiet), seed=1)[0]
    radar_frames = rec.frames.loc[rec.frames["sensor"] == "radar", "frame"]
    with_dets = set(rec.detections.loc[rec.detections["sensor"] == "radar", "frame"])
    assert len(radar_frames) == 90
    assert 10 < len(set(radar_frames) - with_dets) < 80  # empty frames are listed too
    validate_recording(rec)


def test_written_recordings_load_back(tmp_path: Path, highway_short: list) -> None:
    paths = simulate_to_dir("highway", 5, tmp_path, overrides={"repetitions": 2,
                                                               "duration_s": 6.0})
    assert [p.name for p in paths] == ["highway-00", "highway-01"]
    for path, mem in zip(paths, highway_short, strict=True):
        rec = load_recording(path)
        assert rec.name == mem.name and rec.has_ground_truth
        for table in TABLES:
            pd.testing.assert_frame_equal(getattr(rec, table), getattr(mem, table),
                                          check_dtype=False)
        assert rec.extra_metadata["simulation"]["seed"] == 5
    with pytest.raises(ConfigError, match="exists already"):
        simulate_to_dir("highway", 5, tmp_path, overrides={"repetitions": 1, "duration_s": 1.0})


def test_bad_config_writes_nothing(tmp_path: Path) -> None:
    with pytest.raises(ConfigError, match="scenario.duration_s"):
        simulate_to_dir("highway", 0, tmp_path / "out", overrides={"duration_s": -5})
    assert not (tmp_path / "out").exists()


# --------------------------------------------------------------------------- sensors


def _truth(x: np.ndarray, y: np.ndarray) -> FrameTruth:
    return FrameTruth.from_dense(np.arange(x.shape[0], dtype=float), x, y)


EXACT_LIDAR = {"position_noise_m": 0, "reference_depth_bias": 0, "reference_depth_wander": 0,
               "reference_cross_wander_m": 0, "velocity_noise_mps": 0,
               "velocity_update_interval_s": 0.01, "dropout_fraction": 0.0}
EXACT_RADAR = {"range_noise_m": 0, "azimuth_noise_deg": 0, "reflection_depth_wander": 0,
               "reflection_side_wander": 0, "reflection_cross_wander_m": 0,
               "range_rate_noise_mps": 0, "range_rate_drift_mps": 0,
               "tangential_velocity_noise_mps": 0, "azimuth_rate_noise_deg_s": 0,
               "dropout_fraction": 0.0, "ghosts_per_frame": 0.0}


def test_sensor_reports_only_inside_fov_and_range() -> None:
    az = np.deg2rad(np.array([0.0, 27.0, -27.0, 29.0, -29.0, 90.0, 180.0, 10.0, 5.0]))
    r = np.array([50.0, 150.0, 150.0, 30.0, 30.0, 20.0, 20.0, 199.0, 201.0])
    x, y = (r * np.cos(az))[None, :], (r * np.sin(az))[None, :]
    exact = {"detection_probability": 1.0, "clutter_per_frame": 0.0}
    radar = RadarModel(RadarConfig(**exact, **EXACT_RADAR))
    det = radar.measure(_truth(x, y), np.random.default_rng(0))
    assert sorted(det.truth_id) == [0, 1, 2, 7]
    lidar = LidarModel(LidarConfig(**exact, **EXACT_LIDAR))
    det = lidar.measure(_truth(x, y), np.random.default_rng(0))
    assert sorted(det.truth_id) == [0, 3, 4, 5, 6]  # 360 degrees, 100 m
    i = np.argsort(det.truth_id)
    np.testing.assert_allclose(det.x[i], x[0, [0, 3, 4, 5, 6]], atol=1e-12)


def test_sensor_clutter_inside_fov() -> None:
    radar = RadarModel(RadarConfig(clutter_per_frame=5.0, **EXACT_RADAR))
    det = radar.measure(_truth(np.full((200, 1), 500.0), np.zeros((200, 1))),
                        np.random.default_rng(0))
    assert (det.truth_id == -1).all() and 800 < det.truth_id.size < 1200
    assert radar.in_view(det.x, det.y).all()


def test_simulated_detections_respect_fov_and_match_ground_truth() -> None:
    cfg = load_scenario("bend", {"repetitions": 1})
    rec = simulate(cfg, seed=1)[0]
    det = rec.detections[rec.detections["truth_id"] >= 0]
    for name, sc, slack in (("lidar", cfg.sensors.lidar, 1.5), ("radar", cfg.sensors.radar, 1.5)):
        d = det[det["sensor"] == name]
        rng_ = np.hypot(d["x"], d["y"])
        assert rng_.max() <= sc.max_range_m + slack
        az = np.degrees(np.arctan2(d["y"], d["x"]))
        if name == "radar":
            assert np.abs(az).max() <= 28.0 + 3.0
    # the target leaves the radar's field of view in the bends, never the lidar's
    t_radar = rec.frames.loc[rec.frames["sensor"] == "radar", "t"].to_numpy()
    gt = ground_truth(rec, t_radar)
    out = np.abs(np.degrees(np.arctan2(gt[:, 1], gt[:, 0]))) > 28.5
    assert out.mean() > 0.02
    tgt = det[det["truth_id"] == 0]
    radar_t = set(tgt.loc[tgt["sensor"] == "radar", "t"])
    assert not radar_t & set(t_radar[out])
    # the target detections scatter around the ground truth (the error models themselves
    # are tested in tests/test_sensor_models.py)
    lid = tgt[tgt["sensor"] == "lidar"]
    assert len(lid) > 0.95 * (rec.frames["sensor"] == "lidar").sum()
    err = lid[["x", "y", "vx", "vy"]].to_numpy() - ground_truth(rec, lid["t"].to_numpy())
    assert np.all(np.sqrt(np.mean(err ** 2, axis=0)) < [1.2, 0.6, 1.0, 1.0])
    rad = tgt[tgt["sensor"] == "radar"]
    err = rad[["x", "y", "vx", "vy"]].to_numpy() - ground_truth(rec, rad["t"].to_numpy())
    assert np.all(np.sqrt(np.mean(err ** 2, axis=0)) < [1.5, 1.2, 0.6, 1.0])


def test_highway_matches_the_paper_scenario() -> None:
    rec = simulate(load_scenario("highway", {"repetitions": 1}), seed=0)[0]
    e, t = rec.ego_rtk, rec.target_rtk[rec.target_rtk["target_id"] == 0].reset_index(drop=True)
    dist = np.hypot(t["east"] - e["east"], t["north"] - e["north"])
    assert 15.0 <= dist.min() and dist.max() <= 40.0
    speed = np.hypot(t["v_east"], t["v_north"]) * 3.6
    assert 89.5 <= speed.min() and speed.max() <= 100.5
    assert speed.max() - speed.min() > 3.0  # braking and accelerating
    ids = set(rec.detections["truth_id"])
    sim = rec.extra_metadata["simulation"]["truth_ids"]
    assert set(sim["oncoming"]) & ids and set(sim["same_direction"]) & ids
    first, last = sim["static"]
    assert any(first <= i <= last for i in ids)  # roadside objects are detected too


def test_every_reported_object_has_ground_truth() -> None:
    """target_rtk holds every vehicle and roadside object the sensors report, under its
    truth_id, around every time it is reported, and its ground truth is where the lidar
    saw it."""
    rec = simulate(load_scenario("highway", {"repetitions": 1, "duration_s": 20.0}), seed=3)[0]
    det = rec.detections[rec.detections["truth_id"] >= 0]
    rtk = rec.target_rtk
    assert set(det["truth_id"]) <= set(rtk["target_id"])
    roles = rec.extra_metadata["simulation"]["truth_ids"]
    assert {1, *roles["oncoming"]} & set(rtk["target_id"])
    lidar = det[det["sensor"] == "lidar"]
    for tid, g in list(lidar.groupby("truth_id"))[:40]:
        rows = rtk[rtk["target_id"] == tid]["t"].to_numpy()
        t = g["t"].to_numpy()
        assert rows.min() <= t.min() + 0.02 and t.max() - 0.02 <= rows.max()
        err = g[["x", "y"]].to_numpy() - ground_truth(rec, t, int(tid))[:, :2]
        assert np.median(np.hypot(err[:, 0], err[:, 1])) < 1.0, tid


# --------------------------------------------------------------------------- trajectories


def test_trajectory_derivatives_consistent() -> None:
    cfg = load_scenario("bend")
    road = build_road(cfg.road, -100.0, 900.0, np.random.default_rng(0))
    s = road.s0 + road.ds * np.arange(len(road.kappa) + 1)
    lead = SplineMotion.from_speed_profile(s, np.full(s.size, 14.0), 0.0)
    motion = TimeGapMotion(lead, SmoothSignal.draw(1.0, 2.0, 30.0, np.random.default_rng(1)))
    lateral = SmoothSignal.draw(-0.5, 0.5, 8.0, np.random.default_rng(2)).shifted(3.5)
    t = np.linspace(0.0, 40.0, 40001)
    st = vehicle_states(road, motion, lateral, t)
    dt = t[1] - t[0]
    # (exact except at the curvature steps, where the speed of an offset lane jumps by
    # s' d dkappa, a few cm/s)
    for pos, rate in ((st.east, st.v_east), (st.north, st.v_north), (st.heading, st.yaw_rate)):
        err = np.abs(np.gradient(pos, dt) - rate)[1:-1]
        assert np.quantile(err, 0.98) < 1e-3 and err.max() < 0.05
    np.testing.assert_allclose(np.arctan2(st.v_north, st.v_east),
                               np.angle(np.exp(1j * st.heading)), atol=1e-9)
    # the road starts at the origin and its positions integrate its headings
    p0 = road.at(np.zeros(1))
    assert abs(p0.east[0]) < 1e-9 and abs(p0.north[0]) < 1e-9
    s_f = np.linspace(0.0, 500.0, 200001)
    p = road.at(s_f)
    h = s_f[1] - s_f[0]
    east = np.sum(0.5 * (np.cos(p.theta[1:]) + np.cos(p.theta[:-1]))) * h
    north = np.sum(0.5 * (np.sin(p.theta[1:]) + np.sin(p.theta[:-1]))) * h
    assert np.hypot(east - p.east[-1], north - p.north[-1]) < 1e-3


# --------------------------------------------------------------------------- CLI


def _cli() -> list[str]:
    exe = Path(sys.executable).parent / "trackfw-simulate"
    return [str(exe)] if exe.exists() else [sys.executable, "-m", "trackfw.cli.simulate"]


def test_cli_end_to_end(tmp_path: Path) -> None:
    out = tmp_path / "drives"
    proc = subprocess.run([*_cli(), "scenario=highway", "scenario.repetitions=1",
                           "scenario.duration_s=5", "seed=2", f"out={out}"],
                          cwd=tmp_path, capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr
    assert len(proc.stdout.strip().splitlines()) == 1 and "highway-00" in proc.stdout
    assert sorted(p.name for p in out.iterdir()) == ["highway-00"]
    rec = load_recording(out / "highway-00")
    assert rec.duration_s == pytest.approx(5.0, abs=0.05)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["drives"]  # no outputs/, .hydra


def test_cli_bad_input_exits_2_on_one_line(tmp_path: Path) -> None:
    proc = subprocess.run([*_cli(), "scenario.sensors.radar.rate_hz=-1",
                           f"out={tmp_path / 'drives'}"], cwd=tmp_path, capture_output=True,
                          text=True, timeout=120)
    assert proc.returncode == 2 and proc.stdout == ""
    assert proc.stderr.splitlines() == [
        "trackfw-simulate: error: scenario.sensors.radar.rate_hz: Input should be greater "
        "than 0 (got -1)"]
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize(("args", "expect"), [
    (["scenario.repetitions=0"], "scenario.repetitions"),
    (["scenario.sensors.lidar.fov_deg=[-200,200]"], "scenario.sensors.lidar.fov_deg"),
    (["scenario.repetitons=1"], "repetitons"),
    (["+scenario.bogus=1"], "scenario.bogus"),
    (["scenario=nowhere"], "nowhere"),
    (["scenario.duration_s=[1"], "scenario.duration_s"),
    (["seed=-1"], "seed"),
    (["format=xml"], "format"),
    ([], "out: required"),
])
def test_cli_user_errors_in_process(tmp_path: Path, capsys: pytest.CaptureFixture[str],
                                    monkeypatch: pytest.MonkeyPatch, args: list[str],
                                    expect: str) -> None:
    from trackfw.cli.simulate import main

    monkeypatch.chdir(tmp_path)
    out = [f"out={tmp_path / 'drives'}"] if args else []
    with pytest.raises(SystemExit) as info:
        main([*args, *out])
    assert info.value.code == 2
    err = capsys.readouterr().err
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("trackfw-simulate: error: "), err
    assert expect in lines[0] and "Traceback" not in err
    assert list(tmp_path.iterdir()) == []


def test_cli_refuses_to_overwrite(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    from trackfw.cli.simulate import main

    args = ["scenario=bend", "scenario.repetitions=2", "scenario.duration_s=2",
            f"out={tmp_path}"]
    main(args)
    assert "bend-00..bend-01" in capsys.readouterr().out
    (tmp_path / "bend-00" / "marker").write_text("keep")
    with pytest.raises(SystemExit):
        main(args)
    assert "exists already" in capsys.readouterr().err
    assert (tmp_path / "bend-00" / "marker").exists()
    main([*args, "overwrite=true"])
    assert not (tmp_path / "bend-00" / "marker").exists()
    assert load_recording(tmp_path / "bend-01").name == "bend-01"


def test_library_has_no_hydra_and_no_print() -> None:
    src = Path(__file__).parents[1] / "trackfw" / "simulate"
    for f in src.glob("*.py"):
        text = f.read_text()
        assert "import hydra" not in text and "print(" not in text, f.name


def test_cli_in_process_leaves_the_process_loggers_enabled(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """trackfw-simulate and trackfw-calibrate run in process (a library user's, a test's)
    log errors only and write no log file, but leave the loggers the process already
    has enabled (conf/hydra/job_logging/quiet.yaml: Hydra's `disabled` logging would
    disable them all)."""
    import logging

    from trackfw.cli.calibrate import main as calibrate
    from trackfw.cli.simulate import main as simulate

    logger = logging.getLogger("trackfw.fast.path")
    monkeypatch.chdir(tmp_path)
    for main, args in ((simulate, ["scenario.repetitions=1", "scenario.duration_s=2",
                                   f"out={tmp_path / 'drives'}"]),
                       (calibrate, ["scenario.duration_s=5",
                                    f"out={tmp_path / 'c' / 'tracker' / 'x.yaml'}"])):
        main(args)
        assert not logger.disabled
    assert sorted(p.name for p in tmp_path.iterdir()) == ["c", "drives"]
    assert not list(tmp_path.rglob("*.log"))
