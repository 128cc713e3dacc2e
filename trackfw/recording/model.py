"""In-memory form of a recording (the format of docs/recording.md, version 1).

The loader (:func:`trackfw.recording.load_recording`) builds a :class:`Recording`
after validating every table; the writer writes one back. Tables stay pandas
DataFrames here (the edge of the system); the tracker consumes
:class:`trackfw.frames.SensorFrame` arrays produced by
:func:`trackfw.recording.iter_frames`.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Literal

import pandas as pd
from pydantic import BaseModel, ConfigDict, Field, model_validator

from trackfw.geometry import CARTESIAN_COLUMNS, POLAR_COLUMNS

MEASUREMENT_COLUMNS = CARTESIAN_COLUMNS + POLAR_COLUMNS

VelocityConvention = Literal["relative_rate", "relative", "over_ground"]


class SensorInfo(BaseModel):
    """One entry of ``recording.yaml: sensors``."""

    model_config = ConfigDict(frozen=True, extra="allow")

    kind: Literal["lidar", "radar", "camera", "other"]
    rate_hz: float = Field(gt=0)
    fov_deg: tuple[float, float]
    max_range_m: float = Field(gt=0)
    measures: tuple[str, ...] = CARTESIAN_COLUMNS
    velocity: VelocityConvention = "relative_rate"

    @model_validator(mode="after")
    def _check(self) -> SensorInfo:
        lo, hi = self.fov_deg
        if not (-360.0 <= lo < hi <= 360.0) or hi - lo > 360.0:
            raise ValueError(f"fov_deg must be [lo, hi] with lo < hi spanning at most 360, "
                             f"got {list(self.fov_deg)}")
        m = tuple(self.measures)
        if not m:
            raise ValueError("measures must not be empty")
        if not (set(m) <= set(CARTESIAN_COLUMNS) or set(m) <= set(POLAR_COLUMNS)):
            raise ValueError(f"measures must be a subset of {list(CARTESIAN_COLUMNS)} or of "
                             f"{list(POLAR_COLUMNS)}, got {list(m)}")
        if len(set(m)) != len(m):
            raise ValueError(f"measures has a repeated column: {list(m)}")
        return self


class TargetInfo(BaseModel):
    """One entry of ``recording.yaml: targets``."""

    model_config = ConfigDict(frozen=True, extra="allow")

    reference_offset_m: tuple[float, float] = (0.0, 0.0)


@dataclass
class Recording:
    """One drive: metadata plus the five tables of the format.

    Tables have at least the required columns of the spec, sorted by ``t`` as stored
    (validated non-decreasing). ``target_rtk`` is None when the recording has no ground
    truth; its ``target_id`` column is always present (filled with 0 when absent).
    """

    name: str
    sensors: dict[str, SensorInfo]
    ego_rtk: pd.DataFrame
    odometry: pd.DataFrame
    detections: pd.DataFrame
    frames: pd.DataFrame
    target_rtk: pd.DataFrame | None = None
    description: str = ""
    rtk_antenna_m: tuple[float, float] = (0.0, 0.0)
    targets: dict[int, TargetInfo] = field(default_factory=dict)
    path: Path | None = None
    extra_metadata: dict[str, object] = field(default_factory=dict)

    @property
    def has_ground_truth(self) -> bool:
        return self.target_rtk is not None and len(self.target_rtk) > 0

    @property
    def duration_s(self) -> float:
        return float(self.frames["t"].max() - self.frames["t"].min()) if len(self.frames) else 0.0
