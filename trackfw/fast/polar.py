"""Compiled row kernels of the polar radar (``trackfw.sensors.PolarRadar``, its EKF and
its UKF): the measurement prediction of every track, a new track from one detection,
and the wrap of an angle's innovation.

They reproduce ``trackfw.sensors.polar``'s ``polar_measurement``, ``polar_jacobian``,
``sigma_points`` and ``PolarRadar.measure`` / ``initiate``, and ``Tracker._measurement``'s
map of the state to the sensor's ``s = [x, y, vx, vy]`` (``s = T x + c``; ``H = J T``
for the EKF), to rounding: the numpy path's ``P T^T Ps^-1 Psz`` is ``P H^T`` for the
EKF (the oracle tests ask for 1e-9). The measured
columns arrive in ``ci[CI_MEAS:]`` as their index in ``POLAR_COLUMNS``
(:mod:`trackfw.fast.layout`'s ``POLAR_*``).
"""

from __future__ import annotations

import math

import numpy as np

from trackfw.fast.algebra import cholesky, solve_right_chol
from trackfw.fast.jit import njit
from trackfw.fast.layout import (
    CF_MIN_RANGE,
    CF_R,
    CF_UKF,
    CF_UNMEASURED_VAR,
    CI_MEAS,
    CI_SENSOR,
    POLAR_AZIMUTH,
    POLAR_RANGE,
    POLAR_RANGE_RATE,
    SENSOR_POLAR_UKF,
)
from trackfw.fast.stages import _measure_body

_TWO_PI = 2.0 * math.pi


@njit(inline="always")
def wrap_angle(a: float) -> float:
    """``a`` wrapped to [-pi, pi), as ``kalman.wrap_angles``: ``(a + pi) % 2 pi - pi``."""
    return (a + math.pi) % _TWO_PI - math.pi


@njit(refcounts=False)
def measure_polar_rows(ci: np.ndarray, cf: np.ndarray, Hs: np.ndarray, zs: np.ndarray,
                       X: np.ndarray, P: np.ndarray, N: int, zp: np.ndarray,
                       Pzz: np.ndarray, Pxz: np.ndarray, n: int, m: int, Hl: np.ndarray,
                       hz: np.ndarray, U: np.ndarray) -> None:
    """:func:`measure_polar` of every track ``X[i], P[i]`` into row ``i`` of the
    outputs, in one call."""
    for i in range(N):
        measure_polar(ci, cf, Hs, zs, X, P, i, zp, Pzz, Pxz, i, n, m, Hl, hz, U)


@njit(refcounts=False)
def measure_polar(ci: np.ndarray, cf: np.ndarray, Hs: np.ndarray, zs: np.ndarray,
                  X: np.ndarray, P: np.ndarray, i: int, zp: np.ndarray, Pzz: np.ndarray,
                  Pxz: np.ndarray, o: int, n: int, m: int, Hl: np.ndarray,
                  hz: np.ndarray, U: np.ndarray) -> None:
    """The EKF's prediction of ``X[i], P[i]`` into row ``o`` of the outputs: ``s = Hs x +
    zs`` (:func:`~trackfw.fast.stages.state_map`), ``zp = h(s)``, and with the track's
    own ``H = J(s) Hs`` (in ``Hl``), ``Pxz = P H^T`` and ``Pzz = H P H^T`` (``hz``:
    scratch of ``m``); the UKF's (:func:`measure_ukf`, ``U`` its scratch) for
    ``SENSOR_POLAR_UKF``."""
    if ci[CI_SENSOR] == SENSOR_POLAR_UKF:
        measure_ukf(ci, cf, Hs, zs, X, P, i, zp, Pzz, Pxz, o, n, m, hz, U)
        return
    rmin = cf[CF_MIN_RANGE]
    s0, s1, s2, s3 = 0.0, 0.0, 0.0, 0.0
    for b in range(n):
        xb = X[i, b]
        s0 += Hs[0, b] * xb
        s1 += Hs[1, b] * xb
        s2 += Hs[2, b] * xb
        s3 += Hs[3, b] * xb
    x, y, vx, vy = s0 + zs[0], s1 + zs[1], s2 + zs[2], s3 + zs[3]
    r = math.hypot(x, y)
    rc = max(r, rmin)
    for j in range(m):
        code = ci[CI_MEAS + j]
        j2 = 0.0
        j3 = 0.0
        if code == POLAR_RANGE:
            hz[j] = r
            j0, j1 = x / rc, y / rc
        elif code == POLAR_AZIMUTH:
            hz[j] = math.atan2(y, x)
            j0, j1 = -y / rc ** 2, x / rc ** 2
        else:   # POLAR_RANGE_RATE: the clamped derivative within min_range_m
            hz[j] = (x * vx + y * vy) / rc
            cross = vx * y - vy * x
            if r < rmin:
                j0, j1 = vx / rc, vy / rc
            else:
                j0, j1 = y * cross / rc ** 3, -x * cross / rc ** 3
            j2, j3 = x / rc, y / rc
        for b in range(n):
            Hl[j, b] = j0 * Hs[0, b] + j1 * Hs[1, b] + j2 * Hs[2, b] + j3 * Hs[3, b]
    _measure_body(Hl, hz, X, P, i, zp, Pzz, Pxz, o, n, m)
    for j in range(m):
        zp[o, j] = hz[j]


@njit(inline="always")
def _h(code: int, x: float, y: float, vx: float, vy: float, rmin: float) -> float:
    """``polar_measurement``'s column ``code`` of ``s = [x, y, vx, vy]``."""
    if code == POLAR_RANGE:
        return math.hypot(x, y)
    if code == POLAR_AZIMUTH:
        return math.atan2(y, x)
    return (x * vx + y * vy) / max(math.hypot(x, y), rmin)


@njit(refcounts=False)
def measure_ukf(ci: np.ndarray, cf: np.ndarray, Hs: np.ndarray, zs: np.ndarray,
                X: np.ndarray, P: np.ndarray, i: int, zp: np.ndarray, Pzz: np.ndarray,
                Pxz: np.ndarray, o: int, n: int, m: int, hz: np.ndarray,
                U: np.ndarray) -> None:
    """``PolarRadar.measure`` with ``method="ukf"`` of ``X[i], P[i]`` into row ``o``:
    ``s = Hs x + zs``, ``Ps = Hs P Hs^T``, the 9 sigma points ``s``, ``s +- L[:, k]``
    (``L L^T = c Ps``), their ``h``, ``zp`` their ``Wm``-weighted mean (the azimuth's on
    the circle), ``Pzz = sum Wc dZ dZ^T`` and ``Psz = sum Wc dX dZ^T`` (azimuth residuals
    wrapped), and ``Pxz = P Hs^T Ps^-1 Psz`` (``Tracker._measurement``). ``U`` (6,
    SCRATCH, SCRATCH): scratch."""
    rmin = cf[CF_MIN_RANGE]
    wm0, wc0, wi, c = cf[CF_UKF], cf[CF_UKF + 1], cf[CF_UKF + 2], cf[CF_UKF + 3]
    Ps, L, sig, Z, Psz, HP = U[0], U[1], U[2], U[3], U[4], U[5]
    for a in range(4):          # s, and Hs P (4, n)
        acc = 0.0
        for b in range(n):
            acc += Hs[a, b] * X[i, b]
        sig[0, a] = acc + zs[a]
        for b in range(n):
            acc = 0.0
            for k in range(n):
                if Hs[a, k] != 0.0:
                    acc += Hs[a, k] * P[i, k, b]
            HP[a, b] = acc
    for a in range(4):          # Ps = (Hs P) Hs^T, and c Ps (into Psz, for its factor)
        for b in range(4):
            acc = 0.0
            for k in range(n):
                if Hs[b, k] != 0.0:
                    acc += HP[a, k] * Hs[b, k]
            Ps[a, b] = acc
            Psz[a, b] = c * acc
    cholesky(Psz, L, np.int64(4))
    for k in range(4):          # sigma points: s, s + L[:, k], s - L[:, k]
        for a in range(4):
            sig[1 + k, a] = sig[0, a] + L[a, k]
            sig[5 + k, a] = sig[0, a] - L[a, k]
    for p in range(9):
        for j in range(m):
            Z[p, j] = _h(ci[CI_MEAS + j], sig[p, 0], sig[p, 1], sig[p, 2], sig[p, 3], rmin)
    for j in range(m):          # the weighted mean (the azimuth's: circular)
        if ci[CI_MEAS + j] == POLAR_AZIMUTH:
            sn = wm0 * math.sin(Z[0, j])
            cs = wm0 * math.cos(Z[0, j])
            for p in range(1, 9):
                sn += wi * math.sin(Z[p, j])
                cs += wi * math.cos(Z[p, j])
            hz[j] = math.atan2(sn, cs)
        else:
            acc = wm0 * Z[0, j]
            for p in range(1, 9):
                acc += wi * Z[p, j]
            hz[j] = acc
    for p in range(9):          # residuals dZ in place of Z, dX in place of the points
        for j in range(m):
            dz = Z[p, j] - hz[j]
            Z[p, j] = wrap_angle(dz) if ci[CI_MEAS + j] == POLAR_AZIMUTH else dz
    for p in range(8, -1, -1):
        for a in range(4):
            sig[p, a] = sig[p, a] - sig[0, a]
    for a in range(m):
        for b in range(m):
            acc = wc0 * Z[0, a] * Z[0, b]
            for p in range(1, 9):
                acc += wi * Z[p, a] * Z[p, b]
            Pzz[o, a, b] = acc
    for a in range(4):          # Psz^T (m, 4) into sig's rows (dX read first)
        for j in range(m):
            acc = wc0 * sig[0, a] * Z[0, j]
            for p in range(1, 9):
                acc += wi * sig[p, a] * Z[p, j]
            Psz[j, a] = acc
    cholesky(Ps, L, np.int64(4))
    solve_right_chol(Psz, L, sig, m, np.int64(4))   # G^T = Psz^T Ps^-1 (m, 4)
    for r in range(n):          # Pxz = P Hs^T G = (Hs P)^T G
        for j in range(m):
            acc = 0.0
            for a in range(4):
                acc += HP[a, r] * sig[j, a]
            Pxz[o, r, j] = acc
    for j in range(m):
        zp[o, j] = hz[j]


@njit
def polar_birth(ci: np.ndarray, cf: np.ndarray, z: np.ndarray, m: int, s0: np.ndarray,
                P0: np.ndarray, G: np.ndarray) -> None:
    """``PolarRadar.initiate`` of one detection ``z`` (m,): ``s0`` (4,) and its
    covariance ``P0`` (4, 4) in the sensor's quantities: position ``r (cos a, sin a)``,
    velocity ``rr (cos a, sin a)`` with ``unmeasured_var`` across the line of sight (both
    components without a range rate), ``G R G^T`` plus that, symmetrised (``G``: scratch
    of (4, m) or more)."""
    ir, ia, irr = -1, -1, -1
    for j in range(m):
        code = ci[CI_MEAS + j]
        if code == POLAR_RANGE:
            ir = j
        elif code == POLAR_AZIMUTH:
            ia = j
        elif code == POLAR_RANGE_RATE:
            irr = j
    r, a = z[ir], z[ia]
    rr = z[irr] if irr >= 0 else 0.0
    ca, sa = math.cos(a), math.sin(a)
    rc = max(abs(r), cf[CF_MIN_RANGE])
    s0[0], s0[1], s0[2], s0[3] = r * ca, r * sa, rr * ca, rr * sa
    G[:, :] = 0.0
    G[0, ir], G[1, ir] = ca, sa
    G[0, ia], G[1, ia] = -rc * sa, rc * ca
    if irr >= 0:
        G[2, irr], G[3, irr] = ca, sa
        G[2, ia], G[3, ia] = -rr * sa, rr * ca
    for p in range(4):
        for q in range(4):
            acc = 0.0
            for c in range(m):
                acc += G[p, c] * cf[CF_R + c] * G[q, c]
            P0[p, q] = acc
    u = cf[CF_UNMEASURED_VAR]
    if irr >= 0:    # the tangential direction (-sin a, cos a)
        P0[2, 2] += u * sa * sa
        P0[2, 3] += u * -sa * ca
        P0[3, 2] += u * ca * -sa
        P0[3, 3] += u * ca * ca
    else:
        P0[2, 2] += u
        P0[3, 3] += u
    for p in range(4):
        for q in range(p + 1, 4):
            v = 0.5 * (P0[p, q] + P0[q, p])
            P0[p, q] = v
            P0[q, p] = v
