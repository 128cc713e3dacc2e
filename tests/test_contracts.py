"""One contract suite for every component of a family: the same cases for each."""

from __future__ import annotations

import numpy as np
import pytest

from trackfw.association import (
    Association,
    GlobalNearestNeighbour,
    JointProbabilisticDataAssociation,
    NearestNeighbour,
    PairSet,
    ProbabilisticDataAssociation,
)
from trackfw.gating import ChiSquareGate, EuclideanGate
from trackfw.management import FrameOutcome, MOfNManagement, PaperManagement
from trackfw.motion import ConstantAcceleration, ConstantTurn, ConstantVelocity, Stationary
from trackfw.sensors import GaussMarkovError, RandomWalkBias
from trackfw.tracks import TENTATIVE, TrackTable

NAMES = ("x", "y", "vx", "vy")

ASSOCIATORS = [
    GlobalNearestNeighbour(gate="after"),
    GlobalNearestNeighbour(gate="before"),
    NearestNeighbour(),
    ProbabilisticDataAssociation(clutter_density=1e-3, gate_probability=0.99),
    JointProbabilisticDataAssociation(clutter_density=1e-3, gate_probability=0.99),
    JointProbabilisticDataAssociation(clutter_density=1e-3, gate_probability=0.99,
                                      method="murty", k_best=5),
    JointProbabilisticDataAssociation(clutter_density=1e-3, gate_probability=0.99,
                                      max_exact_events=3, k_best=10),
]
HARD = [a for a in ASSOCIATORS if not a.soft]   # not PDA, JPDA
GATES = [ChiSquareGate(), ChiSquareGate(covariance="innovation", probability=0.99),
         ChiSquareGate(max_distance_m=1.0),
         EuclideanGate(max_distance_m=2.0)]
MOTIONS = [ConstantVelocity(), ConstantAcceleration(),
           ConstantVelocity(process_noise="continuous_white_noise", accel_noise_psd=1.0),
           ConstantVelocity(process_noise="discrete_white_noise", accel_noise_psd=1.0),
           ConstantAcceleration(process_noise="continuous_white_noise", accel_noise_psd=1.0),
           ConstantTurn(process_noise="continuous_white_noise", accel_noise_psd=1.0,
                        turn_rate_noise_psd=0.1),
           Stationary(process_noise="continuous_white_noise", accel_noise_psd=0.01)]
ERRORS = [GaussMarkovError(columns=("x", "y"), variance=(0.3, 0.1), time_constant_s=(1.5, 0.7),
                           mean=(-0.4, 0.0)),
          GaussMarkovError(columns=("x", "y", "vx", "vy"), variance=(0.3, 0.1, 0.2, 0.2),
                           time_constant_s=(1.0,) * 4, frame="line_of_sight"),
          GaussMarkovError(columns=("vx", "vy"), variance=(0.1, 1.5e-4),
                           time_constant_s=(1.1, 1.4), frame="angular"),
          RandomWalkBias(columns=("azimuth",), initial_var=(1e-4,)),
          RandomWalkBias(columns=("y", "vy"), initial_var=(0.5, 0.2), walk_var_per_s=(0.01, 0.0))]
MOTIONS += [m.with_error_states(tuple(f"err_s_{c}" for c in e.columns), (e,))
            for m, e in ((MOTIONS[2], ERRORS[0]), (MOTIONS[5], ERRORS[4]),
                         (MOTIONS[6], ERRORS[1]), (MOTIONS[5], ERRORS[2]))]
MANAGERS = [PaperManagement(), MOfNManagement(), MOfNManagement(min_hit_probability=0.5)]


def scene(seed: int, N: int = 6, M: int = 8) -> PairSet:
    """Tracks on a grid, detections near some of them plus clutter."""
    rng = np.random.default_rng(seed)
    zp = np.column_stack([rng.uniform(0, 30, N), rng.uniform(-6, 6, N), rng.normal(size=(N, 2))])
    A = rng.normal(size=(N, 4, 4)) * 0.3
    C = A @ np.swapaxes(A, 1, 2) + 0.5 * np.eye(4)
    near = zp[rng.integers(0, N, M)] + rng.normal(scale=0.7, size=(M, 4))
    z = np.where(rng.uniform(size=(M, 1)) < 0.8, near,
                 np.column_stack([rng.uniform(0, 30, M), rng.uniform(-6, 6, M),
                                  rng.normal(size=(M, 2))]))
    return PairSet.all_pairs(zp, C, z, np.eye(4) * 0.3, NAMES)


def run(assoc, pairs: PairSet) -> Association:
    gate = ChiSquareGate(covariance="innovation", probability=0.99)
    return assoc.associate(pairs, pairs.d2("innovation"), gate.admit(pairs))


def permuted(pairs: PairSet, perm: np.ndarray) -> PairSet:
    """The same problem with detections renumbered: new detection k is old perm[k].

    Innovations of all pairs are ``y_ij = z_j - zp_i``; taking ``zp_0 = 0`` recovers
    ``z_j = y_0j`` and ``zp_i = z_0 - y_i0`` up to a common shift, which leaves every
    innovation unchanged.
    """
    y = pairs.y.reshape(pairs.N, pairs.M, 4)
    z = y[0]
    z_pred = z[0][None, :] - y[:, 0, :]
    return PairSet.all_pairs(z_pred, pairs.HPHt, z[perm], pairs.R, NAMES)


@pytest.mark.parametrize("assoc", ASSOCIATORS, ids=lambda a: repr(a)[:40])
class TestAssociatorContract:
    def test_empty_inputs(self, assoc) -> None:
        for N, M in [(0, 0), (0, 3), (3, 0)]:
            pairs = PairSet.all_pairs(np.zeros((N, 4)), np.broadcast_to(np.eye(4), (N, 4, 4)),
                                      np.zeros((M, 4)), np.eye(4), NAMES)
            a = run(assoc, pairs)
            assert a.track_index.size == 0 and a.unassigned_detections(M).size == M

    @pytest.mark.parametrize("seed", range(8))
    def test_one_detection_per_track_at_most_and_only_gated(self, assoc, seed: int) -> None:
        pairs = scene(seed)
        a = run(assoc, pairs)
        assert len(set(a.track_index.tolist())) == len(a.track_index)
        gated = pairs.dense(ChiSquareGate(covariance="innovation", probability=0.99)
                            .admit(pairs).astype(float), 0.0) > 0
        assert np.all(gated[a.track_index, a.detection_index])
        if a.weights is None:
            assert len(set(a.detection_index.tolist())) == len(a.detection_index)
        else:
            # PDA: weights sum to one with the miss weight, zero outside the gate
            np.testing.assert_allclose(a.weights.sum(axis=1) + a.miss_weight, 1.0, atol=1e-12)
            assert np.all(a.weights[~gated[a.track_index]] == 0)
            assert np.all(a.weights >= 0) and np.all(a.miss_weight >= 0)

    @pytest.mark.parametrize("seed", range(5))
    def test_permutation_invariance(self, assoc, seed: int) -> None:
        pairs = scene(seed)
        perm = np.random.default_rng(seed).permutation(pairs.M)
        a, b = run(assoc, pairs), run(assoc, permuted(pairs, perm))
        assert sorted(zip(a.track_index.tolist(), a.detection_index.tolist(), strict=True)) == \
            sorted(zip(b.track_index.tolist(), perm[b.detection_index].tolist(), strict=True))
        if a.weights is not None and b.weights is not None:
            np.testing.assert_allclose(a.weights[:, perm], b.weights, atol=1e-12)


@pytest.mark.parametrize("gate", GATES, ids=lambda g: repr(g)[:40])
@pytest.mark.parametrize("seed", range(4))
def test_gate_contract(gate, seed: int) -> None:
    pairs = scene(seed)
    mask = gate.admit(pairs)
    assert mask.shape == (pairs.K,) and mask.dtype == bool
    perm = np.random.default_rng(seed).permutation(pairs.M)
    again = permuted(pairs, perm)
    np.testing.assert_array_equal(pairs.dense(mask.astype(float), 0)[:, perm],
                                  again.dense(gate.admit(again).astype(float), 0))
    # a wider gate admits a superset
    wider = gate.model_copy(update={"probability": 0.999}) if hasattr(gate, "probability") \
        else gate.model_copy(update={"max_distance_m": 5.0})
    assert np.all(wider.admit(pairs)[mask])


@pytest.mark.parametrize("motion", MOTIONS, ids=lambda m: repr(m)[:60])
class TestMotionContract:
    def _state(self, motion, N: int = 5):
        rng = np.random.default_rng(0)
        x = rng.normal(size=(N, motion.n)) * 5
        A = rng.normal(size=(N, motion.n, motion.n))
        P = A @ np.swapaxes(A, 1, 2) + np.eye(motion.n)
        Q = np.eye(motion.n) * 0.1
        return x, P, Q

    def test_zero_step_keeps_the_mean(self, motion) -> None:
        x, P, Q = self._state(motion)
        x1, _ = motion.predict(x, P, 0.0, Q)
        np.testing.assert_allclose(x1, x, atol=1e-12)

    def test_steps_compose(self, motion) -> None:
        x, P, Q = self._state(motion)
        a, _ = motion.predict(*motion.predict(x, P, 0.03, Q), 0.05, Q)
        b, _ = motion.predict(x, P, 0.08, Q)
        np.testing.assert_allclose(a, b, atol=1e-12)

    def test_covariance_stays_spd(self, motion) -> None:
        x, P, Q = self._state(motion)
        for _ in range(50):
            x, P = motion.predict(x, P, 0.04, Q)
        np.testing.assert_allclose(P, np.swapaxes(P, 1, 2), atol=1e-9)
        assert np.all(np.linalg.eigvalsh(P) > 0)

    def test_empty(self, motion) -> None:
        x, P = motion.predict(np.zeros((0, motion.n)), np.zeros((0, motion.n, motion.n)), 0.1,
                              np.eye(motion.n))
        assert x.shape == (0, motion.n) and P.shape == (0, motion.n, motion.n)

    def test_velocity_moves_position(self, motion) -> None:
        """A moving model carries its velocity into the position; a stationary one holds
        the position and sets the velocity to zero."""
        x = np.zeros((1, motion.n))
        x[0, motion.index("vx")] = 2.0
        x1, _ = motion.predict(x, np.eye(motion.n)[None], 0.5, np.zeros((motion.n,) * 2))
        still = isinstance(getattr(motion, "model", motion), Stationary)
        assert x1[0, motion.index("x")] == pytest.approx(0.0 if still else 1.0)
        if still:
            assert x1[0, motion.index("vx")] == 0.0


@pytest.mark.parametrize("error", ERRORS, ids=lambda e: repr(e)[:50])
class TestSensorErrorContract:
    def test_zero_step_is_the_identity(self, error) -> None:
        a, q = error.transition(0.0)
        np.testing.assert_array_equal(a, np.ones(error.d))
        np.testing.assert_array_equal(q, np.zeros(error.d))

    def test_steps_compose(self, error) -> None:
        """Two steps are one: a1 a2 = a12 and a2^2 q1 + q2 = q12."""
        a1, q1 = error.transition(0.03)
        a2, q2 = error.transition(0.05)
        a, q = error.transition(0.08)
        np.testing.assert_allclose(a1 * a2, a, rtol=1e-12)
        np.testing.assert_allclose(a2 * a2 * q1 + q2, q, rtol=1e-12, atol=1e-15)

    def test_birth_variance_and_shapes(self, error) -> None:
        a, q = error.transition(0.1)
        assert a.shape == q.shape == error.birth_var.shape == error.prior_mean.shape == (error.d,)
        assert np.all(error.birth_var > 0) and np.all((a > 0) & (a <= 1)) and np.all(q >= 0)

    def test_restriction_keeps_the_law_of_the_columns_kept(self, error) -> None:
        kept = error.restricted(error.columns[:1])
        if error.frame != "sensor":
            assert kept is None                     # half a pair: no state
            return
        assert kept is not None and kept.columns == error.columns[:1]
        np.testing.assert_array_equal(kept.transition(0.2)[0], error.transition(0.2)[0][:1])


def outcome(tracks: TrackTable, t: float, assoc: Association, births: int) -> FrameOutcome:
    ti = assoc.track_index
    return FrameOutcome(t=t, predicted=tracks, association=assoc, x_updated=tracks.x[ti],
                        P_updated=tracks.P[ti], x_birth=np.ones((births, 4)),
                        P_birth=np.broadcast_to(np.eye(4), (births, 4, 4)).copy(),
                        in_coverage=np.ones(tracks.N, bool))


@pytest.mark.parametrize("manager", MANAGERS, ids=lambda m: repr(m)[:40])
class TestManagerContract:
    def test_empty(self, manager) -> None:
        new = manager.manage(outcome(TrackTable.empty(4), 0.0, Association.none(), 0))
        assert new.N == 0

    def test_ids_fresh_unique_and_stable(self, manager) -> None:
        tracks = manager.manage(outcome(TrackTable.empty(4), 0.0, Association.none(), 3))
        assert list(tracks.track_id) == [0, 1, 2]
        seen = set(tracks.track_id.tolist())
        for k in range(1, 8):
            keep = np.arange(tracks.N, dtype=np.intp)[: max(tracks.N - 1, 0)]
            a = Association(keep, keep.copy())
            before = dict(zip(tracks.track_id.tolist(), tracks.x[:, 0].tolist(), strict=True))
            tracks = manager.manage(outcome(tracks, 0.04 * k, a, 1))
            ids = tracks.track_id.tolist()
            assert len(set(ids)) == len(ids)
            new_ids = set(ids) - seen
            assert all(i > max(seen) for i in new_ids)       # never reused
            seen |= new_ids
            for i in set(ids) & set(before):                # kept tracks keep their id
                assert i in before

    def test_associated_tracks_survive(self, manager) -> None:
        tracks = manager.manage(outcome(TrackTable.empty(4), 0.0, Association.none(), 2))
        idx = np.arange(tracks.N, dtype=np.intp)
        for k in range(1, 6):
            tracks = manager.manage(outcome(tracks, 0.04 * k, Association(idx, idx), 0))
        assert tracks.N == 2 and np.all(tracks.status != TENTATIVE)
