# The track-oriented MHT (tracker=mht, trackfw.rfs.TrackOrientedMHT; docs/association.md)
# with tracker=best's models: its IMM of a coordinated turn and a stationary model, the
# radar's velocity error as a Gauss-Markov state per track, the radar's noise growing
# with range, the exact ego motion, and the same kind of track management: a birth gate,
# deletion of a second track on one object, 20 s of coasting out of coverage, output
# only within 0.89 s of the last detection. The scores' parameters were chosen on seed-1
# highway and bend drives (the ablations score seed 0): clutter density 1e-5 (not 1e-4),
# confirmation at a score of 3, deletion 60 below the best score (a radar dropout of
# ~1.5 s does not delete a track: tracker=best keeps one through 37 misses), deletion
# of a tentative track 0.25 s after its last detection.
#   trackfw-run tracker=mht_best
#   trackfw-run tracker=mht_best scenario=bend tracker.max_hypotheses=100
defaults:
  - paper
  - _self_

_target_: trackfw.rfs.TrackOrientedMHT
detection_probability: 0.9     # p_D inside the frame's coverage (0 outside)
clutter_density: 1.0e-5        # beta_FA: false detections per m^2 (m/s)^2 of [x, y, vx, vy]
new_target_density: 1.0e-6     # beta_NT: new targets per m^2 (m/s)^2 per frame
gate_probability: 0.999        # chi-square gate of the track hypotheses on S
n_scan: 25                     # decisions older than this many frames are the best hypothesis'
max_hypotheses: 50             # N_h global hypotheses; hypothesis a spawns ceil(N_h p_a) (Murty)
hypothesis_threshold: 1.0e-3   # smallest global hypothesis probability kept
confirm_score: 3.0             # a track is confirmed at this log-likelihood ratio
delete_score_drop: 60.0        # ... and deleted when its score falls this far below its best
max_coast_s: 20.0              # ... or after this long without a detection, s (outside every
                               # coverage p_D = 0: the score does not fall)
tentative_max_coast_s: 0.25    # a tentative track after this long without one, s (else one
                               # that left the coverage lived 20 s, its covariance growing)
report_coast_s: 0.89           # output a confirmed track only within this long of its last hit
birth_gate_probability: 0.99   # no new track from a detection inside this position gate of a
birth_gate_max_m: 9.34         # confirmed track (and this near it): tracker=best's birth gate
duplicate_gate_probability: 0.99  # of two confirmed tracks this close on x, y, vx, vy, the
                                  # younger's hypothesis is deleted
ego:
  _target_: trackfw.ego.ExactEgoCompensation
motion:                        # tracker=best's (conf/tracker/best_white.yaml)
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
sensors:                       # tracker=best's (conf/tracker/best_white.yaml, best.yaml)
  lidar:
    measurement_noise_var: [0.8277, 0.2111, 1.3401, 1.2942]
  radar:
    azimuth_noise_var: 0.00035        # rad^2
    azimuth_rate_noise_var: 0.00075   # (rad/s)^2
    error:
      _target_: trackfw.sensors.GaussMarkovError
      frame: angular
      columns: [vx, vy]
      variance: [0.1444, 0.000154]       # (m/s)^2 along, (rad/s)^2 across
      time_constant_s: [1.089, 1.449]
# tracker=best's re-identification (conf/tracker/best.yaml): a track confirmed in this
# frame takes the identity of a lost one (confirmed, not output for report_coast_s) of a
# moving object inside this 4-dof gate, the lost one's covariance grown over its gap
reidentify_probability: 0.99999
reidentify_min_speed_mps: 3.0
reidentify_accel_mps2: 1.0
