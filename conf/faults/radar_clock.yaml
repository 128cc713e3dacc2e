# @package faults.radar_clock
# The radar's time stamps run 50 ms ahead of the other clocks.
_target_: trackfw.faults.ClockOffset
sensor: radar
offset_s: 0.05
