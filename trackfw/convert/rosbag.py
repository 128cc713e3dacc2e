"""ROS 1 bags and ROS 2 bags (sqlite3 or MCAP storage) as a recording, with rosbags.

Read with the `rosbags <https://gitlab.com/ternaris/rosbags>`_ library (no ROS
installation): ``rosbags.highlevel.AnyReader`` opens a ROS 1 ``.bag`` file, a ROS 2 bag
directory (``metadata.yaml`` with ``.db3`` or ``.mcap`` files), or a bare ``.db3`` /
``.mcap`` file. A *map file* (YAML) names, per recording table, the topic and the fields::

    ego:        {topic: /ego/odom}              # nav_msgs/Odometry or sensor_msgs/NavSatFix
    odometry:   {topic: /vehicle/twist}         # geometry_msgs/TwistStamped or nav_msgs/Odometry
    targets:                                    # optional: instrumented targets' ground truth
      0: {topic: /target/fix}                   # NavSatFix or Odometry, target_id 0
    sensors:
      radar:
        topic: /radar/objects                   # a built-in type, or any type with `objects`
        kind: radar                             # and `fields` (below)
        rate_hz: 15.0
        fov_deg: [-28.0, 28.0]
        max_range_m: 200.0
        velocity: relative                      # the recording's velocity convention
        frame_id: radar_link                    # optional: the header.frame_id to expect
        mount: {x_m: 3.7, y_m: 0.0, yaw_deg: 0.0}   # optional: that frame in the ego frame
      lidar:
        topic: /lidar/objects
        objects: objects                        # the field holding the object array
        fields: {x: position.x, y: position.y, object_id: id}   # field paths per object
        ...

**Built-in types**: ``nav_msgs/Odometry`` (pose in ``header.frame_id``, twist in
``child_frame_id``, REP-105), ``geometry_msgs/TwistStamped`` (speed ``linear.x``, yaw
rate ``angular.z``), ``sensor_msgs/NavSatFix`` (to the local ENU plane at
``enu_origin`` ``[lat, lon, alt]`` or the first ego fix, with ``pymap3d``; fixes with
``status.status`` < 0 are skipped), and the object lists ``vision_msgs/Detection3DArray``
(``[x, y]`` of the box centre, the best hypothesis' ``score`` kept as an extra column),
``radar_msgs/RadarTracks`` (``[x, y, vx, vy]``, the track uuid as ``object_id``) and
``derived_object_msgs/ObjectArray`` / ``ObjectWithCovarianceArray`` (``[x, y, vx, vy]``
of the pose and twist, ``id``). Any other object-list type is read from the definition
the bag carries, with ``objects`` and ``fields`` in the map; a field path is dotted
attribute access with optional ``[i]`` indices (``results[0].hypothesis.score``); keys
``x, y, vx, vy`` (or ``range, azimuth, range_rate``) are measurements, ``object_id`` the
sensor's id (integers as they are, other values numbered by first appearance), any other
key an extra column. ``measures`` (optional) restricts the measured columns.

**Time**: ``t`` in seconds from the earliest stamp read, ``(stamp_ns - t0_ns) / 1e9``,
``t0_ns`` kept as ``time_origin_ns``. Stamps are the messages' ``header.stamp``
(``time: header``, default) or the bag's receive times (``time: receive``).

**Frames**: the ego and target ``Odometry`` topics must share one world frame
(``header.frame_id``). An object list is taken in the ego frame (the ego odometry's
``child_frame_id``, or the sensor's ``frame_id`` in the map); a message in any other
frame is an error unless the map gives the sensor's ``mount``, which transforms its
objects into the ego frame: positions by the mount pose, velocities rotated (a
``relative`` velocity also gains ``omega x mount``, omega from the odometry).

The ego: ``ego_rtk`` from the ego topic (an ``Odometry`` child-frame origin or a fix;
``ego.antenna_m`` its position in the ego frame), heading from the orientation, or for
NavSatFix from the course over ground (held below 0.5 m/s); ``odometry`` from its topic,
else from the ego ``Odometry``'s twist, else from the ego track.
"""

from __future__ import annotations

import os
import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Literal

import numpy as np
import pandas as pd
from pydantic import BaseModel, ConfigDict, Field

from trackfw.convert.common import FloatArray, derivative, ego_tables, load_map_file, rotate
from trackfw.errors import RecordingError
from trackfw.recording import (
    CARTESIAN_COLUMNS,
    MEASUREMENT_COLUMNS,
    POLAR_COLUMNS,
    Recording,
    SensorInfo,
    TargetInfo,
    write_recording,
)

ODOMETRY = "nav_msgs/msg/Odometry"
TWIST = "geometry_msgs/msg/TwistStamped"
NAVSAT = "sensor_msgs/msg/NavSatFix"
#: built-in object lists: the array field and the field paths of one object
BUILTIN_OBJECTS: dict[str, tuple[str, dict[str, str]]] = {
    "vision_msgs/msg/Detection3DArray": ("detections", {
        "x": "bbox.center.position.x", "y": "bbox.center.position.y", "object_id": "id",
        "score": "results[0].hypothesis.score"}),
    "radar_msgs/msg/RadarTracks": ("tracks", {
        "x": "position.x", "y": "position.y", "vx": "velocity.x", "vy": "velocity.y",
        "object_id": "uuid.uuid"}),
    "derived_object_msgs/msg/ObjectArray": ("objects", {
        "x": "pose.position.x", "y": "pose.position.y", "vx": "twist.linear.x",
        "vy": "twist.linear.y", "object_id": "id"}),
    "derived_object_msgs/msg/ObjectWithCovarianceArray": ("objects", {
        "x": "pose.pose.position.x", "y": "pose.pose.position.y",
        "vx": "twist.twist.linear.x", "vy": "twist.twist.linear.y", "object_id": "id"}),
}
_COURSE_MIN_SPEED_MPS = 0.5


class _Strict(BaseModel):
    model_config = ConfigDict(frozen=True, extra="forbid")


class TopicSpec(_Strict):
    topic: str


class EgoSpec(TopicSpec):
    antenna_m: tuple[float, float] = (0.0, 0.0)


class TargetSpec(TopicSpec):
    reference_offset_m: tuple[float, float] = (0.0, 0.0)


class Mount(_Strict):
    x_m: float = 0.0
    y_m: float = 0.0
    yaw_deg: float = 0.0


class SensorSpec(TopicSpec):
    kind: Literal["lidar", "radar", "camera", "other"]
    rate_hz: float = Field(gt=0)
    fov_deg: tuple[float, float]
    max_range_m: float = Field(gt=0)
    velocity: Literal["relative_rate", "relative", "over_ground"] = "relative_rate"
    measures: tuple[str, ...] | None = None
    frame_id: str | None = None
    mount: Mount | None = None
    objects: str | None = None
    fields: dict[str, str] | None = None


class BagMap(_Strict):
    """A map file (see the module docstring)."""

    time: Literal["header", "receive"] = "header"
    enu_origin: tuple[float, float, float] | None = None
    ego: EgoSpec
    odometry: TopicSpec | None = None
    sensors: dict[str, SensorSpec] = Field(min_length=1)
    targets: dict[int, TargetSpec] = Field(default_factory=dict)


def load_bag_map(path: str | os.PathLike[str]) -> BagMap:
    """Read and validate a map file; errors name the file and the field."""
    return load_map_file(path, BagMap, "ego, sensors, ...")


# --------------------------------------------------------------------------- field paths

_STEP = re.compile(r"([A-Za-z_][A-Za-z0-9_]*)((?:\[\d+\])*)$")


class _Missing(Exception):
    """A field path step that does not exist (``what`` says which)."""

    def __init__(self, what: str) -> None:
        super().__init__(what)
        self.what = what


def _get(obj: Any, path: str) -> Any:
    """Follow a dotted field path with ``[i]`` indices; :class:`_Missing` if a name does
    not exist. An index past the end of an array gives None (an empty list of results)."""
    cur = obj
    for part in path.split("."):
        m = _STEP.match(part)
        if m is None:
            raise _Missing(f"{part!r} is not a field name")
        name, idx = m.group(1), m.group(2)
        if not hasattr(cur, name) or name.startswith("__"):
            have = [f for f in getattr(cur, "__dataclass_fields__", {}) if not f.startswith("__")]
            raise _Missing(f"{type(cur).__name__.split('__')[-1]} has no field {name!r} "
                           f"(fields: {', '.join(have)})")
        cur = getattr(cur, name)
        for i in re.findall(r"\[(\d+)\]", idx):
            if len(cur) <= int(i):
                return None
            cur = cur[int(i)]
    return cur


def _stamp_ns(msg: Any) -> int:
    s = msg.header.stamp
    return int(s.sec) * 1_000_000_000 + int(s.nanosec)


def _yaw(q: Any) -> float:
    return float(np.arctan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z)))


@dataclass
class _Topic:
    """The messages of one topic: type, stamps (ns) and the deserialised messages."""

    name: str
    msgtype: str
    stamps: list[int] = field(default_factory=list)
    messages: list[Any] = field(default_factory=list)


class _Bag:
    """The messages of the map's topics, read once."""

    def __init__(self, path: str | os.PathLike[str], topics: set[str],
                 time: Literal["header", "receive"]) -> None:
        from rosbags.highlevel import AnyReader, AnyReaderError

        from trackfw.convert.ros_types import typestore

        self.file = str(path)
        p = Path(path)
        if not p.exists():
            raise RecordingError(self.file, "no such bag (a ROS 1 .bag file, a ROS 2 bag "
                                            "directory, or a .db3 / .mcap file)")
        self.topics: dict[str, _Topic] = {}
        try:
            with AnyReader([p], default_typestore=typestore()) as reader:
                have = {c.topic: c.msgtype for c in reader.connections}
                missing = sorted(topics - set(have))
                if missing:
                    raise RecordingError(self.file, f"no topic {missing[0]!r} in the bag "
                                                    f"(topics: {', '.join(sorted(have))})")
                conns = [c for c in reader.connections if c.topic in topics]
                for conn, t_recv, raw in reader.messages(connections=conns):
                    msg = reader.deserialize(raw, conn.msgtype)
                    top = self.topics.setdefault(conn.topic, _Topic(conn.topic, conn.msgtype))
                    if time == "header":
                        if not hasattr(msg, "header"):
                            raise RecordingError(self.file, f"topic {conn.topic!r}: "
                                                            f"{conn.msgtype} has no header; "
                                                            f"use time: receive")
                        top.stamps.append(_stamp_ns(msg))
                    else:
                        top.stamps.append(int(t_recv))
                    top.messages.append(msg)
                for name in topics:
                    self.topics.setdefault(name, _Topic(name, have[name]))
        except AnyReaderError as err:
            raise RecordingError(self.file, f"cannot read the bag: {err}") from None
        except FileNotFoundError as err:
            raise RecordingError(self.file, f"cannot read the bag: {err}") from None

    def get(self, name: str) -> _Topic:
        return self.topics[name]


# --------------------------------------------------------------------------- tables


def _require(bag: _Bag, topic: _Topic, allowed: tuple[str, ...], role: str) -> None:
    if topic.msgtype not in allowed:
        short = ", ".join(a.replace("/msg/", "/") for a in allowed)
        raise RecordingError(bag.file, f"topic {topic.name!r} ({role}) is "
                                       f"{topic.msgtype.replace('/msg/', '/')}; expected {short}")
    if not topic.messages:
        raise RecordingError(bag.file, f"topic {topic.name!r} ({role}) has no message")


@dataclass
class _Track:
    """A vehicle's track from Odometry or NavSatFix messages (world frame)."""

    t_ns: np.ndarray
    east: FloatArray
    north: FloatArray
    v_east: FloatArray | None
    v_north: FloatArray | None
    heading: FloatArray | None
    yaw_rate: FloatArray | None
    speed: FloatArray | None
    world_frame: str | None
    child_frame: str | None


def _odometry_track(top: _Topic) -> _Track:
    n = len(top.messages)
    east, north, head = np.empty(n), np.empty(n), np.empty(n)
    vb = np.empty((n, 2))
    om = np.empty(n)
    for i, m in enumerate(top.messages):
        east[i], north[i] = m.pose.pose.position.x, m.pose.pose.position.y
        head[i] = _yaw(m.pose.pose.orientation)
        vb[i] = m.twist.twist.linear.x, m.twist.twist.linear.y
        om[i] = m.twist.twist.angular.z
    head = np.unwrap(head)
    ve, vn = rotate(head, vb[:, 0], vb[:, 1])
    first = top.messages[0]
    return _Track(np.asarray(top.stamps, np.int64), east, north, ve, vn, head, om,
                  vb[:, 0].copy(), first.header.frame_id, first.child_frame_id)


def _navsat_track(bag: _Bag, top: _Topic,
                  origin: tuple[float, float, float] | None) -> tuple[_Track,
                                                                      tuple[float, float, float]]:
    import pymap3d

    keep = [i for i, m in enumerate(top.messages) if int(m.status.status) >= 0]
    if not keep:
        raise RecordingError(bag.file, f"topic {top.name!r}: no NavSatFix message has a fix "
                                       f"(status.status >= 0)")
    lat = np.array([top.messages[i].latitude for i in keep], np.float64)
    lon = np.array([top.messages[i].longitude for i in keep], np.float64)
    alt = np.array([top.messages[i].altitude for i in keep], np.float64)
    if origin is None:
        origin = (float(lat[0]), float(lon[0]), float(alt[0]))
    e, n, _ = pymap3d.geodetic2enu(lat, lon, alt, *origin)
    t_ns = np.asarray(top.stamps, np.int64)[keep]
    return _Track(t_ns, np.asarray(e, np.float64), np.asarray(n, np.float64), None, None,
                  None, None, None, None, None), origin


def _reorder(track: _Track, o: np.ndarray) -> _Track:
    """The track's samples in the order ``o``."""
    def pick(a: FloatArray | None) -> FloatArray | None:
        return None if a is None else a[o]

    return _Track(track.t_ns[o], track.east[o], track.north[o], pick(track.v_east),
                  pick(track.v_north), pick(track.heading), pick(track.yaw_rate),
                  pick(track.speed), track.world_frame, track.child_frame)


def _complete(track: _Track, t: FloatArray) -> _Track:
    """Velocities by differences and the heading from the course where missing."""
    if track.v_east is None or track.v_north is None:
        track.v_east, track.v_north = derivative(t, track.east), derivative(t, track.north)
    if track.heading is None:
        speed = np.hypot(track.v_east, track.v_north)
        course = np.arctan2(track.v_north, track.v_east)
        moving = speed >= _COURSE_MIN_SPEED_MPS
        if moving.any():
            idx = np.where(moving, np.arange(len(t)), -1)
            idx = np.maximum.accumulate(idx)
            idx[idx < 0] = int(np.flatnonzero(moving)[0])
            track.heading = np.unwrap(course[idx])
        else:
            track.heading = np.zeros(len(t))
    return track


def _sorted(t_ns: np.ndarray) -> np.ndarray:
    return np.argsort(t_ns, kind="stable")


def _object_rows(bag: _Bag, top: _Topic, name: str, spec: SensorSpec,
                 ego_frame: str | None) -> tuple[list[dict[str, Any]], tuple[str, ...],
                                                 list[str]]:
    """One dict per object (``msg`` index and the mapped values), the measures and the
    keys read."""
    if spec.objects is not None or spec.fields is not None:
        b_objects, b_paths = BUILTIN_OBJECTS.get(top.msgtype, (None, {}))
        objects = spec.objects if spec.objects is not None else b_objects
        paths = spec.fields if spec.fields is not None else b_paths
        if objects is None or not paths:
            raise RecordingError(bag.file, f"topic {top.name!r} ({top.msgtype}): sensors.{name} "
                                           f"needs both objects and fields for this type")
    elif top.msgtype in BUILTIN_OBJECTS:
        objects, paths = BUILTIN_OBJECTS[top.msgtype]
    else:
        raise RecordingError(bag.file, f"topic {top.name!r} is {top.msgtype}, not a built-in "
                                       f"object list ({', '.join(BUILTIN_OBJECTS)}); give "
                                       f"sensors.{name}.objects and sensors.{name}.fields")
    meas = [k for k in paths if k in MEASUREMENT_COLUMNS]
    if not meas or not (set(meas) <= set(CARTESIAN_COLUMNS) or set(meas) <= set(POLAR_COLUMNS)):
        raise RecordingError(bag.file, f"sensors.{name}.fields: the measurement keys {meas} "
                                       f"must be a non-empty subset of x, y, vx, vy or of "
                                       f"range, azimuth, range_rate")
    order = CARTESIAN_COLUMNS if set(meas) <= set(CARTESIAN_COLUMNS) else POLAR_COLUMNS
    measures = tuple(c for c in order if c in meas)
    if spec.measures is not None:
        bad = [c for c in spec.measures if c not in measures]
        if bad:
            raise RecordingError(bag.file, f"sensors.{name}.measures: {bad} not read from "
                                           f"topic {top.name!r} (fields: {sorted(paths)})")
        measures = tuple(c for c in measures if c in spec.measures)
    want_frame = spec.frame_id if spec.frame_id is not None else ego_frame
    rows: list[dict[str, Any]] = []
    optional = spec.fields is None and top.msgtype in BUILTIN_OBJECTS
    for i, msg in enumerate(top.messages):
        frame_id = getattr(getattr(msg, "header", None), "frame_id", None)
        if want_frame and frame_id is not None and frame_id != want_frame:
            raise RecordingError(bag.file, f"topic {top.name!r}, message {i}: header.frame_id "
                                           f"{frame_id!r}, expected {want_frame!r} "
                                           f"(sensors.{name}.frame_id; for a sensor frame, "
                                           f"sensors.{name}.mount: its pose in the ego frame)")
        try:
            arr = _get(msg, objects)
        except _Missing as err:
            raise RecordingError(bag.file, f"topic {top.name!r} ({top.msgtype}): field path "
                                           f"{objects!r} (sensors.{name}.objects) does not "
                                           f"exist: {err.what}") from None
        if arr is None or isinstance(arr, (str, bytes)) or not hasattr(arr, "__len__"):
            raise RecordingError(bag.file, f"topic {top.name!r}: sensors.{name}.objects "
                                           f"{objects!r} is not an array of objects")
        for obj in arr:
            row: dict[str, Any] = {"msg": i}
            for key, path in paths.items():
                try:
                    row[key] = _get(obj, path)
                except _Missing as err:
                    if optional and key not in MEASUREMENT_COLUMNS:
                        row[key] = None     # score or id of another release of the type
                        continue
                    raise RecordingError(
                        bag.file, f"topic {top.name!r} ({top.msgtype}): field path "
                                  f"'{key}: {path}' (sensors.{name}.fields) does not exist: "
                                  f"{err.what}") from None
            rows.append(row)
    return rows, measures, list(paths)


def _ids(values: list[Any]) -> np.ndarray:
    """Integer ids: integers kept, numeric strings parsed, others numbered by first
    appearance; None -> -1."""
    out = np.full(len(values), -1, np.int64)
    seen: dict[Any, int] = {}
    for i, v in enumerate(values):
        if v is None or (isinstance(v, str) and v == ""):
            continue
        if isinstance(v, (int, np.integer)) and not isinstance(v, bool):
            out[i] = int(v)
            continue
        if isinstance(v, str) and re.fullmatch(r"-?\d+", v.strip()):
            out[i] = int(v)
            continue
        key = bytes(np.asarray(v, np.uint8)) if isinstance(v, np.ndarray) else v
        out[i] = seen.setdefault(key, len(seen))
    return out


def _odometry_at(t_odo: FloatArray, omega: FloatArray, t: FloatArray) -> FloatArray:
    k = np.clip(np.searchsorted(t_odo, t, side="right") - 1, 0, len(t_odo) - 1)
    return omega[k]


def bag_recording(bag: str | os.PathLike[str], map_file: str | os.PathLike[str], *,
                  name: str | None = None) -> Recording:
    """The bag at ``bag`` read with the map ``map_file`` (see the module docstring).

    Raises :class:`~trackfw.errors.RecordingError` naming the bag (or the map file) and
    the topic or field for an unknown topic, a topic of an unexpected type, a field path
    that does not exist, a frame id that does not match, or a bag rosbags cannot read.
    """
    spec = load_bag_map(map_file)
    topics = {spec.ego.topic, *(s.topic for s in spec.sensors.values()),
              *(s.topic for s in spec.targets.values())}
    if spec.odometry is not None:
        topics.add(spec.odometry.topic)
    b = _Bag(bag, topics, spec.time)

    ego_top = b.get(spec.ego.topic)
    _require(b, ego_top, (ODOMETRY, NAVSAT), "ego")
    origin = spec.enu_origin
    if ego_top.msgtype == ODOMETRY:
        ego = _odometry_track(ego_top)
    else:
        ego, origin = _navsat_track(b, ego_top, origin)
    targets: dict[int, _Track] = {}
    for tid, tspec in spec.targets.items():
        top = b.get(tspec.topic)
        _require(b, top, (ODOMETRY, NAVSAT), f"targets.{tid}")
        if top.msgtype == ODOMETRY:
            targets[tid] = _odometry_track(top)
            if ego.world_frame is not None and targets[tid].world_frame != ego.world_frame:
                raise RecordingError(b.file, f"topic {top.name!r} (targets.{tid}): "
                                             f"header.frame_id {targets[tid].world_frame!r}, "
                                             f"but the ego odometry is in "
                                             f"{ego.world_frame!r}: one world frame is needed")
        else:
            if ego_top.msgtype == ODOMETRY and origin is None:
                raise RecordingError(str(map_file), f"targets.{tid}: a NavSatFix target with "
                                                    f"an Odometry ego needs enu_origin "
                                                    f"(the ego odometry's origin)")
            targets[tid], origin = _navsat_track(b, top, origin)
    odo_top = b.get(spec.odometry.topic) if spec.odometry is not None else None
    if odo_top is not None:
        _require(b, odo_top, (TWIST, ODOMETRY), "odometry")

    sensor_rows: dict[str, tuple[_Topic, list[dict[str, Any]], tuple[str, ...],
                                 list[str]]] = {}
    for sname, sspec in spec.sensors.items():
        top = b.get(sspec.topic)
        sensor_rows[sname] = (top, *_object_rows(
            b, top, sname, sspec, None if sspec.mount is not None else ego.child_frame))

    # one clock: seconds from the earliest stamp
    all_ns = [ego.t_ns, *(tr.t_ns for tr in targets.values())]
    all_ns += [np.asarray(top.stamps, np.int64) for top, *_ in sensor_rows.values()]
    if odo_top is not None:
        all_ns.append(np.asarray(odo_top.stamps, np.int64))
    t0 = int(min(int(a.min()) for a in all_ns if a.size))

    def secs(ns: np.ndarray) -> FloatArray:
        return (np.asarray(ns, np.int64) - t0).astype(np.float64) / 1e9

    o = _sorted(ego.t_ns)
    t_ego = secs(ego.t_ns[o])
    ego = _complete(_reorder(ego, o), t_ego)
    ego_rtk, odo_from_ego = ego_tables(t_ego, ego.east, ego.north, ego.heading,  # type: ignore[arg-type]
                                       v_east=ego.v_east, v_north=ego.v_north,
                                       yaw_rate=ego.yaw_rate, speed=ego.speed)
    if ego.yaw_rate is None:
        ego_rtk = ego_rtk.drop(columns="yaw_rate")
    if odo_top is not None:
        n = len(odo_top.messages)
        speed, yaw_rate = np.empty(n), np.empty(n)
        for i, m in enumerate(odo_top.messages):
            tw = m.twist.twist if odo_top.msgtype == ODOMETRY else m.twist
            speed[i], yaw_rate[i] = tw.linear.x, tw.angular.z
        ns = np.asarray(odo_top.stamps, np.int64)
        o = _sorted(ns)
        odometry = pd.DataFrame({"t": secs(ns[o]), "speed": speed[o], "yaw_rate": yaw_rate[o]})
    else:
        odometry = odo_from_ego

    target_tables = []
    for tid, tr in targets.items():
        o = _sorted(tr.t_ns)
        t_tr = secs(tr.t_ns[o])
        tr = _complete(_reorder(tr, o), t_tr)
        target_tables.append(pd.DataFrame({"t": t_tr, "target_id": tid, "east": tr.east,
                                           "north": tr.north, "v_east": tr.v_east,
                                           "v_north": tr.v_north, "heading": tr.heading}))
    target_rtk = (pd.concat(target_tables, ignore_index=True).sort_values("t", kind="stable")
                  .reset_index(drop=True) if target_tables else None)

    t_odo, om_odo = odometry["t"].to_numpy(), odometry["yaw_rate"].to_numpy()
    frames_parts, det_parts = [], []
    sensors: dict[str, SensorInfo] = {}
    for sname, (top, rows, measures, keys) in sensor_rows.items():
        sspec = spec.sensors[sname]
        ns = np.asarray(top.stamps, np.int64)
        order = _sorted(ns)
        frame_of_msg = np.empty(len(ns), np.int64)
        frame_of_msg[order] = np.arange(len(ns))
        t_msg = secs(ns)
        frames_parts.append(pd.DataFrame({"t": t_msg[order], "sensor": sname,
                                          "frame": np.arange(len(ns), dtype=np.int64)}))
        msg_idx = np.array([r["msg"] for r in rows], np.int64)
        det = pd.DataFrame({"t": t_msg[msg_idx], "sensor": sname,
                            "frame": frame_of_msg[msg_idx]})
        for key in keys:
            vals = [r[key] for r in rows]
            if key == "object_id":
                det["object_id"] = _ids(vals)
            elif key in MEASUREMENT_COLUMNS and key not in measures:
                continue
            else:
                det[key] = np.array([np.nan if v is None else float(v) for v in vals])
        if sspec.mount is not None and measures[0] in CARTESIAN_COLUMNS:
            det = _mount(det, sspec, t_odo, om_odo)
        det = det.sort_values(["t", "frame"], kind="stable").reset_index(drop=True)
        det_parts.append(det)
        sensors[sname] = SensorInfo(kind=sspec.kind, rate_hz=sspec.rate_hz,
                                    fov_deg=sspec.fov_deg, max_range_m=sspec.max_range_m,
                                    measures=measures, velocity=sspec.velocity)
    frames = (pd.concat(frames_parts, ignore_index=True).sort_values("t", kind="stable")
              .reset_index(drop=True))
    detections = (pd.concat(det_parts, ignore_index=True).sort_values("t", kind="stable")
                  .reset_index(drop=True))
    extra: dict[str, object] = {"time_origin_ns": t0, "source_bag": Path(bag).name}
    if origin is not None:
        extra["enu_origin"] = list(origin)
    return Recording(
        name=name or Path(bag).stem,
        description=f"ROS bag {Path(bag).name}; converted by trackfw-convert rosbag",
        sensors=sensors, ego_rtk=ego_rtk, odometry=odometry, detections=detections,
        frames=frames, target_rtk=target_rtk,
        targets={tid: TargetInfo(reference_offset_m=t.reference_offset_m)
                 for tid, t in spec.targets.items()},
        rtk_antenna_m=spec.ego.antenna_m, extra_metadata=extra)


def _mount(det: pd.DataFrame, spec: SensorSpec, t_odo: FloatArray,
           om_odo: FloatArray) -> pd.DataFrame:
    """Objects of a mounted sensor's frame into the ego frame (see the module docstring)."""
    assert spec.mount is not None
    yaw = np.deg2rad(spec.mount.yaw_deg)
    mx, my = spec.mount.x_m, spec.mount.y_m
    det = det.copy()
    if "x" in det and "y" in det:
        x, y = rotate(np.full(len(det), yaw), det["x"].to_numpy(), det["y"].to_numpy())
        det["x"], det["y"] = x + mx, y + my
    if "vx" in det and "vy" in det:
        vx, vy = rotate(np.full(len(det), yaw), det["vx"].to_numpy(), det["vy"].to_numpy())
        if spec.velocity == "relative":
            om = _odometry_at(t_odo, om_odo, det["t"].to_numpy())
            vx, vy = vx - om * my, vy + om * mx
        det["vx"], det["vy"] = vx, vy
    return det


def convert_bag(bag: str | os.PathLike[str], out_dir: str | os.PathLike[str],
                map_file: str | os.PathLike[str], format: Literal["parquet", "csv"] = "parquet",
                *, overwrite: bool = False, name: str | None = None) -> Path:
    """:func:`bag_recording` written to ``out_dir`` (validated, atomic)."""
    return write_recording(bag_recording(bag, map_file, name=name), out_dir, format,
                           overwrite=overwrite)
