x0: &l0 [lol, lol, lol, lol, lol, lol, lol, lol, lol]
x1: &l1 [*l0, *l0, *l0, *l0, *l0, *l0, *l0, *l0, *l0]
x2: &l2 [*l1, *l1, *l1, *l1, *l1, *l1, *l1, *l1, *l1]
x3: &l3 [*l2, *l2, *l2, *l2, *l2, *l2, *l2, *l2, *l2]
x4: &l4 [*l3, *l3, *l3, *l3, *l3, *l3, *l3, *l3, *l3]
x5: &l5 [*l4, *l4, *l4, *l4, *l4, *l4, *l4, *l4, *l4]
x6: &l6 [*l5, *l5, *l5, *l5, *l5, *l5, *l5, *l5, *l5]
x7: &l7 [*l6, *l6, *l6, *l6, *l6, *l6, *l6, *l6, *l6]
x8: &l8 [*l7, *l7, *l7, *l7, *l7, *l7, *l7, *l7, *l7]
format: trackfw-recording
version: 1
name: synthetic
description: synthetic drive for tests
sensors:
  lidar:
    kind: lidar
    rate_hz: 25.0
    fov_deg: [-180.0, 180.0]
    max_range_m: 200.0
    measures: [x, y, vx, vy]
    velocity: relative_rate
  radar:
    kind: radar
    rate_hz: 15.0
    fov_deg: [-28.0, 28.0]
    max_range_m: 200.0
    measures: [x, y, vx, vy]
    velocity: relative_rate
ego:
  rtk_antenna_m: [0.0, 0.0]
targets:
  0:
    reference_offset_m: [0.0, 0.0]
calibration_notes: *l8
