"""The out-of-sequence policy: frames in arrival order to frames in time order.

:func:`sequence_frames` is the pipeline's defence against transport faults (frames
delayed past later ones, frames delivered twice; ``data.oosm`` in
``conf/config.yaml``): it turns frames in arrival order into frames in time order, as
:meth:`trackfw.Tracker.update` requires, dropping exact duplicates and frames that come
too late, and counting both. Every run goes through it; the faults that exercise it
live in :mod:`trackfw.faults` (``trackfw-run +faults=``).

::

    from trackfw.sequencing import sequence_frames
    frames, counts = sequence_frames(frames, "reorder", latency_s=0.1)
"""

from __future__ import annotations

import heapq
from collections import deque
from collections.abc import Iterable
from dataclasses import dataclass
from typing import Literal

import numpy as np
from pydantic import BaseModel, ConfigDict, Field

from trackfw.errors import ConfigError
from trackfw.frames import SensorFrame

__all__ = ["DUPLICATE_MEMORY", "OosmConfig", "OosmPolicy", "SequenceCounts", "sequence_frames"]

OosmPolicy = Literal["drop", "reorder"]

#: Frames per sensor whose keys the sequencer remembers to recognise a duplicate.
DUPLICATE_MEMORY = 256


class OosmConfig(BaseModel):
    """The out-of-sequence policy of the pipeline (``data.oosm`` in ``conf/config.yaml``).

    Parameters
    ----------
    policy : {"drop", "reorder"}, default "drop"
        ``drop``: a frame older than the last one processed is skipped (and counted).
        ``reorder``: frames wait in a buffer for ``latency_s`` and are released in time
        order; a frame older than the last one released is skipped (and counted).
    latency_s : float, default 0.1
        Reorder window, s (used by ``reorder`` only): a frame is released once a frame
        time-stamped ``latency_s`` later has arrived, or at the end of the stream. The
        tracker's output lags the newest frame by this much.
    """

    model_config = ConfigDict(frozen=True, extra="forbid")

    policy: OosmPolicy = "drop"
    latency_s: float = Field(default=0.1, ge=0.0, le=10.0)


@dataclass(frozen=True)
class SequenceCounts:
    """What :func:`sequence_frames` dropped.

    Attributes
    ----------
    late : int
        Frames older than the last frame processed (``drop``) or released (``reorder``).
    duplicate : int
        Exact duplicates (same sensor, frame counter and time as a frame received among
        that sensor's last :data:`DUPLICATE_MEMORY` frames).
    """

    late: int = 0
    duplicate: int = 0

    @property
    def dropped(self) -> int:
        return self.late + self.duplicate


class _Recent:
    """Keys of the last ``DUPLICATE_MEMORY`` frames received, per sensor (bounded memory)."""

    def __init__(self) -> None:
        self._keys: set[tuple[str, int, float]] = set()
        self._order: dict[str, deque[tuple[str, int, float]]] = {}

    def seen(self, frame: SensorFrame) -> bool:
        """Whether ``frame`` repeats a remembered one; remember it otherwise."""
        key = (frame.sensor, int(frame.frame), float(frame.t))
        if key in self._keys:
            return True
        q = self._order.setdefault(frame.sensor, deque())
        if len(q) == DUPLICATE_MEMORY:
            self._keys.discard(q.popleft())
        q.append(key)
        self._keys.add(key)
        return False


def sequence_frames(frames: Iterable[SensorFrame], policy: OosmPolicy = "drop",
                    latency_s: float = 0.1) -> tuple[list[SensorFrame], SequenceCounts]:
    """Frames in arrival order to frames in time order, for :meth:`trackfw.Tracker.update`.

    Exact duplicates (same sensor, frame counter and time as a frame already received)
    never reach the tracker, so a frame delivered twice does not update the tracks
    twice. Then, with

    - ``policy="drop"``: every frame is passed on at once; a frame older than the last
      one passed on is skipped (the paper's tracker has no out-of-sequence update);
    - ``policy="reorder"``: frames are buffered and released in time order once the
      newest time stamp received is ``latency_s`` ahead of them (all at the end of the
      stream); a frame older than the last one released arrived too late and is
      skipped.

    Frames with equal times keep their arrival order, so frames already in time order
    come out unchanged under both policies.

    Parameters
    ----------
    frames : iterable of SensorFrame
        Frames in the order they arrive.
    policy : {"drop", "reorder"}, default "drop"
        The out-of-sequence policy.
    latency_s : float, default 0.1
        The reorder window, s, >= 0 (``reorder`` only).

    Returns
    -------
    frames : list of SensorFrame
        The frames to process, in non-decreasing time order.
    counts : SequenceCounts
        Frames skipped as late and as duplicates.

    Raises
    ------
    ConfigError
        On an unknown policy or a negative or non-finite ``latency_s``.
    """
    if policy not in ("drop", "reorder"):
        raise ConfigError(f"data.oosm.policy: expected 'drop' or 'reorder', got {policy!r}")
    if not (np.isfinite(latency_s) and latency_s >= 0):
        raise ConfigError(f"data.oosm.latency_s: must be finite and >= 0, got {latency_s!r}")
    recent = _Recent()
    out: list[SensorFrame] = []
    late = duplicate = 0
    last = -np.inf
    if policy == "drop":
        for f in frames:
            if recent.seen(f):
                duplicate += 1
            elif f.t < last:
                late += 1
            else:
                out.append(f)
                last = f.t
        return out, SequenceCounts(late=late, duplicate=duplicate)

    heap: list[tuple[float, int, SensorFrame]] = []
    newest = -np.inf
    for seq, f in enumerate(frames):
        if recent.seen(f):
            duplicate += 1
            continue
        if f.t < last:
            late += 1
            continue
        heapq.heappush(heap, (f.t, seq, f))
        newest = max(newest, f.t)
        while heap and heap[0][0] <= newest - latency_s:
            last, _, g = heapq.heappop(heap)
            out.append(g)
    while heap:
        last, _, g = heapq.heappop(heap)
        out.append(g)
    return out, SequenceCounts(late=late, duplicate=duplicate)
