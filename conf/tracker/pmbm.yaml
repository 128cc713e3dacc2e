# The track-oriented Poisson multi-Bernoulli mixture filter (Garcia-Fernandez, Williams,
# Granstrom & Svensson 2018; docs/rfs.md): a tracker family of its own (trackfw.rfs), so
# the association, gating and management groups do not apply to it (it refuses any but
# their defaults). Constant velocity with continuous white-noise acceleration, the exact
# ego motion, the paper's calibrated sensor noise.
#   trackfw-run tracker=pmbm
#   trackfw-run tracker=pmbm tracker.max_hypotheses=50 tracker.detection_probability=0.95
defaults:
  - paper
  - _self_

_target_: trackfw.rfs.PoissonMultiBernoulliMixture
detection_probability: 0.9     # p_D inside the frame's coverage (0 outside)
survival_probability: 0.99     # p_S per prediction
clutter_density: 1.0e-4        # lambda_c: false detections per m^2 (m/s)^2 of [x, y, vx, vy]
birth_weight: 0.01             # each unexplained detection adds a PPP component of this weight
gate_probability: 0.999        # chi-square gate of the single-target hypotheses on S
max_hypotheses: 20             # N_h global hypotheses; hypothesis a spawns ceil(N_h w_a) (Murty)
hypothesis_threshold: 1.0e-3   # smallest normalised global hypothesis weight kept
existence_threshold: 1.0e-4    # Bernoullis below this existence probability are dropped
estimation_threshold: 0.5      # report the best hypothesis' Bernoullis with r above this
prune_threshold: 1.0e-5        # the PPP's reduction (as tracker=gmphd's)
merge_threshold: 4.0
max_components: 1000
ego:
  _target_: trackfw.ego.ExactEgoCompensation
motion:
  _target_: trackfw.motion.ConstantVelocity
  process_noise: continuous_white_noise
  accel_noise_psd: 0.5
