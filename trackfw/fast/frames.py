"""Many frames in one compiled call: :func:`run_frames`, a whole chunk of a drive
(``trackfw.pipeline.run_tracker``) without a Python call per frame.

Each frame runs the driver ``Tracker.update`` would run for it: the reference
combination's own (:func:`~trackfw.fast.reference.run_reference_cycle`) while the
frame's lane is that combination and its ``N M`` is within the lane's pair limit
(``Assembly.reference_pairs``), else the general one
(:func:`~trackfw.fast.cycle.run_cycle`). Both are called with the argument types of
``Tracker.update``'s calls, so that the machine code is the one numba compiled (or
cached) for those.
"""

from __future__ import annotations

import numpy as np

from trackfw.fast.cycle import float_width, run_cycle
from trackfw.fast.jit import njit
from trackfw.fast.layout import CI_M, CI_N, CI_R, INT_WIDTH
from trackfw.fast.reference import run_reference_cycle


@njit
def run_frames(ci_all: np.ndarray, cf_all: np.ndarray, reference_pairs: np.ndarray,
               lane: np.ndarray, Fin: np.ndarray, Iin: np.ndarray, zflat: np.ndarray,
               zstart: np.ndarray, zrows: np.ndarray, frame: np.ndarray, next_id: int,
               ws: np.ndarray, wi: np.ndarray, fbuf: np.ndarray, ibuf: np.ndarray
               ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray,
                          np.ndarray, np.ndarray, int, np.ndarray, np.ndarray, np.ndarray,
                          np.ndarray]:
    """The cycle over ``K`` frames in one call.

    Frame ``k`` is of the lane ``lane[k]`` (its configuration ``ci_all[lane[k]]``,
    ``cf_all[lane[k]]``: read-only rows, the type of ``Tracker.update``'s, so that
    both call the same compiled drivers; ``reference_pairs[lane[k]]``: the lane's
    ``Assembly.reference_pairs``, -1 for a lane that is not the reference combination);
    its detections are the ``zrows[k]`` rows of ``m`` columns from
    ``zflat[zstart[k]]``; ``frame[k]`` holds its ``dt, t, speed, yaw, fov_lo, fov_hi,
    max_range``. Returns the reported part of every frame's table (each row's columns
    up to ``last_hit_t`` and its mode probabilities:
    ``PackedTrackTable.concatenate(modes=False)``'s layout) with the rows per frame, the
    NIS of every frame with their number per frame, the table after the last frame
    (whole), the next track id, the workspaces (grown when a frame needed more) and the
    output buffers.

    The reported rows are written into the flat buffers ``fbuf`` (float) and ``ibuf``
    (int), reused from call to call (a new buffer's pages cost a page fault each, about
    a tenth of a tracker=best drive when every chunk had new ones); larger ones are
    made when they are too small, and returned. The reported part is a view of them:
    valid until the next call that is given them.
    """
    K = lane.shape[0]
    ci0 = ci_all[0]
    n, r = ci0[CI_N], ci0[CI_R]
    head = n + n * n + 2
    width = float_width(n, r)
    wout = head + r
    cap = max(64, K * (Fin.shape[0] + 8))
    if fbuf.shape[0] >= cap * wout and ibuf.shape[0] >= cap * INT_WIDTH:
        cap = min(fbuf.shape[0] // wout, ibuf.shape[0] // INT_WIDTH)
    else:
        fbuf = np.empty(cap * wout)
        ibuf = np.empty(cap * INT_WIDTH, np.int64)
    F_out = fbuf[:cap * wout].reshape(cap, wout)
    I_out = ibuf[:cap * INT_WIDTH].reshape(cap, INT_WIDTH)
    counts = np.empty(K, np.int64)
    nis_cap = max(64, 4 * K)
    nis_out = np.empty(nis_cap)
    nis_counts = np.empty(K, np.int64)
    F, I = Fin, Iin
    at = 0
    nat = 0
    for k in range(K):
        g = lane[k]
        ci, cf = ci_all[g], cf_all[g]
        m = ci[CI_M]
        z = zflat[zstart[k]:zstart[k] + zrows[k] * m].reshape(zrows[k], m)
        if F.shape[0] * zrows[k] <= reference_pairs[g]:
            Fo, Io, next_id, need_f, need_i, nis = run_reference_cycle(
                ci, cf, F, I, z, frame[k, 0], frame[k, 1], frame[k, 2], frame[k, 3],
                frame[k, 4], frame[k, 5], frame[k, 6], next_id, ws, wi)
        else:
            Fo, Io, next_id, need_f, need_i, nis = run_cycle(
                ci, cf, F, I, z, frame[k, 0], frame[k, 1], frame[k, 2], frame[k, 3],
                frame[k, 4], frame[k, 5], frame[k, 6], next_id, ws, wi)
        if need_f > ws.shape[0]:
            ws = np.empty(2 * need_f)
        if need_i > wi.shape[0]:
            wi = np.empty(2 * need_i, np.int64)
        rows = Fo.shape[0]
        if at + rows > cap:
            cap = 2 * cap + rows
            fbuf = np.empty(cap * wout)
            ibuf = np.empty(cap * INT_WIDTH, np.int64)
            grown = fbuf.reshape(cap, wout)
            grown[:at] = F_out[:at]
            F_out = grown
            grown_i = ibuf.reshape(cap, INT_WIDTH)
            grown_i[:at] = I_out[:at]
            I_out = grown_i
        for p in range(rows):
            for c in range(head):
                F_out[at + p, c] = Fo[p, c]
            for c in range(r):
                F_out[at + p, head + c] = Fo[p, width - r + c]
            for c in range(INT_WIDTH):
                I_out[at + p, c] = Io[p, c]
        at += rows
        counts[k] = rows
        L = nis.shape[0]
        if nat + L > nis_cap:
            nis_cap = 2 * nis_cap + L
            grown_n = np.empty(nis_cap)
            grown_n[:nat] = nis_out[:nat]
            nis_out = grown_n
        for p in range(L):
            nis_out[nat + p] = nis[p]
        nat += L
        nis_counts[k] = L
        F, I = Fo, Io
    return (F_out[:at], I_out[:at], counts, nis_out[:nat], nis_counts, F, I, next_id, ws,
            wi, fbuf, ibuf)
