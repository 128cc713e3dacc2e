"""The stationary motion model: its matrices, both paths, and what it is for (a static
object keeps its prediction through a long gap in coverage)."""

from __future__ import annotations

import numpy as np
import pytest

from trackfw import SensorFrame, Tracker
from trackfw.association import GlobalNearestNeighbour, MahalanobisCost
from trackfw.ego import ExactEgoCompensation
from trackfw.gating import ChiSquareGate
from trackfw.management import MOfNManagement
from trackfw.motion import (
    ConstantTurn,
    ConstantVelocity,
    InteractingMultipleModel,
    MotionModel,
    Stationary,
)
from trackfw.sensors import LinearSensor

MEASURES = ("x", "y", "vx", "vy")


def test_matrices() -> None:
    m = Stationary(process_noise="continuous_white_noise", accel_noise_psd=0.02,
                   velocity_var=1e-3)
    np.testing.assert_array_equal(m.transition(0.1), np.diag([1.0, 1.0, 0.0, 0.0]))
    np.testing.assert_allclose(m.noise(0.1), np.diag([0.002, 0.002, 1e-3, 1e-3]))
    d = Stationary(process_noise="discrete_white_noise", accel_noise_psd=0.02)
    np.testing.assert_allclose(d.noise(0.1), np.diag([0.02, 0.02, 1e-4, 1e-4]))
    x, P = m.predict(np.array([[3.0, 4.0, 1.5, -2.0]]), np.eye(4)[None] * 2.0, 0.1, None)
    np.testing.assert_allclose(x, [[3.0, 4.0, 0.0, 0.0]])
    np.testing.assert_allclose(P[0], np.diag([2.002, 2.002, 1e-3, 1e-3]))


def _tracker(motion: MotionModel) -> Tracker:
    return Tracker(
        motion=motion, ego=ExactEgoCompensation(),
        cost=MahalanobisCost(covariance="innovation"),
        gate=ChiSquareGate(probability=0.99, covariance="innovation"),
        associator=GlobalNearestNeighbour(gate="before"),
        manager=MOfNManagement(confirm_hits=3, confirm_window=5, max_misses=5,
                               max_coast_s=20.0),
        sensors={"lidar": LinearSensor(process_noise_var=[0.1, 0.1, 0.2, 0.2],
                                       measurement_noise_var=[0.04, 0.04, 1.0, 1.0])})


CT = ConstantTurn(process_noise="continuous_white_noise", accel_noise_psd=0.5,
                  turn_rate_noise_psd=0.05)
WITH_STATIONARY = InteractingMultipleModel(
    models=[CT, Stationary(process_noise="continuous_white_noise", accel_noise_psd=0.01)],
    transition_matrix=[[0.999999, 1e-6], [1e-6, 0.999999]],
    initial_probabilities=[0.8, 0.2], unmodelled_var=0.01)
MOVING_ONLY = InteractingMultipleModel(
    models=[ConstantVelocity(process_noise="continuous_white_noise", accel_noise_psd=0.5), CT],
    transition_matrix=[[0.95, 0.05], [0.05, 0.95]], initial_probabilities=[0.5, 0.5],
    unmodelled_var=0.01)


def _coast(tracker: Tracker, seed: int) -> tuple[int, np.ndarray, np.ndarray, int]:
    """A post at (30, 10) m seen for 1 s at 10 Hz (velocity noise 1 m/s), the ego
    driving by at 5 m/s; then 12 s out of the sensor's field of view; then seen again
    beside a second post 8 m behind it. Returns the track id before the gap, the
    predicted position and velocity at its end, and the id of the track updated with the
    post after it."""
    rng = np.random.default_rng(seed)
    state = tracker.initial_state()
    speed, k = 5.0, 0
    posts = np.array([[30.0, 10.0], [22.0, 10.0]])

    def frame(t: float, which: list[int], fov: tuple[float, float]) -> SensorFrame:
        xy = posts[which] - [speed * t, 0.0]
        z = np.column_stack([xy + rng.normal(0.0, 0.2, xy.shape),
                             np.full(len(which), -speed) + rng.normal(0.0, 1.0, len(which)),
                             rng.normal(0.0, 1.0, len(which))])
        return SensorFrame(t=t, sensor="lidar", frame=k, z=z.reshape(-1, 4), measures=MEASURES,
                           object_id=np.asarray(which, np.int64), speed_mps=speed,
                           yaw_rate_rps=0.0, fov_deg=fov)

    for k in range(10):
        state = tracker.update(state, frame(0.1 * k, [0], (-180.0, 180.0)))
    near = np.hypot(*(state.tracks.x[:, :2] - (posts[0] - [speed * 0.9, 0.0])).T)
    first = int(state.tracks.track_id[np.argmin(near)])
    for k in range(10, 130):     # the post is behind the ego's 10-degree field of view
        state = tracker.update(state, frame(0.1 * k, [], (-5.0, 5.0)))
    i = int(np.nonzero(state.tracks.track_id == first)[0][0])
    x_end = state.tracks.x[i].copy()
    t = 0.1 * 130
    state = tracker.update(state, frame(t, [0, 1], (-180.0, 180.0)))
    truth = posts[0] - [speed * t, 0.0]
    ids = state.tracks.track_id[np.argmin(np.hypot(*(state.tracks.x[:, :2] - truth).T))]
    return first, x_end[:2] - (posts[0] - [speed * 12.9, 0.0]), x_end[2:4], int(ids)


@pytest.mark.parametrize("path", ["numpy", "auto"])
def test_a_post_keeps_its_prediction_and_its_track_through_a_gap(path: str) -> None:
    """Over ten seeds, with the stationary mode the post's prediction after 12 s without a
    detection is within 0.3 m (median) and the post comes back on its own track in at
    least 8; the IMM of two moving models drifts metres away (median above 1 m) with the
    velocity noise of its ten hits."""
    seeds = range(10)
    runs = [_coast(_tracker(WITH_STATIONARY).model_copy(update={"path": path}), s)
            for s in seeds]
    errors = [float(np.hypot(*err)) for _, err, _, _ in runs]
    assert np.median(errors) < 0.3, errors
    assert sum(first == back for first, _, _, back in runs) >= 8, runs
    drift = [float(np.hypot(*_coast(_tracker(MOVING_ONLY).model_copy(
        update={"path": path}), s)[1])) for s in seeds]
    assert np.median(drift) > 1.0, drift


def test_compiled_path_takes_the_stationary_mode() -> None:
    from trackfw.fast.jit import available
    path = _tracker(WITH_STATIONARY).path_for("lidar", "linear", MEASURES)
    assert path == ("compiled" if available() else
                    "numpy (numba is not installed or is disabled (NUMBA_DISABLE_JIT))")
