"""The two fault families and what their members share.

- :class:`RecordingFault`: what a sensor or the CAN bus puts into a recording. Verb
  ``apply(recording, rng) -> Recording``; the input is not changed, the output is a
  valid recording (docs/recording.md) that documents the fault in
  ``extra_metadata["faults"]``.
- :class:`TransportFault`: what happens to the stream of
  :class:`~trackfw.frames.SensorFrame` between the sensors and the tracker (the
  recording format cannot hold it: it stores each ``(sensor, frame)`` once, by time).
  Verb ``apply(frames, rng) -> frames``, the order in which the frames arrive.

Both are frozen pydantic components: configuration only, validated at construction.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import replace
from typing import Any

import numpy as np
import pandas as pd
from pydantic import BaseModel, ConfigDict

from trackfw.errors import ConfigError
from trackfw.frames import SensorFrame
from trackfw.recording import Recording

__all__ = ["RecordingFault", "TransportFault"]


class RecordingFault(BaseModel):
    """Base of the faults a sensor or the CAN bus puts into a recording.

    Verb: ``apply(recording, rng) -> Recording`` (the input is not changed). Times are
    counted from the recording's first frame, so one config fits every run.
    """

    model_config = ConfigDict(frozen=True, extra="forbid")

    def apply(self, recording: Recording, rng: np.random.Generator) -> Recording:
        raise NotImplementedError


class TransportFault(BaseModel):
    """Base of the faults between the sensors and the tracker.

    Verb: ``apply(frames, rng) -> frames`` (the order in which the frames arrive).
    """

    model_config = ConfigDict(frozen=True, extra="forbid")

    def apply(self, frames: Sequence[SensorFrame],
              rng: np.random.Generator) -> list[SensorFrame]:
        raise NotImplementedError


# --------------------------------------------------------------------------- shared checks


def check_sensor(recording: Recording, sensor: str, where: str) -> None:
    """Refuse a sensor the recording does not have, naming ``where``."""
    if sensor not in recording.sensors:
        raise ConfigError(f"{where}.sensor: '{sensor}' is not a sensor of recording "
                          f"'{recording.name}' (sensors: {sorted(recording.sensors)})")


def after_first_frame(recording: Recording, start_s: float, what: str) -> float:
    """``start_s`` after the first frame, on the recording's clock; refused if the
    recording has ended by then (the fault would silently do nothing)."""
    t = recording.frames["t"].to_numpy(dtype=np.float64)
    first, last = (float(t.min()), float(t.max())) if t.size else (0.0, 0.0)
    if first + start_s > last:
        raise ConfigError(f"{what}: {start_s!r} s after the first frame is after the end of "
                          f"recording '{recording.name}' ({last - first:.3f} s long)")
    return first + start_s


def with_fault(recording: Recording, fault: dict[str, Any], *,
               frames: pd.DataFrame | None = None, detections: pd.DataFrame | None = None,
               odometry: pd.DataFrame | None = None) -> Recording:
    """A copy of ``recording`` with new tables and ``fault`` appended to its fault log."""
    extra = dict(recording.extra_metadata)
    log = extra.get("faults")
    extra["faults"] = [*(log if isinstance(log, list) else []), fault]
    return replace(recording, extra_metadata=extra, path=None,
                   frames=recording.frames if frames is None else frames,
                   detections=recording.detections if detections is None else detections,
                   odometry=recording.odometry if odometry is None else odometry)
