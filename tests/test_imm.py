"""The IMM against filterpy's IMMEstimator, and its configuration errors."""

from __future__ import annotations

import numpy as np
import pytest
from filterpy.kalman import IMMEstimator, KalmanFilter

from trackfw import ConfigError, SensorFrame, Tracker, build
from trackfw.association import GlobalNearestNeighbour
from trackfw.gating import ChiSquareGate
from trackfw.management import MOfNManagement
from trackfw.motion import ConstantAcceleration, ConstantVelocity, InteractingMultipleModel
from trackfw.sensors import LinearSensor

NAMES = ("x", "y", "vx", "vy")


def make_imm() -> InteractingMultipleModel:
    return InteractingMultipleModel(
        models=[ConstantVelocity(process_noise="discrete_white_noise", accel_noise_psd=0.1),
                ConstantVelocity(process_noise="discrete_white_noise", accel_noise_psd=20.0)],
        transition_matrix=[[0.95, 0.05], [0.1, 0.9]], initial_probabilities=[0.5, 0.5])


def test_single_track_matches_filterpy_imm_estimator() -> None:
    rng = np.random.default_rng(4)
    imm = make_imm()
    R = np.diag([0.3, 0.3])
    tracker = Tracker(motion=imm, ego=__import__("trackfw").ego.PaperEgoCompensation(),
                      gate=ChiSquareGate(probability=0.999999, covariance="innovation"),
                      associator=GlobalNearestNeighbour(gate="before"),
                      manager=MOfNManagement(confirm_hits=1, max_misses=100, max_coast_s=100),
                      sensors={"lidar": LinearSensor(measurement_noise_var=(0.3, 0.3),
                                                     unmeasured_var=10.0)})
    dt = 0.1
    truth = np.array([10.0, 0.0, 5.0, 1.0])
    zs = []
    for k in range(60):
        acc = np.array([0.0, 0.0]) if k < 30 else np.array([-3.0, 2.0])
        truth = truth + np.r_[truth[2:] * dt + 0.5 * acc * dt * dt, acc * dt]
        zs.append(truth[:2] + rng.normal(scale=np.sqrt(0.3), size=2))
    state = tracker.initial_state()
    filters = []
    for k, z in enumerate(zs):
        frame = SensorFrame(t=k * dt, sensor="lidar", frame=k, z=z[None], measures=("x", "y"),
                            object_id=np.array([-1]), speed_mps=0.0, yaw_rate_rps=0.0)
        state = tracker.update(state, frame)
        if k == 0:
            for model in imm.models:
                kf = KalmanFilter(dim_x=4, dim_z=2)
                kf.x = state.tracks.x[0].copy()
                kf.P = state.tracks.P[0].copy()
                kf.F = model.transition(dt)
                kf.Q = model.noise(dt)
                kf.H = np.eye(4)[:2]
                kf.R = R
                filters.append(kf)
            ref = IMMEstimator(filters, np.array([0.5, 0.5]), np.array(imm.transition_matrix))
            continue
        ref.predict()
        ref.update(z)
        np.testing.assert_allclose(state.tracks.x[0], ref.x, atol=1e-9, rtol=0)
        np.testing.assert_allclose(state.tracks.P[0], ref.P, atol=1e-9, rtol=0)
        np.testing.assert_allclose(state.tracks.mode_prob[0], ref.mu, atol=1e-9, rtol=0)
    # after the manoeuvre starts the high-noise model dominates
    assert state.tracks.mode_prob[0, 1] > 0.5


def test_models_of_different_states_share_a_common_state() -> None:
    imm = InteractingMultipleModel(
        models=[ConstantVelocity(process_noise="continuous_white_noise", accel_noise_psd=1.0),
                ConstantAcceleration(process_noise="continuous_white_noise", accel_noise_psd=1.0)],
        transition_matrix=[[0.9, 0.1], [0.1, 0.9]])
    assert imm.state_names == ("x", "y", "vx", "vy", "ax", "ay")
    x = np.zeros((3, 2, 6))
    x[:, 1, 4] = 2.0
    P = np.broadcast_to(np.eye(6), (3, 2, 6, 6)).copy()
    mx, mP = imm.predict(x, P, 0.5, None)
    assert np.all(mx[:, 0, 4:] == 0)            # CV mode: acceleration reset
    assert np.allclose(mx[:, 1, 2], 1.0)        # CA mode: vx += a dt
    assert np.all(np.linalg.eigvalsh(mP) > 0)


@pytest.mark.parametrize(("field", "value", "message"), [
    ("transition_matrix", [[0.9, 0.2], [0.1, 0.9]], "sum"),
    ("transition_matrix", [[1.0]], "2x2"),
    ("initial_probabilities", [0.7, 0.7], "initial_probabilities"),
])
def test_bad_imm_configs_are_refused(field: str, value: object, message: str) -> None:
    cfg = {"_target_": "trackfw.motion.InteractingMultipleModel",
           "models": [{"_target_": "trackfw.motion.ConstantVelocity"},
                      {"_target_": "trackfw.motion.ConstantAcceleration"}],
           "transition_matrix": [[0.9, 0.1], [0.1, 0.9]], field: value}
    with pytest.raises(ConfigError, match=message):
        build(cfg, "tracker.motion")


def test_imm_with_soft_association_is_refused() -> None:
    from trackfw.association import ProbabilisticDataAssociation
    with pytest.raises(Exception, match="IMM|InteractingMultipleModel"):
        Tracker(motion=make_imm(), gate=ChiSquareGate(covariance="innovation", probability=0.99),
                associator=ProbabilisticDataAssociation(clutter_density=1e-3),
                sensors={"lidar": LinearSensor(measurement_noise_var=(0.3, 0.3))})


def _post_drive(per_model: bool, min_probability: float = 0.0,
                after_s: float = 0.0) -> list[list[int]]:
    """A post 60 m ahead, seen 1 s with a lidar velocity that says 2 m/s across (its held
    value), unseen 4 s, seen again where it stands: the track ids after each frame of an
    IMM of CV and a stationary model (as sticky as tracker=best's) with a 1.5 m gate cap."""
    from trackfw.ego import ExactEgoCompensation
    from trackfw.motion import Stationary

    imm = InteractingMultipleModel(
        models=[ConstantVelocity(process_noise="continuous_white_noise", accel_noise_psd=0.5),
                Stationary(process_noise="continuous_white_noise", accel_noise_psd=0.01,
                           velocity_var=1e-4)],
        transition_matrix=[[0.999999, 0.000001], [0.000001, 0.999999]],
        initial_probabilities=[0.5, 0.5],
        per_model_association=per_model, per_model_min_probability=min_probability,
        per_model_after_s=after_s)
    tracker = Tracker(
        sensors={"lidar": LinearSensor(process_noise_var=(0.01, 0.01, 0.05, 0.05),
                                       measurement_noise_var=(0.1, 0.1, 1.0, 1.0))},
        motion=imm, ego=ExactEgoCompensation(), associator=GlobalNearestNeighbour(gate="before"),
        gate=ChiSquareGate(probability=0.99, covariance="innovation", max_distance_m=1.5),
        manager=MOfNManagement(confirm_hits=2, confirm_window=3, max_misses=50,
                               max_coast_s=20.0))
    state, ids = tracker.initial_state(), []
    for k in range(60):                   # 10 Hz, the ego at rest
        t = 0.1 * k
        seen = k <= 10 or k >= 51
        z = np.array([[60.0, 0.0, 0.0, 2.0 if k <= 10 else 0.0]]) if seen else np.zeros((0, 4))
        frame = SensorFrame(t=t, sensor="lidar", frame=k, z=z, measures=("x", "y", "vx", "vy"),
                            object_id=np.zeros(len(z), np.int64), speed_mps=0.0,
                            yaw_rate_rps=0.0, kind="lidar", fov_deg=(-60.0, 60.0),
                            max_range_m=200.0)
        state = tracker.update(state, frame)
        ids.append(sorted(state.tracks.track_id.tolist()))
    assert tracker.path_for("lidar", "lidar", ("x", "y", "vx", "vy")).startswith(
        "numpy" if per_model else ("compiled", "numpy"))
    return ids


def test_per_model_association_finds_a_post_where_its_stationary_model_kept_it() -> None:
    """The CV model takes the held velocity (1.1 m/s across, model probability 0.995) and
    the mixture coasts with it: 4.9 m across after 4 s, beyond the 1.5 m cap, so the
    post's return starts a new track; with ``per_model_association`` the stationary
    model's prediction, still at the post (0.02 m), takes it and the track keeps its
    identity (on the numpy path: the option has no compiled kernel)."""
    mixture, per_model = _post_drive(False), _post_drive(True)
    assert mixture[51] == [0, 1] and per_model[51] == [0]
    assert per_model[-1] == [0]


def test_per_model_association_leaves_out_the_models_too_unlikely() -> None:
    """The stationary model's probability is 0.005 at the post's return: with
    ``per_model_min_probability`` 0.5 only the CV model's prediction (4.9 m off) takes
    part, a new track starts; with 0.001 the stationary one takes part, as with 0. More
    than 1/r would leave a track without a model: refused."""
    assert _post_drive(True, 0.5)[51] == [0, 1]
    assert _post_drive(True, 0.001)[51] == [0]
    with pytest.raises(ValueError, match="per_model_min_probability"):
        InteractingMultipleModel(models=[ConstantVelocity(), ConstantAcceleration()],
                                 transition_matrix=[[0.9, 0.1], [0.1, 0.9]],
                                 per_model_association=True, per_model_min_probability=0.6)


def test_per_model_association_only_for_tracks_unseen_long_enough() -> None:
    """``per_model_after_s``: the post was unseen 4 s; with 2 s its track associates per
    model (keeps its identity), with 10 s by its mixture (a new track starts)."""
    assert _post_drive(True, after_s=2.0)[51] == [0]
    assert _post_drive(True, after_s=10.0)[51] == [0, 1]
