# @package faults.lidar_clutter
# One lidar frame, 20 s after the first, carries 500 false objects.
_target_: trackfw.faults.ClutterBurst
sensor: lidar
at_s: 20.0
n_objects: 500
velocity_std_mps: 10.0
