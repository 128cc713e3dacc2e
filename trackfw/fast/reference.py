"""The compiled cycle of the reference combination: :func:`run_cycle` with every stage
fixed to what the paper's tracker and the runtime benchmark's reference cycle use.

That combination is one constant-velocity model on ``[x, y, vx, vy]`` (no IMM, no
sensor error states), any ego compensation and velocity convention, a linear sensor
measuring four columns with its shared diagonal noise ``N_S`` (no range-dependent
noise), the Mahalanobis cost and the chi-square gate on the predicted covariance
``H P H^T`` (no distance cap), GNN in either gate order over every pair (the dense
case: ``N M`` at most ``dense_pair_limit``) and the paper's list update.
:func:`trackfw.fast.spec.reference_pair_limit` says whether a configuration is it; for one
that is, ``Tracker.update`` runs :func:`run_reference_cycle` instead of the general driver.

Why a driver of its own: :func:`~trackfw.fast.cycle.run_cycle` carries every
component's branch, and its machine code (some 3 MB in numba's cache) is mostly what
a cycle of the reference combination does not run; after other code has left the CPU's
caches cold (as the interleaved benchmark does), reading it back costs more than the
work. The same kernels and stage helpers as run_cycle (``gate_reach``,
``assign_then_gate``, ``admitted_picks``, ``birth_prior``, ``birth_state``,
``write_births`` of :mod:`trackfw.fast.cycle`), the same order of operations: its tables
equal run_cycle's bit for bit (tests/test_fast.py)."""

from __future__ import annotations

import numpy as np

from trackfw.fast.cycle import (
    _birth_covariance,
    _chol4_rows,
    _cluster_assign,
    _error_prior,
    _fw,
    _gate_first_dense4,
    _iw,
    _joseph_rows,
    _nis_pairs,
    _write_updated,
    admitted_picks,
    assign_then_gate,
    birth_prior,
    birth_state,
    float_width,
    gate_reach,
    write_births,
)
from trackfw.fast.jit import njit
from trackfw.fast.layout import (
    CF_GATE,
    CF_R,
    CI_E,
    CI_MEAS,
    CI_ORDER,
    CI_POS_X,
    CI_POS_Y,
    CI_R,
    INT_WIDTH,
    ORDER_AFTER,
    SCRATCH,
)
from trackfw.fast.stages import (
    apply_ego_rows,
    ego_map,
    measure,
    measure_rows_all,
    model_matrices,
    predict_cv_packed,
    row_entries,
    sensor_map,
)


@njit
def run_reference_cycle(ci: np.ndarray, cf: np.ndarray, Fin: np.ndarray, Iin: np.ndarray,
                        z: np.ndarray, dt: float, t: float, speed: float, yaw: float,
                        fov_lo: float, fov_hi: float, max_range: float, next_id: int,
                        ws: np.ndarray, wi: np.ndarray
                        ) -> tuple[np.ndarray, np.ndarray, int, int, int, np.ndarray]:
    """:func:`~trackfw.fast.cycle.run_cycle` (same arguments, same results) for a
    configuration of the reference combination
    (:func:`~trackfw.fast.spec.reference_pair_limit`) and
    ``N M`` within its pair limit."""
    n, m, N, M = 4, 4, Fin.shape[0], z.shape[0]
    r = ci[CI_R]
    R1 = max(r, 1)
    o_born = n + n * n
    of = np.zeros(1, np.int64)   # bump offsets into the workspaces
    oi = np.zeros(1, np.int64)
    S = _fw(ws, of, (4, SCRATCH, SCRATCH))
    W = _fw(ws, of, (5, SCRATCH, SCRATCH))
    # -- prediction (constant velocity, closed form) and ego compensation ---------------
    X = _fw(ws, of, (N, n))
    P = _fw(ws, of, (N, n, n))
    MX = _fw(ws, of, (N, R1, n))
    MP = _fw(ws, of, (N, R1, n, n))
    C = _fw(ws, of, (N, R1))
    Fm = _fw(ws, of, (R1, SCRATCH, SCRATCH))
    Qm = _fw(ws, of, (R1, SCRATCH, SCRATCH))
    model_matrices(ci, cf, np.int64(0), dt, Fm[0], Qm[0])
    Te = _fw(ws, of, (n, n))
    shift = _fw(ws, of, (n,))
    has_ego = ego_map(ci, n, speed, yaw, dt, Te, shift)
    predict_cv_packed(Fin, N, dt, Qm, X, P, S)
    if has_ego:
        apply_ego_rows(ci, Te, shift, X, P, MX, MP, N, n)
    # -- measurement prediction: z = H x + c, N_S shared --------------------------------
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
    h_rows = row_entries(Hf, m, n, Hc, Hv)
    if h_rows:
        measure_rows_all(Hc, Hv, zc, X, P, N, zp, Pzz, Pxz, n, m)
    for i in range(0 if h_rows else N):
        measure(Hf, zc, X, P, i, zp, Pzz, Pxz, i, n, m)
    px, py = ci[CI_POS_X], ci[CI_POS_Y]
    Rn = _fw(ws, of, (1, m, m))
    Rn[0, :, :] = 0.0
    for j in range(m):
        Rn[0, j, j] = Rd[j]
    # -- cost and gate on H P H^T: one Cholesky factor per track ------------------------
    Lp = _fw(ws, of, (N, m, m))
    Li = _fw(ws, of, (N, m, m))   # the NIS's factor of S (refactored there)
    _chol4_rows(Pzz, N, Rn, np.bool_(False), np.bool_(False), Lp)
    logdet = _fw(ws, of, (N,))   # unread: no NLL
    gamma = cf[CF_GATE]
    radius = _fw(ws, of, (N,))
    has_reach = gate_reach(Pzz, N, px, py, np.bool_(True), gamma, 0.0, np.bool_(False), Rn,
                           np.bool_(False), radius)
    # -- association: GNN over every pair, gate first or after ---------------------------
    chosen_t = _iw(wi, oi, (min(N, M),))
    chosen_d = _iw(wi, oi, (min(N, M),))
    if ci[CI_ORDER] == ORDER_AFTER:
        # the paper's full Hungarian over every pair, then the gate
        L = assign_then_gate(z, zp, Lp, Lp, N, M, m, np.int64(-1), logdet, np.bool_(False),
                             np.bool_(True), gamma, px, py, _fw(ws, of, (N * M,)),
                             _iw(wi, oi, (min(N, M),)), _iw(wi, oi, (min(N, M),)),
                             chosen_t, chosen_d)
    else:
        K = N * M
        pt = _iw(wi, oi, (K,))
        pd = _iw(wi, oi, (K,))
        pc = _fw(ws, of, (K,))
        pa = _iw(wi, oi, (K,))
        q = _gate_first_dense4(z, zp, Lp, Lp, np.bool_(True), logdet, np.bool_(False),
                               radius, has_reach, px, py, gamma, N, M, pt, pd, pc, pa)
        pick = _iw(wi, oi, (max(q, 1),))
        n_pick = _cluster_assign(N, M, pt[:q], pd[:q], pc[:q], pick)
        L = admitted_picks(pick, n_pick, pa, pt, pd, chosen_t, chosen_d)
    nis = np.empty(L)
    _nis_pairs(Pzz, Rn, np.bool_(False), np.bool_(True), Li, z, zp, chosen_t, chosen_d, L,
               m, np.int64(-1), nis)
    # -- correction (Joseph form) ------------------------------------------------------
    used = _iw(wi, oi, (M,))
    used[:] = 0
    XU = _fw(ws, of, (L, n))
    PU = _fw(ws, of, (L, n, n))
    yv = _fw(ws, of, (m,))
    for p in range(L):
        used[chosen_d[p]] = 1
    _joseph_rows(X, P, chosen_t, chosen_d, L, z, zp, yv, Pzz, Pxz, Rd, Rn, np.bool_(False),
                 Hf, Hc, Hv, h_rows, n, m, XU, PU, W)
    # -- the paper's list update: the updated tracks, then a track per free detection -----
    B = 0
    for j in range(M):
        if used[j] == 0:
            B += 1
    Pb = _fw(ws, of, (1, n, n))
    Pb[:, :, :] = 0.0
    Ps0 = _fw(ws, of, (4, 4))
    A = _fw(ws, of, (4, 4))
    bvec = _fw(ws, of, (4,))
    over_ground = birth_prior(ci, cf, m, speed, yaw, Ps0, A, bvec)
    Pt = _fw(ws, of, (4, 4))
    Ps = _fw(ws, of, (4, 4))
    _birth_covariance(ci, cf, Ps0, A, over_ground, n, Pb, np.int64(0), Pt, Ps)
    _error_prior(ci, cf, Pb, np.int64(0))   # (no error states: nothing, as run_cycle's)
    xb = _fw(ws, of, (B, n))
    s0 = _fw(ws, of, (4,))
    E = ci[CI_E:CI_E + 4]
    q = np.int64(0)     # not the literal 0 (trackfw.fast.cycle's docstring)
    for j in range(M):
        if used[j] != 0:
            continue
        for k in range(4):
            s0[k] = 0.0
        for a in range(m):
            s0[ci[CI_MEAS + a]] = z[j, a]
        birth_state(s0, A, bvec, over_ground, E, xb, q)
        q += 1
    born = _iw(wi, oi, (B,))   # every free detection starts a track
    born[:] = 1
    Fo = np.empty((L + B, float_width(n, r)))
    Io = np.empty((L + B, INT_WIDTH), np.int64)
    _write_updated(Fo, Io, L, n, r, XU, PU, chosen_t, Fin, Iin, o_born, t, MX, MP, C)
    write_births(ci, cf, Fo, Io, L, B, born, xb, Pb, np.bool_(False), n, r, t, next_id)
    return Fo, Io, next_id + B, of[0], oi[0], nis
