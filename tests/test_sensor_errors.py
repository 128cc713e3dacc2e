"""Correlated sensor errors (trackfw.sensors.errors, state augmentation in the tracker):
the cycle against a state-augmented filterpy KalmanFilter to 1e-9, the reduction to the
white-noise tracker when the error vanishes (every motion model, linear and polar
sensors), a bias that the error state removes, and the refusals."""

from __future__ import annotations

import numpy as np
import pytest
from filterpy.kalman import KalmanFilter
from pydantic import ValidationError

from trackfw import SensorFrame, Tracker
from trackfw.errors import ConfigError
from trackfw.geometry import affine_to_over_ground, affine_to_relative_rate, frame_rotation
from trackfw.management import MOfNManagement
from trackfw.motion import ConstantTurn, ConstantVelocity, InteractingMultipleModel
from trackfw.sensors import GaussMarkovError, LinearSensor, PolarRadar, RandomWalkBias

CART = ("x", "y", "vx", "vy")
NS_R, NS_L = (0.3, 0.4, 0.2, 0.3), (0.1, 0.1, 0.3, 0.3)
PS = (0.02, 0.02, 0.05, 0.05)
RADAR_ERR = GaussMarkovError(columns=("y", "x", "vy"), variance=(0.5, 0.2, 0.3),
                             time_constant_s=(1.5, 0.8, 1.0), mean=(0.1, -0.2, 0.0))
LIDAR_ERR = RandomWalkBias(columns=("x",), initial_var=(0.4,), walk_var_per_s=(0.01,),
                           mean=(-0.3,))


def frame(t: float, sensor: str, z: np.ndarray, speed: float = 20.0, omega: float = 0.03,
          measures: tuple[str, ...] = CART) -> SensorFrame:
    z = np.atleast_2d(z)
    return SensorFrame(t=t, sensor=sensor, frame=int(round(t * 100)), z=z, measures=measures,
                       object_id=np.full(len(z), -1), speed_mps=speed, yaw_rate_rps=omega)


def test_cycle_matches_a_state_augmented_filterpy_filter() -> None:
    """CV with the paper's P_S and ego compensation, over-ground velocity: a radar with a
    Gauss-Markov error on (y, x, vy) and a lidar with a random-walk bias on x, frames
    alternating; filterpy runs the 8-state filter [x, y, vx, vy, e_ry, e_rx, e_rvy,
    e_lx] written out from the definitions (birth from the first detection included)."""
    radar = LinearSensor(process_noise_var=PS, measurement_noise_var=NS_R, error=RADAR_ERR)
    lidar = LinearSensor(process_noise_var=PS, measurement_noise_var=NS_L, error=LIDAR_ERR)
    tracker = Tracker(sensors={"radar": radar, "lidar": lidar}, path="numpy")
    assert tracker.filter_motion.state_names == (*CART, "err_radar_y", "err_radar_x",
                                                 "err_radar_vy", "err_lidar_x")
    rng = np.random.default_rng(11)
    speed, omega = 20.0, 0.03
    A_rr, b_rr = affine_to_relative_rate(speed, omega)
    A_og, b_og = affine_to_over_ground(speed, omega)
    truth = np.array([30.0, 2.0, 25.0, 0.5])          # over ground, ego frame
    B = {"radar": np.zeros((4, 8)), "lidar": np.zeros((4, 8))}
    B["radar"][1, 4] = B["radar"][0, 5] = B["radar"][3, 6] = 1.0
    B["lidar"][0, 7] = 1.0
    mu = np.array([0.1, -0.2, 0.0, -0.3])
    kf = KalmanFilter(dim_x=8, dim_z=4)
    state = tracker.initial_state()
    t, sensors = 0.0, ["radar", "lidar"] * 5
    for k, name in enumerate(sensors):
        if k:                           # the truth moves as the paper's model says
            dt = 0.04 if name == "lidar" else 0.03
            theta, d = omega * dt, speed * dt
            truth = frame_rotation(CART, -theta) @ (
                truth + dt * np.r_[truth[2:], 0, 0] - [d * np.cos(theta), d * np.sin(theta),
                                                       0, 0])
        z = A_rr @ truth + b_rr + rng.normal(scale=0.3, size=4)
        state = tracker.update(state, frame(t, name, z, speed, omega))
        assert state.tracks.N == 1 and state.tracks.track_id[0] == 0
        R = np.diag(NS_R if name == "radar" else NS_L)
        if k == 0:                      # birth from the radar detection, errors at mu
            Sig = np.diag([0.5, 0.2, 0.3])
            Br = B["radar"][:, 4:7]
            s_rr = z - Br @ mu[:3]
            Pss = R + Br @ Sig @ Br.T
            x0 = np.concatenate([A_og @ s_rr + b_og, mu])
            P0 = np.zeros((8, 8))
            P0[:4, :4] = A_og @ Pss @ A_og.T
            P0[:4, 4:7] = -A_og @ Br @ Sig
            P0[4:7, :4] = P0[:4, 4:7].T
            P0[4:7, 4:7] = Sig
            P0[7, 7] = 0.4
            kf.x, kf.P = x0, P0
        else:
            dt = 0.04 if name == "lidar" else 0.03
            theta, d = omega * dt, speed * dt
            Tk = frame_rotation(CART, -theta)
            Fk = Tk @ np.array([[1, 0, dt, 0], [0, 1, 0, dt], [0, 0, 1, 0], [0, 0, 0, 1.0]])
            a = np.r_[np.exp(-dt / np.array([1.5, 0.8, 1.0])), 1.0]
            q = np.r_[np.array([0.5, 0.2, 0.3]) * (1 - a[:3] ** 2), 0.01 * dt]
            F = np.zeros((8, 8))
            F[:4, :4], F[4:, 4:] = Fk, np.diag(a)
            Q = np.zeros((8, 8))
            Q[:4, :4], Q[4:, 4:] = Tk @ np.diag(PS) @ Tk.T, np.diag(q)
            u = np.r_[-Tk @ np.array([d * np.cos(theta), d * np.sin(theta), 0, 0]),
                      (1 - a) * mu]
            kf.predict(u=np.ones(1), B=u[:, None], F=F, Q=Q)
            H = np.zeros((4, 8))
            H[:, :4] = A_rr
            H += B[name]
            kf.update(z - b_rr, R=R, H=H)
        t += 0.04 if sensors[(k + 1) % len(sensors)] == "lidar" else 0.03
        np.testing.assert_allclose(state.tracks.x[0], kf.x, atol=1e-9, rtol=0)
        np.testing.assert_allclose(state.tracks.P[0], kf.P, atol=1e-9, rtol=0)


def _drive(tracker: Tracker, polar: bool = False, bias_y: float = 0.0,
           n: int = 60) -> list[np.ndarray]:
    """Reported [x, y, vx, vy] of one target after each of ``n`` alternating frames."""
    rng = np.random.default_rng(2)
    truth = np.array([25.0, -3.0, 2.0, 0.3])            # relative_rate, slow ego
    state, out = tracker.initial_state(), []
    for k in range(n):
        t = 0.05 * k
        p = truth + np.r_[t * truth[2:], 0, 0]
        name = "radar" if k % 2 else "lidar"
        if name == "radar" and polar:
            r = np.hypot(p[0], p[1])
            z = np.array([r, np.arctan2(p[1], p[0]), (p[0] * p[2] + p[1] * p[3]) / r])
            z = z + rng.normal(scale=[0.1, 0.004, 0.1])
            f = frame(t, name, z, 0.0, 0.0, ("range", "azimuth", "range_rate"))
        else:
            z = p + rng.normal(scale=0.2, size=4) + np.r_[0, bias_y if name == "radar" else 0,
                                                          0, 0]
            f = frame(t, name, z, 0.0, 0.0)
        state = tracker.update(state, f)
        xs, _ = tracker.report(state.tracks, f)
        out.append(xs[0].copy())
    return out


MOTIONS = {
    "cv": ConstantVelocity(process_noise="continuous_white_noise", accel_noise_psd=0.5),
    "ct": ConstantTurn(process_noise="continuous_white_noise", accel_noise_psd=0.5,
                       turn_rate_noise_psd=0.05, birth_var={"omega": 0.01}),
    "imm": InteractingMultipleModel(
        models=[ConstantVelocity(process_noise="continuous_white_noise", accel_noise_psd=0.5),
                ConstantTurn(process_noise="continuous_white_noise", accel_noise_psd=0.5,
                             turn_rate_noise_psd=0.05)],
        transition_matrix=[[0.95, 0.05], [0.05, 0.95]], unmodelled_var=0.01),
}


@pytest.mark.parametrize("polar", [False, True], ids=["linear", "polar"])
@pytest.mark.parametrize("motion", sorted(MOTIONS))
def test_a_vanishing_error_is_the_white_noise_tracker(motion: str, polar: bool) -> None:
    """Error states of variance 1e-14: the same reported tracks as without them, for CV,
    CT and the IMM, with a linear and a polar (EKF) radar."""
    lidar = LinearSensor(measurement_noise_var=NS_L)
    if polar:
        radar = PolarRadar(measurement_noise_var=(0.01, 2e-5, 0.01))
        tiny = GaussMarkovError(columns=("azimuth", "range_rate"), variance=(1e-14, 1e-14),
                                time_constant_s=(1.0, 2.0))
    else:
        radar = LinearSensor(measurement_noise_var=NS_R)
        tiny = GaussMarkovError(columns=CART, variance=(1e-14,) * 4,
                                time_constant_s=(1.0,) * 4)
    kw = dict(motion=MOTIONS[motion], manager=MOfNManagement(), path="numpy")
    plain = Tracker(sensors={"radar": radar, "lidar": lidar}, **kw)
    with_err = Tracker(sensors={"radar": radar.model_copy(update={"error": tiny}),
                                "lidar": lidar}, **kw)
    assert with_err.filter_motion.n == plain.motion.n + tiny.d
    for a, b in zip(_drive(plain, polar), _drive(with_err, polar), strict=True):
        np.testing.assert_allclose(b, a, atol=1e-6, rtol=0)


def test_a_bias_state_removes_a_radar_bias_that_pulls_the_white_noise_tracker() -> None:
    """A radar whose y is off by 1 m, fused with an unbiased lidar: the white-noise
    tracker's y is pulled toward the radar (its mean absolute error is three times that
    of the same tracker with an unbiased radar); with a bias state on the radar's y the
    error is back at the unbiased tracker's."""
    lidar = LinearSensor(measurement_noise_var=(0.04,) * 4)
    radar = LinearSensor(measurement_noise_var=(0.04,) * 4)
    kw = dict(motion=MOTIONS["cv"], manager=MOfNManagement(), path="numpy")
    plain = Tracker(sensors={"radar": radar, "lidar": lidar}, **kw)
    bias = RandomWalkBias(columns=("y",), initial_var=(4.0,))
    aware = Tracker(sensors={"radar": radar.model_copy(update={"error": bias}),
                             "lidar": lidar}, **kw)
    truth_y = -3.0 + 0.05 * np.arange(200)[100:] * 0.3

    def error(tracker: Tracker, bias_y: float) -> float:
        y = np.array(_drive(tracker, bias_y=bias_y, n=200))[100:, 1]
        return float(np.abs(y - truth_y).mean())

    unbiased = error(plain, 0.0)
    assert error(plain, 1.0) > 2.5 * unbiased
    assert error(aware, 1.0) < 1.2 * unbiased


def test_the_error_states_take_the_compiled_path_and_a_users_own_law_does_not() -> None:
    from trackfw.fast.jit import available

    radar = LinearSensor(process_noise_var=PS, measurement_noise_var=NS_R, error=RADAR_ERR)
    tracker = Tracker(sensors={"radar": radar})
    expected = "compiled" if available() else "numpy"
    assert tracker.path_for("radar", "radar", CART).startswith(expected)

    class Drifting(GaussMarkovError):       # a law of its own: the kernel has not got it
        def transition(self, dt: float) -> tuple[np.ndarray, np.ndarray]:
            a, q = super().transition(dt)
            return a, 2.0 * q

    own = Drifting(columns=("x", "y"), variance=(0.1, 0.1), time_constant_s=(1.0, 1.0))
    tracker = Tracker(sensors={"radar": LinearSensor(process_noise_var=PS,
                                                     measurement_noise_var=NS_R, error=own)})
    if available():
        assert tracker.path_for("radar", "radar", CART) == (
            "numpy (the error Drifting has no compiled kernel)")
    assert Tracker(sensors={"radar": LinearSensor(process_noise_var=PS,
                                                  measurement_noise_var=NS_R)}
                   ).filter_motion.n == 4


def test_bad_error_configurations_are_refused_with_the_field() -> None:
    with pytest.raises(ValidationError, match="variance has 1 entries but columns has 2"):
        GaussMarkovError(columns=("x", "y"), variance=(1.0,), time_constant_s=(1.0, 1.0))
    with pytest.raises(ValidationError, match="time_constant_s must be finite and > 0"):
        GaussMarkovError(columns=("x",), variance=(1.0,), time_constant_s=(0.0,))
    with pytest.raises(ValidationError, match="columns must be distinct"):
        RandomWalkBias(columns=("x", "x"), initial_var=(1.0, 1.0))
    radar = LinearSensor(process_noise_var=PS, measurement_noise_var=(0.3, 0.3),
                         error=GaussMarkovError(columns=("vy",), variance=(1.0,),
                                                time_constant_s=(1.0,)))
    tracker = Tracker(sensors={"radar": radar})
    with pytest.raises(ConfigError, match=r"tracker.sensors.radar.error.columns: \['vy'\] "
                                          r"not measured by sensor 'radar'"):
        tracker.update(tracker.initial_state(), frame(0.0, "radar", np.array([10.0, 1.0]),
                                                      measures=("x", "y")))


def test_a_sensor_adapted_to_fewer_columns_keeps_their_errors() -> None:
    radar = LinearSensor(measurement_noise_var=NS_R, error=RADAR_ERR)
    adapted = radar.adapted_to(("x", "y"))
    assert adapted is not None and adapted.error is not None
    assert adapted.error.columns == ("y", "x")
    assert adapted.error.variance == (0.5, 0.2)          # type: ignore[attr-defined]
    assert radar.adapted_to(("vx",)).error is None       # type: ignore[union-attr]


def test_deferred_decision_trackers_refuse_error_states() -> None:
    from trackfw.rfs import GaussianMixturePHD
    radar = LinearSensor(process_noise_var=PS, measurement_noise_var=NS_R, error=RADAR_ERR)
    with pytest.raises(ValidationError, match="sensors.radar.error: GaussianMixturePHD has "
                                              "no error states"):
        GaussianMixturePHD(sensors={"radar": radar})


def test_a_recording_without_the_sensor_tracks_without_its_error_states() -> None:
    """A lidar-only recording, a tracker whose radar has error states: the same tracks as
    the tracker without them (the radar's states would never be observed)."""
    from dataclasses import replace

    from recording_factory import make_recording

    from trackfw.pipeline import fit_sensor_models, run_tracker
    from trackfw.recording import iter_frames

    rec = make_recording(duration_s=3.0, noise_std_m=0.2, seed=1)
    lidar_only = replace(rec, sensors={"lidar": rec.sensors["lidar"]},
                         frames=rec.frames[rec.frames["sensor"] == "lidar"],
                         detections=rec.detections[rec.detections["sensor"] == "lidar"])
    lidar = LinearSensor(process_noise_var=PS, measurement_noise_var=NS_L)
    radar = LinearSensor(process_noise_var=PS, measurement_noise_var=NS_R)
    plain = Tracker(sensors={"lidar": lidar, "radar": radar})
    with_err = Tracker(sensors={"lidar": lidar,
                                "radar": radar.model_copy(update={"error": RADAR_ERR})})
    assert fit_sensor_models(with_err, rec).filter_motion.n == 7      # both sensors: kept
    fitted = fit_sensor_models(with_err, lidar_only)
    assert fitted.sensors["radar"].error is None and fitted.filter_motion.n == 4
    frames = list(iter_frames(lidar_only))
    a, *_ = run_tracker(plain, frames)
    b, *_ = run_tracker(fitted, frames)
    assert len(a) > 50
    np.testing.assert_array_equal(a[["x", "y", "vx", "vy"]].to_numpy(),
                                  b[["x", "y", "vx", "vy"]].to_numpy())


def test_angular_errors_scale_the_across_states_with_range() -> None:
    """frame='angular': B is the line-of-sight rotation with its across columns times the
    range of each track's sensor position (an angle's effect), the along columns as they
    are."""
    los = GaussMarkovError(columns=("x", "y", "vx", "vy"), variance=(0.3, 1e-4, 0.1, 2e-4),
                           time_constant_s=(1.0,) * 4, frame="line_of_sight")
    ang = los.model_copy(update={"frame": "angular"})
    radar = LinearSensor(process_noise_var=PS, measurement_noise_var=NS_R)
    s = np.array([[30.0, 40.0, 1.0, 0.0], [-150.0, 0.0, 0.0, 2.0]])
    B = {}
    for name, error in (("los", los), ("ang", ang)):
        tracker = Tracker(sensors={"radar": radar.model_copy(update={"error": error})})
        fe = tracker._frame_errors("radar", frame(0.0, "radar", s))
        assert fe is not None and fe.angular is (name == "ang")
        B[name] = fe.at(s)
    r = np.hypot(s[:, 0], s[:, 1])                       # 50 m and 150 m
    along, across = [0, 2], [1, 3]
    np.testing.assert_array_equal(B["ang"][:, :, along], B["los"][:, :, along])
    np.testing.assert_allclose(B["ang"][:, :, across], B["los"][:, :, across] * r[:, None, None],
                               rtol=1e-15)
    assert B["ang"][0, 1, 1] == pytest.approx(0.6 * 50.0)    # cos(azimuth) * range


def test_an_angular_rate_error_keeps_a_far_post_stationary() -> None:
    """A post 150 m ahead, seen by a radar whose cross-range velocity is a slowly varying
    azimuth-rate error times the range (AR(1), 0.7 deg/s, 1.5 s), tracked by an IMM of a
    coordinated turn and a stationary model (tracker=best's stages): with the error as
    white noise of the same variance, every frame's sideways velocity counts as fresh
    evidence and the turn keeps a sizeable probability (the post may move); with the
    angular error state the stationary mode holds nearly all of it, on the track born
    at the first frame."""
    from trackfw.association import GlobalNearestNeighbour, MahalanobisCost
    from trackfw.gating import ChiSquareGate
    from trackfw.motion import Stationary

    rng = np.random.default_rng(5)
    sigma, tau, dt, r = np.deg2rad(0.7), 1.5, 1 / 15, 150.0
    a = np.exp(-dt / tau)
    e, frames = rng.normal(scale=sigma), []
    for k in range(150):                                   # 10 s at 15 Hz
        e = a * e + rng.normal(scale=sigma * np.sqrt(1 - a * a))
        z = np.array([r + rng.normal(scale=0.3), rng.normal(scale=1.5),
                      rng.normal(scale=0.2), r * e])
        frames.append(frame(k * dt, "radar", z, speed=0.0, omega=0.0))
    motion = InteractingMultipleModel(
        models=(ConstantTurn(process_noise="continuous_white_noise", accel_noise_psd=0.5,
                             turn_rate_noise_psd=0.05),
                Stationary(process_noise="continuous_white_noise", accel_noise_psd=0.1,
                           velocity_var=1e-4)),
        transition_matrix=((0.999999, 0.000001), (0.000001, 0.999999)),
        initial_probabilities=(0.5, 0.5), unmodelled_var=0.01)
    white = (0.09, 2.25, 0.04, 0.05 + (r * sigma) ** 2)
    error = GaussMarkovError(columns=("vx", "vy"), variance=(1e-3, sigma ** 2),
                             time_constant_s=(tau, tau), frame="angular")
    p_stationary = {}
    for name, sensor in (
            ("white", LinearSensor(process_noise_var=PS, measurement_noise_var=white)),
            ("angular", LinearSensor(process_noise_var=PS, error=error,
                                     measurement_noise_var=(*white[:3], 0.05)))):
        tracker = Tracker(sensors={"radar": sensor}, motion=motion, path="numpy",
                          manager=MOfNManagement(),
                          cost=MahalanobisCost(covariance="innovation"),
                          gate=ChiSquareGate(probability=0.99, covariance="innovation"),
                          associator=GlobalNearestNeighbour(gate="before"))
        state = tracker.initial_state()
        for f in frames:
            state = tracker.update(state, f)
        assert state.tracks.N == 1
        p_stationary[name] = float(state.tracks.mode_prob[0, 1])
        if name == "angular":
            assert state.tracks.track_id[0] == 0
    assert p_stationary["angular"] > 0.999, p_stationary
    assert 1 - p_stationary["white"] > 100 * (1 - p_stationary["angular"]), p_stationary


def test_one_sensor_model_under_two_keys_takes_the_numpy_path() -> None:
    """The compiled lane of a model object shared by two keys could not tell whose error
    states a frame has (the numpy path asks the frame's key): it is not compiled."""
    shared = LinearSensor(process_noise_var=PS, measurement_noise_var=NS_R, error=RADAR_ERR)
    tracker = Tracker(sensors={"radar": shared, "lidar": shared})
    assert tracker.path_for("radar", "radar", CART).startswith("numpy")
