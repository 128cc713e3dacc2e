"""Tracker behaviour on synthetic frames with a known truth."""

from __future__ import annotations

import numpy as np
import pytest

from trackfw import SensorFrame, Tracker, run_tracker
from trackfw.association import MahalanobisCost
from trackfw.gating import ChiSquareGate
from trackfw.geometry import affine_to_relative_rate
from trackfw.sensors import LinearSensor

NAMES = ("x", "y", "vx", "vy")


def make_tracker(q: float = 0.05, covariance: str = "innovation") -> Tracker:
    return Tracker(cost=MahalanobisCost(covariance=covariance),
                   gate=ChiSquareGate(covariance=covariance), sensors={
        "lidar": LinearSensor(process_noise_var=(q, q, 2 * q, 2 * q),
                              measurement_noise_var=(0.09, 0.09, 0.25, 0.25)),
        "radar": LinearSensor(process_noise_var=(q, q, 2 * q, 2 * q),
                              measurement_noise_var=(0.25, 0.25, 0.04, 0.04)),
    })


def straight_drive_frames(rng: np.random.Generator, n_frames: int = 150):
    """Ego at 20 m/s straight; two targets ahead at constant world velocity.

    Frames alternate lidar (40 ms) and radar (66.7 ms) like the paper's sensors.
    Returns frames and a function giving the relative_rate truth at t.
    """
    speed = 20.0
    starts = np.array([[20.0, 0.0], [35.0, 3.5]])
    vels = np.array([[21.0, 0.0], [18.0, 0.2]])   # over ground

    def truth(t: float) -> np.ndarray:
        p = starts + vels * t - np.array([speed * t, 0.0])
        v_rel = vels - np.array([speed, 0.0])
        return np.column_stack([p, v_rel])

    times = sorted([("lidar", k * 0.04) for k in range(n_frames)] +
                   [("radar", 0.013 + k / 15) for k in range(int(n_frames * 0.04 * 15))],
                   key=lambda s: s[1])
    std = {"lidar": np.array([0.3, 0.3, 0.5, 0.5]), "radar": np.array([0.5, 0.5, 0.2, 0.2])}
    frames = []
    for k, (sensor, t) in enumerate(times):
        z = truth(t) + rng.normal(size=(2, 4)) * std[sensor]
        z = z[rng.permutation(2)]
        frames.append(SensorFrame(t=t, sensor=sensor, frame=k, z=z, measures=NAMES,
                                  object_id=np.full(2, -1), speed_mps=speed, yaw_rate_rps=0.0))
    return frames, truth


def fused_mse(tracks, truth) -> np.ndarray:
    errs = []
    for (_, g) in tracks[tracks["t"] > 1.0].groupby("output_frame"):
        gt = truth(float(g["t"].iloc[0]))
        est = g[["x", "y", "vx", "vy"]].to_numpy()
        d = np.linalg.norm(est[:, None, :2] - gt[None, :, :2], axis=2)
        errs.append(est - gt[d.argmin(axis=1)])
    return (np.concatenate(errs) ** 2).mean(axis=0)


def test_paper_management_restarts_tracks_at_the_gate_rate() -> None:
    """The paper deletes a track at its first miss. With the 0.9 gate on the innovation
    covariance about 10 % of true detections fall outside the gate, so a track survives
    a frame with probability ~0.9; the predicted covariance (the paper's cost) is
    smaller than S and rejects more, so it restarts more tracks."""
    frames, _ = straight_drive_frames(np.random.default_rng(42))
    n_updates = 2 * len(frames)
    restarts = {}
    for cov in ("innovation", "predicted"):
        tracks, _ = run_tracker(make_tracker(covariance=cov), frames)
        restarts[cov] = tracks["track_id"].nunique() - 2
    assert 0.02 * n_updates < restarts["innovation"] < 0.2 * n_updates
    assert restarts["predicted"] > restarts["innovation"]


def test_two_targets_always_present_and_less_error_than_lidar() -> None:
    rng = np.random.default_rng(42)
    frames, truth = straight_drive_frames(rng)
    tracks, out_frames = run_tracker(make_tracker(), frames)
    assert len(out_frames) == len(frames)
    counts = tracks.groupby("output_frame").size()
    assert (counts == 2).mean() > 0.98
    # error of the fused estimate vs the raw lidar error (after a 1 s warm-up)
    mse = fused_mse(tracks, truth)
    assert np.all(mse[:2] < 0.3 ** 2)          # better than the lidar's position noise
    assert np.all(mse[2:] < 0.5 ** 2)          # better than the lidar's velocity noise


def test_output_is_relative_rate_and_state_is_over_ground() -> None:
    tracker = make_tracker()
    speed, omega = 15.0, 0.2
    z_rr = np.array([[20.0, 2.0, -1.0, 0.5]])
    frame = SensorFrame(t=0.0, sensor="lidar", frame=0, z=z_rr, measures=NAMES,
                        object_id=np.array([-1]), speed_mps=speed, yaw_rate_rps=omega)
    state = tracker.update(tracker.initial_state(), frame)
    # internal state: over-ground velocity = v_rr + (speed, 0) - omega (y, -x)
    np.testing.assert_allclose(state.tracks.x[0], [20.0, 2.0, -1 + 15 - 0.2 * 2, 0.5 + 0.2 * 20])
    x_rr, P_rr = tracker.report(state.tracks, frame)
    np.testing.assert_allclose(x_rr[0], z_rr[0], atol=1e-12)
    np.testing.assert_allclose(P_rr[0], np.diag([0.09, 0.09, 0.25, 0.25]), atol=1e-12)
    A, b = affine_to_relative_rate(speed, omega)
    np.testing.assert_allclose(state.tracks.x @ A.T + b, x_rr)


def test_affine_state_maps_are_the_column_conversions() -> None:
    """The tracker's affine maps and the recording's per-column conversion are one formula."""
    from trackfw.geometry import affine_to_over_ground
    from trackfw.recording import from_relative_rate, to_relative_rate

    rng = np.random.default_rng(7)
    z = rng.normal(0, 10, (20, 4))
    for speed, omega in ((15.0, 0.2), (0.0, -0.5), (30.0, 0.0)):
        A, b = affine_to_over_ground(speed, omega)
        np.testing.assert_allclose(z @ A.T + b,
                                   from_relative_rate(z, NAMES, "over_ground", speed, omega),
                                   atol=1e-12)
        A, b = affine_to_relative_rate(speed, omega)
        np.testing.assert_allclose(z @ A.T + b,
                                   to_relative_rate(z, NAMES, "over_ground", speed, omega),
                                   atol=1e-12)


def test_unassociated_tracks_are_deleted_and_detections_start_tracks() -> None:
    tracker = make_tracker()
    f = lambda t, z: SensorFrame(t=t, sensor="lidar", frame=0, z=np.array(z, float),  # noqa: E731
                                 measures=NAMES, object_id=np.full(len(z), -1),
                                 speed_mps=0.0, yaw_rate_rps=0.0)
    s = tracker.update(tracker.initial_state(), f(0.0, [[10, 0, 0, 0], [30, 0, 0, 0]]))
    assert list(s.tracks.track_id) == [0, 1]
    s = tracker.update(s, f(0.04, [[10, 0, 0, 0], [60, 5, 0, 0]]))
    # track 1 lost its object (the new one is far outside the gate): deleted, id 2 born
    assert sorted(s.tracks.track_id) == [0, 2]
    s = tracker.update(s, f(0.08, np.zeros((0, 4))))
    assert s.tracks.N == 0
    np.testing.assert_array_equal(s.tracks.P.shape, (0, 4, 4))


def test_deterministic() -> None:
    a = run_tracker(make_tracker(), straight_drive_frames(np.random.default_rng(1))[0])[0]
    b = run_tracker(make_tracker(), straight_drive_frames(np.random.default_rng(1))[0])[0]
    assert a.equals(b)


def test_concatenate_without_modes_keeps_what_a_report_reads() -> None:
    """``concatenate(modes=False)`` of multiple-model tables (run_tracker's): every field
    but the per-model means and covariances, the same values, packed or not; a packed
    one reads its rows in place and re-packs rather than pass its narrow buffer on."""
    import dataclasses

    from trackfw.fast.table import as_packed, buffers, packed
    from trackfw.tracks import TrackTable

    rng = np.random.default_rng(7)
    n, r = 5, 2
    parts = []
    for k in range(6):
        N = int(rng.integers(0, 5))
        A = rng.normal(size=(N, n, n))
        tt = TrackTable.empty(n, mode_prob_birth=np.array([0.3, 0.7])).append_new(
            rng.normal(size=(N, n)), A @ A.transpose(0, 2, 1), float(k))
        w = rng.uniform(size=(N, r))
        tt = dataclasses.replace(tt, mode_x=rng.normal(size=(N, r, n)),
                                 mode_P=rng.normal(size=(N, r, n, n)),
                                 mode_prob=w / w.sum(axis=1, keepdims=True),
                                 last_hit_t=rng.uniform(size=N), hits=rng.integers(1, 9, N))
        parts.append(tt)
    full = TrackTable.concatenate(parts)
    for tables in (parts, [as_packed(t, r) for t in parts]):
        narrow = type(tables[0]).concatenate(tables, modes=False)
        assert narrow.mode_x is None and narrow.mode_P is None
        for name in ("x", "P", "track_id", "born_t", "hits", "misses", "status", "history",
                     "last_hit_t", "mode_prob"):
            assert np.array_equal(getattr(narrow, name), getattr(full, name)), name
        rows = np.array([0, 3, 2])
        taken = narrow.take(rows)
        assert np.array_equal(taken.mode_prob, full.mode_prob[rows])
        assert np.array_equal(taken.x, full.x[rows])
    narrow_packed = type(tables[0]).concatenate(tables, modes=False)
    assert buffers(narrow_packed)[0].shape[1] == n + n * n + 2 + r   # 34 of 94 columns
    with pytest.raises(ValueError, match="cannot enter a cycle"):
        packed(narrow_packed, r)


def test_report_rows_is_report_bit_for_bit() -> None:
    """The batched report (run_tracker's) gives report's values frame by frame, to the
    bit, signed zeros included, for both velocity frames and a 5-dimensional state; so
    do chosen rows of it, of a table and of a packed table (the compiled report)."""
    import dataclasses

    from trackfw.ego import NoEgoCompensation
    from trackfw.fast.table import as_packed
    from trackfw.motion import ConstantTurn
    from trackfw.tracks import TrackTable

    rng = np.random.default_rng(3)
    base = make_tracker()
    ct = ConstantTurn(process_noise="continuous_white_noise", accel_noise_psd=1.0,
                      turn_rate_noise_psd=0.1)
    trackers = [base, base.model_copy(update={"velocity": "relative_rate",
                                              "ego": NoEgoCompensation()}),
                Tracker(**{**dict(base), "motion": ct})]
    for tracker in trackers:
        n = tracker.motion.n
        parts, speeds, yaws, refs_x, refs_P = [], [], [], [], []
        for k in range(40):
            N = int(rng.integers(0, 6))
            A = rng.normal(size=(N, n, n))
            P = A @ A.transpose(0, 2, 1)
            if k % 3 == 0:
                P = P * np.eye(n)          # diagonal: zero products of both signs
            x = rng.normal(size=(N, n)) * 20
            x[:, 0] *= -0.0 if k % 5 == 0 else 1.0
            tt = TrackTable.empty(n).append_new(x, P, 0.0)
            frame = dataclasses.replace(
                straight_drive_frames(rng, 1)[0][0], speed_mps=float(rng.uniform(0, 30)) if k % 4
                else 0.0, yaw_rate_rps=float(rng.normal() * 0.1) if k % 6 else -0.0)
            rx, rP = tracker.report(tt, frame)
            parts.append(tt)
            speeds += [frame.speed_mps] * N
            yaws += [frame.yaw_rate_rps] * N
            refs_x.append(rx)
            refs_P.append(rP)
        everything = TrackTable.concatenate(parts)
        x, P = tracker.report_rows(everything, np.array(speeds), np.array(yaws))
        assert np.concatenate(refs_x).tobytes() == x.tobytes()
        assert np.concatenate(refs_P).tobytes() == P.tobytes()
        # some rows, of the table and of a compiled path's packed table (read in place)
        rows = rng.permutation(everything.N)[:everything.N // 2]
        for table in (everything, as_packed(everything, 0)):
            xr, Pr = tracker.report_rows(table, np.array(speeds)[rows], np.array(yaws)[rows],
                                         rows)
            assert x[rows].tobytes() == xr.tobytes()
            assert P[rows].tobytes() == Pr.tobytes()
