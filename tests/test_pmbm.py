"""The PMBM tracker (trackfw.rfs.PoissonMultiBernoulliMixture): its k-best assignment
against brute force, its reduction to the Bernoulli filter and to PDA on one target
(to 1e-9), its configuration and a two-target crossing."""

from __future__ import annotations

import itertools

import numpy as np
import pytest
from test_gmphd import Q_PSD, R_VAR, counts_leaving_coverage, frame

from trackfw import kalman
from trackfw.association import ProbabilisticDataAssociation
from trackfw.builder import build_tracker
from trackfw.ego import NoEgoCompensation
from trackfw.errors import ConfigError
from trackfw.motion import ConstantVelocity
from trackfw.pairs import PairSet
from trackfw.rfs import PMBMState, PoissonMultiBernoulliMixture, k_best_assignments
from trackfw.rfs.pmbm import k_best_sums
from trackfw.sensors import LinearSensor
from trackfw.tracks import TENTATIVE, TrackTable

MOTION = ConstantVelocity(process_noise="continuous_white_noise", accel_noise_psd=Q_PSD)


def small_pmbm(**kw: object) -> PoissonMultiBernoulliMixture:
    fields: dict[str, object] = dict(
        motion=MOTION, ego=NoEgoCompensation(), velocity="relative_rate",
        sensors={"lidar": LinearSensor(measurement_noise_var=R_VAR, unmeasured_var=25.0)},
        detection_probability=0.9, survival_probability=0.98, clutter_density=2e-3,
        birth_weight=0.05)
    fields.update(kw)
    return PoissonMultiBernoulliMixture(**fields)  # type: ignore[arg-type]


def one_bernoulli(r: float, x: np.ndarray, P: np.ndarray) -> PMBMState:
    """One track with one single-target hypothesis, an empty PPP."""
    empty = TrackTable.empty(4)
    sth = empty.append_new(x[None], P[None], 0.0, status=TENTATIVE)
    return PMBMState(tracks=empty, t=0.0, undetected=empty, w_u=np.zeros(0), hypotheses=sth,
                     r=np.array([r]), track_ids=np.array([0], np.int64),
                     A=np.zeros((1, 1), np.intp), log_w=np.zeros(1))


X0 = np.array([10.0, 2.0, 5.0, -1.0])
P0 = np.diag([0.8, 0.5, 2.0, 1.0])
P0[0, 2] = P0[2, 0] = 0.4


# ---------------------------------------------------------------- k best assignments


def brute_force(n_t: int, M: int, cost: dict[tuple[int, int], float]) -> list[float]:
    """Every assignment's cost (each detection to a gated track or new, each track at
    most once), sorted."""
    out = []
    for choice in itertools.product(*[[-1, *range(n_t)] for _ in range(M)]):
        tracks = [c for c in choice if c >= 0]
        if len(tracks) != len(set(tracks)) or any(
                c >= 0 and (c, j) not in cost for j, c in enumerate(choice)):
            continue
        out.append(sum(cost[(c, j)] for j, c in enumerate(choice) if c >= 0))
    return sorted(out)


@pytest.mark.parametrize("seed", range(8))
def test_k_best_assignments_equal_brute_force(seed: int) -> None:
    """Clusters, Murty and the combination of their lists give the k cheapest
    assignments of an exhaustive enumeration (random gates, two or more clusters)."""
    rng = np.random.default_rng(seed)
    n_t, M = int(rng.integers(1, 5)), int(rng.integers(1, 6))
    gate = rng.uniform(size=(n_t, M)) < 0.45
    ti, dj = np.nonzero(gate)
    cost = rng.normal(-1.0, 2.0, ti.size)
    expect = brute_force(n_t, M, {(int(i), int(j)): float(c)
                                  for i, j, c in zip(ti, dj, cost, strict=True)})
    k = min(12, len(expect))
    assign, total = k_best_assignments(n_t, M, ti.astype(np.intp), dj.astype(np.intp),
                                       cost, k)
    np.testing.assert_allclose(total, expect[:k], atol=1e-12)
    lookup = {(int(i), int(j)): float(c) for i, j, c in zip(ti, dj, cost, strict=True)}
    for a, tot in zip(assign, total, strict=True):
        used = a[a >= 0]
        assert used.size == np.unique(used).size
        assert sum(lookup[(int(c), j)] for j, c in enumerate(a) if c >= 0) == \
            pytest.approx(tot, abs=1e-12)
    assert len({tuple(a) for a in assign.tolist()}) == assign.shape[0]


def test_k_best_sums_equal_brute_force() -> None:
    rng = np.random.default_rng(1)
    lists = [np.sort(rng.normal(size=n)) for n in (3, 1, 4, 2)]
    every = sorted(sum(c) for c in itertools.product(*lists))
    picks, sums = k_best_sums(lists, 10)
    np.testing.assert_allclose(sums, every[:10])
    np.testing.assert_allclose([sum(lst[i] for lst, i in zip(lists, p, strict=True))
                                for p in picks], sums)


@pytest.mark.parametrize("k", [1, 3, 7, 40])
def test_k_best_sums_of_many_short_lists_with_ties(k: int) -> None:
    """Many lists (most of two entries, as a frame's single-pair clusters give) with tied
    steps: the k best sums are an exhaustive enumeration's, each pick once, although
    only the lists whose first step is among the k smallest are searched."""
    rng = np.random.default_rng(7)
    lists = [np.sort(np.round(rng.normal(size=n) * 2) / 2) for n in [2] * 9 + [3, 1, 3]]
    every = sorted(sum(c) for c in itertools.product(*lists))
    picks, sums = k_best_sums(lists, k)
    np.testing.assert_allclose(sums, every[:k], atol=1e-12)
    np.testing.assert_allclose([sum(lst[i] for lst, i in zip(lists, p, strict=True))
                                for p in picks], sums, atol=1e-12)
    assert len({tuple(p) for p in picks.tolist()}) == k


def test_k_best_sums_of_none_is_empty() -> None:
    picks, sums = k_best_sums([np.array([0.0, 1.0]), np.array([2.0])], 0)
    assert picks.shape == (0, 2) and sums.shape == (0,)


# ---------------------------------------------------------------- reductions


def test_one_target_no_clutter_is_the_bernoulli_filter() -> None:
    """One Bernoulli, an empty PPP and (almost) no clutter: over 12 frames with misses,
    the PMBM's existence probability and state equal the Bernoulli filter's (Ristic et
    al. 2013 with no birth): ``r = p_S r``, then ``r (1 - p_D) / (1 - r p_D)`` for a
    miss, 1 and the Kalman update for a detection; to 1e-9."""
    p_S, p_D = 0.97, 0.8
    trk = small_pmbm(survival_probability=p_S, detection_probability=p_D,
                     clutter_density=1e-300, birth_weight=1e-12)
    state = one_bernoulli(0.7, X0, P0)
    r, x, P = 0.7, X0[None].copy(), P0[None].copy()
    H = np.eye(2, 4)
    rng = np.random.default_rng(4)
    seen = [True, False, False, True, True, False, True, False, True, True, False, True]
    for k, detect in enumerate(seen, start=1):
        t, dt = 0.1 * k, 0.1
        x, P = MOTION.predict(x, P, dt, None)
        r = p_S * r
        if detect:
            z = x[:, :2] + rng.normal(size=(1, 2)) * 0.3
            x, P = kalman.update(x, P, z, H, np.diag(R_VAR))
            r = 1.0
        else:
            z = np.zeros((0, 2))
            r = r * (1 - p_D) / (1 - r * p_D)
        state = trk.update(state, frame(t, z))
        assert state.hypotheses is not None and state.A.shape == (1, 1)
        row = int(state.A[0, 0])
        assert state.r[row] == pytest.approx(r, rel=1e-9)
        np.testing.assert_allclose(state.hypotheses.x[row], x[0], rtol=1e-9, atol=1e-9)
        np.testing.assert_allclose(state.hypotheses.P[row], P[0], rtol=1e-9, atol=1e-9)
        assert state.tracks.N == int(r > 0.5)


@pytest.mark.parametrize("r0", [1.0, 0.6])
@pytest.mark.parametrize("per_sensor", [False, True], ids=["global", "per-sensor"])
def test_one_target_in_clutter_is_pda_and_the_bernoulli_filter(r0: float, per_sensor: bool
                                                               ) -> None:
    """One Bernoulli, an empty PPP, clutter ``lambda``, four detections: the PMBM keeps
    one global hypothesis per origin of the track (miss, or each detection); over them
    the existence is the Bernoulli filter's ``r (1 - Delta) / (1 - r Delta)``,
    ``Delta = p_D (1 - sum_j q_j / lambda)``, and the existence-weighted moment-matched
    state is the PDA update (``ProbabilisticDataAssociation`` weights with the gate
    probability -> 1, ``kalman.update_pda``); to 1e-9. The same with ``p_D`` and
    ``lambda`` given as the lidar's own."""
    p_D, lam = 0.85, 0.01
    # p_D and lambda as the lidar's own (sensor_detection_probability, ...) or as everyone's
    given = (dict(detection_probability=0.5, clutter_density=1.0,
                  sensor_detection_probability={"lidar": p_D},
                  sensor_clutter_density={"lidar": lam})
             if per_sensor else dict(detection_probability=p_D, clutter_density=lam))
    trk = small_pmbm(survival_probability=1.0, birth_weight=1e-12, gate_probability=1 - 1e-15,
                     hypothesis_threshold=0.0, max_hypotheses=50, **given)
    z = X0[:2] + np.array([[0.3, -0.2], [-0.9, 0.4], [1.5, 1.1], [0.1, 0.6]])
    state = trk.update(one_bernoulli(r0, X0, P0), frame(0.0, z))
    assert state.hypotheses is not None
    assert state.A.shape == (5, 1)                 # the new tracks (r = 0) are dropped
    w = np.exp(state.log_w)
    rows = state.A[:, 0]
    r_mix = float(w @ state.r[rows])
    # the Bernoulli filter
    H, R = np.eye(2, 4), np.diag(R_VAR)
    S = H @ P0 @ H.T + R
    y = z - X0[:2]
    q = np.exp(-0.5 * np.einsum("ji,ik,jk->j", y, np.linalg.inv(S), y)) / \
        (2 * np.pi * np.sqrt(np.linalg.det(S)))
    delta = p_D * (1 - q.sum() / lam)
    assert r_mix == pytest.approx(r0 * (1 - delta) / (1 - r0 * delta), rel=1e-9)
    # PDA
    wr = w * state.r[rows]
    x_mix = wr @ state.hypotheses.x[rows] / wr.sum()
    dx = state.hypotheses.x[rows] - x_mix
    P_mix = (np.einsum("a,aij->ij", wr, state.hypotheses.P[rows])
             + np.einsum("a,ai,aj->ij", wr, dx, dx)) / wr.sum()
    pda = ProbabilisticDataAssociation(detection_probability=p_D, gate_probability=1 - 1e-15,
                                       clutter_density=lam)
    Pzz = (H @ P0 @ H.T)[None]
    pairs = PairSet.all_pairs(X0[None, :2], Pzz, z, R, ("x", "y"), ())
    assoc = pda.associate(pairs, pairs.d2("innovation"), np.ones(pairs.K, bool))
    assert assoc.weights is not None and assoc.miss_weight is not None
    x_pda, P_pda = kalman.update_pda(X0[None], P0[None], (z - X0[:2])[None], Pzz,
                                     (P0 @ H.T)[None], R, assoc.weights, assoc.miss_weight)
    np.testing.assert_allclose(x_mix, x_pda[0], rtol=1e-9, atol=1e-9)
    np.testing.assert_allclose(P_mix, P_pda[0], rtol=1e-9, atol=1e-9)


# ---------------------------------------------------------------- scenes and config


def test_crossing_targets_keep_their_ids() -> None:
    """Two targets crossing (lateral paths through each other at 1 m/s), p_D 0.9 and
    clutter: each keeps one track id through the crossing."""
    rng = np.random.default_rng(11)
    trk = small_pmbm()
    state = trk.initial_state()
    ids: list[list[int]] = [[], []]
    for k in range(150):
        t = 0.04 * k
        truth = np.array([[20.0 + 5 * t, 3.0 - 1.0 * t], [21.0 + 5 * t, -3.0 + 1.0 * t]])
        seen = rng.uniform(size=2) < 0.9
        z = truth[seen] + rng.normal(size=(int(seen.sum()), 2)) * np.sqrt(R_VAR)
        z = np.concatenate([z, rng.uniform([0, -10], [60, 10], size=(rng.poisson(0.3), 2))])
        state = trk.update(state, frame(t, z))
        sep = abs(truth[0, 1] - truth[1, 1])
        if k >= 10 and sep > 2.0:
            d = np.linalg.norm(state.tracks.x[:, None, :2] - truth[None], axis=2)
            for j in range(2):
                near = d[:, j] < 1.5
                ids[j] += state.tracks.track_id[near].tolist()
    assert len(set(ids[0])) == 1 and len(set(ids[1])) == 1 and ids[0][0] != ids[1][0]


def test_report_coast_s_hides_a_bernoulli_not_detected_within_it() -> None:
    """A target seen for 1 s and then outside the coverage: its Bernoulli stays above the
    estimation threshold (p_D 0 there, only p_S lowers r) and is reported, unless
    ``report_coast_s`` has passed since its last detection."""
    shown = counts_leaving_coverage(lambda coast: small_pmbm(report_coast_s=coast))
    assert shown[None][20] == shown[0.5][20] == 1     # seen: reported by both
    assert shown[None][-1] == 1      # 1 s after the last detection, r still above 0.5
    assert shown[0.5][-1] == 0 and shown[0.5][36] == 1 and shown[0.5][38] == 0


def test_config_builds_and_refuses_management() -> None:
    from trackfw.cli.compose import compose

    tracker = build_tracker(compose(["tracker=pmbm"]).tracker)
    assert isinstance(tracker, PoissonMultiBernoulliMixture)
    assert tracker.max_hypotheses == 20
    with pytest.raises(ConfigError, match="manager: PoissonMultiBernoulliMixture has no"):
        build_tracker(compose(["tracker=pmbm", "management=m_of_n"]).tracker)
