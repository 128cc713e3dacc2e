"""Many frames in one compiled call: a whole chunk of a drive
(``trackfw.pipeline.run_tracker``) without a Python call per frame.

Two drivers of the same loop: :func:`run_reference_frames` runs the reference
combination's own cycle (:func:`~trackfw.fast.reference.run_reference_cycle`) on the
frames of a tracker whose every lane is that combination (``Assembly.reference_pairs``
>= 0), and stops before the first frame past its lane's pair limit (it returns how many
frames it ran); :func:`run_frames` runs the general cycle
(:func:`~trackfw.fast.cycle.run_cycle`) on any frames, those included. The two cycles'
tables are equal bit for bit (tests/test_fast.py), so a chunk gives what
``Tracker.update`` gives frame by frame whichever runs it. Both call the cycles with the
argument types of ``Tracker.update``'s calls, so that the machine code is the one numba
compiled (or cached) for those.

Why two: a tracker of the reference combination (tracker=paper, ``trackfw-run``'s
default) then never compiles ``run_cycle``, whose compilation is most of the compiled
path's cold start (some 200 of 250 s on this 2-core machine; the reference driver and
its loop, some 35-55 s), and a tracker of any other combination does not compile the
reference driver. The loop's stages are inline helpers shared by both
(:func:`_chunk_outputs`, :func:`_frame_inputs`, :func:`_grown`, :func:`_append_frame`);
the loop itself is written twice because numba caches a driver only when it names the
cycle it calls (a cycle passed as an argument compiles again in every process).
"""

from __future__ import annotations

import numpy as np

from trackfw.fast.cycle import float_width, run_cycle
from trackfw.fast.jit import njit
from trackfw.fast.layout import CI_M, CI_N, CI_R, INT_WIDTH
from trackfw.fast.reference import run_reference_cycle


@njit(inline="always")
def _chunk_outputs(ci_all: np.ndarray, K: int, N0: int, fbuf: np.ndarray, ibuf: np.ndarray
                   ) -> tuple[int, int, int, int, int, np.ndarray, np.ndarray, np.ndarray,
                              np.ndarray, np.ndarray, int, np.ndarray, np.ndarray]:
    """The reported rows' layout and the outputs of a chunk of ``K`` frames from ``N0``
    tracks: ``head`` (the columns up to ``last_hit_t``), the row ``width``, ``r``, the
    reported width ``wout``; the rows' capacity and flat buffers (the given ones when
    they are large enough, all of them then, else new ones) with their (rows, columns)
    views; the rows per frame; the NIS buffer's capacity, the buffer and the NIS per
    frame."""
    n, r = ci_all[0, CI_N], ci_all[0, CI_R]
    head = n + n * n + 2
    width = float_width(n, r)
    wout = head + r
    cap = max(64, K * (N0 + 8))
    if fbuf.shape[0] >= cap * wout and ibuf.shape[0] >= cap * INT_WIDTH:
        cap = min(fbuf.shape[0] // wout, ibuf.shape[0] // INT_WIDTH)
    else:
        fbuf = np.empty(cap * wout)
        ibuf = np.empty(cap * INT_WIDTH, np.int64)
    nis_cap = max(64, 4 * K)
    return (head, width, r, wout, cap, fbuf, ibuf, fbuf[:cap * wout].reshape(cap, wout),
            ibuf[:cap * INT_WIDTH].reshape(cap, INT_WIDTH), np.empty(K, np.int64),
            nis_cap, np.empty(nis_cap), np.empty(K, np.int64))


@njit(inline="always")
def _frame_inputs(ci_all: np.ndarray, cf_all: np.ndarray, g: int, zflat: np.ndarray,
                  zstart: np.ndarray, zrows: np.ndarray, k: int
                  ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Frame ``k``'s configuration (lane ``g``'s rows) and its detections, ``zrows[k]``
    rows of the lane's ``m`` columns from ``zflat[zstart[k]]``."""
    ci, cf = ci_all[g], cf_all[g]
    m = ci[CI_M]
    return ci, cf, zflat[zstart[k]:zstart[k] + zrows[k] * m].reshape(zrows[k], m)


@njit(inline="always")
def _grown(ws: np.ndarray, wi: np.ndarray, need_f: int, need_i: int
           ) -> tuple[np.ndarray, np.ndarray]:
    """The workspaces for the next frame: twice what a frame needed when it needed more
    than they hold (as ``compiled_update`` grows them)."""
    if need_f > ws.shape[0]:
        ws = np.empty(2 * need_f)
    if need_i > wi.shape[0]:
        wi = np.empty(2 * need_i, np.int64)
    return ws, wi


@njit(inline="always")
def _append_frame(Fo: np.ndarray, Io: np.ndarray, nis: np.ndarray, k: int, at: int,
                  nat: int, cap: int, fbuf: np.ndarray, ibuf: np.ndarray,
                  F_out: np.ndarray, I_out: np.ndarray, counts: np.ndarray,
                  nis_cap: int, nis_out: np.ndarray, nis_counts: np.ndarray, head: int,
                  width: int, r: int, wout: int
                  ) -> tuple[int, int, int, np.ndarray, np.ndarray, np.ndarray, np.ndarray,
                             int, np.ndarray]:
    """Frame ``k``'s reported columns (each row's first ``head`` and its ``r`` mode
    probabilities) and NIS after those of the frames before it, the buffers grown when
    full: ``at, nat, cap, fbuf, ibuf, F_out, I_out, nis_cap, nis_out`` after it."""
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
    counts[k] = rows
    L = nis.shape[0]
    if nat + L > nis_cap:
        nis_cap = 2 * nis_cap + L
        grown_n = np.empty(nis_cap)
        grown_n[:nat] = nis_out[:nat]
        nis_out = grown_n
    for p in range(L):
        nis_out[nat + p] = nis[p]
    nis_counts[k] = L
    return at + rows, nat + L, cap, fbuf, ibuf, F_out, I_out, nis_cap, nis_out


@njit
def run_frames(ci_all: np.ndarray, cf_all: np.ndarray, lane: np.ndarray, Fin: np.ndarray,
               Iin: np.ndarray, zflat: np.ndarray, zstart: np.ndarray, zrows: np.ndarray,
               frame: np.ndarray, next_id: int, ws: np.ndarray, wi: np.ndarray,
               fbuf: np.ndarray, ibuf: np.ndarray
               ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray,
                          np.ndarray, np.ndarray, int, np.ndarray, np.ndarray, np.ndarray,
                          np.ndarray]:
    """:func:`~trackfw.fast.cycle.run_cycle` over ``K`` frames in one call.

    Frame ``k`` is of the lane ``lane[k]`` (its configuration ``ci_all[lane[k]]``,
    ``cf_all[lane[k]]``: read-only rows, the type of ``Tracker.update``'s, so that
    both call the one compiled :func:`run_cycle`); its detections are the ``zrows[k]``
    rows of ``m`` columns from ``zflat[zstart[k]]``; ``frame[k]`` holds its ``dt, t,
    speed, yaw, fov_lo, fov_hi, max_range``. Returns the reported part of every frame's
    table (each row's columns up to ``last_hit_t`` and its mode probabilities:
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
    (head, width, r, wout, cap, fbuf, ibuf, F_out, I_out, counts, nis_cap, nis_out,
     nis_counts) = _chunk_outputs(ci_all, K, Fin.shape[0], fbuf, ibuf)
    F, I = Fin, Iin
    at = 0
    nat = 0
    for k in range(K):
        g = lane[k]
        ci, cf, z = _frame_inputs(ci_all, cf_all, g, zflat, zstart, zrows, k)
        Fo, Io, next_id, need_f, need_i, nis = run_cycle(
            ci, cf, F, I, z, frame[k, 0], frame[k, 1], frame[k, 2], frame[k, 3],
            frame[k, 4], frame[k, 5], frame[k, 6], next_id, ws, wi)
        ws, wi = _grown(ws, wi, need_f, need_i)
        at, nat, cap, fbuf, ibuf, F_out, I_out, nis_cap, nis_out = _append_frame(
            Fo, Io, nis, k, at, nat, cap, fbuf, ibuf, F_out, I_out, counts, nis_cap,
            nis_out, nis_counts, head, width, r, wout)
        F, I = Fo, Io
    return (F_out[:at], I_out[:at], counts, nis_out[:nat], nis_counts, F, I, next_id, ws,
            wi, fbuf, ibuf)


@njit
def run_reference_frames(ci_all: np.ndarray, cf_all: np.ndarray,
                         reference_pairs: np.ndarray, lane: np.ndarray, Fin: np.ndarray,
                         Iin: np.ndarray, zflat: np.ndarray, zstart: np.ndarray,
                         zrows: np.ndarray, frame: np.ndarray, next_id: int,
                         ws: np.ndarray, wi: np.ndarray, fbuf: np.ndarray, ibuf: np.ndarray
                         ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray,
                                    np.ndarray, np.ndarray, np.ndarray, int, np.ndarray,
                                    np.ndarray, np.ndarray, np.ndarray, int]:
    """:func:`run_frames` with the reference combination's cycle, for a tracker whose
    every lane is that combination (``reference_pairs[g]``: lane ``g``'s
    ``Assembly.reference_pairs``): it stops before the first frame whose ``N M`` is past
    its lane's limit. Returns :func:`run_frames`' results for the frames it ran, and
    their number."""
    K = lane.shape[0]
    (head, width, r, wout, cap, fbuf, ibuf, F_out, I_out, counts, nis_cap, nis_out,
     nis_counts) = _chunk_outputs(ci_all, K, Fin.shape[0], fbuf, ibuf)
    F, I = Fin, Iin
    at = 0
    nat = 0
    done = 0
    for k in range(K):
        g = lane[k]
        if F.shape[0] * zrows[k] > reference_pairs[g]:   # run_cycle's: the caller's
            break
        ci, cf, z = _frame_inputs(ci_all, cf_all, g, zflat, zstart, zrows, k)
        Fo, Io, next_id, need_f, need_i, nis = run_reference_cycle(
            ci, cf, F, I, z, frame[k, 0], frame[k, 1], frame[k, 2], frame[k, 3],
            frame[k, 4], frame[k, 5], frame[k, 6], next_id, ws, wi)
        ws, wi = _grown(ws, wi, need_f, need_i)
        at, nat, cap, fbuf, ibuf, F_out, I_out, nis_cap, nis_out = _append_frame(
            Fo, Io, nis, k, at, nat, cap, fbuf, ibuf, F_out, I_out, counts, nis_cap,
            nis_out, nis_counts, head, width, r, wout)
        F, I = Fo, Io
        done = k + 1
    return (F_out[:at], I_out[:at], counts[:done], nis_out[:nat], nis_counts[:done], F, I,
            next_id, ws, wi, fbuf, ibuf, done)

