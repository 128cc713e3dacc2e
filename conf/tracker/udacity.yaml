# The best trackfw configuration on the Udacity lidar/radar log (docs/nonlinear.md,
# experiments/udacity/RESULTS.md): constant turn, the polar radar by UKF, one target
# (every pair admitted, confirmed at its first hit, never deleted). Noise tuned on that
# same log by the Optuna studies of experiments/udacity/run.py (its CTParams defaults); the
# measurement noises here are the filter's assumption, not the log's (0.15 m; 0.3 m,
# 0.03 rad, 0.3 m/s). Run it:
#   trackfw-convert udacity data/udacity/obj_pose-laser-radar-synthetic-input.txt /tmp/udacity
#   trackfw-run data.path=/tmp/udacity tracker=udacity
defaults:             # the stage groups this option replaces (the key is how
                      # conf/config.yaml's defaults list names them)
  - override /gating@_global_.gating: euclidean
  - override /management@_global_.management: m_of_n
  - override /motion@_global_.motion: ct
  - _self_

_target_: trackfw.Tracker
cost:
  _target_: trackfw.association.MahalanobisCost
  covariance: innovation
gate:
  max_distance_m: 1.0e9
manager:
  confirm_hits: 1
  confirm_window: 1
  max_misses: 1000000000
  max_coast_s: 1.0e9
motion:
  accel_noise_psd: 0.04           # (m/s^2)^2/Hz per axis
  turn_rate_noise_psd: 0.007      # (rad/s^2)^2/Hz
  birth_var:
    omega: 0.03                   # (rad/s)^2
sensors:
  lidar:
    _target_: trackfw.sensors.LinearSensor
    measurement_noise_var: [0.0225, 0.0225]          # (0.15 m)^2
    unmeasured_var: 15.0                             # (m/s)^2: the velocity at birth
  radar:
    _target_: trackfw.sensors.PolarRadar
    method: ukf
    measurement_noise_var: [0.25, 0.000441, 0.0625]  # (0.5 m)^2, (0.021 rad)^2, (0.25 m/s)^2
    unmeasured_var: 15.0
