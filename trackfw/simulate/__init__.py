"""Scenario simulator: the paper's car-following drives, as recordings.

::

    from trackfw.simulate import load_scenario, simulate, simulate_to_dir
    recordings = simulate(load_scenario("highway", {"repetitions": 2}), seed=0)
    paths = simulate_to_dir("bend", seed=1, out="drives/")

A scenario (:class:`ScenarioConfig`) describes the road (a curvature profile), the
target car and its speed profile, the ego following it at a time gap, other traffic and
static roadside objects, and the sensors (lidar, radar, RTK, CAN odometry), each with
its parameters beside its error model (:mod:`trackfw.simulate.sensors`: one module per
sensor). See ``docs/simulator.md``.
"""

from trackfw.simulate.config import (
    EgoConfig,
    FollowersConfig,
    OncomingConfig,
    SameDirectionConfig,
    ScenarioConfig,
    SensorsConfig,
    StaticObjectsConfig,
    TargetConfig,
    TrafficConfig,
    config_error,
    validate_scenario,
)
from trackfw.simulate.core import (
    SCENARIO_DIR,
    load_scenario,
    scenario_from_config,
    scenario_names,
    simulate,
    simulate_to_dir,
)
from trackfw.simulate.road import RoadConfig
from trackfw.simulate.sensors import (
    LidarConfig,
    LidarModel,
    OdometryConfig,
    OdometryModel,
    RadarConfig,
    RadarModel,
    RtkConfig,
    RtkModel,
)

__all__ = [
    "SCENARIO_DIR",
    "EgoConfig",
    "FollowersConfig",
    "LidarConfig",
    "LidarModel",
    "OdometryConfig",
    "OdometryModel",
    "OncomingConfig",
    "RadarConfig",
    "RadarModel",
    "RoadConfig",
    "RtkConfig",
    "RtkModel",
    "SameDirectionConfig",
    "ScenarioConfig",
    "SensorsConfig",
    "StaticObjectsConfig",
    "TargetConfig",
    "TrafficConfig",
    "config_error",
    "load_scenario",
    "scenario_from_config",
    "scenario_names",
    "simulate",
    "simulate_to_dir",
    "validate_scenario",
]
