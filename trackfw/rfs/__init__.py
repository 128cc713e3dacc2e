"""Random-finite-set trackers: a tracker family of their own (docs/rfs.md).

:class:`GaussianMixturePHD` (``tracker=gmphd``; Vo & Ma 2006) propagates a density over
sets of objects instead of a track table; :mod:`trackfw.rfs.base` says why it is not an
association component.
"""

from trackfw.rfs.base import RandomFiniteSetTracker
from trackfw.rfs.gmphd import GaussianMixturePHD, PHDState, phd_update, prune_and_merge

__all__ = ["GaussianMixturePHD", "PHDState", "RandomFiniteSetTracker", "phd_update",
           "prune_and_merge"]
