# Track-oriented multiple hypothesis tracking (Blackman 2004; docs/association.md): the
# decisions are deferred over frames, so it owns association and track management and
# is a tracker of its own (trackfw.rfs.TrackOrientedMHT): the association, gating and
# management groups do not apply to it (it refuses any but their defaults). Constant
# velocity with continuous white-noise acceleration, the exact ego motion, the paper's
# calibrated sensor noise,
# the radar's growing with range (below).
#   trackfw-run tracker=mht
#   trackfw-run tracker=mht tracker.n_scan=50 tracker.max_hypotheses=100
defaults:
  - paper
  - _self_

_target_: trackfw.rfs.TrackOrientedMHT
detection_probability: 0.9     # p_D inside the frame's coverage (0 outside)
clutter_density: 1.0e-4        # beta_FA: false detections per m^2 (m/s)^2 of [x, y, vx, vy]
new_target_density: 1.0e-6     # beta_NT: new targets per m^2 (m/s)^2 per frame
gate_probability: 0.999        # chi-square gate of the track hypotheses on S
n_scan: 25                     # decisions older than this many frames are the best hypothesis'
max_hypotheses: 50             # N_h global hypotheses; hypothesis a spawns ceil(N_h p_a) (Murty)
hypothesis_threshold: 1.0e-3   # smallest global hypothesis probability kept
confirm_score: 6.9             # a track is confirmed at this log-likelihood ratio
delete_score_drop: 14.0        # ... and deleted when its score falls this far below its best
max_coast_s: 1.0               # ... or after this long without a detection, s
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
