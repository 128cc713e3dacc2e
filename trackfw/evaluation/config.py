"""Configuration of the evaluation against ground truth."""

from __future__ import annotations

from pydantic import BaseModel, ConfigDict, Field

from trackfw.evaluation.mot.config import MotConfig

__all__ = ["EvaluationConfig"]


class EvaluationConfig(BaseModel):
    """Parameters of the target-selection rule (:func:`trackfw.evaluation.match_target`).

    Parameters
    ----------
    gate_m : float, default 4.0
        Largest distance between the ground-truth position and the object taken as the
        target, m. Must be > 0.
    static_speed_mps : float, default 1.5
        Objects whose over-ground speed is below this are static and never taken as the
        target, m/s. Must be >= 0 (0 keeps every object).
    mot : MotConfig
        Matching and counting rules of the multi-object metrics (``evaluation.mot``).
    """

    model_config = ConfigDict(frozen=True, extra="forbid")

    gate_m: float = Field(default=4.0, gt=0, description="target gate around the ground truth, m")
    static_speed_mps: float = Field(
        default=1.5, ge=0, description="over-ground speed under which an object is static, m/s"
    )
    mot: MotConfig = Field(default_factory=MotConfig,
                           description="multi-object matching and counting rules")
