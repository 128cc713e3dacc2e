"""Parameter types shared by the simulator's configuration models.

The frozen base of every configuration model (unknown fields are an error) and the
constrained types the scenario and the sensors declare their fields with.
"""

from __future__ import annotations

from typing import Annotated

from pydantic import AfterValidator, BaseModel, ConfigDict, Field, NonNegativeFloat, PositiveFloat

__all__ = [
    "FieldOfView",
    "Fraction",
    "Frozen",
    "NonNegativeRange",
    "PositiveRange",
    "Probability",
]


def _ordered(pair: tuple[float, float]) -> tuple[float, float]:
    if pair[0] > pair[1]:
        raise ValueError(f"must be [min, max] with min <= max, got {list(pair)}")
    return pair


#: A ``[min, max]`` interval of positive values.
PositiveRange = Annotated[tuple[PositiveFloat, PositiveFloat], AfterValidator(_ordered)]
#: A ``[min, max]`` interval of non-negative values.
NonNegativeRange = Annotated[tuple[NonNegativeFloat, NonNegativeFloat], AfterValidator(_ordered)]
#: A probability.
Probability = Annotated[float, Field(ge=0.0, le=1.0)]


class Frozen(BaseModel):
    """Base of the configuration models: frozen, unknown fields refused."""

    model_config = ConfigDict(frozen=True, extra="forbid")


def _check_fov(fov: tuple[float, float]) -> tuple[float, float]:
    lo, hi = fov
    if not (-360.0 <= lo < hi <= 360.0) or hi - lo > 360.0:
        raise ValueError(f"must be [lo, hi] degrees with -360 <= lo < hi <= 360 spanning at "
                         f"most 360, got {list(fov)}")
    return fov


FieldOfView = Annotated[tuple[float, float], AfterValidator(_check_fov)]


#: A fraction of a length, in [0, 1].
Fraction = Annotated[float, Field(ge=0.0, le=1.0)]
