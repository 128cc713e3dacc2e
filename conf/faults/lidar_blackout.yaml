# @package faults.lidar_blackout
# The lidar reports nothing for 5 s, 20 s after the first frame (its frames still arrive).
_target_: trackfw.faults.SensorBlackout
sensor: lidar
start_s: 20.0
duration_s: 5.0
