"""Sensor models of the simulator: one module per sensor, its parameters beside its errors.

Each module holds a sensor's configuration (a frozen pydantic model, the node
``scenario.sensors.NAME``) and its error model: a class holding that configuration
with one verb, ``measure``, that takes the true states and an explicit
``numpy.random.Generator`` and returns what the sensor reports:

- :mod:`~trackfw.simulate.sensors.lidar` -- :class:`LidarConfig`, :class:`LidarModel`:
  the fused 360-degree lidar object list;
- :mod:`~trackfw.simulate.sensors.radar` -- :class:`RadarConfig`, :class:`RadarModel`:
  the front radar;
- :mod:`~trackfw.simulate.sensors.rtk` -- :class:`RtkConfig`, :class:`RtkModel`: RTK
  receivers (ego and target);
- :mod:`~trackfw.simulate.sensors.odometry` -- :class:`OdometryConfig`,
  :class:`OdometryModel`: CAN speed and yaw rate.

The two object-list sensors share :mod:`~trackfw.simulate.sensors.base`
(:class:`ObjectSensorConfig`, :class:`ObjectSensorModel`: frame times and their
latency, field of view, random and burst misses, clutter) and the random processes of
:mod:`~trackfw.simulate.sensors.processes` (slow wander, dropout bursts), which run
over a whole run, so they do not depend on how the run is computed.

Detections are objects in the ego frame (x forward, y left), velocities in the
``relative_rate`` convention of the recording format: the time derivative of the
ego-frame position, ``v_rr = R(-psi)(v_T - v_E) + omega (y, -x)``.
"""

from trackfw.simulate.sensors.base import (
    CLUTTER_ID,
    GHOST_ID,
    Detections,
    FrameTruth,
    ObjectSensorConfig,
    ObjectSensorModel,
    frame_times,
    measurement_times,
)
from trackfw.simulate.sensors.lidar import LidarConfig, LidarModel
from trackfw.simulate.sensors.odometry import OdometryConfig, OdometryModel
from trackfw.simulate.sensors.processes import burst_dropouts, slow_noise
from trackfw.simulate.sensors.radar import RadarConfig, RadarModel
from trackfw.simulate.sensors.rtk import RtkConfig, RtkModel, RtkSamples

__all__ = [
    "CLUTTER_ID",
    "GHOST_ID",
    "Detections",
    "FrameTruth",
    "LidarConfig",
    "LidarModel",
    "ObjectSensorConfig",
    "ObjectSensorModel",
    "OdometryConfig",
    "OdometryModel",
    "RadarConfig",
    "RadarModel",
    "RtkConfig",
    "RtkModel",
    "RtkSamples",
    "burst_dropouts",
    "frame_times",
    "measurement_times",
    "slow_noise",
]
