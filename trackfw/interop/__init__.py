"""Exports of a run's tracks and ground truth to the neighbours' formats.

- :mod:`trackfw.interop.stonesoup`: Stone Soup ``Track`` / ``GroundTruthPath`` objects,
  so that Stone Soup's metric generators and plotters run on a trackfw run (needs Stone
  Soup: the bench extra);
- :mod:`trackfw.interop.matlab`: a MATLAB-readable ``.mat`` file (``scipy.io.savemat``).

Both take the rows of ``tracks.parquet`` and ``ground_truth.parquet`` (docs/usage.md).
"""

from trackfw.interop.matlab import read_mat, write_mat

__all__ = ["read_mat", "write_mat"]
