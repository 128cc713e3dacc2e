# @package tracker
# Greedy nearest neighbour, cheapest gated pair first.
associator:
  _target_: trackfw.association.NearestNeighbour
cost:                            # the assignment's cost (association=gnn_nll: the likelihood's)
  _target_: trackfw.association.MahalanobisCost
  covariance: predicted          # the paper's I^{k-1,t}; "innovation" for S = H P H^T + N_S
