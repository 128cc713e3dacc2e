"""Compiled row kernels of the cycle's stages: motion models, ego compensation, the
linear sensor's prediction and its range-dependent noise, the IMM's mixing and
combination. Each works on one
track's arrays (or a block of them) in place; :mod:`trackfw.fast.cycle` drives them.

They reproduce the numpy path's arithmetic (``trackfw.motion``, ``trackfw.ego``,
``trackfw.sensors.linear``, ``trackfw.kalman``) operation for operation where the order
matters, so the two paths agree to rounding (the oracle tests ask for 1e-9).
"""

from __future__ import annotations

import math

import numpy as np

from trackfw.fast.jit import njit
from trackfw.fast.layout import (
    CF_AZIMUTH_RATE_VAR,
    CF_AZIMUTH_VAR,
    CF_ERR_MU,
    CF_ERR_Q,
    CF_ERR_TAU,
    CF_MODELS,
    CF_PS,
    CF_R,
    CI_E,
    CI_EGO,
    CI_ERR_D,
    CI_ERR_IDX,
    CI_ERR_KIND,
    CI_LERR_COL,
    CI_LERR_D,
    CI_LERR_FRAME,
    CI_LERR_J,
    CI_LERR_PAIRS,
    CI_MEAS,
    CI_MODELS,
    CI_PAIRS,
    CI_VELOCITY,
    EGO_NONE,
    EGO_PAPER,
    ERR_FRAME_ANGULAR,
    ERR_FRAME_SENSOR,
    ERR_GAUSS_MARKOV,
    MODEL_FLOATS,
    MODEL_INTS,
    MOTION_CA,
    MOTION_CT,
    MOTION_CV,
    MOTION_STATIONARY,
    NOISE_CONTINUOUS,
    NOISE_SENSOR,
    VELOCITY_OVER_GROUND,
)

_SERIES_BELOW = 0.1


@njit(inline="always")
def turn_coefficients(u: float) -> tuple[float, float, float, float]:
    """``sin(u)/u``, ``(1 - cos u)/u`` and their derivatives (``trackfw.motion.ct``);
    inlined into the CT prediction (a call a track and frame)."""
    if abs(u) < _SERIES_BELOW:
        u2 = u * u
        sinc = 1 - u2 / 6 * (1 - u2 / 20 * (1 - u2 / 42 * (1 - u2 / 72)))
        cosc = u / 2 * (1 - u2 / 12 * (1 - u2 / 30 * (1 - u2 / 56 * (1 - u2 / 90))))
        dsinc = u * (-1 / 3 + u2 * (1 / 30 + u2 * (-1 / 840 + u2 * (
            1 / 45360 - u2 / 3991680))))
        dcosc = 0.5 + u2 * (-1 / 8 + u2 * (1 / 144 + u2 * (-1 / 5760 + u2 / 403200)))
        return sinc, cosc, dsinc, dcosc
    h = math.sin(u / 2)
    return (math.sin(u) / u, 2 * h ** 2 / u, (u * math.cos(u) - math.sin(u)) / u ** 2,
            (u * math.sin(u) - 2 * h ** 2) / u ** 2)


@njit
def _factorial(k: int) -> float:
    f = 1.0
    for i in range(2, k + 1):
        f *= i
    return f


@njit
def model_matrices(ci: np.ndarray, cf: np.ndarray, j: int, dt: float, Fm: np.ndarray,
                   Qm: np.ndarray) -> None:
    """Transition ``Fm`` (linear models; the CT Jacobian is per row) and process noise
    ``Qm`` of model block ``j`` in its own ``k`` components, for a step ``dt``."""
    base = CI_MODELS + j * MODEL_INTS
    kind, noise, k = ci[base], ci[base + 1], ci[base + 2]
    psd = cf[CF_MODELS + j * MODEL_FLOATS]
    second = cf[CF_MODELS + j * MODEL_FLOATS + 1]   # turn-rate psd (CT), velocity_var
    for a in range(k):
        for b in range(k):
            Fm[a, b] = 1.0 if a == b else 0.0
            Qm[a, b] = 0.0
    if kind == MOTION_CV or kind == MOTION_CA:
        Fm[0, 2] = dt
        Fm[1, 3] = dt
    if kind == MOTION_CA:
        Fm[0, 4] = 0.5 * dt * dt
        Fm[1, 5] = 0.5 * dt * dt
        Fm[2, 4] = dt
        Fm[3, 5] = dt
    if kind == MOTION_STATIONARY and dt > 0:   # F = diag(1, 1, 0, 0); dt = 0: I, Q = 0
        Fm[2, 2] = 0.0
        Fm[3, 3] = 0.0
    if noise == NOISE_SENSOR:
        for a in range(k):
            Qm[a, a] = cf[CF_PS + ci[base + 3 + a]]
        return
    if kind == MOTION_STATIONARY:   # a position random walk; the velocity's variance
        if dt > 0:
            v = psd * dt if noise == NOISE_CONTINUOUS else psd
            Qm[0, 0] = Qm[1, 1] = v
            Qm[2, 2] = Qm[3, 3] = second
        return
    order = 2 if kind == MOTION_CA else 1
    for p in range(order + 1):
        for q in range(order + 1):
            if noise == NOISE_CONTINUOUS:
                e = 2 * order + 1 - p - q
                v = psd * math.pow(dt, e) / (_factorial(order - p) * _factorial(order - q) * e)
            else:   # G = (dt^2 / 2, dt, 1)
                gp = 0.5 * dt ** 2 if p == 0 else (dt if p == 1 else 1.0)
                gq = 0.5 * dt ** 2 if q == 0 else (dt if q == 1 else 1.0)
                v = psd * (gp * gq)
            for axis in range(2):
                Qm[2 * p + axis, 2 * q + axis] = v
    if kind == MOTION_CT:
        Qm[4, 4] = second * (dt if noise == NOISE_CONTINUOUS else dt * dt)


@njit(refcounts=False)
def predict_model(ci: np.ndarray, j: int, dt: float, Fm: np.ndarray, Qm: np.ndarray,
                  X0: np.ndarray, P0: np.ndarray, MX: np.ndarray, MP: np.ndarray, i: int,
                  n: int, unmodelled_var: float, embed: bool, S: np.ndarray,
                  Fj: np.ndarray) -> None:
    """:func:`_predict_body` with constant loop bounds for models of 4 or 6 components
    (CV, CA: the compiler unrolls them); the CT model by :func:`_predict_ct`, which
    leaves its Jacobian in ``Fj`` (a linear model's is ``Fm[j]``). ``Fm``, ``Qm``: every
    model's blocks (``model_matrices``), indexed by ``j`` rather than passed as views (a
    view per track and model costs reference counts)."""
    k = ci[CI_MODELS + j * MODEL_INTS + 2]
    if ci[CI_MODELS + j * MODEL_INTS] == MOTION_CT:   # always five components
        _predict_ct(ci, j, dt, Qm, X0, P0, MX, MP, i, n, unmodelled_var, embed, S, Fj)
    elif k == 4:
        _predict_body(ci, j, dt, Fm, Qm, X0, P0, MX, MP, i, n, unmodelled_var, embed, S, 4)
    elif k == 6:
        _predict_body(ci, j, dt, Fm, Qm, X0, P0, MX, MP, i, n, unmodelled_var, embed, S, 6)
    else:
        _predict_body(ci, j, dt, Fm, Qm, X0, P0, MX, MP, i, n, unmodelled_var, embed, S, k)


@njit(inline="always")
def _predict_body(ci: np.ndarray, j: int, dt: float, Fm: np.ndarray, Qm: np.ndarray,
                  X0: np.ndarray, P0: np.ndarray, MX: np.ndarray, MP: np.ndarray, i: int,
                  n: int, unmodelled_var: float, embed: bool, S: np.ndarray, k: int) -> None:
    """Predict ``X0[j], P0[j]`` (common state, n) with model block ``j`` (a linear
    model) into ``MX[i, j], MP[i, j]`` (``S`` (4, SCRATCH, SCRATCH) scratch): ``x = F x``,
    ``P = sym(F P F^T + Q)``.

    ``embed`` (an IMM mode): the components the model lacks are reset to zero mean,
    ``unmodelled_var`` and no correlation, as ``InteractingMultipleModel.predict``.
    Products skip the zero entries of ``F`` (the same sums as the dense ones)."""
    base = CI_MODELS + j * MODEL_INTS
    kind = ci[base]
    for a in range(k):
        ia = ci[base + 3 + a]
        S[3, 0, a] = X0[j, ia]
        for b in range(k):
            S[0, a, b] = P0[j, ia, ci[base + 3 + b]]
    if kind == MOTION_CV:   # closed form: F = [[I, dt I], [0, I]]
        for a in range(2):
            S[3, 1, a] = S[3, 0, a] + S[3, 0, a + 2] * dt
            S[3, 1, a + 2] = S[3, 0, a + 2]
        for c_ in range(4):     # F P
            S[2, 0, c_] = S[0, 0, c_] + dt * S[0, 2, c_]
            S[2, 1, c_] = S[0, 1, c_] + dt * S[0, 3, c_]
            S[2, 2, c_] = S[0, 2, c_]
            S[2, 3, c_] = S[0, 3, c_]
        for a in range(4):      # (F P) F^T + Q
            S[1, a, 0] = S[2, a, 0] + S[2, a, 2] * dt + Qm[j, a, 0]
            S[1, a, 1] = S[2, a, 1] + S[2, a, 3] * dt + Qm[j, a, 1]
            S[1, a, 2] = S[2, a, 2] + Qm[j, a, 2]
            S[1, a, 3] = S[2, a, 3] + Qm[j, a, 3]
        _scatter(ci, base, k, n, S, MX, MP, i, j, unmodelled_var, embed)
        return
    if kind == MOTION_STATIONARY and dt > 0 and k == 4:   # F = diag(1, 1, 0, 0): the
        for a in range(4):      # sparse products' sums below with their zero terms left
            S[3, 1, a] = 0.0 + S[3, 0, a] if a < 2 else 0.0   # out (the same bits)
            for b in range(4):
                fpf = 0.0 + (0.0 + S[0, a, b]) if a < 2 and b < 2 else 0.0
                S[1, a, b] = fpf + Qm[j, a, b]
        _scatter(ci, base, k, n, S, MX, MP, i, j, unmodelled_var, embed)
        return
    else:
        for a in range(k):
            acc = 0.0
            for b in range(k):
                if Fm[j, a, b] != 0.0:
                    acc += S[3, 0, b] * Fm[j, a, b]
            S[3, 1, a] = acc
    for a in range(k):          # F P
        for b in range(k):
            acc = 0.0
            for c_ in range(k):
                if Fm[j, a, c_] != 0.0:
                    acc += Fm[j, a, c_] * S[0, c_, b]
            S[2, a, b] = acc
    for a in range(k):          # (F P) F^T + Q
        for b in range(k):
            acc = 0.0
            for c_ in range(k):
                if Fm[j, b, c_] != 0.0:
                    acc += S[2, a, c_] * Fm[j, b, c_]
            S[1, a, b] = acc + Qm[j, a, b]
    _scatter(ci, base, k, n, S, MX, MP, i, j, unmodelled_var, embed)


@njit(refcounts=False)
def _predict_ct(ci: np.ndarray, j: int, dt: float, Qm: np.ndarray, X0: np.ndarray,
                P0: np.ndarray, MX: np.ndarray, MP: np.ndarray, i: int, n: int,
                unmodelled_var: float, embed: bool, S: np.ndarray, Fj: np.ndarray) -> None:
    """:func:`_predict_body` for the CT model block ``j`` ``[x, y, vx, vy, omega]``:
    ``f(x)`` and ``P = sym(F P F^T + Q)`` with the Jacobian ``F`` at ``x`` in scalars,
    its structural zeros left out (the dense products' sums, in their order); ``F`` into
    ``Fj`` (5, 5) too, for the error states' cross-covariance."""
    base = CI_MODELS + j * MODEL_INTS
    for a in range(5):
        ia = ci[base + 3 + a]
        S[3, 0, a] = X0[j, ia]
        for b in range(5):
            S[0, a, b] = P0[j, ia, ci[base + 3 + b]]
    vx, vy, w = S[3, 0, 2], S[3, 0, 3], S[3, 0, 4]
    u = w * dt
    sinc, cosc, dsinc, dcosc = turn_coefficients(u)
    if abs(u) < _SERIES_BELOW:  # sin u = u sinc(u), cos u = 1 - u cosc(u) (their series)
        c, s = 1.0 - u * cosc, u * sinc
    else:
        c, s = math.cos(u), math.sin(u)
    f02, f03 = dt * sinc, -dt * cosc
    f12, f13 = dt * cosc, dt * sinc
    f04 = dt * dt * (dsinc * vx - dcosc * vy)
    f14 = dt * dt * (dcosc * vx + dsinc * vy)
    f24 = dt * (-s * vx - c * vy)
    f34 = dt * (c * vx - s * vy)
    for a in range(5):
        for b in range(5):
            Fj[a, b] = 1.0 if a == b else 0.0
    Fj[0, 2], Fj[0, 3], Fj[0, 4] = f02, f03, f04
    Fj[1, 2], Fj[1, 3], Fj[1, 4] = f12, f13, f14
    Fj[2, 2], Fj[2, 3], Fj[2, 4] = c, -s, f24
    Fj[3, 2], Fj[3, 3], Fj[3, 4] = s, c, f34
    S[3, 1, 0] = S[3, 0, 0] + dt * (sinc * vx - cosc * vy)
    S[3, 1, 1] = S[3, 0, 1] + dt * (cosc * vx + sinc * vy)
    S[3, 1, 2] = c * vx - s * vy
    S[3, 1, 3] = s * vx + c * vy
    S[3, 1, 4] = w
    for b in range(5):          # F P
        p2, p3, p4 = S[0, 2, b], S[0, 3, b], S[0, 4, b]
        S[2, 0, b] = S[0, 0, b] + f02 * p2 + f03 * p3 + f04 * p4
        S[2, 1, b] = S[0, 1, b] + f12 * p2 + f13 * p3 + f14 * p4
        S[2, 2, b] = c * p2 + -s * p3 + f24 * p4
        S[2, 3, b] = s * p2 + c * p3 + f34 * p4
        S[2, 4, b] = p4
    for a in range(5):          # (F P) F^T + Q
        t2, t3, t4 = S[2, a, 2], S[2, a, 3], S[2, a, 4]
        S[1, a, 0] = S[2, a, 0] + t2 * f02 + t3 * f03 + t4 * f04 + Qm[j, a, 0]
        S[1, a, 1] = S[2, a, 1] + t2 * f12 + t3 * f13 + t4 * f14 + Qm[j, a, 1]
        S[1, a, 2] = t2 * c + t3 * -s + t4 * f24 + Qm[j, a, 2]
        S[1, a, 3] = t2 * s + t3 * c + t4 * f34 + Qm[j, a, 3]
        S[1, a, 4] = t4 + Qm[j, a, 4]
    _scatter(ci, base, 5, n, S, MX, MP, i, j, unmodelled_var, embed)


@njit(inline="always")
def _scatter(ci: np.ndarray, base: int, k: int, n: int, S: np.ndarray, MX: np.ndarray,
             MP: np.ndarray, i: int, j: int, unmodelled_var: float, embed: bool) -> None:
    """The predicted ``S[3, 1], S[1]`` (model components) into ``MX[i, j], MP[i, j]``,
    symmetrised; with ``embed`` the other components reset (inlined into the
    predictions)."""
    if embed:
        for a in range(n):
            MX[i, j, a] = 0.0
            for b in range(n):
                MP[i, j, a, b] = 0.0
            MP[i, j, a, a] = unmodelled_var
    for a in range(k):
        ia = ci[base + 3 + a]
        MX[i, j, ia] = S[3, 1, a]
        for b in range(k):
            MP[i, j, ia, ci[base + 3 + b]] = 0.5 * (S[1, a, b] + S[1, b, a])


@njit
def ego_map(ci: np.ndarray, n: int, speed: float, yaw: float, dt: float, T: np.ndarray,
            shift: np.ndarray) -> bool:
    """The ego compensation's ``x' = T (x - shift)`` (n); False for none."""
    kind = ci[CI_EGO]
    if kind == EGO_NONE or (yaw == 0.0 and speed == 0.0):
        return False   # the identity (exactly: the map of a zero step is T = I, shift = 0)
    theta = yaw * dt
    d = speed * dt
    for a in range(n):
        shift[a] = 0.0
        for b in range(n):
            T[a, b] = 1.0 if a == b else 0.0
    if kind == EGO_PAPER:
        dx, dy = d * math.cos(theta), d * math.sin(theta)
        angle = -theta
    else:   # EGO_EXACT
        if abs(theta) < 1e-6:
            dx, dy = d * (1.0 - theta * theta / 6.0), d * theta / 2.0
        else:
            dx, dy = d * math.sin(theta) / theta, d * (1.0 - math.cos(theta)) / theta
        angle = -yaw * dt
    shift[ci[CI_E]] = dx
    shift[ci[CI_E + 1]] = dy
    c, s = math.cos(angle), math.sin(angle)
    for p in range(3):
        i, k = ci[CI_PAIRS + 2 * p], ci[CI_PAIRS + 2 * p + 1]
        if i >= 0 and k >= 0:
            T[i, i], T[i, k], T[k, i], T[k, k] = c, -s, s, c
    return True


@njit(inline="always")
def _apply_ego_body(ci: np.ndarray, T: np.ndarray, shift: np.ndarray, MX: np.ndarray,
                    MP: np.ndarray, i: int, j: int, n: int) -> None:
    """:func:`apply_ego`'s arithmetic, in place: ``T`` is the identity but for the planar
    rotations of :func:`ego_map`'s pairs, so ``T P`` changes only each pair's two rows and
    ``(T P) T^T`` its two columns. The dense products' sums with their zero terms left
    out, in their order (the same numbers as the products of the whole ``T``), then
    symmetrised."""
    for a in range(n):
        MX[i, j, a] = MX[i, j, a] - shift[a]
    for p in range(3):          # x = T (x - shift), then the rows of T P
        u, v = ci[CI_PAIRS + 2 * p], ci[CI_PAIRS + 2 * p + 1]
        if u < 0 or v < 0:
            continue
        a, b = min(u, v), max(u, v)
        taa, tab, tba, tbb = T[a, a], T[a, b], T[b, a], T[b, b]
        xa, xb = MX[i, j, a], MX[i, j, b]
        MX[i, j, a] = xa * taa + xb * tab
        MX[i, j, b] = xa * tba + xb * tbb
        for c in range(n):
            pa, pb = MP[i, j, a, c], MP[i, j, b, c]
            MP[i, j, a, c] = taa * pa + tab * pb
            MP[i, j, b, c] = tba * pa + tbb * pb
    for p in range(3):          # the columns of (T P) T^T
        u, v = ci[CI_PAIRS + 2 * p], ci[CI_PAIRS + 2 * p + 1]
        if u < 0 or v < 0:
            continue
        a, b = min(u, v), max(u, v)
        taa, tab, tba, tbb = T[a, a], T[a, b], T[b, a], T[b, b]
        for c in range(n):
            pa, pb = MP[i, j, c, a], MP[i, j, c, b]
            MP[i, j, c, a] = pa * taa + pb * tab
            MP[i, j, c, b] = pa * tba + pb * tbb
    for a in range(n):
        for b in range(a + 1, n):
            v_ = 0.5 * (MP[i, j, a, b] + MP[i, j, b, a])
            MP[i, j, a, b] = v_
            MP[i, j, b, a] = v_


@njit(refcounts=False)
def apply_ego(ci: np.ndarray, T: np.ndarray, shift: np.ndarray, MX: np.ndarray,
              MP: np.ndarray, i: int, j: int, n: int) -> None:
    """``x = T (x - shift)``, ``P = sym(T P T^T)`` in place on ``MX[i, j], MP[i, j]``,
    with ``T, shift`` of :func:`ego_map`; constant loop bounds for states of 4, 5 and 7
    components (the compiler unrolls them; 7: CT with two sensor error states,
    tracker=best)."""
    if n == 4:
        _apply_ego_body(ci, T, shift, MX, MP, i, j, 4)
    elif n == 5:
        _apply_ego_body(ci, T, shift, MX, MP, i, j, 5)
    elif n == 7:
        _apply_ego_body(ci, T, shift, MX, MP, i, j, 7)
    else:
        _apply_ego_body(ci, T, shift, MX, MP, i, j, n)


@njit(refcounts=False)
def apply_ego_rows(ci: np.ndarray, T: np.ndarray, shift: np.ndarray, X: np.ndarray,
                   P: np.ndarray, MX: np.ndarray, MP: np.ndarray, N: int, n: int) -> None:
    """:func:`apply_ego` of every track's ``X[i], P[i]`` in place (through ``MX[i, 0],
    MP[i, 0]``, as the cycle of a lone model does), in one call (constant loop bounds
    for 4 components)."""
    for i in range(N):
        for a in range(n):
            MX[i, 0, a] = X[i, a]
            for b in range(n):
                MP[i, 0, a, b] = P[i, a, b]
        if n == 4:
            _apply_ego_body(ci, T, shift, MX, MP, i, 0, 4)
        else:
            _apply_ego_body(ci, T, shift, MX, MP, i, 0, n)
        for a in range(n):
            X[i, a] = MX[i, 0, a]
            for b in range(n):
                P[i, a, b] = MP[i, 0, a, b]


@njit
def sensor_map(ci: np.ndarray, n: int, m: int, speed: float, yaw: float, Hf: np.ndarray,
               zc: np.ndarray) -> None:
    """The linear sensor's ``z = Hf x + zc`` (m, n) for the tracking frame: the state's
    ``x, y, vx, vy`` to the ``relative_rate`` quantities ``s`` (``Tracker.sensor_map``),
    then the measured columns of ``s``: row ``k`` of that map is ``1`` at the state's
    index of ``s_k``, plus (over ground) ``0 + yaw`` at ``y``'s for ``vx`` and ``0 - yaw``
    at ``x``'s for ``vy``, the offset ``-speed`` for ``vx`` (written without the (4, n)
    map itself: two allocations a cycle)."""
    for j in range(m):
        state_row(ci, n, ci[CI_MEAS + j], speed, yaw, Hf, zc, j)


@njit
def state_map(ci: np.ndarray, n: int, speed: float, yaw: float, Hs: np.ndarray,
              zs: np.ndarray) -> None:
    """``s = Hs x + zs`` (4, n): the state's ``x, y, vx, vy`` as the ``relative_rate``
    quantities a sensor model sees (``Tracker.sensor_map``; :func:`sensor_map` keeps
    the measured rows of it)."""
    for k in range(4):
        state_row(ci, n, k, speed, yaw, Hs, zs, k)


@njit(inline="always")
def state_row(ci: np.ndarray, n: int, row: int, speed: float, yaw: float, H: np.ndarray,
              c: np.ndarray, j: int) -> None:
    """Row ``row`` of ``s = T x + c`` into ``H[j], c[j]``."""
    over_ground = ci[CI_VELOCITY] == VELOCITY_OVER_GROUND   # affine_to_relative_rate
    for b in range(n):
        H[j, b] = 0.0
    H[j, ci[CI_E + row]] = 1.0
    c[j] = 0.0
    if over_ground and row == 2:
        H[j, ci[CI_E + 1]] = 0.0 + yaw
        c[j] = -speed
    if over_ground and row == 3:
        H[j, ci[CI_E]] = 0.0 - yaw


@njit(refcounts=False)
def measure(Hf: np.ndarray, zc: np.ndarray, X: np.ndarray, P: np.ndarray, i: int,
            zp: np.ndarray, Pzz: np.ndarray, Pxz: np.ndarray, o: int, n: int, m: int) -> None:
    """``zp = Hf x + zc``, ``Pzz = Hf P Hf^T``, ``Pxz = P Hf^T`` of ``X[i], P[i]`` into
    row ``o`` of the outputs (zero entries of ``Hf`` skipped); constant loop bounds for
    7 states and 4 measured columns (tracker=best's line-of-sight radar)."""
    if n == 7 and m == 4:
        _measure_body(Hf, zc, X, P, i, zp, Pzz, Pxz, o, 7, 4)
    else:
        _measure_body(Hf, zc, X, P, i, zp, Pzz, Pxz, o, n, m)


@njit(inline="always")
def _measure_body(Hf: np.ndarray, zc: np.ndarray, X: np.ndarray, P: np.ndarray, i: int,
                  zp: np.ndarray, Pzz: np.ndarray, Pxz: np.ndarray, o: int, n: int,
                  m: int) -> None:
    """:func:`measure`'s arithmetic."""
    for j in range(m):
        acc = 0.0
        for b in range(n):
            if Hf[j, b] != 0.0:
                acc += X[i, b] * Hf[j, b]
        zp[o, j] = acc + zc[j]
    for a in range(n):
        for j in range(m):
            acc = 0.0
            for b in range(n):
                if Hf[j, b] != 0.0:
                    acc += P[i, a, b] * Hf[j, b]
            Pxz[o, a, j] = acc
    for a in range(m):
        for j in range(m):
            acc = 0.0
            for b in range(n):
                if Hf[a, b] != 0.0:
                    acc += Hf[a, b] * Pxz[o, b, j]
            Pzz[o, a, j] = acc


@njit(refcounts=False)
def mix(MU: np.ndarray, Pi: np.ndarray, MX: np.ndarray, MP: np.ndarray, i: int, r: int,
        n: int, C: np.ndarray, X0: np.ndarray, P0: np.ndarray, w: np.ndarray) -> None:
    """IMM mixing of track ``i`` (``InteractingMultipleModel.mix``): predicted model
    probabilities ``C[i]`` (r) and mixed initial conditions ``X0`` (r, n), ``P0``;
    ``w`` (r, r) scratch: ``w[j, q]``, the weight of model ``q`` in model ``j``'s mixture."""
    _mix_weights(MU, Pi, i, r, C, w)
    for j in range(r):
        combine(w, j, MX, MP, i, r, n, X0, P0, j)


@njit(inline="always")
def _mix_weights(MU: np.ndarray, Pi: np.ndarray, i: int, r: int, C: np.ndarray,
                 w: np.ndarray) -> None:
    """:func:`mix`'s predicted model probabilities ``C[i]`` and weights ``w``."""
    for j in range(r):
        acc = 0.0
        for q in range(r):
            acc += MU[i, q] * Pi[q, j]
        C[i, j] = acc
    for q in range(r):
        for j in range(r):
            w[j, q] = MU[i, q] * Pi[q, j] / max(C[i, j], 1e-300)


@njit(refcounts=False)
def imm_predict_rows(ci: np.ndarray, cf: np.ndarray, Fin: np.ndarray, N: int, r: int,
                     n: int, dt: float, Fm: np.ndarray, Qm: np.ndarray, Pi: np.ndarray,
                     MU: np.ndarray, MX: np.ndarray, MP: np.ndarray, C: np.ndarray,
                     X0: np.ndarray, P0: np.ndarray, w: np.ndarray, unmodelled_var: float,
                     has_ego: bool, T: np.ndarray, shift: np.ndarray, X: np.ndarray,
                     P: np.ndarray, S: np.ndarray, Fj: np.ndarray, ea: np.ndarray) -> None:
    """The IMM's prediction of every track of the packed rows ``Fin``: its modes and
    probabilities into ``MX[i], MP[i], MU[i]``, mixing (``C[i]``: the predicted model
    probabilities), each model's prediction (with the error states) and the ego map in
    place, the combined ``X[i], P[i]`` (``InteractingMultipleModel.predict``). In one
    call: a call per track and stage passes some ten array structures each. For two
    modes of 5 or 7 components (tracker=best_white and tracker=best with a lidar alone,
    as the runtime benchmark's cycle; tracker=best) the mixing, the linear models'
    prediction, the error states' prediction, the ego map and the combination are
    inlined with constant loop bounds (the CT model calls its kernel); other sizes call
    the stages' kernels (without the 5: that cycle some 40 % slower at N = 50)."""
    if r == 2 and n == 7:
        for i in range(N):
            _imm_predict_track(ci, cf, Fin, i, 2, 7, dt, Fm, Qm, Pi, MU, MX, MP, C, X0, P0,
                               w, unmodelled_var, has_ego, T, shift, X, P, S, Fj, ea,
                               True)
    elif r == 2 and n == 5:
        for i in range(N):
            _imm_predict_track(ci, cf, Fin, i, 2, 5, dt, Fm, Qm, Pi, MU, MX, MP, C, X0, P0,
                               w, unmodelled_var, has_ego, T, shift, X, P, S, Fj, ea,
                               True)
    else:
        for i in range(N):
            _imm_predict_track(ci, cf, Fin, i, r, n, dt, Fm, Qm, Pi, MU, MX, MP, C, X0, P0,
                               w, unmodelled_var, has_ego, T, shift, X, P, S, Fj, ea,
                               False)


@njit(inline="always")
def _imm_predict_track(ci: np.ndarray, cf: np.ndarray, Fin: np.ndarray, i: int, r: int,
                       n: int, dt: float, Fm: np.ndarray, Qm: np.ndarray, Pi: np.ndarray,
                       MU: np.ndarray, MX: np.ndarray, MP: np.ndarray, C: np.ndarray,
                       X0: np.ndarray, P0: np.ndarray, w: np.ndarray,
                       unmodelled_var: float, has_ego: bool, T: np.ndarray,
                       shift: np.ndarray, X: np.ndarray, P: np.ndarray,
                       S: np.ndarray, Fj: np.ndarray, ea: np.ndarray, inlined: bool) -> None:
    """:func:`imm_predict_rows` of track ``i`` (``inlined``: the stages' bodies inlined,
    ``r`` and ``n`` constants)."""
    nn = n * n
    o_mx = n + nn + 2
    o_mp = o_mx + r * n
    o_mu = o_mp + r * nn
    if inlined and r == 2:      # mixed from the packed row itself (the modes are
        MU[i, 0] = Fin[i, o_mu]     # predicted anew into MX[i], MP[i] below)
        MU[i, 1] = Fin[i, o_mu + 1]
        _mix_weights(MU, Pi, i, 2, C, w)
        for j in range(2):
            _mix2_packed(Fin, i, o_mx, o_mp, n, w[j, 0], w[j, 1], X0, P0, j)
    else:
        for j in range(r):
            MU[i, j] = Fin[i, o_mu + j]
            for a in range(n):
                MX[i, j, a] = Fin[i, o_mx + j * n + a]
                for b in range(n):
                    MP[i, j, a, b] = Fin[i, o_mp + j * nn + a * n + b]
        mix(MU, Pi, MX, MP, i, r, n, C, X0, P0, w)
    D = ci[CI_ERR_D]
    for j in range(r):
        base = CI_MODELS + j * MODEL_INTS
        ct = ci[base] == MOTION_CT
        if inlined and not ct and ci[base + 2] == 4:
            _predict_body(ci, j, dt, Fm, Qm, X0, P0, MX, MP, i, n, unmodelled_var, True, S, 4)
        elif inlined and ct:    # (not through predict_model: its linear bodies for n too)
            _predict_ct(ci, j, dt, Qm, X0, P0, MX, MP, i, n, unmodelled_var, True, S, Fj)
        else:
            predict_model(ci, j, dt, Fm, Qm, X0, P0, MX, MP, i, np.int64(n), unmodelled_var,
                          np.bool_(True), S, Fj)    # (n: not a literal 7, one compilation)
        if D > 0 and inlined:
            if ct:
                _predict_errors_body(ci, cf, j, dt, Fj, X0, P0, MX, MP, i, ea)
            else:
                _predict_errors_body(ci, cf, j, dt, Fm[j], X0, P0, MX, MP, i, ea)
        elif D > 0:
            if ct:
                predict_errors(ci, cf, j, dt, Fj, X0, P0, MX, MP, i, ea)
            else:
                predict_errors(ci, cf, j, dt, Fm[j], X0, P0, MX, MP, i, ea)
        if has_ego:
            if inlined:
                _apply_ego_body(ci, T, shift, MX, MP, i, j, n)
            else:
                apply_ego(ci, T, shift, MX, MP, i, j, n)
    if inlined:
        _combine_body(C, i, MX, MP, i, r, n, X, P, i)
    else:
        combine(C, i, MX, MP, i, r, n, X, P, i)


@njit(inline="always")
def _mix2_packed(Fin: np.ndarray, i: int, o_mx: int, o_mp: int, n: int, w0: float,
                 w1: float, X0: np.ndarray, P0: np.ndarray, j: int) -> None:
    """Two modes' moment-matched mixture with the weights ``w0, w1`` into ``X0[j],
    P0[j]``, the modes read from the packed row ``Fin[i]`` (means at ``o_mx``,
    covariances at ``o_mp``): :func:`_combine_body`'s closed form for two modes."""
    nn = n * n
    c = w0 * w1
    for a in range(n):
        X0[j, a] = w0 * Fin[i, o_mx + a] + w1 * Fin[i, o_mx + n + a]
    for a in range(n):
        da = c * (Fin[i, o_mx + a] - Fin[i, o_mx + n + a])
        for b in range(a, n):
            v = (w0 * Fin[i, o_mp + a * n + b] + w1 * Fin[i, o_mp + nn + a * n + b]
                 + da * (Fin[i, o_mx + b] - Fin[i, o_mx + n + b]))
            P0[j, a, b] = v
            P0[j, b, a] = v


@njit(inline="always")
def _combine_body(MU: np.ndarray, iu: int, MX: np.ndarray, MP: np.ndarray, i: int, r: int,
                  n: int, X: np.ndarray, P: np.ndarray, o: int) -> None:
    """:func:`combine`'s arithmetic. For two modes, the spread term in closed form: with
    ``mu_0 + mu_1 = 1`` the deviations from the mean are ``mu_1 d`` and ``-mu_0 d``
    (``d = x_0 - x_1``), so ``P = mu_0 P_0 + mu_1 P_1 + mu_0 mu_1 d d^T``, on the upper
    triangle (the modes' covariances are symmetric) and mirrored: a third of the
    general sum's operations, the same moments to rounding."""
    if r == 2:
        w0, w1 = MU[iu, 0], MU[iu, 1]
        c = w0 * w1
        for a in range(n):
            X[o, a] = w0 * MX[i, 0, a] + w1 * MX[i, 1, a]
        for a in range(n):
            da = c * (MX[i, 0, a] - MX[i, 1, a])
            for b in range(a, n):
                v = (w0 * MP[i, 0, a, b] + w1 * MP[i, 1, a, b]
                     + da * (MX[i, 0, b] - MX[i, 1, b]))
                P[o, a, b] = v
                P[o, b, a] = v
        return
    for a in range(n):
        acc = 0.0
        for j in range(r):
            acc += MU[iu, j] * MX[i, j, a]
        X[o, a] = acc
    for a in range(n):
        for b in range(n):
            s1 = 0.0
            s2 = 0.0
            for j in range(r):
                s1 += MU[iu, j] * MP[i, j, a, b]
                s2 += MU[iu, j] * (MX[i, j, a] - X[o, a]) * (MX[i, j, b] - X[o, b])
            P[o, a, b] = s1 + s2
    for a in range(n):
        for b in range(a + 1, n):
            v = 0.5 * (P[o, a, b] + P[o, b, a])
            P[o, a, b] = v
            P[o, b, a] = v


@njit(refcounts=False)
def combine(MU: np.ndarray, iu: int, MX: np.ndarray, MP: np.ndarray, i: int, r: int, n: int,
            X: np.ndarray, P: np.ndarray, o: int) -> None:
    """The moment-matched mixture ``X[o], P[o]`` of the modes ``MX[i], MP[i]`` with the
    probabilities ``MU[iu]`` (constant loop bounds for two models of 4, 5 or 7
    components)."""
    if r == 2 and n == 5:
        _combine_body(MU, iu, MX, MP, i, 2, 5, X, P, o)
    elif r == 2 and n == 4:
        _combine_body(MU, iu, MX, MP, i, 2, 4, X, P, o)
    elif r == 2 and n == 7:
        _combine_body(MU, iu, MX, MP, i, 2, 7, X, P, o)
    else:
        _combine_body(MU, iu, MX, MP, i, r, n, X, P, o)


@njit(refcounts=False)
def row_entries(A: np.ndarray, rows: int, cols: int, C: np.ndarray, V: np.ndarray) -> bool:
    """The entries that are not zero of each row of ``A[:rows, :cols]``: ``C[a]`` (2)
    receives their columns in increasing order (-1: none) and ``V[a]`` their values (the
    first two). Returns whether every row has one or two (a sensor's ``H`` has when it
    is a selection, or one with the over-ground velocity's yaw term)."""
    ok = True
    for a in range(rows):
        q = 0
        C[a, 0] = C[a, 1] = -1
        V[a, 0] = V[a, 1] = 0.0
        for b in range(cols):
            if A[a, b] != 0.0:
                if q < 2:
                    C[a, q] = b
                    V[a, q] = A[a, b]
                q += 1
        ok = ok and 1 <= q <= 2
    return ok


@njit(inline="always")
def _measure_rows_body(Hc: np.ndarray, Hv: np.ndarray, zc: np.ndarray, X: np.ndarray,
                       P: np.ndarray, i: int, zp: np.ndarray, Pzz: np.ndarray,
                       Pxz: np.ndarray, o: int, n: int, m: int) -> None:
    """:func:`measure_rows`' arithmetic."""
    for j in range(m):
        c0, c1, v0, v1 = Hc[j, 0], Hc[j, 1], Hv[j, 0], Hv[j, 1]
        acc = 0.0 + X[i, c0] * v0
        if c1 >= 0:
            acc += X[i, c1] * v1
        zp[o, j] = acc + zc[j]
        for a in range(n):
            acc = 0.0 + P[i, a, c0] * v0
            if c1 >= 0:
                acc += P[i, a, c1] * v1
            Pxz[o, a, j] = acc
    for a in range(m):
        c0, c1, v0, v1 = Hc[a, 0], Hc[a, 1], Hv[a, 0], Hv[a, 1]
        for j in range(m):
            acc = 0.0 + v0 * Pxz[o, c0, j]
            if c1 >= 0:
                acc += v1 * Pxz[o, c1, j]
            Pzz[o, a, j] = acc


@njit(refcounts=False)
def measure_rows(Hc: np.ndarray, Hv: np.ndarray, zc: np.ndarray, X: np.ndarray,
                 P: np.ndarray, i: int, zp: np.ndarray, Pzz: np.ndarray, Pxz: np.ndarray,
                 o: int, n: int, m: int) -> None:
    """:func:`measure` with ``Hf`` as its row entries (:func:`row_entries`): the same sums
    over the entries that are not zero, in the same order."""
    _measure_rows_body(Hc, Hv, zc, X, P, i, zp, Pzz, Pxz, o, n, m)


@njit(refcounts=False)
def measure_rows_all(Hc: np.ndarray, Hv: np.ndarray, zc: np.ndarray, X: np.ndarray,
                     P: np.ndarray, N: int, zp: np.ndarray, Pzz: np.ndarray,
                     Pxz: np.ndarray, n: int, m: int) -> None:
    """:func:`measure_rows` of every track ``X[i], P[i]`` into row ``i`` of the outputs,
    in one call (a call per track passes a dozen array structures, which cost more
    than the products), with constant loop bounds for states of 4 and 7 components and
    4 measured columns."""
    if n == 4 and m == 4:
        for i in range(N):
            _measure_rows_body(Hc, Hv, zc, X, P, i, zp, Pzz, Pxz, i, 4, 4)
    elif n == 7 and m == 4:
        for i in range(N):
            _measure_rows_body(Hc, Hv, zc, X, P, i, zp, Pzz, Pxz, i, 7, 4)
    else:
        for i in range(N):
            _measure_rows_body(Hc, Hv, zc, X, P, i, zp, Pzz, Pxz, i, n, m)


@njit(refcounts=False)
def measure_los_rows(ci: np.ndarray, Hf: np.ndarray, Bl: np.ndarray, Hl: np.ndarray,
                     zc: np.ndarray, X: np.ndarray, P: np.ndarray, N: int, zp: np.ndarray,
                     Pzz: np.ndarray, Pxz: np.ndarray, n: int, m: int, e0: int,
                     e1: int) -> None:
    """:func:`measure` of every track with its own ``H`` (``Hf`` plus the reporting
    sensor's error states' ``B`` at the track's predicted position ``X[i, e0], X[i,
    e1]``: the line-of-sight and angular frames; ``Bl``, ``Hl`` scratch), in one call
    (constant loop bounds for 7 states and 4 measured columns)."""
    for i in range(N):
        error_matrix(ci, X[i, e0], X[i, e1], Bl)
        add_error_columns(ci, Hf, Bl, m, Hl)
        if n == 7 and m == 4:
            _measure_body(Hl, zc, X, P, i, zp, Pzz, Pxz, i, 7, 4)
        else:
            _measure_body(Hl, zc, X, P, i, zp, Pzz, Pxz, i, n, m)


@njit(refcounts=False)
def noise_rows(ci: np.ndarray, cf: np.ndarray, m: int, X: np.ndarray, e0: int, e1: int,
               N: int, Rn: np.ndarray) -> None:
    """:func:`noise_at` of every track at its predicted position into ``Rn[i]``, in one
    call."""
    for i in range(N):
        noise_at(ci, cf, m, X[i, e0], X[i, e1], Rn, i)


@njit(refcounts=False)
def predict_cv_packed(Fin: np.ndarray, N: int, dt: float, Qm: np.ndarray, X: np.ndarray,
                      P: np.ndarray, S: np.ndarray) -> None:
    """Constant velocity on ``[x, y, vx, vy]`` straight from the packed rows ``Fin[i]``
    into ``X[i], P[i]`` for the ``N`` tracks (the closed form of :func:`predict_model`
    for a lone CV; ``Qm`` the model blocks, this model's the first), in one call: a call
    per track passes seven array structures. ``S[0]``, ``S[1]`` are indexed in place,
    not taken as views: a view per track costs reference counts."""
    for i in range(N):
        for a in range(2):
            X[i, a] = Fin[i, a] + Fin[i, a + 2] * dt
            X[i, a + 2] = Fin[i, a + 2]
        for c in range(4):          # T = F P
            S[0, 0, c] = Fin[i, 4 + c] + dt * Fin[i, 12 + c]
            S[0, 1, c] = Fin[i, 8 + c] + dt * Fin[i, 16 + c]
            S[0, 2, c] = Fin[i, 12 + c]
            S[0, 3, c] = Fin[i, 16 + c]
        for a in range(4):          # U = (F P) F^T + Q
            S[1, a, 0] = S[0, a, 0] + S[0, a, 2] * dt + Qm[0, a, 0]
            S[1, a, 1] = S[0, a, 1] + S[0, a, 3] * dt + Qm[0, a, 1]
            S[1, a, 2] = S[0, a, 2] + Qm[0, a, 2]
            S[1, a, 3] = S[0, a, 3] + Qm[0, a, 3]
        for a in range(4):
            for b in range(4):
                P[i, a, b] = 0.5 * (S[1, a, b] + S[1, b, a])


@njit
def range_noise(cf: np.ndarray) -> bool:
    """Whether the linear sensor's noise depends on range (``azimuth_noise_var`` or
    ``azimuth_rate_noise_var`` set): one ``R_i`` per track instead of the diagonal."""
    return cf[CF_AZIMUTH_VAR] > 0.0 or cf[CF_AZIMUTH_RATE_VAR] > 0.0


@njit(inline="always")
def cross_range(ci: np.ndarray, cf: np.ndarray, a: int, b: int, x: float, y: float) -> float:
    """Entry ``(a, b)`` of the measured columns' ``H G H^T`` at the position ``x, y``
    (``LinearSensor.cross_range_noise``: ``r^2 u u^T = [[y^2, -x y], [-x y, x^2]]`` times
    ``azimuth_noise_var`` on the position block, ``azimuth_rate_noise_var`` on the
    velocity block, nothing across them). Inlined: :func:`noise_at` calls it m^2
    times per track."""
    sa, sb = ci[CI_MEAS + a], ci[CI_MEAS + b]
    if sa < 2 and sb < 2:
        var = cf[CF_AZIMUTH_VAR]
    elif sa >= 2 and sb >= 2:
        var = cf[CF_AZIMUTH_RATE_VAR]
        sa, sb = sa - 2, sb - 2
    else:
        return 0.0
    if sa != sb:
        return var * (-x * y)
    return var * (y * y if sa == 0 else x * x)


@njit(inline="always")
def noise_at(ci: np.ndarray, cf: np.ndarray, m: int, x: float, y: float, Rn: np.ndarray,
             k: int) -> None:
    """``Rn[k] = N_S + H G H^T`` (m, m) at the position ``x, y`` (``LinearSensor.
    _noise_at``: the same sums)."""
    for a in range(m):
        for b in range(m):
            Rn[k, a, b] = (cf[CF_R + a] if a == b else 0.0) + cross_range(ci, cf, a, b, x, y)


@njit
def error_law(ci: np.ndarray, cf: np.ndarray, d: int, dt: float) -> tuple[float, float]:
    """``(a, q)`` of error state ``d`` over ``dt`` (``SensorError.transition``):
    Gauss-Markov ``exp(-dt / tau)``, ``var (1 - a^2)``; random walk ``1``, ``walk dt``."""
    if ci[CI_ERR_KIND + d] == ERR_GAUSS_MARKOV:
        a = math.exp(-dt / cf[CF_ERR_TAU + d])
        return a, cf[CF_ERR_Q + d] * (1.0 - a * a)
    return 1.0, cf[CF_ERR_Q + d] * dt


@njit
def error_laws(ci: np.ndarray, cf: np.ndarray, dt: float, ea: np.ndarray) -> None:
    """Every error state's :func:`error_law` over ``dt`` into ``ea[0, d], ea[1, d]``: once
    a frame, for :func:`predict_errors` of every track and mode (an exponential each)."""
    for d in range(ci[CI_ERR_D]):
        ea[0, d], ea[1, d] = error_law(ci, cf, d, dt)


@njit(refcounts=False)
def predict_errors(ci: np.ndarray, cf: np.ndarray, j: int, dt: float, F: np.ndarray,
                   X0: np.ndarray, P0: np.ndarray, MX: np.ndarray, MP: np.ndarray, i: int,
                   ea: np.ndarray) -> None:
    """The error states' part of model ``j``'s prediction of ``X0[j], P0[j]`` into
    ``MX[i, j], MP[i, j]`` (``ErrorAugmented.predict``): ``e' = mu + a (e - mu)``,
    ``P_ee' = P_ee a a^T + diag(q)`` (symmetrised), ``P_ke' = F P_ke a`` with the model's
    Jacobian ``F`` over its ``k`` components; ``ea`` (2, MAX_ERR): the laws ``(a, q)``
    of :func:`error_laws` over ``dt``."""
    _predict_errors_body(ci, cf, j, dt, F, X0, P0, MX, MP, i, ea)


@njit(inline="always")
def _predict_errors_body(ci: np.ndarray, cf: np.ndarray, j: int, dt: float, F: np.ndarray,
                         X0: np.ndarray, P0: np.ndarray, MX: np.ndarray, MP: np.ndarray,
                         i: int, ea: np.ndarray) -> None:
    """:func:`predict_errors`' arithmetic; for models of 4 and 5 components (CV, CT) the
    cross-covariance ``F P_ke`` in scalars, read before any of it is written (the
    compiler cannot tell that ``MP`` does not overlap ``P0`` and ``F``, and would read
    them again after each write), the same sums in the same order."""
    D = ci[CI_ERR_D]
    base = CI_MODELS + j * MODEL_INTS
    k = ci[base + 2]
    for d in range(D):
        e = ci[CI_ERR_IDX + d]
        mu = cf[CF_ERR_MU + d]
        MX[i, j, e] = mu + ea[0, d] * (X0[j, e] - mu)
        for d2 in range(D):
            e2 = ci[CI_ERR_IDX + d2]
            MP[i, j, e, e2] = P0[j, e, e2] * (ea[0, d] * ea[0, d2]) + (
                ea[1, d] if d == d2 else 0.0)
        g = ea[0, d]
        if k == 4:              # CV, CT: constant loop bounds
            _error_cross(ci, base, F, P0, MP, i, j, e, g, 4)
            continue
        if k == 5:
            _error_cross(ci, base, F, P0, MP, i, j, e, g, 5)
            continue
        for a in range(k):
            acc = 0.0
            for c in range(k):
                acc += F[a, c] * P0[j, ci[base + 3 + c], e]
            v = acc * g
            ia = ci[base + 3 + a]
            MP[i, j, ia, e] = v
            MP[i, j, e, ia] = v
    for d in range(D):
        e = ci[CI_ERR_IDX + d]
        for d2 in range(d + 1, D):
            e2 = ci[CI_ERR_IDX + d2]
            v = 0.5 * (MP[i, j, e, e2] + MP[i, j, e2, e])
            MP[i, j, e, e2] = v
            MP[i, j, e2, e] = v


@njit(inline="always")
def _error_cross(ci: np.ndarray, base: int, F: np.ndarray, P0: np.ndarray, MP: np.ndarray,
                 i: int, j: int, e: int, g: float, k: int) -> None:
    """:func:`_predict_errors_body`'s ``P_ke' = F P_ke a`` of error state ``e`` (``g`` its
    ``a``) for a model of 4 or 5 components: ``P_ke``'s entries read into scalars before
    any of it is written, the sums in the general loop's order."""
    p0, p1 = P0[j, ci[base + 3], e], P0[j, ci[base + 4], e]
    p2, p3 = P0[j, ci[base + 5], e], P0[j, ci[base + 6], e]
    p4 = P0[j, ci[base + 7], e] if k == 5 else 0.0
    for a in range(k):
        v = 0.0 + F[a, 0] * p0 + F[a, 1] * p1 + F[a, 2] * p2 + F[a, 3] * p3
        if k == 5:
            v += F[a, 4] * p4
        v *= g
        ia = ci[base + 3 + a]
        MP[i, j, ia, e] = v
        MP[i, j, e, ia] = v


@njit
def lane_errors_per_track(ci: np.ndarray) -> bool:
    """Whether the reporting sensor's error states enter through a ``B`` per track (the
    line-of-sight and angular frames), not a constant one (the sensor frame)."""
    return ci[CI_LERR_D] > 0 and ci[CI_LERR_FRAME] != ERR_FRAME_SENSOR


@njit(inline="always")
def error_matrix(ci: np.ndarray, x: float, y: float, Bl: np.ndarray) -> None:
    """``B`` (m, d) of the reporting sensor's error states at the position ``x, y``
    (``FrameErrors.at``): each state on its column; a line-of-sight pair rotated by the
    azimuth, its across column times the range in the angular frame."""
    d = ci[CI_LERR_D]
    for a in range(Bl.shape[0]):
        for k in range(d):
            Bl[a, k] = 0.0
    for k in range(d):
        Bl[ci[CI_LERR_COL + k], k] = 1.0
    if ci[CI_LERR_FRAME] == ERR_FRAME_SENSOR:
        return
    rxy = math.hypot(x, y)     # (cos, sin) of the azimuth: (x, y) / |xy| (FrameErrors.at)
    if rxy == 0.0:
        c, sn = 1.0, 0.0
    else:
        c, sn = x / rxy, y / rxy
    rng = rxy if ci[CI_LERR_FRAME] == ERR_FRAME_ANGULAR else 1.0
    for p in range(2):
        o = CI_LERR_PAIRS + 4 * p
        ja, jc, rx, ry = ci[o], ci[o + 1], ci[o + 2], ci[o + 3]
        if ja < 0:
            continue
        Bl[rx, ja], Bl[ry, ja] = c, sn
        Bl[rx, jc], Bl[ry, jc] = -sn * rng, c * rng


@njit(inline="always")
def add_error_columns(ci: np.ndarray, Hf: np.ndarray, Bl: np.ndarray, m: int,
                      Hl: np.ndarray) -> None:
    """``Hl = Hf`` with ``B`` (``Bl``) added on the error states' columns: the
    measurement matrix in the augmented state (``H += B``)."""
    for a in range(m):
        for b in range(Hf.shape[1]):
            Hl[a, b] = Hf[a, b]
    for k in range(ci[CI_LERR_D]):
        e = ci[CI_ERR_IDX + ci[CI_LERR_J + k]]
        for a in range(m):
            Hl[a, e] += Bl[a, k]
