"""Sensor models. Base: :class:`SensorModel`; verbs: ``measure`` (state to measurement)
and ``initiate`` (measurement to state, for new tracks). Their correlated errors
(``SensorModel.error``): :class:`SensorError`, verb ``transition``
(:mod:`trackfw.sensors.errors`)."""

from trackfw.sensors.base import SENSOR_STATE, MeasurementPrediction, SensorModel
from trackfw.sensors.errors import GaussMarkovError, RandomWalkBias, SensorError
from trackfw.sensors.linear import LinearSensor, selection_matrix
from trackfw.sensors.polar import PolarRadar, polar_jacobian, polar_measurement

__all__ = ["SENSOR_STATE", "MeasurementPrediction", "SensorModel", "LinearSensor",
           "selection_matrix", "PolarRadar", "polar_measurement", "polar_jacobian",
           "SensorError", "GaussMarkovError", "RandomWalkBias"]
