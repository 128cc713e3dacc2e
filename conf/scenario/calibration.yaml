# The calibration drive (Hajri & Rahal, section IV: "we used a ground truth collected
# during 10 minutes" to estimate P_S and N_S): one 10-minute car following on a mixed
# road -- long straights, sweeping and tighter curves (radius 60-1500 m), 50-100 km/h,
# braking and accelerating, traffic both ways. Used only by trackfw-calibrate (see
# docs/calibration.md); the evaluation drives (highway, bend) are independent data.
# Only the values that differ from the defaults (trackfw/simulate/: config.py, road.py, sensors/).
name: calibration
description: 10-minute calibration drive on a mixed road, 50-100 km/h
repetitions: 1
duration_s: 600.0
road:
  curve_radius_m: [60.0, 1500.0]
  curve_length_m: [60.0, 400.0]
  straight_length_m: [30.0, 400.0]
  transition_length_m: 30.0
  turn_direction: random
target:
  speed_kmh: [50.0, 100.0]
  speed_variation_length_m: 500.0
  brake_events_per_km: 1.5
  time_gap_s: [1.0, 2.6]
  time_gap_period_s: 60.0
traffic:
  oncoming:
    per_min: 5.0
    lane_offsets_m: [6.0]
    speed_kmh: [50.0, 100.0]
  same_direction:
    per_min: 2.0
    lane_offsets_m: [3.5]
    speed_delta_kmh: [8.0, 20.0]
  statics:
    spacing_m: 25.0
    lateral_offsets_m: [-5.5, 8.0]
