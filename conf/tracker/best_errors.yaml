# tracker=best with the lidar's reference-point error as a per-track Gauss-Markov
# state along and across the line of sight (the block of conf/tracker/correlated.yaml,
# calibrated and tuned on seed-1 drives by experiments/correlated/run.py: the box's
# reference point wanders along the car for seconds), its white N_S on x and y, and
# tracker=best's velocity noise. Issue 17's candidate: on the seed-1 drives it is the
# only row of experiments/best/radar_errors.py below the better raw sensor on all 8
# components, with the fewest identity switches on the bend; it localises the other
# objects less well (HOTA, GOSPA: the lidar's error law is the followed car's). Scored on
# seed 0 in experiments/best/RESULTS.md. The compiled path, as tracker=best.
# Its re-identification takes the mutually likeliest lost track in its gate rather than
# only a lost track alone in it (MOfNManagement.reidentify_choice; chosen by
# experiments/best/reid_choice.py on the seed-1 drives: 0.94 -> 0.78 identity switches a
# minute, highway and bend summed, HOTA within 0.0002; the same rule picks it for
# tracker=best, 1.09 -> 0.94, which does not ship it yet: see experiments/best/RESULTS.md).
# It also re-identifies roadside objects: a slow track confirmed in this frame takes the
# identity of the nearest slow lost track within 2 m, the position of a slow IMM model
# counting (MOfNManagement.reidentify_static_max_m; chosen by
# experiments/best/reid_static.py on 20 seed-1 highway and bend runs: 1.26 -> 1.20
# identity switches a minute summed, HOTA within 0.0001; the same rule picks 2 m for
# tracker=best, 1.20 -> 1.15, which does not ship it yet). And a slow tentative track
# (below 3 m/s) that reaches confirmation inside the birth gate of a slow kept confirmed
# track not hit in the same frame is deleted, not confirmed: a duplicate born at a stray
# detection that converged onto a post's track (MOfNManagement.confirm_gate and
# confirm_gate_max_speed_mps; chosen by experiments/best/confirm_gate.py on 20 seed-1
# highway and bend runs: 1.20 -> 0.98 identity switches a minute summed, HOTA +0.0003,
# the same at any speed; the same rule picks it for tracker=best, which does not ship it
# yet).
defaults:
  - best
  - _self_

manager:
  reidentify_choice: likeliest
  reidentify_static_max_m: 2.0
  confirm_gate: true
  confirm_gate_max_speed_mps: 3.0

sensors:
  lidar:
    measurement_noise_var: [0.003284, 0.0009152, 1.3401, 1.2942]
    error:
      _target_: trackfw.sensors.GaussMarkovError
      frame: line_of_sight
      columns: [x, y]
      mean: [-0.3129, 0.05501]
      variance: [0.1689, 0.04706]
      time_constant_s: [5.458, 3.356]
      association_margin: 17.4
