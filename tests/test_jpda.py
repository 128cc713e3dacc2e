"""JPDA against PDA, against brute-force enumeration, and Murty's k-best against brute force."""

from __future__ import annotations

import itertools

import numpy as np
import pytest
from scipy.stats import multivariate_normal

from trackfw.association import (
    JointProbabilisticDataAssociation,
    PairSet,
    ProbabilisticDataAssociation,
)
from trackfw.association.jpda import (
    enumerate_joint_events,
    joint_event_marginals,
    k_best_joint_events,
    murty_k_best,
)
from trackfw.gating import ChiSquareGate

NAMES = ("x", "y", "vx", "vy")
PD, PG, LAMBDA = 0.9, 0.99, 1e-3
GATE = ChiSquareGate(covariance="innovation", probability=PG)


def jpda(**kw) -> JointProbabilisticDataAssociation:
    return JointProbabilisticDataAssociation(detection_probability=PD, gate_probability=PG,
                                             clutter_density=LAMBDA, **kw)


def pda() -> ProbabilisticDataAssociation:
    return ProbabilisticDataAssociation(detection_probability=PD, gate_probability=PG,
                                        clutter_density=LAMBDA)


def random_pairs(rng: np.random.Generator, N: int, M: int, spread: float = 1.0,
                 centres: np.ndarray | None = None) -> PairSet:
    """``N`` tracks (at ``centres`` or close together) and ``M`` detections around them."""
    zp = np.zeros((N, 4)) if centres is None else centres.astype(float).copy()
    zp[:, :2] += rng.normal(scale=spread, size=(N, 2))
    A = rng.normal(size=(N, 4, 4)) * 0.3
    C = A @ np.swapaxes(A, 1, 2) + 0.5 * np.eye(4)
    z = zp[rng.integers(0, N, M)] + rng.normal(scale=0.8, size=(M, 4))
    return PairSet.all_pairs(zp, C, z, np.eye(4) * 0.3, NAMES)


def run(assoc, pairs: PairSet, admissible: np.ndarray | None = None):
    adm = GATE.admit(pairs) if admissible is None else admissible
    return assoc.associate(pairs, pairs.d2("innovation"), adm)


def brute_force_marginals(pairs: PairSet, gated: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(N, M) beta and (N,) beta0 by enumerating every feasible event, from the textbook
    event probability (no normalisation tricks): pairs P_D N(nu; 0, S_i) / lambda,
    missed tracks 1 - P_D P_G."""
    N, M = pairs.N, pairs.M
    y = pairs.y.reshape(N, M, -1)
    lik = np.array([[multivariate_normal(np.zeros(pairs.m), pairs.S[i]).pdf(y[i, j])
                     for j in range(M)] for i in range(N)])
    options = [[-1, *np.flatnonzero(gated[i]).tolist()] for i in range(N)]
    beta = np.zeros((N, M))
    beta0 = np.zeros(N)
    total = 0.0
    for ev in itertools.product(*options):
        dets = [j for j in ev if j >= 0]
        if len(dets) != len(set(dets)):
            continue
        p = 1.0
        for i, j in enumerate(ev):
            p *= PD * lik[i, j] / LAMBDA if j >= 0 else 1 - PD * PG
        total += p
        for i, j in enumerate(ev):
            if j >= 0:
                beta[i, j] += p
            else:
                beta0[i] += p
    return beta / total, beta0 / total


def full_rows(a, N: int, M: int) -> tuple[np.ndarray, np.ndarray]:
    """Weights (N, M) and miss weights (N,) with the tracks that were not updated as
    missed for sure."""
    beta = np.zeros((N, M))
    beta0 = np.ones(N)
    if a.weights is not None:
        beta[a.track_index] = a.weights
        beta0[a.track_index] = a.miss_weight
    return beta, beta0


# ---------------------------------------------------------------- JPDA vs PDA


@pytest.mark.parametrize("seed", range(10))
def test_single_track_equals_pda(seed: int) -> None:
    rng = np.random.default_rng(seed)
    pairs = random_pairs(rng, 1, int(rng.integers(1, 7)))
    adm = np.ones(pairs.K, dtype=bool)        # every detection in the gate: the worst case
    a, b = run(jpda(), pairs, adm), run(pda(), pairs, adm)
    np.testing.assert_array_equal(a.track_index, b.track_index)
    np.testing.assert_array_equal(a.detection_index, b.detection_index)
    np.testing.assert_allclose(a.weights, b.weights, rtol=0, atol=1e-12)
    np.testing.assert_allclose(a.miss_weight, b.miss_weight, rtol=0, atol=1e-12)
    np.testing.assert_array_equal(a.used, b.used)


@pytest.mark.parametrize("method", ["exact", "murty"])
@pytest.mark.parametrize("seed", range(5))
def test_single_track_event_enumeration_equals_pda(method: str, seed: int) -> None:
    """The same through the joint-event path (not the closed form of lone tracks)."""
    rng = np.random.default_rng(seed)
    pairs = random_pairs(rng, 1, 5)
    adm = np.ones(pairs.K, dtype=bool)
    j = jpda()
    L = (-0.5 * pairs.d2("innovation") - j.log_b(pairs)[0])[None, :]
    res = joint_event_marginals(L, method=method, k_best=100)  # type: ignore[arg-type]
    b = run(pda(), pairs, adm)
    assert res.n_events == 6 and res.method == method
    np.testing.assert_allclose(res.beta, b.weights, rtol=0, atol=1e-12)
    np.testing.assert_allclose(res.beta0, b.miss_weight, rtol=0, atol=1e-12)


@pytest.mark.parametrize("seed", range(5))
def test_well_separated_tracks_equal_pda_per_track(seed: int) -> None:
    rng = np.random.default_rng(seed)
    centres = np.array([[0.0, 0, 0, 0], [200.0, 0, 0, 0], [0, 150.0, 0, 0]])
    pairs = random_pairs(rng, 3, 9, centres=centres)
    a, b = run(jpda(), pairs), run(pda(), pairs)
    sol = jpda().solve(pairs, GATE.admit(pairs))
    assert np.all(sol.cluster_tracks == 1) and np.all(sol.cluster_method == "pda")
    np.testing.assert_array_equal(a.track_index, b.track_index)
    np.testing.assert_allclose(a.weights, b.weights, rtol=0, atol=1e-12)
    np.testing.assert_allclose(a.miss_weight, b.miss_weight, rtol=0, atol=1e-12)


def test_shared_detection_counts_less_than_in_pda() -> None:
    """Two tracks, one detection between them: JPDA splits it, PDA gives it to both."""
    zp = np.array([[0.0, -0.5, 0, 0], [0.0, 0.5, 0, 0]])
    z = np.array([[0.0, 0.0, 0, 0]])
    pairs = PairSet.all_pairs(zp, np.broadcast_to(np.eye(4), (2, 4, 4)).copy(), z,
                              np.eye(4) * 0.3, NAMES)
    a, b = run(jpda(), pairs), run(pda(), pairs)
    assert np.all(a.weights < b.weights)
    assert a.weights.sum() <= 1.0 + 1e-12          # one detection: at most one owner


# ---------------------------------------------------------------- exact enumeration


@pytest.mark.parametrize("seed", range(25))
def test_marginals_sum_to_one_with_the_miss_weight(seed: int) -> None:
    rng = np.random.default_rng(seed)
    pairs = random_pairs(rng, int(rng.integers(1, 6)), int(rng.integers(1, 8)))
    for assoc in (jpda(), jpda(method="murty", k_best=4), jpda(max_exact_events=2, k_best=3)):
        a = run(assoc, pairs)
        if a.weights is None:
            continue
        np.testing.assert_allclose(a.weights.sum(axis=1) + a.miss_weight, 1.0, atol=1e-12)
        # a detection belongs to at most one track in every event
        assert np.all(a.weights.sum(axis=0) <= 1.0 + 1e-12)


@pytest.mark.parametrize("seed", range(20))
def test_exact_equals_brute_force_on_small_random_clusters(seed: int) -> None:
    rng = np.random.default_rng(100 + seed)
    N, M = int(rng.integers(1, 5)), int(rng.integers(1, 6))
    pairs = random_pairs(rng, N, M, spread=0.7)
    gated = rng.uniform(size=(N, M)) < 0.7            # any gate pattern: several clusters
    a = run(jpda(), pairs, gated.ravel())
    beta, beta0 = full_rows(a, N, M)
    want, want0 = brute_force_marginals(pairs, gated)
    np.testing.assert_allclose(beta, want, rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(beta0, want0, rtol=1e-9, atol=1e-12)


def test_enumeration_counts_every_feasible_event_and_stops_at_the_cap() -> None:
    rng = np.random.default_rng(3)
    for _ in range(20):
        N, M = int(rng.integers(1, 5)), int(rng.integers(0, 5))
        gated = rng.uniform(size=(N, M)) < 0.6
        options = [[-1, *np.flatnonzero(gated[i]).tolist()] for i in range(N)]
        want = {ev for ev in itertools.product(*options)
                if len([j for j in ev if j >= 0]) == len({j for j in ev if j >= 0})}
        events = enumerate_joint_events(gated, 10_000)
        assert events is not None
        assert {tuple(e) for e in events.tolist()} == want and len(events) == len(want)
        assert enumerate_joint_events(gated, len(want)) is not None
        if len(want) > 1:
            assert enumerate_joint_events(gated, len(want) - 1) is None


# ---------------------------------------------------------------- Murty's k-best


def brute_force_assignments(cost: np.ndarray) -> list[tuple[float, tuple[int, ...]]]:
    n_r, n_c = cost.shape
    out = []
    for cols in itertools.permutations(range(n_c), n_r):
        total = sum(cost[r, c] for r, c in enumerate(cols))
        if np.isfinite(total):
            out.append((float(total), cols))
    return sorted(out)


@pytest.mark.parametrize("seed", range(15))
def test_murty_gives_the_brute_force_k_best(seed: int) -> None:
    rng = np.random.default_rng(seed)
    n_r = int(rng.integers(1, 5))
    n_c = int(rng.integers(n_r, 6))
    cost = rng.normal(size=(n_r, n_c)) * 3
    cost[rng.uniform(size=cost.shape) < 0.2] = np.inf
    want = brute_force_assignments(cost)
    k = int(rng.integers(1, 25))
    cols, costs = murty_k_best(cost, k)
    assert len(costs) == min(k, len(want))
    np.testing.assert_allclose(costs, [c for c, _ in want[:len(costs)]], atol=1e-9)
    assert [tuple(c) for c in cols.tolist()] == [a for _, a in want[:len(costs)]]
    assert len({tuple(c) for c in cols.tolist()}) == len(costs)        # no repeats


def test_murty_edge_cases() -> None:
    cols, costs = murty_k_best(np.full((2, 2), np.inf), 5)
    assert cols.shape == (0, 2) and costs.size == 0
    with pytest.raises(ValueError, match="n_rows <= n_cols"):
        murty_k_best(np.zeros((3, 2)), 1)


def test_k_best_events_are_the_most_likely_events() -> None:
    rng = np.random.default_rng(7)
    L = rng.normal(size=(3, 4)) * 2
    L[rng.uniform(size=L.shape) < 0.3] = -np.inf
    events = enumerate_joint_events(np.isfinite(L), 10_000)
    assert events is not None
    Lx = np.concatenate([L, np.zeros((3, 1))], axis=1)
    score = Lx[np.arange(3), np.where(events < 0, 4, events)].sum(axis=1)
    order = np.argsort(-score, kind="stable")
    best = k_best_joint_events(L, 6)
    assert [tuple(e) for e in best.tolist()] == [tuple(e) for e in events[order[:6]].tolist()]


@pytest.mark.parametrize("seed", range(4))
def test_k_best_jpda_converges_to_exact(seed: int) -> None:
    rng = np.random.default_rng(seed)
    L = rng.normal(size=(4, 5)) - 1.0
    exact = joint_event_marginals(L, "exact", max_exact_events=10_000)
    errors = []
    for k in (1, 3, 10, 30, 100, exact.n_events):
        approx = joint_event_marginals(L, "murty", k_best=k)
        assert approx.n_events == min(k, exact.n_events)
        errors.append(np.abs(approx.beta - exact.beta).max())
    assert errors[-1] < 1e-12
    assert all(b <= a + 1e-12 for a, b in zip(errors[1:], errors[2:], strict=False))
    assert errors[-2] < errors[1]


# ---------------------------------------------------------------- bounded work


def test_cluster_of_30_evaluates_at_most_the_cap() -> None:
    rng = np.random.default_rng(0)
    N = 30
    zp = np.column_stack([np.linspace(0.0, 3.0, N), np.zeros(N), np.zeros((N, 2))])
    z = zp + rng.normal(scale=0.3, size=zp.shape)
    pairs = PairSet.all_pairs(zp, np.broadcast_to(np.eye(4), (N, 4, 4)).copy(), z,
                              np.eye(4) * 0.3, NAMES)
    adm = GATE.admit(pairs)
    assert adm.all()                                 # one cluster, ~30! * e events
    assoc = jpda(max_exact_events=500, k_best=50)
    sol = assoc.solve(pairs, adm)
    assert sol.cluster_tracks.tolist() == [30] and sol.cluster_detections.tolist() == [30]
    assert sol.cluster_method.tolist() == ["murty"] and sol.cluster_events.tolist() == [50]
    a = sol.association
    assert a.weights is not None and a.miss_weight is not None
    np.testing.assert_allclose(a.weights.sum(axis=1) + a.miss_weight, 1.0, atol=1e-12)
    assert enumerate_joint_events(adm.reshape(N, N), 500) is None


def test_small_clusters_are_exact_large_ones_capped() -> None:
    rng = np.random.default_rng(1)
    centres = np.array([[0.0, 0, 0, 0], [0.5, 0, 0, 0], [100.0, 0, 0, 0]])
    pairs = random_pairs(rng, 3, 8, spread=0.1, centres=centres)
    sol = jpda(max_exact_events=1000).solve(pairs, GATE.admit(pairs))
    assert np.all(sol.cluster_events <= 1000)
    assert set(sol.cluster_method.tolist()) <= {"pda", "exact"}
    capped = jpda(max_exact_events=2, k_best=4).solve(pairs, GATE.admit(pairs))
    multi = capped.cluster_tracks > 1
    assert np.all(capped.cluster_method[multi] == "murty")
    assert np.all(capped.cluster_events[multi] <= 4)


# ---------------------------------------------------------------- in the tracker


def test_tracker_runs_jpda_with_the_gate_it_requires() -> None:
    """The JPDA brings its gate (chi-square on S at its P_G): the tracker is built without
    one and uses it."""
    from trackfw import SensorFrame, Tracker
    from trackfw.management import MOfNManagement
    from trackfw.motion import ConstantVelocity
    from trackfw.sensors import LinearSensor

    sensor = LinearSensor(measurement_noise_var=(0.3, 0.3))
    motion = ConstantVelocity(process_noise="continuous_white_noise", accel_noise_psd=1.0)
    tracker = Tracker(motion=motion, associator=jpda(), manager=MOfNManagement(),
                      sensors={"lidar": sensor})
    assert tracker.gate == ChiSquareGate()          # the paper's, which the JPDA replaces
    assert tracker.active_gate == ChiSquareGate(covariance="innovation", probability=PG)
    rng = np.random.default_rng(0)
    state = tracker.initial_state()
    for k in range(20):
        truth = np.array([[20.0, -0.8], [20.0, 0.8]])
        frame = SensorFrame(t=0.04 * k, sensor="lidar", frame=k,
                            z=truth + rng.normal(scale=0.3, size=(2, 2)), measures=("x", "y"),
                            object_id=np.array([-1, -1]), speed_mps=0.0, yaw_rate_rps=0.0)
        state = tracker.update(state, frame)
    assert state.tracks.N == 2
    np.testing.assert_allclose(np.sort(state.tracks.x[:, 1]), [-0.8, 0.8], atol=0.4)
