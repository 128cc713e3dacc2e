# @package tracker.motion
# IMM over a coordinated-turn model (moving objects) and a stationary one (posts, signs,
# parked cars: zero over-ground velocity, use with ego=exact); common state
# [x, y, vx, vy, omega]. The two almost never switch (an object does not start or stop
# being a post), so each keeps its prediction through long gaps in coverage.
_target_: trackfw.motion.InteractingMultipleModel
models:
  - _target_: trackfw.motion.ConstantTurn
    process_noise: continuous_white_noise
    accel_noise_psd: 0.5
    turn_rate_noise_psd: 0.05
  - _target_: trackfw.motion.Stationary
    process_noise: continuous_white_noise
    accel_noise_psd: 0.01     # m^2/s: the position's random walk
    velocity_var: 0.0001      # (m/s)^2
transition_matrix: [[0.999999, 0.000001], [0.000001, 0.999999]]
initial_probabilities: [0.8, 0.2]
unmodelled_var: 0.01
