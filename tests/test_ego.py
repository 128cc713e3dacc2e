"""Ego-motion compensation: a world-fixed point seen from a turning ego."""

from __future__ import annotations

import numpy as np
import pytest

from trackfw.ego import PaperEgoCompensation
from trackfw.geometry import frame_rotation
from trackfw.motion import ConstantVelocity

NAMES = ("x", "y", "vx", "vy")


def ego_pose_on_arc(v: float, omega: float, t: float) -> tuple[np.ndarray, float]:
    """Ego position and heading after ``t`` s on an arc from the origin, heading 0."""
    if abs(omega) < 1e-12:
        return np.array([v * t, 0.0]), 0.0
    psi = omega * t
    return np.array([v / omega * np.sin(psi), v / omega * (1 - np.cos(psi))]), psi


def to_ego(p_world: np.ndarray, ego_pos: np.ndarray, psi: float) -> np.ndarray:
    c, s = np.cos(psi), np.sin(psi)
    d = p_world - ego_pos
    return np.array([c * d[0] + s * d[1], -s * d[0] + c * d[1]])


@pytest.mark.parametrize("omega", [0.3, -0.3, 0.05])
def test_world_fixed_point_seen_from_turning_ego(omega: float) -> None:
    v, dt = 15.0, 0.04
    post = np.array([30.0, 8.0])              # a sign post, fixed in the world
    motion, ego = ConstantVelocity(), PaperEgoCompensation()
    x = np.array([[*post, 0.0, 0.0]])         # over-ground velocity of a fixed point: 0
    P = np.eye(4)[None]
    t = 0.0
    for _ in range(50):                       # 2 s of turning
        x, P = motion.predict(x, P, dt, np.zeros((4, 4)))
        x, P = ego.compensate(x, P, NAMES, v, omega, dt)
        t += dt
    pos, psi = ego_pose_on_arc(v, omega, t)
    truth = to_ego(post, pos, psi)
    # the paper's displacement d (cos theta, sin theta) approximates the chord, whose
    # direction is theta / 2: a lateral error of d theta / 2 per step
    per_step = v * dt * abs(omega * dt) / 2
    assert np.linalg.norm(x[0, :2] - truth) < 50 * per_step + 1e-9
    # the velocity of a fixed point stays zero over ground
    np.testing.assert_allclose(x[0, 2:], 0.0, atol=1e-12)


def test_rotation_direction_is_the_physical_one() -> None:
    """Pure rotation on the spot by +theta: a point ahead appears at -theta (to the right)."""
    theta = 0.1
    x = np.array([[20.0, 0.0, 0.0, 0.0]])
    x2, _ = PaperEgoCompensation().compensate(x, np.eye(4)[None], NAMES, 0.0, theta, 1.0)
    assert x2[0, 1] < 0
    np.testing.assert_allclose(x2[0, :2], [20 * np.cos(theta), -20 * np.sin(theta)], atol=1e-12)
    # the paper's literal R_theta would put it on the left: the wrong way
    wrong = frame_rotation(NAMES, +theta) @ x[0]
    assert wrong[1] > 0


def test_cv_target_over_ground_velocity_rotates_with_frame() -> None:
    """A target at constant world velocity, tracked in over-ground velocity: the paper's
    compensation keeps it within the chord error of the truth."""
    v, omega, dt = 20.0, 0.2, 0.04
    tgt0, tgt_v = np.array([25.0, 0.0]), np.array([18.0, 2.0])
    motion, ego = ConstantVelocity(), PaperEgoCompensation()
    x = np.array([[*tgt0, *tgt_v]])
    P = np.eye(4)[None]
    for k in range(1, 26):
        x, P = motion.predict(x, P, dt, np.zeros((4, 4)))
        x, P = ego.compensate(x, P, NAMES, v, omega, dt)
        pos, psi = ego_pose_on_arc(v, omega, k * dt)
        truth_p = to_ego(tgt0 + tgt_v * k * dt, pos, psi)
        c, s = np.cos(psi), np.sin(psi)
        truth_v = np.array([c * tgt_v[0] + s * tgt_v[1], -s * tgt_v[0] + c * tgt_v[1]])
        assert np.linalg.norm(x[0, :2] - truth_p) < k * v * dt * omega * dt / 2 + 1e-9
        np.testing.assert_allclose(x[0, 2:], truth_v, atol=1e-9)
    # covariance stays symmetric positive definite under the rotation
    np.testing.assert_allclose(P[0], P[0].T, atol=1e-12)
    assert np.all(np.linalg.eigvalsh(P[0]) > 0)


@pytest.mark.parametrize("omega", [0.4, -0.25, 1e-9, 0.0])
def test_exact_compensation_matches_truth_to_1e_9(omega: float) -> None:
    from trackfw.ego import ExactEgoCompensation
    v, dt = 22.0, 0.0667
    tgt0, tgt_v = np.array([30.0, -4.0]), np.array([19.0, 1.5])
    x = np.array([[*tgt0, *tgt_v]])
    x, _ = ConstantVelocity().predict(x, np.eye(4)[None], dt, np.zeros((4, 4)))
    x, _ = ExactEgoCompensation().compensate(x, np.eye(4)[None], NAMES, v, omega, dt)
    pos, psi = ego_pose_on_arc(v, omega, dt)
    c, s = np.cos(psi), np.sin(psi)
    np.testing.assert_allclose(x[0, :2], to_ego(tgt0 + tgt_v * dt, pos, psi), atol=1e-9, rtol=0)
    np.testing.assert_allclose(x[0, 2:], [c * tgt_v[0] + s * tgt_v[1],
                                          -s * tgt_v[0] + c * tgt_v[1]], atol=1e-9, rtol=0)
