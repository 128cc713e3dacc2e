# Car following on a succession of tight bends (Hajri & Rahal, section IV-B): radius
# 30-55 m, 40-60 km/h, the ego 30-45 m behind the target, which leaves the radar's
# field of view in the bends. Only the values that differ from the defaults
# (trackfw/simulate/: config.py, road.py, sensors/; which describe the highway scenario).
name: bend
description: car following on a succession of tight bends, 40-60 km/h
road:
  curve_radius_m: [30.0, 55.0]
  curve_length_m: [50.0, 120.0]
  straight_length_m: [10.0, 50.0]
  transition_length_m: 12.0
target:
  speed_kmh: [40.0, 60.0]
  speed_variation_length_m: 250.0
  time_gap_s: [2.4, 3.6]
traffic:
  oncoming:          # beyond a central island, outside the evaluation's 4 m target gate
    per_min: 4.0     # (docs/simulator.md, "Traffic")
    lane_offsets_m: [6.0]
    speed_kmh: [40.0, 70.0]
  same_direction:
    per_min: 0.0
    lane_offsets_m: []
  statics:
    spacing_m: 20.0
    lateral_offsets_m: [-5.0, 8.0]
