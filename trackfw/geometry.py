"""Plane geometry of the ego frame: the ground floor under the tracker and its stages.

Pure functions on arrays and the names of the measured quantities, with no knowledge of
components, recordings or files:

- :func:`in_coverage`: which positions a sensor's azimuth interval and range cover (the
  track managers count a miss only inside it);
- :func:`frame_rotation`: the block rotation of every planar pair of a state (the ego
  compensations rotate the old ego frame into the new one with it);
- :func:`affine_to_over_ground` and :func:`affine_to_relative_rate`: the conversion of a
  Cartesian state ``[x, y, vx, vy]`` between the ``relative_rate`` velocity (``dr/dt`` of
  the ego frame, the recording format's convention) and the target's ``over_ground``
  velocity in the ego frame, as ``z' = A z + b`` with ``A = [[I, 0], [-omega J, I]]``,
  ``J = [[0, 1], [-1, 0]]``, ``b = (0, 0, s, 0)`` (ego speed ``s``, yaw rate ``omega``).
  The tracker composes them with its state and measurement maps;
  :mod:`trackfw.recording.velocity` converts detection columns with the same relations,
  and ``tests/test_tracker.py`` checks that both forms agree.
"""

from __future__ import annotations

from functools import lru_cache
from typing import Literal

import numpy as np
from numpy.typing import NDArray

__all__ = ["CARTESIAN_COLUMNS", "POLAR_COLUMNS", "VelocityFrame", "affine_to_over_ground",
           "affine_to_relative_rate", "frame_rotation", "in_coverage"]

#: The quantities a detection measures in the ego frame: Cartesian (m, m/s) and polar
#: (m, rad, m/s), in their canonical order (the recording format's measurement columns).
CARTESIAN_COLUMNS = ("x", "y", "vx", "vy")
POLAR_COLUMNS = ("range", "azimuth", "range_rate")

#: The frame of a tracking state's velocity: the target's over-ground velocity in the ego
#: frame, or ``dr/dt`` of the ego frame (the recording format's ``relative_rate``).
VelocityFrame = Literal["over_ground", "relative_rate"]

#: the planar pairs of a state that rotate together (position, velocity, acceleration)
_PLANAR_PAIRS = (("x", "y"), ("vx", "vy"), ("ax", "ay"))


def in_coverage(x: NDArray[np.float64], fov_deg: tuple[float, float],
                max_range_m: float) -> NDArray[np.bool_]:
    """Whether positions ``x[:, 0:2]`` (N, >= 2; m, ego frame) lie inside the azimuth
    interval ``fov_deg`` (deg, ``lo <= hi``, either end may pass +-180) and within
    ``max_range_m``; (N,) bool."""
    az = np.degrees(np.arctan2(x[:, 1], x[:, 0]))
    rng = np.hypot(x[:, 0], x[:, 1])
    lo, hi = fov_deg
    inside = ((az >= lo) & (az <= hi)) | ((az + 360.0 >= lo) & (az + 360.0 <= hi)) | (
        (az - 360.0 >= lo) & (az - 360.0 <= hi))
    return np.asarray(inside & (rng <= max_range_m))


def frame_rotation(state_names: tuple[str, ...], angle: float) -> NDArray[np.float64]:
    """(n, n) block rotation ``R(angle)`` (rad, counter-clockwise) of every planar pair
    (``x, y``; ``vx, vy``; ``ax, ay``) of a state named ``state_names``; the identity on
    the other components."""
    n = len(state_names)
    T = np.eye(n)
    c, s = np.cos(angle), np.sin(angle)
    for a, b in _PLANAR_PAIRS:
        if a in state_names and b in state_names:
            i, j = state_names.index(a), state_names.index(b)
            T[i, i], T[i, j], T[j, i], T[j, j] = c, -s, s, c
    return T


def _read_only(A: NDArray[np.float64],
               b: NDArray[np.float64]) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    A.flags.writeable = b.flags.writeable = False
    return A, b


@lru_cache(maxsize=64)
def affine_to_over_ground(speed_mps: float,
                          yaw_rate_rps: float) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """``(A, b)`` mapping a state ``[x, y, vx, vy]`` from ``relative_rate`` to
    ``over_ground``: :func:`trackfw.recording.velocity.from_relative_rate` with
    ``measures = [x, y, vx, vy]`` and ``convention = "over_ground"``, as ``A @ z + b``.
    Cached by value, read only (the tracker asks for it every frame)."""
    w = yaw_rate_rps
    A = np.eye(4)
    A[2, 1] = -w          # vx_og = vx - w y + s
    A[3, 0] = w           # vy_og = vy + w x
    return _read_only(A, np.array([0.0, 0.0, speed_mps, 0.0]))


@lru_cache(maxsize=64)
def affine_to_relative_rate(speed_mps: float,
                            yaw_rate_rps: float) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """``(A, b)`` mapping ``[x, y, vx, vy]`` from ``over_ground`` to ``relative_rate``
    (the inverse of :func:`affine_to_over_ground`;
    :func:`trackfw.recording.velocity.to_relative_rate` as ``A @ z + b``). Cached by
    value, read only."""
    w = yaw_rate_rps
    A = np.eye(4)
    A[2, 1] = w
    A[3, 0] = -w
    return _read_only(A, np.array([0.0, 0.0, -speed_mps, 0.0]))
