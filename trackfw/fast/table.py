"""The packed track table: a :class:`~trackfw.tracks.TrackTable` as two row-major
buffers, one float64 and one int64 row per track (:mod:`trackfw.fast.layout`).

The compiled cycle reads and writes the packed form; the table it returns is made of
views of its buffers (``x = F[:, :n]``, ``P = F[:, n:n + n n]`` reshaped, ...), so
nothing is copied, an in-place change of a field is a change of the buffer, and the
next cycle passes the buffers straight back (:func:`packed` finds them on a table this
module made; any other table is packed once, by copy).
"""

from __future__ import annotations

import sys

import numpy as np

from trackfw.fast.layout import (
    I_HISTORY,
    I_HITS,
    I_ID,
    I_MISSES,
    I_STATUS,
    INT_WIDTH,
    float_width,
)
from trackfw.tracks import TrackTable

_ATTR = "_trackfw_packed"
_LITTLE = sys.byteorder == "little"


def pack(tracks: TrackTable, r: int) -> tuple[np.ndarray, np.ndarray]:
    """Copy ``tracks`` into new buffers ``F`` (N, float_width(n, r)), ``I`` (N, 5)."""
    N, n = tracks.N, tracks.n
    F = np.empty((N, float_width(n, r)))
    F[:, :n] = tracks.x
    F[:, n:n + n * n] = tracks.P.reshape(N, n * n)
    F[:, n + n * n] = tracks.born_t
    F[:, n + n * n + 1] = tracks.last_hit_t
    if r:
        assert tracks.mode_x is not None and tracks.mode_P is not None
        assert tracks.mode_prob is not None
        o = n + n * n + 2
        F[:, o:o + r * n] = tracks.mode_x.reshape(N, r * n)
        F[:, o + r * n:o + r * n + r * n * n] = tracks.mode_P.reshape(N, r * n * n)
        F[:, o + r * n + r * n * n:] = tracks.mode_prob
    I = np.empty((N, INT_WIDTH), np.int64)
    I[:, I_ID] = tracks.track_id
    I[:, I_HITS] = tracks.hits
    I[:, I_MISSES] = tracks.misses
    I[:, I_HISTORY] = tracks.history
    I[:, I_STATUS] = tracks.status
    return F, I


def packed(tracks: TrackTable, r: int) -> tuple[np.ndarray, np.ndarray]:
    """The buffers behind ``tracks`` (made by :func:`unpack`), else a packed copy."""
    bufs = tracks.__dict__.get(_ATTR)
    if bufs is not None:
        return bufs  # type: ignore[no-any-return]
    return pack(tracks, r)


def unpack(F: np.ndarray, I: np.ndarray, n: int, r: int, next_id: int,
           mode_prob_birth: np.ndarray | None) -> TrackTable:
    """A :class:`TrackTable` of views of the buffers ``F``, ``I`` (remembered on it)."""
    N = F.shape[0]
    nn = n * n
    o = n + nn + 2
    if _LITTLE:   # the low byte of the int64 status column, as int8
        status = I[:, I_STATUS:I_STATUS + 1].view(np.int8)[:, 0]
    else:   # pragma: no cover - big-endian machines
        status = I[:, I_STATUS].astype(np.int8)
    table = TrackTable(
        F[:, :n], F[:, n:n + nn].reshape(N, n, n), I[:, I_ID], F[:, n + nn], I[:, I_HITS],
        I[:, I_MISSES], status, I[:, I_HISTORY], F[:, n + nn + 1],
        F[:, o:o + r * n].reshape(N, r, n) if r else None,
        F[:, o + r * n:o + r * n + r * nn].reshape(N, r, n, n) if r else None,
        F[:, o + r * n + r * nn:] if r else None,
        mode_prob_birth, next_id)
    if _LITTLE:
        table.__dict__[_ATTR] = (F, I)
    return table


def as_packed(tracks: TrackTable, r: int) -> TrackTable:
    """``tracks`` as the compiled path keeps them (views of packed buffers): what a
    tracker's state holds after a compiled frame, so that the next one packs nothing."""
    F, I = pack(tracks, r)
    return unpack(F, I, tracks.n, r, tracks.next_id, tracks.mode_prob_birth)
