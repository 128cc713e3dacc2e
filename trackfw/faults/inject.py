"""Faults from configuration (``trackfw-run +faults=NAME``, ``conf/faults/``) and
their injection into a run.

::

    from trackfw.faults import ArrivalDelay, SensorBlackout, inject
    plan = [SensorBlackout(sensor="radar", start_s=20.0, duration_s=10.0),
            ArrivalDelay(latency_s=0.2, fraction=0.2)]
    recordings, transport = inject(recordings, plan, seed=0)
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from typing import Any

import numpy as np

from trackfw.errors import ConfigError
from trackfw.faults.base import RecordingFault, TransportFault, check_sensor
from trackfw.frames import SensorFrame
from trackfw.recording import Recording

__all__ = ["Transport", "from_config", "inject"]

#: The transport faults of a run as one function: frames sent -> frames as they arrive.
Transport = Callable[[list[SensorFrame]], list[SensorFrame]]


def from_config(spec: Any) -> dict[str, RecordingFault | TransportFault]:
    """Build the faults of a config node ``{NAME: {_target_: ..., field: value}}`` (what
    ``+faults=NAME`` composes from ``conf/faults/NAME.yaml``).

    Raises
    ------
    ConfigError
        Naming ``faults.NAME`` and its bad field, or a class that is not a fault.
    """
    from trackfw.builder import build

    if not isinstance(spec, Mapping):
        raise ConfigError(f"faults: expected a mapping of name -> fault, got {spec!r}")
    plan: dict[str, RecordingFault | TransportFault] = {}
    for key, item in spec.items():
        name = str(key)
        if not isinstance(item, Mapping) or "_target_" not in item:
            raise ConfigError(f"faults.{name}: expected a mapping with a _target_ (a class "
                              f"of trackfw.faults, e.g. trackfw.faults.SensorBlackout), "
                              f"got {item!r}")
        fault = build(dict(item), f"faults.{name}")
        if not isinstance(fault, RecordingFault | TransportFault):
            raise ConfigError(f"faults.{name}._target_: {item['_target_']} is not a "
                              "trackfw.faults.RecordingFault or TransportFault")
        plan[name] = fault
    return plan


def inject(recordings: Sequence[Recording],
           faults: Mapping[str, RecordingFault | TransportFault]
           | Sequence[RecordingFault | TransportFault], seed: int
           ) -> tuple[list[Recording], Transport | None]:
    """Apply ``faults`` (a list, or a mapping name -> fault as in ``conf/faults/``) to
    every recording, in the order given.

    Recording faults are applied here; transport faults are returned as one function
    ``frames -> frames`` (``None`` when there is none) for the pipeline to apply to
    each run's frames (:func:`trackfw.pipeline.track_and_score`). Every draw comes from
    ``numpy.random.SeedSequence(seed)`` (one generator for the recording faults, one
    for the transport, in run order).

    Raises
    ------
    ConfigError
        On a fault that is neither kind, or one that does not fit a recording (an
        unknown sensor, a gap that removes all odometry, ...), naming it
        (``faults.NAME`` or ``faults[i]``).
    """
    named = (list(faults.items()) if isinstance(faults, Mapping)
             else [(f"[{i}]", f) for i, f in enumerate(faults)])
    rec_rng, transport_rng = (np.random.default_rng(s)
                              for s in np.random.SeedSequence(seed).spawn(2))
    recording_faults, transport_faults = [], []
    for name, f in named:
        where = f"faults.{name}" if not name.startswith("[") else f"faults{name}"
        if isinstance(f, RecordingFault):
            recording_faults.append((where, f))
        elif isinstance(f, TransportFault):
            transport_faults.append((where, f))
        else:
            raise ConfigError(f"{where}: {f!r} is neither a RecordingFault nor a "
                              "TransportFault (trackfw.faults)")
    out = []
    for rec in recordings:
        for where, tf in transport_faults:
            sensor = getattr(tf, "sensor", None)
            if sensor is not None:
                check_sensor(rec, sensor, where)
        for where, rf in recording_faults:
            try:
                rec = rf.apply(rec, rec_rng)
            except ConfigError as err:
                raise ConfigError(f"{where}: {err}") from None
        out.append(rec)
    if not transport_faults:
        return out, None

    def transport(frames: list[SensorFrame]) -> list[SensorFrame]:
        for _, tf in transport_faults:
            frames = tf.apply(frames, transport_rng)
        return frames

    return out, transport
