"""Assignment against brute force, the gate orders, clusters, and the pair set."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from trackfw.association import GlobalNearestNeighbour, MahalanobisCost, PairSet
from trackfw.association.gnn import assign_by_clusters
from trackfw.gating import ChiSquareGate, EuclideanGate

NAMES = ("x", "y", "vx", "vy")


def brute_force_min_cost(d2: np.ndarray) -> float:
    N, M = d2.shape
    best = np.inf
    if N <= M:
        for cols in itertools.permutations(range(M), N):
            best = min(best, sum(d2[i, c] for i, c in enumerate(cols)))
    else:
        for rows in itertools.permutations(range(N), M):
            best = min(best, sum(d2[r, j] for j, r in enumerate(rows)))
    return best


def dense_pairs(N: int, M: int) -> PairSet:
    """A PairSet whose geometry is irrelevant: tests feed their own cost arrays."""
    return PairSet.all_pairs(np.zeros((N, 4)), np.broadcast_to(np.eye(4), (N, 4, 4)).copy(),
                             np.zeros((M, 4)), np.eye(4), NAMES)


def associate(d2: np.ndarray, admissible: np.ndarray, gate: str = "after"):
    pairs = dense_pairs(*d2.shape)
    return GlobalNearestNeighbour(gate=gate).associate(pairs, d2.ravel(), admissible.ravel())


@pytest.mark.parametrize("seed", range(30))
def test_hungarian_is_optimal_on_random_cases(seed: int) -> None:
    rng = np.random.default_rng(seed)
    N, M = rng.integers(1, 6, size=2)
    d2 = rng.exponential(5.0, size=(N, M))
    a = associate(d2, np.ones((N, M), dtype=bool))
    assert len(a.track_index) == min(N, M)
    assert len(set(a.track_index)) == len(a.track_index)
    assert len(set(a.detection_index)) == len(a.detection_index)
    total = d2[a.track_index, a.detection_index].sum()
    assert total == pytest.approx(brute_force_min_cost(d2), abs=1e-12)


@pytest.mark.parametrize("seed", range(20))
def test_gate_after_drops_pairs_outside_the_gate(seed: int) -> None:
    rng = np.random.default_rng(100 + seed)
    N, M = rng.integers(1, 6, size=2)
    d2 = rng.exponential(8.0, size=(N, M))
    admissible = d2 < 7.78
    a = associate(d2, admissible)
    assert np.all(d2[a.track_index, a.detection_index] < 7.78)
    full = associate(d2, np.ones((N, M), bool))
    keep = admissible[full.track_index, full.detection_index]
    np.testing.assert_array_equal(np.sort(a.track_index), np.sort(full.track_index[keep]))


@pytest.mark.parametrize("seed", range(20))
def test_gate_before_is_max_cardinality_min_cost(seed: int) -> None:
    """Brute force over all partial matchings inside the gate."""
    rng = np.random.default_rng(200 + seed)
    N, M = rng.integers(1, 5, size=2)
    d2 = rng.exponential(8.0, size=(N, M))
    admissible = d2 < 7.78
    a = associate(d2, admissible, gate="before")
    best = (0, 0.0)
    for r in range(0, min(N, M) + 1):
        for rows in itertools.combinations(range(N), r):
            for cols in itertools.permutations(range(M), r):
                if all(admissible[i, j] for i, j in zip(rows, cols, strict=True)):
                    c = sum(d2[i, j] for i, j in zip(rows, cols, strict=True))
                    if r > best[0] or (r == best[0] and c < best[1]):
                        best = (r, c)
    assert len(a.track_index) == best[0]
    assert d2[a.track_index, a.detection_index].sum() == pytest.approx(best[1], abs=1e-9)


def test_gate_before_can_keep_a_pair_that_after_loses() -> None:
    # Unconstrained optimum: (0,0) + (1,1) = 1 + 50 = 51 > (0,1) + (1,0) = 3 + 2 = 5, so the
    # optimum is (0,1),(1,0), all gated; make (1,0) inadmissible: after keeps only (0,1),
    # before finds (0,0) and nothing else gated for track 1.
    d2 = np.array([[1.0, 3.0], [2.0, 50.0]])
    admissible = np.array([[True, True], [False, False]])
    after = associate(d2, admissible)
    before = associate(d2, admissible, gate="before")
    assert list(zip(after.track_index, after.detection_index, strict=True)) == [(0, 1)]
    assert list(zip(before.track_index, before.detection_index, strict=True)) == [(0, 0)]


def test_clusters_are_solved_independently() -> None:
    # two far-apart groups: one pair each in a 1x1 cluster plus a 2x2 cluster
    track = np.array([0, 1, 1, 2, 2], dtype=np.intp)
    det = np.array([0, 1, 2, 1, 2], dtype=np.intp)
    cost = np.array([1.0, 1.0, 5.0, 4.0, 1.0])
    chosen = assign_by_clusters(3, 3, track, det, cost)
    assert sorted(zip(track[chosen], det[chosen], strict=True)) == [(0, 0), (1, 1), (2, 2)]


def test_empty_inputs() -> None:
    for N, M in [(0, 0), (0, 3), (3, 0)]:
        pairs = dense_pairs(N, M)
        assert pairs.K == 0
        a = GlobalNearestNeighbour().associate(pairs, np.zeros(0), np.zeros(0, bool))
        assert len(a.track_index) == 0
        assert MahalanobisCost().cost(pairs).shape == (0,)
        assert ChiSquareGate().admit(pairs).shape == (0,)


def test_paper_gate_threshold() -> None:
    assert ChiSquareGate().threshold(4) == pytest.approx(7.7794, abs=1e-4)


def test_covariance_options_and_gates() -> None:
    x = np.zeros((1, 4))
    HPHt = np.eye(4)[None] * 2.0
    z = np.ones((1, 4))
    pairs = PairSet.all_pairs(x, HPHt, z, np.eye(4), NAMES)
    assert MahalanobisCost(covariance="predicted").cost(pairs)[0] == pytest.approx(2.0)
    assert MahalanobisCost(covariance="innovation").cost(pairs)[0] == pytest.approx(4.0 / 3.0)
    assert pairs.log_det("innovation")[0] == pytest.approx(4 * np.log(3.0))
    assert EuclideanGate(max_distance_m=1.5).admit(pairs)[0]          # sqrt(2) m
    assert not EuclideanGate(max_distance_m=1.4).admit(pairs)[0]
    assert not ChiSquareGate(probability=0.01).admit(pairs)[0]
    # the chi-square gate's distance cap: the pair is sqrt(2) m apart, d2 = 2 passes
    assert ChiSquareGate(max_distance_m=1.5).admit(pairs)[0]
    assert not ChiSquareGate(max_distance_m=1.4).admit(pairs)[0]
    assert ChiSquareGate(max_distance_m=1.4).search_radius(HPHt, np.eye(4), NAMES)[0] == 1.4


def test_negative_log_likelihood_cost_is_the_gaussian_density() -> None:
    """d2 + log|S| = -2 log N(z; Hx, S) - m log(2 pi), against scipy, per pair."""
    from scipy.stats import multivariate_normal

    from trackfw.association import NegLogLikelihoodCost

    rng = np.random.default_rng(3)
    x = rng.normal(0, 5, (3, 4))
    A = rng.normal(size=(3, 4, 4))
    HPHt = A @ np.swapaxes(A, 1, 2) + 0.5 * np.eye(4)
    z = rng.normal(0, 5, (4, 4))
    R = np.diag([0.3, 0.2, 0.5, 0.4])
    pairs = PairSet.all_pairs(x, HPHt, z, R, NAMES)
    cost = NegLogLikelihoodCost().cost(pairs)
    for k in range(pairs.K):
        i, j = pairs.track[k], pairs.det[k]
        logpdf = multivariate_normal(x[i], HPHt[i] + R).logpdf(z[j])
        assert cost[k] == pytest.approx(-2 * logpdf - 4 * np.log(2 * np.pi), rel=1e-10)
    pred = NegLogLikelihoodCost(covariance="predicted").cost(pairs)
    np.testing.assert_allclose(pred, pairs.d2("predicted")
                               + pairs.log_det("predicted")[pairs.track], rtol=1e-12)


def test_pair_distances_match_dense() -> None:
    rng = np.random.default_rng(7)
    N, M = 5, 7
    A = rng.normal(size=(N, 4, 4))
    C = A @ np.swapaxes(A, 1, 2) + 4 * np.eye(4)
    zp, z = rng.normal(size=(N, 4)), rng.normal(size=(M, 4))
    pairs = PairSet.all_pairs(zp, C, z, np.eye(4) * 0.5, NAMES)
    d2 = pairs.dense(pairs.d2("predicted"))
    for i in range(N):
        for j in range(M):
            y = z[j] - zp[i]
            assert d2[i, j] == pytest.approx(y @ np.linalg.inv(C[i]) @ y, abs=1e-9)


@pytest.mark.parametrize("gate", [ChiSquareGate(), ChiSquareGate(covariance="innovation",
                                                                  probability=0.99),
                                  ChiSquareGate(max_distance_m=1.0),
                                  EuclideanGate(max_distance_m=2.5)])
@pytest.mark.parametrize("seed", range(3))
def test_spatial_pregate_keeps_every_admissible_pair(gate, seed: int) -> None:
    rng = np.random.default_rng(300 + seed)
    N = 300
    zp = np.column_stack([rng.uniform(0, 400, N), rng.uniform(-10, 10, N),
                          rng.normal(size=(N, 2))])
    A = rng.normal(size=(N, 4, 4)) * 0.5
    C = A @ np.swapaxes(A, 1, 2) + 0.3 * np.eye(4)
    z = np.concatenate([zp[:250] + rng.normal(scale=0.8, size=(250, 4)),
                        np.column_stack([rng.uniform(0, 400, 70), rng.uniform(-10, 10, 70),
                                         rng.normal(size=(70, 2))])])
    R = np.eye(4) * 0.3
    full = PairSet.all_pairs(zp, C, z, R, NAMES)
    radius = gate.search_radius(C, R, NAMES)
    near = PairSet.near_pairs(zp, C, z, R, NAMES, radius)
    admitted_full = set(zip(full.track[gate.admit(full)].tolist(),
                            full.det[gate.admit(full)].tolist(), strict=True))
    admitted_near = set(zip(near.track[gate.admit(near)].tolist(),
                            near.det[gate.admit(near)].tolist(), strict=True))
    assert admitted_full == admitted_near
    assert near.K < full.K / 20
    # gate-first GNN gives the same assignment on both candidate sets
    a = GlobalNearestNeighbour(gate="before").associate(full, full.d2("predicted"),
                                                         gate.admit(full))
    b = GlobalNearestNeighbour(gate="before").associate(near, near.d2("predicted"),
                                                         gate.admit(near))
    assert sorted(zip(a.track_index.tolist(), a.detection_index.tolist(), strict=True)) == \
        sorted(zip(b.track_index.tolist(), b.detection_index.tolist(), strict=True))
