"""Behaviour of the simulator's sensor error models (trackfw.simulate.sensors).

Each test builds a synthetic truth (a :class:`FrameTruth`) where the expected behaviour
is known and checks one property of one error model: the lidar's held velocities and
wandering reference point, the radar's range-proportional lateral error, its
lateral velocity, its bursts of misses and its ghosts, the latency of the time stamps.
"""

from __future__ import annotations

import numpy as np
import pytest

from trackfw.errors import ConfigError
from trackfw.simulate import LidarConfig, LidarModel, RadarConfig, RadarModel, load_scenario
from trackfw.simulate.sensors import (
    GHOST_ID,
    FrameTruth,
    burst_dropouts,
    measurement_times,
    slow_noise,
)

QUIET = {"detection_probability": 1.0, "dropout_fraction": 0.0, "clutter_per_frame": 0.0}
POINT_RADAR = {"reflection_depth_wander": 0.0, "reflection_side_wander": 0.0,
               "reflection_cross_wander_m": 0.0, "ghosts_per_frame": 0.0}


def car_ahead(n: int, rate: float, x0: float = 25.0, vx: float = 0.0, ax: float = 0.0,
              y: float = 0.0, heading: float = 0.0, size: tuple[float, float] = (4.5, 1.8),
              ego_speed: float = 0.0) -> FrameTruth:
    """One car in front of a straight-driving ego, ``x = x0 + vx t + ax t^2 / 2``."""
    t = np.arange(n) / rate
    x = x0 + vx * t + 0.5 * ax * t ** 2
    return FrameTruth.from_dense(
        t, x[:, None], np.full((n, 1), y), (vx + ax * t)[:, None], np.zeros((n, 1)),
        heading=np.full((n, 1), heading), size_m=size,
        ego_velocity=np.tile([ego_speed, 0.0], (n, 1)))


def errors(det, truth: FrameTruth) -> np.ndarray:  # noqa: ANN001
    """Measured minus true, for a truth with one object (one row per frame)."""
    assert np.array_equal(det.frame, np.arange(truth.K)), "expected one detection per frame"
    return np.stack([det.x - truth.x, det.y - truth.y, det.vx - truth.vx, det.vy - truth.vy], 1)


# --------------------------------------------------------------------------- processes


def test_slow_noise_is_unit_smooth_and_independent_per_object() -> None:
    t = np.arange(20000) * 0.04
    g = slow_noise(np.zeros(t.size, int), t, 1.5, 2, np.random.default_rng(0))
    assert g.shape == (2, t.size)
    np.testing.assert_allclose(np.mean(g ** 2, axis=1), 1.0, atol=0.1)
    lag = int(1.5 / 0.04)           # one correlation time: exp(-1/2) ~ 0.61, on average
    many = slow_noise(np.repeat(np.arange(40), 5000), np.tile(t[:5000], 40), 1.5, 1,
                      np.random.default_rng(1))[0].reshape(40, 5000)
    corr = np.mean(many[:, :-lag] * many[:, lag:]) / np.mean(many ** 2)
    assert corr == pytest.approx(np.exp(-0.5), abs=0.1)
    assert np.mean(g[0, :-1] * g[0, 1:]) / np.mean(g[0] ** 2) > 0.99   # frame to frame
    assert abs(np.corrcoef(g[0], g[1])[0, 1]) < 0.2
    two = slow_noise(np.repeat([3, 7], t.size), np.tile(t, 2), 1.5, 1, np.random.default_rng(0))
    assert abs(np.corrcoef(two[0, :t.size], two[0, t.size:])[0, 1]) < 0.2


def test_burst_dropouts_have_the_configured_fraction_and_duration() -> None:
    t = np.arange(200000) / 15.0
    drop = burst_dropouts(np.zeros(t.size, int), t, 0.05, 0.6, np.random.default_rng(1))
    assert drop.mean() == pytest.approx(0.05, abs=0.01)
    edges = np.flatnonzero(np.diff(drop.astype(int)))
    runs = np.diff(edges)[::2] if drop[edges[0] + 1] else np.diff(edges)[1::2]
    assert np.mean(runs) / 15.0 == pytest.approx(0.6, rel=0.2)
    assert not burst_dropouts(np.zeros(10, int), t[:10], 0.0, 0.6,
                              np.random.default_rng(1)).any()


def test_latency_is_positive_with_the_configured_jitter() -> None:
    stamps = np.arange(20000) * 0.04
    t = measurement_times(stamps, 0.02, 0.005, np.random.default_rng(2))
    lat = stamps - t
    assert lat.min() >= 0.0
    assert lat.mean() == pytest.approx(0.02, abs=5e-4)
    assert lat.std() == pytest.approx(0.005, rel=0.05)


# --------------------------------------------------------------------------- lidar


def test_lidar_velocity_is_piecewise_constant_with_jumps() -> None:
    """Comment (a) of the paper: stretches of constant velocity, then abrupt jumps."""
    cfg = LidarConfig(**QUIET)
    truth = car_ahead(5000, cfg.rate_hz, vx=-0.2, x0=60.0)   # closing at a constant speed
    det = LidarModel(cfg).measure(truth, np.random.default_rng(3))
    dv = np.diff(det.vx)
    zero = np.abs(dv) < 1e-12
    p_update = 1.0 / (cfg.rate_hz * cfg.velocity_update_interval_s)
    assert zero.mean() == pytest.approx(1.0 - p_update, abs=0.03)   # many zero differences
    jumps = dv[~zero]
    assert jumps.std() == pytest.approx(np.sqrt(2.0) * cfg.velocity_noise_mps, rel=0.1)
    # the stretches are longer than a frame: held values, not white noise
    runs = np.diff(np.flatnonzero(~zero))
    assert runs.mean() == pytest.approx(1.0 / p_update, rel=0.1)
    err = errors(det, truth)
    assert np.sqrt(np.mean(err[:, 2] ** 2)) == pytest.approx(cfg.velocity_noise_mps, rel=0.1)


def test_lidar_velocity_lags_an_accelerating_target() -> None:
    cfg = LidarConfig(**QUIET, velocity_noise_mps=0.0)
    a, n = 2.0, 5000
    t = np.arange(n) / cfg.rate_hz
    # both cars accelerate at a (the gap stays 20 m): the target's speed over ground rises
    truth = FrameTruth.from_dense(t, np.full((n, 1), 20.0), np.zeros((n, 1)), size_m=(4.5, 1.8),
                                  ego_velocity=np.column_stack([a * t, np.zeros(n)]))
    det = LidarModel(cfg).measure(truth, np.random.default_rng(4))
    lag = np.mean(errors(det, truth)[:, 2])
    p = 1.0 / (cfg.rate_hz * cfg.velocity_update_interval_s)
    expected_age = (1.0 - p) / p / cfg.rate_hz   # mean age of the held estimate
    assert lag == pytest.approx(-a * expected_age, rel=0.1)


def test_lidar_reference_point_is_a_slow_bias_along_the_line_of_sight() -> None:
    cfg = LidarConfig(**QUIET)
    n = 20000
    behind = car_ahead(n, cfg.rate_hz)
    err = errors(LidarModel(cfg).measure(behind, np.random.default_rng(5)), behind)
    # pulled toward the sensor by a fraction of half the car's length (seen from behind)
    assert err[:, 0].mean() == pytest.approx(-cfg.reference_depth_bias * 4.5 / 2, abs=0.1)
    # a slowly varying error, not white noise: successive frames nearly equal
    ex = err[:, 0] - err[:, 0].mean()
    assert np.mean(ex[:-1] * ex[1:]) / np.mean(ex ** 2) > 0.95
    rms = np.sqrt(np.mean(err ** 2, axis=0))
    assert rms[0] > 1.5 * rms[1]                      # depth worse than cross-range
    # seen from the side (a car crossing ahead), the depth is its width: a smaller bias
    side = car_ahead(n, cfg.rate_hz, heading=np.pi / 2)
    err_side = errors(LidarModel(cfg).measure(side, np.random.default_rng(5)), side)
    assert err_side[:, 0].mean() == pytest.approx(-cfg.reference_depth_bias * 1.8 / 2, abs=0.1)
    # a point-like object (a post) has no box to wander on
    post = car_ahead(2000, cfg.rate_hz, size=(0.0, 0.0))
    err_post = errors(LidarModel(cfg).measure(post, np.random.default_rng(5)), post)
    assert np.abs(err_post[:, :2]).max() < 5 * cfg.position_noise_m


# --------------------------------------------------------------------------- radar


def test_radar_lateral_error_grows_with_range() -> None:
    cfg = RadarConfig(**QUIET, **POINT_RADAR)
    n = 4000
    ranges = np.array([20.0, 50.0, 100.0])
    truth = FrameTruth.from_dense(np.arange(n) / cfg.rate_hz, np.tile(ranges, (n, 1)),
                                  np.zeros((n, 3)))
    det = RadarModel(cfg).measure(truth, np.random.default_rng(6))
    std_y = np.array([det.y[det.truth_id == j].std() for j in range(3)])
    std_x = np.array([det.x[det.truth_id == j].std() for j in range(3)])
    np.testing.assert_allclose(std_y / std_y[0], ranges / ranges[0], rtol=0.1)
    np.testing.assert_allclose(std_y, ranges * np.deg2rad(cfg.azimuth_noise_deg), rtol=0.1)
    assert np.all(std_x < 1.5 * cfg.range_noise_m)       # the range stays accurate


def test_radar_lateral_velocity_worse_than_longitudinal() -> None:
    cfg = RadarConfig(**QUIET)
    truth = car_ahead(20000, cfg.rate_hz, x0=30.0)
    err = errors(RadarModel(cfg).measure(truth, np.random.default_rng(7)), truth)
    rms = np.sqrt(np.mean(err ** 2, axis=0))
    assert rms[3] > 1.3 * rms[2]
    assert rms[2] < 0.5                                   # accurate range rate
    assert rms[1] > rms[0] * 0.5                          # and a real lateral error


def test_radar_misses_come_in_bursts() -> None:
    """Comment (b): detection gaps longer than independent misses of the same rate."""
    cfg = RadarConfig(clutter_per_frame=0.0, ghosts_per_frame=0.0)
    n = 60000
    truth = car_ahead(n, cfg.rate_hz, x0=30.0)
    det = RadarModel(cfg).measure(truth, np.random.default_rng(8))
    seen = np.zeros(n, bool)
    seen[det.frame] = True
    q = 1.0 - seen.mean()
    expected_q = 1.0 - (1.0 - cfg.dropout_fraction) * cfg.detection_probability
    assert q == pytest.approx(expected_q, rel=0.25)
    edges = np.flatnonzero(np.diff(seen.astype(int)))
    starts, ends = edges[seen[edges]] + 1, edges[~seen[edges]] + 1
    ends = ends[ends > starts[0]]
    runs = ends[:len(starts)] - starts[:len(ends)]
    geometric_mean_run = 1.0 / (1.0 - q)          # independent misses at the same rate
    assert runs.mean() > 2.0 * geometric_mean_run
    assert runs.max() * 1.0 / cfg.rate_hz > 1.0     # some outages last more than a second


def test_radar_ghosts_sit_at_roadside_objects_and_move() -> None:
    cfg = RadarConfig(**QUIET, ghosts_per_frame=0.5)
    n = 3000
    posts_x = np.array([15.0, 35.0, 55.0])
    x = np.column_stack([np.full(n, 30.0), np.tile(posts_x, (n, 1))])
    y = np.column_stack([np.zeros(n), np.full((n, 3), -6.0)])
    ego_v = 20.0
    # relative_rate velocities: the car drives at the ego's speed, the posts at -ego_v
    vx = np.column_stack([np.zeros(n), np.full((n, 3), -ego_v)])
    truth = FrameTruth.from_dense(np.arange(n) / cfg.rate_hz, x, y, vx, np.zeros((n, 4)),
                                  static=[False, True, True, True], size_m=(4.5, 1.8),
                                  ego_velocity=np.tile([ego_v, 0.0], (n, 1)))
    det = RadarModel(cfg).measure(truth, np.random.default_rng(9))
    ghost = det.truth_id == GHOST_ID
    assert ghost.sum() == pytest.approx(0.5 * n, rel=0.1)
    d = np.hypot(det.x[ghost][:, None] - posts_x[None, :], det.y[ghost][:, None] + 6.0)
    assert np.all(d.min(axis=1) < 3.0)   # near a roadside object (plus the radar's own noise)
    assert np.median(d.min(axis=1)) < 0.6
    speed_over_ground = np.hypot(det.vx[ghost] + ego_v, det.vy[ghost])
    assert np.median(speed_over_ground) > 10.0      # not static: the echo of the moving car
    assert (det.truth_id == 0).sum() == n


def test_ghosts_do_not_dominate_the_evaluation_of_the_shipped_scenarios() -> None:
    cfg = load_scenario("highway", {"repetitions": 1})
    assert 0 < cfg.sensors.radar.ghosts_per_frame < 0.5
    lanes = cfg.traffic.statics.lateral_offsets_m
    assert min(abs(d) for d in lanes) > 4.0 + 1.0   # rows outside the 4 m target gate


# --------------------------------------------------------------------------- config


@pytest.mark.parametrize(("overrides", "field"), [
    ({"sensors.lidar.rate_hz": -25}, "scenario.sensors.lidar.rate_hz"),
    ({"sensors.radar.fov_deg": [-200, 200]}, "scenario.sensors.radar.fov_deg"),
    ({"repetitions": 0}, "scenario.repetitions"),
    ({"sensors.radar.dropout_fraction": 1.0}, "scenario.sensors.radar.dropout_fraction"),
    ({"sensors.lidar.latency_jitter_s": -0.01}, "scenario.sensors.lidar.latency_jitter_s"),
    ({"sensors.lidar.reference_depth_bias": 1.5},
     "scenario.sensors.lidar.reference_depth_bias"),
    ({"sensors.radar.ghosts_per_frame": -1}, "scenario.sensors.radar.ghosts_per_frame"),
    ({"sensors.lidar.velocity_update_interval_s": 0},
     "scenario.sensors.lidar.velocity_update_interval_s"),
    ({"target.size_m": [-4.5, 1.8]}, "scenario.target.size_m"),
])
def test_out_of_range_sensor_parameters_name_the_field(overrides: dict, field: str) -> None:
    with pytest.raises(ConfigError) as info:
        load_scenario("highway", overrides)
    assert field in str(info.value) and "\n" not in str(info.value)


def test_a_model_copy_with_list_fields_still_initiates() -> None:
    """``model_copy(update=...)`` skips validation, so tuple fields may hold lists: the
    sensor's cached constants must not depend on their being hashable."""
    from trackfw.sensors import LinearSensor

    base = LinearSensor(measurement_noise_var=(0.1, 0.2, 0.3, 0.4),
                        process_noise_var=(0.01, 0.01, 0.02, 0.02))
    copy = base.model_copy(update={"measurement_noise_var": [0.1, 0.2, 0.3, 0.4],
                                   "process_noise_var": [0.01, 0.01, 0.02, 0.02]})
    z = np.array([[10.0, 1.0, 2.0, 0.5]])
    names = ("x", "y", "vx", "vy")
    for a, b in zip(base.initiate(z, names), copy.initiate(z, names), strict=True):
        np.testing.assert_array_equal(a, b)
    np.testing.assert_array_equal(base.process_noise(4), copy.process_noise(4))
