"""The batched filter against filterpy's KalmanFilter run per track (oracle suite)."""

from __future__ import annotations

import numpy as np
import pytest
from filterpy.kalman import KalmanFilter

from trackfw import SensorFrame, Tracker, kalman
from trackfw.geometry import frame_rotation
from trackfw.sensors import LinearSensor


def random_spd(rng: np.random.Generator, N: int, n: int) -> np.ndarray:
    A = rng.normal(size=(N, n, n))
    return A @ np.swapaxes(A, 1, 2) + n * np.eye(n)


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_predict_update_match_filterpy(seed: int) -> None:
    rng = np.random.default_rng(seed)
    N, n, m = 7, 4, 4
    x = rng.normal(size=(N, n)) * 10
    P = random_spd(rng, N, n)
    dt = 0.04 + rng.uniform()
    F = np.eye(4)
    F[0, 2] = F[1, 3] = dt
    Q = np.diag(rng.uniform(0.01, 1, size=n))
    H = np.eye(m)
    R = np.diag(rng.uniform(0.1, 1, size=m))
    z = x + rng.normal(size=(N, m))
    xp, Pp = kalman.predict(x, P, F, Q)
    xu, Pu = kalman.update(xp, Pp, z, H, R)
    for i in range(N):
        kf = KalmanFilter(dim_x=n, dim_z=m)
        kf.x = x[i].copy()
        kf.P = P[i].copy()
        kf.F, kf.Q, kf.H, kf.R = F, Q, H, R
        kf.predict()
        np.testing.assert_allclose(xp[i], kf.x, atol=1e-9, rtol=0)
        np.testing.assert_allclose(Pp[i], kf.P, atol=1e-9, rtol=0)
        kf.update(z[i])
        np.testing.assert_allclose(xu[i], kf.x, atol=1e-9, rtol=0)
        np.testing.assert_allclose(Pu[i], kf.P, atol=1e-9, rtol=0)


def test_partial_measurement_matches_filterpy() -> None:
    rng = np.random.default_rng(5)
    N = 5
    x = rng.normal(size=(N, 4))
    P = random_spd(rng, N, 4)
    H = np.array([[1.0, 0, 0, 0], [0, 1.0, 0, 0]])
    R = np.diag([0.2, 0.3])
    z = x[:, :2] + rng.normal(size=(N, 2))
    xu, Pu = kalman.update(x, P, z, H, R)
    for i in range(N):
        kf = KalmanFilter(dim_x=4, dim_z=2)
        kf.x, kf.P, kf.H, kf.R = x[i].copy(), P[i].copy(), H, R
        kf.update(z[i])
        np.testing.assert_allclose(xu[i], kf.x, atol=1e-9, rtol=0)
        np.testing.assert_allclose(Pu[i], kf.P, atol=1e-9, rtol=0)


def test_tracker_cycle_matches_filterpy_per_track() -> None:
    """One full fusion cycle (predict, ego compensation, gate, update) against filterpy.

    The paper's compensation is linear: ``x' = T (F x - s)``, ``P' = T (F P F^T + Q) T^T``,
    so each track is a filterpy predict with ``F' = T F``, ``Q' = T Q T^T`` and a shift.
    """
    rng = np.random.default_rng(11)
    sensor = LinearSensor(process_noise_var=(0.05, 0.05, 0.1, 0.1),
                          measurement_noise_var=(0.3, 0.2, 0.4, 0.4))
    tracker = Tracker(sensors={"lidar": sensor})
    truth = np.column_stack([np.linspace(10, 60, 6), rng.uniform(-8, 8, 6),
                             rng.uniform(15, 25, 6), rng.uniform(-1, 1, 6)])
    speed, omega = 20.0, 0.2
    f0 = SensorFrame(t=0.0, sensor="lidar", frame=0, z=truth.copy(),
                     measures=("x", "y", "vx", "vy"), object_id=np.full(6, -1),
                     speed_mps=speed, yaw_rate_rps=omega)
    s0 = tracker.update(tracker.initial_state(), f0)
    dt = 0.04
    z1 = s0.tracks.x + rng.normal(scale=0.1, size=(6, 4))   # over-ground frame values
    # express z1 back in relative_rate, the convention frames carry
    from trackfw.geometry import affine_to_relative_rate
    A, b = affine_to_relative_rate(speed, omega)
    f1 = SensorFrame(t=dt, sensor="lidar", frame=1, z=z1 @ A.T + b,
                     measures=("x", "y", "vx", "vy"), object_id=np.full(6, -1),
                     speed_mps=speed, yaw_rate_rps=omega)
    s1 = tracker.update(s0, f1)
    assert s1.tracks.N == 6
    np.testing.assert_array_equal(s1.tracks.track_id, s0.tracks.track_id)
    theta, d = omega * dt, speed * dt
    T = frame_rotation(("x", "y", "vx", "vy"), -theta)
    F = tracker.motion.transition(dt)
    Q = sensor.process_noise(4)
    shift = np.array([d * np.cos(theta), d * np.sin(theta), 0, 0])
    # the sensor's N_S is given for relative_rate detections; in the over-ground tracking
    # frame it becomes A N_S A^T
    from trackfw.geometry import affine_to_over_ground
    A_og, _ = affine_to_over_ground(speed, omega)
    R_og = A_og @ np.diag(sensor.measurement_noise_var) @ A_og.T
    for i in range(6):
        kf = KalmanFilter(dim_x=4, dim_z=4)
        kf.x, kf.P = s0.tracks.x[i].copy(), s0.tracks.P[i].copy()
        kf.predict(F=T @ F, Q=T @ Q @ T.T)
        kf.x = kf.x - T @ shift
        kf.update(z1[i], R=R_og, H=np.eye(4))
        np.testing.assert_allclose(s1.tracks.x[i], kf.x, atol=1e-9, rtol=0)
        np.testing.assert_allclose(s1.tracks.P[i], kf.P, atol=1e-9, rtol=0)


def test_mahalanobis_matches_explicit_inverse() -> None:
    rng = np.random.default_rng(3)
    N, M, m = 4, 6, 4
    C = random_spd(rng, N, m)
    y = rng.normal(size=(N, M, m))
    d2 = kalman.whitened_sq(y, np.linalg.cholesky(C)[:, None])
    for i in range(N):
        for j in range(M):
            ref = y[i, j] @ np.linalg.inv(C[i]) @ y[i, j]
            assert abs(d2[i, j] - ref) < 1e-9


@pytest.mark.parametrize("dt", [0.04, 0.0667, 0.5])
def test_white_noise_matches_filterpy_in_our_state_order(dt: float) -> None:
    from filterpy.common import Q_continuous_white_noise, Q_discrete_white_noise

    from trackfw.motion import ConstantAcceleration, ConstantVelocity
    for motion, dim in [(ConstantVelocity, 2), (ConstantAcceleration, 3)]:
        for kind, ref in [("continuous_white_noise", Q_continuous_white_noise),
                          ("discrete_white_noise", Q_discrete_white_noise)]:
            Q = motion(process_noise=kind, accel_noise_psd=2.5).noise(dt)
            # filterpy's order_by_dim=False is [x, y, vx, vy, ...], our state order
            expected = ref(dim, dt, 2.5, block_size=2, order_by_dim=False)
            np.testing.assert_allclose(Q, expected, atol=1e-15, rtol=1e-12)
