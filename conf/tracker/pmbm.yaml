# The track-oriented Poisson multi-Bernoulli mixture filter (Garcia-Fernandez, Williams,
# Granstrom & Svensson 2018; docs/rfs.md): a tracker family of its own (trackfw.rfs), so
# the association, gating and management groups do not apply to it (it refuses any but
# their defaults). Constant velocity with continuous white-noise acceleration, the exact
# ego motion, the paper's calibrated sensor noise,
# the radar's growing with range (below).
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
report_coast_s: 1.0            # and detected within this long, s (null: no limit): outside
                               # coverage only p_S lowers r (a certain object stays above 0.5 for
                               # 68 predictions: 6.8 s of a 10 Hz sensor). KITTI, training half:
                               # MOTA -0.247 -> 0.815 (experiments/kitti/RESULTS.md)
prune_threshold: 1.0e-5        # the PPP's reduction (as tracker=gmphd's)
merge_threshold: 4.0
max_components: 1000
ego:
  _target_: trackfw.ego.ExactEgoCompensation
motion:
  _target_: trackfw.motion.ConstantVelocity
  process_noise: continuous_white_noise
  accel_noise_psd: 0.5
sensors:
  radar:
    # the cross-range noise of an angle-measuring sensor, r^2 times (tracker=best's values,
    # tuned on the seed-1 drives: conf/tracker/best.yaml); on one seed-1 bend drive it
    # halves the identity switches and takes GOSPA from about 3.0-3.5 to 2.8-2.9
    # (experiments/ablations/RESULTS.md, deferred)
    azimuth_noise_var: 0.00035        # rad^2
    azimuth_rate_noise_var: 0.00075   # (rad/s)^2
