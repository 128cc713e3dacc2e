# @package tracker
# The paper's: Hungarian assignment on the full cost matrix, then the gate.
associator:
  _target_: trackfw.association.GlobalNearestNeighbour
  gate: after
cost:                            # the assignment's cost (association=gnn_nll: the likelihood's)
  _target_: trackfw.association.MahalanobisCost
  covariance: predicted          # the paper's I^{k-1,t}; "innovation" for S = H P H^T + N_S
