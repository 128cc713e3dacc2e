# @package tracker
# Gate-first Hungarian assignment (as gnn_gate_first) on the Gaussian negative
# log-likelihood d2 + log|S| instead of d2: a track with a large covariance no longer
# wins detections from its neighbours (experiments/crossing/RESULTS.md).
associator:
  _target_: trackfw.association.GlobalNearestNeighbour
  gate: before
cost:
  _target_: trackfw.association.NegLogLikelihoodCost
  covariance: innovation
