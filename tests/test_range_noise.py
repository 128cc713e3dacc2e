"""LinearSensor's range-dependent cross-range noise (azimuth_noise_var,
azimuth_rate_noise_var): the per-track R against filterpy run per track, on both paths;
the compiled kernel's R_i against the sensor's (tests/test_fast.py runs whole drives)."""

from __future__ import annotations

import numpy as np
import pytest
from filterpy.kalman import KalmanFilter

from trackfw import SensorFrame, Tracker
from trackfw.errors import ConfigError
from trackfw.fast.jit import available
from trackfw.geometry import affine_to_over_ground, affine_to_relative_rate, frame_rotation
from trackfw.sensors import LinearSensor

SIG_TH2, SIG_W2 = 1.5e-4, 3.0e-4
NS = (0.3, 0.2, 0.4, 0.4)


def radar(**kw: float) -> LinearSensor:
    return LinearSensor(process_noise_var=(0.05, 0.05, 0.1, 0.1), measurement_noise_var=NS,
                        azimuth_noise_var=kw.get("az", SIG_TH2),
                        azimuth_rate_noise_var=kw.get("azr", SIG_W2))


def test_cross_range_noise_lies_across_the_line_of_sight() -> None:
    s = np.array([[100.0, 0.0, 5.0, 0.0], [0.0, 50.0, 0.0, 0.0], [30.0, 40.0, 0.0, 0.0]])
    G = radar().cross_range_noise(s)
    # on the x axis all of it is lateral (y), on the y axis all of it is along x
    np.testing.assert_allclose(G[0, :2, :2], [[0, 0], [0, SIG_TH2 * 100**2]], atol=1e-15)
    np.testing.assert_allclose(G[1, :2, :2], [[SIG_TH2 * 50**2, 0], [0, 0]], atol=1e-15)
    np.testing.assert_allclose(G[0, 2:, 2:], [[0, 0], [0, SIG_W2 * 100**2]], atol=1e-15)
    # at (30, 40) the noise is along u = (-0.8, 0.6), nothing along the line of sight
    u, los = np.array([-0.8, 0.6]), np.array([0.6, 0.8])
    assert u @ G[2, :2, :2] @ u == pytest.approx(SIG_TH2 * 2500)
    assert los @ G[2, :2, :2] @ los == pytest.approx(0.0, abs=1e-12)
    # R per track: N_S plus G in the measured columns
    R = radar().measure(s, np.repeat(np.eye(4)[None], 3, 0), ("x", "y", "vx", "vy")).R
    assert R.shape == (3, 4, 4)
    np.testing.assert_allclose(R - np.diag(NS), G, atol=1e-15)


def test_zero_azimuth_noise_is_the_constant_noise_and_both_have_a_compiled_kernel() -> None:
    plain = LinearSensor(measurement_noise_var=NS)
    same = radar(az=0.0, azr=0.0)
    s = np.array([[80.0, 3.0, 1.0, 0.0]])
    cols = ("x", "y", "vx", "vy")
    assert same.measure(s, np.eye(4)[None], cols).R.shape == (4, 4)
    assert same.kernel(cols) == plain.kernel(cols)
    spec = radar().kernel(cols)
    assert spec is not None and spec.floats[-2:] == (SIG_TH2, SIG_W2)
    tracker = Tracker(sensors={"radar": radar()})
    assert tracker.path_for("radar", "cartesian", cols) == (
        "compiled" if available() else "numpy (numba is not installed or is disabled "
                                       "(NUMBA_DISABLE_JIT))")


@pytest.mark.parametrize("measures", [("x", "y", "vx", "vy"), ("vy", "x", "y"), ("y", "x")])
def test_compiled_noise_is_the_sensors_bit_for_bit(measures: tuple[str, ...]) -> None:
    """The compiled kernel's R_i (trackfw.fast.stages.noise_at, from the parameters the
    sensor declares) equals LinearSensor.measure's R, entry for entry."""
    from trackfw.fast import layout
    from trackfw.fast.spec import assemble
    from trackfw.fast.stages import noise_at

    var = {"x": 0.3, "y": 0.2, "vx": 0.4, "vy": 0.5}
    sensor = LinearSensor(measurement_noise_var=tuple(var[c] for c in measures),
                          process_noise_var=(0.1,) * 4, azimuth_noise_var=SIG_TH2,
                          azimuth_rate_noise_var=SIG_W2)
    t = Tracker(sensors={"radar": sensor})
    asm = assemble(motion=t.motion.kernel(), ego=t.ego.kernel(), sensor=sensor.kernel(measures),
                   cost=t.cost.kernel(), gate=t.gate.kernel(len(measures)),
                   associator=t.associator.kernel(), manager=t.manager.kernel(),
                   state_names=t.motion.state_names, measures=measures,
                   process_noise_var=sensor.process_noise_var, birth_var={},
                   over_ground=True, dense_pair_limit=100)
    assert asm.ci is not None and asm.cf is not None
    rng = np.random.default_rng(5)
    s = rng.normal(scale=80.0, size=(30, 4))
    s[0, :2] = 0.0
    H = np.eye(4)[[("x", "y", "vx", "vy").index(c) for c in measures]]
    want = sensor.measure(s, np.repeat(np.eye(4)[None], 30, 0), measures).R
    got = np.empty_like(want)
    m, px, py = len(measures), asm.ci[layout.CI_POS_X], asm.ci[layout.CI_POS_Y]
    z = s @ H.T
    for i in range(30):
        noise_at(asm.ci, asm.cf, m, z[i, px], z[i, py], got, i)
    np.testing.assert_array_equal(got, want)


def test_needs_position_columns() -> None:
    velocity_only = LinearSensor(measurement_noise_var=(0.4, 0.4), azimuth_noise_var=SIG_TH2)
    with pytest.raises(ConfigError, match="measures x and y"):
        velocity_only.measure(np.zeros((1, 4)), np.eye(4)[None], ("vx", "vy"))
    with pytest.raises(ConfigError, match="measures x and y"):
        velocity_only.kernel(("vx", "vy"))


def test_birth_covariance_holds_the_cross_range_noise() -> None:
    z = np.array([[120.0, -5.0, 1.0, 0.5]])
    s, P = radar().initiate(z, ("x", "y", "vx", "vy"))
    np.testing.assert_array_equal(s, z)
    np.testing.assert_allclose(P[0], np.diag(NS) + radar().cross_range_noise(z)[0], atol=1e-12)


@pytest.mark.parametrize("path", ["auto", "numpy"])
def test_tracker_cycle_matches_filterpy_with_per_track_noise(path: str) -> None:
    """One fusion cycle with the range-dependent R, on the compiled path (where numba
    runs) and on the numpy path; filterpy gets, per track, R_i built from that track's
    predicted sensor quantities (relative_rate), mapped to the over-ground tracking
    frame."""
    rng = np.random.default_rng(3)
    sensor = radar()
    tracker = Tracker(sensors={"radar": sensor}, path=path)
    n = 6
    truth = np.column_stack([np.linspace(20, 180, n), rng.uniform(-12, 12, n),
                             rng.uniform(15, 25, n), rng.uniform(-1, 1, n)])
    speed, omega = 22.0, 0.05
    f0 = SensorFrame(t=0.0, sensor="radar", frame=0, z=truth.copy(),
                     measures=("x", "y", "vx", "vy"), object_id=np.full(n, -1),
                     speed_mps=speed, yaw_rate_rps=omega)
    s0 = tracker.update(tracker.initial_state(), f0)
    dt = 0.066
    A_rr, b_rr = affine_to_relative_rate(speed, omega)
    z1_og = s0.tracks.x + rng.normal(scale=0.3, size=(n, 4))
    f1 = SensorFrame(t=dt, sensor="radar", frame=1, z=z1_og @ A_rr.T + b_rr,
                     measures=("x", "y", "vx", "vy"), object_id=np.full(n, -1),
                     speed_mps=speed, yaw_rate_rps=omega)
    s1 = tracker.update(s0, f1)
    assert s1.tracks.N == n
    np.testing.assert_array_equal(s1.tracks.track_id, s0.tracks.track_id)
    theta, d = omega * dt, speed * dt
    T = frame_rotation(("x", "y", "vx", "vy"), -theta)
    F = tracker.motion.transition(dt)
    Q = sensor.process_noise(4)
    shift = np.array([d * np.cos(theta), d * np.sin(theta), 0, 0])
    A_og, _ = affine_to_over_ground(speed, omega)
    for i in range(n):
        kf = KalmanFilter(dim_x=4, dim_z=4)
        kf.x, kf.P = s0.tracks.x[i].copy(), s0.tracks.P[i].copy()
        kf.predict(F=T @ F, Q=T @ Q @ T.T)
        kf.x = kf.x - T @ shift
        s_pred = A_rr @ kf.x + b_rr
        R_rr = np.diag(NS) + sensor.cross_range_noise(s_pred[None])[0]
        kf.update(z1_og[i], R=A_og @ R_rr @ A_og.T, H=np.eye(4))
        np.testing.assert_allclose(s1.tracks.x[i], kf.x, atol=1e-9, rtol=0)
        np.testing.assert_allclose(s1.tracks.P[i], kf.P, atol=1e-9, rtol=0)
