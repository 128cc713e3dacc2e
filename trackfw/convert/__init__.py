"""Converters from public data sets and logs to the recording format (docs/recording.md).

::

    from trackfw.convert import convert_udacity, convert_kitti, convert_bag, convert_objectlist
    convert_udacity("data/udacity/obj_pose-laser-radar-synthetic-input.txt", "drives/udacity")
    convert_kitti("KITTI/label_02/0001.txt", "drives/kitti-0001",
                  poses="KITTI/poses/0001.txt", simulate="lidar")
    convert_bag("drive.bag", "drives/drive", "map.yaml")            # needs trackfw[logs]
    convert_objectlist("export.csv", "drives/export", "ars")

Command line: ``trackfw-convert {udacity,kitti,rosbag,objectlist} ...`` (docs/usage.md).
"""

from trackfw.convert.kitti import convert_kitti, kitti_recording, read_kitti_objects
from trackfw.convert.objectlist import convert_objectlist, objectlist_recording
from trackfw.convert.rosbag import bag_recording, convert_bag
from trackfw.convert.udacity import (
    UDACITY_COLUMNS,
    convert_udacity,
    read_udacity,
    udacity_recording,
)

__all__ = ["UDACITY_COLUMNS", "bag_recording", "convert_bag", "convert_kitti",
           "convert_objectlist", "convert_udacity", "kitti_recording", "objectlist_recording",
           "read_kitti_objects", "read_udacity", "udacity_recording"]
