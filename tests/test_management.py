"""M-of-N confirmation, coasting, coverage-aware misses, deletion."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest
from pydantic import ValidationError

from trackfw.association import Association
from trackfw.management import FrameOutcome, MOfNManagement
from trackfw.tracks import COASTING, CONFIRMED, TENTATIVE, TrackTable


def step(manager, tracks, t, hit, births=0, covered=True):
    """One frame: every track hit (``hit=True``), none (False), or the rows listed."""
    idx = (np.asarray(hit, dtype=np.intp) if not isinstance(hit, bool)
           else np.arange(tracks.N, dtype=np.intp) if hit else np.zeros(0, np.intp))
    return manager.manage(FrameOutcome(
        t=t, predicted=tracks, association=Association(idx, idx.copy()),
        x_updated=tracks.x[idx], P_updated=tracks.P[idx], x_birth=np.zeros((births, 4)),
        P_birth=np.broadcast_to(np.eye(4), (births, 4, 4)).copy(),
        in_coverage=np.full(tracks.N, covered)))


def test_confirmed_after_m_hits_in_n_then_coasts_then_dies() -> None:
    m = MOfNManagement(confirm_hits=3, confirm_window=5, max_misses=3, max_coast_s=10.0)
    tr = step(m, TrackTable.empty(4), 0.0, False, births=1)
    assert tr.status.tolist() == [TENTATIVE]
    tr = step(m, tr, 0.1, True)
    assert tr.status.tolist() == [TENTATIVE]
    tr = step(m, tr, 0.2, False)                      # 2 hits of 3 frames
    tr = step(m, tr, 0.3, True)                       # 3 hits of 4: confirmed
    assert tr.status.tolist() == [CONFIRMED]
    tr = step(m, tr, 0.4, False)
    assert tr.status.tolist() == [COASTING] and tr.misses.tolist() == [1]
    tr = step(m, tr, 0.5, False)
    tr = step(m, tr, 0.6, False)                      # third miss: deleted
    assert tr.N == 0


def test_misses_outside_coverage_do_not_count() -> None:
    m = MOfNManagement(confirm_hits=1, confirm_window=1, max_misses=2, max_coast_s=100.0)
    tr = step(m, TrackTable.empty(4), 0.0, False, births=1)
    tr = step(m, tr, 0.1, True)
    for k in range(20):                               # a radar that cannot see it
        tr = step(m, tr, 0.2 + 0.1 * k, False, covered=False)
    assert tr.N == 1 and tr.misses.tolist() == [0]
    tr = step(m, tr, 3.0, False)
    tr = step(m, tr, 3.1, False)
    assert tr.N == 0


def test_coasting_limited_in_time() -> None:
    m = MOfNManagement(confirm_hits=1, confirm_window=1, max_misses=1000, max_coast_s=0.5)
    tr = step(m, TrackTable.empty(4), 0.0, False, births=1)
    tr = step(m, tr, 0.1, True)
    tr = step(m, tr, 0.5, False)
    assert tr.N == 1
    tr = step(m, tr, 0.7, False)                      # 0.6 s since the last hit
    assert tr.N == 0


def test_tentative_dropped_when_it_can_no_longer_confirm() -> None:
    m = MOfNManagement(confirm_hits=3, confirm_window=4, max_misses=5)
    tr = step(m, TrackTable.empty(4), 0.0, False, births=1)
    tr = step(m, tr, 0.1, False)                      # 1 hit of 2
    assert tr.N == 1
    tr = step(m, tr, 0.2, False)                      # 1 of 3: at most 2 of 4 now
    assert tr.N == 0


def test_soft_hit_below_min_hit_probability_is_a_miss_with_its_correction() -> None:
    """A softly updated track counts a hit only when 1 - miss_weight reaches the
    threshold; below it the correction is kept and it coasts toward deletion."""
    manager = MOfNManagement(confirm_hits=1, confirm_window=1, max_misses=2,
                             min_hit_probability=0.5)
    tracks = manager.manage(FrameOutcome(
        t=0.0, predicted=TrackTable.empty(4), association=Association.none(),
        x_updated=np.zeros((0, 4)), P_updated=np.zeros((0, 4, 4)),
        x_birth=np.zeros((2, 4)), P_birth=np.broadcast_to(np.eye(4), (2, 4, 4)).copy()))
    tracks = replace(tracks, status=np.full(2, CONFIRMED, dtype=tracks.status.dtype))
    idx = np.arange(2, dtype=np.intp)
    x_upd = np.array([[1.0, 0, 0, 0], [2.0, 0, 0, 0]])
    for k, t in enumerate((0.04, 0.08)):
        soft = Association(idx, idx, weights=np.eye(2) * [0.9, 0.3],
                           miss_weight=np.array([0.1, 0.7]))
        tracks = manager.manage(FrameOutcome(
            t=t, predicted=tracks, association=soft, x_updated=x_upd + k,
            P_updated=np.broadcast_to(np.eye(4), (2, 4, 4)).copy(), x_birth=np.zeros((0, 4)),
            P_birth=np.zeros((0, 4, 4)), in_coverage=np.ones(tracks.N, bool), n_detections=2))
        if k == 0:
            assert list(tracks.status) == [CONFIRMED, COASTING]
            np.testing.assert_allclose(tracks.x[:, 0], [1.0, 2.0])   # both corrected
            assert list(tracks.misses) == [0, 1]
    assert list(tracks.track_id) == [0]                               # 2 misses: deleted
    # threshold 0 (the default): every updated track is a hit
    assert MOfNManagement().min_hit_probability == 0.0
    assert Association(idx, idx, weights=np.eye(2), miss_weight=np.array([0.1, 0.99])
                       ).detected(0.0).all()


def test_a_birth_is_the_first_hit() -> None:
    """``confirm_hits=1`` confirms a track at birth (reported at once); 3 of 5 does not."""
    one = step(MOfNManagement(confirm_hits=1, confirm_window=1), TrackTable.empty(4), 0.0,
               False, births=2)
    assert list(one.status) == [CONFIRMED, CONFIRMED]
    three = step(MOfNManagement(), TrackTable.empty(4), 0.0, False, births=2)
    assert list(three.status) == [TENTATIVE, TENTATIVE]


def test_report_coast_s_hides_an_unseen_track_that_is_kept_and_found_again() -> None:
    m = MOfNManagement(confirm_hits=1, confirm_window=1, max_misses=3, max_coast_s=10.0,
                       report_coast_s=1.0)
    tr = step(m, TrackTable.empty(4), 0.0, False, births=1)
    tr = step(m, tr, 0.1, True)
    assert m.reported(tr, 0.1).tolist() == [True]
    for k in range(40):                               # out of every sensor's coverage, 4 s
        tr = step(m, tr, 0.2 + 0.1 * k, False, covered=False)
        assert m.reported(tr, 0.2 + 0.1 * k).tolist() == [0.1 + 0.1 * k <= 1.0 + 1e-12]
    assert tr.N == 1 and tr.status.tolist() == [CONFIRMED]
    tr = step(m, tr, 4.5, True)                       # seen again: the same track, reported
    assert tr.N == 1 and tr.track_id.tolist() == [0] and m.reported(tr, 4.5).tolist() == [True]
    assert MOfNManagement().reported(replace(tr, last_hit_t=np.array([-100.0])), 4.5).all()
    m3 = MOfNManagement(confirm_hits=3, confirm_window=5, report_coast_s=1.0)
    tentative = step(m3, TrackTable.empty(4), 0.0, False, births=1)
    assert not m3.reported(tentative, 0.0).any()


def test_report_coast_s_must_not_exceed_max_coast_s() -> None:
    import pydantic
    import pytest
    with pytest.raises(pydantic.ValidationError, match="report_coast_s"):
        MOfNManagement(max_coast_s=1.0, report_coast_s=2.0)


def births_at(manager, tracks, t, positions, var=1.0):
    """One frame that hits no track and leaves one detection at each of ``positions``."""
    xb = np.zeros((len(positions), 4))
    xb[:, :2] = positions
    return manager.manage(FrameOutcome(
        t=t, predicted=tracks, association=Association.none(),
        x_updated=np.zeros((0, 4)), P_updated=np.zeros((0, 4, 4)), x_birth=xb,
        P_birth=np.broadcast_to(var * np.eye(4), (len(positions), 4, 4)).copy(),
        in_coverage=np.full(tracks.N, True)))


def test_birth_gate_keeps_a_detection_near_a_track_from_starting_another() -> None:
    """With birth_gate_probability a detection that no track took starts no track inside
    a kept track's 2-dof position gate (here P_b + P_i = 2 I: gate radius
    sqrt(2 * 9.21) = 4.29 m at 0.99); farther ones, or any beyond birth_gate_max_m, do."""
    plain = MOfNManagement(confirm_hits=1, confirm_window=1, max_misses=5)
    gated = plain.model_copy(update={"birth_gate_probability": 0.99})
    capped = plain.model_copy(update={"birth_gate_probability": 0.99,
                                      "birth_gate_max_m": 2.0})
    one = births_at(plain, TrackTable.empty(4), 0.0, [[0.0, 0.0]])
    near, far = [3.0, 3.0], [3.1, 3.1]        # 4.24 m and 4.38 m from the track
    assert births_at(plain, one, 0.1, [near, far]).N == 3
    out = births_at(gated, one, 0.1, [near, far])
    assert out.N == 2 and out.x[1, :2].tolist() == far
    assert out.track_id.tolist() == [0, 1] and out.next_id == 2   # ids stay contiguous
    assert births_at(capped, one, 0.1, [near, far]).N == 3      # both beyond 2 m
    assert births_at(capped, one, 0.1, [[1.0, 1.0]]).N == 1     # 1.41 m: inside
    # a wide covariance widens the gate: the track's own uncertainty counts
    wide = replace(one, P=np.broadcast_to(25.0 * np.eye(4), (1, 4, 4)).copy())
    assert births_at(gated, wide, 0.1, [[10.0, 10.0]]).N == 1


def test_birth_gated_equals_an_explicit_mahalanobis_distance() -> None:
    from trackfw.management.m_of_n import birth_gated

    rng = np.random.default_rng(7)
    B, N = 30, 20
    xb, x = rng.normal(0, 3, (B, 4)), rng.normal(0, 3, (N, 4))
    A = rng.normal(size=(B, 4, 4))
    Pb = A @ A.transpose(0, 2, 1) + 0.1 * np.eye(4)
    C = rng.normal(size=(N, 4, 4))
    P = C @ C.transpose(0, 2, 1) + 0.1 * np.eye(4)
    gamma = 5.99
    want = np.zeros(B, bool)
    for b in range(B):
        for i in range(N):
            e = xb[b, :2] - x[i, :2]
            d2 = e @ np.linalg.solve(Pb[b, :2, :2] + P[i, :2, :2], e)
            want[b] |= d2 <= gamma and np.hypot(*e) <= 4.0
    got = birth_gated(xb, Pb, x, P, gamma, 4.0)
    assert 0 < want.sum() < B
    np.testing.assert_array_equal(got, want)


def test_birth_gate_cap_needs_the_gate() -> None:
    import pytest
    from pydantic import ValidationError

    with pytest.raises(ValidationError, match="birth_gate_max_m"):
        MOfNManagement(birth_gate_max_m=3.0)


def test_confirm_gate_deletes_a_track_confirmed_inside_a_kept_tracks_birth_gate() -> None:
    """With confirm_gate a tentative track that reaches confirm_hits inside the birth
    gate of a kept confirmed (here coasting) track is deleted instead of confirmed (a
    duplicate born at a stray detection that converged onto the other's object); one
    outside that gate, or any without the flag, is confirmed."""
    plain = MOfNManagement(confirm_hits=2, confirm_window=3, max_misses=5,
                           birth_gate_probability=0.99)
    gated = plain.model_copy(update={"confirm_gate": True})

    def second_track_after(m: MOfNManagement, at_m: float) -> TrackTable:
        tr = births_at(m, TrackTable.empty(4), 0.0, [[0.0, 0.0]])
        tr = step(m, tr, 0.1, True)                       # track 0 confirmed
        tr = births_at(m, tr, 0.2, [[5.0, 0.0]])          # beyond its 4.29 m birth gate
        x = tr.x.copy()
        x[1, 0] = at_m                                    # where the newer one converged
        return step(m, replace(tr, x=x), 0.3, [1])        # its second hit: confirmed

    assert second_track_after(plain, 1.0).status.tolist() == [COASTING, CONFIRMED]
    kept = second_track_after(gated, 1.0)
    assert kept.track_id.tolist() == [0] and kept.status.tolist() == [COASTING]
    assert second_track_after(gated, 4.5).track_id.tolist() == [0, 1]   # outside: kept
    # two objects 1 m apart, the second confirmed in a frame that hits both: both stay
    # (two detections in one scan are two objects; a duplicate is hit in turn with its
    # object's track)
    both = births_at(gated, TrackTable.empty(4), 0.0, [[0.0, 0.0], [1.0, 0.0]])
    both = step(gated, both, 0.1, [0])
    assert both.status.tolist() == [CONFIRMED, TENTATIVE]
    assert step(gated, both, 0.2, True).status.tolist() == [CONFIRMED, CONFIRMED]
    assert step(gated, both, 0.2, [1]).track_id.tolist() == [0]   # hit alone: deleted
    # with the speed: only slow tracks count (here both at 5 m/s: kept)
    slow_only = gated.model_copy(update={"confirm_gate_max_speed_mps": 3.0})
    assert second_track_after(slow_only, 1.0).track_id.tolist() == [0]
    fast = births_at(slow_only, TrackTable.empty(4), 0.0, [[0.0, 0.0]])
    fast = step(slow_only, replace(fast, x=fast.x + [0.0, 0.0, 5.0, 0.0]), 0.1, True)
    fast = births_at(slow_only, fast, 0.2, [[5.0, 0.0]])
    x = fast.x.copy()
    x[1] = [1.0, 0.0, 5.0, 0.0]
    assert step(slow_only, replace(fast, x=x), 0.3, [1]).track_id.tolist() == [0, 1]
    with pytest.raises(ValidationError, match="confirm_gate"):
        MOfNManagement(confirm_gate=True)
    with pytest.raises(ValidationError, match="confirm_gate_max_speed_mps"):
        MOfNManagement(birth_gate_probability=0.99, confirm_gate_max_speed_mps=3.0)


def _lost_and_new(new_x, lost_x=(50.0, 0.0, 15.0, 0.0), lost_last_hit=1.0, new_born=3.0,
                  extra_lost=None):
    """A table: lost confirmed track(s) (id 7, last hit ``lost_last_hit``) and one track
    just confirmed (id 9, born ``new_born``); wide covariances (a long coast)."""
    xs = [lost_x] + ([extra_lost] if extra_lost is not None else []) + [new_x]
    N = len(xs)
    P = np.broadcast_to(np.diag([400.0, 400.0, 25.0, 25.0]), (N, 4, 4)).copy()
    tracks = TrackTable.empty(4).append_new(np.array(xs, float), P, 0.0, status=CONFIRMED)
    ids = np.array([7, 8, 9][-N:] if N == 3 else [7, 9], np.int64)
    last = np.array([lost_last_hit] * (N - 1) + [new_born + 0.2])
    born = np.array([0.0] * (N - 1) + [new_born])
    return replace(tracks, track_id=ids, last_hit_t=last, born_t=born)


def test_reidentified_gives_a_confirmed_track_the_identity_of_its_lost_track() -> None:
    from trackfw.management.m_of_n import reidentified

    tracks = _lost_and_new((80.0, 20.0, 12.0, 6.0))           # 36 m off, turned
    new = np.array([False, True])
    out = reidentified(tracks, new, ~new, 13.28, 3.0)          # chi2(0.99, 4)
    assert out.track_id.tolist() == [7] and out.born_t.tolist() == [0.0]
    np.testing.assert_array_equal(out.x[0], tracks.x[1])       # the new track's state
    # no re-identification: too far for the gate, a post, an old track hit after the
    # new one's birth, or two lost candidates
    assert reidentified(_lost_and_new((400.0, 20.0, 12.0, 6.0)), new, ~new, 13.28,
                        3.0).track_id.tolist() == [7, 9]
    slow = _lost_and_new((52.0, 1.0, 0.5, 0.0), lost_x=(50.0, 0.0, 0.2, 0.0))
    assert reidentified(slow, new, ~new, 13.28, 3.0).track_id.tolist() == [7, 9]
    late = _lost_and_new((80.0, 20.0, 12.0, 6.0), lost_last_hit=3.1)
    assert reidentified(late, new, ~new, 13.28, 3.0).track_id.tolist() == [7, 9]
    two = _lost_and_new((80.0, 20.0, 12.0, 6.0), extra_lost=(70.0, 10.0, 14.0, 2.0))
    new3 = np.array([False, False, True])
    assert reidentified(two, new3, ~new3, 13.28, 3.0).track_id.tolist() == [7, 8, 9]


def test_reidentified_with_a_manoeuvre_widens_the_gate_by_the_lost_tracks_gap() -> None:
    from trackfw.management.m_of_n import reidentified

    # the lost track coasted straight for 8 s; the car accelerated 3 m/s^2 sideways
    tracks = _lost_and_new((50.0, 96.0, 15.0, 24.0))           # 96 m and 24 m/s off
    new = np.array([False, True])
    assert reidentified(tracks, new, ~new, 13.28, 3.0).track_id.tolist() == [7, 9]
    # the lost track's last hit at t = 1, now t = 9: tau = 8 s; a = 2 m/s^2 per axis
    tau, a = 8.0, 2.0
    q = a * a * np.array([[tau**4 / 4, tau**3 / 2], [tau**3 / 2, tau**2]])
    S = tracks.P[0, :4, :4] + tracks.P[1, :4, :4] + np.kron(q, np.eye(2))
    y = tracks.x[1, :4] - tracks.x[0, :4]
    d2 = float(y @ np.linalg.solve(S, y))
    assert d2 < 13.28                                          # inside: re-identified
    out = reidentified(tracks, new, ~new, 13.28, 3.0, t=9.0, accel_mps2=a)
    assert out.track_id.tolist() == [7]
    # the same gate just too narrow for it: no re-identification
    assert reidentified(tracks, new, ~new, d2 * 0.999, 3.0, t=9.0,
                        accel_mps2=a).track_id.tolist() == [7, 9]
    assert reidentified(tracks, new, ~new, d2 * 1.001, 3.0, t=9.0,
                        accel_mps2=a).track_id.tolist() == [7]


def test_reidentified_likeliest_takes_the_lost_track_of_least_d2_plus_log_det() -> None:
    from trackfw.management.m_of_n import reidentified

    # two lost candidates in the gate: "unique" takes neither; "likeliest" the one of
    # least d^2 + ln det S, computed here by hand; the wider one (longer gap) is nearer
    # in d^2 but less likely
    two = _lost_and_new((80.0, 20.0, 12.0, 6.0), extra_lost=(70.0, 10.0, 14.0, 2.0))
    two = replace(two, P=two.P.copy())
    two.P[1] *= 4.0                                            # id 8: four times wider
    new3 = np.array([False, False, True])
    cost = []
    for b in (0, 1):
        S = two.P[2, :4, :4] + two.P[b, :4, :4]
        y = two.x[2, :4] - two.x[b, :4]
        d2 = float(y @ np.linalg.solve(S, y))
        assert d2 < 13.28
        cost.append((d2, d2 + np.linalg.slogdet(S)[1]))
    assert cost[1][0] < cost[0][0] and cost[0][1] < cost[1][1]
    assert reidentified(two, new3, ~new3, 13.28, 3.0).track_id.tolist() == [7, 8, 9]
    out = reidentified(two, new3, ~new3, 13.28, 3.0, choice="likeliest")
    assert out.track_id.tolist() == [8, 7]                     # 9 took 7's identity
    # two new tracks for one lost track: the likelier of the two takes it
    both = replace(two, born_t=np.array([0.0, 3.0, 3.0]),      # 8 and 9 both just confirmed
                   last_hit_t=np.array([1.0, 3.2, 3.2]))
    new2 = np.array([False, True, True])
    S8 = both.P[1, :4, :4] + both.P[0, :4, :4]
    S9 = both.P[2, :4, :4] + both.P[0, :4, :4]
    c8, c9 = ((y := both.x[r, :4] - both.x[0, :4]) @ np.linalg.solve(S, y)
              + np.linalg.slogdet(S)[1] for r, S in ((1, S8), (2, S9)))
    winner = 8 if c8 < c9 else 9
    out = reidentified(both, new2, ~new2, 13.28, 3.0, choice="likeliest")
    assert sorted(out.track_id.tolist()) == sorted({8, 9} - {winner} | {7})
    assert reidentified(both, new2, ~new2, 13.28, 3.0).track_id.tolist() == [7, 8, 9]


def test_reidentified_static_takes_the_nearest_slow_lost_track_within_its_distance() -> None:
    from trackfw.management.m_of_n import reidentified

    new = np.array([False, True])
    post = _lost_and_new((52.0, 1.0, 0.5, 0.0), lost_x=(50.0, 0.0, 0.2, 0.0))   # 2.24 m
    assert reidentified(post, new, ~new, 13.28, 3.0).track_id.tolist() == [7, 9]
    out = reidentified(post, new, ~new, 13.28, 3.0, static_max_m=2.5)
    assert out.track_id.tolist() == [7] and out.born_t.tolist() == [0.0]
    np.testing.assert_array_equal(out.x[0], post.x[1])         # the new track's state
    assert reidentified(post, new, ~new, 13.28, 3.0,
                        static_max_m=2.2).track_id.tolist() == [7, 9]
    # a moving new track beside a lost post, a moving lost track beside a new post
    passing = _lost_and_new((52.0, 1.0, 8.0, 0.0), lost_x=(50.0, 0.0, 0.2, 0.0))
    assert reidentified(passing, new, ~new, 13.28, 3.0,
                        static_max_m=2.5).track_id.tolist() == [7, 9]
    moved = _lost_and_new((52.0, 1.0, 0.5, 0.0), lost_x=(50.0, 0.0, 9.0, 0.0))
    assert reidentified(moved, new, ~new, 13.28, 3.0,
                        static_max_m=2.5).track_id.tolist() == [7, 9]
    # an IMM's lost track whose mixture moves, one of its models still: that model's
    # position counts (1 m off), the moving model's (20 m off) does not
    imm = replace(moved, mode_x=np.array([[[70.0, 0.0, 9.5, 0.0], [51.0, 1.0, 0.0, 0.0]],
                                          [[52.0, 1.0, 0.5, 0.0], [52.0, 1.0, 0.0, 0.0]]]),
                  mode_P=np.broadcast_to(moved.P[:, None], (2, 2, 4, 4)).copy(),
                  mode_prob=np.array([[0.9, 0.1], [0.5, 0.5]]))
    assert reidentified(imm, new, ~new, 13.28, 3.0,
                        static_max_m=1.5).track_id.tolist() == [7]
    assert reidentified(imm, new, ~new, 13.28, 3.0,
                        static_max_m=0.9).track_id.tolist() == [7, 9]
    # two new posts near one lost post: the nearer takes it; a lost track hit after the
    # new one's birth is not lost to it
    two = _lost_and_new((51.5, 0.0, 0.1, 0.0), lost_x=(50.0, 0.0, 0.2, 0.0),
                        extra_lost=(49.0, 0.5, 0.0, 0.3))
    two = replace(two, born_t=np.array([0.0, 3.0, 3.0]), last_hit_t=np.array([1.0, 3.2, 3.2]))
    new2 = np.array([False, True, True])
    assert reidentified(two, new2, ~new2, 13.28, 3.0,
                        static_max_m=2.5).track_id.tolist() == [7, 9]   # 8 took 7's id
    late = _lost_and_new((52.0, 1.0, 0.5, 0.0), lost_x=(50.0, 0.0, 0.2, 0.0),
                         lost_last_hit=3.1)
    assert reidentified(late, new, ~new, 13.28, 3.0,
                        static_max_m=2.5).track_id.tolist() == [7, 9]


def test_static_reidentification_needs_the_reidentification() -> None:
    with pytest.raises(ValidationError, match="reidentify_static_max_m"):
        MOfNManagement(report_coast_s=0.5, reidentify_static_max_m=3.0)


def test_manage_reidentifies_at_confirmation_only_a_track_no_longer_output() -> None:
    m = MOfNManagement(confirm_hits=2, confirm_window=3, max_misses=50, max_coast_s=20.0,
                       report_coast_s=0.5, reidentify_probability=0.99)
    old = replace(TrackTable.empty(4).append_new(
        np.array([[50.0, 0.0, 15.0, 0.0]]), np.diag([400.0, 400.0, 25.0, 25.0])[None], 0.0,
        status=CONFIRMED), last_hit_t=np.array([1.0]))
    tr = m.manage(FrameOutcome(                               # a detection 30 m off: born
        t=3.0, predicted=old, association=Association.none(), x_updated=np.zeros((0, 4)),
        P_updated=np.zeros((0, 4, 4)), x_birth=np.array([[75.0, 15.0, 12.0, 5.0]]),
        P_birth=np.diag([0.5, 0.5, 2.0, 2.0])[None], in_coverage=np.array([False])))
    assert tr.track_id.tolist() == [0, 1] and tr.status.tolist() == [CONFIRMED, TENTATIVE]
    idx = np.array([1], np.intp)
    tr = m.manage(FrameOutcome(                               # its second hit: confirmed
        t=3.1, predicted=tr, association=Association(idx, np.array([0], np.intp)),
        x_updated=tr.x[idx], P_updated=tr.P[idx], x_birth=np.zeros((0, 4)),
        P_birth=np.zeros((0, 4, 4)), in_coverage=np.array([False, True])))
    assert tr.track_id.tolist() == [0] and tr.status.tolist() == [CONFIRMED]
    assert tr.x[0, 0] == 75.0 and tr.born_t.tolist() == [0.0]
    spec = m.kernel()                         # the compiled cycle runs it too
    assert spec is not None and spec.ints[3] == 1 and spec.floats[5] == 0.5
    with pytest.raises(ValidationError, match="reidentify_probability needs report_coast_s"):
        MOfNManagement(reidentify_probability=0.99)
