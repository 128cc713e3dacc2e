"""Transport faults: what happens to the frames between the sensors and the tracker.

Each is a :class:`~trackfw.faults.base.TransportFault`: ``apply(frames, rng)`` returns
the order in which the frames reach the tracker. The pipeline's out-of-sequence policy
(:func:`trackfw.sequencing.sequence_frames`, ``data.oosm``) is what defends the tracker
against them.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from pydantic import Field

from trackfw.faults.base import TransportFault
from trackfw.frames import SensorFrame

__all__ = ["ArrivalDelay", "DuplicateFrames"]


def _selected(frames: Sequence[SensorFrame], fraction: float, rng: np.random.Generator,
              sensor: str | None) -> np.ndarray:
    eligible = np.array([sensor is None or f.sensor == sensor for f in frames], dtype=bool)
    return eligible & (rng.random(len(frames)) < fraction)


class DuplicateFrames(TransportFault):
    """A random ``fraction`` of the frames delivered twice (a repeated transmission).

    The copy (the same frame: same sensor, counter, time and objects) comes right after
    the original; follow with :class:`ArrivalDelay` to delay copies as well. ``apply``
    returns ``len(frames) + number duplicated`` frames.

    Parameters
    ----------
    fraction : float
        Probability, in [0, 1], that a frame is duplicated (independently per frame).
    sensor : str, optional
        Only frames of this sensor are duplicated; all sensors when None.
    """

    fraction: float = Field(ge=0.0, le=1.0)
    sensor: str | None = None

    def apply(self, frames: Sequence[SensorFrame],
              rng: np.random.Generator) -> list[SensorFrame]:
        dup = _selected(frames, self.fraction, rng, self.sensor)
        out: list[SensorFrame] = []
        for f, twice in zip(frames, dup, strict=True):
            out.append(f)
            if twice:
                out.append(f)
        return out


class ArrivalDelay(TransportFault):
    """Some frames delayed in transit past later ones: out-of-sequence measurements.

    A selected frame (probability ``fraction``, of ``sensor`` only if given) arrives at
    ``t + d`` with ``d`` uniform in ``[0, latency_s]``; the others at ``t``. ``apply``
    returns the same frames (given in time order, :func:`trackfw.recording.iter_frames`)
    sorted by arrival time (stable: ties keep the input order), so a delayed frame comes
    after frames time-stamped later than itself, for ``data.oosm`` to handle.

    Parameters
    ----------
    latency_s : float
        Largest transport delay, s, >= 0.
    fraction : float, default 1.0
        Probability, in [0, 1], that a frame is delayed.
    sensor : str, optional
        Only frames of this sensor are delayed; all sensors when None.
    """

    latency_s: float = Field(ge=0.0, allow_inf_nan=False)
    fraction: float = Field(default=1.0, ge=0.0, le=1.0)
    sensor: str | None = None

    def apply(self, frames: Sequence[SensorFrame],
              rng: np.random.Generator) -> list[SensorFrame]:
        late = _selected(frames, self.fraction, rng, self.sensor)
        delay = np.where(late, rng.uniform(0.0, self.latency_s, len(frames)), 0.0)
        arrival = np.array([f.t for f in frames], dtype=np.float64) + delay
        return [frames[i] for i in np.argsort(arrival, kind="stable")]
