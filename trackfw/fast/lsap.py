"""The rectangular linear sum assignment problem, compiled.

A shortest-augmenting-path solver (Jonker & Volgenant 1987 in the rectangular form of
Crouse, "On implementing 2D rectangular assignment algorithms", IEEE TAES 52(4), 2016):
one Dijkstra search per row over reduced costs ``C_ij - u_i - v_j`` with dual updates,
``O(n_r^2 n_c)``, after Jonker & Volgenant's row reduction (each row's least cost in its
dual, and its least column if no earlier row took it: tracks that are far apart need no
search). The duals stay feasible with every assigned pair tight, so the result is the
optimum; when the optimum is unique (costs of continuous quantities), the same pairs.
It solves what ``scipy.optimize.linear_sum_assignment`` solves (every row of the smaller
side assigned, minimum total cost), without a Python call per cluster, so that the
tracker's compiled cycle can assign many small clusters in one kernel.
"""

from __future__ import annotations

import numpy as np

from trackfw.fast.jit import njit


@njit
def _solve_wide(C: np.ndarray, col4row: np.ndarray) -> bool:
    """Assign every row of ``C`` (n_r, n_c), ``n_r <= n_c``, finite, to a distinct column:
    ``col4row`` (n_r,) receives the columns. False if no complete assignment exists."""
    nr, nc = C.shape
    lo = np.inf
    for i in range(nr):
        for j in range(nc):
            if C[i, j] < lo:
                lo = C[i, j]
    u = np.zeros(nr)
    v = np.zeros(nc)
    row4col = np.full(nc, -1, np.int64)
    for i in range(nr):         # the row reduction: u_i, and the least column if free
        col4row[i] = -1
        least = np.inf
        j_least = -1
        for j in range(nc):
            if C[i, j] - lo < least:
                least = C[i, j] - lo
                j_least = j
        if j_least >= 0:
            u[i] = least
            if row4col[j_least] < 0:
                row4col[j_least] = i
                col4row[i] = j_least
    shortest = np.empty(nc)
    path = np.empty(nc, np.int64)
    done = np.empty(nc)         # 0 for a column still open, inf once its distance is final
    visited = np.empty(nr, np.int64)
    for cur in range(nr):
        if col4row[cur] >= 0:   # taken by the row reduction
            continue
        for j in range(nc):
            shortest[j] = np.inf
            done[j] = 0.0
        n_visited = 0
        i = cur
        reached = 0.0
        sink = -1
        while sink < 0:
            visited[n_visited] = i
            n_visited += 1
            # Two passes over the columns instead of one (measured 7.0 -> 4.5 us a frame
            # on tracker=paper's highway frames): the relaxation has no branch and no
            # dependence between columns; the least open column's search rarely enters
            # its branch. A final column's distance holds (red + inf is never lower).
            base = reached - lo - u[i]
            Ci = C[i]
            for j in range(nc):
                red = base + Ci[j] - v[j] + done[j]
                s = shortest[j]
                lower = red < s
                path[j] = i if lower else path[j]
                shortest[j] = red if lower else s
            best = np.inf
            jbest = -1
            for j in range(nc):     # the least open column, a free one on a tie
                key = shortest[j] + done[j]
                if key <= best:
                    if key < best or row4col[j] < 0:
                        best = key
                        jbest = j
            if jbest < 0 or best == np.inf:
                return False
            reached = best
            done[jbest] = np.inf
            if row4col[jbest] < 0:
                sink = jbest
            else:
                i = row4col[jbest]
        u[cur] += reached
        for q in range(1, n_visited):
            r = visited[q]
            u[r] += reached - shortest[col4row[r]]
        for j in range(nc):
            if done[j] != 0.0:
                v[j] -= reached - shortest[j]
        j = sink
        while True:
            r = path[j]
            row4col[j] = r
            nxt = col4row[r]
            col4row[r] = j
            j = nxt
            if r == cur:
                break
    return True


@njit
def linear_sum_assignment(C: np.ndarray, rows: np.ndarray, cols: np.ndarray) -> int:
    """Minimum-cost assignment of the smaller side of ``C`` (n_r, n_c).

    Writes ``min(n_r, n_c)`` pairs into ``rows`` and ``cols`` in increasing row order
    (the order of ``scipy.optimize.linear_sum_assignment``) and returns their number,
    or -1 when ``C`` admits no complete assignment (infinite entries).
    """
    nr, nc = C.shape
    if nr == 0 or nc == 0:
        return 0
    if nr <= nc:
        col4row = np.empty(nr, np.int64)
        if not _solve_wide(C, col4row):
            return -1
        for i in range(nr):
            rows[i] = i
            cols[i] = col4row[i]
        return nr
    row4col = np.empty(nc, np.int64)
    if not _solve_wide(np.ascontiguousarray(C.T), row4col):
        return -1
    taken = np.full(nr, -1, np.int64)
    for j in range(nc):
        taken[row4col[j]] = j
    k = 0
    for i in range(nr):
        if taken[i] >= 0:
            rows[k] = i
            cols[k] = taken[i]
            k += 1
    return k
