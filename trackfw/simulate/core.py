"""The simulator: a scenario config and a seed in, one :class:`Recording` per repetition out.

Randomness: every draw comes from generators derived from ``SeedSequence(seed)``:
child 0 draws the road and child 1 the static roadside objects (shared by all
repetitions: the same portion of road is driven each time); child ``2 + i`` is
repetition ``i``, itself split into one stream per component (target, ego gap,
traffic, each sensor), so that changing one sensor's parameters leaves every other
draw unchanged. The same seed and config give identical recordings.
"""

from __future__ import annotations

import logging
import os
from collections.abc import Mapping
from dataclasses import dataclass, fields
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
import yaml
from numpy.typing import NDArray

from trackfw.errors import ConfigError
from trackfw.recording.model import Recording, SensorInfo, TargetInfo
from trackfw.resources import CONF_DIR
from trackfw.simulate.config import ScenarioConfig, validate_scenario
from trackfw.simulate.road import Road, build_road
from trackfw.simulate.sensors import (
    FrameTruth,
    LidarModel,
    ObjectSensorModel,
    OdometryModel,
    RadarModel,
    RtkModel,
    RtkSamples,
)
from trackfw.simulate.trajectory import (
    ConstantSpeedMotion,
    Motion,
    SmoothSignal,
    SplineMotion,
    TimeGapMotion,
    VehicleStates,
    speed_profile,
    vehicle_states,
)

__all__ = [
    "SCENARIO_DIR",
    "load_scenario",
    "scenario_from_config",
    "scenario_names",
    "simulate",
    "simulate_to_dir",
]

log = logging.getLogger(__name__)

FloatArray = NDArray[np.float64]
KMH = 1.0 / 3.6

#: Directory of the shipped scenario option files (``conf/scenario/``).
SCENARIO_DIR = Path(CONF_DIR) / "scenario"

_CHUNK_S = 10.0
_MEASUREMENT_COLUMNS = ("x", "y", "vx", "vy", "range", "azimuth", "range_rate")


def _to_polar(part: pd.DataFrame) -> pd.DataFrame:
    """Cartesian detections (relative_rate velocity) as range, azimuth and range rate."""
    x, y = part["x"].to_numpy(), part["y"].to_numpy()
    r = np.hypot(x, y)
    part = part.copy()
    part["range"] = r
    part["azimuth"] = np.arctan2(y, x)
    part["range_rate"] = (x * part["vx"].to_numpy() + y * part["vy"].to_numpy()) / \
        np.maximum(r, 1e-9)
    part[["x", "y", "vx", "vy"]] = np.nan
    return part
_STREAMS = ("target", "ego", "followers", "same_direction", "oncoming", "lidar", "radar",
            "rtk_ego", "rtk_target", "odometry", "rtk_scene")


# --------------------------------------------------------------------------- config files


def scenario_names() -> list[str]:
    """Names of the shipped scenarios (the files of ``conf/scenario/``)."""
    return sorted(p.stem for p in SCENARIO_DIR.glob("*.yaml"))


def _set_dotted(tree: dict[str, Any], key: str, value: Any) -> None:
    parts = key.split(".")
    node = tree
    for p in parts[:-1]:
        child = node.get(p)
        if not isinstance(child, dict):
            child = {}
            node[p] = child
        node = child
    if isinstance(value, Mapping) and isinstance(node.get(parts[-1]), dict):
        for k, v in value.items():
            _set_dotted(node[parts[-1]], str(k), v)
    else:
        node[parts[-1]] = value


def scenario_from_config(data: Mapping[str, Any] | ScenarioConfig | None,
                         prefix: str = "scenario") -> ScenarioConfig:
    """Validate a scenario mapping (a Hydra ``scenario`` node as a container, or YAML).

    Parameters
    ----------
    data : mapping, ScenarioConfig or None
        Fields that differ from the defaults (None: all defaults).
    prefix : str
        Dotted path of the node in the user's config, for error messages.

    Returns
    -------
    ScenarioConfig

    Raises
    ------
    ConfigError
        A field is unknown or out of range (the message names the field and value).
    """
    return validate_scenario({} if data is None else data, prefix)


def load_scenario(name: str | os.PathLike[str],
                  overrides: Mapping[str, Any] | None = None) -> ScenarioConfig:
    """Read a scenario option file and apply overrides.

    Parameters
    ----------
    name : str or path-like
        A shipped scenario name (``"highway"``, ``"bend"``: ``conf/scenario/NAME.yaml``)
        or the path of a YAML file.
    overrides : mapping, optional
        Values replacing those of the file: nested mappings or dotted keys, e.g.
        ``{"repetitions": 1, "sensors.radar.rate_hz": 10.0}``.

    Returns
    -------
    ScenarioConfig

    Raises
    ------
    ConfigError
        Unknown scenario, unreadable file, or an invalid field (named with its path).
    """
    text = str(name)
    path = Path(text)
    if not (text.endswith((".yaml", ".yml")) or os.sep in text or "/" in text):
        path = SCENARIO_DIR / f"{text}.yaml"
        if not path.is_file():
            raise ConfigError(f"scenario: unknown scenario {text!r} (available: "
                              f"{', '.join(scenario_names())})")
    try:
        data = yaml.safe_load(path.read_text(encoding="utf-8"))
    except OSError as err:
        raise ConfigError(f"scenario: cannot read {path}: {err.strerror}") from None
    except yaml.YAMLError as err:
        raise ConfigError(f"scenario: {path} is not valid YAML: {err}".replace("\n", " ")) from None
    if data is None:
        data = {}
    if not isinstance(data, dict):
        raise ConfigError(f"scenario: {path} must hold a mapping of scenario fields")
    for key, value in (overrides or {}).items():
        _set_dotted(data, str(key), value)
    return validate_scenario(data)


# --------------------------------------------------------------------------- the world


@dataclass(frozen=True)
class _Vehicle:
    truth_id: int
    role: str
    motion: Motion
    lateral: SmoothSignal


def _road_extent(cfg: ScenarioConfig) -> tuple[float, float]:
    """Arc-length interval of the road: behind the start and beyond the target's end."""
    v_max = cfg.target.speed_kmh[1] * KMH
    behind = 600.0 + cfg.traffic.followers.count * cfg.traffic.followers.time_gap_s[1] * v_max
    ahead = v_max * (cfg.duration_s + cfg.target.time_gap_s[1] + 5.0) + 600.0
    return -behind, ahead


def _statics(cfg: ScenarioConfig, road: Road,
             rng: np.random.Generator) -> tuple[FloatArray, FloatArray]:
    """World positions of the static roadside objects along the whole road."""
    st = cfg.traffic.statics
    east, north = [], []
    length = road.s_end - road.s0
    for d in st.lateral_offsets_m:
        n = int(np.ceil(length / st.spacing_m)) + 1
        gaps = st.spacing_m * rng.uniform(0.5, 1.5, n)
        s = road.s0 + rng.uniform(0.0, st.spacing_m) + np.concatenate(([0.0], np.cumsum(gaps)))
        s = s[s < road.s_end]
        s = s + st.jitter_m * rng.standard_normal(s.size)
        dd = d + st.jitter_m * rng.standard_normal(s.size)
        e, n_ = road.offset_points(s, dd)
        east.append(e)
        north.append(n_)
    return (np.concatenate(east) if east else np.zeros(0),
            np.concatenate(north) if north else np.zeros(0))


def _wander(amplitude: float, period: float, rng: np.random.Generator) -> SmoothSignal:
    return SmoothSignal.draw(-amplitude, amplitude, period, rng)


def _vehicles(cfg: ScenarioConfig, road: Road,
              streams: dict[str, np.random.Generator]) -> tuple[_Vehicle, _Vehicle, list[_Vehicle]]:
    """Target, ego and the other moving vehicles of one repetition."""
    tc = cfg.target
    rng = streams["target"]
    s_nodes = road.s0 + road.ds * np.arange(len(road.kappa) + 1, dtype=np.float64)
    v = speed_profile(road, s_nodes, (tc.speed_kmh[0] * KMH, tc.speed_kmh[1] * KMH),
                      tc.speed_variation_length_m, tc.brake_events_per_km, tc.brake_length_m,
                      tc.max_lateral_accel_mps2, rng)
    target_lat = _wander(tc.lateral_wander_m, tc.lateral_wander_period_s, rng)
    r_ego = streams["ego"]
    gap = SmoothSignal.draw(*tc.time_gap_s, tc.time_gap_period_s, r_ego)
    ego_lat = _wander(cfg.ego.lateral_wander_m, cfg.ego.lateral_wander_period_s, r_ego)
    # the ego passes s = 0 at t = 0, so the target passes it at t = -gap(0)
    target_motion = SplineMotion.from_speed_profile(s_nodes, v, -float(gap(np.zeros(1))[0][0]))
    ego_motion = TimeGapMotion(target_motion, gap)
    target = _Vehicle(0, "target", target_motion, target_lat)
    ego = _Vehicle(-1, "ego", ego_motion, ego_lat)

    others: list[_Vehicle] = []
    tr = cfg.traffic
    wander_m, wander_p = tc.lateral_wander_m, tc.lateral_wander_period_s
    rng = streams["followers"]
    leader: Motion = ego_motion
    for _ in range(tr.followers.count):
        g = SmoothSignal.draw(*tr.followers.time_gap_s, tr.followers.time_gap_period_s, rng)
        leader = TimeGapMotion(leader, g)
        others.append(_Vehicle(len(others) + 1, "follower", leader,
                               _wander(wander_m, wander_p, rng)))
    duration = cfg.duration_s
    sd = tr.same_direction
    rng = streams["same_direction"]
    for _ in range(int(round(sd.per_min * duration / 60.0)) if sd.lane_offsets_m else 0):
        t_pass = rng.uniform(0.0, duration)
        lane = float(rng.choice(np.asarray(sd.lane_offsets_m)))
        delta = rng.uniform(*sd.speed_delta_kmh) * KMH
        s_e, v_e, _ = ego_motion(np.array([t_pass]))
        speed = v_e[0] + delta if lane > 0 else max(v_e[0] - delta, 1.0)
        lat = _wander(wander_m, wander_p, rng).shifted(lane)
        others.append(_Vehicle(len(others) + 1, "same_direction",
                               ConstantSpeedMotion(float(s_e[0]), t_pass, speed), lat))
    on = tr.oncoming
    rng = streams["oncoming"]
    for _ in range(int(round(on.per_min * duration / 60.0)) if on.lane_offsets_m else 0):
        t_pass = rng.uniform(0.0, duration)
        lane = float(rng.choice(np.asarray(on.lane_offsets_m)))
        speed = rng.uniform(*on.speed_kmh) * KMH
        s_e = ego_motion(np.array([t_pass]))[0]
        lat = _wander(wander_m, wander_p, rng).shifted(lane)
        others.append(_Vehicle(len(others) + 1, "oncoming",
                               ConstantSpeedMotion(float(s_e[0]), t_pass, -speed), lat))
    return target, ego, others


def _reported_point(states: VehicleStates,
                    offset: tuple[float, float]) -> tuple[FloatArray, ...]:
    """Position and velocity of the body-frame point ``offset`` of a vehicle."""
    ch, sh = np.cos(states.heading), np.sin(states.heading)
    ox = ch * offset[0] - sh * offset[1]
    oy = sh * offset[0] + ch * offset[1]
    return (states.east + ox, states.north + oy,
            states.v_east - states.yaw_rate * oy, states.v_north + states.yaw_rate * ox)


def _dense_truth(cfg: ScenarioConfig, road: Road, t: FloatArray, ego: _Vehicle,
                 movers: list[_Vehicle], statics: tuple[FloatArray, FloatArray],
                 first_static_id: int, max_range_m: float) -> dict[str, Any]:
    """True ego-frame states at times ``t`` as (K, J) arrays, J the movers and the static
    objects near the ego's path over ``t``."""
    es = vehicle_states(road, ego.motion, ego.lateral, t)
    margin = max_range_m + 1.0
    near = ((statics[0] >= es.east.min() - margin) & (statics[0] <= es.east.max() + margin)
            & (statics[1] >= es.north.min() - margin) & (statics[1] <= es.north.max() + margin))
    static_ids = first_static_id + np.flatnonzero(near)
    se, sn = statics[0][near], statics[1][near]
    cols_e, cols_n, cols_ve, cols_vn, cols_ok, cols_h = [], [], [], [], [], []
    for veh in movers:
        st = vehicle_states(road, veh.motion, veh.lateral, t)
        offset = cfg.target.reference_offset_m if veh.truth_id == 0 else (0.0, 0.0)
        e, n, ve, vn = _reported_point(st, offset)
        cols_e.append(e)
        cols_n.append(n)
        cols_ve.append(ve)
        cols_vn.append(vn)
        cols_ok.append(st.on_road)
        cols_h.append(st.heading - es.heading)
    K = t.size
    M = len(movers)
    E = np.concatenate([np.stack(cols_e, 1), np.broadcast_to(se, (K, se.size))], 1)
    N = np.concatenate([np.stack(cols_n, 1), np.broadcast_to(sn, (K, sn.size))], 1)
    VE = np.concatenate([np.stack(cols_ve, 1), np.zeros((K, se.size))], 1)
    VN = np.concatenate([np.stack(cols_vn, 1), np.zeros((K, se.size))], 1)
    ok = np.concatenate([np.stack(cols_ok, 1), np.ones((K, se.size), bool)], 1)
    ok &= es.on_road[:, None]
    c, s = np.cos(es.heading)[:, None], np.sin(es.heading)[:, None]
    dx, dy = E - es.east[:, None], N - es.north[:, None]
    dvx, dvy = VE - es.v_east[:, None], VN - es.v_north[:, None]
    x, y = c * dx + s * dy, -s * dx + c * dy
    om = es.yaw_rate[:, None]
    vx = c * dvx + s * dvy + om * y
    vy = -s * dvx + c * dvy - om * x
    c1, s1 = c[:, 0], s[:, 0]
    ego_v = np.stack([c1 * es.v_east + s1 * es.v_north, -s1 * es.v_east + c1 * es.v_north], 1)
    heading = np.concatenate([np.stack(cols_h, 1), np.zeros((K, se.size))], 1)
    ids = np.concatenate([[v.truth_id for v in movers], static_ids]).astype(np.int64)
    is_static = np.arange(ids.size) >= M
    return {"x": x, "y": y, "vx": vx, "vy": vy, "ok": ok, "ids": ids, "heading": heading,
            "static": is_static, "ego_velocity": ego_v, "yaw_rate": es.yaw_rate,
            "ego_heading": es.heading}


def _frame_truth(cfg: ScenarioConfig, road: Road, t: FloatArray, ego: _Vehicle,
                 movers: list[_Vehicle], statics: tuple[FloatArray, FloatArray],
                 first_static_id: int, max_range_m: float, rate_hz: float) -> FrameTruth:
    """True objects at the measurement instants ``t`` of a sensor's frames (a run).

    Computed in chunks of about ``_CHUNK_S`` seconds (bounding the memory of the
    (frames x objects) arrays); only objects that exist and lie within ``max_range_m``
    plus 2 m of the ego are kept.
    """
    L, W = cfg.target.size_m
    keep_r = max_range_m + 2.0
    parts: list[dict[str, Any]] = []
    ego_v, yaw, ego_h = [], [], []
    step = max(1, int(round(_CHUNK_S * rate_hz)))
    for k0 in range(0, t.size, step):
        d = _dense_truth(cfg, road, t[k0:k0 + step], ego, movers, statics, first_static_id,
                         max_range_m)
        sel = d["ok"] & (np.hypot(d["x"], d["y"]) <= keep_r)
        k_idx, j_idx = np.nonzero(sel)
        stat = d["static"][j_idx]
        parts.append({"frame": (k_idx + k0).astype(np.int64), "x": d["x"][sel],
                      "y": d["y"][sel], "vx": d["vx"][sel], "vy": d["vy"][sel],
                      "truth_id": d["ids"][j_idx], "heading": d["heading"][sel],
                      "length": np.where(stat, 0.0, L), "width": np.where(stat, 0.0, W),
                      "static": stat})
        ego_v.append(d["ego_velocity"])
        yaw.append(d["yaw_rate"])
        ego_h.append(d["ego_heading"])
    if not parts:
        z = np.zeros(0)
        return FrameTruth(t=t, frame=np.zeros(0, np.int64), x=z, y=z, vx=z, vy=z,
                          truth_id=np.zeros(0, np.int64), heading=z, length=z, width=z,
                          static=np.zeros(0, bool), ego_velocity=np.zeros((0, 2)),
                          yaw_rate=z, ego_heading=z)
    cols = {k: np.concatenate([p[k] for p in parts]) for k in parts[0]}
    return FrameTruth(t=t, ego_velocity=np.concatenate(ego_v), yaw_rate=np.concatenate(yaw),
                      ego_heading=np.unwrap(np.concatenate(ego_h)), **cols)


def _rtk_table(t: FloatArray, samples: RtkSamples, with_yaw_rate: bool) -> pd.DataFrame:
    cols: dict[str, FloatArray] = {"t": t, "east": samples.east, "north": samples.north,
                                   "v_east": samples.v_east, "v_north": samples.v_north,
                                   "heading": samples.heading}
    if with_yaw_rate:
        cols["yaw_rate"] = samples.yaw_rate
    return pd.DataFrame(cols)


def _scene_rtk(road: Road, t: FloatArray, ego_states: VehicleStates, others: list[_Vehicle],
               statics: tuple[FloatArray, FloatArray], first_static_id: int, keep_r: float,
               rtk: RtkModel, rng: np.random.Generator) -> pd.DataFrame:
    """RTK tracks of every object but the target that the sensors can report.

    Each other vehicle and each static roadside object gets the target's RTK error model,
    with rows at the RTK sample times at which it exists and lies within ``keep_r`` of
    the ego (the sensors' longest range plus 2 m, as for the detections); ``target_id``
    is the object's ``detections.truth_id``.
    """
    parts = []
    for veh in others:
        st = vehicle_states(road, veh.motion, veh.lateral, t)
        meas = rtk.measure(st, rng)
        near = st.on_road & ego_states.on_road & (
            np.hypot(st.east - ego_states.east, st.north - ego_states.north) <= keep_r)
        if near.any():
            parts.append(_rtk_table(t[near], _take(meas, near), False)
                         .assign(target_id=np.int64(veh.truth_id)))
    se, sn = statics
    box = ((se >= ego_states.east.min() - keep_r) & (se <= ego_states.east.max() + keep_r)
           & (sn >= ego_states.north.min() - keep_r) & (sn <= ego_states.north.max() + keep_r))
    zero = np.zeros(t.size)
    for j in np.flatnonzero(box):
        st = VehicleStates(east=np.full(t.size, se[j]), north=np.full(t.size, sn[j]),
                           v_east=zero, v_north=zero, heading=zero, yaw_rate=zero, speed=zero,
                           on_road=np.ones(t.size, dtype=bool))
        meas = rtk.measure(st, rng)
        near = ego_states.on_road & (np.hypot(se[j] - ego_states.east,
                                              sn[j] - ego_states.north) <= keep_r)
        if near.any():
            parts.append(_rtk_table(t[near], _take(meas, near), False)
                         .assign(target_id=np.int64(first_static_id + j)))
    if not parts:
        return pd.DataFrame({c: np.zeros(0) for c in ("t", "east", "north", "v_east", "v_north",
                                                       "heading")}).assign(
            target_id=np.zeros(0, np.int64))
    return pd.concat(parts, ignore_index=True)


def _take(samples: RtkSamples, keep: NDArray[np.bool_]) -> RtkSamples:
    return RtkSamples(**{f.name: getattr(samples, f.name)[keep] for f in fields(samples)})


def _simulate_one(cfg: ScenarioConfig, road: Road, statics: tuple[FloatArray, FloatArray],
                  index: int, seq: np.random.SeedSequence, seed: int) -> Recording:
    streams = {name: np.random.default_rng(s)
               for name, s in zip(_STREAMS, seq.spawn(len(_STREAMS)), strict=True)}
    target, ego, others = _vehicles(cfg, road, streams)
    movers = [target, *others]
    sc = cfg.sensors
    duration = cfg.duration_s

    # RTK (ego and target, same clock) and odometry
    rtk = RtkModel(sc.rtk)
    t_rtk = rtk.sample_times(duration)
    ego_states = vehicle_states(road, ego.motion, ego.lateral, t_rtk)
    tgt_states = vehicle_states(road, target.motion, target.lateral, t_rtk)
    ego_rtk = _rtk_table(t_rtk, rtk.measure(ego_states, streams["rtk_ego"],
                                            cfg.ego.rtk_antenna_m), True)
    target_rtk = _rtk_table(t_rtk, rtk.measure(tgt_states, streams["rtk_target"]), False)
    target_rtk.insert(1, "target_id", np.zeros(len(t_rtk), np.int64))
    keep_r = 2.0 + max([c.max_range_m for c in (sc.lidar, sc.radar) if c.enabled], default=0.0)
    scene = _scene_rtk(road, t_rtk, ego_states, others, statics, len(movers), keep_r, rtk,
                       streams["rtk_scene"])
    target_rtk = pd.concat([target_rtk, scene[list(target_rtk.columns)]], ignore_index=True)
    target_rtk = target_rtk.sort_values("t", kind="stable", ignore_index=True)
    odo = OdometryModel(sc.odometry)
    t_odo = odo.sample_times(duration)
    t_odo_meas = odo.measurement_times(t_odo, streams["odometry"])
    speed, yaw = odo.measure(vehicle_states(road, ego.motion, ego.lateral, t_odo_meas),
                             streams["odometry"])
    odometry = pd.DataFrame({"t": t_odo, "speed": speed, "yaw_rate": yaw})

    # object-list sensors
    models: list[ObjectSensorModel[Any]] = []
    if sc.lidar.enabled:
        models.append(LidarModel(sc.lidar))
    if sc.radar.enabled:
        models.append(RadarModel(sc.radar))
    first_static = len(movers)
    det_parts, frame_parts = [], []
    sensors: dict[str, SensorInfo] = {}
    for model in models:
        name = model.kind
        t_frames = model.frame_times(duration)
        sensors[name] = model.sensor_info()
        frame_parts.append(pd.DataFrame({"t": t_frames, "sensor": name,
                                         "frame": np.arange(t_frames.size, dtype=np.int64)}))
        t_meas = model.measurement_times(t_frames, streams[name])
        truth = _frame_truth(cfg, road, t_meas, ego, movers, statics, first_static,
                             model.config.max_range_m, model.config.rate_hz)
        det = model.measure(truth, streams[name])
        part = pd.DataFrame({"t": t_frames[det.frame], "sensor": name, "frame": det.frame,
                             "x": det.x, "y": det.y, "vx": det.vx, "vy": det.vy})
        for col in _MEASUREMENT_COLUMNS[4:]:
            part[col] = np.nan
        if getattr(model.config, "polar", False):
            part = _to_polar(part)
            sensors[name] = SensorInfo(**{**sensors[name].model_dump(),
                                          "measures": ("range", "azimuth", "range_rate")})
        part["truth_id"] = det.truth_id
        det_parts.append(part)
    frames = pd.concat(frame_parts, ignore_index=True)
    frames = frames.sort_values("t", kind="stable", ignore_index=True)
    if not det_parts:  # too short a run for any frame
        det_parts.append(pd.DataFrame({"t": np.zeros(0), "sensor": np.zeros(0, dtype=object),
                                       "frame": np.zeros(0, np.int64),
                                       **{c: np.zeros(0) for c in _MEASUREMENT_COLUMNS},
                                       "truth_id": np.zeros(0, np.int64)}))
    detections = pd.concat(det_parts, ignore_index=True)
    detections = detections.sort_values("t", kind="stable", ignore_index=True)

    roles: dict[str, list[int]] = {}
    for veh in movers:
        roles.setdefault(veh.role, []).append(veh.truth_id)
    n_static = statics[0].size
    roles["static"] = [first_static, first_static + n_static - 1] if n_static else []
    return Recording(
        name=f"{cfg.name}-{index:02d}",
        description=(cfg.description + " " if cfg.description else "")
        + f"(simulated, seed {seed}, repetition {index})",
        sensors=sensors,
        ego_rtk=ego_rtk,
        odometry=odometry,
        detections=detections,
        frames=frames,
        target_rtk=target_rtk,
        rtk_antenna_m=cfg.ego.rtk_antenna_m,
        targets={0: TargetInfo(reference_offset_m=cfg.target.reference_offset_m)},
        extra_metadata={"evaluation": {"target_id": 0}, "simulation": {
            "simulator": "trackfw.simulate",
            "scenario": cfg.name,
            "seed": int(seed),
            "repetition": index,
            # detections.truth_id: 0 the target, these ids for the other objects
            # ("static": first and last id), -1 clutter
            "truth_ids": roles,
            "config": cfg.model_dump(mode="json"),
        }},
    )


def _check_seed(seed: int) -> int:
    if isinstance(seed, bool) or not isinstance(seed, int | np.integer) or seed < 0:
        raise ConfigError(f"seed: must be a non-negative integer, got {seed!r}")
    return int(seed)


def simulate(config: ScenarioConfig, seed: int) -> list[Recording]:
    """Simulate every repetition of a scenario, in memory.

    Parameters
    ----------
    config : ScenarioConfig
        The scenario (see :func:`load_scenario`).
    seed : int
        Non-negative seed of all random draws.

    Returns
    -------
    list of Recording
        ``config.repetitions`` recordings named ``f"{config.name}-{i:02d}"``, each valid
        per the recording format (``path`` is None).

    Raises
    ------
    ConfigError
        If ``config`` is not a valid scenario or ``seed`` is not a non-negative integer.
    """
    cfg = validate_scenario(config)
    seed = _check_seed(seed)
    root = np.random.SeedSequence(seed)
    children = root.spawn(2 + cfg.repetitions)
    s_min, s_max = _road_extent(cfg)
    road = build_road(cfg.road, s_min, s_max, np.random.default_rng(children[0]))
    statics = _statics(cfg, road, np.random.default_rng(children[1]))
    recs = [_simulate_one(cfg, road, statics, i, children[2 + i], seed)
            for i in range(cfg.repetitions)]
    log.info("simulated %d repetition(s) of '%s' (seed %d)", len(recs), cfg.name, seed)
    return recs


def simulate_to_dir(scenario: str | ScenarioConfig, seed: int, out: str | os.PathLike[str],
                    *, format: str = "parquet", overrides: Mapping[str, Any] | None = None,
                    overwrite: bool = False) -> list[Path]:
    """Simulate a scenario and write one recording directory per repetition.

    Everything is simulated and validated before the first write; each recording is
    written atomically (:func:`trackfw.recording.write_recording`) to ``out/NAME``.

    Parameters
    ----------
    scenario : str or ScenarioConfig
        A scenario name or YAML path (see :func:`load_scenario`), or a config.
    seed : int
        Non-negative seed.
    out : str or path-like
        Directory receiving ``NAME-00``, ``NAME-01``, ...
    format : {"parquet", "csv"}
        Table storage.
    overrides : mapping, optional
        Overrides applied to a named scenario (see :func:`load_scenario`).
    overwrite : bool
        Replace existing recording directories.

    Returns
    -------
    list of Path
        The written recording directories.

    Raises
    ------
    ConfigError
        Invalid scenario, seed or format, or a target directory that exists already.
    """
    from trackfw.recording import validate_recording, write_recording

    if format not in ("parquet", "csv"):
        raise ConfigError(f"format: must be 'parquet' or 'csv', got {format!r}")
    if isinstance(scenario, ScenarioConfig):
        cfg = scenario
        if overrides:
            data = cfg.model_dump()
            for key, value in overrides.items():
                _set_dotted(data, str(key), value)
            cfg = validate_scenario(data)
    else:
        cfg = load_scenario(scenario, overrides)
    out_dir = Path(out)
    if out_dir.exists() and not out_dir.is_dir():
        raise ConfigError(f"out: {out_dir} exists and is not a directory")
    names = [f"{cfg.name}-{i:02d}" for i in range(cfg.repetitions)]
    if not overwrite:
        taken = [n for n in names if (out_dir / n).exists()
                 and (not (out_dir / n).is_dir() or any((out_dir / n).iterdir()))]
        if taken:
            raise ConfigError(f"out: {out_dir / taken[0]} exists already (choose another out "
                              f"directory, or overwrite)")
    recordings = simulate(cfg, seed)
    for rec in recordings:  # fail before the first write, not after some
        validate_recording(rec, format)  # type: ignore[arg-type]
    return [write_recording(rec, out_dir / rec.name, format=format,  # type: ignore[arg-type]
                            overwrite=overwrite) for rec in recordings]
