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
