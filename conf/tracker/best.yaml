# The configuration that beats the paper (experiments/ablations/RESULTS.md, "best") and
# that users run: tracker=best_white (the paper's calibrated sensor noise with M-of-N
# management and coasting, gate-first GNN on the innovation covariance, the exact ego
# motion, an IMM of a coordinated turn and a stationary model, the radar's noise growing
# with range, a capped gate, a birth gate) with two additions for the identity of objects
# that leave every sensor's coverage (experiments/best/radar_errors.py and reid_reach.py
# chose them on seed-1 drives; scored on seed 0 in experiments/best/RESULTS.md):
# - the radar's velocity error as a Gauss-Markov state per track, in the angular frame:
#   along the line of sight in m/s, across it an azimuth rate in rad/s times the range
#   (docs/algorithm.md "Correlated sensor errors"); the law fitted on the seed-1 drives'
#   radar residuals beyond 100 m (experiments/best/radar_errors_fit.csv). A post 150 m
#   ahead that only the radar sees then stays in the IMM's stationary mode, instead of
#   "moving" sideways with the radar's slowly varying error and drifting away while it is
#   out of view;
# - re-identification of moving tracks (MOfNManagement.reidentify_probability): a track
#   confirmed in this frame takes the identity of the only lost track (kept, no longer
#   output) of a moving object within a 4-dof chi-square gate of it: an oncoming car
#   that leaves the radar's cone in a bend and comes back elsewhere keeps its identity;
#   the lost track's covariance widened by an unknown constant acceleration of 1 m/s^2
#   per axis over its gap (reidentify_accel_mps2: the car followed the road's curve while
#   unseen; chosen on seed-1 drives by experiments/best/reid_reach.py).
# Both run on the compiled path (trackfw.fast), about twice tracker=best_white's time a
# frame (experiments/runtime). Was tracker=best_reid.
defaults:
  - best_white
  - _self_

manager:
  reidentify_probability: 0.99999
  reidentify_min_speed_mps: 3.0
  reidentify_accel_mps2: 1.0
sensors:
  radar:
    error:
      _target_: trackfw.sensors.GaussMarkovError
      frame: angular
      columns: [vx, vy]
      variance: [0.1444, 0.000154]       # (m/s)^2 along, (rad/s)^2 across
      time_constant_s: [1.089, 1.449]
