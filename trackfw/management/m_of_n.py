"""M-of-N confirmation with coasting."""

from __future__ import annotations

from dataclasses import replace
from typing import Literal

import numpy as np
from pydantic import Field, model_validator

from trackfw.fast import layout as kernels
from trackfw.fast.spec import KernelSpec, unchanged_verbs
from trackfw.gating.chi2 import chi2_threshold
from trackfw.management.base import FrameOutcome, TrackManager
from trackfw.tracks import COASTING, CONFIRMED, TENTATIVE, TrackTable

_BYTE_POPCOUNT = np.array([bin(i).count("1") for i in range(256)], dtype=np.int64)
HISTORY_BITS = 52     # exact in float64, for the bit length below


def _popcount(v: np.ndarray) -> np.ndarray:
    """Number of set bits of non-negative int64 values (a byte lookup table)."""
    b = np.ascontiguousarray(v.astype(np.int64)).view(np.uint8).reshape(-1, 8)
    return _BYTE_POPCOUNT[b].sum(axis=1).reshape(v.shape)


def _bit_length(v: np.ndarray) -> np.ndarray:
    """Bit length of non-negative values below 2**52 (0 for 0)."""
    return np.frexp(v.astype(np.float64))[1].astype(np.int64)


class MOfNManagement(TrackManager):
    """Tentative tracks confirmed after ``confirm_hits`` hits in ``confirm_window`` frames
    (the birth counts as the first, so ``confirm_hits=1`` confirms at birth); confirmed
    tracks coast through misses.

    A frame counts for a track only when the track lies inside the reporting sensor's
    field of view and range (a radar that cannot see a track is no evidence against
    it). A confirmed track that misses becomes ``COASTING`` (predicted, not corrected)
    and is deleted after ``max_misses`` consecutive misses or ``max_coast_s`` seconds
    without a hit, whichever comes first. A tentative track is deleted as soon as it
    can no longer reach ``confirm_hits`` within its window, or ``max_coast_s`` after its
    last hit (outside every sensor's coverage its frames are never counted). A frame
    with no detection at all counts as a miss for no track: a blacked-out sensor reports
    empty frames. Track ids are stable.

    A confirmed or coasting track is output (:meth:`reported`) while its last hit is at
    most ``report_coast_s`` old; after that it is still kept, and can be hit again, until
    ``max_misses`` or ``max_coast_s`` deletes it (a track outside every sensor's coverage
    counts no miss and stays ``CONFIRMED``). With a long ``max_coast_s`` this keeps
    the identity of an object that leaves every sensor's coverage for a while (outside
    it no frame counts a miss) without outputting a prediction nobody checks.

    Every detection that no track took starts a track, unless ``birth_gate_probability``
    is set: then one that lies inside the position gate of a kept track starts none
    (:func:`birth_gated`). A track whose full gate missed one detection of its object
    (a jump of the sensor's velocity, a track in the wrong mode of an IMM) would
    otherwise get a second track on the same object, which then takes its detections:
    a duplicate, and an identity switch when the first one stops being output. A stray
    detection outside every birth gate still starts one, which the object's next
    detections can pull onto its track; with ``confirm_gate`` such a tentative track,
    reaching ``confirm_hits`` inside the birth gate of a kept confirmed or coasting track
    (the two covariances summed), is deleted instead of confirmed: it was never output. A
    kept track hit in this frame too does not count: two detections in one scan are two
    objects (two parked cars a metre apart; a duplicate and its object are hit in turn);
    with ``confirm_gate_max_speed_mps`` only among tracks slower than it.

    With ``reidentify_probability`` a track confirmed in this frame takes the identity of
    a *lost* track of the same object (:func:`reidentified`): a kept track no longer
    output (its last hit more than ``report_coast_s`` old, before the new track's birth),
    both moving at ``reidentify_min_speed_mps`` or more, their states ``x, y, vx, vy``
    within the chi-square gate (4 dof, covariance the two tracks' summed) of each other,
    and each the other's only candidate; the lost track is then deleted. An oncoming car
    that leaves the radar's cone in a bend comes back, seconds later, tens of metres from
    its coasting track's prediction, beyond any gate a tracker can afford in traffic, but
    inside that track's own grown covariance: this keeps its identity. Posts and parked
    cars (below the speed) are re-identified only with ``reidentify_static_max_m``: by
    distance, a new slow track to the nearest slow lost track (for an IMM, the position
    of any of its models below the speed: a post's lost track whose mixture drifted in a
    turn model while its stationary model stayed put), mutually nearest and within that
    distance. An ambiguous pair never is. The compiled cycle runs it too (the same test,
    in the same place: before the birth gate).
    """

    confirm_hits: int = Field(default=3, ge=1, le=HISTORY_BITS)
    confirm_window: int = Field(default=5, ge=1, le=HISTORY_BITS)
    max_misses: int = Field(default=5, ge=1)
    max_coast_s: float = Field(default=1.0, gt=0)
    report_coast_s: float | None = Field(
        default=None, gt=0,
        description="output a coasting track only while its last hit is at most this old, "
                    "s; None: output every coasting track")
    min_hit_probability: float = Field(
        default=0.0, ge=0.0, le=1.0,
        description="soft association (PDA, JPDA): an updated track counts a hit only when "
                    "its probability of being detected, 1 - miss_weight, reaches this; "
                    "below it the track keeps its correction and counts a miss")
    birth_gate_probability: float | None = Field(
        default=None, gt=0, lt=1,
        description="a detection that no track took starts no track when it lies inside "
                    "this chi-square gate (2 dof: the ego-plane position, covariance the "
                    "track's plus the birth's) of a kept track; None: every one starts one")
    birth_gate_max_m: float | None = Field(
        default=None, gt=0,
        description="with birth_gate_probability: only tracks at most this far (m) from "
                    "the detection keep it from starting a track (a long-coasting track's "
                    "wide covariance would otherwise keep every detection near it from "
                    "starting one); None: no cap")
    confirm_gate: bool = Field(
        default=False,
        description="with birth_gate_probability: a tentative track that reaches "
                    "confirm_hits inside the birth gate of a kept confirmed or coasting "
                    "track is deleted instead of confirmed (a duplicate born at a stray "
                    "detection that then converged onto its object's track), unless both "
                    "were hit in this frame (the sensor resolved two objects)")
    confirm_gate_max_speed_mps: float | None = Field(
        default=None, gt=0,
        description="with confirm_gate: only a tentative track and kept tracks both "
                    "slower than this (the state's velocity, m/s) count (roadside "
                    "objects: a moving car confirmed beside a parked one stays); None: "
                    "any speed")

    reidentify_probability: float | None = Field(
        default=None, gt=0, lt=1,
        description="a track confirmed in this frame takes the identity of the only lost "
                    "track (kept, no longer output, last hit before its birth), both moving, "
                    "within this chi-square gate (4 dof: x, y, vx, vy, the two "
                    "covariances summed); None: never")
    reidentify_min_speed_mps: float = Field(
        default=3.0, ge=0,
        description="with reidentify_probability: both tracks must move at least this fast "
                    "(the state's velocity, m/s): roadside objects are never re-identified")
    reidentify_accel_mps2: float = Field(
        default=0.0, ge=0,
        description="with reidentify_probability: the standard deviation (m/s^2, per axis) "
                    "of an unknown constant acceleration of a lost object since its track's "
                    "last hit, added to the gate's covariance (a car that followed a bend "
                    "while unseen); 0: the two tracks' covariances only")

    reidentify_static_max_m: float | None = Field(
        default=None, gt=0,
        description="with reidentify_probability: a track confirmed in this frame and "
                    "slower than reidentify_min_speed_mps also takes the identity of a "
                    "lost track that is slower too (for an IMM: of which some model is), "
                    "the nearest within this distance (m) of its position (of that slower "
                    "model's position) when it is also the nearest such track for that "
                    "lost one; None: roadside objects are never re-identified")
    reidentify_choice: Literal["unique", "likeliest"] = Field(
        default="unique",
        description="with reidentify_probability: which lost track a confirmed track takes "
                    "the identity of: 'unique', the only one in its gate when it is the only "
                    "one for that lost track; 'likeliest', the likeliest in its gate (least "
                    "d^2 + ln det S: a track lost long ago, its gate wide, weighs less) when "
                    "it is also the likeliest confirmed track for that lost track")

    @model_validator(mode="after")
    def _check(self) -> MOfNManagement:
        if self.reidentify_probability is not None and self.report_coast_s is None:
            raise ValueError("reidentify_probability needs report_coast_s (a lost track is "
                             "one no longer output)")
        if self.confirm_hits > self.confirm_window:
            raise ValueError(f"confirm_hits ({self.confirm_hits}) must not exceed "
                             f"confirm_window ({self.confirm_window})")
        if self.reidentify_static_max_m is not None and self.reidentify_probability is None:
            raise ValueError(f"reidentify_static_max_m ({self.reidentify_static_max_m}) "
                             "needs reidentify_probability")
        if self.confirm_gate and self.birth_gate_probability is None:
            raise ValueError("confirm_gate needs birth_gate_probability (its gate)")
        if self.confirm_gate_max_speed_mps is not None and not self.confirm_gate:
            raise ValueError(f"confirm_gate_max_speed_mps ({self.confirm_gate_max_speed_mps})"
                             " needs confirm_gate")
        if self.birth_gate_max_m is not None and self.birth_gate_probability is None:
            raise ValueError(f"birth_gate_max_m ({self.birth_gate_max_m}) needs "
                             "birth_gate_probability")
        if self.report_coast_s is not None and self.report_coast_s > self.max_coast_s:
            raise ValueError(f"report_coast_s ({self.report_coast_s}) must not exceed "
                             f"max_coast_s ({self.max_coast_s})")
        return self

    def reported(self, tracks: TrackTable, t: float | np.ndarray) -> np.ndarray:
        return (tracks.status != TENTATIVE) & detected_within(tracks.last_hit_t, t,
                                                               self.report_coast_s)

    def manage(self, outcome: FrameOutcome) -> TrackTable:
        tracks = outcome.predicted
        N = tracks.N
        hit = np.zeros(N, dtype=bool)
        ti = outcome.association.track_index
        hit[ti] = outcome.association.detected(self.min_hit_probability)
        # a miss counts only inside the sensor's coverage, and not in an empty frame
        counted = hit if outcome.n_detections == 0 else hit | outcome.coverage()
        x, P = tracks.x.copy(), tracks.P.copy()
        x[ti], P[ti] = outcome.x_updated, outcome.P_updated
        history = np.where(counted, (tracks.history << 1) | hit.astype(np.int64), tracks.history)
        history &= np.int64((1 << HISTORY_BITS) - 1)
        misses = np.where(hit, 0, tracks.misses + counted.astype(np.int64))
        last_hit_t = np.where(hit, outcome.t, tracks.last_hit_t)
        window = np.int64((1 << self.confirm_window) - 1)
        recent_hits = _popcount(history & window)
        status = tracks.status.copy()
        tentative = status == TENTATIVE
        status[tentative & (recent_hits >= self.confirm_hits)] = CONFIRMED
        status[(status != TENTATIVE) & hit] = CONFIRMED
        status[(status == CONFIRMED) & ~hit & counted] = COASTING
        # frames seen since birth, capped by the window: how many more chances remain
        seen = np.minimum(_bit_length(history), self.confirm_window)
        can_still_confirm = recent_hits + (self.confirm_window - seen) >= self.confirm_hits
        keep = np.where(
            status == TENTATIVE,
            can_still_confirm & (outcome.t - last_hit_t <= self.max_coast_s),
            (misses < self.max_misses) & (outcome.t - last_hit_t <= self.max_coast_s))
        birth_gamma = (None if self.birth_gate_probability is None
                       else chi2_threshold(self.birth_gate_probability, 2))
        if self.confirm_gate and birth_gamma is not None:
            counts = keep.copy()         # the tracks the gate considers: slow ones, given
            if self.confirm_gate_max_speed_mps is not None:
                counts &= np.hypot(x[:, 2], x[:, 3]) < self.confirm_gate_max_speed_mps
            a = np.flatnonzero(counts & tentative & (status == CONFIRMED))   # confirmed now
            b = np.flatnonzero(counts & ~tentative)
            near = position_gated(x[a], P[a], x[b], P[b], birth_gamma, self.birth_gate_max_m)
            near &= ~(hit[a, None] & hit[None, b])    # both hit now: two objects
            keep[a] = ~near.any(axis=1)
        new = replace(tracks, x=x, P=P, hits=tracks.hits + hit, misses=misses, status=status,
                      history=history, last_hit_t=last_hit_t).take(keep)
        if self.reidentify_probability is not None and new.N > 1:
            confirmed_now = (tentative & (status == CONFIRMED))[keep]
            assert self.report_coast_s is not None
            lost = ((new.status != TENTATIVE) & ~hit[keep]
                    & (outcome.t - new.last_hit_t > self.report_coast_s))
            new = reidentified(new, confirmed_now, lost,
                               chi2_threshold(self.reidentify_probability, 4),
                               self.reidentify_min_speed_mps, outcome.t,
                               self.reidentify_accel_mps2, self.reidentify_choice,
                               self.reidentify_static_max_m)
        # a birth is the track's first hit: with confirm_hits=1 it is confirmed already
        born = CONFIRMED if self.confirm_hits == 1 else TENTATIVE
        x_birth, P_birth = outcome.x_birth, outcome.P_birth
        if birth_gamma is not None and new.N and len(x_birth):
            free = ~birth_gated(x_birth, P_birth, new.x, new.P, birth_gamma,
                                self.birth_gate_max_m)
            x_birth, P_birth = x_birth[free], P_birth[free]
        return new.append_new(x_birth, P_birth, outcome.t, status=born)

    def kernel(self) -> KernelSpec | None:
        """``confirm_hits, confirm_window, max_misses``, ``max_coast_s`` and the birth
        gate's threshold (0: none) and cap (0: none); with ``reidentify_probability``
        its 4-dof threshold, the speed floor, ``report_coast_s``, the manoeuvre's
        acceleration and the static objects' distance (0: none), its choice as the
        fourth int (:func:`reidentified`, compiled), ``confirm_gate`` as the fifth and its
        speed (0: any) as the ninth float, ``min_hit_probability`` as the tenth (read with
        PDA: with a hard association every updated track counts a hit)."""
        if not unchanged_verbs(self, MOfNManagement, ("manage",)):
            return None
        gamma = (0.0 if self.birth_gate_probability is None
                 else chi2_threshold(self.birth_gate_probability, 2))
        reid = self.reidentify_probability is not None
        return KernelSpec(kernels.MANAGER_M_OF_N,
                          ints=(self.confirm_hits, self.confirm_window, self.max_misses,
                                (kernels.REID_LIKELIEST if self.reidentify_choice == "likeliest"
                                 else kernels.REID_UNIQUE) if reid else kernels.REID_OFF,
                                int(self.confirm_gate)),
                          floats=(self.max_coast_s, gamma, self.birth_gate_max_m or 0.0,
                                  chi2_threshold(self.reidentify_probability, 4) if reid
                                  else 0.0, self.reidentify_min_speed_mps,
                                  self.report_coast_s or 0.0, self.reidentify_accel_mps2,
                                  self.reidentify_static_max_m or 0.0,
                                  self.confirm_gate_max_speed_mps or 0.0,
                                  self.min_hit_probability))


def detected_within(last_hit_t: np.ndarray, t: float | np.ndarray,
                    report_coast_s: float | None) -> np.ndarray:
    """Whether each track's last detection ``last_hit_t`` is at most ``report_coast_s``
    before ``t`` (all True for None): the reporting rule of every manager and tracker
    with a ``report_coast_s`` (M-of-N, the TOMHT, the PMBM, the GM-PHD)."""
    if report_coast_s is None:
        return np.ones(np.shape(last_hit_t), dtype=bool)
    return np.asarray(t - last_hit_t <= report_coast_s)


def birth_gated(x_birth: np.ndarray, P_birth: np.ndarray, x: np.ndarray, P: np.ndarray,
                gamma: float, max_m: float | None) -> np.ndarray:
    """(B,) whether each birth ``x_birth[b]`` lies inside the position gate of some track
    (:func:`position_gated`)."""
    return np.asarray(position_gated(x_birth, P_birth, x, P, gamma, max_m).any(axis=1))


def position_gated(x_birth: np.ndarray, P_birth: np.ndarray, x: np.ndarray, P: np.ndarray,
                   gamma: float, max_m: float | None) -> np.ndarray:
    """(B, N) whether ``x_birth[b]`` lies inside the position gate of the track ``x[i]``:
    ``e^T (P_b + P_i)^-1 e <= gamma`` on the ego-plane position ``e = p_b - p_i`` (state
    rows 0 and 1), and ``|e| <= max_m`` when given. The 2 x 2 inverse in closed form, as
    the compiled cycle computes it."""
    e = x_birth[:, None, :2] - x[None, :, :2]
    near = position_d2(e, P_birth[:, None, :2, :2] + P[None, :, :2, :2]) <= gamma
    if max_m is not None:
        near &= (e ** 2).sum(axis=2) <= max_m * max_m
    return np.asarray(near)


def position_d2(e: np.ndarray, S: np.ndarray) -> np.ndarray:
    """``e^T S^-1 e`` of position differences ``e`` (..., 2) and their symmetric
    covariances ``S`` (..., 2, 2), the 2 x 2 inverse in closed form."""
    a, b, c = S[..., 0, 0], S[..., 0, 1], S[..., 1, 1]
    return np.asarray((c * e[..., 0] ** 2 - 2.0 * b * e[..., 0] * e[..., 1]
                       + a * e[..., 1] ** 2) / (a * c - b * b))


def reidentified(tracks: TrackTable, new: np.ndarray, lost: np.ndarray, gamma: float,
                 min_speed_mps: float, t: float = 0.0, accel_mps2: float = 0.0,
                 choice: str = "unique", static_max_m: float | None = None) -> TrackTable:
    """``tracks`` after each track of ``new`` (N,) took the identity of its lost track:
    among the tracks of ``lost`` (N,) whose last hit precedes its birth, both moving at
    ``min_speed_mps`` or more (``|(vx, vy)|``, state rows 2 and 3), within the gate
    ``d^2 = y^T S^-1 y <= gamma`` on ``x, y, vx, vy`` (rows 0-3, ``S = P_new +
    P_lost``): with ``choice="unique"`` the one in the gate when it is the only one and
    the new track is the only one for it; with ``choice="likeliest"`` the one of least
    ``d^2 + ln det S`` in the gate (the largest Gaussian likelihood) when the new track is
    also, among the new tracks in its gate, the one of least cost for it (ties to the
    lower row). With ``accel_mps2`` (``a``) the
    lost track's covariance gains that of an unknown constant acceleration of standard
    deviation ``a`` per axis over ``tau = t - last_hit_t``: ``a^2 tau^4 / 4`` on each
    position, ``a^2 tau^2`` on each velocity, ``a^2 tau^3 / 2`` between them. The lost
    track is removed; the new track keeps its state and takes the lost one's
    ``track_id`` and ``born_t``.

    With ``static_max_m``, also each new track slower than ``min_speed_mps``: among the
    lost tracks whose last hit precedes its birth and not taken above, slower too, or
    with a model (``mode_x``) slower, the one of least distance ``|p_new - p_lost|``
    (``p_lost`` the mixture's position when it is slow, else that of its slow model, the
    nearer of them) within ``static_max_m``, when the new track is also the nearest slow
    new track for it (ties to the lower row)."""
    na, lb = reidentified_pairs(tracks, new, lost, gamma, min_speed_mps, t, accel_mps2,
                                choice, static_max_m)
    if not na.size:
        return tracks
    track_id, born_t = tracks.track_id.copy(), tracks.born_t.copy()
    track_id[na], born_t[na] = tracks.track_id[lb], tracks.born_t[lb]
    drop = np.zeros(tracks.N, dtype=bool)
    drop[lb] = True
    return replace(tracks, track_id=track_id, born_t=born_t).take(~drop)


def reidentified_pairs(tracks: TrackTable, new: np.ndarray, lost: np.ndarray, gamma: float,
                       min_speed_mps: float, t: float = 0.0, accel_mps2: float = 0.0,
                       choice: str = "unique", static_max_m: float | None = None
                       ) -> tuple[np.ndarray, np.ndarray]:
    """The rows ``(new_row, lost_row)`` (K,) each of which :func:`reidentified` pairs:
    the new track takes the lost one's identity (the same arguments)."""
    speed = np.hypot(tracks.x[:, 2], tracks.x[:, 3])
    moving = speed >= min_speed_mps
    ni = np.flatnonzero(new & moving)
    li = np.flatnonzero(lost & moving & ~new)
    a, b = _moving_pairs(tracks, ni, li, gamma, t, accel_mps2, choice)
    new_rows, lost_rows = [ni[a]], [li[b]]
    if static_max_m is not None:
        taken = np.zeros(tracks.N, dtype=bool)
        taken[li[b]] = True
        sa, sb = _static_pairs(tracks, new & ~moving, lost & ~new & ~taken, min_speed_mps,
                               static_max_m)
        new_rows.append(sa)
        lost_rows.append(sb)
    return np.concatenate(new_rows), np.concatenate(lost_rows)


def _static_pairs(tracks: TrackTable, new: np.ndarray, lost: np.ndarray,
                  min_speed_mps: float, max_m: float) -> tuple[np.ndarray, np.ndarray]:
    """The rows ``(new, lost)`` of :func:`reidentified`'s static pairs (``new``, ``lost``:
    the candidate masks, speeds not yet checked)."""
    pos = tracks.x[:, None, :2]                                       # (N, 1, 2)
    slow = np.hypot(tracks.x[:, None, 2], tracks.x[:, None, 3]) < min_speed_mps
    if tracks.mode_x is not None and tracks.mode_x.shape[1]:
        pos = np.concatenate([pos, tracks.mode_x[:, :, :2]], axis=1)
        slow = np.concatenate([slow, np.hypot(tracks.mode_x[:, :, 2],
                                              tracks.mode_x[:, :, 3]) < min_speed_mps], axis=1)
    ni = np.flatnonzero(new & slow[:, 0])
    li = np.flatnonzero(lost & slow.any(axis=1))
    if not ni.size or not li.size:
        return np.zeros(0, np.int64), np.zeros(0, np.int64)
    d = np.linalg.norm(tracks.x[ni, None, None, :2] - pos[None, li], axis=3)   # (a, b, k)
    d = np.where(slow[None, li], d, np.inf).min(axis=2)
    ok = (d <= max_m) & (tracks.last_hit_t[None, li] < tracks.born_t[ni, None])
    a, b = np.nonzero(_mutually_least(ok, d))
    return ni[a], li[b]


def _moving_pairs(tracks: TrackTable, ni: np.ndarray, li: np.ndarray, gamma: float,
                  t: float, accel_mps2: float, choice: str) -> tuple[np.ndarray, np.ndarray]:
    """The pairs ``(a, b)`` (into ``ni``, ``li``) of :func:`reidentified`'s moving
    tracks."""
    if not ni.size or not li.size:
        return np.zeros(0, np.int64), np.zeros(0, np.int64)
    y = tracks.x[ni, None, :4] - tracks.x[None, li, :4]                  # (a, b, 4)
    S = tracks.P[ni, None, :4, :4] + tracks.P[None, li, :4, :4]
    if accel_mps2 > 0:      # per lost track b, over its gap tau (as the compiled cycle)
        tau = t - tracks.last_hit_t[li]
        q2 = (accel_mps2 * tau) ** 2                                          # a^2 tau^2
        for c in (0, 1):
            S[:, :, c, c] += 0.25 * q2 * tau * tau
            S[:, :, c + 2, c + 2] += q2
            S[:, :, c, c + 2] += 0.5 * q2 * tau
            S[:, :, c + 2, c] += 0.5 * q2 * tau
    d2 = np.einsum("abi,abi->ab", y, np.linalg.solve(S, y[..., None])[..., 0])
    ok = (d2 <= gamma) & (tracks.last_hit_t[None, li] < tracks.born_t[ni, None])
    if choice == "unique":
        pick = ok & (ok.sum(axis=1, keepdims=True) == 1) & (ok.sum(axis=0, keepdims=True) == 1)
    else:
        pick = _mutually_least(ok, d2 + np.linalg.slogdet(S)[1])
    a, b = np.nonzero(pick)
    return a, b


def _mutually_least(ok: np.ndarray, cost: np.ndarray) -> np.ndarray:
    """(a, b) the pairs of ``ok`` whose ``cost`` is the least of its row and of its column
    among the pairs of ``ok`` (ties to the lower index), as the compiled cycle's
    ``_take_identities`` picks them."""
    cost = np.where(ok, cost, np.inf)
    rows = np.arange(cost.shape[0])[:, None]
    return np.asarray(ok & (np.arange(cost.shape[1])[None, :] == cost.argmin(axis=1)[:, None])
                      & (rows == cost.argmin(axis=0)[None, :]))
