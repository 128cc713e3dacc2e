# @package tracker
# Joint probabilistic data association. It brings the gate its event likelihoods assume
# (chi-square on the innovation covariance at gate_probability,
# JointProbabilisticDataAssociation.required_gate), so the gating group does not apply to
# it. Clusters with more than max_exact_events joint events use the k_best most likely
# ones (Murty's algorithm).
associator:
  _target_: trackfw.association.JointProbabilisticDataAssociation
  detection_probability: 0.9
  gate_probability: 0.99
  clutter_density: 1.0e-4     # false detections per m^2 (m/s)^2 of [x, y, vx, vy] space
  method: exact               # exact (k-best beyond max_exact_events) or murty (always k-best)
  max_exact_events: 10000
  k_best: 100
cost:                            # not read by the association (its likelihoods are its own);
  _target_: trackfw.association.MahalanobisCost   # the tracker's cost stage, as with gnn
  covariance: predicted
