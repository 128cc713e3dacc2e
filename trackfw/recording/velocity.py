"""Conversion of detection velocities between the conventions of the recording format.

With ego heading psi, yaw rate omega, ego speed ``s`` along its x axis, ego and target
world positions and velocities p_E, p_T, v_E, v_T, and the object's ego-frame position
r = R(-psi) (p_T - p_E) = (x, y):

- ``relative_rate`` (the default and trackfw's internal convention) is dr/dt
  = R(-psi) (v_T - v_E) + omega * (y, -x);
- ``relative`` is R(-psi) (v_T - v_E) (no rotation term), so
  ``relative_rate = relative + omega * (y, -x)``;
- ``over_ground`` is R(-psi) v_T; with the ego velocity along its x axis,
  R(-psi) v_E = (s, 0), so ``relative = over_ground - (s, 0)``.

For a polar sensor (``range, azimuth, range_rate``) the rotation term is perpendicular
to the line of sight, so ``relative`` and ``relative_rate`` range rates are equal; an
``over_ground`` range rate is converted by subtracting the radial component of the ego
velocity, ``s * cos(azimuth)``.

All functions work on a whole batch of rows at once (one row per detection). The same
conversion for a whole Cartesian state ``[x, y, vx, vy]`` in matrix form ``z' = A z + b``
(what the tracker composes with its measurement and state maps) is
:func:`trackfw.geometry.affine_to_over_ground` and
:func:`trackfw.geometry.affine_to_relative_rate`, on the ground floor;
``tests/test_tracker.py`` checks that both forms agree.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from numpy.typing import ArrayLike, NDArray

from trackfw.recording.model import VelocityConvention

__all__ = ["conversion_requirements", "from_relative_rate", "to_relative_rate"]


def conversion_requirements(measures: Sequence[str], convention: VelocityConvention) -> list[str]:
    """Measurement columns needed to convert ``measures`` from ``convention``.

    Parameters
    ----------
    measures : sequence of str
        The sensor's measured columns.
    convention : {"relative_rate", "relative", "over_ground"}
        The sensor's velocity convention.

    Returns
    -------
    list of str
        Columns that the conversion needs but that ``measures`` lacks (empty when the
        conversion is possible).
    """
    m = set(measures)
    need: set[str] = set()
    if convention == "relative_rate":
        return []
    # vx gets omega * y, vy gets -omega * x (relative and over_ground alike).
    if "vx" in m:
        need.add("y")
    if "vy" in m:
        need.add("x")
    if convention == "over_ground" and "range_rate" in m:
        need.add("azimuth")
    return sorted(need - m)


def _convert(
    z: ArrayLike,
    measures: Sequence[str],
    convention: VelocityConvention,
    speed: ArrayLike,
    yaw_rate: ArrayLike,
    sign: float,
) -> NDArray[np.float64]:
    out = np.array(z, dtype=np.float64, copy=True)
    if convention == "relative_rate" or out.size == 0:
        return out
    if out.ndim != 2 or out.shape[1] != len(measures):
        raise ValueError(f"z must have shape (M, {len(measures)}) for measures {list(measures)}, "
                         f"got {out.shape}")
    missing = conversion_requirements(measures, convention)
    if missing:
        raise ValueError(f"converting {convention} velocities of measures {list(measures)} "
                         f"needs the columns {missing}")
    M = out.shape[0]
    s = np.broadcast_to(np.asarray(speed, dtype=np.float64), (M,))
    w = np.broadcast_to(np.asarray(yaw_rate, dtype=np.float64), (M,))
    col = {name: k for k, name in enumerate(measures)}
    # relative_rate = over_ground - (s, 0) + omega * (y, -x); relative drops the s term.
    ego_x = s if convention == "over_ground" else np.zeros(M)
    if "vx" in col:
        out[:, col["vx"]] += sign * (w * out[:, col["y"]] - ego_x)
    if "vy" in col:
        out[:, col["vy"]] += sign * (-w * out[:, col["x"]])
    if "range_rate" in col and convention == "over_ground":
        out[:, col["range_rate"]] += sign * (-s * np.cos(out[:, col["azimuth"]]))
    return out


def to_relative_rate(
    z: ArrayLike,
    measures: Sequence[str],
    convention: VelocityConvention,
    speed: ArrayLike,
    yaw_rate: ArrayLike,
) -> NDArray[np.float64]:
    """Convert measurements from ``convention`` to the ``relative_rate`` convention.

    Parameters
    ----------
    z : array_like, shape (M, m)
        Measurements, columns named by ``measures``. Positions are not changed.
    measures : sequence of str, length m
        Column names of ``z``.
    convention : {"relative_rate", "relative", "over_ground"}
        Convention of the velocities in ``z``.
    speed : array_like, shape (M,) or scalar
        Ego speed along its x axis at each row's time, m/s.
    yaw_rate : array_like, shape (M,) or scalar
        Ego yaw rate omega at each row's time, rad/s.

    Returns
    -------
    ndarray, shape (M, m)
        A new array with the velocity columns in ``relative_rate``.

    Raises
    ------
    ValueError
        If the conversion needs a column that ``measures`` lacks (for example ``vx``
        without ``y``; see :func:`conversion_requirements`).
    """
    return _convert(z, measures, convention, speed, yaw_rate, 1.0)


def from_relative_rate(
    z: ArrayLike,
    measures: Sequence[str],
    convention: VelocityConvention,
    speed: ArrayLike,
    yaw_rate: ArrayLike,
) -> NDArray[np.float64]:
    """Convert ``relative_rate`` measurements to ``convention``.

    The inverse of :func:`to_relative_rate`.

    Parameters are those of :func:`to_relative_rate`; ``z`` holds ``relative_rate``
    velocities and the result holds velocities in ``convention``.

    Returns
    -------
    ndarray, shape (M, m)
        A new array with the velocity columns in ``convention``.
    """
    return _convert(z, measures, convention, speed, yaw_rate, -1.0)
