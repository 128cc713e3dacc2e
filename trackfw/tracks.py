"""The track table: every track of a tracker as arrays (the hot path's data)."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, replace
from typing import Any

import numpy as np
from numpy.typing import NDArray

TENTATIVE = 0
CONFIRMED = 1
COASTING = 2


@dataclass(frozen=True)
class TrackTable:
    """All tracks, one row each.

    Attributes
    ----------
    x : ndarray, shape (N, n)
        State means (for the constant-velocity model ``[x, y, vx, vy]``, m and m/s,
        ego frame).
    P : ndarray, shape (N, n, n)
        State covariances.
    track_id : ndarray of int64, shape (N,)
        Stable track identities.
    born_t : ndarray, shape (N,)
        Time of each track's first detection, s.
    hits : ndarray of int64, shape (N,)
        Number of detections associated so far (the first one included).
    misses : ndarray of int64, shape (N,)
        Consecutive frames without an associated detection.
    status : ndarray of int8, shape (N,)
        ``TENTATIVE`` (0), ``CONFIRMED`` (1) or ``COASTING`` (2).
    history : ndarray of int64, shape (N,)
        Hit history bits, newest in bit 0 (1 = associated), over the frames in which the
        track was inside the reporting sensor's coverage (for M-of-N logic).
    last_hit_t : ndarray, shape (N,)
        Time of the last associated detection, s.
    mode_x, mode_P, mode_prob : ndarrays, shapes (N, r, n), (N, r, n, n), (N, r)
        Per-model means, covariances and probabilities of an interacting multiple model
        (``r = 0`` otherwise); ``x`` and ``P`` are then their moment-matched mixture.
    next_id : int
        The id the next new track receives.
    """

    x: NDArray[np.float64]
    P: NDArray[np.float64]
    track_id: NDArray[np.int64]
    born_t: NDArray[np.float64]
    hits: NDArray[np.int64]
    misses: NDArray[np.int64]
    status: NDArray[np.int8]
    history: NDArray[np.int64]
    last_hit_t: NDArray[np.float64]
    mode_x: NDArray[np.float64] | None = None
    mode_P: NDArray[np.float64] | None = None
    mode_prob: NDArray[np.float64] | None = None
    mode_prob_birth: NDArray[np.float64] | None = None
    next_id: int = 0

    @classmethod
    def empty(cls, n: int, mode_prob_birth: NDArray[np.float64] | None = None) -> TrackTable:
        """A table with no track, for an ``n``-dimensional state; with
        ``mode_prob_birth`` (r,), a multiple-model table of ``r`` models."""
        if mode_prob_birth is not None:
            r = len(mode_prob_birth)
            return replace(cls.empty(n), mode_x=np.zeros((0, r, n)),
                           mode_P=np.zeros((0, r, n, n)), mode_prob=np.zeros((0, r)),
                           mode_prob_birth=np.asarray(mode_prob_birth, float))
        return cls(
            x=np.zeros((0, n)),
            P=np.zeros((0, n, n)),
            track_id=np.zeros(0, dtype=np.int64),
            born_t=np.zeros(0),
            hits=np.zeros(0, dtype=np.int64),
            misses=np.zeros(0, dtype=np.int64),
            status=np.zeros(0, dtype=np.int8),
            history=np.zeros(0, dtype=np.int64),
            last_hit_t=np.zeros(0),
        )

    @property
    def N(self) -> int:
        return int(self.x.shape[0])

    @property
    def n(self) -> int:
        return int(self.x.shape[1])

    @property
    def nbytes(self) -> int:
        """Bytes of the arrays the table holds, each memory block counted once (a view
        of another field's array is not counted again)."""
        owners: dict[int, np.ndarray] = {}
        for v in vars(self).values():
            if isinstance(v, np.ndarray):
                while isinstance(v.base, np.ndarray):
                    v = v.base
                owners[id(v)] = v
        return sum(a.nbytes for a in owners.values())

    def with_state(self, x: NDArray[np.float64], P: NDArray[np.float64]) -> TrackTable:
        """The same tracks with new means and covariances."""
        return TrackTable(x, P, self.track_id, self.born_t, self.hits, self.misses,
                          self.status, self.history, self.last_hit_t, self.mode_x,
                          self.mode_P, self.mode_prob, self.mode_prob_birth, self.next_id)

    def take(self, index: NDArray[np.intp] | NDArray[np.bool_]) -> TrackTable:
        """The rows selected by an integer index or a boolean mask."""
        return TrackTable(
            self.x[index], self.P[index], self.track_id[index], self.born_t[index],
            self.hits[index], self.misses[index], self.status[index], self.history[index],
            self.last_hit_t[index],
            None if self.mode_x is None else self.mode_x[index],
            None if self.mode_P is None else self.mode_P[index],
            None if self.mode_prob is None else self.mode_prob[index],
            self.mode_prob_birth, self.next_id)

    @classmethod
    def concatenate(cls, tables: Sequence[TrackTable], modes: bool = True) -> TrackTable:
        """The rows of ``tables`` (at least one; of one tracker: the same state and
        models) in order; ``next_id`` and ``mode_prob_birth`` of the last. With
        ``modes=False`` a multiple-model table's per-model means and covariances are
        left out (``mode_x``, ``mode_P`` None; ``mode_prob`` kept): what a report of the
        rows reads, without the copy of most of an IMM's memory."""
        last = tables[-1]

        def cat(name: str) -> Any:
            if not modes and name in ("mode_x", "mode_P"):
                return None
            parts = [getattr(t, name) for t in tables]
            return None if parts[0] is None else np.concatenate(parts)

        return TrackTable(
            x=cat("x"), P=cat("P"), track_id=cat("track_id"), born_t=cat("born_t"),
            hits=cat("hits"), misses=cat("misses"), status=cat("status"),
            history=cat("history"), last_hit_t=cat("last_hit_t"), mode_x=cat("mode_x"),
            mode_P=cat("mode_P"), mode_prob=cat("mode_prob"),
            mode_prob_birth=last.mode_prob_birth, next_id=last.next_id)

    def append_new(self, x: NDArray[np.float64], P: NDArray[np.float64], t: float,
                   status: int = CONFIRMED) -> TrackTable:
        """Append ``K = len(x)`` new tracks born at ``t`` with fresh ids (every model of a
        multiple-model table starts at the new state, with the table's initial mode
        probabilities: those of its first row's birth, kept in ``mode_prob_birth``)."""
        K = int(x.shape[0])
        modes = {}
        if self.mode_prob is not None and self.mode_x is not None and self.mode_P is not None:
            r = self.mode_prob.shape[1]
            birth = self.mode_prob_birth if self.mode_prob_birth is not None else \
                np.full(r, 1.0 / r)
            modes = dict(
                mode_x=np.concatenate([self.mode_x, np.repeat(x[:, None], r, axis=1)]),
                mode_P=np.concatenate([self.mode_P, np.repeat(P[:, None], r, axis=1)]),
                mode_prob=np.concatenate([self.mode_prob, np.tile(birth, (K, 1))]),
            )
        ids = np.arange(self.next_id, self.next_id + K, dtype=np.int64)
        return TrackTable(
            x=np.concatenate([self.x, x]),
            P=np.concatenate([self.P, P]),
            track_id=np.concatenate([self.track_id, ids]),
            born_t=np.concatenate([self.born_t, np.full(K, t)]),
            hits=np.concatenate([self.hits, np.ones(K, dtype=np.int64)]),
            misses=np.concatenate([self.misses, np.zeros(K, dtype=np.int64)]),
            status=np.concatenate([self.status, np.full(K, status, dtype=np.int8)]),
            history=np.concatenate([self.history, np.ones(K, dtype=np.int64)]),
            last_hit_t=np.concatenate([self.last_hit_t, np.full(K, t)]),
            next_id=self.next_id + K,
            mode_prob_birth=self.mode_prob_birth,
            **modes,
        )
