"""The constant-turn (coordinated turn) motion model."""

from __future__ import annotations

import numpy as np
import pytest
from pydantic import ValidationError

from trackfw import SensorFrame, Tracker, build_tracker
from trackfw.association import MahalanobisCost
from trackfw.ego import ExactEgoCompensation, PaperEgoCompensation, arc_displacement
from trackfw.gating import EuclideanGate
from trackfw.management import MOfNManagement
from trackfw.motion import ConstantTurn, ConstantVelocity
from trackfw.motion.ct import turn_coefficients
from trackfw.sensors import LinearSensor, PolarRadar, polar_measurement

CT = ConstantTurn(process_noise="continuous_white_noise", accel_noise_psd=0.5,
                  turn_rate_noise_psd=0.02)


def _circle(t: np.ndarray, c=(3.0, -2.0), rho: float = 25.0, phi0: float = 0.4,
            w: float = 0.3) -> np.ndarray:
    """Exact circular motion: centre c, radius rho, angle phi0 + w t; state (T, 5)."""
    phi = phi0 + w * t
    return np.stack([c[0] + rho * np.cos(phi), c[1] + rho * np.sin(phi),
                     -rho * w * np.sin(phi), rho * w * np.cos(phi), np.full_like(t, w)], axis=1)


@pytest.mark.parametrize("w", [0.3, -0.55, 1e-4, 1e-9])
def test_noise_free_turn_is_exact(w: float) -> None:
    model = ConstantTurn(process_noise="sensor")
    rng = np.random.default_rng(0)
    dts = rng.uniform(0.01, 0.3, size=60)
    t = np.concatenate([[0.0], np.cumsum(dts)])
    truth = _circle(t, rho=5.0 / max(abs(w), 0.2), w=w)
    x, P = truth[:1].copy(), np.eye(5)[None] * 0.1
    for k, dt in enumerate(dts):
        x, P = model.predict(x, P, float(dt), np.zeros((5, 5)))
        np.testing.assert_allclose(x[0], truth[k + 1], rtol=0, atol=1e-9)


def test_omega_zero_is_constant_velocity() -> None:
    cv = ConstantVelocity(process_noise="continuous_white_noise", accel_noise_psd=0.5)
    rng = np.random.default_rng(1)
    x = rng.normal(size=(7, 5)) * 4
    x[:, 4] = 0.0
    A = rng.normal(size=(7, 4, 4))
    P = np.zeros((7, 5, 5))
    P[:, :4, :4] = A @ np.swapaxes(A, 1, 2) + np.eye(4)
    xc, Pc = CT.predict(x, P, 0.08, None)
    xv, Pv = cv.predict(x[:, :4], P[:, :4, :4], 0.08, None)
    np.testing.assert_allclose(xc[:, :4], xv, rtol=0, atol=1e-12)
    np.testing.assert_allclose(Pc[:, :4, :4], Pv, rtol=0, atol=1e-12)
    assert Pc[0, 4, 4] == pytest.approx(0.02 * 0.08)
    np.testing.assert_allclose(CT.noise(0.08)[:4, :4], cv.noise(0.08), atol=0)


def test_discrete_turn_rate_noise() -> None:
    m = ConstantTurn(process_noise="discrete_white_noise", accel_noise_psd=9.0,
                     turn_rate_noise_psd=0.3)
    cv = ConstantVelocity(process_noise="discrete_white_noise", accel_noise_psd=9.0)
    Q = m.noise(0.05)
    np.testing.assert_allclose(Q[:4, :4], cv.noise(0.05))
    assert Q[4, 4] == pytest.approx(0.3 * 0.05 ** 2)
    np.testing.assert_array_equal(Q[4, :4], 0.0)


def test_series_is_continuous_with_the_exact_form() -> None:
    def ref(u):
        return (np.sin(u) / u, (1 - np.cos(u)) / u, (u * np.cos(u) - np.sin(u)) / u ** 2,
                (u * np.sin(u) - 1 + np.cos(u)) / u ** 2)

    # just inside the series' range it equals the closed forms (whose own cancellation
    # error there is ~1e-14 relative)
    for edge in (0.1, -0.1, 0.05):
        u = np.array([edge * (1 - 1e-12)])
        for a, b in zip(turn_coefficients(u), ref(u), strict=True):
            assert a[0] == pytest.approx(b[0], rel=1e-12)
    sinc, cosc, dsinc, dcosc = turn_coefficients(np.array([0.0, 1e-300, 1e-8]))
    np.testing.assert_allclose(sinc, 1.0, atol=1e-15)
    np.testing.assert_allclose(cosc, [0.0, 5e-301, 5e-9], rtol=1e-12)
    np.testing.assert_allclose(dsinc, [0.0, -1e-300 / 3, -1e-8 / 3], rtol=1e-12)
    np.testing.assert_allclose(dcosc, 0.5, atol=1e-15)
    u = np.linspace(-2.0, 2.0, 41)
    u = u[np.abs(u) > 1e-3]
    for a, b in zip(turn_coefficients(u), ref(u), strict=True):
        np.testing.assert_allclose(a, b, rtol=1e-10, atol=1e-12)


@pytest.mark.parametrize("w", [0.4, 0.0, -1e-5, 2.0])
def test_jacobian_is_the_derivative(w: float) -> None:
    x = np.array([[3.0, -1.0, 4.0, 2.5, w]])
    dt, eps = 0.3, 1e-6
    F = CT.jacobian(x, dt)[0]
    for i in range(5):
        d = np.zeros(5)
        d[i] = eps
        num = (CT.propagate(x + d, dt) - CT.propagate(x - d, dt))[0] / (2 * eps)
        np.testing.assert_allclose(F[:, i], num, rtol=1e-7, atol=1e-8)


def test_covariance_is_the_linearised_propagation() -> None:
    rng = np.random.default_rng(2)
    x = rng.normal(size=(4, 5))
    A = rng.normal(size=(4, 5, 5))
    P = A @ np.swapaxes(A, 1, 2) + np.eye(5)
    xp, Pp = CT.predict(x, P, 0.1, None)
    F = CT.jacobian(x, 0.1)
    np.testing.assert_allclose(Pp, F @ P @ np.swapaxes(F, 1, 2) + CT.noise(0.1), atol=1e-12)
    np.testing.assert_allclose(xp, CT.propagate(x, 0.1))


def test_motion_contract() -> None:
    """The checks of tests/test_contracts.py::TestMotionContract, for ConstantTurn."""
    rng = np.random.default_rng(0)
    x = rng.normal(size=(5, 5)) * 5
    x[:, 4] *= 0.1
    A = rng.normal(size=(5, 5, 5))
    P = A @ np.swapaxes(A, 1, 2) + np.eye(5)
    Q = np.eye(5) * 0.1
    for m in (CT, ConstantTurn(process_noise="sensor")):
        np.testing.assert_allclose(m.predict(x, P, 0.0, Q)[0], x, atol=1e-12)
        a, _ = m.predict(*m.predict(x, P, 0.03, Q), 0.05, Q)
        np.testing.assert_allclose(a, m.predict(x, P, 0.08, Q)[0], atol=1e-12)
        xx, PP = x, P
        for _ in range(100):
            xx, PP = m.predict(xx, PP, 0.04, Q)
        assert np.all(np.linalg.eigvalsh(PP) > 0)
        e0, e1 = m.predict(np.zeros((0, 5)), np.zeros((0, 5, 5)), 0.1, np.eye(5))
        assert e0.shape == (0, 5) and e1.shape == (0, 5, 5)
        v = np.zeros((1, 5))
        v[0, 2] = 2.0
        assert m.predict(v, np.eye(5)[None], 0.5, np.zeros((5, 5)))[0][0, 0] == pytest.approx(1)


def test_configuration_errors() -> None:
    with pytest.raises(ValidationError, match="turn_rate_noise_psd"):
        ConstantTurn(process_noise="continuous_white_noise", accel_noise_psd=1.0)
    with pytest.raises(ValueError, match="P_S"):
        ConstantTurn().predict(np.zeros((1, 5)), np.eye(5)[None], 0.1, None)
    with pytest.raises(NotImplementedError, match="propagate"):
        CT.transition(0.1)
    with pytest.raises(ValidationError, match="5-dimensional"):
        Tracker(motion=ConstantTurn(), sensors={"lidar": LinearSensor(
            process_noise_var=(0.1,) * 4, measurement_noise_var=(0.1, 0.1))})


@pytest.mark.parametrize("ego", [ExactEgoCompensation(), PaperEgoCompensation()])
def test_turn_rate_is_frame_invariant(ego) -> None:
    """A target turning over ground, seen from a turning ego: CT prediction of the
    over-ground state in the old ego frame, then ego compensation, equals the truth in
    the new ego frame, with omega untouched (exact compensation: to 1e-9; the paper's
    chord approximation: to its d theta / 2 error)."""
    speed, w_e, dt = 15.0, 0.2, 0.1
    truth_t = _circle(np.array([0.0, dt]), c=(40.0, 10.0), rho=30.0, w=-0.35)  # world frame
    # ego at the origin with heading 0 at t = 0; at dt it is at D with heading w_e dt
    D = np.array(arc_displacement(speed, w_e, dt))
    psi = w_e * dt
    Rm = np.array([[np.cos(psi), np.sin(psi)], [-np.sin(psi), np.cos(psi)]])      # R(-psi)
    x_old = truth_t[:1].copy()                       # over-ground velocity, old ego frame
    xp, Pp = CT.predict(x_old, np.eye(5)[None], dt, None)
    xn, _ = ego.compensate(xp, Pp, CT.state_names, speed, w_e, dt)
    expect = np.concatenate([Rm @ (truth_t[1, :2] - D), Rm @ truth_t[1, 2:4], [-0.35]])
    tol = 1e-9 if isinstance(ego, ExactEgoCompensation) else speed * dt * psi
    np.testing.assert_allclose(xn[0], expect, atol=tol)
    assert xn[0, 4] == -0.35


def test_tracker_learns_the_turn_rate() -> None:
    """CT + polar UKF radar + lidar in the tracker on a noisy circle: the turn rate
    converges to the truth and beats constant velocity on velocity error."""
    dt = 0.05
    t = np.arange(300) * dt
    truth = _circle(t, c=(0.0, 0.0), rho=10.0, phi0=0.0, w=0.5)
    rng = np.random.default_rng(4)
    sensors = {"lidar": LinearSensor(measurement_noise_var=(0.0225, 0.0225), unmeasured_var=4.0),
               "radar": PolarRadar(measurement_noise_var=(0.09, 0.0009, 0.09), method="ukf",
                                   unmeasured_var=4.0)}
    errs = {}
    for name, motion in (("ct", CT), ("cv", ConstantVelocity(
            process_noise="continuous_white_noise", accel_noise_psd=3.0))):
        tr = Tracker(motion=motion, sensors=sensors, cost=MahalanobisCost(covariance="innovation"),
                     gate=EuclideanGate(max_distance_m=1e9),
                     manager=MOfNManagement(confirm_hits=1, confirm_window=1, max_misses=10 ** 6,
                                            max_coast_s=1e9))
        state = tr.initial_state()
        err = []
        for k, tk in enumerate(t):
            if k % 2 == 0:
                z = truth[k, :2] + rng.normal(size=2) * 0.15
                f = SensorFrame(t=tk, sensor="lidar", frame=k, z=z[None], measures=("x", "y"),
                                object_id=np.array([-1]), speed_mps=0.0, yaw_rate_rps=0.0)
            else:
                z = polar_measurement(truth[k:k + 1, :4], ("range", "azimuth", "range_rate"),
                                      0.1)[0] + rng.normal(size=3) * [0.3, 0.03, 0.3]
                f = SensorFrame(t=tk, sensor="radar", frame=k, z=z[None],
                                measures=("range", "azimuth", "range_rate"),
                                object_id=np.array([-1]), speed_mps=0.0, yaw_rate_rps=0.0)
            state = tr.update(state, f)
            assert state.tracks.N == 1
            err.append(state.tracks.x[0, 2:4] - truth[k, 2:4])
        errs[name] = np.sqrt(np.mean(np.square(err[100:])))
        if name == "ct":
            assert state.tracks.x[0, 4] == pytest.approx(0.5, abs=0.05)
    assert errs["ct"] < 0.7 * errs["cv"]


def test_shipped_option_builds() -> None:
    from pathlib import Path

    import yaml

    import trackfw
    cfg = yaml.safe_load((Path(trackfw.CONF_DIR) / "motion" / "ct.yaml").read_text())
    tracker = build_tracker({"_target_": "trackfw.Tracker", "motion": cfg,
                             "sensors": {"radar": {"_target_": "trackfw.sensors.PolarRadar",
                                                   "measurement_noise_var": [0.09, 0.0009, 0.09]}}})
    assert isinstance(tracker.motion, ConstantTurn) and tracker.motion.n == 5


def _lidar_birth(motion) -> tuple[np.ndarray, np.ndarray]:
    tracker = Tracker(motion=motion, sensors={"lidar": LinearSensor(
        measurement_noise_var=(0.0225, 0.0225), unmeasured_var=25.0)},
        manager=MOfNManagement(confirm_hits=1, confirm_window=1))
    frame = SensorFrame(t=0.0, sensor="lidar", frame=0, z=np.array([[3.0, -1.0]]),
                        measures=("x", "y"), object_id=np.array([-1]), speed_mps=0.0,
                        yaw_rate_rps=0.0)
    tracks = tracker.update(tracker.initial_state(), frame).tracks
    return tracks.x[0], tracks.P[0]


def test_birth_var_sets_the_turn_rate_prior() -> None:
    """Without birth_var omega gets the sensor's unmeasured_var; with it, its own
    variance, uncorrelated, and nothing else changes."""
    x0, P0 = _lidar_birth(CT)
    assert P0[4, 4] == 25.0
    x1, P1 = _lidar_birth(ConstantTurn(**{**CT.model_dump(), "birth_var": {"omega": 0.1}}))
    np.testing.assert_array_equal(x1, x0)
    expect = P0.copy()
    expect[4, 4] = 0.1
    np.testing.assert_array_equal(P1, expect)
    np.testing.assert_array_equal(P1[4, :4], 0.0)
    assert np.all(np.linalg.eigvalsh(P1) > 0)


def test_birth_var_of_an_imm_is_on_the_common_state() -> None:
    from trackfw.motion import InteractingMultipleModel
    cv = ConstantVelocity(process_noise="continuous_white_noise", accel_noise_psd=1.0)
    imm = InteractingMultipleModel(models=[cv, CT], transition_matrix=[[0.9, 0.1], [0.1, 0.9]],
                                   birth_var={"omega": 0.04})
    _, P = _lidar_birth(imm)
    assert P[4, 4] == 0.04 and P[2, 2] == 25.0
    with pytest.raises(ValidationError, match="set birth_var on the InteractingMultipleModel"):
        InteractingMultipleModel(
            models=[cv, ConstantTurn(**{**CT.model_dump(), "birth_var": {"omega": 0.1}})],
            transition_matrix=[[0.9, 0.1], [0.1, 0.9]])


@pytest.mark.parametrize("birth_var, message", [
    ({"vx": 1.0}, "'vx' is not a state component the sensors leave unset"),
    ({"yaw": 1.0}, r"ConstantTurn has \['omega'\]"),
    ({"omega": 0.0}, "must be a finite variance > 0, got 0.0"),
    ({"omega": float("inf")}, "must be a finite variance > 0"),
])
def test_bad_birth_var_is_refused(birth_var: dict, message: str) -> None:
    with pytest.raises(ValidationError, match=message):
        ConstantTurn(process_noise="continuous_white_noise", accel_noise_psd=1.0,
                     turn_rate_noise_psd=0.01, birth_var=birth_var)
    with pytest.raises(ValidationError, match="ConstantVelocity has none"):
        ConstantVelocity(birth_var={"omega": 0.1})
