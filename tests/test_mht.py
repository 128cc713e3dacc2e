"""The track-oriented MHT (trackfw.rfs.TrackOrientedMHT): its best global hypothesis
against brute-force enumeration on a small scene, N-scan pruning, confirmation and
deletion, its configuration and two crossing targets."""

from __future__ import annotations

import itertools

import numpy as np
import pytest
from test_gmphd import Q_PSD, R_VAR, frame

from trackfw import kalman
from trackfw.builder import build_tracker
from trackfw.ego import NoEgoCompensation
from trackfw.errors import ConfigError
from trackfw.motion import ConstantVelocity
from trackfw.rfs import MHTState, TrackOrientedMHT
from trackfw.rfs.mht import n_scan_consistent
from trackfw.sensors import LinearSensor
from trackfw.tracks import CONFIRMED, TrackTable

MOTION = ConstantVelocity(process_noise="continuous_white_noise", accel_noise_psd=Q_PSD)
P_D, BETA_FA, BETA_NT = 0.9, 0.02, 0.004


def small_mht(**kw: object) -> TrackOrientedMHT:
    fields: dict[str, object] = dict(
        motion=MOTION, ego=NoEgoCompensation(), velocity="relative_rate",
        sensors={"lidar": LinearSensor(measurement_noise_var=R_VAR, unmeasured_var=25.0)},
        detection_probability=P_D, clutter_density=BETA_FA, new_target_density=BETA_NT)
    fields.update(kw)
    return TrackOrientedMHT(**fields)  # type: ignore[arg-type]


X0 = np.array([[10.0, 1.0, 4.0, -1.0], [10.5, -1.0, 3.0, 1.0]])
P0 = np.stack([np.diag([0.5, 0.4, 1.0, 1.0]), np.diag([0.6, 0.3, 1.5, 0.8])])
L0 = np.array([12.0, 9.0])


def two_tracks(n_scan: int) -> MHTState:
    table = TrackTable.empty(4).append_new(X0, P0, 0.0, status=CONFIRMED)
    return MHTState(tracks=TrackTable.empty(4), t=0.0, leaves=table, score=L0.copy(),
                    max_score=L0.copy(), ancestry=np.array([[0] + [-1] * n_scan,
                                                            [1] + [-1] * n_scan]),
                    track_ids=np.array([0, 1], np.int64), A=np.array([[0, 1]], np.intp),
                    log_w=np.zeros(1), next_node=2)


Track = tuple[np.ndarray, np.ndarray, float]


def assignments(n: int, M: int) -> list[tuple[int, ...]]:
    """Every assignment of M detections to distinct tracks of n, or to a new one (-1)."""
    out = []
    for choice in itertools.product(range(-1, n), repeat=M):
        used = [c for c in choice if c >= 0]
        if len(used) == len(set(used)):
            out.append(choice)
    return out


def child_tracks(pred: list[Track], z: np.ndarray, choice: tuple[int, ...]) -> list[Track]:
    """The tracks after one frame's assignment ``choice`` (the textbook scores)."""
    H, R = np.eye(2, 4), np.diag(R_VAR)
    new = []
    for i, (x, P, L) in enumerate(pred):
        if i in choice:
            zj = z[choice.index(i)]
            S = H @ P @ H.T + R
            y = zj - x[:2]
            q = np.exp(-0.5 * y @ np.linalg.solve(S, y)) / (2 * np.pi * np.sqrt(np.linalg.det(S)))
            xu, Pu = kalman.update(x[None], P[None], zj[None], H, R)
            new.append((xu[0], Pu[0], L + np.log(P_D * q / BETA_FA)))
        else:
            new.append((x, P, L + np.log(1 - P_D)))
    for j, c in enumerate(choice):
        if c < 0:
            new.append((np.r_[z[j], 0.0, 0.0], np.diag([R_VAR[0], R_VAR[1], 25.0, 25.0]),
                        float(np.log(P_D * BETA_NT / BETA_FA))))
    return new


def brute_force(frames_z: list[np.ndarray], dt: float) -> tuple[float, list[np.ndarray], int]:
    """Every joint association history of the two tracks and the tracks their detections
    start: each frame, each detection to a distinct track or to a new one. Returns the
    best total score, its tracks' states and the number of histories."""
    hyps: list[list[Track]] = [[(X0[i], P0[i], float(L0[i])) for i in range(2)]]
    for z in frames_z:
        out = []
        for tracks in hyps:
            pred = []
            for x, P, L in tracks:
                xp, Pp = MOTION.predict(x[None], P[None], dt, None)
                pred.append((xp[0], Pp[0], L))
            out += [child_tracks(pred, z, c) for c in assignments(len(pred), len(z))]
        hyps = out
    totals = [sum(L for _, _, L in h) for h in hyps]
    best = int(np.argmax(totals))
    return totals[best], [x for x, _, _ in hyps[best]], len(hyps)


def test_best_global_hypothesis_equals_brute_force() -> None:
    """Two crossing tracks, three frames with ambiguous detections (2, 2, 1) and every
    pair within a wide gate: with no pruning (no N-scan, no thresholds), the MHT's best
    global hypothesis has the best total score of an exhaustive enumeration of every
    history, and the same track states (to 1e-9)."""
    dt = 0.1
    frames_z = [np.array([[10.5, 0.4], [10.6, -0.5]]), np.array([[11.2, 0.2], [10.9, -0.1]]),
                np.array([[11.5, 0.0]])]
    trk = small_mht(gate_probability=1 - 1e-15, n_scan=0, max_hypotheses=10**12,
                    hypothesis_threshold=0.0, delete_score_drop=1e9, max_coast_s=1e9)
    state = two_tracks(0)
    for k, z in enumerate(frames_z, start=1):
        state = trk.update(state, frame(dt * k, z))
    best, states, n_hist = brute_force(frames_z, dt)
    assert state.leaves is not None
    rows = state.A[0][state.A[0] >= 0]
    assert float(state.score[rows].sum()) == pytest.approx(best, rel=1e-9)
    assert 100 < state.A.shape[0] <= n_hist          # nearly every history is kept
    got = state.leaves.x[rows]
    want = np.array(states)
    order_g, order_w = np.lexsort(got.T[::-1]), np.lexsort(want.T[::-1])
    np.testing.assert_allclose(got[order_g], want[order_w], rtol=1e-9, atol=1e-9)


def test_n_scan_consistency() -> None:
    """Hypotheses disagreeing with the best one about a track's ancestor n_scan frames
    back, or lacking a track the best one has had that long, are cut."""
    ancestry = np.array([[10, 1], [11, 1], [12, 2], [13, -1]])
    A = np.array([[0, 3], [1, 3], [2, 3], [-1, 3], [0, -1]], np.intp)
    assert n_scan_consistent(A, ancestry, best=0).tolist() == [True, True, False, False, True]


def test_confirmation_and_deletion_by_score() -> None:
    """A target detected every frame is confirmed once its score passes confirm_score;
    when it disappears, its score drops by log(1 - p_D) a frame and the track is deleted
    once it has fallen delete_score_drop below its best."""
    trk = small_mht(delete_score_drop=6.0)
    state = trk.initial_state()
    confirmed_at, gone_at = None, None
    for k in range(40):
        t = 0.04 * k
        z = np.array([[10.0 + 5 * t, 2.0]]) if k < 20 else np.zeros((0, 2))
        state = trk.update(state, frame(t, z))
        if confirmed_at is None and state.tracks.N:
            confirmed_at = k
        if k >= 20 and gone_at is None and not state.tracks.N:
            gone_at = k
    assert confirmed_at is not None and 0 < confirmed_at < 5
    assert gone_at is not None
    # deleted by the 3rd miss (ceil(6 / -log(1 - p_D)) = 3), not reported from then on
    assert gone_at - 20 == int(np.ceil(6.0 / -np.log(1 - P_D))) - 1


def test_crossing_targets_keep_their_ids() -> None:
    rng = np.random.default_rng(11)
    trk = small_mht(clutter_density=2e-3)
    state = trk.initial_state()
    ids: list[list[int]] = [[], []]
    for k in range(150):
        t = 0.04 * k
        truth = np.array([[20.0 + 5 * t, 3.0 - 1.0 * t], [21.0 + 5 * t, -3.0 + 1.0 * t]])
        seen = rng.uniform(size=2) < 0.9
        z = truth[seen] + rng.normal(size=(int(seen.sum()), 2)) * np.sqrt(R_VAR)
        z = np.concatenate([z, rng.uniform([0, -10], [60, 10], size=(rng.poisson(0.3), 2))])
        state = trk.update(state, frame(t, z))
        if k >= 10 and abs(truth[0, 1] - truth[1, 1]) > 2.0:
            d = np.linalg.norm(state.tracks.x[:, None, :2] - truth[None], axis=2)
            for j in range(2):
                ids[j] += state.tracks.track_id[d[:, j] < 1.5].tolist()
    assert len(set(ids[0])) == 1 and len(set(ids[1])) == 1 and ids[0][0] != ids[1][0]


def test_config_builds_and_refuses_association() -> None:
    from trackfw.cli.compose import compose

    tracker = build_tracker(compose(["tracker=mht"]).tracker)
    assert isinstance(tracker, TrackOrientedMHT)
    assert tracker.n_scan == 25
    with pytest.raises(ConfigError, match="associator: TrackOrientedMHT has no associator"):
        build_tracker(compose(["tracker=mht", "association=jpda"]).tracker)
