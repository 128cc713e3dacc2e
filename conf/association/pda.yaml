# @package tracker
# Probabilistic data association. It brings the gate its weights assume (chi-square on
# the innovation covariance at gate_probability, ProbabilisticDataAssociation.required_gate),
# so the gating group does not apply to it.
associator:
  _target_: trackfw.association.ProbabilisticDataAssociation
  detection_probability: 0.9
  gate_probability: 0.99
  clutter_density: 1.0e-4     # false detections per m^2 (m/s)^2 of [x, y, vx, vy] space
cost:                            # not read by the association (its likelihoods are its own);
  _target_: trackfw.association.MahalanobisCost   # the tracker's cost stage, as with gnn
  covariance: predicted
