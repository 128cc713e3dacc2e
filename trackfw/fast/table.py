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
from collections.abc import Sequence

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


def buffers(tracks: TrackTable) -> tuple[np.ndarray, np.ndarray] | None:
    """The buffers ``F``, ``I`` behind ``tracks`` (made by :func:`unpack`), or None."""
    return tracks.__dict__.get(_ATTR)  # type: ignore[no-any-return]


def packed(tracks: TrackTable, r: int) -> tuple[np.ndarray, np.ndarray]:
    """The buffers behind ``tracks`` (made by :func:`unpack`), else a packed copy."""
    return buffers(tracks) or pack(tracks, r)


_VIEWS = ("x", "P", "track_id", "born_t", "hits", "misses", "status", "history",
          "last_hit_t", "mode_x", "mode_P", "mode_prob")


class _View:
    """A field of a :class:`PackedTrackTable`: on first access, every field's view of
    the buffers is made and kept in the instance (a non-data descriptor: the instance's
    own value wins from then on, as for a table built field by field)."""

    def __init__(self, name: str) -> None:
        self.name = name

    def __get__(self, table: PackedTrackTable | None, owner: type | None = None) -> object:
        if table is None:
            return self
        table._views()
        return table.__dict__[self.name]


class PackedTrackTable(TrackTable):
    """A :class:`TrackTable` that is the packed buffers ``F``, ``I`` of the compiled
    path: its arrays are views of them, made on first access (a tracker's state between
    two compiled frames needs none of them, so a frame builds none).

    Built by :func:`unpack`; constructed field by field (``dataclasses.replace``), it is
    an ordinary table. Equality, ``take``, ``with_state`` and the rest are the table's.
    """

    @classmethod
    def of_buffers(cls, F: np.ndarray, I: np.ndarray, n: int, r: int, next_id: int,
                   mode_prob_birth: np.ndarray | None) -> PackedTrackTable:
        table = object.__new__(cls)
        d = table.__dict__
        d[_ATTR] = (F, I)
        d["_nr"] = (n, r)
        d["next_id"] = next_id
        d["mode_prob_birth"] = mode_prob_birth
        return table

    def _views(self) -> None:
        """Every field as a view of the buffers, into the instance."""
        d = self.__dict__
        if "x" in d:
            return
        (F, I), (n, r) = d[_ATTR], d["_nr"]
        N = F.shape[0]
        nn = n * n
        o = n + nn + 2
        if _LITTLE:   # the low byte of the int64 status column, as int8
            status = I[:, I_STATUS:I_STATUS + 1].view(np.int8)[:, 0]
        else:   # pragma: no cover - big-endian machines
            status = I[:, I_STATUS].astype(np.int8)
        d.update(
            x=F[:, :n], P=F[:, n:n + nn].reshape(N, n, n), track_id=I[:, I_ID],
            born_t=F[:, n + nn], hits=I[:, I_HITS], misses=I[:, I_MISSES], status=status,
            history=I[:, I_HISTORY], last_hit_t=F[:, n + nn + 1],
            mode_x=F[:, o:o + r * n].reshape(N, r, n) if r else None,
            mode_P=F[:, o + r * n:o + r * n + r * nn].reshape(N, r, n, n) if r else None,
            mode_prob=F[:, o + r * n + r * nn:] if r else None)

    @classmethod
    def concatenate(cls, tables: Sequence[TrackTable]) -> TrackTable:
        """:meth:`TrackTable.concatenate`; of packed tables of one layout, by
        concatenating their buffers (no view of each table is made)."""
        bufs: list[tuple[np.ndarray, np.ndarray]] = [
            t.__dict__[_ATTR] for t in tables if _ATTR in t.__dict__]
        layouts = {t.__dict__.get("_nr") for t in tables}
        layout = layouts.pop() if len(layouts) == 1 else None
        if layout is None or len(bufs) < len(tables):
            return TrackTable.concatenate(tables)
        last = tables[-1]
        return unpack(np.concatenate([F for F, _ in bufs]), np.concatenate([I for _, I in bufs]),
                      layout[0], layout[1], last.next_id, last.mode_prob_birth)

    def take(self, index: np.ndarray) -> TrackTable:
        """:meth:`TrackTable.take`, by taking rows of the buffers (one copy each)."""
        bufs = self.__dict__.get(_ATTR)
        if bufs is None:
            return super().take(index)
        n, r = self.__dict__["_nr"]
        return unpack(bufs[0][index], bufs[1][index], n, r, self.next_id,
                      self.mode_prob_birth)

    @property
    def N(self) -> int:
        bufs = self.__dict__.get(_ATTR)
        return int(bufs[0].shape[0]) if bufs is not None else int(self.x.shape[0])

    @property
    def n(self) -> int:
        nr = self.__dict__.get("_nr")
        return int(nr[0]) if nr is not None else int(self.x.shape[1])

    @property
    def nbytes(self) -> int:
        """:attr:`TrackTable.nbytes`: the two packed buffers (the fields are views of
        them) and the birth mode probabilities."""
        bufs = self.__dict__.get(_ATTR)
        if bufs is None:
            return super().nbytes
        birth = self.__dict__.get("mode_prob_birth")
        return int(bufs[0].nbytes + bufs[1].nbytes + (0 if birth is None else birth.nbytes))


for _name in _VIEWS:
    setattr(PackedTrackTable, _name, _View(_name))


def unpack(F: np.ndarray, I: np.ndarray, n: int, r: int, next_id: int,
           mode_prob_birth: np.ndarray | None) -> TrackTable:
    """A :class:`TrackTable` of views of the buffers ``F``, ``I`` (remembered on it;
    the views are made when first read, :class:`PackedTrackTable`)."""
    if _LITTLE:
        return PackedTrackTable.of_buffers(F, I, n, r, next_id, mode_prob_birth)
    table = PackedTrackTable.of_buffers(F, I, n, r, next_id, mode_prob_birth)  # pragma: no cover
    table._views()  # pragma: no cover
    del table.__dict__[_ATTR]  # pragma: no cover - status is a copy: not the buffers
    return table  # pragma: no cover


def as_packed(tracks: TrackTable, r: int) -> TrackTable:
    """``tracks`` as the compiled path keeps them (views of packed buffers): what a
    tracker's state holds after a compiled frame, so that the next one packs nothing."""
    F, I = pack(tracks, r)
    return unpack(F, I, tracks.n, r, tracks.next_id, tracks.mode_prob_birth)
