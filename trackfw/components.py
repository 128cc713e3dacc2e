"""The base of every pluggable component.

A component holds configuration only: a frozen pydantic model with ``extra="forbid"``
whose fields are validated once, when it is built. Run-time state (the track table,
the last frame time) is passed in and out of the component's one verb, never stored
on it. Derived constant arrays may be cached with :func:`functools.cached_property`;
per-frame constants that depend on run-time values (the ego map of a time step and
odometry, the tracker's sensor map) are cached by value in module-level
:func:`functools.lru_cache` functions and returned read only
(``flags.writeable = False``), so that a cycle does not rebuild them.

Families (one base class and one verb each):

==================  =========================================  ===================
family              base class                                 verb
==================  =========================================  ===================
motion models       :class:`trackfw.motion.MotionModel`        ``predict``
ego compensation    :class:`trackfw.ego.EgoCompensation`       ``compensate``
sensor models       :class:`trackfw.sensors.SensorModel`       ``measure`` / ``initiate``
association cost    :class:`trackfw.association.Cost`          ``cost``
gating              :class:`trackfw.gating.Gate`               ``admit``
association         :class:`trackfw.association.Associator`    ``associate``
track management    :class:`trackfw.management.TrackManager`   ``manage``
==================  =========================================  ===================
"""

from __future__ import annotations

from pydantic import BaseModel, ConfigDict


class Component(BaseModel):
    """Frozen, validated configuration of one pipeline stage."""

    model_config = ConfigDict(frozen=True, extra="forbid", arbitrary_types_allowed=True)
