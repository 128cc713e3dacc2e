"""The compiled fusion cycle: one driver over the packed track table.

:func:`run_cycle` is what ``Tracker.update`` calls when every component of the tracker
has a compiled kernel: prediction (a single model or an IMM's mixing, mode-matched
prediction and combination), ego compensation, the sensor's prediction (the linear
sensor's, its diagonal noise or a range-dependent ``R_i`` per track and IMM mode; or the
polar radar's EKF or UKF, :mod:`trackfw.fast.polar`, its azimuth wrapped), the
candidate pairs (all of them, or a spatial grid pre-gate with the gate's reach beyond
``dense_pair_limit`` pairs, as ``PairSet.near_pairs``), cost, gate, association (GNN in
either gate order, cluster by cluster with the compiled assignment solver, NN, or PDA's
weights over each track's gated detections), Kalman correction (Joseph form; per mode
with likelihoods for an IMM; PDA's combined innovation), births and track
management (the paper's list update or M-of-N), in one call. The components' kernel
ids and parameters arrive in ``ci`` and ``cf`` (:mod:`trackfw.fast.layout`); the driver
names every kernel it runs, so numba caches it (a kernel passed as an argument would be
recompiled per process and cost microseconds per call).

A constant argument of a call to another compiled kernel is written ``np.int64(0)`` or
``np.bool_(True)``, and a counter that starts at zero and is then passed on starts as
``np.int64(0)``: numba compiles the callee once more for each literal it sees
(``Literal[int](0)``, also for a counter's first value during type inference), a whole
compilation of a large kernel for nothing (the cold compile lost some 100 s to them).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from trackfw.fast.algebra import cholesky, sandwich, solve_right_chol, whitened_sq
from trackfw.fast.jit import njit, view
from trackfw.fast.layout import (
    ASSOC_GNN,
    ASSOC_PDA,
    CF_BIRTH_GATE,
    CF_BIRTH_GATE_MAX,
    CF_BIRTH_VAR,
    CF_CONFIRM_MAX_SPEED,
    CF_ERR_BIRTH,
    CF_ERR_MU,
    CF_GATE,
    CF_GATE_CAP,
    CF_LERR_MARGIN,
    CF_MAX_COAST_S,
    CF_MIN_HIT_PROBABILITY,
    CF_MU0,
    CF_PDA_CLUTTER,
    CF_PDA_PD,
    CF_PDA_PG,
    CF_PI,
    CF_R,
    CF_REID_ACCEL,
    CF_REID_GAMMA,
    CF_REID_MIN_SPEED,
    CF_REID_STATIC_M,
    CF_REPORT_COAST,
    CF_UNMEASURED_VAR,
    CF_UNMODELLED_VAR,
    CI_ANGULAR,
    CI_ASSOC,
    CI_BIRTH_STATUS,
    CI_CONFIRM_GATE,
    CI_CONFIRM_HITS,
    CI_CONFIRM_WINDOW,
    CI_COST,
    CI_COST_COV,
    CI_DENSE_LIMIT,
    CI_E,
    CI_ERR_D,
    CI_ERR_IDX,
    CI_GATE,
    CI_GATE_COV,
    CI_LERR_D,
    CI_LERR_J,
    CI_M,
    CI_MANAGER,
    CI_MAX_MISSES,
    CI_MEAS,
    CI_MODELS,
    CI_MOTION,
    CI_N,
    CI_ORDER,
    CI_POS_X,
    CI_POS_Y,
    CI_R,
    CI_REID,
    CI_SENSOR,
    CI_VELOCITY,
    COST_NLL,
    COV_INNOVATION,
    GATE_CHI2,
    I_HISTORY,
    I_HITS,
    I_ID,
    I_MISSES,
    I_STATUS,
    INT_WIDTH,
    MANAGER_PAPER,
    MAX_ERR,
    MOTION_CT,
    MOTION_CV,
    MOTION_IMM,
    ORDER_AFTER,
    REID_LIKELIEST,
    REID_OFF,
    REID_UNIQUE,
    SCRATCH,
    SENSOR_POLAR,
    SENSOR_POLAR_UKF,
    VELOCITY_OVER_GROUND,
)
from trackfw.fast.lsap import linear_sum_assignment
from trackfw.fast.polar import measure_polar, measure_polar_rows, polar_birth, wrap_angle
from trackfw.fast.stages import (
    _combine_body,
    _measure_body,
    _measure_rows_body,
    add_error_columns,
    apply_ego,
    apply_ego_rows,
    combine,
    ego_map,
    error_laws,
    error_matrix,
    imm_predict_rows,
    lane_errors_per_track,
    measure,
    measure_los_rows,
    measure_rows,
    measure_rows_all,
    model_matrices,
    noise_at,
    noise_rows,
    predict_cv_packed,
    predict_errors,
    predict_model,
    range_noise,
    row_entries,
    sensor_map,
    state_map,
)

TENTATIVE, CONFIRMED, COASTING = 0, 1, 2
HISTORY_MASK = (1 << 52) - 1
LOG_2PI = math.log(2 * math.pi)


SQ = SCRATCH * SCRATCH


@njit
def float_width(n: int, r: int) -> int:
    return n + n * n + 2 + r * (n + n * n + 1)


@njit(refcounts=False)
def _chol_at(A: np.ndarray, i: int, Rn: np.ndarray, ir: int, add_noise: bool, L: np.ndarray,
             m: int) -> None:
    """Lower Cholesky factor ``L[i]`` of ``A[i]`` (plus the noise ``Rn[ir]`` with
    ``add_noise``)."""
    for a in range(m):
        for b in range(a + 1):
            s = A[i, a, b] + Rn[ir, a, b] if add_noise else A[i, a, b]
            for c in range(b):
                s -= L[i, a, c] * L[i, b, c]
            if a == b:
                L[i, a, a] = math.sqrt(s) if s > 0.0 else math.nan
            else:
                L[i, a, b] = s / L[i, b, b]
        for b in range(a + 1, m):
            L[i, a, b] = 0.0


@njit(refcounts=False)
def _chol4_rows(A: np.ndarray, N: int, Rn: np.ndarray, per_track: bool, add_noise: bool,
                L: np.ndarray) -> None:
    """:func:`_chol_at` for ``m = 4`` of every track ``i < N`` (the noise ``Rn[i]`` with
    ``per_track``, else ``Rn[0]``), in one call: a call per track passes three array
    structures."""
    for i in range(N):
        _chol4_body(A, i, Rn, i if per_track else 0, add_noise, L)


@njit(inline="always")
def _chol4_body(A: np.ndarray, i: int, Rn: np.ndarray, ir: int, add_noise: bool,
                L: np.ndarray) -> None:
    """:func:`_chol_at` for ``m = 4``, the entries in scalars (the same operations in
    the same order). The noise by its row ``ir`` (not a view ``Rn[ir]``: a view per track
    costs reference counts)."""
    a00, a10, a11 = A[i, 0, 0], A[i, 1, 0], A[i, 1, 1]
    a20, a21, a22 = A[i, 2, 0], A[i, 2, 1], A[i, 2, 2]
    a30, a31, a32, a33 = A[i, 3, 0], A[i, 3, 1], A[i, 3, 2], A[i, 3, 3]
    if add_noise:
        a00, a10, a11 = a00 + Rn[ir, 0, 0], a10 + Rn[ir, 1, 0], a11 + Rn[ir, 1, 1]
        a20, a21, a22 = a20 + Rn[ir, 2, 0], a21 + Rn[ir, 2, 1], a22 + Rn[ir, 2, 2]
        a30, a31 = a30 + Rn[ir, 3, 0], a31 + Rn[ir, 3, 1]
        a32, a33 = a32 + Rn[ir, 3, 2], a33 + Rn[ir, 3, 3]
    l00 = math.sqrt(a00) if a00 > 0.0 else math.nan
    l10 = a10 / l00
    s = a11 - l10 * l10
    l11 = math.sqrt(s) if s > 0.0 else math.nan
    l20 = a20 / l00
    l21 = (a21 - l20 * l10) / l11
    s = (a22 - l20 * l20) - l21 * l21
    l22 = math.sqrt(s) if s > 0.0 else math.nan
    l30 = a30 / l00
    l31 = (a31 - l30 * l10) / l11
    l32 = ((a32 - l30 * l20) - l31 * l21) / l22
    s = ((a33 - l30 * l30) - l31 * l31) - l32 * l32
    l33 = math.sqrt(s) if s > 0.0 else math.nan
    L[i, 0, 0], L[i, 0, 1], L[i, 0, 2], L[i, 0, 3] = l00, 0.0, 0.0, 0.0
    L[i, 1, 0], L[i, 1, 1], L[i, 1, 2], L[i, 1, 3] = l10, l11, 0.0, 0.0
    L[i, 2, 0], L[i, 2, 1], L[i, 2, 2], L[i, 2, 3] = l20, l21, l22, 0.0
    L[i, 3, 0], L[i, 3, 1], L[i, 3, 2], L[i, 3, 3] = l30, l31, l32, l33


@njit(refcounts=False)
def _d2(z: np.ndarray, j: int, zp: np.ndarray, i: int, L: np.ndarray, m: int,
        ang: int) -> float:
    """``y^T C^-1 y`` of ``y = z[j] - zp[i]`` (column ``ang`` an angle, wrapped; -1:
    none) with ``C = L[i] L[i]^T``: forward substitution in scalars, in the order of
    ``kalman.whitened_sq``."""
    return _d2_body(z, j, zp, i, L, m, ang)


@njit(refcounts=False)
def _nis_pairs(Pzz: np.ndarray, Rn: np.ndarray, per_track: bool, refactor: bool,
               Li: np.ndarray, z: np.ndarray, zp: np.ndarray, chosen_t: np.ndarray,
               chosen_d: np.ndarray, L: int, m: int, ang: int, nis: np.ndarray) -> None:
    """``nis[p]``: ``y^T S^-1 y`` of every chosen pair at the predicted state, with
    ``refactor`` the factor of ``S = Pzz + R`` (``Rn[i]`` with ``per_track``) into
    ``Li[i]`` first (the cost and gate used another covariance), in one call."""
    for p in range(L):
        i, j = chosen_t[p], chosen_d[p]
        if refactor:
            if m == 4:
                _chol4_body(Pzz, i, Rn, i if per_track else 0, True, Li)
            else:
                _chol_at(Pzz, i, Rn, i if per_track else 0, np.bool_(True), Li, m)
        nis[p] = _d2_body(z, j, zp, i, Li, m, ang)


@njit(inline="always")
def _innovation(z: np.ndarray, j: int, zp: np.ndarray, i: int, a: int, ang: int) -> float:
    """``z[j, a] - zp[i, a]``, wrapped to [-pi, pi) when column ``a`` is the angle
    ``ang`` (``kalman.wrap_angles``)."""
    y = z[j, a] - zp[i, a]
    return wrap_angle(y) if a == ang else y


@njit(inline="always")
def _d2_body(z: np.ndarray, j: int, zp: np.ndarray, i: int, L: np.ndarray, m: int,
             ang: int) -> float:
    """:func:`_d2`'s arithmetic."""
    w0 = _innovation(z, j, zp, i, 0, ang) / L[i, 0, 0]
    d2 = w0 * w0
    if m > 1:
        w1 = (_innovation(z, j, zp, i, 1, ang) - L[i, 1, 0] * w0) / L[i, 1, 1]
        d2 += w1 * w1
        if m > 2:
            w2 = (_innovation(z, j, zp, i, 2, ang) - (L[i, 2, 0] * w0 + L[i, 2, 1] * w1)
                  ) / L[i, 2, 2]
            d2 += w2 * w2
            if m > 3:
                w3 = (_innovation(z, j, zp, i, 3, ang) - (L[i, 3, 0] * w0 + L[i, 3, 1] * w1
                                                          + L[i, 3, 2] * w2)) / L[i, 3, 3]
                d2 += w3 * w3
    return d2


@njit(inline="always")
def _d2_4(y0: float, y1: float, y2: float, y3: float, l00: float, l10: float, l11: float,
          l20: float, l21: float, l22: float, l30: float, l31: float, l32: float,
          l33: float) -> float:
    """:func:`_d2` for four measured columns, of the residual ``y`` and the factor's
    entries held in scalars (the same operations in the same order)."""
    w0 = y0 / l00
    d2 = w0 * w0
    w1 = (y1 - l10 * w0) / l11
    d2 += w1 * w1
    w2 = (y2 - (l20 * w0 + l21 * w1)) / l22
    d2 += w2 * w2
    w3 = (y3 - (l30 * w0 + l31 * w1 + l32 * w2)) / l33
    d2 += w3 * w3
    return d2


@njit(refcounts=False)
def _cost_rows(z: np.ndarray, zp: np.ndarray, L: np.ndarray, N: int, M: int, m: int,
               ang: int, out: np.ndarray, logdet: np.ndarray, nll: bool) -> None:
    """:func:`_cost_row` of every track ``i`` into ``out[i * M:]`` (plus ``logdet[i]``
    with ``nll``), in one call."""
    for i in range(N):
        _cost_row(z, zp, L, i, M, m, ang, out, i * M, logdet[i], nll)


@njit(inline="always")
def _cost_row(z: np.ndarray, zp: np.ndarray, L: np.ndarray, i: int, M: int, m: int,
              ang: int, out: np.ndarray, k0: int, add: float, nll: bool) -> None:
    """``out[k0 + j]``: ``d2`` of track ``i`` and every detection ``j`` (plus ``add``
    with ``nll``); with four columns (none an angle: the linear sensor's) the track's
    quantities stay in registers."""
    if m != 4:
        for j in range(M):
            d2 = _d2(z, j, zp, i, L, m, ang)
            out[k0 + j] = d2 + add if nll else d2
        return
    p0, p1, p2, p3 = zp[i, 0], zp[i, 1], zp[i, 2], zp[i, 3]
    l00, l10, l11, l20, l21 = L[i, 0, 0], L[i, 1, 0], L[i, 1, 1], L[i, 2, 0], L[i, 2, 1]
    l22, l30, l31, l32, l33 = L[i, 2, 2], L[i, 3, 0], L[i, 3, 1], L[i, 3, 2], L[i, 3, 3]
    for j in range(M):
        d2 = _d2_4(z[j, 0] - p0, z[j, 1] - p1, z[j, 2] - p2, z[j, 3] - p3, l00, l10, l11,
                   l20, l21, l22, l30, l31, l32, l33)
        out[k0 + j] = d2 + add if nll else d2


@njit(refcounts=False)
def _gate_first_dense4(z: np.ndarray, zp: np.ndarray, Lg: np.ndarray, Lc: np.ndarray,
                       same: bool, logdet: np.ndarray, nll: bool, radius: np.ndarray,
                       has_reach: bool, px: int, py: int, gamma: float, N: int, M: int,
                       pt: np.ndarray, pd: np.ndarray, pc: np.ndarray,
                       pa: np.ndarray) -> int:
    """The gate-first candidates of every pair, four measured columns and the
    chi-square gate: the reach's bound, then ``d2 < gamma`` on ``Lg``, then the cost on
    ``Lc`` (the gate's ``d2`` itself when ``same``), as the general loop of
    :func:`run_cycle` but with each track's quantities in registers. Returns their
    number."""
    q = 0
    for i in range(N):
        p0, p1, p2, p3 = zp[i, 0], zp[i, 1], zp[i, 2], zp[i, 3]
        g00, g10, g11, g20, g21 = Lg[i, 0, 0], Lg[i, 1, 0], Lg[i, 1, 1], Lg[i, 2, 0], \
            Lg[i, 2, 1]
        g22, g30, g31, g32, g33 = Lg[i, 2, 2], Lg[i, 3, 0], Lg[i, 3, 1], Lg[i, 3, 2], \
            Lg[i, 3, 3]
        c00, c10, c11, c20, c21 = Lc[i, 0, 0], Lc[i, 1, 0], Lc[i, 1, 1], Lc[i, 2, 0], \
            Lc[i, 2, 1]
        c22, c30, c31, c32, c33 = Lc[i, 2, 2], Lc[i, 3, 0], Lc[i, 3, 1], Lc[i, 3, 2], \
            Lc[i, 3, 3]
        rx, ry, r2, add = zp[i, px], zp[i, py], radius[i] * radius[i], logdet[i]
        for j in range(M):
            if has_reach:
                dx, dy = z[j, px] - rx, z[j, py] - ry
                if dx * dx + dy * dy > r2:
                    continue
            y0, y1, y2, y3 = z[j, 0] - p0, z[j, 1] - p1, z[j, 2] - p2, z[j, 3] - p3
            dg = _d2_4(y0, y1, y2, y3, g00, g10, g11, g20, g21, g22, g30, g31, g32, g33)
            if not dg < gamma:
                continue
            d2 = dg if same else _d2_4(y0, y1, y2, y3, c00, c10, c11, c20, c21, c22, c30,
                                      c31, c32, c33)
            pa[q] = 1
            pc[q] = d2 + add if nll else d2
            pt[q] = i
            pd[q] = j
            q += 1
    return q


@njit(inline="always")
def _gain_body(X: np.ndarray, P: np.ndarray, i: int, y: np.ndarray, Pzz: np.ndarray,
               Pxz: np.ndarray, io: int, Rd: np.ndarray, Rn: np.ndarray, ir: int,
               full: bool, n: int, m: int, XU: np.ndarray, o: int, W: np.ndarray) -> None:
    """The part of ``kalman.gain_update`` both covariance forms share: the Cholesky
    factor of ``S = Pzz + R`` into ``W[0]`` (the reciprocals of its diagonal in
    ``W[4, 0]``), ``K = Pxz S^-1`` into ``W[1]``, ``x + K y`` into ``XU[o]`` and
    ``P - K Pxz^T`` (``(I - K H) P`` for a linear ``H``) into ``W[2]``."""
    for a in range(m):          # S = L L^T, 1 / L_aa in W[4, 0, a]
        for b in range(a + 1):
            if full:
                s = Pzz[io, a, b] + Rn[ir, a, b]
            else:
                s = Pzz[io, a, b] + (Rd[a] if a == b else 0.0)
            for c in range(b):
                s -= W[0, a, c] * W[0, b, c]
            if a == b:
                d = math.sqrt(s) if s > 0.0 else math.nan
                W[0, a, a] = d
                W[4, 0, a] = 1.0 / d
            else:
                W[0, a, b] = s * W[4, 0, b]
    for r_ in range(n):         # K = Pxz S^-1
        for a in range(m):
            s = Pxz[io, r_, a]
            for b in range(a):
                s -= W[0, a, b] * W[1, r_, b]
            W[1, r_, a] = s * W[4, 0, a]
        for a in range(m - 1, -1, -1):
            s = W[1, r_, a]
            for b in range(a + 1, m):
                s -= W[0, b, a] * W[1, r_, b]
            W[1, r_, a] = s * W[4, 0, a]
    for a in range(n):
        acc = 0.0
        for j in range(m):
            acc += W[1, a, j] * y[j]
        XU[o, a] = X[i, a] + acc
    for a in range(n):          # P - K Pxz^T
        for c in range(n):
            acc = 0.0
            for j in range(m):
                acc += W[1, a, j] * Pxz[io, c, j]
            W[2, a, c] = P[i, a, c] - acc


@njit(inline="always")
def _joseph_body(X: np.ndarray, P: np.ndarray, i: int, y: np.ndarray, Pzz: np.ndarray,
                 Pxz: np.ndarray, io: int, Rd: np.ndarray, Rn: np.ndarray, ir: int,
                 full: bool, Hf: np.ndarray, Hc: np.ndarray, Hv: np.ndarray, h_rows: bool,
                 n: int, m: int, XU: np.ndarray, PU: np.ndarray, o: int,
                 W: np.ndarray) -> None:
    """``kalman.gain_update`` with ``H``: ``S = Pzz + R`` (``R`` the diagonal ``Rd``, or
    with ``full`` the matrix ``Rn[ir]``), ``K = Pxz S^-1``, ``x + K y`` and the Joseph form
    ``(I - K H) P (I - K H)^T + K R K^T`` of ``X[i], P[i]`` (prediction row ``io``) into
    ``XU[o], PU[o]``. In fewer products: with ``H P = Pxz^T``, ``B = P - K Pxz^T`` is
    ``(I - K H) P``, and the Joseph form is ``B - (B H^T - K R) K^T``, symmetrised; with
    ``h_rows`` ``B H^T`` takes the (at most two) entries of each row of ``H``, columns
    ``Hc[j]`` and values ``Hv[j]`` (:func:`~trackfw.fast.stages.row_entries`). The
    triangular solves multiply by the reciprocals of the factor's diagonal. Leaves the
    Cholesky factor of ``S`` in ``W[0]`` (``W`` (5, SCRATCH, SCRATCH) scratch)."""
    _gain_body(X, P, i, y, Pzz, Pxz, io, Rd, Rn, ir, full, n, m, XU, o, W)
    for a in range(n):          # D = B H^T - K R
        for j in range(m):
            if h_rows:
                acc = 0.0 + W[2, a, Hc[j, 0]] * Hv[j, 0]
                if Hc[j, 1] >= 0:
                    acc += W[2, a, Hc[j, 1]] * Hv[j, 1]
            else:
                acc = 0.0
                for c in range(n):
                    if Hf[j, c] != 0.0:
                        acc += W[2, a, c] * Hf[j, c]
            if full:
                kr = 0.0
                for c in range(m):
                    kr += W[1, a, c] * Rn[ir, c, j]
                W[3, a, j] = acc - kr
            else:
                W[3, a, j] = acc - W[1, a, j] * Rd[j]
    for a in range(n):
        for b in range(a, n):
            acc = 0.0
            for j in range(m):
                acc += W[3, a, j] * W[1, b, j]
            v = W[2, a, b] - acc
            if b > a:
                acc = 0.0
                for j in range(m):
                    acc += W[3, b, j] * W[1, a, j]
                v = 0.5 * (v + (W[2, b, a] - acc))
            PU[o, a, b] = v
            PU[o, b, a] = v


@njit(inline="always")
def _bh_entry(W: np.ndarray, a: int, c0: int, c1: int, v0: float, v1: float) -> float:
    """Entry ``(a, j)`` of ``B H^T`` (``B`` in ``W[2]``) for the row ``j`` of ``H`` by its
    entries: columns ``c0`` and ``c1`` (-1: none), values ``v0``, ``v1``."""
    acc = 0.0 + W[2, a, c0] * v0
    if c1 >= 0:
        acc += W[2, a, c1] * v1
    return acc


@njit(inline="always")
def _joseph4_body(X: np.ndarray, P: np.ndarray, i: int, y: np.ndarray, Pzz: np.ndarray,
                  Pxz: np.ndarray, io: int, Rd: np.ndarray, Hc: np.ndarray, Hv: np.ndarray,
                  n: int, XU: np.ndarray, PU: np.ndarray, o: int, W: np.ndarray) -> None:
    """:func:`_joseph_body` for four measured columns, the diagonal noise ``Rd`` and ``H``
    by its row entries (``h_rows``): the same operations in the same order, with what
    each loop reads again and again (the factor of ``S``, a row of ``K``, ``H``) held in
    scalars. The compiler cannot tell that the scratch ``W`` does not overlap the arrays
    it reads, so it would load them again after every write."""
    # S = Pzz + R = L L^T
    s00 = Pzz[io, 0, 0] + Rd[0]
    l00 = math.sqrt(s00) if s00 > 0.0 else math.nan
    q0 = 1.0 / l00
    l10 = (Pzz[io, 1, 0] + 0.0) * q0
    s11 = Pzz[io, 1, 1] + Rd[1] - l10 * l10
    l11 = math.sqrt(s11) if s11 > 0.0 else math.nan
    q1 = 1.0 / l11
    l20 = (Pzz[io, 2, 0] + 0.0) * q0
    l21 = (Pzz[io, 2, 1] + 0.0 - l20 * l10) * q1
    s22 = Pzz[io, 2, 2] + Rd[2] - l20 * l20 - l21 * l21
    l22 = math.sqrt(s22) if s22 > 0.0 else math.nan
    q2 = 1.0 / l22
    l30 = (Pzz[io, 3, 0] + 0.0) * q0
    l31 = (Pzz[io, 3, 1] + 0.0 - l30 * l10) * q1
    l32 = (Pzz[io, 3, 2] + 0.0 - l30 * l20 - l31 * l21) * q2
    s33 = Pzz[io, 3, 3] + Rd[3] - l30 * l30 - l31 * l31 - l32 * l32
    l33 = math.sqrt(s33) if s33 > 0.0 else math.nan
    q3 = 1.0 / l33
    W[0, 0, 0], W[0, 1, 0], W[0, 1, 1] = l00, l10, l11
    W[0, 2, 0], W[0, 2, 1], W[0, 2, 2] = l20, l21, l22
    W[0, 3, 0], W[0, 3, 1], W[0, 3, 2], W[0, 3, 3] = l30, l31, l32, l33
    W[4, 0, 0], W[4, 0, 1], W[4, 0, 2], W[4, 0, 3] = q0, q1, q2, q3
    y0, y1, y2, y3 = y[0], y[1], y[2], y[3]
    for r_ in range(n):         # K = Pxz S^-1: L w = Pxz^T's column, then L^T k = w
        w0 = Pxz[io, r_, 0] * q0
        w1 = (Pxz[io, r_, 1] - l10 * w0) * q1
        w2 = (Pxz[io, r_, 2] - l20 * w0 - l21 * w1) * q2
        w3 = (Pxz[io, r_, 3] - l30 * w0 - l31 * w1 - l32 * w2) * q3
        k3 = w3 * q3
        k2 = (w2 - l32 * k3) * q2
        k1 = (w1 - l21 * k2 - l31 * k3) * q1
        k0 = (w0 - l10 * k1 - l20 * k2 - l30 * k3) * q0
        W[1, r_, 0], W[1, r_, 1], W[1, r_, 2], W[1, r_, 3] = k0, k1, k2, k3
        XU[o, r_] = X[i, r_] + (0.0 + k0 * y0 + k1 * y1 + k2 * y2 + k3 * y3)
    for a in range(n):          # B = P - K Pxz^T
        k0, k1, k2, k3 = W[1, a, 0], W[1, a, 1], W[1, a, 2], W[1, a, 3]
        for c in range(n):
            W[2, a, c] = P[i, a, c] - (0.0 + k0 * Pxz[io, c, 0] + k1 * Pxz[io, c, 1]
                                       + k2 * Pxz[io, c, 2] + k3 * Pxz[io, c, 3])
    c00, c01, c10, c11 = Hc[0, 0], Hc[0, 1], Hc[1, 0], Hc[1, 1]
    c20, c21, c30, c31 = Hc[2, 0], Hc[2, 1], Hc[3, 0], Hc[3, 1]
    v00, v01, v10, v11 = Hv[0, 0], Hv[0, 1], Hv[1, 0], Hv[1, 1]
    v20, v21, v30, v31 = Hv[2, 0], Hv[2, 1], Hv[3, 0], Hv[3, 1]
    r0, r1, r2, r3 = Rd[0], Rd[1], Rd[2], Rd[3]
    for a in range(n):          # D = B H^T - K R
        W[3, a, 0] = _bh_entry(W, a, c00, c01, v00, v01) - W[1, a, 0] * r0
        W[3, a, 1] = _bh_entry(W, a, c10, c11, v10, v11) - W[1, a, 1] * r1
        W[3, a, 2] = _bh_entry(W, a, c20, c21, v20, v21) - W[1, a, 2] * r2
        W[3, a, 3] = _bh_entry(W, a, c30, c31, v30, v31) - W[1, a, 3] * r3
    for a in range(n):          # B - D K^T, symmetrised
        da0, da1, da2, da3 = W[3, a, 0], W[3, a, 1], W[3, a, 2], W[3, a, 3]
        ka0, ka1, ka2, ka3 = W[1, a, 0], W[1, a, 1], W[1, a, 2], W[1, a, 3]
        for b in range(a, n):
            v = W[2, a, b] - (0.0 + da0 * W[1, b, 0] + da1 * W[1, b, 1]
                              + da2 * W[1, b, 2] + da3 * W[1, b, 3])
            if b > a:
                v = 0.5 * (v + (W[2, b, a] - (0.0 + W[3, b, 0] * ka0 + W[3, b, 1] * ka1
                                               + W[3, b, 2] * ka2 + W[3, b, 3] * ka3)))
            PU[o, a, b] = v
            PU[o, b, a] = v


@njit(refcounts=False)
def _joseph(X: np.ndarray, P: np.ndarray, i: int, y: np.ndarray, Pzz: np.ndarray,
            Pxz: np.ndarray, io: int, Rd: np.ndarray, Rn: np.ndarray, ir: int, full: bool,
            Hf: np.ndarray, Hc: np.ndarray, Hv: np.ndarray, h_rows: bool, n: int, m: int,
            XU: np.ndarray, PU: np.ndarray, o: int, W: np.ndarray) -> None:
    """:func:`_joseph_body` with the diagonal noise ``Rd`` or (``full``, a range-dependent
    sensor noise) the matrix ``Rn[ir]``: an IMM mode's update (a lone model's are
    :func:`_joseph_rows`), with constant loop bounds for 7 and 5 states (tracker=best,
    tracker=best_white) and 4 measured columns, which the compiler unrolls (each size
    unrolled costs its own compilation), by :func:`_joseph4_body` when ``H`` is given by
    its row entries and ``R`` is diagonal (a lidar's)."""
    if full:
        if n == 7 and m == 4:
            _joseph_body(X, P, i, y, Pzz, Pxz, io, Rd, Rn, ir, True, Hf, Hc, Hv, h_rows, 7, 4,
                         XU, PU, o, W)
        elif n == 5 and m == 4:
            _joseph_body(X, P, i, y, Pzz, Pxz, io, Rd, Rn, ir, True, Hf, Hc, Hv, h_rows, 5, 4,
                         XU, PU, o, W)
        else:
            _joseph_body(X, P, i, y, Pzz, Pxz, io, Rd, Rn, ir, True, Hf, Hc, Hv, h_rows, n, m,
                         XU, PU, o, W)
    elif n == 7 and m == 4 and h_rows:
        _joseph4_body(X, P, i, y, Pzz, Pxz, io, Rd, Hc, Hv, 7, XU, PU, o, W)
    elif n == 5 and m == 4 and h_rows:
        _joseph4_body(X, P, i, y, Pzz, Pxz, io, Rd, Hc, Hv, 5, XU, PU, o, W)
    elif n == 7 and m == 4:
        _joseph_body(X, P, i, y, Pzz, Pxz, io, Rd, Rn, ir, False, Hf, Hc, Hv, h_rows, 7, 4,
                     XU, PU, o, W)
    elif n == 5 and m == 4:
        _joseph_body(X, P, i, y, Pzz, Pxz, io, Rd, Rn, ir, False, Hf, Hc, Hv, h_rows, 5, 4,
                     XU, PU, o, W)
    else:
        _joseph_body(X, P, i, y, Pzz, Pxz, io, Rd, Rn, ir, False, Hf, Hc, Hv, h_rows, n, m,
                     XU, PU, o, W)


@njit(inline="always")
def _joseph44(X: np.ndarray, P: np.ndarray, i: int, y0: float, y1: float, y2: float,
              y3: float, Pzz: np.ndarray, Pxz: np.ndarray, io: int, rd0: float, rd1: float,
              rd2: float, rd3: float, hv0: float, hv1: float, hv2: float, hv3: float,
              XU: np.ndarray, PU: np.ndarray, o: int) -> None:
    """:func:`_joseph_body` for 4 states, 4 measured columns, the diagonal noise
    ``rd0 .. rd3`` and a diagonal ``H`` (``hv0 .. hv3``: the paper's lidar and radar,
    ``H = I``), every entry in a scalar: the same operations in the same order, without
    the scratch matrices (which the compiler must store and reload, not knowing that
    they do not overlap the tracks' arrays). Writes only ``XU[o], PU[o]``."""
    # S = Pzz + R = L L^T (the reciprocals of L's diagonal in r0 .. r3)
    s = Pzz[io, 0, 0] + rd0
    l00 = math.sqrt(s) if s > 0.0 else math.nan
    r0 = 1.0 / l00
    s = Pzz[io, 1, 0] + 0.0
    l10 = s * r0
    s = Pzz[io, 1, 1] + rd1
    s -= l10 * l10
    l11 = math.sqrt(s) if s > 0.0 else math.nan
    r1 = 1.0 / l11
    s = Pzz[io, 2, 0] + 0.0
    l20 = s * r0
    s = Pzz[io, 2, 1] + 0.0
    s -= l20 * l10
    l21 = s * r1
    s = Pzz[io, 2, 2] + rd2
    s -= l20 * l20
    s -= l21 * l21
    l22 = math.sqrt(s) if s > 0.0 else math.nan
    r2 = 1.0 / l22
    s = Pzz[io, 3, 0] + 0.0
    l30 = s * r0
    s = Pzz[io, 3, 1] + 0.0
    s -= l30 * l10
    l31 = s * r1
    s = Pzz[io, 3, 2] + 0.0
    s -= l30 * l20
    s -= l31 * l21
    l32 = s * r2
    s = Pzz[io, 3, 3] + rd3
    s -= l30 * l30
    s -= l31 * l31
    s -= l32 * l32
    l33 = math.sqrt(s) if s > 0.0 else math.nan
    r3 = 1.0 / l33
    p00, p01, p02, p03 = Pxz[io, 0, 0], Pxz[io, 0, 1], Pxz[io, 0, 2], Pxz[io, 0, 3]
    p10, p11, p12, p13 = Pxz[io, 1, 0], Pxz[io, 1, 1], Pxz[io, 1, 2], Pxz[io, 1, 3]
    p20, p21, p22, p23 = Pxz[io, 2, 0], Pxz[io, 2, 1], Pxz[io, 2, 2], Pxz[io, 2, 3]
    p30, p31, p32, p33 = Pxz[io, 3, 0], Pxz[io, 3, 1], Pxz[io, 3, 2], Pxz[io, 3, 3]
    # K = Pxz S^-1, row by row: L w = Pxz^T's column, then L^T k = w
    k00 = p00 * r0
    k01 = (p01 - l10 * k00) * r1
    k02 = ((p02 - l20 * k00) - l21 * k01) * r2
    k03 = (((p03 - l30 * k00) - l31 * k01) - l32 * k02) * r3
    k03 = k03 * r3
    k02 = (k02 - l32 * k03) * r2
    k01 = ((k01 - l21 * k02) - l31 * k03) * r1
    k00 = (((k00 - l10 * k01) - l20 * k02) - l30 * k03) * r0
    k10 = p10 * r0
    k11 = (p11 - l10 * k10) * r1
    k12 = ((p12 - l20 * k10) - l21 * k11) * r2
    k13 = (((p13 - l30 * k10) - l31 * k11) - l32 * k12) * r3
    k13 = k13 * r3
    k12 = (k12 - l32 * k13) * r2
    k11 = ((k11 - l21 * k12) - l31 * k13) * r1
    k10 = (((k10 - l10 * k11) - l20 * k12) - l30 * k13) * r0
    k20 = p20 * r0
    k21 = (p21 - l10 * k20) * r1
    k22 = ((p22 - l20 * k20) - l21 * k21) * r2
    k23 = (((p23 - l30 * k20) - l31 * k21) - l32 * k22) * r3
    k23 = k23 * r3
    k22 = (k22 - l32 * k23) * r2
    k21 = ((k21 - l21 * k22) - l31 * k23) * r1
    k20 = (((k20 - l10 * k21) - l20 * k22) - l30 * k23) * r0
    k30 = p30 * r0
    k31 = (p31 - l10 * k30) * r1
    k32 = ((p32 - l20 * k30) - l21 * k31) * r2
    k33 = (((p33 - l30 * k30) - l31 * k31) - l32 * k32) * r3
    k33 = k33 * r3
    k32 = (k32 - l32 * k33) * r2
    k31 = ((k31 - l21 * k32) - l31 * k33) * r1
    k30 = (((k30 - l10 * k31) - l20 * k32) - l30 * k33) * r0
    # x + K y
    x0 = X[i, 0] + ((((0.0 + k00 * y0) + k01 * y1) + k02 * y2) + k03 * y3)
    x1 = X[i, 1] + ((((0.0 + k10 * y0) + k11 * y1) + k12 * y2) + k13 * y3)
    x2 = X[i, 2] + ((((0.0 + k20 * y0) + k21 * y1) + k22 * y2) + k23 * y3)
    x3 = X[i, 3] + ((((0.0 + k30 * y0) + k31 * y1) + k32 * y2) + k33 * y3)
    # B = P - K Pxz^T
    b00 = P[i, 0, 0] - ((((0.0 + k00 * p00) + k01 * p01) + k02 * p02)
                           + k03 * p03)
    b01 = P[i, 0, 1] - ((((0.0 + k00 * p10) + k01 * p11) + k02 * p12)
                           + k03 * p13)
    b02 = P[i, 0, 2] - ((((0.0 + k00 * p20) + k01 * p21) + k02 * p22)
                           + k03 * p23)
    b03 = P[i, 0, 3] - ((((0.0 + k00 * p30) + k01 * p31) + k02 * p32)
                           + k03 * p33)
    b10 = P[i, 1, 0] - ((((0.0 + k10 * p00) + k11 * p01) + k12 * p02)
                           + k13 * p03)
    b11 = P[i, 1, 1] - ((((0.0 + k10 * p10) + k11 * p11) + k12 * p12)
                           + k13 * p13)
    b12 = P[i, 1, 2] - ((((0.0 + k10 * p20) + k11 * p21) + k12 * p22)
                           + k13 * p23)
    b13 = P[i, 1, 3] - ((((0.0 + k10 * p30) + k11 * p31) + k12 * p32)
                           + k13 * p33)
    b20 = P[i, 2, 0] - ((((0.0 + k20 * p00) + k21 * p01) + k22 * p02)
                           + k23 * p03)
    b21 = P[i, 2, 1] - ((((0.0 + k20 * p10) + k21 * p11) + k22 * p12)
                           + k23 * p13)
    b22 = P[i, 2, 2] - ((((0.0 + k20 * p20) + k21 * p21) + k22 * p22)
                           + k23 * p23)
    b23 = P[i, 2, 3] - ((((0.0 + k20 * p30) + k21 * p31) + k22 * p32)
                           + k23 * p33)
    b30 = P[i, 3, 0] - ((((0.0 + k30 * p00) + k31 * p01) + k32 * p02)
                           + k33 * p03)
    b31 = P[i, 3, 1] - ((((0.0 + k30 * p10) + k31 * p11) + k32 * p12)
                           + k33 * p13)
    b32 = P[i, 3, 2] - ((((0.0 + k30 * p20) + k31 * p21) + k32 * p22)
                           + k33 * p23)
    b33 = P[i, 3, 3] - ((((0.0 + k30 * p30) + k31 * p31) + k32 * p32)
                           + k33 * p33)
    # D = B H^T - K R
    d00 = (0.0 + b00 * hv0) - k00 * rd0
    d01 = (0.0 + b01 * hv1) - k01 * rd1
    d02 = (0.0 + b02 * hv2) - k02 * rd2
    d03 = (0.0 + b03 * hv3) - k03 * rd3
    d10 = (0.0 + b10 * hv0) - k10 * rd0
    d11 = (0.0 + b11 * hv1) - k11 * rd1
    d12 = (0.0 + b12 * hv2) - k12 * rd2
    d13 = (0.0 + b13 * hv3) - k13 * rd3
    d20 = (0.0 + b20 * hv0) - k20 * rd0
    d21 = (0.0 + b21 * hv1) - k21 * rd1
    d22 = (0.0 + b22 * hv2) - k22 * rd2
    d23 = (0.0 + b23 * hv3) - k23 * rd3
    d30 = (0.0 + b30 * hv0) - k30 * rd0
    d31 = (0.0 + b31 * hv1) - k31 * rd1
    d32 = (0.0 + b32 * hv2) - k32 * rd2
    d33 = (0.0 + b33 * hv3) - k33 * rd3
    XU[o, 0], XU[o, 1], XU[o, 2], XU[o, 3] = x0, x1, x2, x3
    # B - D K^T, symmetrised
    v = b00 - ((((0.0 + d00 * k00) + d01 * k01) + d02 * k02) + d03 * k03)
    PU[o, 0, 0] = v
    v = b01 - ((((0.0 + d00 * k10) + d01 * k11) + d02 * k12) + d03 * k13)
    v = 0.5 * (v + (b10 - ((((0.0 + d10 * k00) + d11 * k01) + d12 * k02)
                         + d13 * k03)))
    PU[o, 0, 1] = v
    PU[o, 1, 0] = v
    v = b02 - ((((0.0 + d00 * k20) + d01 * k21) + d02 * k22) + d03 * k23)
    v = 0.5 * (v + (b20 - ((((0.0 + d20 * k00) + d21 * k01) + d22 * k02)
                         + d23 * k03)))
    PU[o, 0, 2] = v
    PU[o, 2, 0] = v
    v = b03 - ((((0.0 + d00 * k30) + d01 * k31) + d02 * k32) + d03 * k33)
    v = 0.5 * (v + (b30 - ((((0.0 + d30 * k00) + d31 * k01) + d32 * k02)
                         + d33 * k03)))
    PU[o, 0, 3] = v
    PU[o, 3, 0] = v
    v = b11 - ((((0.0 + d10 * k10) + d11 * k11) + d12 * k12) + d13 * k13)
    PU[o, 1, 1] = v
    v = b12 - ((((0.0 + d10 * k20) + d11 * k21) + d12 * k22) + d13 * k23)
    v = 0.5 * (v + (b21 - ((((0.0 + d20 * k10) + d21 * k11) + d22 * k12)
                         + d23 * k13)))
    PU[o, 1, 2] = v
    PU[o, 2, 1] = v
    v = b13 - ((((0.0 + d10 * k30) + d11 * k31) + d12 * k32) + d13 * k33)
    v = 0.5 * (v + (b31 - ((((0.0 + d30 * k10) + d31 * k11) + d32 * k12)
                         + d33 * k13)))
    PU[o, 1, 3] = v
    PU[o, 3, 1] = v
    v = b22 - ((((0.0 + d20 * k20) + d21 * k21) + d22 * k22) + d23 * k23)
    PU[o, 2, 2] = v
    v = b23 - ((((0.0 + d20 * k30) + d21 * k31) + d22 * k32) + d23 * k33)
    v = 0.5 * (v + (b32 - ((((0.0 + d30 * k20) + d31 * k21) + d32 * k22)
                         + d33 * k23)))
    PU[o, 2, 3] = v
    PU[o, 3, 2] = v
    v = b33 - ((((0.0 + d30 * k30) + d31 * k31) + d32 * k32) + d33 * k33)
    PU[o, 3, 3] = v


@njit(inline="always")
def _joseph_pairs(X: np.ndarray, P: np.ndarray, chosen_t: np.ndarray, chosen_d: np.ndarray,
                  L: int, z: np.ndarray, zp: np.ndarray, y: np.ndarray, Pzz: np.ndarray,
                  Pxz: np.ndarray, Rd: np.ndarray, Rn: np.ndarray, full: bool,
                  Hf: np.ndarray, Hc: np.ndarray, Hv: np.ndarray, h_rows: bool, n: int,
                  m: int, XU: np.ndarray, PU: np.ndarray, W: np.ndarray) -> None:
    """:func:`_joseph_rows`' loop."""
    for p in range(L):
        i, j = chosen_t[p], chosen_d[p]
        for a in range(m):
            y[a] = z[j, a] - zp[i, a]
        _joseph_body(X, P, i, y, Pzz, Pxz, i, Rd, Rn, i if full else 0, full, Hf, Hc, Hv,
                     h_rows, n, m, XU, PU, p, W)


@njit(refcounts=False)
def _joseph_rows(X: np.ndarray, P: np.ndarray, chosen_t: np.ndarray, chosen_d: np.ndarray,
                 L: int, z: np.ndarray, zp: np.ndarray, y: np.ndarray, Pzz: np.ndarray,
                 Pxz: np.ndarray, Rd: np.ndarray, Rn: np.ndarray, full: bool,
                 Hf: np.ndarray, Hc: np.ndarray, Hv: np.ndarray, h_rows: bool, n: int,
                 m: int, XU: np.ndarray, PU: np.ndarray, W: np.ndarray) -> None:
    """:func:`_joseph` of every chosen pair ``p`` (track ``chosen_t[p]``, detection
    ``chosen_d[p]``, ``y = z - zp``; the noise ``Rn[i]`` with ``full``) into ``XU[p],
    PU[p]``, in one call: a call per pair passes thirteen array structures (some 130
    words), which cost about as much as the update itself. Constant loop bounds for
    4 states and 4 measured columns (a lone model's; the IMM updates per mode), and the
    closed form :func:`_joseph44` when ``H`` is diagonal."""
    diagonal = h_rows and n == 4 and m == 4 and not full
    for j in range(m if diagonal else 0):
        diagonal = diagonal and Hc[j, 0] == j and Hc[j, 1] < 0
    if diagonal:
        rd0, rd1, rd2, rd3 = Rd[0], Rd[1], Rd[2], Rd[3]
        hv0, hv1, hv2, hv3 = Hv[0, 0], Hv[1, 0], Hv[2, 0], Hv[3, 0]
        for p in range(L):
            i, j = chosen_t[p], chosen_d[p]
            _joseph44(X, P, i, z[j, 0] - zp[i, 0], z[j, 1] - zp[i, 1], z[j, 2] - zp[i, 2],
                      z[j, 3] - zp[i, 3], Pzz, Pxz, i, rd0, rd1, rd2, rd3, hv0, hv1, hv2,
                      hv3, XU, PU, p)
    elif n == 4 and m == 4 and not full:
        _joseph_pairs(X, P, chosen_t, chosen_d, L, z, zp, y, Pzz, Pxz, Rd, Rn, False, Hf,
                      Hc, Hv, h_rows, 4, 4, XU, PU, W)
    elif n == 4 and m == 4:
        _joseph_pairs(X, P, chosen_t, chosen_d, L, z, zp, y, Pzz, Pxz, Rd, Rn, True, Hf,
                      Hc, Hv, h_rows, 4, 4, XU, PU, W)
    else:
        _joseph_pairs(X, P, chosen_t, chosen_d, L, z, zp, y, Pzz, Pxz, Rd, Rn, full, Hf,
                      Hc, Hv, h_rows, n, m, XU, PU, W)


@njit(refcounts=False)
def _general_update(X: np.ndarray, P: np.ndarray, i: int, y: np.ndarray, Pzz: np.ndarray,
                    Pxz: np.ndarray, io: int, Rd: np.ndarray, Rn: np.ndarray, ir: int,
                    full: bool, n: int, m: int, XU: np.ndarray, PU: np.ndarray, o: int,
                    W: np.ndarray) -> None:
    """``kalman.gain_update`` without ``H`` (a measurement matrix per track: the
    line-of-sight error states): ``x + K y`` and ``P - K S K^T = P - K Pxz^T``,
    symmetrised, as :func:`_joseph_body` leaves them (the factor of ``S`` in ``W[0]``, the
    reciprocals of its diagonal in ``W[4, 0]``, ``K`` in ``W[1]``); constant loop bounds
    for 7 states and 4 measured columns with ``full`` (tracker=best's radar)."""
    if full and n == 7 and m == 4:
        _general_body(X, P, i, y, Pzz, Pxz, io, Rd, Rn, ir, True, 7, 4, XU, PU, o, W)
    else:
        _general_body(X, P, i, y, Pzz, Pxz, io, Rd, Rn, ir, full, n, m, XU, PU, o, W)


@njit(inline="always")
def _general_body(X: np.ndarray, P: np.ndarray, i: int, y: np.ndarray, Pzz: np.ndarray,
                  Pxz: np.ndarray, io: int, Rd: np.ndarray, Rn: np.ndarray, ir: int,
                  full: bool, n: int, m: int, XU: np.ndarray, PU: np.ndarray, o: int,
                  W: np.ndarray) -> None:
    """:func:`_general_update`'s arithmetic."""
    _gain_body(X, P, i, y, Pzz, Pxz, io, Rd, Rn, ir, full, n, m, XU, o, W)
    for a in range(n):
        for b in range(a, n):
            v = 0.5 * (W[2, a, b] + W[2, b, a])
            PU[o, a, b] = v
            PU[o, b, a] = v


@njit(inline="always")
def _imm_update_pair(ci: np.ndarray, cf: np.ndarray, chosen_t: np.ndarray,
                     chosen_d: np.ndarray, p: int, z: np.ndarray, MX: np.ndarray,
                     MP: np.ndarray, C: np.ndarray, r: int, n: int, m: int, los: bool,
                     h_rows: bool, per_track: bool, e0: int, e1: int, Bl: np.ndarray,
                     Hf: np.ndarray, Hl: np.ndarray, Hc: np.ndarray, Hv: np.ndarray,
                     zc: np.ndarray, Rd: np.ndarray, Rn: np.ndarray, scratch: Any,
                     XU: np.ndarray, PU: np.ndarray, inlined: bool) -> None:
    """:func:`_imm_update_pairs` of pair ``p`` (``inlined``: the stages' bodies inlined,
    two modes, ``n`` and ``m`` constants; ``scratch``: ``zq, Pzq, Pxq, yv, Rq, xq, Pq, W,
    ll`` in a tuple, as an inlined function takes at most 30 arguments)."""
    zq, Pzq, Pxq, yv, Rq, xq, Pq, W, ll = scratch
    i, j = chosen_t[p], chosen_d[p]
    mxi, mpi = MX[i], MP[i]
    for q in range(r):
        if los:     # B at the mode's own state, as the numpy path's measure(modes)
            error_matrix(ci, mxi[q, e0], mxi[q, e1], Bl)
            add_error_columns(ci, Hf, Bl, m, Hl)
            if inlined:
                _measure_body(Hl, zc, mxi, mpi, q, zq, Pzq, Pxq, 0, n, m)
            else:
                measure(Hl, zc, mxi, mpi, q, zq, Pzq, Pxq, np.int64(0), n, m)
        elif h_rows and inlined:
            _measure_rows_body(Hc, Hv, zc, mxi, mpi, q, zq, Pzq, Pxq, 0, n, m)
        elif h_rows:
            measure_rows(Hc, Hv, zc, mxi, mpi, q, zq, Pzq, Pxq, 0, n, m)
        else:
            measure(Hf, zc, mxi, mpi, q, zq, Pzq, Pxq, np.int64(0), n, m)
        for a in range(m):
            yv[a] = z[j, a] - zq[0, a]
        if per_track:   # R at the mode's own state, as the numpy path's measure(modes)
            noise_at(ci, cf, m, mxi[q, e0], mxi[q, e1], Rq, 0)
        if los and inlined:
            _general_body(mxi, mpi, q, yv, Pzq, Pxq, 0, Rd, Rq if per_track else Rn, 0,
                          per_track, n, m, xq, Pq, 0, W)
        elif los:
            _general_update(mxi, mpi, q, yv, Pzq, Pxq, np.int64(0), Rd,
                            Rq if per_track else Rn, np.int64(0), per_track, n, m, xq,
                            Pq, np.int64(0), W)
        elif h_rows and inlined:    # H by its rows, as measured above
            _joseph4_body(mxi, mpi, q, yv, Pzq, Pxq, 0, Rd, Hc, Hv, n, xq, Pq, 0, W)
        else:
            _joseph(mxi, mpi, q, yv, Pzq, Pxq, 0, Rd, Rq if per_track else Rn, 0,
                    per_track, Hf, Hc, Hv, h_rows, n, m, xq, Pq, 0, W)
        _corrected_mode(W, yv, m, xq, Pq, MX, MP, i, q, n, ll)
    _posterior(C, i, r, ll)
    if inlined:
        _combine_body(C, i, MX, MP, i, 2, n, XU, PU, p)
    else:
        combine(C, i, MX, MP, i, r, n, XU, PU, p)


@njit(inline="always")
def _corrected_mode(W: np.ndarray, yv: np.ndarray, m: int, xq: np.ndarray, Pq: np.ndarray,
                    MX: np.ndarray, MP: np.ndarray, i: int, q: int, n: int,
                    ll: np.ndarray) -> None:
    """Mode ``q`` of track ``i`` corrected (``xq[0], Pq[0]``) into ``MX[i, q], MP[i, q]``,
    its log-likelihood into ``ll[q]``."""
    ll[q] = _mode_log_likelihood(W, yv, m)
    for a in range(n):
        MX[i, q, a] = xq[0, a]
        for b in range(n):
            MP[i, q, a, b] = Pq[0, a, b]


@njit(inline="always")
def _mode_log_likelihood(W: np.ndarray, yv: np.ndarray, m: int) -> float:
    """``log N(y; 0, S)`` of a mode's innovation ``yv``, whitened by the factor of ``S``
    an update left in ``W[0]`` (and the reciprocals of its diagonal in ``W[4, 0]``)."""
    d2 = 0.0
    det_l = 1.0
    for a in range(m):
        s = 0.0
        for b in range(a):
            s += W[0, a, b] * W[1, SCRATCH - 1, b]
        W[1, SCRATCH - 1, a] = (yv[a] - s) * W[4, 0, a]
        d2 += W[1, SCRATCH - 1, a] * W[1, SCRATCH - 1, a]
        det_l *= W[0, a, a]
    return -0.5 * (d2 + 2.0 * math.log(det_l) + m * LOG_2PI)


@njit(inline="always")
def _posterior(C: np.ndarray, i: int, r: int, ll: np.ndarray) -> None:
    """``InteractingMultipleModel.posterior``: track ``i``'s model probabilities ``C[i]``
    from its predicted ones and the modes' log-likelihoods ``ll``."""
    top = -np.inf
    for q in range(r):
        ll[q] = math.log(max(C[i, q], 1e-300)) + ll[q]
        top = max(top, ll[q])
    tot = 0.0
    for q in range(r):
        ll[q] = math.exp(ll[q] - top)
        tot += ll[q]
    for q in range(r):
        C[i, q] = ll[q] / tot


@njit(refcounts=False)
def _imm_update_polar_pairs(ci: np.ndarray, cf: np.ndarray, chosen_t: np.ndarray,
                            chosen_d: np.ndarray, L: int, z: np.ndarray, MX: np.ndarray,
                            MP: np.ndarray, C: np.ndarray, r: int, n: int, m: int, ang: int,
                            Hs: np.ndarray, zs: np.ndarray, Hl: np.ndarray, hz: np.ndarray,
                            Up: np.ndarray, zq: np.ndarray, Pzq: np.ndarray, Pxq: np.ndarray,
                            yv: np.ndarray, Rd: np.ndarray, Rn: np.ndarray, xq: np.ndarray,
                            Pq: np.ndarray, W: np.ndarray, ll: np.ndarray, XU: np.ndarray,
                            PU: np.ndarray) -> None:
    """:func:`_imm_update_pairs` for the polar radar (EKF or UKF): each mode's prediction at the
    mode's own state (``measure(modes)`` of the numpy path), its azimuth's innovation
    wrapped, the update ``P - K S K^T`` and likelihood, the model probabilities and the
    combination into ``XU[p], PU[p]``."""
    for p in range(L):
        i, j = chosen_t[p], chosen_d[p]
        mxi, mpi = MX[i], MP[i]
        for q in range(r):
            measure_polar(ci, cf, Hs, zs, mxi, mpi, q, zq, Pzq, Pxq, np.int64(0), n, m, Hl, hz,
                          Up)
            for a in range(m):
                yv[a] = z[j, a] - zq[0, a]
            if ang >= 0:
                yv[ang] = wrap_angle(yv[ang])
            _general_update(mxi, mpi, q, yv, Pzq, Pxq, np.int64(0), Rd, Rn, np.int64(0),
                            np.bool_(False), n, m, xq, Pq, np.int64(0), W)
            _corrected_mode(W, yv, m, xq, Pq, MX, MP, i, q, n, ll)
        _posterior(C, i, r, ll)
        combine(C, i, MX, MP, i, r, n, XU, PU, p)


@njit(refcounts=False)
def _imm_update_pairs(ci: np.ndarray, cf: np.ndarray, chosen_t: np.ndarray,
                      chosen_d: np.ndarray, L: int, z: np.ndarray, MX: np.ndarray,
                      MP: np.ndarray, C: np.ndarray, r: int, n: int, m: int, los: bool,
                      h_rows: bool, per_track: bool, e0: int, e1: int, Bl: np.ndarray,
                      Hf: np.ndarray, Hl: np.ndarray, Hc: np.ndarray, Hv: np.ndarray,
                      zc: np.ndarray, zq: np.ndarray, Pzq: np.ndarray, Pxq: np.ndarray,
                      yv: np.ndarray, Rq: np.ndarray, Rd: np.ndarray, Rn: np.ndarray,
                      xq: np.ndarray, Pq: np.ndarray, W: np.ndarray, ll: np.ndarray,
                      XU: np.ndarray, PU: np.ndarray) -> None:
    """The IMM's correction of every chosen pair ``p`` (track ``chosen_t[p]``, detection
    ``chosen_d[p]``): each mode's measurement prediction, Kalman update (Joseph form, or
    without ``H`` for the line-of-sight error states) and likelihood, the modes in place
    in ``MX[i], MP[i]``, the model probabilities ``C[i]`` (``InteractingMultipleModel.
    posterior``) and the combination into ``XU[p], PU[p]``. One call for every pair,
    compiled without reference counts: the per-track views ``MX[i]``, ``MP[i]`` cost
    none here (in the driver, two atomic operations each). Two modes of 7 or 5 components
    with a lidar (H by its row entries, a constant diagonal R) or tracker=best's
    line-of-sight radar (7 components, R per track) have their stages inlined with
    constant loop bounds: a call per pair and mode passes a dozen array structures."""
    scratch = (zq, Pzq, Pxq, yv, Rq, xq, Pq, W, ll)
    lidar = h_rows and not los and not per_track and m == 4 and r == 2
    radar = los and per_track and m == 4 and r == 2 and n == 7
    if lidar and n == 7:
        for p in range(L):
            _imm_update_pair(ci, cf, chosen_t, chosen_d, p, z, MX, MP, C, 2, 7, 4, False, True,
                             False, e0, e1, Bl, Hf, Hl, Hc, Hv, zc, Rd, Rn, scratch, XU, PU,
                             True)
    elif lidar and n == 5:
        for p in range(L):
            _imm_update_pair(ci, cf, chosen_t, chosen_d, p, z, MX, MP, C, 2, 5, 4, False, True,
                             False, e0, e1, Bl, Hf, Hl, Hc, Hv, zc, Rd, Rn, scratch, XU, PU,
                             True)
    elif radar:
        for p in range(L):
            _imm_update_pair(ci, cf, chosen_t, chosen_d, p, z, MX, MP, C, 2, 7, 4, True,
                             h_rows, True, e0, e1, Bl, Hf, Hl, Hc, Hv, zc, Rd, Rn, scratch,
                             XU, PU, True)
    else:
        for p in range(L):
            _imm_update_pair(ci, cf, chosen_t, chosen_d, p, z, MX, MP, C, r, n, m, los, h_rows,
                             per_track, e0, e1, Bl, Hf, Hl, Hc, Hv, zc, Rd, Rn, scratch,
                             XU, PU, False)


@njit(refcounts=False)
def _pda_weights(cf: np.ndarray, z: np.ndarray, zp: np.ndarray, Lg: np.ndarray, m: int,
                 ang: int, pt: np.ndarray, pd: np.ndarray, q: int, pw: np.ndarray,
                 beta0: np.ndarray, k_lo: np.ndarray, k_hi: np.ndarray,
                 chosen_t: np.ndarray, chosen_d: np.ndarray, used: np.ndarray) -> np.int64:
    """``ProbabilisticDataAssociation.associate`` over the ``q`` gated pairs ``pt, pd``
    (track major, as the candidates): per track with a gated detection, in track order,
    ``log b_i = log c + m/2 log 2 pi + 1/2 log |S_i| + log(1 - P_D P_G) - log P_D``
    (``-inf`` when ``P_D P_G = 1``), ``e_ij = exp(-d2_ij / 2)`` on ``S_i = Lg[i] Lg[i]^T``,
    both over their largest, ``beta_ij = e_ij / (b_i + sum_j e_ij)`` into ``pw`` and
    ``beta_i0`` into ``beta0[p]``; the track's pairs ``k_lo[p]:k_hi[p]``, its likeliest
    detection (numpy's ``argmax`` of its row) ``chosen_d[p]``; every gated detection
    ``used``. Returns the number of updated tracks."""
    c, p_d, p_g = cf[CF_PDA_CLUTTER], cf[CF_PDA_PD], cf[CF_PDA_PG]
    L = np.int64(0)
    k = 0
    while k < q:
        i = pt[k]
        k1 = k
        while k1 < q and pt[k1] == i:
            k1 += 1
        if p_d * p_g < 1:
            ld = 0.0
            for a in range(m):
                ld += 2.0 * math.log(Lg[i, a, a])
            log_b = (math.log(c) + 0.5 * m * math.log(2 * math.pi) + 0.5 * ld
                     + math.log(1 - p_d * p_g) - math.log(p_d))
        else:
            log_b = -np.inf
        top = log_b
        for kk in range(k, k1):
            pw[kk] = -0.5 * _d2(z, pd[kk], zp, i, Lg, m, ang)
            top = max(top, pw[kk])
        b = math.exp(log_b - top)
        denom = b
        for kk in range(k, k1):
            pw[kk] = math.exp(pw[kk] - top)
            denom += pw[kk]
        best_w, best_j = 0.0, 0    # argmax of the row: its first largest, 0 if all are 0
        for kk in range(k, k1):
            pw[kk] = pw[kk] / denom
            j = pd[kk]
            used[j] = 1
            if pw[kk] > best_w or (pw[kk] == best_w and best_w > 0.0 and j < best_j):
                best_w, best_j = pw[kk], j
        beta0[L] = b / denom
        k_lo[L], k_hi[L] = k, k1
        chosen_t[L], chosen_d[L] = i, best_j
        L += 1
        k = k1
    return L


@njit(refcounts=False)
def _pda_rows(X: np.ndarray, P: np.ndarray, chosen_t: np.ndarray, L: int, Pzz: np.ndarray,
              Pxz: np.ndarray, Rn: np.ndarray, per_track: bool, z: np.ndarray,
              zp: np.ndarray, ang: int, pd: np.ndarray, pw: np.ndarray, k_lo: np.ndarray,
              k_hi: np.ndarray, beta0: np.ndarray, n: int, m: int, XU: np.ndarray,
              PU: np.ndarray, W: np.ndarray) -> None:
    """``kalman.update_pda`` of every updated track ``p`` (track ``chosen_t[p]``, its
    pairs ``k_lo[p]:k_hi[p]`` of ``pd`` with the weights ``pw``) into ``XU[p], PU[p]``:
    ``S = Pzz + R``, ``W = Pxz S^-1``, ``nu = sum_j beta_j nu_j`` (angles wrapped),
    ``x + W nu`` and ``beta0 P + (1 - beta0) (P - W S W^T) + W (sum_j beta_j nu_j nu_j^T
    - nu nu^T) W^T``, symmetrised (``W`` scratch: S, its factor, the gain, the spread)."""
    S, Lc, K, G = W[0], W[1], W[2], W[3]
    y, nu = W[4, 0], W[4, 1]
    for p in range(L):
        i = chosen_t[p]
        ir = i if per_track else 0
        for a in range(m):
            for b in range(m):
                S[a, b] = Pzz[i, a, b] + Rn[ir, a, b]
        cholesky(S, Lc, m)
        solve_right_chol(Pxz[i], Lc, K, n, m)
        for a in range(m):
            nu[a] = 0.0
            for b in range(m):
                G[a, b] = 0.0
        for kk in range(k_lo[p], k_hi[p]):
            beta, j = pw[kk], pd[kk]
            for a in range(m):
                y[a] = z[j, a] - zp[i, a]
            if ang >= 0:
                y[ang] = wrap_angle(y[ang])
            for a in range(m):
                nu[a] += beta * y[a]
                for b in range(m):
                    G[a, b] += beta * y[a] * y[b]
        for a in range(m):
            for b in range(m):
                G[a, b] -= nu[a] * nu[b]
        b0 = beta0[p]
        for a in range(n):
            acc = 0.0
            for b in range(m):
                acc += K[a, b] * nu[b]
            XU[p, a] = X[i, a] + acc
        for a in range(n):
            for c in range(a, n):
                ksk = 0.0    # (W S W^T)[a, c] and (W spread W^T)[a, c]
                kgk = 0.0
                for b in range(m):
                    sb = 0.0
                    gb = 0.0
                    for e in range(m):
                        sb += S[b, e] * K[c, e]
                        gb += G[b, e] * K[c, e]
                    ksk += K[a, b] * sb
                    kgk += K[a, b] * gb
                v = (b0 * P[i, a, c] + (1 - b0) * (P[i, a, c] - ksk) + kgk)
                w = (b0 * P[i, c, a] + (1 - b0) * (P[i, c, a] - ksk) + kgk)
                PU[p, a, c] = 0.5 * (v + w)
                PU[p, c, a] = PU[p, a, c]


@njit
def _nearest(N: int, M: int, track: np.ndarray, det: np.ndarray, cost: np.ndarray,
             K: int, chosen: np.ndarray) -> int:
    """``NearestNeighbour`` over the ``K`` gated pairs: by increasing cost (stable),
    greedy."""
    order = np.argsort(cost[:K], kind="mergesort")
    free_t = np.ones(N, np.bool_)
    free_d = np.ones(M, np.bool_)
    q = 0
    for k in order:
        if free_t[track[k]] and free_d[det[k]]:
            free_t[track[k]] = False
            free_d[det[k]] = False
            chosen[q] = k
            q += 1
    return q


@njit(refcounts=False)
def _admit(z: np.ndarray, j: int, zp: np.ndarray, i: int, Lg: np.ndarray, m: int,
           ang: int, is_chi2: bool, gamma: float, px: int, py: int) -> bool:
    """The gate: ``d2 < gamma`` (chi-square) or the position distance ``<= gamma`` m."""
    if is_chi2:
        return _d2(z, j, zp, i, Lg, m, ang) < gamma
    if px < 0 and py < 0:
        return True
    s = 0.0
    if px >= 0:
        s += (z[j, px] - zp[i, px]) ** 2
    if py >= 0:
        s += (z[j, py] - zp[i, py]) ** 2
    return math.sqrt(s) <= gamma


@njit(refcounts=False)
def _write_updated(Fo: np.ndarray, Io: np.ndarray, L: int, n: int, r: int,
                   XU: np.ndarray, PU: np.ndarray, chosen_t: np.ndarray, Fin: np.ndarray,
                   Iin: np.ndarray, o_born: int, t: float, MX: np.ndarray, MP: np.ndarray,
                   MU: np.ndarray) -> None:
    """The paper management's rows of the updated tracks: row ``p`` from ``XU[p],
    PU[p]`` of the track ``chosen_t[p]`` (one hit more, history shifted in a hit), in one
    call (a call per row passes six array structures)."""
    for p in range(L):
        i = chosen_t[p]
        _write_row_body(Fo, p, n, r, XU, PU, p, Fin[i, o_born], t, MX, MP, MU, i)
        Io[p, I_ID] = Iin[i, I_ID]
        Io[p, I_HITS] = Iin[i, I_HITS] + 1
        Io[p, I_MISSES] = 0
        Io[p, I_HISTORY] = (Iin[i, I_HISTORY] << 1) | 1
        Io[p, I_STATUS] = Iin[i, I_STATUS]


@njit(refcounts=False)
def _write_kept(Fo: np.ndarray, Io: np.ndarray, N: int, n: int, r: int, keep: np.ndarray,
                row_of: np.ndarray, XU: np.ndarray, PU: np.ndarray, X: np.ndarray,
                P: np.ndarray, new_born: np.ndarray, last: np.ndarray, MX: np.ndarray,
                MP: np.ndarray, MU: np.ndarray, new_id: np.ndarray, Iin: np.ndarray,
                hit: np.ndarray, miss: np.ndarray, hist: np.ndarray,
                stat: np.ndarray) -> None:
    """M-of-N's rows of the kept tracks (``keep[i]``), in track order: corrected
    (``XU[row_of[i]]``) or predicted (``X[i]``), in one call (constant loop bounds for
    two models of 7 components, tracker=best)."""
    o = 0
    for i in range(N):
        if keep[i] == 0:
            continue
        p = row_of[i]
        if n == 7 and r == 2:
            if p >= 0:
                _write_row_body(Fo, o, 7, 2, XU, PU, p, new_born[i], last[i], MX, MP, MU, i)
            else:
                _write_row_body(Fo, o, 7, 2, X, P, i, new_born[i], last[i], MX, MP, MU, i)
        elif p >= 0:
            _write_row_body(Fo, o, n, r, XU, PU, p, new_born[i], last[i], MX, MP, MU, i)
        else:
            _write_row_body(Fo, o, n, r, X, P, i, new_born[i], last[i], MX, MP, MU, i)
        Io[o, I_ID] = new_id[i]
        Io[o, I_HITS] = Iin[i, I_HITS] + hit[i]
        Io[o, I_MISSES] = miss[i]
        Io[o, I_HISTORY] = hist[i]
        Io[o, I_STATUS] = stat[i]
        o += 1


@njit(inline="always")
def _write_row_body(out: np.ndarray, k: int, n: int, r: int, X: np.ndarray, P: np.ndarray,
                    i: int, born: float, last: float, MX: np.ndarray, MP: np.ndarray,
                    MU: np.ndarray, im: int) -> None:
    """Row ``k`` of the packed output from ``X[i], P[i]`` and the modes of ``im``."""
    for a in range(n):
        out[k, a] = X[i, a]
        for b in range(n):
            out[k, n + a * n + b] = P[i, a, b]
    out[k, n + n * n] = born
    out[k, n + n * n + 1] = last
    o_mx = n + n * n + 2
    o_mp = o_mx + r * n
    o_mu = o_mp + r * n * n
    for j in range(r):
        for a in range(n):
            out[k, o_mx + j * n + a] = MX[im, j, a]
            for b in range(n):
                out[k, o_mp + j * n * n + a * n + b] = MP[im, j, a, b]
        out[k, o_mu + j] = MU[im, j]


@njit
def _grid_pairs(zp: np.ndarray, z: np.ndarray, px: int, py: int, radius: np.ndarray
                ) -> tuple[np.ndarray, np.ndarray]:
    """Pairs whose detection lies within ``radius[i]`` of track ``i``'s predicted
    position (columns ``px, py``), sorted by track then detection: a uniform grid with
    cells at least the largest radius wide (``PairSet.near_pairs`` uses a k-d tree)."""
    N, M = zp.shape[0], z.shape[0]
    h = 0.0
    for i in range(N):
        h = max(h, radius[i])
    xmin, xmax, ymin, ymax = np.inf, -np.inf, np.inf, -np.inf
    for j in range(M):
        xmin, xmax = min(xmin, z[j, px]), max(xmax, z[j, px])
        ymin, ymax = min(ymin, z[j, py]), max(ymax, z[j, py])
    h = max(h, 1e-9)
    while True:   # at most about 4 M cells
        nx = int((xmax - xmin) / h) + 1
        ny = int((ymax - ymin) / h) + 1
        if nx * ny <= 4 * M + 16:
            break
        h *= 2.0
    cell = np.empty(M, np.int64)
    count = np.zeros(nx * ny + 1, np.int64)
    for j in range(M):
        cx = min(int((z[j, px] - xmin) / h), nx - 1)
        cy = min(int((z[j, py] - ymin) / h), ny - 1)
        cell[j] = cx * ny + cy
        count[cell[j] + 1] += 1
    for c in range(nx * ny):
        count[c + 1] += count[c]
    members = np.empty(M, np.int64)
    fill = count[:-1].copy()
    for j in range(M):          # ascending j within each cell
        members[fill[cell[j]]] = j
        fill[cell[j]] += 1
    per_track = np.zeros(N + 1, np.int64)
    for sweep in range(2):      # count, then fill
        if sweep == 1:
            for i in range(N):
                per_track[i + 1] += per_track[i]
            track = np.empty(per_track[N], np.int64)
            det = np.empty(per_track[N], np.int64)
        for i in range(N):
            r, qx, qy = radius[i], zp[i, px], zp[i, py]
            x0 = max(int(math.floor((qx - r - xmin) / h)), 0)
            x1 = min(int(math.floor((qx + r - xmin) / h)), nx - 1)
            y0 = max(int(math.floor((qy - r - ymin) / h)), 0)
            y1 = min(int(math.floor((qy + r - ymin) / h)), ny - 1)
            k0 = per_track[i] if sweep == 1 else 0
            k = k0
            for cx in range(x0, x1 + 1):
                for cy in range(y0, y1 + 1):
                    c = cx * ny + cy
                    for p in range(count[c], count[c + 1]):
                        j = members[p]
                        dx, dy = z[j, px] - qx, z[j, py] - qy
                        if math.sqrt(dx * dx + dy * dy) <= r:
                            if sweep == 1:
                                det[k] = j
                            k += 1
            if sweep == 0:
                per_track[i + 1] = k
            else:
                det[k0:k] = np.sort(det[k0:k])
                track[k0:k] = i
    return track, det


@njit
def _cluster_assign(N: int, M: int, track: np.ndarray, det: np.ndarray, cost: np.ndarray,
                    chosen: np.ndarray) -> int:
    """``assign_by_clusters``: the minimum-cost one-to-one assignment over the given
    pairs, cluster by cluster, in the numpy path's order (clusters of one pair by label,
    then the larger clusters by label, each by track). Writes the chosen pair indices
    into ``chosen``; returns their number."""
    K = track.shape[0]
    if K == 0:
        return 0
    if K == N * M:
        full = True
        for k in range(K):
            if track[k] != k // M or det[k] != k % M:
                full = False
                break
        if full:
            rows = np.empty(min(N, M), np.int64)
            cols = np.empty(min(N, M), np.int64)
            L = linear_sum_assignment(cost.reshape(N, M), rows, cols)
            for q in range(L):
                chosen[q] = rows[q] * M + cols[q]
            return L
    simple = True
    seen = np.zeros(M, np.bool_)
    for k in range(K):
        if (k > 0 and track[k] <= track[k - 1]) or seen[det[k]]:
            simple = False
            break
        seen[det[k]] = True
    if simple:
        for k in range(K):
            chosen[k] = k
        return K
    # connected components: union-find, the label of a cluster its smallest track row
    parent = np.arange(N + M)
    for k in range(K):
        a, b = track[k], N + det[k]
        while parent[a] != a:
            a = parent[a]
        while parent[b] != b:
            b = parent[b]
        if a != b:
            lo, hi = min(a, b), max(a, b)
            parent[hi] = lo
    label = np.empty(K, np.int64)
    for k in range(K):
        a = track[k]
        while parent[a] != a:
            a = parent[a]
        label[k] = a
    order = np.argsort(label, kind="mergesort")
    size = np.zeros(N + M, np.int64)
    for k in range(K):
        size[label[k]] += 1
    q = 0
    for s in range(K):          # clusters of one pair, by label
        k = order[s]
        if size[label[k]] == 1:
            chosen[q] = k
            q += 1
    s = 0
    t_index = np.full(N, -1, np.int64)
    d_index = np.full(M, -1, np.int64)
    while s < K:
        lab = label[order[s]]
        n_pairs = size[lab]
        if n_pairs == 1:
            s += 1
            continue
        idx = order[s:s + n_pairs]
        ut = np.unique(track[idx])
        ud = np.unique(det[idx])
        for a in range(ut.shape[0]):
            t_index[ut[a]] = a
        for b in range(ud.shape[0]):
            d_index[ud[b]] = b
        top = 0.0
        for p in range(n_pairs):
            top = max(top, abs(cost[idx[p]]))
        big = 1.0 + 2.0 * top * min(ut.shape[0], ud.shape[0])
        C = np.full((ut.shape[0], ud.shape[0]), big)
        which = np.full((ut.shape[0], ud.shape[0]), -1, np.int64)
        for p in range(n_pairs):
            k = idx[p]
            C[t_index[track[k]], d_index[det[k]]] = cost[k]
            which[t_index[track[k]], d_index[det[k]]] = k
        L = min(ut.shape[0], ud.shape[0])
        rows = np.empty(L, np.int64)
        cols = np.empty(L, np.int64)
        L = linear_sum_assignment(C, rows, cols)
        for p in range(L):
            w = which[rows[p], cols[p]]
            if w >= 0:
                chosen[q] = w
                q += 1
        s += n_pairs
    return q


@njit
def _birth_covariance(ci: np.ndarray, cf: np.ndarray, Ps: np.ndarray, A: np.ndarray,
                      over_ground: bool, n: int, Pb: np.ndarray, k: int, Pt: np.ndarray,
                      Pg: np.ndarray) -> None:
    """``Tracker._births``' covariance ``Pb[k]`` (n, n) from the sensor's ``Ps`` (4, 4):
    ``A Ps A^T`` in the over-ground frame, placed at the state's ``x, y, vx, vy``, the
    other components ``unmeasured_var`` (or the model's birth variance); ``Pt``, ``Pg``
    (4, 4) scratch."""
    if over_ground:
        sandwich(A, Ps, Pg, Pt, 4, 4)
    else:
        Pg[:, :] = Ps
    E = ci[CI_E:CI_E + 4]
    for a in range(4):
        for b in range(4):
            Pb[k, E[a], E[b]] = Pg[a, b]
    for a in range(n):
        in_e = False
        for b in range(4):
            in_e = in_e or E[b] == a
        if not in_e:
            Pb[k, a, a] = cf[CF_UNMEASURED_VAR]
        if not math.isnan(cf[CF_BIRTH_VAR + a]):
            Pb[k, a, a] = cf[CF_BIRTH_VAR + a]


@njit
def _reidentify(cf: np.ndarray, N: int, keep: np.ndarray, stat: np.ndarray,
                hit: np.ndarray, last: np.ndarray, Iin: np.ndarray, Fin: np.ndarray,
                o_born: int, row_of: np.ndarray, XU: np.ndarray, PU: np.ndarray,
                X: np.ndarray, P: np.ndarray, t: float, new_id: np.ndarray,
                new_born: np.ndarray, choice: int, MX: np.ndarray, r: int) -> int:
    """M-of-N's re-identification (:func:`trackfw.management.m_of_n.reidentified`) over
    the kept tracks: a track confirmed this frame takes the id and birth time of a lost
    moving track within the 4-dof gate of it (its covariance with the manoeuvre's over
    its gap, ``CF_REID_ACCEL``), which is dropped (``keep`` 0): with ``choice``
    REID_UNIQUE the only one in its gate (and the only one for it), with REID_LIKELIEST
    the likeliest in its gate (least ``d^2 + ln det S``) when it is also the likeliest
    for that lost track; then, with ``CF_REID_STATIC_M``, :func:`_reidentify_static`.
    Returns the number dropped."""
    cost, ni, li = _reidentify_moving(cf, N, keep, stat, hit, last, Iin, Fin, o_born,
                                      row_of, XU, PU, X, P, t)
    dropped = _take_identities(cost, ni, li, choice, keep, new_id, new_born, Iin, Fin,
                               o_born)
    if cf[CF_REID_STATIC_M] > 0.0:    # after the moving pairs: their lost tracks dropped
        cost, ni, li = _reidentify_static(cf, N, keep, stat, hit, last, Iin, Fin, o_born,
                                          row_of, XU, X, t, new_id, MX, r)
        dropped += _take_identities(cost, ni, li, np.int64(REID_LIKELIEST), keep, new_id,
                                    new_born, Iin, Fin, o_born)
    return dropped


@njit
def _take_identities(cost: np.ndarray, ni: np.ndarray, li: np.ndarray, choice: int,
                     keep: np.ndarray, new_id: np.ndarray, new_born: np.ndarray,
                     Iin: np.ndarray, Fin: np.ndarray, o_born: int) -> int:
    """The pairs of ``cost`` (new tracks ``ni`` by lost tracks ``li``, inf outside the
    gate) taken: with ``choice`` REID_UNIQUE a new track's only lost track when it is also
    that lost track's only new one, with REID_LIKELIEST its least-cost lost track when it
    is also that lost track's least-cost new one (ties to the lower index). The new track
    takes the lost one's id and birth time; the lost one is dropped (``keep`` 0). Returns
    the number dropped."""
    a_n, b_n = cost.shape
    dropped = 0
    for u in range(a_n):
        pick = -1
        count = 0
        for v in range(b_n):
            if cost[u, v] < np.inf:
                count += 1
                if pick < 0 or cost[u, v] < cost[u, pick]:
                    pick = v
        if count == 0 or (choice == REID_UNIQUE and count != 1):
            continue
        others = 0
        mine = True      # u is the least-cost new track for the lost track ``pick``
        for u2 in range(a_n):
            if cost[u2, pick] < np.inf:
                others += 1
                if u2 != u and (cost[u2, pick] < cost[u, pick]
                                or (cost[u2, pick] == cost[u, pick] and u2 < u)):
                    mine = False
        if (others != 1) if choice == REID_UNIQUE else not mine:
            continue
        ia, ib = ni[u], li[pick]
        new_id[ia] = Iin[ib, I_ID]
        new_born[ia] = Fin[ib, o_born]
        keep[ib] = 0
        dropped += 1
    return dropped


@njit
def _reidentify_static(cf: np.ndarray, N: int, keep: np.ndarray, stat: np.ndarray,
                       hit: np.ndarray, last: np.ndarray, Iin: np.ndarray, Fin: np.ndarray,
                       o_born: int, row_of: np.ndarray, XU: np.ndarray, X: np.ndarray,
                       t: float, new_id: np.ndarray, MX: np.ndarray,
                       r: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """:func:`_reidentify`'s slow tracks (``trackfw.management.m_of_n._static_pairs``):
    among the kept tracks (those the moving pairs dropped are not), the slow tracks
    confirmed this frame that took no id yet (``ni``) and the lost tracks (``li``), and
    the cost of each pair: the least distance to a slow position of the lost track (its
    mixture's, or a slow model's of ``MX``) within ``CF_REID_STATIC_M``, else inf."""
    floor, coast, max_m = cf[CF_REID_MIN_SPEED], cf[CF_REPORT_COAST], cf[CF_REID_STATIC_M]
    ni = np.empty(N, np.int64)
    li = np.empty(N, np.int64)
    a_n = np.int64(0)
    b_n = np.int64(0)
    for i in range(N):
        if keep[i] == 0:
            continue
        p = row_of[i]
        if Iin[i, I_STATUS] == TENTATIVE and stat[i] == CONFIRMED:
            vx = XU[p, 2] if p >= 0 else X[i, 2]
            vy = XU[p, 3] if p >= 0 else X[i, 3]
            if math.hypot(vx, vy) < floor and new_id[i] == Iin[i, I_ID]:
                ni[a_n] = i
                a_n += 1
        elif stat[i] != TENTATIVE and hit[i] == 0 and t - last[i] > coast:
            li[b_n] = i
            b_n += 1
    cost = np.full((a_n, b_n), np.inf)     # the least distance to a slow position, m
    for v in range(b_n):
        ib = li[v]
        pb = row_of[ib]
        for u in range(a_n):
            ia = ni[u]
            if not last[ib] < Fin[ia, o_born]:
                continue
            pa = row_of[ia]
            xa = XU[pa, 0] if pa >= 0 else X[ia, 0]
            ya = XU[pa, 1] if pa >= 0 else X[ia, 1]
            best = np.inf
            if math.hypot(XU[pb, 2] if pb >= 0 else X[ib, 2],
                          XU[pb, 3] if pb >= 0 else X[ib, 3]) < floor:
                best = math.hypot(xa - (XU[pb, 0] if pb >= 0 else X[ib, 0]),
                                  ya - (XU[pb, 1] if pb >= 0 else X[ib, 1]))
            for q in range(r):
                if math.hypot(MX[ib, q, 2], MX[ib, q, 3]) < floor:
                    d = math.hypot(xa - MX[ib, q, 0], ya - MX[ib, q, 1])
                    if d < best:
                        best = d
            if best <= max_m:
                cost[u, v] = best
    return cost, ni[:a_n], li[:b_n]


@njit
def _reidentify_moving(cf: np.ndarray, N: int, keep: np.ndarray, stat: np.ndarray,
                       hit: np.ndarray, last: np.ndarray, Iin: np.ndarray, Fin: np.ndarray,
                       o_born: int, row_of: np.ndarray, XU: np.ndarray, PU: np.ndarray,
                       X: np.ndarray, P: np.ndarray,
                       t: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """:func:`_reidentify`'s moving tracks: those confirmed this frame (``ni``), the lost
    ones (``li``), and the cost of each pair, ``d^2 + ln det S`` inside the 4-dof gate,
    else inf."""
    gamma, floor, coast = cf[CF_REID_GAMMA], cf[CF_REID_MIN_SPEED], cf[CF_REPORT_COAST]
    accel = cf[CF_REID_ACCEL]
    ni = np.empty(N, np.int64)
    li = np.empty(N, np.int64)
    a_n = 0
    b_n = 0
    for i in range(N):
        if keep[i] == 0:
            continue
        p = row_of[i]
        vx = XU[p, 2] if p >= 0 else X[i, 2]
        vy = XU[p, 3] if p >= 0 else X[i, 3]
        if not math.hypot(vx, vy) >= floor:
            continue
        if Iin[i, I_STATUS] == TENTATIVE and stat[i] == CONFIRMED:
            ni[a_n] = i
            a_n += 1
        elif stat[i] != TENTATIVE and hit[i] == 0 and t - last[i] > coast:
            li[b_n] = i
            b_n += 1
    cost = np.full((a_n, b_n), np.inf)    # d^2 + ln det S inside the gate, else inf
    Sm = np.empty((4, 4))
    Lm = np.empty((4, 4))
    y = np.empty(4)
    w = np.empty(4)
    for u in range(a_n):
        ia = ni[u]
        pa = row_of[ia]
        for v in range(b_n):
            ib = li[v]
            if not last[ib] < Fin[ia, o_born]:
                continue
            pb = row_of[ib]
            for c in range(4):
                y[c] = (XU[pa, c] if pa >= 0 else X[ia, c]) - (XU[pb, c] if pb >= 0
                                                              else X[ib, c])
                for e in range(4):
                    Sm[c, e] = ((PU[pa, c, e] if pa >= 0 else P[ia, c, e])
                                + (PU[pb, c, e] if pb >= 0 else P[ib, c, e]))
            if accel > 0.0:     # an unknown constant acceleration since its last hit
                tau = t - last[ib]
                q2 = accel * accel * tau * tau
                for c in range(2):
                    Sm[c, c] += 0.25 * q2 * tau * tau
                    Sm[c + 2, c + 2] += q2
                    Sm[c, c + 2] += 0.5 * q2 * tau
                    Sm[c + 2, c] += 0.5 * q2 * tau
            if cholesky(Sm, Lm, 4):
                d2 = whitened_sq(y, Lm, 4, w)
                if d2 <= gamma:
                    cost[u, v] = d2 + 2.0 * (math.log(Lm[0, 0]) + math.log(Lm[1, 1])
                                             + math.log(Lm[2, 2]) + math.log(Lm[3, 3]))
    return cost, ni[:a_n], li[:b_n]


@njit(inline="always")
def _error_cov(ci: np.ndarray, cf: np.ndarray, Bl: np.ndarray, a: int, b: int) -> float:
    """Entry ``(a, b)`` of ``B Sigma B^T``: the reporting sensor's error states'
    stationary covariance in its measured columns (``Bl`` its ``B``). Inlined: the
    association noise calls it m^2 times per track."""
    acc = 0.0
    for k in range(ci[CI_LERR_D]):
        acc += Bl[a, k] * cf[CF_ERR_BIRTH + ci[CI_LERR_J + k]] * Bl[b, k]
    return acc


@njit(refcounts=False)
def _association_noise_rows(ci: np.ndarray, cf: np.ndarray, X: np.ndarray, e0: int, e1: int,
                            Bl: np.ndarray, Rn: np.ndarray, per_track: bool, margin: float,
                            N: int, m: int, Ra: np.ndarray) -> None:
    """What the cost and the gate of every track see (``FrameErrors.association_noise``):
    ``Ra[i] = R + margin B Sigma B^T`` with ``B`` at the track's predicted position
    ``X[i, e0], X[i, e1]`` (``Rn[i]``, or ``Rn[0]`` shared). In one call without
    reference counts: in the driver, the loop cost six atomic operations a track."""
    for i in range(N):
        error_matrix(ci, X[i, e0], X[i, e1], Bl)
        for a in range(m):
            for b in range(m):
                Ra[i, a, b] = (Rn[i if per_track else 0, a, b]
                               + margin * _error_cov(ci, cf, Bl, a, b))


@njit
def _error_prior(ci: np.ndarray, cf: np.ndarray, Pb: np.ndarray, k: int) -> None:
    """Every sensor's error states of a new track at their prior variance (their means:
    the caller's), uncorrelated with each other (``Tracker._births``)."""
    for d in range(ci[CI_ERR_D]):
        e = ci[CI_ERR_IDX + d]
        Pb[k, e, e] = cf[CF_ERR_BIRTH + d]


@njit(inline="always")
def _birth_gated(xb: np.ndarray, Pb: np.ndarray, b: int, kb: int, X: np.ndarray,
                 P: np.ndarray, i: int, gamma: float, cap: float) -> bool:
    """Whether the birth ``xb[b]`` (covariance ``Pb[kb]``) lies inside the position gate
    of the track ``X[i], P[i]``: :func:`trackfw.management.m_of_n.birth_gated`
    (inlined: called per birth and kept track)."""
    e0 = xb[b, 0] - X[i, 0]
    e1 = xb[b, 1] - X[i, 1]
    if cap > 0 and e0 * e0 + e1 * e1 > cap * cap:
        return False
    a = Pb[kb, 0, 0] + P[i, 0, 0]
    c = Pb[kb, 1, 1] + P[i, 1, 1]
    o = Pb[kb, 0, 1] + P[i, 0, 1]
    return (c * e0 * e0 - 2.0 * o * e0 * e1 + a * e1 * e1) / (a * c - o * o) <= gamma


@njit
def _confirm_gate(N: int, keep: np.ndarray, stat: np.ndarray, Iin: np.ndarray,
                  hit: np.ndarray, row_of: np.ndarray, XU: np.ndarray, PU: np.ndarray,
                  X: np.ndarray, P: np.ndarray, gamma: float, cap: float,
                  vmax: float) -> int:
    """M-of-N's ``confirm_gate``: each kept track confirmed in this frame that lies
    inside the birth gate of a kept confirmed or coasting track (not both hit in this
    frame) is dropped (``keep[i] = 0``); with ``vmax`` > 0 only tracks both slower than
    it count; how many were (a track's state: corrected, else predicted)."""
    dropped = 0
    for i in range(N):
        if keep[i] == 0 or Iin[i, I_STATUS] != TENTATIVE or stat[i] != CONFIRMED:
            continue
        p = row_of[i]
        if vmax > 0 and (math.hypot(XU[p, 2], XU[p, 3]) if p >= 0 else
                         math.hypot(X[i, 2], X[i, 3])) >= vmax:
            continue
        for k in range(N):
            if (keep[k] == 0 or Iin[k, I_STATUS] == TENTATIVE
                    or (hit[k] != 0 and hit[i] != 0)):
                continue
            q = row_of[k]
            if vmax > 0 and (math.hypot(XU[q, 2], XU[q, 3]) if q >= 0 else
                             math.hypot(X[k, 2], X[k, 3])) >= vmax:
                continue
            if p >= 0:
                inside = (_birth_gated(XU, PU, p, p, XU, PU, q, gamma, cap) if q >= 0 else
                          _birth_gated(XU, PU, p, p, X, P, k, gamma, cap))
            else:
                inside = (_birth_gated(X, P, i, i, XU, PU, q, gamma, cap) if q >= 0 else
                          _birth_gated(X, P, i, i, X, P, k, gamma, cap))
            if inside:
                keep[i] = 0
                dropped += 1
                break
    return dropped


@njit
def _coverage(x: float, y: float, lo: float, hi: float, max_range: float) -> bool:
    """``trackfw.tracker.in_coverage`` for one position."""
    az = math.degrees(math.atan2(y, x))
    rng = math.hypot(x, y)
    inside = (lo <= az <= hi) or (lo <= az + 360.0 <= hi) or (lo <= az - 360.0 <= hi)
    return inside and rng <= max_range


@njit
def _popcount(v: int) -> int:
    c = 0
    while v:
        v &= v - 1
        c += 1
    return c


@njit
def _bit_length(v: int) -> int:
    b = 0
    while v:
        v >>= 1
        b += 1
    return b


@njit(inline="always")
def _fw(ws: np.ndarray, off: np.ndarray, shape: tuple[int, ...]) -> np.ndarray:
    """A float array of ``shape`` carved from the workspace at the bump offset ``off[0]``
    (allocated when the workspace is too small; the offset still advances, so the
    caller learns the need). Inlined and made by :func:`~trackfw.fast.jit.view`, without
    ``reshape``: the cycle carves some 70 arrays, and a slice returned by a call plus a
    ``reshape`` cost about 30 ns each (a helper call and reference counts)."""
    size = 1
    for k in shape:
        size *= k
    o = off[0]
    off[0] = o + size
    if o + size <= ws.shape[0]:
        return view(ws, o, shape)
    return np.empty(shape)


@njit(inline="always")
def _iw(wi: np.ndarray, off: np.ndarray, shape: tuple[int, ...]) -> np.ndarray:
    """An int64 array of ``shape`` carved from the int workspace (as :func:`_fw`)."""
    size = 1
    for k in shape:
        size *= k
    o = off[0]
    off[0] = o + size
    if o + size <= wi.shape[0]:
        return view(wi, o, shape)
    return np.empty(shape, np.int64)


@njit(inline="always")
def gate_reach(Pzz: np.ndarray, N: int, px: int, py: int, is_chi2: bool, gamma: float,
               cap: float, innovation: bool, Ra: np.ndarray, ra_per: bool,
               radius: np.ndarray) -> bool:
    """The gate's reach on the ego plane per track into ``radius`` (the chi-square gate:
    ``sqrt(gamma lambda_max)`` of the position block of ``H P H^T``, plus ``R`` with
    ``innovation``; the Euclidean gate: ``gamma``; at most ``cap`` when it is positive), and
    whether every track has a finite one (False without x and y columns: no reach)."""
    has_reach = px >= 0 and py >= 0
    if has_reach:
        for i in range(N):
            if is_chi2:
                a, b, c = Pzz[i, px, px], Pzz[i, px, py], Pzz[i, py, py]
                if innovation:
                    ir = i if ra_per else 0
                    a, b, c = a + Ra[ir, px, px], b + Ra[ir, px, py], c + Ra[ir, py, py]
                lam = 0.5 * (a + c) + math.sqrt(0.25 * (a - c) ** 2 + b * b)
                radius[i] = math.sqrt(gamma * lam) * (1 + 1e-9)
            else:
                radius[i] = gamma * (1 + 1e-9)
            if cap > 0 and not radius[i] <= cap:    # the distance cap (NaN: the cap)
                radius[i] = cap
            if not math.isfinite(radius[i]):
                has_reach = False
    return has_reach


@njit(inline="always")
def assign_then_gate(z: np.ndarray, zp: np.ndarray, Lc: np.ndarray, Lg: np.ndarray, N: int,
                     M: int, m: int, ang: int, logdet: np.ndarray, nll: bool, is_chi2: bool,
                     gamma: float, px: int, py: int, Cf: np.ndarray, rows: np.ndarray,
                     cols: np.ndarray, chosen_t: np.ndarray, chosen_d: np.ndarray
                     ) -> np.int64:
    """The paper's order: the full Hungarian over every pair (cost into ``Cf``), then the
    gate; the admitted pairs into ``chosen_t, chosen_d``, their number returned."""
    _cost_rows(z, zp, Lc, N, M, m, ang, Cf, logdet, nll)
    q = linear_sum_assignment(Cf.reshape(N, M), rows, cols)
    L = np.int64(0)     # not the literal 0: see the module's docstring
    for p in range(q):
        i, j = rows[p], cols[p]
        if _admit(z, j, zp, i, Lg, m, ang, is_chi2, gamma, px, py):
            chosen_t[L] = i
            chosen_d[L] = j
            L += 1
    return L


@njit(inline="always")
def admitted_picks(pick: np.ndarray, n_pick: int, pa: np.ndarray, pt: np.ndarray,
                   pd: np.ndarray, chosen_t: np.ndarray, chosen_d: np.ndarray
                   ) -> np.int64:
    """The assigned pairs ``pick[:n_pick]`` (indices into ``pt, pd``) that the gate admits
    (``pa``), into ``chosen_t, chosen_d``; their number."""
    L = np.int64(0)
    for p in range(n_pick):
        k = pick[p]
        if pa[k] != 0:
            chosen_t[L] = pt[k]
            chosen_d[L] = pd[k]
            L += 1
    return L


@njit(inline="always")
def birth_prior(ci: np.ndarray, cf: np.ndarray, m: int, speed: float, yaw: float,
                Ps0: np.ndarray, A: np.ndarray, bvec: np.ndarray) -> bool:
    """A new track's prior on ``x, y, vx, vy`` in the sensor's quantities (``Ps0``: the
    unmeasured variance, the measured columns' ``N_S``) and the affine map ``A s + bvec``
    to the tracking frame (``affine_to_over_ground``, identity otherwise); whether the
    velocities are over ground."""
    Ps0[:, :] = 0.0
    for k in range(4):
        Ps0[k, k] = cf[CF_UNMEASURED_VAR]
    for a in range(m):
        Ps0[ci[CI_MEAS + a], ci[CI_MEAS + a]] = cf[CF_R + a]
    A[:, :] = 0.0
    for k in range(4):
        A[k, k] = 1.0
    bvec[:] = 0.0
    over_ground = ci[CI_VELOCITY] == VELOCITY_OVER_GROUND
    if over_ground:   # affine_to_over_ground
        A[2, 1] = -yaw
        A[3, 0] = yaw
        bvec[2] = speed
    return over_ground


@njit(inline="always")
def birth_state(s0: np.ndarray, A: np.ndarray, bvec: np.ndarray, over_ground: bool,
                E: np.ndarray, xb: np.ndarray, q: int) -> None:
    """Birth ``q``'s ``x, y, vx, vy`` (state columns ``E``) from the detection's ``s0``."""
    for a in range(4):
        if over_ground:
            acc = 0.0
            for b in range(4):
                acc += s0[b] * A[a, b]
            xb[q, E[a]] = acc + bvec[a]
        else:
            xb[q, E[a]] = s0[a]


@njit(inline="always")
def write_births(ci: np.ndarray, cf: np.ndarray, Fo: np.ndarray, Io: np.ndarray,
                 n_keep: int, B: int, born: np.ndarray, xb: np.ndarray, Pb: np.ndarray,
                 per_birth: bool, n: int, r: int, t: float, next_id: int) -> None:
    """The births that start a track (``born``) as the rows after the ``n_keep`` kept
    ones: state ``xb[b]``, covariance ``Pb[b]`` (``Pb[0]`` for all without
    ``per_birth``), born and last hit at ``t``, every model at the same, a new id each."""
    nn = n * n
    o_born = n + nn
    o_mx = o_born + 2
    o_mp = o_mx + r * n
    o_mu = o_mp + r * nn
    row = n_keep - 1
    for b in range(B):
        if born[b] == 0:
            continue
        row += 1
        kb = b if per_birth else 0
        for a in range(n):
            Fo[row, a] = xb[b, a]
            for c in range(n):
                Fo[row, n + a * n + c] = Pb[kb, a, c]
        Fo[row, o_born] = t
        Fo[row, o_born + 1] = t
        for j in range(r):
            for a in range(n):
                Fo[row, o_mx + j * n + a] = xb[b, a]
                for c in range(n):
                    Fo[row, o_mp + j * nn + a * n + c] = Pb[kb, a, c]
            Fo[row, o_mu + j] = cf[CF_MU0 + j]
        Io[row, I_ID] = next_id + row - n_keep
        Io[row, I_HITS] = 1
        Io[row, I_MISSES] = 0
        Io[row, I_HISTORY] = 1
        Io[row, I_STATUS] = ci[CI_BIRTH_STATUS]


@njit
def run_cycle(ci: np.ndarray, cf: np.ndarray, Fin: np.ndarray, Iin: np.ndarray,
              z: np.ndarray, dt: float, t: float, speed: float, yaw: float, fov_lo: float,
              fov_hi: float, max_range: float, next_id: int, ws: np.ndarray,
              wi: np.ndarray) -> tuple[np.ndarray, np.ndarray, int, int, int, np.ndarray]:
    """One fusion cycle over the packed table ``Fin`` (N, float_width), ``Iin``
    (N, INT_WIDTH) with the detections ``z`` (M, m) of a frame at ``t``.

    ``ws`` and ``wi`` are the reusable float64 and int64 workspaces: every scratch
    array of the cycle is carved from them (what does not fit is allocated). Returns
    the packed table after the frame, the next track id, the workspace sizes the
    cycle needed (so that the caller can grow them for the next one), and the NIS of
    every update (``TrackerState.nis``).
    """
    n, m, N, M = ci[CI_N], ci[CI_M], Fin.shape[0], z.shape[0]
    imm = ci[CI_MOTION] == MOTION_IMM
    r = ci[CI_R]
    R1 = max(r, 1)
    nn = n * n
    o_born = n + nn
    of = np.zeros(1, np.int64)   # bump offsets into the workspaces
    oi = np.zeros(1, np.int64)
    S = _fw(ws, of, (4, SCRATCH, SCRATCH))
    W = _fw(ws, of, (5, SCRATCH, SCRATCH))
    # -- prediction and ego compensation ----------------------------------------------
    X = _fw(ws, of, (N, n))
    P = _fw(ws, of, (N, n, n))
    MX = _fw(ws, of, (N, R1, n))
    MP = _fw(ws, of, (N, R1, n, n))
    MU = _fw(ws, of, (N, R1))
    C = _fw(ws, of, (N, R1))
    X0 = _fw(ws, of, (R1, n))
    P0 = _fw(ws, of, (R1, n, n))
    wmix = _fw(ws, of, (R1, R1))
    Fm = _fw(ws, of, (R1, SCRATCH, SCRATCH))
    Qm = _fw(ws, of, (R1, SCRATCH, SCRATCH))
    for j in range(R1):
        model_matrices(ci, cf, j, dt, Fm[j], Qm[j])
    Te = _fw(ws, of, (n, n))
    shift = _fw(ws, of, (n,))
    has_ego = ego_map(ci, n, speed, yaw, dt, Te, shift)
    unmodelled = cf[CF_UNMODELLED_VAR]
    Pi = _fw(ws, of, (R1, R1))
    for a in range(r):
        for b in range(r):
            Pi[a, b] = cf[CF_PI + a * r + b]
    D = ci[CI_ERR_D]    # the sensors' error states in the state
    Fj = _fw(ws, of, (SCRATCH, SCRATCH))
    ea = _fw(ws, of, (2, MAX_ERR))
    error_laws(ci, cf, dt, ea)   # (a, q) of each error state over dt, once a frame
    lone_cv = (not imm and ci[CI_MODELS] == MOTION_CV and n == 4 and ci[CI_MODELS + 3] == 0
               and ci[CI_MODELS + 4] == 1 and ci[CI_MODELS + 5] == 2
               and ci[CI_MODELS + 6] == 3)
    if imm:
        imm_predict_rows(ci, cf, Fin, N, r, n, dt, Fm, Qm, Pi, MU, MX, MP, C, X0, P0, wmix,
                         unmodelled, has_ego, Te, shift, X, P, S, Fj, ea)
    for i in range(0 if lone_cv or imm else N):   # a lone model (CV: below, at once)
        for a in range(n):
            X0[0, a] = Fin[i, a]
            for b in range(n):
                P0[0, a, b] = Fin[i, n + a * n + b]
        predict_model(ci, np.int64(0), dt, Fm, Qm, X0, P0, MX, MP, i, n, unmodelled,
                      np.bool_(False), S, Fj)
        if D > 0:
            predict_errors(ci, cf, np.int64(0), dt,
                           Fj if ci[CI_MODELS] == MOTION_CT else Fm[0],
                           X0, P0, MX, MP, i, ea)
        if has_ego:
            apply_ego(ci, Te, shift, MX, MP, i, np.int64(0), n)
        for a in range(n):
            X[i, a] = MX[i, 0, a]
            for b in range(n):
                P[i, a, b] = MP[i, 0, a, b]
    if lone_cv:
        predict_cv_packed(Fin, N, dt, Qm, X, P, S)
        if has_ego:
            apply_ego_rows(ci, Te, shift, X, P, MX, MP, N, n)
    # -- measurement prediction --------------------------------------------------------
    Hf = _fw(ws, of, (m, n))
    zc = _fw(ws, of, (m,))
    sensor_map(ci, n, m, speed, yaw, Hf, zc)
    Rd = _fw(ws, of, (m,))
    for j in range(m):
        Rd[j] = cf[CF_R + j]
    zp = _fw(ws, of, (N, m))
    Pzz = _fw(ws, of, (N, m, m))
    Pxz = _fw(ws, of, (N, n, m))
    Hc = _iw(wi, oi, (m, 2))
    Hv = _fw(ws, of, (m, 2))
    # the reporting sensor's error states: z = H s + B e (H += B on their columns), B
    # constant (sensor frame) or per track at its predicted position (line of sight)
    d_l = ci[CI_LERR_D]
    los = lane_errors_per_track(ci)
    e0, e1 = ci[CI_E], ci[CI_E + 1]
    Bl = _fw(ws, of, (m, MAX_ERR))
    Hl = _fw(ws, of, (m, n))
    if d_l > 0 and not los:
        error_matrix(ci, 0.0, 0.0, Bl)
        add_error_columns(ci, Hf, Bl, m, Hl)
        for a in range(m):
            for b in range(n):
                Hf[a, b] = Hl[a, b]
    # the polar radar (EKF: h(s) and H = J(s) T per track; UKF), its azimuth column ``ang``
    polar = ci[CI_SENSOR] == SENSOR_POLAR or ci[CI_SENSOR] == SENSOR_POLAR_UKF
    ang = ci[CI_ANGULAR]
    h_rows = (not polar) and row_entries(Hf, m, n, Hc, Hv)   # H by its entries per row
    if h_rows and not los:
        measure_rows_all(Hc, Hv, zc, X, P, N, zp, Pzz, Pxz, n, m)
    if los:
        measure_los_rows(ci, Hf, Bl, Hl, zc, X, P, N, zp, Pzz, Pxz, n, m, e0, e1)
    Hs = _fw(ws, of, (4, n))
    zs = _fw(ws, of, (4,))
    Up = _fw(ws, of, (6 if polar else 0, SCRATCH, SCRATCH))   # the UKF's scratch
    if polar:
        state_map(ci, n, speed, yaw, Hs, zs)
        measure_polar_rows(ci, cf, Hs, zs, X, P, N, zp, Pzz, Pxz, n, m, Hl, zc, Up)
    for i in range(N if not los and not h_rows and not polar else 0):
        measure(Hf, zc, X, P, i, zp, Pzz, Pxz, i, n, m)
    # the sensor noise: N_S shared (Rn[0]), or R_i per track at its predicted position
    px, py = ci[CI_POS_X], ci[CI_POS_Y]
    per_track = range_noise(cf)
    Rn = _fw(ws, of, (N if per_track else 1, m, m))
    if per_track:
        noise_rows(ci, cf, m, X, e0, e1, N, Rn)
    else:
        Rn[0, :, :] = 0.0
        for j in range(m):
            Rn[0, j, j] = Rd[j]
    # what the cost and the gate see: R plus association_margin B Sigma B^T (the error
    # states' stationary covariance, FrameErrors.association_noise), else R itself
    margin = cf[CF_LERR_MARGIN] if d_l > 0 else 0.0
    assoc_extra = margin > 0.0
    ra_per = per_track or assoc_extra
    Ra = Rn
    if assoc_extra:
        Ra = _fw(ws, of, (N, m, m))
        _association_noise_rows(ci, cf, X, e0, e1, Bl, Rn, per_track, margin, N, m, Ra)
    cost_cov, gate_cov = ci[CI_COST_COV], ci[CI_GATE_COV]
    is_chi2 = ci[CI_GATE] == GATE_CHI2
    need_pred = cost_cov != COV_INNOVATION or (is_chi2 and gate_cov != COV_INNOVATION)
    need_innov = cost_cov == COV_INNOVATION or (is_chi2 and gate_cov == COV_INNOVATION)
    Lp = _fw(ws, of, (N, m, m))
    Li = _fw(ws, of, (N, m, m))
    if m == 4:
        if need_pred:
            _chol4_rows(Pzz, N, Rn, np.bool_(False), np.bool_(False), Lp)
        if need_innov:
            _chol4_rows(Pzz, N, Ra, ra_per, np.bool_(True), Li)
    for i in range(N if m != 4 else 0):
        if need_pred:
            _chol_at(Pzz, i, Rn, np.int64(0), np.bool_(False), Lp, m)
        if need_innov:
            _chol_at(Pzz, i, Ra, i if ra_per else 0, np.bool_(True), Li, m)
    Lc = Li if cost_cov == COV_INNOVATION else Lp
    Lg = Li if gate_cov == COV_INNOVATION else Lp
    nll = ci[CI_COST] == COST_NLL
    logdet = _fw(ws, of, (N,))
    if nll:
        for i in range(N):
            s = 0.0
            for a in range(m):
                s += math.log(Lc[i, a, a])
            logdet[i] = 2.0 * s
    # -- the gate's reach: the spatial pre-gate and a cheap test before d2 ----------------
    gamma = cf[CF_GATE]
    cap = cf[CF_GATE_CAP] if is_chi2 else 0.0   # only reached through the reach below
    radius = _fw(ws, of, (N,))
    has_reach = gate_reach(Pzz, N, px, py, is_chi2, gamma, cap,
                           gate_cov == COV_INNOVATION, Ra, ra_per, radius)
    sparse = N * M > ci[CI_DENSE_LIMIT] and has_reach and N > 0 and M > 0
    gnn = ci[CI_ASSOC] == ASSOC_GNN
    pda = ci[CI_ASSOC] == ASSOC_PDA   # soft: every track with a gated detection updated
    every_pair = gnn and ci[CI_ORDER] == ORDER_AFTER   # the assignment sees every candidate
    # -- cost, gate and association ------------------------------------------------------
    chosen_t = _iw(wi, oi, (N if pda else min(N, M),))
    chosen_d = _iw(wi, oi, (N if pda else min(N, M),))
    used = _iw(wi, oi, (M,))     # the detections no new track may start from
    used[:] = 0
    beta0 = _fw(ws, of, (N,))    # PDA: each updated track's miss probability, its pairs
    k_lo = _iw(wi, oi, (N,))     # k_lo[p]:k_hi[p] of pt, pd and their weights pw
    k_hi = _iw(wi, oi, (N,))
    L = np.int64(0)     # not the literal 0: see the module's docstring
    pd = _iw(wi, oi, (0,))   # the gated pairs' detections and costs (PDA's weights),
    pc = _fw(ws, of, (0,))   # below unless the paper's order
    if every_pair and not sparse:
        # the paper's full Hungarian over every pair, then the gate
        L = assign_then_gate(z, zp, Lc, Lg, N, M, m, ang, logdet, nll, is_chi2, gamma, px, py,
                             _fw(ws, of, (N * M,)), _iw(wi, oi, (min(N, M),)),
                             _iw(wi, oi, (min(N, M),)), chosen_t, chosen_d)
    else:
        if sparse:
            cand_t, cand_d = _grid_pairs(zp, z, px, py, radius)
        else:   # unread (K below is N M); no allocation
            cand_t = _iw(wi, oi, (0,))
            cand_d = _iw(wi, oi, (0,))
        K = cand_t.shape[0] if sparse else N * M
        pt = _iw(wi, oi, (K,))
        pd = _iw(wi, oi, (K,))
        pc = _fw(ws, of, (K,))
        pa = _iw(wi, oi, (K,))
        q = np.int64(0)
        i, j = 0, -1
        if not sparse and not every_pair and m == 4 and is_chi2:
            K = 0     # every pair, by the loop with registers
            q = _gate_first_dense4(z, zp, Lg, Lc, gate_cov == cost_cov, logdet, nll, radius,
                                   has_reach, px, py, gamma, N, M, pt, pd, pc, pa)
        for k in range(K):
            if sparse:
                i, j = cand_t[k], cand_d[k]
            else:   # track major, without a division per pair
                j += 1
                if j == M:
                    i, j = i + 1, 0
            if not every_pair:
                if has_reach:   # a cheap bound first: farther than the reach never passes
                    dx, dy = z[j, px] - zp[i, px], z[j, py] - zp[i, py]
                    if dx * dx + dy * dy > radius[i] * radius[i]:
                        continue
                if not _admit(z, j, zp, i, Lg, m, ang, is_chi2, gamma, px, py):
                    continue
                pa[q] = 1
            else:
                pa[q] = 1 if _admit(z, j, zp, i, Lg, m, ang, is_chi2, gamma, px, py) else 0
            d2 = _d2(z, j, zp, i, Lc, m, ang)
            pc[q] = d2 + logdet[i] if nll else d2
            pt[q] = i
            pd[q] = j
            q += 1
        pick = _iw(wi, oi, (max(q, 1),))
        if pda:     # pc becomes each pair's weight beta
            L = _pda_weights(cf, z, zp, Lg, m, ang, pt, pd, q, pc, beta0, k_lo, k_hi,
                             chosen_t, chosen_d, used)
        else:
            if gnn:
                n_pick = _cluster_assign(N, M, pt[:q], pd[:q], pc[:q], pick)
            else:
                n_pick = _nearest(N, M, pt, pd, pc, q, pick)
            L = admitted_picks(pick, n_pick, pa, pt, pd, chosen_t, chosen_d)
    # -- NIS of every update: y^T S^-1 y with S = H P H^T + R at the predicted state
    # (the numpy path's TrackerState.nis, in the order of the chosen pairs) ------------
    nis = np.empty(L)   # (without need_innov or with assoc_extra: factor S with R)
    _nis_pairs(Pzz, Rn, per_track, not need_innov or assoc_extra, Li, z, zp, chosen_t,
               chosen_d, L, m, ang, nis)
    # -- correction --------------------------------------------------------------------
    hit = _iw(wi, oi, (N,))
    hit[:] = 0
    XU = _fw(ws, of, (L, n))
    PU = _fw(ws, of, (L, n, n))
    zq = _fw(ws, of, (1, m))
    Pzq = _fw(ws, of, (1, m, m))
    Pxq = _fw(ws, of, (1, n, m))
    xq = _fw(ws, of, (1, n))
    Pq = _fw(ws, of, (1, n, n))
    yv = _fw(ws, of, (m,))
    ll = _fw(ws, of, (R1,))
    Rq = _fw(ws, of, (1, m, m))
    min_hit = cf[CF_MIN_HIT_PROBABILITY]
    for p in range(L):   # PDA: a hit when 1 - beta0 reaches M-of-N's min_hit_probability
        hit[chosen_t[p]] = 1 if not pda or 1.0 - beta0[p] >= min_hit else 0
        used[chosen_d[p]] = 1
    per_h = los or polar    # a measurement matrix per track: P - K S K^T, not Joseph's
    if pda:     # every gated detection, weighted (pt, pd, pc of the association)
        _pda_rows(X, P, chosen_t, L, Pzz, Pxz, Rn, per_track, z, zp, ang, pd, pc, k_lo, k_hi,
                  beta0, n, m, XU, PU, W)
    elif not imm and not per_h:
        _joseph_rows(X, P, chosen_t, chosen_d, L, z, zp, yv, Pzz, Pxz, Rd, Rn, per_track, Hf,
                     Hc, Hv, h_rows, n, m, XU, PU, W)
    for p in range(L if per_h and not imm and not pda else 0):
        i, j = chosen_t[p], chosen_d[p]
        for a in range(m):
            yv[a] = z[j, a] - zp[i, a]
        if ang >= 0:
            yv[ang] = wrap_angle(yv[ang])
        _general_update(X, P, i, yv, Pzz, Pxz, i, Rd, Rn, i if per_track else 0, per_track,
                        n, m, XU, PU, p, W)
    if imm and polar:
        _imm_update_polar_pairs(ci, cf, chosen_t, chosen_d, L, z, MX, MP, C, r, n, m, ang, Hs,
                                zs, Hl, zc, Up, zq, Pzq, Pxq, yv, Rd, Rn, xq, Pq, W, ll, XU,
                                PU)
    elif imm:
        _imm_update_pairs(ci, cf, chosen_t, chosen_d, L, z, MX, MP, C, r, n, m, los, h_rows,
                          per_track, e0, e1, Bl, Hf, Hl, Hc, Hv, zc, zq, Pzq, Pxq, yv, Rq, Rd,
                          Rn, xq, Pq, W, ll, XU, PU)
    # -- births: the sensor's initiate, in the tracking frame --------------------------
    B = 0
    for j in range(M):
        if used[j] == 0:
            B += 1
    xb = _fw(ws, of, (B, n))
    xb[:, :] = 0.0
    # one birth covariance, or one per detection (with R_i, or the reporting sensor's
    # error states: Tracker._births)
    per_birth = per_track or d_l > 0 or polar
    nb = B if per_birth else 1
    Pb = _fw(ws, of, (nb, n, n))
    Pb[:, :, :] = 0.0
    Ps0 = _fw(ws, of, (4, 4))
    A = _fw(ws, of, (4, 4))
    bvec = _fw(ws, of, (4,))
    over_ground = birth_prior(ci, cf, m, speed, yaw, Ps0, A, bvec)
    Pt = _fw(ws, of, (4, 4))
    P4 = _fw(ws, of, (4, 4))
    Ps = _fw(ws, of, (4, 4))
    E = ci[CI_E:CI_E + 4]
    if not per_birth:
        _birth_covariance(ci, cf, Ps0, A, over_ground, n, Pb, np.int64(0), Pt, Ps)
        _error_prior(ci, cf, Pb, np.int64(0))
    s0 = _fw(ws, of, (4,))
    zj = _fw(ws, of, (m,))
    Pse = _fw(ws, of, (4, MAX_ERR))
    Gb = _fw(ws, of, (4, m))
    q = np.int64(0)     # not the literal 0 (the module docstring)
    for j in range(M):
        if used[j] != 0:
            continue
        for a in range(m):
            zj[a] = z[j, a]
        if d_l > 0:     # z - B mu, B at the detection (its initiate's position)
            error_matrix(ci, z[j, px] if px >= 0 else 0.0, z[j, py] if py >= 0 else 0.0,
                         Bl)
            for a in range(m):
                acc = 0.0
                for k in range(d_l):
                    acc += Bl[a, k] * cf[CF_ERR_MU + ci[CI_LERR_J + k]]
                zj[a] = zj[a] - acc
        if polar:   # PolarRadar.initiate (no error states of its own: spec.assemble)
            polar_birth(ci, cf, zj, m, s0, P4, Gb)
            _birth_covariance(ci, cf, P4, A, over_ground, n, Pb, q, Pt, Ps)
            _error_prior(ci, cf, Pb, q)
        else:
            for k in range(4):
                s0[k] = 0.0
            for a in range(m):
                s0[ci[CI_MEAS + a]] = zj[a]
        if per_birth and not polar:
            P4[:, :] = Ps0
            if per_track:   # initiate: P0 + H^T (R_i - N_S) H, R_i at the detection
                noise_at(ci, cf, m, zj[px], zj[py], Rq, 0)
                for a in range(m):
                    for b in range(m):
                        ns = cf[CF_R + a] if a == b else 0.0
                        P4[ci[CI_MEAS + a], ci[CI_MEAS + b]] = (
                            Ps0[ci[CI_MEAS + a], ci[CI_MEAS + b]] + (Rq[0, a, b] - ns))
            if d_l > 0:     # + J B Sigma B^T J^T, and Cov(s, e) = -J B Sigma
                for a in range(m):
                    for b in range(m):
                        P4[ci[CI_MEAS + a], ci[CI_MEAS + b]] += _error_cov(ci, cf, Bl, a, b)
                for a in range(4):
                    for k in range(d_l):
                        Pse[a, k] = 0.0
                for a in range(m):
                    for k in range(d_l):
                        Pse[ci[CI_MEAS + a], k] = -(Bl[a, k]
                                                    * cf[CF_ERR_BIRTH + ci[CI_LERR_J + k]])
            _birth_covariance(ci, cf, P4, A, over_ground, n, Pb, q, Pt, Ps)
            _error_prior(ci, cf, Pb, q)
            if d_l > 0:
                for a in range(4):
                    for k in range(d_l):
                        if over_ground:
                            acc = 0.0
                            for c in range(4):
                                acc += A[a, c] * Pse[c, k]
                        else:
                            acc = Pse[a, k]
                        e = ci[CI_ERR_IDX + ci[CI_LERR_J + k]]
                        Pb[q, E[a], e] += acc
                        Pb[q, e, E[a]] += acc
        birth_state(s0, A, bvec, over_ground, E, xb, q)
        for k in range(D):
            xb[q, ci[CI_ERR_IDX + k]] = cf[CF_ERR_MU + k]
        q += 1
    # -- track management ---------------------------------------------------------------
    width = float_width(n, r)
    born = _iw(wi, oi, (B,))   # which births start a track
    born[:] = 1
    n_born = B
    if ci[CI_MANAGER] == MANAGER_PAPER:
        n_keep = int(L)
        Fo = np.empty((L + B, width))
        Io = np.empty((L + B, INT_WIDTH), np.int64)
        _write_updated(Fo, Io, L, n, r, XU, PU, chosen_t, Fin, Iin, o_born, t, MX, MP, C)
    else:
        keep = _iw(wi, oi, (N,))
        row_of = _iw(wi, oi, (N,))
        row_of[:] = -1
        for p in range(L):
            row_of[chosen_t[p]] = p
        window = ci[CI_CONFIRM_WINDOW]
        confirm = ci[CI_CONFIRM_HITS]
        max_coast = cf[CF_MAX_COAST_S]
        hist = _iw(wi, oi, (N,))
        miss = _iw(wi, oi, (N,))
        last = _fw(ws, of, (N,))
        stat = _iw(wi, oi, (N,))
        n_keep = 0
        for i in range(N):
            h = hit[i] != 0
            counted = h if M == 0 else (h or _coverage(X[i, 0], X[i, 1], fov_lo, fov_hi,
                                                        max_range))
            hv = Iin[i, I_HISTORY]
            if counted:
                hv = (hv << 1) | (1 if h else 0)
            hv &= HISTORY_MASK
            hist[i] = hv
            miss[i] = 0 if h else Iin[i, I_MISSES] + (1 if counted else 0)
            last[i] = t if h else Fin[i, o_born + 1]
            recent = _popcount(hv & ((1 << window) - 1))
            st = Iin[i, I_STATUS]
            if st == TENTATIVE and recent >= confirm:
                st = CONFIRMED
            if st != TENTATIVE and h:
                st = CONFIRMED
            if st == CONFIRMED and not h and counted:
                st = COASTING
            stat[i] = st
            seen = min(_bit_length(hv), window)
            if st == TENTATIVE:
                ok = (recent + (window - seen) >= confirm) and t - last[i] <= max_coast
            else:
                ok = miss[i] < ci[CI_MAX_MISSES] and t - last[i] <= max_coast
            keep[i] = 1 if ok else 0
            if ok:
                n_keep += 1
        birth_gamma, birth_cap = cf[CF_BIRTH_GATE], cf[CF_BIRTH_GATE_MAX]
        if ci[CI_CONFIRM_GATE] != 0 and birth_gamma > 0:
            n_keep -= _confirm_gate(N, keep, stat, Iin, hit, row_of, XU, PU, X, P,
                                    birth_gamma, birth_cap, cf[CF_CONFIRM_MAX_SPEED])
        new_id = _iw(wi, oi, (N,))
        new_born = _fw(ws, of, (N,))
        for i in range(N):
            new_id[i] = Iin[i, I_ID]
            new_born[i] = Fin[i, o_born]
        if ci[CI_REID] != REID_OFF and n_keep > 1:
            n_keep -= _reidentify(cf, N, keep, stat, hit, last, Iin, Fin, o_born, row_of, XU,
                                  PU, X, P, t, new_id, new_born, ci[CI_REID], MX, r)
        if birth_gamma > 0:   # no birth inside the position gate of a kept track
            for b in range(B):
                kb = b if per_birth else 0
                for i in range(N):
                    if keep[i] == 0:
                        continue
                    p = row_of[i]    # the kept track's state: corrected, else predicted
                    inside = (_birth_gated(xb, Pb, b, kb, XU, PU, p, birth_gamma, birth_cap)
                              if p >= 0 else
                              _birth_gated(xb, Pb, b, kb, X, P, i, birth_gamma, birth_cap))
                    if inside:
                        born[b] = 0
                        n_born -= 1
                        break
        Fo = np.empty((n_keep + n_born, width))
        Io = np.empty((n_keep + n_born, INT_WIDTH), np.int64)
        _write_kept(Fo, Io, N, n, r, keep, row_of, XU, PU, X, P, new_born, last, MX, MP, C,
                    new_id, Iin, hit, miss, hist, stat)
    write_births(ci, cf, Fo, Io, n_keep, B, born, xb, Pb, per_birth, n, r, t, next_id)
    return Fo, Io, next_id + n_born, of[0], oi[0], nis
