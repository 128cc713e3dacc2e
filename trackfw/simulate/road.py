"""The road: a centre line built from a curvature profile, integrated exactly.

The curvature ``kappa(s)`` (1/m, positive turning left) is piecewise constant on a grid of
arc-length steps ``ds``. On each step the centre line is a circular arc, so heading and
position follow in closed form (no Euler drift):

    theta(s_i + h) = theta_i + kappa_i h
    p(s_i + h)     = p_i + h sinc(kappa_i h / (2 pi)) (cos, sin)(theta_i + kappa_i h / 2)

with ``sinc(x) = sin(pi x) / (pi x)`` (the chord of the arc). The reference line of the
road is the centre of the ego lane; other lanes and roadside objects are at constant
lateral offsets ``d`` (left positive) from it. Its parameters: :class:`RoadConfig`
(``scenario.road``).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np
from numpy.typing import NDArray
from pydantic import Field, NonNegativeFloat

from trackfw.simulate.params import Frozen, NonNegativeRange, PositiveRange

__all__ = ["Road", "RoadConfig", "RoadPoints", "build_road", "curvature_profile"]

FloatArray = NDArray[np.float64]


class RoadConfig(Frozen):
    """The road, built from a curvature profile (see :mod:`trackfw.simulate.road`).

    The road alternates straight sections and curves of constant radius joined by
    linear curvature transitions (clothoids). Lengths and radii are drawn uniformly in
    the given intervals. The road is drawn once per seed and shared by all
    repetitions of a scenario: each repetition drives the same portion of road.

    Attributes
    ----------
    curve_radius_m : [min, max]
        Radius of the constant-curvature part of a curve, m.
    curve_length_m : [min, max]
        Arc length of the constant-curvature part of a curve, m.
    straight_length_m : [min, max]
        Length of the straight section between two curves, m.
    transition_length_m : float
        Length of the linear curvature ramp at each end of a curve, m.
    turn_direction : {"alternate", "random"}
        Successive curves turn left and right alternately, or each at random.
    start_heading_deg : float or None
        Heading of the road at the ego's start point, degrees counter-clockwise from
        east; None draws it uniformly.
    step_m : float
        Arc-length step of the curvature profile, m. The profile is constant on each
        step and each step is integrated exactly as a circular arc.
    """

    curve_radius_m: PositiveRange = (1000.0, 3000.0)
    curve_length_m: PositiveRange = (150.0, 500.0)
    straight_length_m: NonNegativeRange = (100.0, 400.0)
    transition_length_m: NonNegativeFloat = 80.0
    turn_direction: Literal["alternate", "random"] = "alternate"
    start_heading_deg: float | None = None
    step_m: float = Field(default=0.5, gt=0.0, le=5.0)


@dataclass(frozen=True)
class RoadPoints:
    """Road geometry at a batch of arc lengths (all arrays of one shape).

    Attributes
    ----------
    east, north : ndarray
        Centre-line position, m.
    theta : ndarray
        Centre-line heading, rad, counter-clockwise from east (continuous branch).
    kappa : ndarray
        Curvature, 1/m.
    on_road : ndarray of bool
        Whether ``s`` lies inside the built road.
    """

    east: FloatArray
    north: FloatArray
    theta: FloatArray
    kappa: FloatArray
    on_road: NDArray[np.bool_]


@dataclass(frozen=True)
class Road:
    """A road centre line on an arc-length grid.

    Attributes
    ----------
    s0 : float
        Arc length of the first grid node, m (negative: the road starts behind the ego's
        start point, which is at ``s = 0``, east = north = 0).
    ds : float
        Grid step, m.
    kappa : ndarray, shape (N,)
        Curvature on ``[s0 + i ds, s0 + (i + 1) ds)``, 1/m.
    theta : ndarray, shape (N + 1,)
        Heading at the grid nodes, rad.
    east, north : ndarray, shape (N + 1,)
        Position of the grid nodes, m.
    """

    s0: float
    ds: float
    kappa: FloatArray
    theta: FloatArray
    east: FloatArray
    north: FloatArray

    @property
    def s_end(self) -> float:
        """Arc length of the last grid node, m."""
        return self.s0 + self.ds * len(self.kappa)

    def at(self, s: FloatArray) -> RoadPoints:
        """Evaluate the centre line at arc lengths ``s`` (any shape), exactly.

        Arc lengths outside ``[s0, s_end]`` are clamped to the road's ends and flagged
        in ``on_road``.
        """
        s = np.asarray(s, dtype=np.float64)
        on_road = (s >= self.s0) & (s <= self.s_end)
        sc = np.clip(s, self.s0, self.s_end)
        i = np.clip(((sc - self.s0) / self.ds).astype(np.int64), 0, len(self.kappa) - 1)
        h = sc - (self.s0 + i * self.ds)
        k = self.kappa[i]
        th = self.theta[i]
        chord = h * np.sinc(k * h / (2.0 * np.pi))
        mid = th + 0.5 * k * h
        return RoadPoints(
            east=self.east[i] + chord * np.cos(mid),
            north=self.north[i] + chord * np.sin(mid),
            theta=th + k * h,
            kappa=k,
            on_road=on_road,
        )

    def offset_points(self, s: FloatArray, d: FloatArray) -> tuple[FloatArray, FloatArray]:
        """World position of the points at arc length ``s`` and lateral offset ``d``, m."""
        p = self.at(s)
        return p.east - d * np.sin(p.theta), p.north + d * np.cos(p.theta)


def curvature_profile(config: RoadConfig, s_start: float, length: float,
                      rng: np.random.Generator) -> FloatArray:
    """Draw a curvature profile on the grid ``s_start + i * step_m``.

    Straights and curves alternate, starting with a straight of random phase. A curve
    ramps its curvature linearly over ``transition_length_m``, holds ``1 / radius`` over
    its length and ramps back. The draws happen section by section from ``s_start``,
    so a longer road has the same beginning.

    Parameters
    ----------
    config : RoadConfig
        Section lengths, radii and turning rule.
    s_start : float
        Arc length of the first grid node, m.
    length : float
        Length to cover, m.
    rng : numpy.random.Generator
        Source of all draws.

    Returns
    -------
    ndarray, shape (N,)
        Curvature of each step, 1/m (value at the step's midpoint).
    """
    ds = config.step_m
    n = int(np.ceil(length / ds))
    s_mid = s_start + (np.arange(n) + 0.5) * ds
    kappa = np.zeros(n)
    pos = s_start - rng.uniform(0.0, max(config.straight_length_m[1], ds))
    sign = 1.0 if rng.random() < 0.5 else -1.0
    end = s_start + n * ds
    ramp = config.transition_length_m
    while pos < end:
        pos += rng.uniform(*config.straight_length_m)
        radius = rng.uniform(*config.curve_radius_m)
        hold = rng.uniform(*config.curve_length_m)
        if config.turn_direction == "random":
            sign = 1.0 if rng.random() < 0.5 else -1.0
        k_max = sign / radius
        # trapezoid: 0 -> k_max over ramp, hold, k_max -> 0 over ramp
        a, b, c, e = pos, pos + ramp, pos + ramp + hold, pos + 2 * ramp + hold
        lo, hi = np.searchsorted(s_mid, [a, e])
        seg = s_mid[lo:hi]
        if ramp > 0:
            shape = np.clip(np.minimum((seg - a) / ramp, (e - seg) / ramp), 0.0, 1.0)
        else:
            shape = ((seg >= b) & (seg <= c)).astype(np.float64)
        kappa[lo:hi] = k_max * shape
        pos = e
        if config.turn_direction == "alternate":
            sign = -sign
    return kappa


def build_road(config: RoadConfig, s_min: float, s_max: float,
               rng: np.random.Generator) -> Road:
    """Build the road from ``s_min`` to ``s_max`` with the point ``s = 0`` at the origin.

    Parameters
    ----------
    config : RoadConfig
        Road parameters.
    s_min, s_max : float
        Arc-length interval to build, m (``s_min < 0 < s_max``).
    rng : numpy.random.Generator
        Source of the curvature profile and the start heading.

    Returns
    -------
    Road
    """
    ds = config.step_m
    n_back = int(np.ceil(-s_min / ds))
    n_fwd = int(np.ceil(s_max / ds))
    s0 = -n_back * ds
    heading0 = (np.deg2rad(config.start_heading_deg) if config.start_heading_deg is not None
                else rng.uniform(-np.pi, np.pi))
    kappa = curvature_profile(config, s0, (n_back + n_fwd) * ds, rng)
    dth = kappa * ds
    theta = np.concatenate(([0.0], np.cumsum(dth)))
    chord = ds * np.sinc(dth / (2.0 * np.pi))
    mid = theta[:-1] + 0.5 * dth
    east = np.concatenate(([0.0], np.cumsum(chord * np.cos(mid))))
    north = np.concatenate(([0.0], np.cumsum(chord * np.sin(mid))))
    # shift and rotate so that node n_back (s = 0) is the origin with heading heading0
    rot = heading0 - theta[n_back]
    c, s = np.cos(rot), np.sin(rot)
    e0, n0 = east[n_back], north[n_back]
    east, north = c * (east - e0) - s * (north - n0), s * (east - e0) + c * (north - n0)
    return Road(s0=s0, ds=ds, kappa=kappa, theta=theta + rot, east=east, north=north)
