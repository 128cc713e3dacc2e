"""Joint probabilistic data association (Fortmann, Bar-Shalom & Scheffe 1983).

PDA weighs each track's gated detections as if the track were alone; JPDA weighs them
over the *joint* association events of every track whose gate shares a detection, so
that a detection claimed by a neighbour counts less. The problem splits into the
clusters the gates connect (:func:`~trackfw.association.gnn.cluster_labels` on the
admissible pairs); a cluster of one track is PDA exactly and is computed in closed
form, vectorised. Larger clusters enumerate their events exactly up to a cap, beyond
which the ``k_best`` most likely events come from Murty's algorithm
(:func:`murty_k_best`), so the work per cluster is bounded whatever its size.
"""

from __future__ import annotations

import heapq
from dataclasses import dataclass
from typing import ClassVar, Literal

import numpy as np
from numpy.typing import NDArray
from pydantic import Field
from scipy.optimize import linear_sum_assignment

from trackfw.association.base import Association, Associator
from trackfw.association.gnn import cluster_labels
from trackfw.gating import ChiSquareGate
from trackfw.kalman import Array
from trackfw.pairs import PairSet

EventMethod = Literal["exact", "murty"]


def enumerate_joint_events(gated: NDArray[np.bool_],
                           max_events: int) -> NDArray[np.intp] | None:
    """Every feasible joint association event of a cluster, or None if there are more
    than ``max_events``.

    Parameters
    ----------
    gated : (n_t, n_d) bool
        Which detection lies in which track's gate.
    max_events : int
        The cap. The events are built track by track (each partial event extended by a
        miss or by a free gated detection); their number never decreases from one track
        to the next, so the enumeration stops as soon as it exceeds the cap, after at
        most ``max_events (1 + n_d)`` candidate rows per track.

    Returns
    -------
    (n_events, n_t) intp or None
        ``events[e, i]`` is the detection of track ``i`` in event ``e``, -1 for a miss.
        Each detection appears at most once per event (the others are clutter).
    """
    n_t, n_d = gated.shape
    options_of = np.concatenate([gated, np.ones((n_t, 1), dtype=bool)], axis=1)
    events = np.zeros((1, 0), dtype=np.intp)
    taken = np.zeros((1, n_d + 1), dtype=bool)      # last column: the miss, never taken
    for i in range(n_t):
        options = np.flatnonzero(options_of[i])     # gated detections, then n_d (miss)
        n = events.shape[0]
        parent = np.repeat(np.arange(n, dtype=np.intp), options.size)
        choice = np.tile(options, n)
        ok = ~taken[parent, choice]
        if int(np.count_nonzero(ok)) > max_events:
            return None
        parent, choice = parent[ok], choice[ok]
        events = np.concatenate([events[parent], choice[:, None]], axis=1)
        taken = taken[parent]
        taken[np.arange(parent.size), choice] = True
        taken[:, n_d] = False
    events[events == n_d] = -1
    return events


def _solve(cost: Array) -> tuple[NDArray[np.intp], float] | None:
    """Columns of the min-cost complete row assignment and its cost; None if infeasible."""
    try:
        rows, cols = linear_sum_assignment(cost)
    except ValueError:                      # no assignment avoids the forbidden (inf) cells
        return None
    total = float(cost[rows, cols].sum())
    if not np.isfinite(total):
        return None
    return cols.astype(np.intp), total


def murty_k_best(cost: Array, k: int) -> tuple[NDArray[np.intp], Array]:
    """The ``k`` cheapest complete assignments of the rows of ``cost``, cheapest first.

    Murty's partitioning (Murty 1968, "An algorithm for ranking all the assignments in
    order of increasing cost", Operations Research 16(3); Cox & Miller 1995 for its use
    in tracking): the best assignment of a subproblem splits the rest of it into
    disjoint subproblems, the ``l``-th excluding that assignment's ``l``-th pair and
    forcing the pairs before it; each is solved by ``scipy.optimize.linear_sum_assignment``.
    At most ``k`` subproblems are expanded, each with one solve per row not yet forced:
    ``O(k n_rows)`` solves.

    Parameters
    ----------
    cost : (n_rows, n_cols) float, ``n_rows <= n_cols``
        Assignment costs; ``inf`` marks a forbidden pair.
    k : int
        How many assignments to return (fewer if fewer exist).

    Returns
    -------
    cols : (k', n_rows) intp
        Column of each row in each assignment, ``k' <= k``.
    costs : (k',) float
        Their total costs, non-decreasing.
    """
    n_rows, n_cols = cost.shape
    if n_rows > n_cols:
        raise ValueError(f"murty_k_best needs n_rows <= n_cols, got cost of shape {cost.shape}")
    if k < 1:
        raise ValueError(f"k must be at least 1, got {k}")
    first = _solve(cost)
    if first is None:
        return np.zeros((0, n_rows), dtype=np.intp), np.zeros(0)
    Pair = tuple[int, int]
    # heap of (cost, tie-breaker, columns, forced pairs, excluded pairs)
    heap: list[tuple[float, int, NDArray[np.intp], tuple[Pair, ...], tuple[Pair, ...]]] = [
        (first[1], 0, first[0], (), ())]
    counter = 1
    out_cols: list[NDArray[np.intp]] = []
    out_cost: list[float] = []
    while heap and len(out_cols) < k:
        total, _, cols, forced, excluded = heapq.heappop(heap)
        out_cols.append(cols)
        out_cost.append(total)
        if len(out_cols) == k:
            break
        C = cost.copy()
        for r, c in excluded:
            C[r, c] = np.inf
        for r, c in forced:
            v = C[r, c]
            C[r, :] = np.inf
            C[:, c] = np.inf
            C[r, c] = v
        forced_rows = {r for r, _ in forced}
        now_forced = list(forced)
        for r in range(n_rows):
            if r in forced_rows:
                continue
            c = int(cols[r])
            child = C.copy()
            child[r, c] = np.inf
            sol = _solve(child)
            if sol is not None:
                heapq.heappush(heap, (sol[1], counter, sol[0], tuple(now_forced),
                                      (*excluded, (r, c))))
                counter += 1
            v = C[r, c]
            C[r, :] = np.inf
            C[:, c] = np.inf
            C[r, c] = v
            now_forced.append((r, c))
    return np.array(out_cols, dtype=np.intp).reshape(-1, n_rows), np.array(out_cost)


def k_best_joint_events(L: Array, k: int) -> NDArray[np.intp]:
    """The ``k`` most likely joint events of a cluster, by Murty's algorithm.

    The augmented cost matrix is ``[-L | D]`` (n_t, n_d + n_t): ``-L_ij`` for a
    detection (``inf`` outside the gate) and, in ``D``, 0 for track ``i``'s own miss
    column and ``inf`` elsewhere. Complete assignments of its rows are exactly the
    feasible joint events and the cost of one is minus its log-likelihood ratio.

    Returns
    -------
    (k', n_t) intp
        ``events[e, i]`` the detection of track ``i`` (-1: missed), most likely first.
    """
    n_t, n_d = L.shape
    miss = np.full((n_t, n_t), np.inf)
    np.fill_diagonal(miss, 0.0)
    C = np.concatenate([np.where(np.isfinite(L), -L, np.inf), miss], axis=1)
    cols, _ = murty_k_best(C, k)
    return np.where(cols >= n_d, -1, cols).astype(np.intp)


@dataclass(frozen=True)
class EventMarginals:
    """The association probabilities of one cluster.

    Attributes
    ----------
    beta : (n_t, n_d)
        ``beta_ij``: probability that detection ``j`` is track ``i``'s.
    beta0 : (n_t,)
        ``beta_i0``: probability that none is.
    n_events : int
        Number of joint events whose likelihood was evaluated.
    method : str
        ``"exact"`` (every event) or ``"murty"`` (the k best).
    """

    beta: Array
    beta0: Array
    n_events: int
    method: EventMethod


def joint_event_marginals(L: Array, method: EventMethod = "exact",
                          max_exact_events: int = 10_000, k_best: int = 100) -> EventMarginals:
    """Marginal association probabilities of one cluster from its joint events.

    ``L[i, j]`` is the log-likelihood ratio of detection ``j`` being track ``i``'s against
    it being clutter with track ``i`` missed, ``-inf`` outside the gate. An event's
    probability is proportional to ``exp(sum of L over its pairs)``; ``beta_ij`` sums the
    normalised probabilities of the events that pair ``i`` with ``j``, ``beta_i0`` those
    that miss ``i``. ``method="exact"`` enumerates every event if there are at most
    ``max_exact_events`` and takes the ``k_best`` most likely otherwise;
    ``method="murty"`` always takes the ``k_best`` (exact when there are no more events
    than that).
    """
    n_t, n_d = L.shape
    events = None
    used: EventMethod = "murty"
    if method == "exact":
        events = enumerate_joint_events(np.isfinite(L), max_exact_events)
        used = "exact"
    if events is None:
        events = k_best_joint_events(L, k_best)
        used = "murty"
    n_ev = events.shape[0]
    col = np.where(events < 0, n_d, events)                        # miss -> last column
    Lx = np.concatenate([L, np.zeros((n_t, 1))], axis=1)
    log_w = Lx[np.arange(n_t), col].sum(axis=1) if n_t else np.zeros(n_ev)
    w = np.exp(log_w - log_w.max())
    w /= w.sum()
    flat = (np.arange(n_t) * (n_d + 1))[None, :] + col
    B = np.bincount(flat.ravel(), weights=np.repeat(w, n_t),
                    minlength=n_t * (n_d + 1)).reshape(n_t, n_d + 1).astype(np.float64)
    return EventMarginals(beta=B[:, :n_d], beta0=B[:, n_d], n_events=n_ev, method=used)


@dataclass(frozen=True)
class JPDASolution:
    """An association and how it was computed, one entry per cluster of the gates.

    Attributes
    ----------
    association : Association
        What :meth:`JointProbabilisticDataAssociation.associate` returns.
    cluster_tracks, cluster_detections, cluster_events : (C,) intp
        Numbers of tracks, detections and evaluated joint events of each cluster.
    cluster_method : (C,) str
        ``"pda"`` (one track: closed form), ``"exact"`` or ``"murty"``.
    """

    association: Association
    cluster_tracks: NDArray[np.intp]
    cluster_detections: NDArray[np.intp]
    cluster_events: NDArray[np.intp]
    cluster_method: NDArray[np.str_]


class JointProbabilisticDataAssociation(Associator):
    """Gated detections weighted by their marginal probabilities over joint events.

    A joint event assigns each detection of a cluster to at most one track or to clutter,
    and each track at most one detection. With ``d2_ij`` and ``S_i`` the innovation
    covariance, the parametric JPDA (Fortmann, Bar-Shalom & Scheffe 1983; Bar-Shalom,
    Daum & Huang 2009, sec. "JPDAF") gives the event ``theta`` the probability::

        P(theta) ~ prod_{(i,j) in theta} P_D N(nu_ij; 0, S_i) / clutter_density
                   prod_{i missed in theta} (1 - P_D P_G)

    and ``beta_ij = sum_{theta with (i,j)} P(theta)``, ``beta_i0 = 1 - sum_j beta_ij``.
    Dividing by ``prod_i (1 - P_D P_G)`` gives each pair the weight ``e_ij / b_i`` of
    :class:`~trackfw.association.ProbabilisticDataAssociation`, so a track alone in its
    cluster gets exactly the PDA weights. The update is PDA's combined innovation
    (``trackfw.kalman.update_pda``).

    Clusters of several tracks are enumerated exactly when they have at most
    ``max_exact_events`` events (``method="exact"``); beyond that, and for every cluster
    with ``method="murty"``, the ``k_best`` most likely events by Murty's algorithm are
    normalised among themselves (the k-best approximation: exact once ``k_best`` reaches
    the number of events). The gate is the associator's own
    (:meth:`required_gate`: chi-square on the innovation covariance at
    ``gate_probability``), so the event likelihoods and the gate agree by construction.
    """

    soft: ClassVar[bool] = True

    detection_probability: float = Field(default=0.9, gt=0.0, le=1.0)
    gate_probability: float = Field(default=0.99, gt=0.0, lt=1.0)
    clutter_density: float = Field(gt=0.0, description="false detections per unit volume "
                                                        "of measurement space")
    method: EventMethod = "exact"
    max_exact_events: int = Field(default=10_000, ge=1, description="largest number of joint "
                                  "events a cluster may have to be enumerated exactly")
    k_best: int = Field(default=100, ge=1, description="number of most likely joint events "
                        "taken from Murty's algorithm for a larger cluster")

    def required_gate(self) -> ChiSquareGate:
        """The chi-square gate on the innovation covariance at ``gate_probability``: the
        gate whose probability ``P_G`` the weights assume."""
        return ChiSquareGate(probability=self.gate_probability, covariance="innovation")

    def associate(self, pairs: PairSet, cost: Array, admissible: NDArray[np.bool_]) -> Association:
        return self.solve(pairs, admissible).association

    def log_b(self, pairs: PairSet) -> Array:
        """(N,) ``log b_i = log(clutter_density (2 pi)^(m/2) sqrt|S_i| (1 - P_D P_G) / P_D)``:
        the log-likelihood ratio of a pair is ``-d2_ij / 2 - log b_i``."""
        pd, pg = self.detection_probability, self.gate_probability
        return (np.log(self.clutter_density) + 0.5 * pairs.m * np.log(2 * np.pi)
                + 0.5 * pairs.log_det("innovation") + np.log1p(-pd * pg) - np.log(pd))

    def solve(self, pairs: PairSet, admissible: NDArray[np.bool_]) -> JPDASolution:
        """The association with per-cluster diagnostics (sizes, events, method)."""
        empty = np.zeros(0, dtype=np.intp)
        if pairs.K == 0 or not admissible.any():
            return JPDASolution(Association.none(), empty, empty, empty,
                                np.zeros(0, dtype=np.str_))
        idx = np.flatnonzero(admissible)
        track, det = pairs.track[idx], pairs.det[idx]
        L = -0.5 * pairs.d2("innovation")[idx] - self.log_b(pairs)[track]
        label = cluster_labels(pairs.N, pairs.M, track, det)
        tracks_hit = np.unique(track)
        row = np.searchsorted(tracks_hit, track)
        track_label = np.empty(tracks_hit.size, dtype=np.intp)
        track_label[row] = label
        labels, n_tracks = np.unique(track_label, return_counts=True)
        n_dets = _dets_per_label(labels, label, det)
        weights = np.zeros((tracks_hit.size, pairs.M))
        miss = np.zeros(tracks_hit.size)
        events = np.zeros(labels.size, dtype=np.intp)
        method = np.full(labels.size, "pda", dtype="<U5")

        # one track in its cluster: PDA in closed form, all such tracks at once
        alone = np.isin(label, labels[n_tracks == 1])
        if alone.any():
            r, Ls = row[alone], L[alone]
            top = np.zeros(tracks_hit.size)
            np.maximum.at(top, r, Ls)
            e = np.exp(Ls - top[r])
            denom = np.exp(-top)
            b = denom.copy()
            np.add.at(denom, r, e)
            weights[r, det[alone]] = e / denom[r]
            rows_alone = np.unique(r)
            miss[rows_alone] = b[rows_alone] / denom[rows_alone]
            events[n_tracks == 1] = n_dets[n_tracks == 1] + 1

        # several tracks: joint events, cluster by cluster (bounded by the caps)
        order = np.argsort(label, kind="stable")
        bounds = np.searchsorted(label[order], labels)
        ends = np.r_[bounds[1:], order.size]
        for c in np.flatnonzero(n_tracks > 1).tolist():
            sel = order[bounds[c]:ends[c]]
            ut, ti = np.unique(row[sel], return_inverse=True)
            ud, dj = np.unique(det[sel], return_inverse=True)
            Lc = np.full((ut.size, ud.size), -np.inf)
            Lc[ti, dj] = L[sel]
            res = joint_event_marginals(Lc, self.method, self.max_exact_events, self.k_best)
            weights[ut[:, None], ud[None, :]] = res.beta
            miss[ut] = res.beta0
            events[c] = res.n_events
            method[c] = res.method

        used = np.zeros(pairs.M, dtype=bool)
        used[det] = True
        # the most likely detection; a track whose detections all fell outside the k best
        # events (zero weights) names its most likely gated one
        best = weights.argmax(axis=1)
        if np.any(weights.max(axis=1) == 0):
            score = np.full(weights.shape, -np.inf)
            score[row, det] = L
            best = np.where(weights.max(axis=1) > 0, best, score.argmax(axis=1))
        assoc = Association(track_index=tracks_hit.astype(np.intp),
                            detection_index=best.astype(np.intp),
                            weights=weights, miss_weight=miss, used=used)
        return JPDASolution(assoc, n_tracks.astype(np.intp), n_dets, events, method)


def _dets_per_label(labels: NDArray[np.intp], label: NDArray[np.intp],
                    det: NDArray[np.intp]) -> NDArray[np.intp]:
    """Number of distinct detections of each cluster (vectorised)."""
    pair_ids = np.unique(np.stack([label, det]), axis=1)
    return np.searchsorted(pair_ids[0], labels, side="right").astype(np.intp) - \
        np.searchsorted(pair_ids[0], labels, side="left")
