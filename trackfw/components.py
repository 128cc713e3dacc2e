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
sensor errors       :class:`trackfw.sensors.SensorError`       ``transition``
association cost    :class:`trackfw.association.Cost`          ``cost``
gating              :class:`trackfw.gating.Gate`               ``admit``
association         :class:`trackfw.association.Associator`    ``associate``
track management    :class:`trackfw.management.TrackManager`   ``manage``
==================  =========================================  ===================
"""

from __future__ import annotations

from functools import cached_property
from typing import Any

from pydantic import BaseModel, ConfigDict


class Component(BaseModel):
    """Frozen, validated configuration of one pipeline stage."""

    model_config = ConfigDict(frozen=True, extra="forbid", arbitrary_types_allowed=True)

    def model_copy(self, *, update: Any = None, deep: bool = False) -> Any:
        """pydantic's copy (``update`` is not validated), without the values cached from
        the fields (:func:`functools.cached_property`): the copy derives them again from
        its own fields, so a copy with another ``sensors`` or ``models`` never sees the
        original's."""
        copied = super().model_copy(update=update, deep=deep)
        for klass in type(self).__mro__:
            for name, attr in vars(klass).items():
                if isinstance(attr, cached_property):
                    copied.__dict__.pop(name, None)
        return copied

    def fields(self) -> dict[str, Any]:
        """The configured fields by name (no cached values): what ``model_validate``
        takes to build a changed copy."""
        return {name: getattr(self, name) for name in type(self).model_fields}

