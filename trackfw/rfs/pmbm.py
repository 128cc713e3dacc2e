"""The track-oriented Poisson multi-Bernoulli mixture (PMBM) filter.

Williams, "Marginal multi-Bernoulli filters: RFS derivation of MHT, JIPDA and
association-based MeMBer", IEEE Trans. AES 51(3), 2015; Garcia-Fernandez, Williams,
Granstrom & Svensson, "Poisson multi-Bernoulli mixture filter: direct derivation and
implementation", IEEE Trans. AES 54(4), 2018 (sec. IV, the track-oriented form used
here). The multi-object density is a Poisson point process (PPP) for the objects never
detected, with the Gaussian-mixture intensity ``D_u``, times a mixture over global
hypotheses ``a`` of multi-Bernoulli densities for the detected ones:

- a *track* starts at a detection and has *single-target hypotheses* (STH) ``h``: a
  Bernoulli with existence ``r^h`` and a Gaussian density ``N(x; x^h, P^h)``;
- a *global hypothesis* picks one STH of each track (or none: the track does not exist
  in it) and has the weight ``w^a``; here ``A[a, i]`` is the STH row of track ``i``.

One cycle per sensor frame:

1. prediction: ``r = p_S r``, ``D_u = p_S D_u``, every Gaussian by the motion model and
   the ego stage;
2. update of each STH ``h`` (eq. 31-34 of Garcia-Fernandez et al.): the missed child
   ``r (1 - p_D) / (1 - r p_D)`` with the weight factor ``l_0 = 1 - r p_D``, and for
   each gated detection ``z_j`` the detected child ``r = 1``, Kalman updated, with
   ``l_j = r p_D N(z_j; eta^h, S^h)``;
3. a new track per detection (eq. 35-38): ``e_j = p_D sum_u w_u N(z_j; eta_u, S_u)``,
   existence ``e_j / (e_j + lambda_c)``, the moment-matched mixture of the updated PPP
   components, weight factor ``e_j + lambda_c``; the PPP keeps ``(1 - p_D) D_u``;
4. data association: for each global hypothesis ``a``, the ``ceil(N_h w^a)`` best
   assignments of the detections to its tracks or to new tracks (Murty's algorithm,
   :func:`~trackfw.association.jpda.murty_k_best`, cluster by cluster of the gates, the
   clusters' k-best lists combined by :func:`k_best_sums`); the new weight is ``w^a``
   times the product of the chosen factors;
5. pruning: global hypotheses below ``hypothesis_threshold`` or beyond
   ``max_hypotheses``, Bernoullis below ``existence_threshold`` (set to "does not
   exist"), duplicated global hypotheses merged, tracks that exist in none dropped;
6. births into the PPP (adaptive, :class:`~trackfw.rfs.base.RandomFiniteSetTracker`:
   ``birth_weight`` times the probability that the detection is not an existing
   track's), PPP pruned and merged as the GM-PHD's (Vo & Ma 2006, Table II);
7. estimation (estimator 1 of Garcia-Fernandez et al.): the Bernoullis of the most
   likely global hypothesis with ``r > estimation_threshold`` (with ``report_coast_s``:
   those detected within it), reported with their track's id.
"""

from __future__ import annotations

import heapq
import math
from dataclasses import dataclass, field, replace

import numpy as np
from numpy.typing import NDArray
from pydantic import Field
from scipy.special import logsumexp
from scipy.stats import chi2

from trackfw import kalman
from trackfw.association.gnn import cluster_labels
from trackfw.association.jpda import murty_k_best
from trackfw.errors import ConfigError
from trackfw.frames import SensorFrame
from trackfw.kalman import Array
from trackfw.management.m_of_n import detected_within
from trackfw.motion import PredictedMeasurement
from trackfw.rfs.base import RandomFiniteSetTracker
from trackfw.rfs.gmphd import prune_and_merge
from trackfw.sensors import SensorModel
from trackfw.tracker import TrackerState
from trackfw.tracks import CONFIRMED, TENTATIVE, TrackTable


@dataclass(frozen=True)
class PMBMState(TrackerState):
    """The PMBM density. ``tracks`` holds the estimates (what is reported).

    Attributes
    ----------
    undetected : TrackTable
        The PPP's Gaussian components (``U`` rows), with weights ``w_u`` (U,).
    hypotheses : TrackTable
        The single-target hypotheses of every track, stacked (``H`` rows; ``track_id``:
        their track's id), with existence probabilities ``r`` (H,).
    track_ids : (n_T,) int64
        The tracks' ids, increasing: the columns of ``A``.
    A : (G, n_T) intp
        ``A[a, i]``: the row of ``hypotheses`` that track ``i`` takes in global
        hypothesis ``a``, -1 where the track does not exist in it.
    log_w : (G,)
        Normalised log weights of the global hypotheses.
    """

    undetected: TrackTable | None = None
    w_u: Array = field(default_factory=lambda: np.zeros(0))
    hypotheses: TrackTable | None = None
    r: Array = field(default_factory=lambda: np.zeros(0))
    track_ids: NDArray[np.int64] = field(default_factory=lambda: np.zeros(0, np.int64))
    A: NDArray[np.intp] = field(default_factory=lambda: np.zeros((1, 0), np.intp))
    log_w: Array = field(default_factory=lambda: np.zeros(1))


def innovations(z: Array, pred: PredictedMeasurement) -> tuple[Array, Array, Array]:
    """``y`` (J, M, m) of every detection against every predicted Gaussian, ``log N(y; 0,
    S)`` (J, M) and ``d2 = y^T S^-1 y`` (J, M), with ``S = Pzz + R``."""
    J, M, m = pred.z_pred.shape[0], z.shape[0], z.shape[1]
    y = kalman.wrap_angles(z[None, :, :] - pred.z_pred[:, None, :], pred.angular)
    if J == 0 or M == 0:
        return y, np.zeros((J, M)), np.zeros((J, M))
    L = np.asarray(np.linalg.cholesky(pred.Pzz + pred.R), np.float64)
    d2 = kalman.whitened_sq(y, L[:, None])
    half_log_det = np.log(np.diagonal(L, axis1=-2, axis2=-1)).sum(axis=-1)
    return y, -0.5 * d2 - half_log_det[:, None] - 0.5 * m * np.log(2.0 * np.pi), d2


def gains(pred: PredictedMeasurement, x: Array, P: Array) -> tuple[Array, Array]:
    """The Kalman gains ``K = Pxz S^-1`` (J, n, m) and updated covariances (J, n, n)."""
    S = pred.Pzz + pred.R
    K = np.asarray(np.linalg.solve(S, pred.Pxz.swapaxes(-1, -2)).swapaxes(-1, -2), np.float64)
    _, P_upd = kalman.gain_update(x, P, np.zeros((x.shape[0], S.shape[-1])), pred.Pzz,
                                  pred.Pxz, pred.R, pred.H)
    return K, P_upd


def k_best_sums(costs: list[Array], k: int) -> tuple[NDArray[np.intp], Array]:
    """The ``k`` smallest sums picking one entry of each sorted list ``costs[c]``.

    Returns the picks (k', C) and their sums (k',), smallest first (a heap over the
    index vectors, each popped vector pushing its successors; none for ``k < 1``).
    """
    C = len(costs)
    if k < 1:
        return np.zeros((0, C), dtype=np.intp), np.zeros(0)
    base = float(sum(c[0] for c in costs))
    # Only lists whose first step is among the k smallest (ties included) can leave their
    # first entry in the k best: a step larger than that has k + 1 sums below it (the
    # first pick and each of those k steps alone). The others stay at 0, which changes
    # no sum and no tie order (indices compare lexicographically, theirs are all 0).
    step = np.array([c[1] - c[0] if c.size > 1 else np.inf for c in costs])
    live = np.flatnonzero(np.isfinite(step))
    if live.size > k:
        live = live[step[live] <= np.partition(step[live], k - 1)[k - 1]]
    lists = [costs[c] for c in live.tolist()]
    L = len(lists)
    start = tuple([0] * L)
    heap = [(base, start)]
    seen = {start}
    picks: list[tuple[int, ...]] = []
    sums: list[float] = []
    while heap:
        total, idx = heapq.heappop(heap)
        picks.append(idx)
        sums.append(total)
        if len(picks) == k:
            break
        for c in range(L):
            if idx[c] + 1 < lists[c].size:
                nxt = idx[:c] + (idx[c] + 1,) + idx[c + 1:]
                if nxt not in seen:
                    seen.add(nxt)
                    heapq.heappush(heap, (total - float(lists[c][idx[c]])
                                          + float(lists[c][idx[c] + 1]), nxt))
    out = np.zeros((len(picks), C), dtype=np.intp)
    if L:
        out[:, live] = np.array(picks, dtype=np.intp).reshape(-1, L)
    return out, np.array(sums)


def k_best_assignments(n_t: int, M: int, ti: NDArray[np.intp], dj: NDArray[np.intp],
                       cost: Array, k: int) -> tuple[NDArray[np.intp], Array]:
    """The ``k`` cheapest assignments of ``M`` detections to ``n_t`` tracks or to new
    objects, over the gated pairs ``(ti, dj)`` with costs ``cost`` (a new object costs
    0; each track takes at most one detection).

    Clusters of the gated pairs are independent: each is ranked by Murty's algorithm on
    ``[cost | diag(0)]`` (a cluster of one pair has two assignments, in closed form) and
    the clusters' lists are combined by :func:`k_best_sums`.

    Returns
    -------
    assign : (k', M) intp
        The track of each detection, -1 for a new object.
    total : (k',)
        The assignments' costs, increasing.
    """
    if ti.size == 0:
        return np.full((1, M), -1, dtype=np.intp), np.zeros(1)
    label = cluster_labels(n_t, M, ti, dj)
    lists_assign, lists_cost, lists_dets = [], [], []
    by_label = np.argsort(label, kind="stable")       # each cluster's pairs in order
    _, first, size = np.unique(label[by_label], return_index=True, return_counts=True)
    for s0, n in zip(first.tolist(), size.tolist(), strict=True):
        sel = by_label[s0:s0 + n]
        if n == 1:      # the pair, or a new object: the cheaper first (the pair on a tie)
            p = int(sel[0])
            c_p = float(cost[p])
            pair_first = c_p <= 0.0          # (argsort puts a NaN last)
            opts = np.array([[int(ti[p])], [-1]] if pair_first else [[-1], [int(ti[p])]],
                            dtype=np.intp)[:k]
            lists_assign.append(opts)
            lists_cost.append(np.array([c_p, 0.0] if pair_first else [0.0, c_p])[:k])
            lists_dets.append(np.array([int(dj[p])], dtype=np.intp))
            continue
        ut, uti = np.unique(ti[sel], return_inverse=True)
        ud, udj = np.unique(dj[sel], return_inverse=True)
        nt, nd = ut.size, ud.size
        Cm = np.full((nd, nt + nd), np.inf)
        Cm[udj, uti] = cost[sel]
        Cm[np.arange(nd), nt + np.arange(nd)] = 0.0
        cols, cst = murty_k_best(Cm, k)
        lists_assign.append(np.where(cols < nt, ut[np.minimum(cols, nt - 1)], -1))
        lists_cost.append(cst)
        lists_dets.append(ud.astype(np.intp))
    picks, total = k_best_sums(lists_cost, k)
    assign = np.full((picks.shape[0], M), -1, dtype=np.intp)
    for c, (opts, dets) in enumerate(zip(lists_assign, lists_dets, strict=True)):
        assign[:, dets] = opts[picks[:, c]]
    return assign, total


def expand_hypotheses(A: NDArray[np.intp], log_w: Array, n_best: int, gated: NDArray[np.bool_],
                      l_miss: Array, l_det: Array, l_new: Array, pair_of: NDArray[np.intp],
                      ) -> tuple[NDArray[np.intp], Array, NDArray[np.bool_]]:
    """The global hypotheses after one frame's data association.

    Each global hypothesis ``a`` (row of ``A``, (G, n_T): the single-target hypothesis
    row of each track, -1 absent) spawns its ``ceil(n_best w^a)`` best assignments
    (:func:`k_best_assignments`) of the ``M`` detections to its tracks or to new tracks.
    ``l_miss`` (H,), ``l_det`` (H, M) and ``l_new`` (M,) are the log factors of a missed
    child, a detected child (gated pairs ``gated`` (H, M)) and a new track; ``pair_of``
    (H, M) numbers the gated pairs (-1 elsewhere).

    Returns
    -------
    A : (G', n_T + M) intp
        Rows into the stacked children: missed children ``0..H-1`` (the parent's row),
        detected children ``H + pair``, new tracks ``H + n_pairs + j``; -1 absent.
    log_w : (G',)
        ``log w^a`` plus the log factors of the assignment (not normalised).
    assigned : (G', M) bool
        Whether each detection went to an existing track.
    """
    H, M = gated.shape
    n_T, n_pairs = A.shape[1], int(np.count_nonzero(pair_of >= 0))
    new_A, new_log_w, new_assign = [], [], []
    for a in range(A.shape[0]):
        cols = np.flatnonzero(A[a] >= 0)
        h = A[a, cols]
        ti, dj = np.nonzero(gated[h])
        cost = -(l_det[h[ti], dj] - l_miss[h[ti]] - l_new[dj])
        k = max(1, math.ceil(n_best * math.exp(min(float(log_w[a]), 0.0))))
        assign, total = k_best_assignments(cols.size, M, ti.astype(np.intp),
                                           dj.astype(np.intp), cost, k)
        base = float(l_miss[h].sum() + l_new.sum())
        S = assign.shape[0]
        rows = np.full((S, n_T + M), -1, dtype=np.intp)
        rows[:, cols] = h                                  # missed children: rows 0..H-1
        on = assign >= 0
        s_det, det = np.nonzero(on)
        tr = assign[s_det, det]
        rows[s_det, cols[tr]] = H + pair_of[h[tr], det]    # detected children
        s_new, newborn = np.nonzero(~on)
        rows[s_new, n_T + newborn] = H + n_pairs + newborn  # new tracks
        new_A.append(rows)
        new_log_w.append(float(log_w[a]) + base - np.asarray(total, dtype=float))
        new_assign.append(on)
    if not new_A:
        return (np.zeros((0, n_T + M), dtype=np.intp), np.zeros(0),
                np.zeros((0, M), dtype=bool))
    return np.concatenate(new_A), np.concatenate(new_log_w), np.concatenate(new_assign)


def reduce_hypotheses(A: NDArray[np.intp], log_w: Array, alive: NDArray[np.bool_],
                      ids: NDArray[np.int64], extra: NDArray[np.bool_], threshold: float,
                      n_max: int, merge: str = "sum",
                      ) -> tuple[NDArray[np.intp], Array, NDArray[np.intp], NDArray[np.int64],
                                 NDArray[np.bool_]]:
    """Global hypotheses pruned and the rows they use re-indexed.

    The normalised weights below ``threshold`` and beyond the ``n_max`` heaviest are
    dropped (the best is always kept); rows not ``alive`` become "the track does not
    exist"; equal hypotheses are merged (``merge="sum"``: their weights added, as for
    probabilities; ``"max"``: the best kept); tracks that exist in no hypothesis and
    rows no hypothesis uses are dropped. ``extra`` (G, ...) follows the hypotheses.

    Returns ``A`` (G', n_T') re-indexed, ``log_w`` normalised and sorted (the best
    first), the kept rows (into the input rows), the kept track ids and ``extra``.
    """
    log_w = log_w - logsumexp(log_w)
    keep = np.flatnonzero(log_w >= np.log(max(threshold, 1e-300)))
    if keep.size == 0:
        keep = np.array([int(np.argmax(log_w))])
    keep = keep[np.argsort(-log_w[keep], kind="stable")][:n_max]
    A, log_w, extra = A[keep], log_w[keep], extra[keep]
    A = np.where((A >= 0) & alive[np.maximum(A, 0)], A, -1)
    A, inverse = np.unique(A, axis=0, return_inverse=True)
    inverse = inverse.ravel()
    merged = np.full(A.shape[0], -np.inf)
    if merge == "sum":
        np.logaddexp.at(merged, inverse, log_w)
    else:
        np.maximum.at(merged, inverse, log_w)
    first = np.zeros(A.shape[0], dtype=np.intp)
    first[inverse[::-1]] = np.arange(inverse.size)[::-1]
    extra = extra[first]
    log_w = merged - logsumexp(merged)
    order = np.argsort(-log_w, kind="stable")
    A, log_w, extra = A[order], log_w[order], extra[order]
    exists = (A >= 0).any(axis=0)
    A, ids = A[:, exists], ids[exists]
    rows = np.unique(A[A >= 0])
    A = np.where(A >= 0, np.searchsorted(rows, np.maximum(A, 0)), -1).astype(np.intp)
    return A, log_w, rows.astype(np.intp), ids, extra


class PoissonMultiBernoulliMixture(RandomFiniteSetTracker):
    """The track-oriented PMBM filter as a tracker (``tracker=pmbm``; docs/rfs.md).

    Parameters (besides :class:`~trackfw.rfs.base.RandomFiniteSetTracker`'s ``p_D``,
    ``p_S``, ``lambda_c`` and birth weight):

    - ``gate_probability``: a detection is a candidate for an STH when its ``d2`` on
      ``S`` is below the chi-square quantile (``m`` dof);
    - ``max_hypotheses`` ``N_h``: global hypotheses kept; global hypothesis ``a`` gets
      ``ceil(N_h w^a)`` new ones from Murty's algorithm;
    - ``hypothesis_threshold``: smallest normalised global weight kept;
    - ``existence_threshold``: smaller existence probabilities become "does not exist";
    - ``estimation_threshold``: the existence above which a Bernoulli of the best global
      hypothesis is reported;
    - ``report_coast_s``: report a Bernoulli only within this long of its last
      detection (None: whenever its existence is above the threshold). Outside every
      sensor's coverage ``p_D`` is 0, so only ``p_S`` per prediction lowers ``r``: a
      certain object stays above 0.5 for 68 predictions (6.8 s of a 10 Hz sensor);
    - ``prune_threshold``, ``merge_threshold``, ``max_components``: the PPP's reduction
      (as the GM-PHD's).
    """

    gate_probability: float = Field(default=0.999, gt=0.0, lt=1.0)
    max_hypotheses: int = Field(default=20, ge=1)
    hypothesis_threshold: float = Field(default=1.0e-3, ge=0.0, lt=1.0)
    existence_threshold: float = Field(default=1.0e-4, ge=0.0, lt=1.0)
    estimation_threshold: float = Field(default=0.5, ge=0.0, lt=1.0)
    report_coast_s: float | None = Field(default=None, gt=0.0)
    prune_threshold: float = Field(default=1.0e-5, gt=0.0, lt=1.0)
    merge_threshold: float = Field(default=4.0, ge=0.0)
    max_components: int = Field(default=1000, ge=1)

    def initial_state(self) -> PMBMState:
        empty = self.motion.initial_tracks()
        return PMBMState(tracks=empty, undetected=empty, hypotheses=empty)

    def update(self, state: TrackerState, frame: SensorFrame) -> PMBMState:
        """One PMBM cycle: prediction to ``frame.t``, update, data association by
        Murty, pruning, births, estimation (:mod:`trackfw.rfs.pmbm`)."""
        if not isinstance(state, PMBMState) or state.undetected is None or \
                state.hypotheses is None:
            raise ConfigError(f"{type(self).__name__}.update needs the state its "
                              f"initial_state() returns, got {type(state).__name__}")
        sensor, dt = self._frame_dt(state, frame)
        p_S = self.survival_probability
        und, w_u = state.undetected, state.w_u * p_S
        hyp, r = state.hypotheses, state.r * p_S
        if und.N:
            und = self._predict(und, sensor, frame, dt)
        if hyp.N:
            hyp = self._predict(hyp, sensor, frame, dt)
        z, M = frame.z, frame.M
        T, c = self.sensor_map(frame.speed_mps, frame.yaw_rate_rps)
        pred_h = self._measurement(sensor, T, c, frame.measures, hyp.x, hyp.P)
        pred_u = self._measurement(sensor, T, c, frame.measures, und.x, und.P)

        # 2. the children of every single-target hypothesis
        y_h, logq_h, d2_h = innovations(z, pred_h)
        gated = d2_h < chi2.ppf(self.gate_probability, z.shape[1])
        pD_h = self.p_D(hyp.x, frame)
        r_pD = r * pD_h
        with np.errstate(divide="ignore"):
            l_miss = np.log1p(-r_pD)
            l_det = np.where(gated, np.log(r_pD)[:, None] + logq_h, -np.inf)
        gated &= np.isfinite(l_det)
        r_miss = r * (1.0 - pD_h) / (1.0 - r_pD)
        pair_h, pair_j = np.nonzero(gated)
        pair_of = np.full(gated.shape, -1, dtype=np.intp)
        pair_of[pair_h, pair_j] = np.arange(pair_h.size)
        K_h, P_h = gains(pred_h, hyp.x, hyp.P)
        x_det = hyp.x[pair_h] + np.einsum("pnm,pm->pn", K_h[pair_h], y_h[pair_h, pair_j])

        # 3. a new track per detection, from the PPP
        x_new, P_new, r_new, l_new = self._new_tracks(und, w_u, pred_u, z, frame, sensor)
        w_u = w_u * (1.0 - self.p_D(und.x, frame))

        # 4. data association for each global hypothesis
        n_pairs = pair_h.size
        A, log_w, used_by_old = expand_hypotheses(
            state.A, state.log_w, self.max_hypotheses, gated, l_miss, l_det, l_new, pair_of)

        # the children, stacked: missed (H), detected (n_pairs), new (M)
        missed = replace(hyp, misses=hyp.misses + 1, history=hyp.history << 1)
        det_rows = hyp.take(pair_h)
        detected = replace(det_rows.with_state(x_det, P_h[pair_h]), hits=det_rows.hits + 1,
                           misses=np.zeros(n_pairs, np.int64),
                           history=(det_rows.history << 1) | 1,
                           last_hit_t=np.full(n_pairs, frame.t))
        born = missed.take(np.zeros(0, np.intp)).append_new(x_new, P_new, frame.t,
                                                            status=TENTATIVE)
        children = concat_tables([missed, detected, born], next_id=born.next_id)
        r_all = np.concatenate([r_miss, np.ones(n_pairs), r_new])
        ids = np.concatenate([state.track_ids, born.track_id])

        # 5. pruning
        alive = r_all >= self.existence_threshold
        A, log_w, keep_rows, ids, used_by_old = reduce_hypotheses(
            A, log_w, alive, ids, used_by_old, self.hypothesis_threshold, self.max_hypotheses)
        children, r_all = children.take(keep_rows), r_all[keep_rows]

        # 6. births into the PPP
        p_old = np.exp(log_w) @ used_by_old if M else np.zeros(0)
        x_b, P_b = self._births(sensor, z, frame)
        w_b = self.birth_weight * np.clip(1.0 - p_old, 0.0, 1.0)
        und = concat_tables([und, und.take(np.zeros(0, np.intp)).append_new(x_b, P_b, frame.t)],
                      next_id=0)
        w_all = np.concatenate([w_u, w_b])
        w_u, m_u, P_u, lead = prune_and_merge(w_all, und.x, und.P, self.prune_threshold,
                                              self.merge_threshold, self.max_components)
        und = und.take(lead).with_state(m_u, P_u)

        new = PMBMState(tracks=children.take(np.zeros(0, np.intp)), t=frame.t,
                        undetected=und, w_u=w_u, hypotheses=children, r=r_all,
                        track_ids=ids, A=A, log_w=log_w)
        return replace(new, tracks=self.estimate(new))

    def _new_tracks(self, und: TrackTable, w_u: Array, pred_u: PredictedMeasurement,
                    z: Array, frame: SensorFrame, sensor: SensorModel,
                    ) -> tuple[Array, Array, Array, Array]:
        """The new Bernoulli of each detection (Garcia-Fernandez et al. 2018, eq. 35-38):
        states (M, n), covariances (M, n, n), existences ``e / (e + lambda_c)`` and log
        weight factors ``log(e + lambda_c)``."""
        M, lam = z.shape[0], self.frame_clutter_density(frame)
        y_u, logq_u, _ = innovations(z, pred_u)
        rho = (self.p_D(und.x, frame) * w_u)[:, None] * np.exp(logq_u)          # (U, M)
        e = rho.sum(axis=0)
        x0, P0 = self._births(sensor, z, frame)
        if und.N and M:
            K_u, P_upd = gains(pred_u, und.x, und.P)
            x_uj = und.x[:, None, :] + np.einsum("unm,ujm->ujn", K_u, y_u)        # (U, M, n)
            has = e > 0
            beta = np.zeros_like(rho)
            beta[:, has] = rho[:, has] / e[has]
            x_mix = np.einsum("uj,ujn->jn", beta, x_uj)
            dx = x_uj - x_mix[None]
            P_mix = np.einsum("uj,uab->jab", beta, P_upd) + np.einsum(
                "uj,uja,ujb->jab", beta, dx, dx)
            x0 = np.where(has[:, None], x_mix, x0)
            P0 = np.where(has[:, None, None], kalman.symmetrize(P_mix), P0)
        return x0, P0, e / (e + lam), np.log(e + lam)

    def estimate(self, state: PMBMState) -> TrackTable:
        """The Bernoullis of the most likely global hypothesis with existence above
        ``estimation_threshold`` (and, with ``report_coast_s``, detected within it), as
        confirmed tracks (their track's id)."""
        assert state.hypotheses is not None
        if state.A.shape[0] == 0 or state.A.shape[1] == 0:
            return state.hypotheses.take(np.zeros(0, np.intp))
        rows = state.A[0][state.A[0] >= 0]                  # hypotheses sorted: 0 is the best
        shown = state.r[rows] > self.estimation_threshold
        if state.t is not None:
            shown &= detected_within(state.hypotheses.last_hit_t[rows], state.t,
                                     self.report_coast_s)
        rows = rows[shown]
        out = state.hypotheses.take(np.sort(rows))
        return replace(out, status=np.full(out.N, CONFIRMED, dtype=np.int8))


def concat_tables(tables: list[TrackTable], next_id: int) -> TrackTable:
    """The rows of ``tables`` stacked (single-model tables)."""
    t0 = tables[0]
    return TrackTable(
        x=np.concatenate([t.x for t in tables]), P=np.concatenate([t.P for t in tables]),
        track_id=np.concatenate([t.track_id for t in tables]),
        born_t=np.concatenate([t.born_t for t in tables]),
        hits=np.concatenate([t.hits for t in tables]),
        misses=np.concatenate([t.misses for t in tables]),
        status=np.concatenate([t.status for t in tables]),
        history=np.concatenate([t.history for t in tables]),
        last_hit_t=np.concatenate([t.last_hit_t for t in tables]),
        mode_prob_birth=t0.mode_prob_birth, next_id=next_id)
