"""Track-oriented multiple hypothesis tracking (TOMHT).

Blackman, "Multiple hypothesis tracking for multiple target tracking", IEEE AES
Magazine 19(1), 2004; Blackman & Popoli, *Design and Analysis of Modern Tracking
Systems*, Artech House 1999, ch. 16; Reid, "An algorithm for tracking multiple targets",
IEEE Trans. AC 24(6), 1979 (the hypothesis-oriented original). Every track keeps a tree
of *track hypotheses*; its leaves are stacked in one track table with their
log-likelihood-ratio *score* ``L`` (the hypothesis "this is a target" against "these
are false alarms"), with ``beta_FA`` the false-alarm density (``clutter_density``) and
``beta_NT`` the new-target density per unit measurement volume and frame:

- a new track from detection ``z``: ``L = log(p_D beta_NT / beta_FA)``;
- a miss: ``dL = log(1 - p_D)`` (``p_D = 0`` outside the sensor's coverage);
- a detection: ``dL = log(p_D N(z; eta, S) / beta_FA)``.

A *global hypothesis* takes at most one leaf per track, no two sharing a detection; its
score is the sum of its leaves' scores (its probability is proportional to ``exp`` of
it). Each frame, each global hypothesis spawns its ``ceil(N_h p)`` best assignments by
Murty's algorithm, cluster by cluster (:func:`~trackfw.rfs.pmbm.expand_hypotheses`, the
PMBM's machinery; Williams 2015 derives the TOMHT's hypothesis structure as the PMBM's
multi-Bernoulli mixture). Then:

- **N-scan pruning**: the decisions older than ``n_scan`` frames are those of the best
  global hypothesis: every global hypothesis whose tracks disagree with it about their
  ancestor ``n_scan`` frames back is dropped (the branches of every tree are cut back
  to the best one's);
- **deletion** of a leaf (the track does not exist in the hypotheses using it) when its
  score falls ``delete_score_drop`` below the best its line reached (Blackman's score
  drop; a new track's line starts at its initial score) or after ``max_coast_s``
  without a detection;
- **confirmation**: a leaf whose score reaches ``confirm_score`` is confirmed, and so are
  its descendants (the sequential probability ratio test, Blackman & Popoli sec. 6.2);
- the global hypotheses below ``hypothesis_threshold`` or beyond ``max_hypotheses`` are
  dropped, equal ones merged.

The output is the confirmed leaves of the best global hypothesis, with their track ids
(with ``report_coast_s``: those detected within it).

Optional, each off by default (``tracker=mht_best`` turns them on, with tracker=best's
models; docs/association.md):

- the motion model may be an interacting multiple model: each leaf carries its modes
  (the Tracker's IMM prediction and correction) and a detection's score uses the IMM's
  likelihood ``sum_j mu_j N(z; eta_j, S_j)``; sensors may have error states
  (``sensors.<key>.error``), which each leaf carries as a Tracker's track does;
- **birth gate** (``birth_gate_probability``, ``birth_gate_max_m``): a detection inside
  the position gate of a confirmed leaf starts no track (a false alarm if no track
  takes it);
- **duplicate deletion** (``duplicate_gate_probability``): of two confirmed leaves of
  different tracks inside a 4-dof gate of each other, the younger track's is deleted
  (:func:`duplicated`);
- **re-identification** (``reidentify_probability``): a track of the best hypothesis
  confirmed in this frame takes the identity of a lost one (tracker=best's rule,
  :func:`~trackfw.management.m_of_n.reidentified_pairs`);
- **tentative deletion** (``tentative_max_coast_s``): a track never confirmed is deleted
  after this long without a detection. Without it, a tentative track whose state leaves
  the sensors' coverage (``p_D = 0``: its score stops falling) lives ``max_coast_s``,
  its covariance growing: on a seed-1 bend drive of tracker=mht_best 17 tentative tracks
  a frame, 12 of them a second or more without a detection, position variances up to
  2e7 m^2, each gating detections far from it.

``p_D`` and ``beta_FA`` may differ by sensor (``sensor_detection_probability``,
``sensor_clutter_density``; :class:`~trackfw.rfs.base.DeferredDecisionTracker`).
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from functools import partial
from typing import ClassVar

import numpy as np
from numpy.typing import NDArray
from pydantic import Field, model_validator
from scipy.special import logsumexp

from trackfw.association import Association
from trackfw.errors import ConfigError
from trackfw.frames import SensorFrame
from trackfw.gating.chi2 import chi2_threshold
from trackfw.kalman import Array
from trackfw.management.m_of_n import (
    birth_gated,
    detected_within,
    position_d2,
    reidentified_pairs,
)
from trackfw.motion import PredictedMeasurement
from trackfw.rfs.base import DeferredDecisionTracker
from trackfw.rfs.pmbm import expand_hypotheses, gains, innovations, reduce_hypotheses
from trackfw.tracker import TrackerState
from trackfw.tracks import CONFIRMED, TENTATIVE, TrackTable


@dataclass(frozen=True)
class MHTState(TrackerState):
    """The hypothesis trees. ``tracks`` holds the reported tracks.

    Attributes
    ----------
    leaves : TrackTable
        The leaves of every track's tree, stacked (``H`` rows; ``track_id``: their
        track's id; ``status`` confirmed or tentative).
    score, max_score : (H,)
        Each leaf's score ``L`` and the largest score along its line.
    ancestry : (H, n_scan + 1) int64
        ``ancestry[h, s]``: the node id of leaf ``h``'s ancestor ``s`` frames back (column
        0 the leaf itself), -1 before its track began.
    track_ids, A, log_w
        The tracks' ids (the columns of ``A``), the global hypotheses ``A[a, i]`` (the leaf
        of track ``i`` in hypothesis ``a``, -1: absent) and their normalised log
        probabilities, the best first.
    next_node : int
        The next node id.
    """

    leaves: TrackTable | None = None
    score: Array = field(default_factory=lambda: np.zeros(0))
    max_score: Array = field(default_factory=lambda: np.zeros(0))
    ancestry: NDArray[np.int64] = field(default_factory=lambda: np.zeros((0, 1), np.int64))
    track_ids: NDArray[np.int64] = field(default_factory=lambda: np.zeros(0, np.int64))
    A: NDArray[np.intp] = field(default_factory=lambda: np.zeros((1, 0), np.intp))
    log_w: Array = field(default_factory=lambda: np.zeros(1))
    next_node: int = 0


def n_scan_consistent(A: NDArray[np.intp], ancestry: NDArray[np.int64],
                      best: int) -> NDArray[np.bool_]:
    """(G,) whether each global hypothesis agrees with hypothesis ``best`` about every
    track's ancestor ``n_scan`` frames back (the last column of ``ancestry``): a track of
    ``best`` with such an ancestor must exist, with that ancestor, in the hypothesis."""
    if A.shape[1] == 0:
        return np.ones(A.shape[0], dtype=bool)
    old = np.where(A >= 0, ancestry[np.maximum(A, 0), -1], -1)         # (G, n_T)
    anchor = old[best]
    committed = anchor >= 0
    return np.asarray(((old[:, committed] == anchor[committed][None, :])).all(axis=1))


class TrackOrientedMHT(DeferredDecisionTracker):
    """Track-oriented MHT (Blackman 2004) as a tracker (``tracker=mht``; docs/association.md).

    Parameters (besides ``p_D`` and ``clutter_density`` ``beta_FA``):
    ``new_target_density`` ``beta_NT``, ``gate_probability``, ``n_scan``,
    ``max_hypotheses`` ``N_h``, ``hypothesis_threshold``, ``confirm_score``,
    ``delete_score_drop`` and ``max_coast_s`` (see
    :mod:`trackfw.rfs.mht`).
    """

    new_target_density: float = Field(default=1.0e-6, gt=0.0, description="new targets "
                                      "per unit volume of measurement space per frame")
    gate_probability: float = Field(default=0.999, gt=0.0, lt=1.0)
    n_scan: int = Field(default=25, ge=0)
    max_hypotheses: int = Field(default=50, ge=1)
    hypothesis_threshold: float = Field(default=1.0e-3, ge=0.0, lt=1.0)
    confirm_score: float = Field(default=6.9, description="score at which a track is "
                                 "confirmed: log((1 - beta) / alpha), 6.9 for alpha 1e-3")
    delete_score_drop: float = Field(default=14.0, gt=0.0, description="a track whose score "
                                     "falls this far below its best is deleted")
    max_coast_s: float = Field(default=1.0, gt=0.0, description="a track without a "
                               "detection for longer is deleted, s")
    tentative_max_coast_s: float | None = Field(
        default=None, gt=0.0, description="a tentative track (never confirmed) without a "
        "detection for longer is deleted, s, inside coverage or not; None: max_coast_s")
    report_coast_s: float | None = Field(default=None, gt=0.0, description="output a "
                                         "confirmed track only within this long of its "
                                         "last detection, s; None: every confirmed track")

    birth_gate_probability: float | None = Field(
        default=None, gt=0.0, lt=1.0, description="a detection inside this chi-square "
        "position gate of a confirmed track hypothesis starts no track (a false alarm "
        "when no track takes it); None: every detection may")
    birth_gate_max_m: float | None = Field(default=None, gt=0.0, description="... and "
                                           "at most this far from it, m")

    duplicate_gate_probability: float | None = Field(
        default=None, gt=0.0, lt=1.0, description="of two confirmed track hypotheses of "
        "different tracks inside this chi-square gate of each other on x, y, vx, vy, the "
        "younger track's is deleted; None: no such deletion")

    reidentify_probability: float | None = Field(
        default=None, gt=0.0, lt=1.0, description="a track confirmed in this frame takes "
        "the identity of a lost track (confirmed, not output for report_coast_s) inside "
        "this 4-dof chi-square gate of it (tracker=best's re-identification); None: none")
    reidentify_min_speed_mps: float = Field(default=3.0, ge=0.0, description="... both "
                                            "moving at least this fast, m/s")
    reidentify_accel_mps2: float = Field(default=0.0, ge=0.0, description="... the lost "
                                         "track's covariance grown by this unknown "
                                         "acceleration over its gap, m/s^2 per axis")

    @model_validator(mode="after")
    def _check_reidentify(self) -> TrackOrientedMHT:
        if self.reidentify_probability is not None and self.report_coast_s is None:
            raise ValueError("reidentify_probability needs report_coast_s (a lost track is "
                             "one not output for that long)")
        return self

    #: a track hypothesis may carry an interacting multiple model's modes
    multiple_models: ClassVar[bool] = True
    #: ... and the sensors' error states
    error_states: ClassVar[bool] = True

    def initial_state(self) -> MHTState:
        empty = self.filter_motion.initial_tracks()
        return MHTState(tracks=empty, leaves=empty,
                        ancestry=np.zeros((0, self.n_scan + 1), np.int64))

    def update(self, state: TrackerState, frame: SensorFrame) -> MHTState:
        """One TOMHT cycle: prediction, the children of every leaf, the k best
        assignments of every global hypothesis, N-scan pruning, deletion, confirmation
        (:mod:`trackfw.rfs.mht`)."""
        if not isinstance(state, MHTState) or state.leaves is None:
            raise ConfigError(f"{type(self).__name__}.update needs the state its "
                              f"initial_state() returns, got {type(state).__name__}")
        sensor, dt = self._frame_dt(state, frame)
        leaves = state.leaves
        if leaves.N:
            leaves = self._predict(leaves, sensor, frame, dt)
        z, M = frame.z, frame.M
        T, c = self.sensor_map(frame.speed_mps, frame.yaw_rate_rps)
        errors = self._frame_errors(self.sensor_key(frame.sensor, frame.kind), frame)
        measure = partial(self._measurement, sensor, T, c, frame.measures, errors=errors)
        pred = measure(leaves.x, leaves.P)

        # the children of every leaf and their score increments
        y, logq, d2 = innovations(z, pred)
        if leaves.mode_prob is not None and leaves.N and M:
            logq = _mixture_log_likelihood(leaves, measure, z)
        gated = d2 < chi2_threshold(self.gate_probability, z.shape[1])
        pD = self.p_D(leaves.x, frame)
        log_fa = np.log(self.frame_clutter_density(frame))
        with np.errstate(divide="ignore"):
            dL_miss = np.log1p(-pD)
            dL_det = np.where(gated, np.log(pD)[:, None] + logq - log_fa, -np.inf)
        gated &= np.isfinite(dL_det)
        L_new = np.full(M, np.log(self.frame_detection_probability(frame) * self.new_target_density)
                        - log_fa)
        x_b, P_b = self._births(sensor, z, frame, errors)
        no_birth = self._birth_gated(x_b, P_b, leaves)
        L_new[no_birth] = 0.0          # a false alarm when no track takes it
        pair_h, pair_j = np.nonzero(gated)
        n_pairs = pair_h.size
        pair_of = np.full(gated.shape, -1, dtype=np.intp)
        pair_of[pair_h, pair_j] = np.arange(n_pairs)
        A, _, _ = expand_hypotheses(state.A, state.log_w, self.max_hypotheses, gated,
                                    dL_miss, dL_det, L_new, pair_of)

        det_rows = leaves.take(pair_h)
        if leaves.mode_prob is not None:    # every model corrected, its probabilities too
            det_rows, x_det, P_det = self.filter_motion.correct_tracks(
                det_rows, Association(np.arange(n_pairs, dtype=np.intp), pair_j), z, pred,
                measure)
        else:
            K, P_upd = gains(pred, leaves.x, leaves.P)
            x_det = leaves.x[pair_h] + np.einsum("pnm,pm->pn", K[pair_h], y[pair_h, pair_j])
            P_det = P_upd[pair_h]
        detected = replace(
            det_rows.with_state(x_det, P_det),
            hits=det_rows.hits + 1, misses=np.zeros(n_pairs, np.int64),
            history=(det_rows.history << 1) | 1, last_hit_t=np.full(n_pairs, frame.t))
        missed = replace(leaves, misses=leaves.misses + 1, history=leaves.history << 1)
        born = leaves.take(np.zeros(0, np.intp)).append_new(x_b, P_b, frame.t,
                                                            status=TENTATIVE)
        children = TrackTable.concatenate([missed, detected, born])
        score = np.concatenate([state.score + dL_miss,
                                state.score[pair_h] + dL_det[pair_h, pair_j], L_new])
        max_score = np.maximum(np.concatenate([state.max_score, state.max_score[pair_h],
                                               np.full(M, -np.inf)]), score)
        parent_anc = np.concatenate([state.ancestry, state.ancestry[pair_h],
                                     np.full((M, self.n_scan + 1), -1, np.int64)])
        n_child = children.N
        nodes = state.next_node + np.arange(n_child, dtype=np.int64)
        ancestry = np.concatenate([nodes[:, None], parent_anc[:, :-1]], axis=1)
        was_confirmed = children.status == CONFIRMED        # the parent's status
        status = np.where(was_confirmed | (score >= self.confirm_score),
                          CONFIRMED, TENTATIVE).astype(np.int8)
        children = replace(children, status=status)
        ids = np.concatenate([state.track_ids, born.track_id])

        # deletion, the global hypotheses' scores, N-scan pruning, reduction
        dead = (score < max_score - self.delete_score_drop) | (
            frame.t - children.last_hit_t > self.max_coast_s)
        if self.tentative_max_coast_s is not None:
            dead |= (status != CONFIRMED) & (
                frame.t - children.last_hit_t > self.tentative_max_coast_s)
        dead[n_child - M:] |= no_birth
        if self.duplicate_gate_probability is not None:
            dead |= duplicated(children, ~dead & (status == CONFIRMED),
                               chi2_threshold(self.duplicate_gate_probability, 4), A)
        A = np.where((A >= 0) & ~dead[np.maximum(A, 0)], A, -1)
        log_w = np.where(A >= 0, score[np.maximum(A, 0)], 0.0).sum(axis=1)
        if self.n_scan and A.shape[0] > 1:
            A = A[n_scan_consistent(A, ancestry, int(np.argmax(log_w)))]
            log_w = np.where(A >= 0, score[np.maximum(A, 0)], 0.0).sum(axis=1)
        if self.reidentify_probability is not None and A.shape[0]:
            A, ids, children = self._reidentify(A, A[int(np.argmax(log_w))], ids, children,
                                                was_confirmed, frame.t)
        A, log_w, rows, ids, _ = reduce_hypotheses(
            A, log_w, np.ones(n_child, dtype=bool), ids, np.zeros((A.shape[0], 0), bool),
            self.hypothesis_threshold, self.max_hypotheses, merge="max")
        new = MHTState(tracks=children.take(np.zeros(0, np.intp)), t=frame.t,
                       leaves=children.take(rows), score=score[rows],
                       max_score=max_score[rows], ancestry=ancestry[rows], track_ids=ids,
                       A=A, log_w=log_w, next_node=state.next_node + n_child)
        return replace(new, tracks=self.estimate(new))

    def _birth_gated(self, x_b: Array, P_b: Array, leaves: TrackTable) -> NDArray[np.bool_]:
        """(M,) whether each detection's birth lies inside the position gate
        (:func:`~trackfw.management.m_of_n.birth_gated`, MOfNManagement's) of a
        confirmed leaf."""
        conf = leaves.status == CONFIRMED
        if self.birth_gate_probability is None or not conf.any():
            return np.zeros(x_b.shape[0], dtype=bool)
        return birth_gated(x_b, P_b, leaves.x[conf], leaves.P[conf],
                           chi2_threshold(self.birth_gate_probability, 2),
                           self.birth_gate_max_m)

    def _reidentify(self, A: NDArray[np.intp], best: NDArray[np.intp], ids: NDArray[np.int64],
                    children: TrackTable, was_confirmed: NDArray[np.bool_], t: float
                    ) -> tuple[NDArray[np.intp], NDArray[np.int64], TrackTable]:
        """A track of the best global hypothesis ``best`` confirmed in this frame takes
        the identity of a lost one of it (confirmed, no detection for more than
        ``report_coast_s``) by :func:`~trackfw.management.m_of_n.reidentified_pairs`
        (tracker=best's rule); the lost track leaves every hypothesis."""
        assert self.reidentify_probability is not None and self.report_coast_s is not None
        cols = np.flatnonzero(best >= 0)
        rows = best[cols]
        table = children.take(rows)
        confirmed = table.status == CONFIRMED
        new = confirmed & ~was_confirmed[rows]
        lost = confirmed & ~new & (t - table.last_hit_t > self.report_coast_s)
        na, lb = reidentified_pairs(table, new, lost,
                                    chi2_threshold(self.reidentify_probability, 4),
                                    self.reidentify_min_speed_mps, t,
                                    self.reidentify_accel_mps2)
        if not na.size:
            return A, ids, children
        A, ids = A.copy(), ids.copy()
        track_id, born_t = children.track_id.copy(), children.born_t.copy()
        for c_new, c_lost, r_lost in zip(cols[na], cols[lb], rows[lb], strict=True):
            mine = track_id == ids[c_new]
            track_id[mine], born_t[mine] = ids[c_lost], children.born_t[r_lost]
            ids[c_new] = ids[c_lost]
            A[:, c_lost] = -1
        return A, ids, replace(children, track_id=track_id, born_t=born_t)

    def estimate(self, state: MHTState) -> TrackTable:
        """The confirmed leaves of the best global hypothesis."""
        assert state.leaves is not None
        if state.A.shape[0] == 0 or state.A.shape[1] == 0:
            return state.leaves.take(np.zeros(0, np.intp))
        rows = state.A[0][state.A[0] >= 0]
        shown = state.leaves.status[rows] == CONFIRMED
        if state.t is not None:
            shown &= detected_within(state.leaves.last_hit_t[rows], state.t,
                                     self.report_coast_s)
        rows = rows[shown]
        return state.leaves.take(np.sort(rows))


def duplicated(leaves: TrackTable, candidate: NDArray[np.bool_], gamma: float,
               A: NDArray[np.intp] | None = None) -> NDArray[np.bool_]:
    """(H,) the leaves that duplicate an older track's: among the ``candidate`` leaves,
    those within ``d^2 = e^T (P_a + P_b)^-1 e <= gamma`` on ``x, y, vx, vy`` (state rows
    0-3) of a leaf of another track born earlier (ties: the lower track id is older)
    and, with the global hypotheses ``A`` (G, n_T) over these leaves, in one hypothesis
    with it: two tracks of different hypotheses on one object are alternatives, not
    duplicates (deleting one of them could leave its hypothesis without the object; on
    the seed-1 drives GOSPA 2.267 -> 2.251 on the highway, 1.888 -> 1.870 on the bend).

    A long-coasting track's wide covariance takes in a new track on its object: the new
    one goes and the old identity stays, and the birth gate then gives the object's
    detections to the old track. Measured on two seed-1 bend drives: limiting the gate to
    2 or 4 m raised the identity switches from 7.6 to 46 or 23 a minute, and so did
    sparing the new tracks not detected within report_coast_s (22 a minute: in one run
    the static objects' tracks changed ids every frame for 0.4 s). It also deletes a
    coasting track near an older coasting one that is not its object."""
    out = np.zeros(leaves.N, dtype=bool)
    idx = np.flatnonzero(candidate)
    if idx.size < 2:
        return out
    a, b = np.triu_indices(idx.size, k=1)
    a, b = idx[a], idx[b]
    other = leaves.track_id[a] != leaves.track_id[b]
    a, b = a[other], b[other]
    if not a.size:
        return out
    # the position part first (closed form): the 4-dof d^2 is at least its 2-dof
    # marginal's, so a pair outside the gate on x, y is outside it on x, y, vx, vy
    near = position_d2(leaves.x[a, :2] - leaves.x[b, :2],
                       leaves.P[a, :2, :2] + leaves.P[b, :2, :2]) <= gamma
    a, b = a[near], b[near]
    if A is not None and a.size:     # only two tracks of one global hypothesis
        g, _ = np.nonzero(A >= 0)
        member = np.zeros((leaves.N, A.shape[0]), dtype=bool)
        member[A[A >= 0], g] = True
        together = (member[a] & member[b]).any(axis=1)
        a, b = a[together], b[together]
    if not a.size:
        return out
    e = leaves.x[a, :4] - leaves.x[b, :4]
    S = leaves.P[a, :4, :4] + leaves.P[b, :4, :4]
    d2 = np.einsum("ki,ki->k", e, np.linalg.solve(S, e[:, :, None])[:, :, 0])
    a, b = a[d2 <= gamma], b[d2 <= gamma]
    b_younger = (leaves.born_t[b] > leaves.born_t[a]) | (
        (leaves.born_t[b] == leaves.born_t[a]) & (leaves.track_id[b] > leaves.track_id[a]))
    out[np.where(b_younger, b, a)] = True
    return out


def _mixture_log_likelihood(leaves: TrackTable,
                            measure: partial[PredictedMeasurement], z: Array) -> Array:
    """(H, M) ``log sum_j mu_j N(z; eta_j, S_j)`` of every detection under each leaf's
    modes (``mu``: the predicted model probabilities): an IMM track's likelihood."""
    assert leaves.mode_x is not None and leaves.mode_P is not None
    assert leaves.mode_prob is not None
    H, r, n = leaves.mode_x.shape
    pm = measure(leaves.mode_x.reshape(H * r, n), leaves.mode_P.reshape(H * r, n, n))
    _, logq_m, _ = innovations(z, pm)                                  # (H r, M)
    with np.errstate(divide="ignore"):
        log_mu = np.log(leaves.mode_prob)
    return np.asarray(logsumexp(logq_m.reshape(H, r, -1) + log_mu[:, :, None], axis=1))
