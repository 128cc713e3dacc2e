# @package tracker
# Joint probabilistic data association, with the gate it needs: chi-square on the
# innovation covariance at the probability P_G the event likelihoods assume (this option
# sets both). Clusters with more than max_exact_events joint events use the k_best most
# likely ones (Murty's algorithm).
associator:
  _target_: trackfw.association.JointProbabilisticDataAssociation
  detection_probability: 0.9
  gate_probability: 0.99
  clutter_density: 1.0e-4     # false detections per m^2 (m/s)^2 of [x, y, vx, vy] space
  method: exact               # exact (k-best beyond max_exact_events) or murty (always k-best)
  max_exact_events: 10000
  k_best: 100
gate:
  _target_: trackfw.gating.ChiSquareGate
  probability: 0.99
  covariance: innovation
