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
    """The buffers behind ``tracks`` (made by :func:`unpack`), else a packed copy (a
    table without its per-model states, ``concatenate(modes=False)``, is refused)."""
    bufs = buffers(tracks)
    if bufs is None:
        return pack(tracks, r)
    if not tracks.__dict__.get("_modes", True):
        raise ValueError("a track table without its per-model states "
                         "(concatenate(modes=False)) cannot enter a cycle")
    return bufs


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
                   mode_prob_birth: np.ndarray | None, modes: bool = True
                   ) -> PackedTrackTable:
        """The table of the buffers; ``modes=False``: ``F`` holds no per-model means and
        covariances (its mode probabilities follow ``last_hit_t``; :meth:`concatenate`
        with ``modes=False``)."""
        table = object.__new__(cls)
        d = table.__dict__
        d[_ATTR] = (F, I)
        d["_nr"] = (n, r)
        d["_modes"] = modes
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
        modes = r and d.get("_modes", True)
        d.update(
            x=F[:, :n], P=F[:, n:n + nn].reshape(N, n, n), track_id=I[:, I_ID],
            born_t=F[:, n + nn], hits=I[:, I_HITS], misses=I[:, I_MISSES], status=status,
            history=I[:, I_HISTORY], last_hit_t=F[:, n + nn + 1],
            mode_x=F[:, o:o + r * n].reshape(N, r, n) if modes else None,
            mode_P=F[:, o + r * n:o + r * n + r * nn].reshape(N, r, n, n) if modes else None,
            mode_prob=(F[:, o + r * n + r * nn:] if modes else F[:, o:o + r]) if r else None)

    @classmethod
    def concatenate(cls, tables: Sequence[TrackTable], modes: bool = True) -> TrackTable:
        """:meth:`TrackTable.concatenate`; of packed tables of one layout, by
        concatenating their buffers (no view of each table is made). With
        ``modes=False`` only the columns before the per-model means and the mode
        probabilities are copied (an IMM(CT, stationary) row: 34 of 94 floats)."""
        bufs: list[tuple[np.ndarray, np.ndarray]] = [
            t.__dict__[_ATTR] for t in tables if _ATTR in t.__dict__]
        layouts: set[tuple[tuple[int, int] | None, bool]] = {
            (t.__dict__.get("_nr"), t.__dict__.get("_modes", True)) for t in tables}
        nr, full = layouts.pop() if len(layouts) == 1 else (None, True)
        if nr is None or len(bufs) < len(tables):
            return TrackTable.concatenate(tables, modes)
        n, r = nr
        last = tables[-1]
        I_all = np.concatenate([I for _, I in bufs])
        if modes or not full or not r:
            return unpack(np.concatenate([F for F, _ in bufs]), I_all, n, r, last.next_id,
                          last.mode_prob_birth, full)
        head = n + n * n + 2
        F_all = np.empty((I_all.shape[0], head + r))
        at = 0
        for F, _ in bufs:
            to = at + F.shape[0]
            F_all[at:to, :head] = F[:, :head]
            F_all[at:to, head:] = F[:, F.shape[1] - r:]
            at = to
        return unpack(F_all, I_all, n, r, last.next_id, last.mode_prob_birth, False)

    def take(self, index: np.ndarray) -> TrackTable:
        """:meth:`TrackTable.take`, by taking rows of the buffers (one copy each)."""
        bufs = self.__dict__.get(_ATTR)
        if bufs is None:
            return super().take(index)
        n, r = self.__dict__["_nr"]
        return unpack(bufs[0][index], bufs[1][index], n, r, self.next_id,
                      self.mode_prob_birth, self.__dict__.get("_modes", True))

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
           mode_prob_birth: np.ndarray | None, modes: bool = True) -> TrackTable:
    """A :class:`TrackTable` of views of the buffers ``F``, ``I`` (remembered on it;
    the views are made when first read, :class:`PackedTrackTable`; ``modes=False``: no
    per-model means and covariances in ``F``, :meth:`PackedTrackTable.concatenate`)."""
    if _LITTLE:
        return PackedTrackTable.of_buffers(F, I, n, r, next_id, mode_prob_birth, modes)
    table = PackedTrackTable.of_buffers(F, I, n, r, next_id, mode_prob_birth,  # pragma: no cover
                                        modes)
    table._views()  # pragma: no cover
    del table.__dict__[_ATTR]  # pragma: no cover - status is a copy: not the buffers
    return table  # pragma: no cover


def as_packed(tracks: TrackTable, r: int) -> TrackTable:
    """``tracks`` as the compiled path keeps them (views of packed buffers): what a
    tracker's state holds after a compiled frame, so that the next one packs nothing."""
    F, I = pack(tracks, r)
    return unpack(F, I, tracks.n, r, tracks.next_id, tracks.mode_prob_birth)
