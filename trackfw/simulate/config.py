"""The scenario's parameters: the scene, the traffic, the sensors, the run.

Every parameter is declared once, with its unit, its constraint and its default: the
scene and the traffic here, the road beside its model (:class:`~trackfw.simulate.road.RoadConfig`),
each sensor beside its error model (:mod:`trackfw.simulate.sensors`, gathered here in
:class:`SensorsConfig`).
The defaults describe the ``highway`` scenario (car following at 90-100 km/h, the first
scenario of Hajri & Rahal [1]_); an option file in ``conf/scenario/`` states only the
values that differ (``bend.yaml``). All models are frozen and reject unknown fields, so a
typo in a config is an error, not a silently ignored value.

:func:`validate_scenario` turns a plain mapping (from YAML or Hydra) into a
:class:`ScenarioConfig`; a pydantic ``ValidationError`` becomes a
:class:`trackfw.errors.ConfigError` whose message names the dotted field path and the
bad value.

References
----------
.. [1] H. Hajri and M.-C. Rahal, "Real time lidar and radar high-level fusion for
   obstacle detection and tracking with evaluation on a ground truth", 2018.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from pydantic import Field, NonNegativeFloat, PositiveFloat, ValidationError, model_validator

from trackfw.errors import ConfigError
from trackfw.simulate.params import Frozen, PositiveRange
from trackfw.simulate.road import RoadConfig
from trackfw.simulate.sensors import LidarConfig, OdometryConfig, RadarConfig, RtkConfig

__all__ = [
    "EgoConfig",
    "FollowersConfig",
    "OncomingConfig",
    "SameDirectionConfig",
    "ScenarioConfig",
    "SensorsConfig",
    "StaticObjectsConfig",
    "TargetConfig",
    "TrafficConfig",
    "config_error",
    "validate_scenario",
]


# --------------------------------------------------------------------------- scene


class TargetConfig(Frozen):
    """The instrumented target car (``target_id`` 0) that the ego follows.

    The target's speed is a smooth function of the distance along the road: a smooth
    random variation across ``speed_kmh``, braking episodes, and a cap on lateral
    acceleration in curves. The ego drives the same lane ``time_gap_s`` seconds behind
    (it passes every point of the road that much later), so it brakes and accelerates
    where the target did.

    Attributes
    ----------
    speed_kmh : [min, max]
        Speed interval of the target, km/h.
    speed_variation_length_m : float
        Typical wavelength of the smooth speed variation along the road, m.
    brake_events_per_km : float
        Mean number of braking episodes per km (Poisson).
    brake_length_m : float
        Extent (Gaussian standard deviation) of a braking episode along the road, m.
    max_lateral_accel_mps2 : float
        Curve speed cap: speed <= sqrt(max_lateral_accel / |curvature|), m/s^2
        (never below the minimum of ``speed_kmh``).
    time_gap_s : [min, max]
        Interval of the smooth time gap between target and ego, s.
    time_gap_period_s : float
        Typical period of the time-gap variation, s.
    lateral_wander_m : float
        Amplitude of the smooth lateral wander around the lane centre, m.
    lateral_wander_period_s : float
        Typical period of the lateral wander, s.
    reference_offset_m : [x, y]
        The target's reference point (the centre of its box, the ground truth the
        sensors are scored against), from the RTK antenna, in the target's body frame, m
        (``recording.yaml: targets.0.reference_offset_m``).
    size_m : [length, width]
        Size of the box of the target and of every other vehicle, m (the sensors' error
        models use it; static roadside objects are points).
    """

    speed_kmh: PositiveRange = (90.0, 100.0)
    speed_variation_length_m: PositiveFloat = 600.0
    brake_events_per_km: NonNegativeFloat = 1.0
    brake_length_m: PositiveFloat = 60.0
    max_lateral_accel_mps2: PositiveFloat = 4.0
    time_gap_s: PositiveRange = (0.65, 1.4)
    time_gap_period_s: PositiveFloat = 45.0
    lateral_wander_m: NonNegativeFloat = 0.2
    lateral_wander_period_s: PositiveFloat = 12.0
    reference_offset_m: tuple[float, float] = (0.0, 0.0)
    size_m: tuple[NonNegativeFloat, NonNegativeFloat] = (4.5, 1.8)

    @model_validator(mode="after")
    def _gap_rate(self) -> TargetConfig:
        # The gap varies as a sum of sinusoids with periods >= 0.6 * time_gap_period_s;
        # its rate must stay well below 1 or the ego would stop or reverse.
        rate = 0.5 * (self.time_gap_s[1] - self.time_gap_s[0]) * 6.283 / (
            0.6 * self.time_gap_period_s)
        if rate >= 0.5:
            raise ValueError(
                f"time_gap_period_s={self.time_gap_period_s} is too short for time_gap_s="
                f"{list(self.time_gap_s)}: the gap would change by {rate:.2f} s per s "
                f"(at most 0.5 allowed)")
        return self


class EgoConfig(Frozen):
    """The ego vehicle.

    Attributes
    ----------
    lateral_wander_m : float
        Amplitude of the smooth lateral wander around the lane centre, m.
    lateral_wander_period_s : float
        Typical period of the lateral wander, s.
    rtk_antenna_m : [x, y]
        RTK antenna position in the ego frame, m (``recording.yaml: ego.rtk_antenna_m``).
        The sensors sit at the ego reference point (the ego frame's origin).
    """

    lateral_wander_m: NonNegativeFloat = 0.1
    lateral_wander_period_s: PositiveFloat = 15.0
    rtk_antenna_m: tuple[float, float] = (0.0, 0.0)


class OncomingConfig(Frozen):
    """Cars driving the other way, each at a constant speed.

    Attributes
    ----------
    per_min : float
        Number of oncoming cars passing the ego per minute of drive (rounded).
    lane_offsets_m : list of float
        Lateral offsets of the oncoming lanes from the ego lane centre, m (left > 0).
    speed_kmh : [min, max]
        Speed interval, km/h.
    """

    per_min: NonNegativeFloat = 6.0
    lane_offsets_m: tuple[float, ...] = (8.75, 12.25)
    speed_kmh: PositiveRange = (90.0, 120.0)


class SameDirectionConfig(Frozen):
    """Cars in the other lanes of the ego's direction, each at a constant speed.

    Cars in a lane left of the ego (offset > 0) are faster than the ego and overtake it;
    cars in a lane to the right are slower and are overtaken.

    Attributes
    ----------
    per_min : float
        Number of cars passing (or passed by) the ego per minute (rounded).
    lane_offsets_m : list of float
        Lateral offsets of those lanes from the ego lane centre, m (left > 0).
    speed_delta_kmh : [min, max]
        Interval of the speed difference to the ego, km/h.
    """

    per_min: NonNegativeFloat = 3.0
    lane_offsets_m: tuple[float, ...] = (-3.5, 3.5)
    speed_delta_kmh: PositiveRange = (8.0, 25.0)


class FollowersConfig(Frozen):
    """Cars following the ego in its lane, each at a smooth time gap behind the previous.

    Attributes
    ----------
    count : int
        Number of followers.
    time_gap_s : [min, max]
        Interval of each follower's time gap to the car ahead of it, s.
    time_gap_period_s : float
        Typical period of the time-gap variation, s.
    """

    count: int = Field(default=1, ge=0, le=20)
    time_gap_s: PositiveRange = (1.2, 2.5)
    time_gap_period_s: PositiveFloat = 50.0


class StaticObjectsConfig(Frozen):
    """Static roadside objects: guard-rail posts, sign posts, parked cars.

    Each is a point at a lateral offset from the ego lane centre; they are detected
    like any other object (their ``relative_rate`` velocity is the ego's own motion).

    Attributes
    ----------
    spacing_m : float
        Mean spacing along the road, per lateral offset, m.
    lateral_offsets_m : list of float
        Lateral offsets of the rows of objects, m (left > 0).
    jitter_m : float
        Standard deviation of the random perturbation of each object's position
        (along and across the road), m.
    """

    spacing_m: PositiveFloat = 30.0
    lateral_offsets_m: tuple[float, ...] = (-6.0, 5.25)
    jitter_m: NonNegativeFloat = 0.5


class TrafficConfig(Frozen):
    """Other road users and roadside objects (no RTK; only the target has ground truth)."""

    oncoming: OncomingConfig = OncomingConfig()
    same_direction: SameDirectionConfig = SameDirectionConfig()
    followers: FollowersConfig = FollowersConfig()
    statics: StaticObjectsConfig = StaticObjectsConfig()


# --------------------------------------------------------------------------- sensors


class SensorsConfig(Frozen):
    """All simulated sensors."""

    lidar: LidarConfig = LidarConfig()
    radar: RadarConfig = RadarConfig()
    rtk: RtkConfig = RtkConfig()
    odometry: OdometryConfig = OdometryConfig()

    @model_validator(mode="after")
    def _one_object_sensor(self) -> SensorsConfig:
        if not (self.lidar.enabled or self.radar.enabled):
            raise ValueError("at least one of lidar and radar must be enabled")
        return self


# --------------------------------------------------------------------------- scenario


class ScenarioConfig(Frozen):
    """A complete scenario: road, vehicles, traffic, sensors, repetitions.

    Attributes
    ----------
    name : str
        Scenario name; repetition ``i`` is the recording ``f"{name}-{i:02d}"``.
    description : str
        Free text, copied to ``recording.yaml``.
    repetitions : int
        Number of repetitions (recordings), each on the same road with its own speed
        profile, gaps, traffic and sensor noise.
    duration_s : float
        Duration of each repetition, s.
    """

    name: str = Field(default="scenario", pattern=r"^[A-Za-z0-9_.-]+$", max_length=64)
    description: str = ""
    repetitions: int = Field(default=7, ge=1, le=1000)
    duration_s: float = Field(default=55.0, gt=0.0, le=3600.0)
    road: RoadConfig = RoadConfig()
    target: TargetConfig = TargetConfig()
    ego: EgoConfig = EgoConfig()
    traffic: TrafficConfig = TrafficConfig()
    sensors: SensorsConfig = SensorsConfig()

    @model_validator(mode="after")
    def _consistent(self) -> ScenarioConfig:
        sc = self.sensors
        starts = {"sensors.odometry.start_offset_s": sc.odometry.start_offset_s}
        for key, sensor in (("lidar", sc.lidar), ("radar", sc.radar)):
            if sensor.enabled:
                starts[f"sensors.{key}.start_offset_s"] = sensor.start_offset_s
        key = max(starts, key=lambda k: starts[k])
        if self.duration_s <= starts[key]:
            raise ValueError(f"duration_s ({self.duration_s}) must exceed every sensor's start "
                             f"offset (largest: {key} = {starts[key]})")
        r_min = self.road.curve_radius_m[0]
        offsets = (self.traffic.oncoming.lane_offsets_m
                   + self.traffic.same_direction.lane_offsets_m
                   + self.traffic.statics.lateral_offsets_m)
        for d in offsets:
            if abs(d) >= 0.8 * r_min:
                raise ValueError(f"lateral offset {d} m is too large for the minimum curve "
                                 f"radius {r_min} m (at most 0.8 * radius)")
        sd = self.traffic.same_direction
        if sd.per_min > 0 and sd.lane_offsets_m:
            slowest = self.target.speed_kmh[0] * 0.8 - sd.speed_delta_kmh[1]
            if any(d < 0 for d in sd.lane_offsets_m) and slowest <= 5.0:
                raise ValueError(
                    f"traffic.same_direction.speed_delta_kmh max ({sd.speed_delta_kmh[1]}) is "
                    f"too large for target.speed_kmh min ({self.target.speed_kmh[0]}): slower "
                    f"cars would stop")
        if sd.per_min > 0 and not sd.lane_offsets_m:
            raise ValueError("traffic.same_direction.per_min > 0 needs lane_offsets_m")
        if self.traffic.oncoming.per_min > 0 and not self.traffic.oncoming.lane_offsets_m:
            raise ValueError("traffic.oncoming.per_min > 0 needs lane_offsets_m")
        return self


# --------------------------------------------------------------------------- validation


def _format_loc(prefix: str, loc: tuple[int | str, ...]) -> str:
    path = prefix
    for part in loc:
        if isinstance(part, int):
            path += f"[{part}]"
        else:
            path = f"{path}.{part}" if path else str(part)
    return path or "<root>"


def config_error(err: ValidationError, prefix: str = "scenario") -> ConfigError:
    """Convert a pydantic ``ValidationError`` into a :class:`~trackfw.errors.ConfigError`.

    Parameters
    ----------
    err : pydantic.ValidationError
        The validation error.
    prefix : str
        Dotted path of the validated model in the user's config (``"scenario"``).

    Returns
    -------
    ConfigError
        One-line message ``"<path>: <problem> (got <value>)"`` per error, joined by
        ``"; "``, e.g. ``"scenario.sensors.radar.rate_hz: Input should be greater than 0
        (got -1)"``.
    """
    parts = []
    for e in err.errors():
        loc = tuple(p for p in e["loc"] if not (isinstance(p, str) and p.startswith("function-")))
        msg = str(e["msg"]).removeprefix("Value error, ")
        part = f"{_format_loc(prefix, loc)}: {msg}"
        if (e["type"] != "missing" and "input" in e and not isinstance(e["input"], dict)
                and "got" not in msg):
            part += f" (got {e['input']!r})"
        parts.append(part)
    return ConfigError("; ".join(parts))


def validate_scenario(data: Mapping[str, Any] | ScenarioConfig,
                      prefix: str = "scenario") -> ScenarioConfig:
    """Validate a scenario mapping (from YAML, Hydra or code) into a :class:`ScenarioConfig`.

    Parameters
    ----------
    data : mapping or ScenarioConfig
        Values that differ from the defaults; nested mappings for nested models.
    prefix : str
        Dotted path of the scenario in the user's config, used in error messages.

    Returns
    -------
    ScenarioConfig

    Raises
    ------
    ConfigError
        A field is unknown, of the wrong type or out of range; the message names the
        field path and the value.
    """
    if isinstance(data, ScenarioConfig):
        return data
    if not isinstance(data, Mapping):
        raise ConfigError(f"{prefix}: expected a mapping of scenario fields, got {data!r}")
    try:
        return ScenarioConfig.model_validate(dict(data))
    except ValidationError as err:
        raise config_error(err, prefix) from None
