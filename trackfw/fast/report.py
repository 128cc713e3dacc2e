"""The reported rows of a packed table, compiled: :meth:`trackfw.Tracker.report_rows` of
chosen rows of the float buffer ``F`` (:mod:`trackfw.fast.table`), read in place.

``run_tracker`` reports the confirmed and coasting rows of every frame's list at once;
taking those rows first would copy every column of each (an IMM's modes included) into
new memory, and numpy's batched map makes a temporary per term. This reads the state's
``x, y, vx, vy`` and their covariance block straight from the buffer, one row at a time,
with report's sums in report's order, so the values are the same to the bit.
"""

from __future__ import annotations

import numpy as np

from trackfw.fast.jit import njit


@njit
def report_packed(F: np.ndarray, rows: np.ndarray, n: int, e: np.ndarray, over_ground: bool,
                  speed: np.ndarray, yaw: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Means ``xo`` (K, 4) and covariances ``Po`` (K, 4, 4) of ``x, y, vx, vy``
    (``relative_rate`` velocity) of the rows ``rows`` (K,) of ``F`` (state of ``n``
    components, ``x, y, vx, vy`` at the state indices ``e``), row ``k`` at the odometry
    ``speed[k]``, ``yaw[k]``: ``T x + c`` and ``T P T^T``, ``T`` selecting ``e`` and,
    with ``over_ground``, adding ``w y`` to ``vx`` and ``-w x`` to ``vy``. Each entry is
    the sum ``Tracker.report_rows`` forms, term for term."""
    K = rows.shape[0]
    xo = np.empty((K, 4))
    Po = np.empty((K, 4, 4))
    TP = np.empty((4, n))
    i0, i1, i2, i3 = e[0], e[1], e[2], e[3]
    for k in range(K):
        r = rows[k]
        if not over_ground:
            for a in range(4):
                xo[k, a] = (0.0 + F[r, e[a]]) + 0.0
                for b in range(4):
                    Po[k, a, b] = 0.0 + (0.0 + F[r, n + e[a] * n + e[b]])
            continue
        w = yaw[k] + 0.0
        v = -w + 0.0
        x0, x1 = F[r, i0], F[r, i1]
        xo[k, 0] = (0.0 + x0) + 0.0
        xo[k, 1] = (0.0 + x1) + 0.0
        xo[k, 2] = ((0.0 + x1 * w) + F[r, i2]) + -speed[k]
        xo[k, 3] = ((0.0 + x0 * v) + F[r, i3]) + 0.0
        for q in range(4):          # T P: the columns (T P) T^T reads
            c = e[q]
            p0, p1 = F[r, n + i0 * n + c], F[r, n + i1 * n + c]
            TP[0, c] = 0.0 + p0
            TP[1, c] = 0.0 + p1
            TP[2, c] = (0.0 + w * p1) + F[r, n + i2 * n + c]
            TP[3, c] = (0.0 + v * p0) + F[r, n + i3 * n + c]
        for a in range(4):          # (T P) T^T
            Po[k, a, 0] = 0.0 + TP[a, i0]
            Po[k, a, 1] = 0.0 + TP[a, i1]
            Po[k, a, 2] = (0.0 + TP[a, i1] * w) + TP[a, i2]
            Po[k, a, 3] = (0.0 + TP[a, i0] * v) + TP[a, i3]
    return xo, Po
