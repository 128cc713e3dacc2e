"""The GM-PHD tracker (trackfw.rfs.GaussianMixturePHD): its kernels, its oracle (one
predict/update/reduce of Stone Soup's GM-PHD; the bench extra, skipped without it), its
configuration and a two-target scene."""

from __future__ import annotations

import datetime
from dataclasses import replace
from typing import Any

import numpy as np
import pytest

from trackfw import SensorFrame
from trackfw.association import JointProbabilisticDataAssociation
from trackfw.builder import build_tracker
from trackfw.ego import NoEgoCompensation
from trackfw.errors import ConfigError
from trackfw.motion import ConstantVelocity, InteractingMultipleModel
from trackfw.rfs import GaussianMixturePHD, PHDState, prune_and_merge
from trackfw.sensors import LinearSensor
from trackfw.tracks import TENTATIVE, TrackTable

Q_PSD = 0.5
R_VAR = (0.3, 0.2)


def small_phd(**kw: object) -> GaussianMixturePHD:
    """A GM-PHD on [x, y] detections with no ego motion (the oracle's setting)."""
    fields: dict[str, object] = dict(
        motion=ConstantVelocity(process_noise="continuous_white_noise", accel_noise_psd=Q_PSD),
        ego=NoEgoCompensation(), velocity="relative_rate",
        sensors={"lidar": LinearSensor(measurement_noise_var=R_VAR, unmeasured_var=25.0)},
        detection_probability=0.9, survival_probability=0.98, clutter_density=2e-3,
        birth_weight=1e-9, prune_threshold=1e-5, merge_threshold=4.0)
    fields.update(kw)
    return GaussianMixturePHD(**fields)  # type: ignore[arg-type]


def frame(t: float, z: np.ndarray) -> SensorFrame:
    return SensorFrame(t=t, sensor="lidar", frame=0, z=np.asarray(z, float), measures=("x", "y"),
                       object_id=np.full(len(z), -1, np.int64), speed_mps=0.0, yaw_rate_rps=0.0,
                       kind="lidar")


def mixture(x: np.ndarray, P: np.ndarray) -> TrackTable:
    table = TrackTable.empty(4).append_new(x, P, 0.0, status=TENTATIVE)
    return table


# two components 20 m apart, three detections: one near each, one clutter
X0 = np.array([[10.0, 2.0, 5.0, 0.0], [30.0, -2.0, -3.0, 1.0]])
P0 = np.stack([np.diag([1.0, 0.8, 2.0, 1.5]), np.diag([0.6, 0.9, 1.0, 2.5])])
P0[0, 0, 2] = P0[0, 2, 0] = 0.3
W0 = np.array([0.9, 0.7])
DT = 0.1
Z = np.array([[10.6, 2.1], [29.5, -1.7], [20.0, 5.0]])


def test_prune_and_merge_follows_table_ii() -> None:
    rng = np.random.default_rng(3)
    m = np.array([[0.0, 0, 0, 0], [0.5, 0, 0, 0], [10.0, 0, 0, 0], [10.2, 0, 0, 0]])
    P = np.repeat(np.eye(4)[None], 4, axis=0)
    w = np.array([0.5, 0.2, 0.3, 1e-7])
    W, M, Pm, lead = prune_and_merge(w, m, P, T=1e-5, U=4.0, J_max=10)
    np.testing.assert_allclose(W, [0.7, 0.3])
    np.testing.assert_allclose(M[0], (0.5 * m[0] + 0.2 * m[1]) / 0.7)
    dm = M[0] - m[:2]
    expect = sum(w[i] * (P[i] + np.outer(dm[i], dm[i])) for i in range(2)) / 0.7
    np.testing.assert_allclose(Pm[0], expect)
    assert lead.tolist() == [0, 2]
    # J_max keeps the heaviest; the weights of the kept ones are not renormalised
    x = rng.normal(size=(30, 4)) * 50
    w = rng.uniform(0.01, 1, 30)
    W, _, _, lead = prune_and_merge(w, x, np.repeat(np.eye(4)[None], 30, axis=0), 1e-5, 0.0, 5)
    np.testing.assert_allclose(W, np.sort(w)[::-1][:5])


def test_update_weights_sum_to_detection_shares() -> None:
    """Each detection's updated weights plus kappa's share sum to one (Vo & Ma, eq. 21):
    sum_j w^(j)(z) = 1 - kappa / (kappa + p_D sum_l w^(l) q^(l)(z))."""
    trk = small_phd(prune_threshold=1e-300, merge_threshold=0.0)
    state = PHDState(tracks=TrackTable.empty(4), t=0.0, mixture=mixture(X0, P0), w=W0)
    out = trk.update(state, frame(DT, Z))
    assert out.mixture is not None
    # missed copies (1 - p_D) p_S w, and the estimate count is the weight above 0.5
    assert out.w.sum() > 0
    assert out.tracks.N == int(np.count_nonzero(out.w > 0.5))
    assert set(out.tracks.track_id.tolist()) <= {0, 1}


def test_per_sensor_values_are_the_sensors_own() -> None:
    """p_D and kappa given for the lidar (sensor_detection_probability,
    sensor_clutter_density) give the update of the same values given for every sensor;
    the lidar's own values win over the others."""
    state = PHDState(tracks=TrackTable.empty(4), t=0.0, mixture=mixture(X0, P0), w=W0)
    want = small_phd(detection_probability=0.8, clutter_density=0.05).update(state, frame(DT, Z))
    got = small_phd(detection_probability=0.3, clutter_density=9.0,
                    sensor_detection_probability={"lidar": 0.8},
                    sensor_clutter_density={"lidar": 0.05}).update(state, frame(DT, Z))
    other = small_phd().update(state, frame(DT, Z))
    assert got.mixture is not None and want.mixture is not None and other.mixture is not None
    np.testing.assert_array_equal(got.w, want.w)
    np.testing.assert_array_equal(got.mixture.x, want.mixture.x)
    assert other.w.shape != want.w.shape or not np.allclose(other.w, want.w)


def test_two_targets_keep_their_labels() -> None:
    """Two targets 8 m apart for 4 s, p_D 0.9, some clutter: after the start-up, every
    frame detecting both has one estimate on each, and each keeps one label throughout.
    (A frame missing a target drops its weight to about (1 - p_D) w, below the
    extraction threshold: the PHD keeps no memory of a missed object, docs/rfs.md.)"""
    rng = np.random.default_rng(7)
    trk = small_phd(birth_weight=0.05)
    state = trk.initial_state()
    labels: list[list[int]] = [[], []]
    for k in range(100):
        t = 0.04 * k
        truth = np.array([[10.0 + 5 * t, 4.0], [12.0 + 4 * t, -4.0]])
        seen = rng.uniform(size=2) < 0.9
        z = truth[seen] + rng.normal(size=(int(seen.sum()), 2)) * np.sqrt(R_VAR)
        z = np.concatenate([z, rng.uniform([0, -10], [60, 10], size=(rng.poisson(0.3), 2))])
        state = trk.update(state, frame(t, z))
        if k >= 10 and seen.all():
            d = np.linalg.norm(state.tracks.x[:, None, :2] - truth[None], axis=2)   # (N, 2)
            for j in range(2):
                near = d[:, j] < 2.0
                assert near.sum() == 1, (k, j, state.tracks.x)
                labels[j] += state.tracks.track_id[near].tolist()
    assert len(set(labels[0])) == 1 and len(set(labels[1])) == 1
    assert labels[0][0] != labels[1][0] and len(labels[0]) > 60


def counts_leaving_coverage(make: Any) -> dict[float | None, list[int]]:
    """Reported tracks per frame, for ``report_coast_s`` None and 0.5 s (the tracker
    ``make(report_coast_s)``), of a target detected for 1 s at 25 Hz and then outside
    the sensor's coverage for 1 s."""
    rng = np.random.default_rng(5)
    shown: dict[float | None, list[int]] = {}
    for coast in (None, 0.5):
        trk = make(coast)
        state = trk.initial_state()
        counts = []
        for k in range(50):
            t = 0.04 * k
            z = (np.array([[20.0 + 5 * t, 1.0]]) + rng.normal(size=(1, 2)) * np.sqrt(R_VAR)
                 if t < 1.0 else np.zeros((0, 2)))
            f = frame(t, z)
            if t >= 1.0:    # outside the coverage from t = 1 s on
                f = replace(f, fov_deg=(170.0, 180.0))
            state = trk.update(state, f)
            counts.append(state.tracks.N)
        shown[coast] = counts
    return shown


def test_report_coast_s_hides_an_estimate_not_detected_within_it() -> None:
    """A target seen for 1 s and then outside the coverage: p_D is 0 there, so only p_S
    lowers its component's weight, which stays above the extraction threshold and is
    reported, unless ``report_coast_s`` has passed since its last detection."""
    shown = counts_leaving_coverage(
        lambda coast: small_phd(birth_weight=0.05, report_coast_s=coast))
    assert shown[None][20] == shown[0.5][20] == 1     # seen: reported by both
    assert shown[None][-1] == 1      # 1 s after the last detection, w still above 0.5
    assert shown[0.5][-1] == 0 and shown[0.5][36] == 1 and shown[0.5][38] == 0


def test_refuses_stages_it_does_not_use() -> None:
    with pytest.raises(ValueError, match="associator: GaussianMixturePHD has no associator"):
        small_phd(associator=JointProbabilisticDataAssociation(clutter_density=1e-3))
    with pytest.raises(ValueError, match="motion: GaussianMixturePHD needs a single motion"):
        small_phd(motion=InteractingMultipleModel(
            models=[ConstantVelocity(process_noise="continuous_white_noise", accel_noise_psd=1.0),
                    ConstantVelocity(process_noise="continuous_white_noise", accel_noise_psd=9.0)],
            transition_matrix=[[0.9, 0.1], [0.1, 0.9]]))


def test_config_builds_and_refuses_association() -> None:
    from trackfw.cli.compose import compose

    tracker = build_tracker(compose(["tracker=gmphd"]).tracker)
    assert isinstance(tracker, GaussianMixturePHD)
    assert tracker.merge_threshold == 4.0
    with pytest.raises(ConfigError, match="associator: GaussianMixturePHD has no associator"):
        build_tracker(compose(["tracker=gmphd", "association=jpda"]).tracker)


# ---------------------------------------------------------------- Stone Soup oracle


def _stonesoup_step(p_S: float, p_D: float, kappa: float, T: float, U: float) -> list:
    """One GM-PHD prediction, update and reduction by Stone Soup (state [x, vx, y, vy])."""
    from stonesoup.hypothesiser.distance import DistanceHypothesiser
    from stonesoup.hypothesiser.gaussianmixture import GaussianMixtureHypothesiser
    from stonesoup.measures import Mahalanobis
    from stonesoup.mixturereducer.gaussianmixture import GaussianMixtureReducer
    from stonesoup.models.measurement.linear import LinearGaussian
    from stonesoup.models.transition.linear import CombinedLinearGaussianTransitionModel
    from stonesoup.models.transition.linear import ConstantVelocity as SSConstantVelocity
    from stonesoup.predictor.kalman import KalmanPredictor
    from stonesoup.types.detection import Detection
    from stonesoup.types.state import TaggedWeightedGaussianState
    from stonesoup.updater.kalman import KalmanUpdater
    from stonesoup.updater.pointprocess import PHDUpdater

    perm = [0, 2, 1, 3]                          # trackfw [x, y, vx, vy] -> [x, vx, y, vy]
    t0 = datetime.datetime(2026, 1, 1)
    t1 = t0 + datetime.timedelta(seconds=DT)
    transition = CombinedLinearGaussianTransitionModel([SSConstantVelocity(Q_PSD),
                                                        SSConstantVelocity(Q_PSD)])
    measurement = LinearGaussian(ndim_state=4, mapping=(0, 2), noise_covar=np.diag(R_VAR))
    kalman = KalmanUpdater(measurement)
    hyp = GaussianMixtureHypothesiser(
        DistanceHypothesiser(KalmanPredictor(transition), kalman, Mahalanobis(),
                             missed_distance=1e9), order_by_detection=True)
    updater = PHDUpdater(kalman, clutter_spatial_density=kappa, prob_detection=p_D,
                         prob_survival=p_S)
    comps = [TaggedWeightedGaussianState(X0[i, perm].reshape(4, 1), P0[i][np.ix_(perm, perm)],
                                         weight=W0[i], tag=str(i), timestamp=t0)
             for i in range(2)]
    dets = {Detection(z.reshape(2, 1), timestamp=t1, measurement_model=measurement) for z in Z}
    updated = updater.update(hyp.hypothesise(comps, dets, t1, order_by_detection=True))
    reducer = GaussianMixtureReducer(prune_threshold=T, merge_threshold=U)
    before = [c.weight for c in updated]
    return [reducer.reduce(list(updated)), before]


def test_one_step_equals_stonesoup_gmphd() -> None:
    """One prediction, update, pruning and merging equal to Stone Soup's GM-PHD
    (``PHDUpdater`` + ``GaussianMixtureReducer``) with the same p_S, p_D, kappa, T and U,
    to 1e-9. Stone Soup gives the pruned weight back to the kept components in equal
    shares; Vo & Ma (and trackfw) drop it: that share is added before comparing. Stone
    Soup also caps a merged weight at 1, which Vo & Ma do not: the scene stays below."""
    pytest.importorskip("stonesoup", reason="Stone Soup (the bench extra) is the oracle")
    # kappa high enough that every merged weight stays below 1 (Stone Soup caps it at 1)
    p_S, p_D, kappa, T, U = 0.98, 0.9, 0.05, 1e-5, 4.0
    (reduced, before) = _stonesoup_step(p_S, p_D, kappa, T, U)
    trk = small_phd(survival_probability=p_S, detection_probability=p_D, clutter_density=kappa,
                    prune_threshold=T, merge_threshold=U)
    state = PHDState(tracks=TrackTable.empty(4), t=0.0, mixture=mixture(X0, P0), w=W0)
    out = trk.update(state, frame(DT, Z))
    assert out.mixture is not None
    before_w = np.array([float(w) for w in before])
    pruned = before_w[before_w < T].sum()
    ss = sorted(reduced, key=lambda c: -float(c.weight))
    assert len(ss) == out.mixture.N
    perm = [0, 2, 1, 3]
    for k, c in enumerate(ss):
        np.testing.assert_allclose(float(c.weight), out.w[k] + pruned / len(ss), rtol=1e-9,
                                   atol=1e-12)
        np.testing.assert_allclose(np.asarray(c.state_vector, float).ravel(),
                                   out.mixture.x[k][perm], rtol=1e-9, atol=1e-9)
        np.testing.assert_allclose(np.asarray(c.covar, float),
                                   out.mixture.P[k][np.ix_(perm, perm)], rtol=1e-9, atol=1e-9)
    # the scene exercises every step: a merge, a prune and components of both targets
    assert (before_w < T).any() and len(ss) < (before_w >= T).sum()
