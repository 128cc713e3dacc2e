# @package faults.lidar_clock
# The lidar's time stamps run 50 ms ahead of the other clocks.
_target_: trackfw.faults.ClockOffset
sensor: lidar
offset_s: 0.05
