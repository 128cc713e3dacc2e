"""Closed-form small-matrix algebra for the compiled kernels: loops over the few rows
and columns of one track's matrices (n <= 8, m <= 4), no LAPACK call and no
allocation per row. Textbook symbols as in :mod:`trackfw.kalman`."""

from __future__ import annotations

import math

import numpy as np

from trackfw.fast.jit import njit


@njit
def cholesky(A: np.ndarray, L: np.ndarray, m: int) -> bool:
    """Lower Cholesky factor ``L`` of the leading (m, m) block of ``A`` (``A = L L^T``);
    False if ``A`` is not positive definite."""
    for i in range(m):
        for j in range(i + 1):
            s = A[i, j]
            for k in range(j):
                s -= L[i, k] * L[j, k]
            if i == j:
                if not s > 0.0:
                    return False
                L[i, i] = math.sqrt(s)
            else:
                L[i, j] = s / L[j, j]
        for j in range(i + 1, m):
            L[i, j] = 0.0
    return True


@njit
def whitened_sq(y: np.ndarray, L: np.ndarray, m: int, w: np.ndarray) -> float:
    """``y^T (L L^T)^-1 y = |L^-1 y|^2`` by forward substitution (``w`` (m,) scratch)."""
    d2 = 0.0
    for i in range(m):
        s = y[i]
        for j in range(i):
            s -= L[i, j] * w[j]
        w[i] = s / L[i, i]
        d2 += w[i] * w[i]
    return d2


@njit
def log_det_chol(L: np.ndarray, m: int) -> float:
    """``log |L L^T|`` from the Cholesky factor."""
    s = 0.0
    for i in range(m):
        s += math.log(L[i, i])
    return 2.0 * s


@njit
def solve_right_chol(B: np.ndarray, L: np.ndarray, X: np.ndarray, rows: int, m: int) -> None:
    """``X = B S^-1`` for ``S = L L^T`` (B, X (rows, m)): two triangular solves per row."""
    for r in range(rows):
        for i in range(m):                      # forward: L w = b
            s = B[r, i]
            for j in range(i):
                s -= L[i, j] * X[r, j]
            X[r, i] = s / L[i, i]
        for i in range(m - 1, -1, -1):          # backward: L^T x = w
            s = X[r, i]
            for j in range(i + 1, m):
                s -= L[j, i] * X[r, j]
            X[r, i] = s / L[i, i]


@njit
def sandwich(A: np.ndarray, P: np.ndarray, out: np.ndarray, tmp: np.ndarray, p: int,
             q: int) -> None:
    """``out = A P A^T`` for ``A`` (p, q) and ``P`` (q, q); ``tmp`` (p, q) scratch."""
    for i in range(p):
        for j in range(q):
            s = 0.0
            for k in range(q):
                s += A[i, k] * P[k, j]
            tmp[i, j] = s
    for i in range(p):
        for j in range(p):
            s = 0.0
            for k in range(q):
                s += tmp[i, k] * A[j, k]
            out[i, j] = s


@njit
def symmetrize(P: np.ndarray, n: int) -> None:
    """``P = (P + P^T) / 2`` in place on the leading (n, n) block."""
    for i in range(n):
        for j in range(i + 1, n):
            v = 0.5 * (P[i, j] + P[j, i])
            P[i, j] = v
            P[j, i] = v
