# The Gaussian-mixture PHD filter (Vo & Ma 2006; docs/rfs.md): a tracker family of its
# own (trackfw.rfs), so the association, gating and management groups do not apply to it
# (it refuses any but their defaults). Constant velocity with continuous white-noise
# acceleration, the exact ego motion, the paper's calibrated sensor noise,
# the radar's growing with range (below).
#   trackfw-run tracker=gmphd
#   trackfw-run tracker=gmphd tracker.detection_probability=0.95 tracker.merge_threshold=9
defaults:
  - paper
  - _self_

_target_: trackfw.rfs.GaussianMixturePHD
detection_probability: 0.9     # p_D inside the frame's coverage (0 outside)
survival_probability: 0.99     # p_S per prediction
clutter_density: 1.0e-4        # kappa: false detections per m^2 (m/s)^2 of [x, y, vx, vy]
birth_weight: 0.01             # each unexplained detection spawns a birth of this weight
prune_threshold: 1.0e-5        # T (Vo & Ma, Table II)
merge_threshold: 4.0           # U: squared Mahalanobis distance
max_components: 1000           # J_max
extraction_threshold: 0.5      # components with w > 0.5 are the estimates (Table III)
report_coast_s: 1.0            # and detected within this long, s (null: no limit): outside
                               # coverage only p_S lowers w (experiments/kitti/RESULTS.md)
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
