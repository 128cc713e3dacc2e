"""Random-finite-set trackers: a tracker family of their own (docs/rfs.md).

:class:`GaussianMixturePHD` (``tracker=gmphd``; Vo & Ma 2006) and
:class:`PoissonMultiBernoulliMixture` (``tracker=pmbm``; Williams 2015,
Garcia-Fernandez, Williams, Granstrom & Svensson 2018) propagate a density over sets of
objects instead of a track table; :mod:`trackfw.rfs.base` says why they are not
association components.
"""

from trackfw.rfs.base import DeferredDecisionTracker, RandomFiniteSetTracker
from trackfw.rfs.gmphd import GaussianMixturePHD, PHDState, phd_update, prune_and_merge
from trackfw.rfs.mht import MHTState, TrackOrientedMHT
from trackfw.rfs.pmbm import PMBMState, PoissonMultiBernoulliMixture, k_best_assignments

__all__ = ["DeferredDecisionTracker", "GaussianMixturePHD", "MHTState", "PHDState", "PMBMState",
           "PoissonMultiBernoulliMixture", "RandomFiniteSetTracker", "TrackOrientedMHT",
           "k_best_assignments", "phd_update", "prune_and_merge"]
