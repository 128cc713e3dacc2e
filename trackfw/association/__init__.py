"""Association: which detection updates which track.

Bases: :class:`Cost` (verb ``cost``: a cost per candidate pair) and :class:`Associator`
(verb ``associate``: the association from the pairs, their costs and the gate's mask).
Both see a :class:`PairSet` only, never the track table.
"""

from trackfw.association.base import Association, Associator, Cost
from trackfw.association.cost import MahalanobisCost, NegLogLikelihoodCost
from trackfw.association.gnn import GlobalNearestNeighbour, assign_by_clusters
from trackfw.association.jpda import JointProbabilisticDataAssociation
from trackfw.association.nn import NearestNeighbour
from trackfw.association.pda import ProbabilisticDataAssociation
from trackfw.pairs import PairSet

__all__ = ["Association", "Associator", "Cost", "MahalanobisCost", "NegLogLikelihoodCost",
           "GlobalNearestNeighbour",
           "NearestNeighbour", "PairSet", "ProbabilisticDataAssociation", "assign_by_clusters",
           "JointProbabilisticDataAssociation"]
