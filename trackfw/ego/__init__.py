"""Ego-motion compensation. Base: :class:`EgoCompensation`; verb: ``compensate``."""

from trackfw.ego.base import EgoCompensation
from trackfw.ego.exact import ExactEgoCompensation, arc_displacement
from trackfw.ego.none import NoEgoCompensation
from trackfw.ego.paper import PaperEgoCompensation

__all__ = ["EgoCompensation", "PaperEgoCompensation", "ExactEgoCompensation", "NoEgoCompensation",
           "arc_displacement"]
