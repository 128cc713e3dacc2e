# tracker=best_white with correlated sensor errors (issue 17, docs/algorithm.md
# "Correlated sensor errors"): per track, Gauss-Markov error states of the lidar's
# and the radar's reference point along / across the line of sight, from
# trackfw-calibrate errors=true error_frame=line_of_sight on seed-1 drives, scaled by
# the pick of a seeded Optuna study on the same drives. Written by
#   python experiments/correlated/run.py     (experiments/correlated/RESULTS.md)
# scales: error_var_scale 0.514213, time_constant_scale 1.58583, lidar_velocity_var_scale 1.80002, association_margin 17.4002
defaults:
  - best_white
  - _self_
motion:
  _target_: trackfw.motion.InteractingMultipleModel
  models:
  - _target_: trackfw.motion.ConstantVelocity
    process_noise: continuous_white_noise
    accel_noise_psd: 0.5
  - _target_: trackfw.motion.ConstantTurn
    process_noise: continuous_white_noise
    accel_noise_psd: 0.5
    turn_rate_noise_psd: 0.05
  transition_matrix:
  - - 0.95
    - 0.05
  - - 0.05
    - 0.95
  initial_probabilities:
  - 0.5
  - 0.5
  unmodelled_var: 0.01
gate:
  max_distance_m: null
manager:
  max_coast_s: 14.6
  birth_gate_probability: null
  birth_gate_max_m: null
sensors:
  lidar:
    _target_: trackfw.sensors.LinearSensor
    process_noise_var:
    - 0.001191
    - 0.002681
    - 0.01058
    - 0.01653
    measurement_noise_var:
    - 0.003284
    - 0.0009152
    - 2.412
    - 2.33
    error:
      _target_: trackfw.sensors.GaussMarkovError
      frame: line_of_sight
      columns:
      - x
      - y
      mean:
      - -0.3129
      - 0.05501
      variance:
      - 0.1689
      - 0.04706
      time_constant_s:
      - 5.458
      - 3.356
      association_margin: 17.4
  radar:
    _target_: trackfw.sensors.LinearSensor
    process_noise_var:
    - 0.001587
    - 0.003629
    - 0.01419
    - 0.0212
    measurement_noise_var:
    - 0.004986
    - 0.07722
    - 0.001442
    - 0.002042
    azimuth_noise_var: 0.00035
    azimuth_rate_noise_var: 0.00075
    error:
      _target_: trackfw.sensors.GaussMarkovError
      frame: line_of_sight
      columns:
      - x
      - y
      - vx
      - vy
      mean:
      - -0.01869
      - 0.1768
      - -0.02066
      - -0.1079
      variance:
      - 0.2564
      - 0.1474
      - 0.07415
      - 0.105
      time_constant_s:
      - 1.587
      - 1.174
      - 1.865
      - 1.836
      association_margin: 17.4
