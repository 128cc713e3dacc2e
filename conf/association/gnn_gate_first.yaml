# @package tracker
# Hungarian assignment over gated pairs only (max-cardinality, then min-cost).
associator:
  _target_: trackfw.association.GlobalNearestNeighbour
  gate: before
cost:                            # the assignment's cost (association=gnn_nll: the likelihood's)
  _target_: trackfw.association.MahalanobisCost
  covariance: predicted          # the paper's I^{k-1,t}; "innovation" for S = H P H^T + N_S
