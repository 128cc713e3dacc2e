"""The track-oriented MHT (trackfw.rfs.TrackOrientedMHT): its best global hypothesis
against brute-force enumeration on a small scene, N-scan pruning, confirmation and
deletion, its configuration and two crossing targets."""

from __future__ import annotations

import itertools
from dataclasses import replace
from functools import partial
from typing import Any

import numpy as np
import pytest
from scipy.stats import chi2
from test_gmphd import Q_PSD, R_VAR, frame

from trackfw import kalman
from trackfw.association import MahalanobisCost
from trackfw.builder import build_tracker
from trackfw.ego import NoEgoCompensation
from trackfw.errors import ConfigError
from trackfw.frames import SensorFrame
from trackfw.gating import ChiSquareGate
from trackfw.motion import ConstantTurn, ConstantVelocity, InteractingMultipleModel, Stationary
from trackfw.rfs import MHTState, TrackOrientedMHT
from trackfw.rfs.mht import _mixture_log_likelihood, duplicated, n_scan_consistent
from trackfw.sensors import GaussMarkovError, LinearSensor
from trackfw.tracker import Tracker, TrackerState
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


PER_SENSOR: dict[str, Any] = dict(   # the sensor's own p_D and beta_FA, other defaults
    detection_probability=0.5, clutter_density=1.0,
    sensor_detection_probability={"lidar": P_D}, sensor_clutter_density={"lidar": BETA_FA})


@pytest.mark.parametrize("per_sensor", [False, True], ids=["global", "per-sensor"])
def test_best_global_hypothesis_equals_brute_force(per_sensor: bool) -> None:
    """Two crossing tracks, three frames with ambiguous detections (2, 2, 1) and every
    pair within a wide gate: with no pruning (no N-scan, no thresholds), the MHT's best
    global hypothesis has the best total score of an exhaustive enumeration of every
    history, and the same track states (to 1e-9). The same with ``p_D`` and ``beta_FA``
    given for the lidar by ``sensor_detection_probability`` and ``sensor_clutter_density``
    (and other values for the other sensors)."""
    dt = 0.1
    frames_z = [np.array([[10.5, 0.4], [10.6, -0.5]]), np.array([[11.2, 0.2], [10.9, -0.1]]),
                np.array([[11.5, 0.0]])]
    trk = small_mht(gate_probability=1 - 1e-15, n_scan=0, max_hypotheses=10**12,
                    hypothesis_threshold=0.0, delete_score_drop=1e9, max_coast_s=1e9,
                    **(PER_SENSOR if per_sensor else {}))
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


def test_per_sensor_values_name_a_configured_sensor() -> None:
    """A sensor key of sensor_detection_probability / sensor_clutter_density that is not
    in sensors is refused, naming the field and the key; values outside their ranges
    too."""
    for field, value in (("sensor_detection_probability", {"radar": 0.9}),
                         ("sensor_clutter_density", {"radar": 1e-4})):
        with pytest.raises(ValueError, match=f"{field}: no sensor 'radar'"):
            small_mht(**{field: value})
    with pytest.raises(ValueError, match="sensor_detection_probability"):
        small_mht(sensor_detection_probability={"lidar": 1.0})
    with pytest.raises(ValueError, match="sensor_clutter_density"):
        small_mht(sensor_clutter_density={"lidar": 0.0})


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


def test_tentative_max_coast_deletes_a_tentative_track_out_of_coverage() -> None:
    """One detection starts a tentative track; after it the sensor's range ends short of
    it (p_D = 0: its score does not fall). It is kept until max_coast_s, or deleted once
    it has gone tentative_max_coast_s without a detection; a confirmed track is not."""
    def alive_after(z_frames: int, **kw: object) -> list[int]:
        trk = small_mht(max_coast_s=10.0, confirm_score=0.5, **kw)
        state, alive = trk.initial_state(), []
        for k in range(30):
            t = 0.05 * k
            if k < z_frames:
                f = frame(t, np.array([[10.0, 2.0]]))
            else:
                f = replace(frame(t, np.zeros((0, 2))), max_range_m=5.0)
            state = trk.update(state, f)
            assert state.leaves is not None
            alive.append(int(np.unique(state.leaves.track_id).size))
        return alive
    assert alive_after(1) == [1] * 30                        # kept out of coverage
    alive = alive_after(1, tentative_max_coast_s=0.32)
    assert alive == [1] * 7 + [0] * 23                       # gone after 0.35 s > 0.32 s
    # confirmed (score above 0.5 after two detections): kept
    assert alive_after(2, tentative_max_coast_s=0.32)[-1] == 1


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


# -- tracker=best's models in the MHT: an IMM, sensor error states, the birth gate, the
# duplicate deletion and the report's coast (tracker=mht_best) ---------------------------

RADAR_MEASURES = ("x", "y", "vx", "vy")


def radar_frame(k: int, t: float, z: np.ndarray) -> SensorFrame:
    z = np.asarray(z, float).reshape(-1, 4)
    return SensorFrame(t=t, sensor="radar", frame=k, z=z, measures=RADAR_MEASURES,
                       object_id=np.full(len(z), -1, np.int64), speed_mps=0.0,
                       yaw_rate_rps=0.0, kind="radar")


def best_models() -> dict[str, Any]:
    """An IMM of a coordinated turn and a stationary model, and a radar whose velocity
    error is a Gauss-Markov state per track (tracker=best's kind of models)."""
    imm = InteractingMultipleModel(
        models=[ConstantTurn(process_noise="continuous_white_noise", accel_noise_psd=0.5,
                             turn_rate_noise_psd=0.05),
                Stationary(process_noise="continuous_white_noise", accel_noise_psd=0.1,
                           velocity_var=1e-4)],
        transition_matrix=[[0.99, 0.01], [0.01, 0.99]], initial_probabilities=[0.5, 0.5],
        unmodelled_var=0.01)
    radar = LinearSensor(measurement_noise_var=(0.5, 0.4, 0.3, 0.3), unmeasured_var=1.0,
                         error=GaussMarkovError(frame="angular", columns=("vx", "vy"),
                                                variance=(0.1444, 0.000154),
                                                time_constant_s=(1.089, 1.449)))
    return dict(motion=imm, ego=NoEgoCompensation(), velocity="relative_rate",
                sensors={"radar": radar})


def one_target(n: int, rng: np.random.Generator) -> list[SensorFrame]:
    """A car at 20-30 m turning gently, detected every frame (15 Hz), no clutter."""
    out = []
    for k in range(n):
        t = k / 15.0
        heading = 0.1 * t
        v = np.array([6.0 * np.cos(heading), 6.0 * np.sin(heading)])
        p = np.array([20.0, 2.0]) + np.array([np.sin(heading), 1 - np.cos(heading)]) * 60.0
        z = np.r_[p, v] + rng.normal(size=4) * np.sqrt([0.5, 0.4, 0.3, 0.3])
        out.append(radar_frame(k, t, z[None]))
    return out


def test_imm_and_error_states_update_as_the_tracker_does() -> None:
    """On one target detected every frame with no clutter, the best global hypothesis'
    leaf is the Tracker's track (numpy path, GNN) to 1e-9 at every frame: the IMM's
    modes, their probabilities and the radar's error states, births included (the MHT
    runs the Tracker's prediction, sensor prediction with error states, births and the
    IMM's correction)."""
    models = best_models()
    mht = TrackOrientedMHT(**models, detection_probability=0.9, clutter_density=1e-4,
                           new_target_density=1e-6)
    ref = Tracker(**models, path="numpy", cost=MahalanobisCost(covariance="innovation"),
                  gate=ChiSquareGate(probability=0.999, covariance="innovation"))
    s_mht, s_ref = mht.initial_state(), ref.initial_state()
    assert s_mht.leaves is not None and s_mht.leaves.n == 7   # [x, y, vx, vy, omega, e, e]
    for f in one_target(45, np.random.default_rng(5)):
        s_mht, s_ref = mht.update(s_mht, f), ref.update(s_ref, f)
        assert isinstance(s_mht, MHTState) and s_mht.leaves is not None
        row = s_mht.A[0][s_mht.A[0] >= 0]
        assert row.size == 1 and s_ref.tracks.N == 1
        leaf = s_mht.leaves.take(row)
        assert leaf.mode_prob is not None and s_ref.tracks.mode_prob is not None
        np.testing.assert_allclose(leaf.x, s_ref.tracks.x, rtol=0, atol=1e-9)
        np.testing.assert_allclose(leaf.P, s_ref.tracks.P, rtol=0, atol=1e-9)
        np.testing.assert_allclose(leaf.mode_prob, s_ref.tracks.mode_prob, rtol=0, atol=1e-9)
    # the target turns: the moving model is the likelier, and the error states moved
    assert leaf.mode_prob is not None and leaf.mode_prob[0, 0] > 0.9
    assert np.any(leaf.x[0, 5:] != 0.0)


def test_imm_score_is_the_mixture_likelihood() -> None:
    """A detection's score increment is log(p_D sum_j mu_j N(z; eta_j, S_j) / beta_FA)
    under the predicted modes, not the moment-matched Gaussian's."""
    models = best_models()
    mht = TrackOrientedMHT(**models, detection_probability=0.9, clutter_density=1e-4,
                           new_target_density=1e-6)
    state = mht.initial_state()
    frames = one_target(3, np.random.default_rng(2))
    for f in frames[:2]:
        state = mht.update(state, f)
    assert isinstance(state, MHTState) and state.leaves is not None
    leaves = mht._predict(state.leaves, mht.sensors["radar"], frames[2], frames[2].t - frames[1].t)
    errors = mht._frame_errors("radar", frames[2])
    T, c = mht.sensor_map(0.0, 0.0)
    assert leaves.mode_x is not None and leaves.mode_P is not None and leaves.mode_prob is not None
    expect = np.zeros((leaves.N, 1))
    for h in range(leaves.N):
        lik = 0.0
        for j in range(2):
            pm = mht._measurement(mht.sensors["radar"], T, c, RADAR_MEASURES,
                                  leaves.mode_x[h, j][None], leaves.mode_P[h, j][None], errors)
            S = pm.Pzz[0] + pm.R
            y = frames[2].z[0] - pm.z_pred[0]
            lik += leaves.mode_prob[h, j] * np.exp(-0.5 * y @ np.linalg.solve(S, y)) / np.sqrt(
                np.linalg.det(2 * np.pi * S))
        expect[h, 0] = np.log(lik)
    measure = partial(mht._measurement, mht.sensors["radar"], T, c, RADAR_MEASURES,
                      errors=errors)
    np.testing.assert_allclose(_mixture_log_likelihood(leaves, measure, frames[2].z),
                               expect, rtol=1e-10)


def test_birth_gate_makes_a_detection_near_a_confirmed_track_a_false_alarm() -> None:
    """A second detection 1 m from a confirmed track starts a track hypothesis without
    the birth gate, none with it (the detection is then a false alarm when the track does
    not take it); 30 m away it starts one either way."""
    def leaves_after(**kw: object) -> tuple[int, int]:
        trk = small_mht(**kw)
        state: TrackerState = two_tracks(25)
        near = np.array([[10.2, 1.0], [11.0, 1.3]])        # track 0's and a split one
        far = np.array([[10.2, 1.0], [40.0, 1.0]])
        counts = []
        for z in (near, far):
            s = trk.update(state, frame(0.04, z))
            assert isinstance(s, MHTState) and s.leaves is not None
            counts.append(int((s.leaves.born_t == 0.04).sum()))
        return counts[0], counts[1]

    assert leaves_after() == (2, 2)
    assert leaves_after(birth_gate_probability=0.99) == (0, 1)
    # a max distance below the split's (0.9 m from track 0's prediction) admits it
    # again; the detection 0.06 m from it stays gated
    assert leaves_after(birth_gate_probability=0.99, birth_gate_max_m=0.5) == (1, 1)


def test_duplicated_deletes_the_younger_of_two_close_tracks() -> None:
    x = np.array([[10.0, 1.0, 4.0, 0.0], [10.3, 1.1, 4.1, 0.0], [10.1, 1.0, 4.0, 0.1],
                  [30.0, 1.0, 4.0, 0.0]])
    P = np.repeat(np.diag([0.2, 0.2, 0.5, 0.5])[None], 4, axis=0)
    t = TrackTable.empty(4).append_new(x, P, 0.0, status=CONFIRMED)
    t = replace(t, born_t=np.array([1.0, 0.5, 1.0, 0.0]),
                track_id=np.array([7, 8, 7, 9], np.int64))
    every = np.ones(4, dtype=bool)
    # rows 0 and 2 are one track's hypotheses (never each other's duplicates); row 1 is
    # an older track near both: track 7's two rows go; row 3 is far from all
    assert duplicated(t, every, float(chi2.ppf(0.99, 4))).tolist() == [True, False, True, False]
    # the same birth time: the higher id is the younger
    t2 = replace(t, born_t=np.zeros(4))
    assert duplicated(t2, every, float(chi2.ppf(0.99, 4))).tolist() == [False, True, False, False]
    # not a candidate (e.g. tentative): not compared
    only = np.array([True, False, True, True])
    assert not duplicated(t, only, float(chi2.ppf(0.99, 4))).any()
    # with the global hypotheses: only two leaves of one hypothesis are duplicates (row 1
    # is with row 0 in the first hypothesis, row 2 with row 3 in the second)
    A = np.array([[0, 1, 3], [2, -1, 3]], np.intp)      # columns: tracks 7, 8, 9
    assert duplicated(t, every, float(chi2.ppf(0.99, 4)), A).tolist() == [
        True, False, False, False]


def test_duplicate_gate_removes_a_second_confirmed_track_on_one_target() -> None:
    """Two confirmed tracks on one target (one detection a frame): without the duplicate
    gate both live on, the one that misses coasting on its score; with it the younger goes
    at once and the older keeps the target."""
    for gate, expect in ((None, 2), (0.99, 1)):
        trk = small_mht(duplicate_gate_probability=gate, delete_score_drop=50.0)
        state: TrackerState = two_tracks(25)
        assert isinstance(state, MHTState) and state.leaves is not None
        x = state.leaves.x.copy()
        x[1] = x[0] + np.array([0.2, 0.1, 0.0, 0.0])
        state = replace(state, leaves=replace(state.leaves.with_state(x, state.leaves.P),
                                              born_t=np.array([0.0, 0.02])))
        for k in range(1, 6):
            t = 0.04 * k
            state = trk.update(state, frame(t, np.array([[10.0 + 4.0 * t, 1.0 - t]])))
        assert isinstance(state, MHTState)
        assert np.unique(state.tracks.track_id).size == expect
        assert 0 in state.tracks.track_id.tolist()


def test_report_coast_hides_a_track_without_recent_detections() -> None:
    trk = small_mht(report_coast_s=0.1, max_coast_s=5.0, delete_score_drop=50.0)
    state: TrackerState = two_tracks(25)
    reported = []
    for k in range(1, 8):
        t = 0.04 * k
        z = np.array([[10.0 + 4.0 * t, 1.0 - t]]) if k <= 2 else np.zeros((0, 2))
        state = trk.update(state, frame(t, z))
        reported.append(0 in state.tracks.track_id.tolist())
    # detected at 0.04 and 0.08; reported while t - 0.08 <= 0.1, then kept but hidden
    assert reported == [True, True, True, True, False, False, False]
    assert isinstance(state, MHTState) and state.leaves is not None
    assert 0 in state.leaves.track_id.tolist()


def test_mht_best_config_builds_with_the_models_of_tracker_best() -> None:
    from trackfw.cli.compose import compose

    tracker = build_tracker(compose(["tracker=mht_best"]).tracker)
    best = build_tracker(compose(["tracker=best"]).tracker)
    assert isinstance(tracker, TrackOrientedMHT)
    assert tracker.motion == best.motion
    assert tracker.sensors["radar"].error == best.sensors["radar"].error
    assert tracker.filter_motion.n == best.filter_motion.n
    assert tracker.birth_gate_probability is not None
    assert tracker.duplicate_gate_probability is not None


def test_reidentification_gives_a_reborn_track_the_lost_identity() -> None:
    """A car detected for 1 s, unseen for 2 s, seen again 3 m to the side (outside every
    track hypothesis' gate): its new track, once confirmed, takes the lost track's id with
    the re-identification (tracker=best's rule: moving, within the 4-dof gate of the lost
    track's covariance grown by 1 m/s^2 over the gap), and keeps a new id without it."""
    sensor = LinearSensor(measurement_noise_var=(0.3, 0.2, 0.5, 0.5), unmeasured_var=25.0)

    def ids_at_end(**kw: object) -> tuple[list[int], int]:
        trk = small_mht(sensors={"lidar": sensor}, gate_probability=0.9,
                        delete_score_drop=500.0, max_coast_s=10.0, report_coast_s=0.3,
                        **kw)
        state = trk.initial_state()
        first = None
        for k in range(100):
            t = 0.04 * k
            truth = np.array([10.0 + 5.0 * t, 1.0 + (3.0 if t > 3.0 else 0.0), 5.0, 0.0])
            z = truth[None] if (t < 1.0 or t > 3.0) else np.zeros((0, 4))
            f = SensorFrame(t=t, sensor="lidar", frame=k, z=z, measures=RADAR_MEASURES,
                            object_id=np.full(len(z), -1, np.int64), speed_mps=0.0,
                            yaw_rate_rps=0.0, kind="lidar")
            state = trk.update(state, f)
            if first is None and state.tracks.N:
                first = int(state.tracks.track_id[0])
        assert first is not None
        return state.tracks.track_id.tolist(), first

    got, first = ids_at_end()
    assert len(got) == 1 and got[0] != first
    got, first = ids_at_end(reidentify_probability=0.99999, reidentify_accel_mps2=1.0)
    assert got == [first]
    with pytest.raises(ValueError, match="reidentify_probability needs report_coast_s"):
        small_mht(reidentify_probability=0.99)
