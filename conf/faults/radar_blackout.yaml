# @package faults.radar_blackout
# The radar reports nothing for 10 s, 20 s after the first frame (its frames still arrive).
# trackfw-run +faults=radar_blackout [faults.radar_blackout.duration_s=5]
_target_: trackfw.faults.SensorBlackout
sensor: radar
start_s: 20.0
duration_s: 10.0
