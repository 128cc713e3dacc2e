"""Motion models. Base: :class:`MotionModel`; its cycle over a track table:
``initial_tracks``, ``predict_tracks``, ``correct_tracks`` (single-model default in the
base, the IMM's own in :mod:`trackfw.motion.imm`)."""

from trackfw.motion.augmented import ErrorAugmented
from trackfw.motion.base import (
    Compensate,
    Measure,
    MotionModel,
    PredictedMeasurement,
    white_noise_block,
)
from trackfw.motion.ca import ConstantAcceleration
from trackfw.motion.ct import ConstantTurn
from trackfw.motion.cv import ConstantVelocity
from trackfw.motion.imm import InteractingMultipleModel
from trackfw.motion.stationary import Stationary

__all__ = ["Compensate", "Measure", "MotionModel", "PredictedMeasurement", "ConstantVelocity",
           "ConstantAcceleration", "ConstantTurn", "Stationary", "InteractingMultipleModel",
           "white_noise_block", "ErrorAugmented"]
