"""Configuration of the multi-object evaluation (``evaluation.mot``)."""

from __future__ import annotations

from pydantic import BaseModel, ConfigDict, Field

__all__ = ["MotConfig"]


class MotConfig(BaseModel):
    """Matching and counting rules of the multi-object metrics (docs/evaluation.md).

    Parameters
    ----------
    max_distance_m : float, default 2.0
        Largest centre distance, in the ego plane, at which a track may be matched to a
        ground-truth object, m. CLEAR MOT and IDF1 match at ``d <= max_distance_m``;
        HOTA's similarity is ``max(0, 1 - d / max_distance_m)``.
    max_gt_gap_s : float, default 1.0
        An object is scored at a frame only where its RTK track has a sample at or before
        and one at or after the frame time, at most this far apart, s (a longer gap is not
        bridged).
    moving_only : bool, default False
        Score only objects whose RTK over-ground speed at the frame is at least
        ``static_speed_mps``; tracks on the others are ignored, not false.
    static_speed_mps : float, default 1.5
        Over-ground speed under which an object is static (for ``moving_only``), m/s.
    gospa_c_m : float, default 2.0
        GOSPA cut-off distance ``c``, m (``p = gospa_p``, ``alpha = 2``).
    gospa_p : float, default 2.0
        GOSPA exponent ``p >= 1``.
    reentry_s : float, default 1.0
        An identity switch that follows at least this long without the object being
        scored (it left every sensor's coverage) counts as a re-entry
        (``idsw_reentry``); the others are ``idsw_in_view``, s.
    """

    model_config = ConfigDict(frozen=True, extra="forbid")

    max_distance_m: float = Field(default=2.0, gt=0, description="matching distance, m")
    max_gt_gap_s: float = Field(default=1.0, gt=0, description="longest RTK gap scored, s")
    moving_only: bool = Field(default=False, description="score only moving objects")
    static_speed_mps: float = Field(default=1.5, ge=0,
                                    description="over-ground speed under which static, m/s")
    gospa_c_m: float = Field(default=2.0, gt=0, description="GOSPA cut-off c, m")
    gospa_p: float = Field(default=2.0, ge=1, description="GOSPA exponent p")
    reentry_s: float = Field(default=1.0, gt=0,
                             description="unscored time before a switch that makes it a "
                                         "re-entry, s")
