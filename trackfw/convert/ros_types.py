"""Message definitions of the object-list types trackfw reads from ROS bags.

ROS 1 bags and MCAP files carry the definitions of their message types, and rosbags'
reader uses those. ROS 2 sqlite3 bags recorded before rosbag2 stored definitions carry
none: for them the reader falls back to rosbags' ROS 2 Humble type store plus the
definitions below (the ROS 2 Humble releases of vision_msgs 4, radar_msgs 0.2 and
derived_object_msgs 4), which are not in that store.
"""

from __future__ import annotations

from functools import cache

from rosbags.typesys import Stores, get_types_from_msg, get_typestore
from rosbags.typesys.store import Typestore

#: .msg text by full type name
DEFINITIONS: dict[str, str] = {
    "vision_msgs/msg/ObjectHypothesis": "string class_id\nfloat64 score\n",
    "vision_msgs/msg/ObjectHypothesisWithPose": (
        "vision_msgs/ObjectHypothesis hypothesis\ngeometry_msgs/PoseWithCovariance pose\n"),
    "vision_msgs/msg/BoundingBox3D": "geometry_msgs/Pose center\ngeometry_msgs/Vector3 size\n",
    "vision_msgs/msg/Detection3D": (
        "std_msgs/Header header\nvision_msgs/ObjectHypothesisWithPose[] results\n"
        "vision_msgs/BoundingBox3D bbox\nstring id\n"),
    "vision_msgs/msg/Detection3DArray": (
        "std_msgs/Header header\nvision_msgs/Detection3D[] detections\n"),
    "radar_msgs/msg/RadarTrack": (
        "unique_identifier_msgs/UUID uuid\ngeometry_msgs/Point position\n"
        "geometry_msgs/Vector3 velocity\ngeometry_msgs/Vector3 acceleration\n"
        "geometry_msgs/Vector3 size\nuint16 classification\n"
        "float32[6] position_covariance\nfloat32[6] velocity_covariance\n"
        "float32[6] acceleration_covariance\nfloat32[6] size_covariance\n"),
    "radar_msgs/msg/RadarTracks": "std_msgs/Header header\nradar_msgs/RadarTrack[] tracks\n",
    "derived_object_msgs/msg/Object": (
        "std_msgs/Header header\nuint32 id\nuint8 detection_level\nbool object_classified\n"
        "geometry_msgs/Pose pose\ngeometry_msgs/Twist twist\ngeometry_msgs/Accel accel\n"
        "geometry_msgs/Polygon polygon\nshape_msgs/SolidPrimitive shape\n"
        "uint8 classification\nuint8 classification_certainty\nuint32 classification_age\n"),
    "derived_object_msgs/msg/ObjectArray": (
        "std_msgs/Header header\nderived_object_msgs/Object[] objects\n"),
    "derived_object_msgs/msg/SolidPrimitiveWithCovariance": (
        "uint8 type\nfloat64[] dimensions\nfloat64[] covariance\n"),
    "derived_object_msgs/msg/ObjectWithCovariance": (
        "std_msgs/Header header\nuint32 id\nuint8 detection_level\nbool object_classified\n"
        "geometry_msgs/PoseWithCovariance pose\ngeometry_msgs/TwistWithCovariance twist\n"
        "geometry_msgs/AccelWithCovariance accel\ngeometry_msgs/Polygon polygon\n"
        "derived_object_msgs/SolidPrimitiveWithCovariance shape\nuint8 classification\n"
        "uint8 classification_certainty\nuint32 classification_age\n"),
    "derived_object_msgs/msg/ObjectWithCovarianceArray": (
        "std_msgs/Header header\nderived_object_msgs/ObjectWithCovariance[] objects\n"),
}


def register(store: Typestore) -> Typestore:
    """``store`` with :data:`DEFINITIONS` registered (types it already has are kept)."""
    types = {}
    for name, text in DEFINITIONS.items():
        if name not in store.types:
            types.update(get_types_from_msg(text, name))
    store.register(types)
    return store


@cache
def typestore(ros1: bool = False) -> Typestore:
    """rosbags' ROS 2 Humble (or ROS 1 Noetic) store with :data:`DEFINITIONS` added."""
    return register(get_typestore(Stores.ROS1_NOETIC if ros1 else Stores.ROS2_HUMBLE))
