"""Fault injection: what a faulty sensor, CAN bus or network does to a drive.

Used by ``trackfw-run +faults=NAME`` (``conf/faults/``) and by the reliability
experiment; the main path (load, sequence, track, score) does not import it. Two
families, one verb each, one class per fault:

- **recording faults** (:class:`RecordingFault`, ``apply(recording, rng) ->
  Recording``): :class:`SensorBlackout`, :class:`OdometryGap`, :class:`ClockOffset`,
  :class:`ClutterBurst`;
- **transport faults** (:class:`TransportFault`, ``apply(frames, rng) -> frames``,
  between the sensors and the tracker): :class:`DuplicateFrames`,
  :class:`ArrivalDelay` (out-of-sequence measurements, handled by
  :func:`trackfw.sequencing.sequence_frames`).

:func:`inject` applies a plan of them to a run's recordings and returns the transport
for :func:`trackfw.pipeline.track_and_score`; :func:`from_config` builds the plan from
``faults.NAME`` config nodes::

    from trackfw.faults import ArrivalDelay, SensorBlackout, inject
    plan = [SensorBlackout(sensor="radar", start_s=20.0, duration_s=10.0),
            ArrivalDelay(latency_s=0.2, fraction=0.2)]
    recordings, transport = inject(recordings, plan, seed=0)

Every random fault draws from the explicit :class:`numpy.random.Generator` it is given.
"""

from trackfw.faults.base import RecordingFault, TransportFault
from trackfw.faults.inject import Transport, from_config, inject
from trackfw.faults.recording import ClockOffset, ClutterBurst, OdometryGap, SensorBlackout
from trackfw.faults.transport import ArrivalDelay, DuplicateFrames

__all__ = [
    "ArrivalDelay",
    "ClockOffset",
    "ClutterBurst",
    "DuplicateFrames",
    "OdometryGap",
    "RecordingFault",
    "SensorBlackout",
    "Transport",
    "TransportFault",
    "from_config",
    "inject",
]
