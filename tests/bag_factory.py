"""Write a recording as a ROS 1 bag, a ROS 2 sqlite3 bag or an MCAP bag, with rosbags.

The inverse of ``trackfw-convert rosbag`` under :data:`ROUND_TRIP_MAP`: the ego RTK as
``nav_msgs/Odometry`` (world frame ``map``, child ``base_link``), the odometry as
``geometry_msgs/TwistStamped``, each target as ``nav_msgs/Odometry``, a position-only
lidar as ``vision_msgs/Detection3DArray`` and a Cartesian radar as
``derived_object_msgs/ObjectArray``, every message stamped with its ``t`` in ns.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any, Literal

import numpy as np
import yaml

from trackfw.recording import Recording

Storage = Literal["ros1", "sqlite3", "mcap"]

ROUND_TRIP_MAP: dict[str, Any] = {
    "ego": {"topic": "/ego/odom"},
    "odometry": {"topic": "/vehicle/twist"},
    "targets": {0: {"topic": "/target0/odom"}},
    "sensors": {
        "lidar": {"topic": "/lidar/detections", "kind": "lidar", "rate_hz": 25.0,
                  "fov_deg": [-180.0, 180.0], "max_range_m": 200.0},
        "radar": {"topic": "/radar/objects", "kind": "radar", "rate_hz": 15.0,
                  "fov_deg": [-28.0, 28.0], "max_range_m": 200.0},
    },
}


def write_map(path: Path, mapping: dict[str, Any] | None = None) -> Path:
    path.write_text(yaml.safe_dump(mapping or ROUND_TRIP_MAP, sort_keys=False))
    return path


class _Msgs:
    """Message constructors of one type store (ROS 1 headers carry a ``seq``)."""

    def __init__(self, store: Any, ros1: bool) -> None:
        self.T = store.types
        self.ros1 = ros1

    def header(self, ns: int, frame_id: str) -> Any:
        stamp = self.T["builtin_interfaces/msg/Time"](sec=ns // 1_000_000_000,
                                                       nanosec=ns % 1_000_000_000)
        if self.ros1:
            return self.T["std_msgs/msg/Header"](seq=0, stamp=stamp, frame_id=frame_id)
        return self.T["std_msgs/msg/Header"](stamp=stamp, frame_id=frame_id)

    def vec(self, x: float = 0.0, y: float = 0.0, z: float = 0.0) -> Any:
        return self.T["geometry_msgs/msg/Vector3"](x=x, y=y, z=z)

    def point(self, x: float = 0.0, y: float = 0.0) -> Any:
        return self.T["geometry_msgs/msg/Point"](x=x, y=y, z=0.0)

    def pose(self, x: float, y: float, yaw: float = 0.0) -> Any:
        q = self.T["geometry_msgs/msg/Quaternion"](x=0.0, y=0.0, z=float(np.sin(yaw / 2)),
                                                   w=float(np.cos(yaw / 2)))
        return self.T["geometry_msgs/msg/Pose"](position=self.point(x, y), orientation=q)

    def twist(self, vx: float, vy: float, wz: float = 0.0) -> Any:
        return self.T["geometry_msgs/msg/Twist"](linear=self.vec(vx, vy), angular=self.vec(z=wz))

    def odometry(self, ns: int, x: float, y: float, yaw: float, vx: float, vy: float,
                 wz: float, world: str = "map", child: str = "base_link") -> Any:
        cov = np.zeros(36)
        return self.T["nav_msgs/msg/Odometry"](
            header=self.header(ns, world), child_frame_id=child,
            pose=self.T["geometry_msgs/msg/PoseWithCovariance"](pose=self.pose(x, y, yaw),
                                                                covariance=cov),
            twist=self.T["geometry_msgs/msg/TwistWithCovariance"](twist=self.twist(vx, vy, wz),
                                                                  covariance=cov.copy()))

    def twist_stamped(self, ns: int, speed: float, wz: float) -> Any:
        return self.T["geometry_msgs/msg/TwistStamped"](header=self.header(ns, "base_link"),
                                                        twist=self.twist(speed, 0.0, wz))

    def detection3d_array(self, ns: int, xs: Any, ys: Any, ids: Any, frame: str) -> Any:
        dets = []
        for x, y, i in zip(xs, ys, ids, strict=True):
            hyp = self.T["vision_msgs/msg/ObjectHypothesisWithPose"](
                hypothesis=self.T["vision_msgs/msg/ObjectHypothesis"](class_id="car", score=0.9),
                pose=self.T["geometry_msgs/msg/PoseWithCovariance"](pose=self.pose(x, y),
                                                                    covariance=np.zeros(36)))
            box = self.T["vision_msgs/msg/BoundingBox3D"](center=self.pose(x, y),
                                                          size=self.vec(4.0, 1.8, 1.5))
            dets.append(self.T["vision_msgs/msg/Detection3D"](
                header=self.header(ns, frame), results=[hyp], bbox=box, id=str(int(i))))
        return self.T["vision_msgs/msg/Detection3DArray"](header=self.header(ns, frame),
                                                          detections=dets)

    def shape(self) -> Any:
        cls = self.T["shape_msgs/msg/SolidPrimitive"]
        extra = {}
        if "polygon" in cls.__dataclass_fields__:       # ROS 2 releases have a polygon
            extra["polygon"] = self.T["geometry_msgs/msg/Polygon"](points=[])
        return cls(type=1, dimensions=np.zeros(3), **extra)

    def object_array(self, ns: int, xs: Any, ys: Any, vxs: Any, vys: Any, ids: Any,
                     frame: str) -> Any:
        objs = []
        for x, y, vx, vy, i in zip(xs, ys, vxs, vys, ids, strict=True):
            objs.append(self.T["derived_object_msgs/msg/Object"](
                header=self.header(ns, frame), id=int(i), detection_level=1,
                object_classified=False, pose=self.pose(x, y), twist=self.twist(vx, vy),
                accel=self.T["geometry_msgs/msg/Accel"](linear=self.vec(), angular=self.vec()),
                polygon=self.T["geometry_msgs/msg/Polygon"](points=[]),
                shape=self.shape(),
                classification=6, classification_certainty=200, classification_age=1))
        return self.T["derived_object_msgs/msg/ObjectArray"](header=self.header(ns, frame),
                                                             objects=objs)


def _ns(t: float) -> int:
    return int(round(t * 1e9))


def bag_messages(rec: Recording, m: _Msgs) -> list[tuple[str, str, int, Any]]:
    """``(topic, msgtype, stamp_ns, message)`` of the recording, in time order."""
    out: list[tuple[str, str, int, Any]] = []
    for r in rec.ego_rtk.itertuples():
        h = float(r.heading)
        c, s = np.cos(h), np.sin(h)
        vb = (c * r.v_east + s * r.v_north, -s * r.v_east + c * r.v_north)
        out.append(("/ego/odom", "nav_msgs/msg/Odometry", _ns(r.t),
                    m.odometry(_ns(r.t), r.east, r.north, h, vb[0], vb[1], r.yaw_rate)))
    for r in rec.odometry.itertuples():
        out.append(("/vehicle/twist", "geometry_msgs/msg/TwistStamped", _ns(r.t),
                    m.twist_stamped(_ns(r.t), r.speed, r.yaw_rate)))
    assert rec.target_rtk is not None
    for r in rec.target_rtk.itertuples():
        h = float(r.heading)
        c, s = np.cos(h), np.sin(h)
        vb = (c * r.v_east + s * r.v_north, -s * r.v_east + c * r.v_north)
        out.append((f"/target{r.target_id}/odom", "nav_msgs/msg/Odometry", _ns(r.t),
                    m.odometry(_ns(r.t), r.east, r.north, h, vb[0], vb[1], 0.0,
                               child=f"target{r.target_id}")))
    det = rec.detections
    for f in rec.frames.itertuples():
        rows = det[(det["sensor"] == f.sensor) & (det["frame"] == f.frame)]
        ns = _ns(f.t)
        if f.sensor == "lidar":
            out.append(("/lidar/detections", "vision_msgs/msg/Detection3DArray", ns,
                        m.detection3d_array(ns, rows["x"], rows["y"], rows["object_id"],
                                            "base_link")))
        else:
            out.append(("/radar/objects", "derived_object_msgs/msg/ObjectArray", ns,
                        m.object_array(ns, rows["x"], rows["y"], rows["vx"], rows["vy"],
                                       rows["object_id"], "base_link")))
    return out


def write_bag(rec: Recording, path: Path, storage: Storage) -> Path:
    """Write ``rec`` as a bag of ``storage``; returns the path to give the converter."""
    from trackfw.convert.ros_types import typestore

    store = typestore(ros1=storage == "ros1")
    return write_messages(bag_messages(rec, _Msgs(store, storage == "ros1")), path, storage,
                          store)


def msgs_for(storage: Storage, extra_types: dict[str, str] | None = None) -> tuple[_Msgs, Any]:
    """Message constructors and the type store for ``storage`` (plus ``extra_types``,
    .msg text by type name, registered in a copy of the store)."""
    from rosbags.typesys import Stores, get_types_from_msg, get_typestore

    from trackfw.convert.ros_types import register

    ros1 = storage == "ros1"
    store = register(get_typestore(Stores.ROS1_NOETIC if ros1 else Stores.ROS2_HUMBLE))
    for name, text in (extra_types or {}).items():
        store.register(get_types_from_msg(text, name))
    return _Msgs(store, ros1), store


def write_messages(msgs: list[tuple[str, str, int, Any]], path: Path, storage: Storage,
                   store: Any) -> Path:
    """Write ``(topic, msgtype, stamp_ns, message)`` tuples as a bag of ``storage``,
    each connection carrying its type's definition."""
    msgs = sorted(msgs, key=lambda x: x[2])
    if storage == "ros1":
        from rosbags.rosbag1 import Writer as Writer1

        bag = path.with_suffix(".bag")
        with Writer1(bag) as w1:
            conns: dict[str, Any] = {}
            for topic, msgtype, ns, msg in msgs:
                if topic not in conns:
                    conns[topic] = w1.add_connection(topic, msgtype, typestore=store)
                w1.write(conns[topic], ns, store.serialize_ros1(msg, msgtype))
        return bag
    from rosbags.rosbag2 import StoragePlugin
    from rosbags.rosbag2 import Writer as Writer2

    plugin = StoragePlugin.MCAP if storage == "mcap" else StoragePlugin.SQLITE3
    with Writer2(path, version=9, storage_plugin=plugin) as w2:
        conns = {}
        for topic, msgtype, ns, msg in msgs:
            if topic not in conns:
                conns[topic] = w2.add_connection(topic, msgtype, typestore=store)
            w2.write(conns[topic], ns, store.serialize_cdr(msg, msgtype))
    return path
