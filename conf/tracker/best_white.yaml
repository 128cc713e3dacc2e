# tracker=best's filters, management and association with white sensor noise and no
# re-identification: tracker=best until it gained the radar's velocity error state and
# M-of-N's re-identification (conf/tracker/best.yaml), kept as the base the studies of
# experiments/best, bend_imm and correlated ran on and the configs derived from it. The
# paper's calibrated sensor noise, with M-of-N management and coasting, gate-first GNN on
# the innovation covariance, the exact ego motion, and an IMM of a coordinated turn and a
# stationary model (posts, signs and parked cars keep their place while out of every
# sensor's coverage); the radar's noise grows with range (its azimuth and azimuth-rate
# noise), the gate is capped at 9.34 m, a detection inside a kept track's position gate
# starts no track (no duplicates), and tracks out of every sensor's coverage are kept
# 20 s (output only within 0.89 s of a hit). Tuned on seed-1 drives for identity and MSE
# together (conf/tune/best.yaml, experiments/best/RESULTS.md).
# It states its stages itself (tracker comes after the stage groups in conf/config.yaml),
# so change them here or with tracker.<field>=... overrides.
defaults:
  - paper
  - _self_

cost:
  _target_: trackfw.association.MahalanobisCost
  covariance: innovation
gate:
  _target_: trackfw.gating.ChiSquareGate
  probability: 0.99
  covariance: innovation
  max_distance_m: 9.34    # a long-coasting track's ellipsoid would take the next post of a
                          # row (experiments/best/reentry.py)
associator:
  _target_: trackfw.association.GlobalNearestNeighbour
  gate: before
manager:
  _target_: trackfw.management.MOfNManagement
  confirm_hits: 3
  confirm_window: 5
  max_misses: 37          # consecutive misses inside the reporting sensor's coverage
  max_coast_s: 20.0       # without a hit (outside every coverage no frame counts a miss;
                          # experiments/best/births.py)
  report_coast_s: 0.89    # output a track only within this long of its last hit
  # a detection that no track took starts none inside a kept track's 2-dof position gate
  # (a track in the wrong IMM mode that missed its gate once would get a duplicate; the
  # cap as the gate's: experiments/best/births.py)
  birth_gate_probability: 0.99
  birth_gate_max_m: 9.34
ego:
  _target_: trackfw.ego.ExactEgoCompensation
sensors:
  lidar:
    # the calibrated N_S with the velocity variances x3 (its held, jumping velocities),
    # chosen on seed-1 drives by the grid this search replaced (git: experiments/best/tune.py)
    measurement_noise_var: [0.8277, 0.2111, 1.3401, 1.2942]
  radar:
    # the calibrated N_S plus the cross-range noise of an angle-measuring sensor, r^2 times:
    # the values of the trial experiments/best picks from the sweep of conf/tune/best.yaml
    azimuth_noise_var: 0.00035        # rad^2: (1.07 deg)^2 (the simulated radar's: 0.7 deg)
    azimuth_rate_noise_var: 0.00075   # (rad/s)^2: (1.57 deg/s)^2 (the simulated radar's
                                      # 0.7 deg/s, a slowly varying error: averages out less)
motion:
  # an IMM of a coordinated turn (moving objects) and a stationary model (posts, signs,
  # parked cars: experiments/best/RESULTS.md); they almost never switch. The stationary
  # model's random walk (with the gate's cap): the pick (trial 16 of 20) of the seeded
  # study of experiments/best/reentry.py on the seed-1 drives; its probability at birth,
  # 0.5 with the birth gate (the study's 0.0216 was chosen without it, when a likelier
  # stationary mode cost duplicates): experiments/best/births.py on seed-1 drives
  _target_: trackfw.motion.InteractingMultipleModel
  models:
    - _target_: trackfw.motion.ConstantTurn
      process_noise: continuous_white_noise
      accel_noise_psd: 0.5
      turn_rate_noise_psd: 0.05
    - _target_: trackfw.motion.Stationary
      process_noise: continuous_white_noise
      accel_noise_psd: 0.09639   # m^2/s
      velocity_var: 0.0001      # (m/s)^2
  transition_matrix: [[0.999999, 0.000001], [0.000001, 0.999999]]
  initial_probabilities: [0.5, 0.5]
  unmodelled_var: 0.01
