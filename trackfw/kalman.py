"""Batched linear Kalman kernels.

Textbook symbols (Bar-Shalom, Li & Kirubarajan, *Estimation with Applications to
Tracking and Navigation*, 2001, ch. 5): ``x`` (N, n) means, ``P`` (N, n, n)
covariances, ``F`` (n, n) transition, ``Q`` (n, n) or (N, n, n) process noise,
``H`` (m, n) measurement matrix, ``R`` (m, m) measurement noise, ``z`` (N, m)
measurements, ``y`` innovations, ``S`` innovation covariances, ``K`` gains.
Every function works on all N rows at once; none loops in Python.
"""

from __future__ import annotations

from functools import lru_cache
from typing import cast

import numpy as np
from numpy.typing import NDArray

Array = NDArray[np.float64]


@lru_cache(maxsize=64)
def all_pair_index(N: int, M: int) -> tuple[NDArray[np.intp], NDArray[np.intp]]:
    """``(track, det)`` (N M,): every track/detection pair, track major (the order of
    ``PairSet.all_pairs``; cached per size, read only)."""
    track = np.repeat(np.arange(N, dtype=np.intp), M)
    det = np.tile(np.arange(M, dtype=np.intp), N)
    track.flags.writeable = False
    det.flags.writeable = False
    return track, det


@lru_cache(maxsize=16)
def _identity(n: int) -> Array:
    eye = np.eye(n)
    eye.flags.writeable = False
    return eye


def right_matmul(X: Array, A: Array) -> Array:
    """``X @ A`` for a stack ``X`` (..., p, q) and one matrix ``A`` (q, r), computed as a
    single 2-D product (a batched matmul against a constant matrix is several times
    slower for small blocks)."""
    return (X.reshape(-1, X.shape[-1]) @ A).reshape(*X.shape[:-1], A.shape[-1])


def symmetrize(P: Array) -> Array:
    """``(P + P^T) / 2`` on the last two axes."""
    return 0.5 * (P + P.swapaxes(-1, -2))


def predict(x: Array, P: Array, F: Array, Q: Array) -> tuple[Array, Array]:
    """Prediction step: ``x = F x``, ``P = F P F^T + Q``.

    Parameters
    ----------
    x : (N, n)
    P : (N, n, n)
    F : (n, n) or (N, n, n)
    Q : (n, n) or (N, n, n)
    """
    if F.ndim == 2:
        x_pred = x @ F.T
        P_pred = right_matmul(F @ P, F.T) + Q
    else:
        x_pred = np.einsum("nij,nj->ni", F, x)
        P_pred = F @ P @ np.swapaxes(F, -1, -2) + Q
    return x_pred, symmetrize(P_pred)


def update(x: Array, P: Array, z: Array, H: Array, R: Array) -> tuple[Array, Array]:
    """Correction step with one measurement per row, Joseph form.

    ``S = H P H^T + R``, ``K = P H^T S^-1``, ``x = x + K (z - H x)``,
    ``P = (I - K H) P (I - K H)^T + K R K^T`` (equal to ``P - K S K^T`` for the optimal
    gain, and symmetric positive definite by construction).

    Parameters
    ----------
    x : (N, n)
    P : (N, n, n)
    z : (N, m)
    H : (m, n)
    R : (m, m) or (N, m, m)
    """
    n = x.shape[1]
    PHt = P @ H.T                                   # (N, n, m)
    S = H @ PHt + R                                 # (N, m, m)
    y = z - x @ H.T                                 # (N, m)
    # K^T = S^-1 H P (S and P symmetric): a solve instead of an inverse.
    K = np.swapaxes(np.linalg.solve(S, np.swapaxes(PHt, -1, -2)), -1, -2)   # (N, n, m)
    x_upd = x + np.einsum("nij,nj->ni", K, y)
    IKH = np.eye(n) - K @ H
    P_upd = IKH @ P @ np.swapaxes(IKH, -1, -2) + K @ R @ np.swapaxes(K, -1, -2)
    return x_upd, symmetrize(P_upd)


def whitened_sq(y: Array, L: Array) -> Array:
    """``|L^-1 y|^2`` by forward substitution, for any broadcastable leading shapes.

    Parameters
    ----------
    y : (..., m)
        Innovations.
    L : (..., m, m)
        Lower Cholesky factors of their covariances (``C = L L^T``).

    Returns
    -------
    d2 : (...)
        ``y^T C^-1 y``. Closed-form small-matrix algebra: ``m (m + 1) / 2`` elementwise
        array operations, no inverse and no per-row solver call.
    """
    m = y.shape[-1]
    d2 = np.zeros(np.broadcast_shapes(y.shape[:-1], L.shape[:-2]))
    w: list[Array] = []
    for i in range(m):
        Li = L[..., i, :]
        if i == 0:
            wi = y[..., 0] / Li[..., 0]
        else:   # (y_i - sum_j L_ij w_j) / L_ii, in place on the first product
            wi = Li[..., 0] * w[0]
            for j in range(1, i):
                wi += Li[..., j] * w[j]
            np.subtract(y[..., i], wi, out=wi)
            np.divide(wi, Li[..., i], out=wi)
        w.append(wi)
        d2 += wi * wi
    return d2


def mahalanobis_pairs(y: Array, L: Array, track: NDArray[np.intp]) -> Array:
    """Squared Mahalanobis distances of ``K`` pairs.

    Parameters
    ----------
    y : (K, m)
        Innovation of each pair.
    L : (N, m, m)
        Lower Cholesky factor of each track's covariance (``C = L L^T``).
    track : (K,)
        Track row of each pair.

    Returns
    -------
    d2 : (K,)
        ``|L^-1 y|^2`` (whitening by the Cholesky factor, no inverse).
    """
    K, N = y.shape[0], L.shape[0]
    if K == 0:
        return np.zeros(0)
    if N and K % N == 0 and (track is all_pair_index(N, K // N)[0] or
                             np.array_equal(track, np.repeat(np.arange(N), K // N))):
        # every track has the same number of candidates in order: broadcast, no gather
        return whitened_sq(y.reshape(N, K // N, -1), L[:, None]).reshape(K)
    return whitened_sq(y, L[track])


def gain_update(x: Array, P: Array, y: Array, Pzz: Array, Pxz: Array, R: Array,
                H: Array | None = None) -> tuple[Array, Array]:
    """Correction from a measurement prediction (linear, extended or unscented alike).

    ``S = Pzz + R``, ``K = Pxz S^-1``, ``x = x + K y``. With the measurement matrix ``H``
    (m, n) of a linear model the covariance takes the Joseph form
    ``(I - K H) P (I - K H)^T + K R K^T``; otherwise ``P - K S K^T``.

    Parameters
    ----------
    x : (N, n), P : (N, n, n)
    y : (N, m)
        Innovations (angles already wrapped).
    Pzz : (N, m, m)
        Predicted measurement covariance without noise.
    Pxz : (N, n, m)
        State/measurement cross-covariance.
    R : (m, m) or (N, m, m)
    """
    S = Pzz + R
    K = cast(Array, np.linalg.solve(S, Pxz.swapaxes(-1, -2)).swapaxes(-1, -2))   # (N, n, m)
    x_upd = x + np.einsum("nij,nj->ni", K, y)
    Kt = K.swapaxes(-1, -2)
    if H is not None:
        IKH = _identity(x.shape[1]) - right_matmul(K, H)
        KR = right_matmul(K, R) if R.ndim == 2 else K @ R
        P_upd = IKH @ P @ IKH.swapaxes(-1, -2) + KR @ Kt
    else:
        P_upd = P - K @ S @ Kt
    return x_upd, symmetrize(P_upd)


def update_pda(x: Array, P: Array, nu_all: Array, Pzz: Array, Pxz: Array, R: Array,
               beta: Array, beta0: Array) -> tuple[Array, Array]:
    """PDA correction: every detection weighted (Bar-Shalom & Fortmann 1988, sec. 6.4).

    Parameters
    ----------
    x : (K, n), P : (K, n, n)
        The predicted tracks to update.
    nu_all : (K, M, m)
        Innovations of every detection of the frame for each track (angles wrapped).
    Pzz : (K, m, m), Pxz : (K, n, m), R : (m, m) or (K, m, m)
        The measurement prediction of each track.
    beta : (K, M)
        Association probabilities (zero outside each track's gate).
    beta0 : (K,)
        Probability that no detection is the track's.

    Notes
    -----
    ``nu = sum_j beta_j nu_j``; ``x = x + W nu``;
    ``P = beta0 P + (1 - beta0) P_c + W (sum_j beta_j nu_j nu_j^T - nu nu^T) W^T``,
    ``P_c = P - W S W^T``.
    """
    S = Pzz + R
    W = np.swapaxes(np.linalg.solve(S, np.swapaxes(Pxz, -1, -2)), -1, -2)     # (K, n, m)
    nu = np.einsum("km,kmi->ki", beta, nu_all)
    spread = np.einsum("km,kmi,kmj->kij", beta, nu_all, nu_all) - nu[:, :, None] * nu[:, None, :]
    x_upd = x + np.einsum("kij,kj->ki", W, nu)
    Wt = np.swapaxes(W, -1, -2)
    Pc = P - W @ S @ Wt
    P_upd = (beta0[:, None, None] * P + (1 - beta0)[:, None, None] * Pc + W @ spread @ Wt)
    return x_upd, symmetrize(P_upd)


def wrap_angles(y: Array, columns: tuple[int, ...]) -> Array:
    """``y`` with the given columns (angles, rad) wrapped to [-pi, pi)."""
    if not columns:
        return y
    y = y.copy()
    cols = list(columns)
    y[..., cols] = (y[..., cols] + np.pi) % (2 * np.pi) - np.pi
    return y
