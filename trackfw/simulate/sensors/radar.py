"""The radar: its parameters (:class:`RadarConfig`) and its error model (:class:`RadarModel`).

The front radar: accurate range and range rate, white azimuth noise (so the lateral
error grows with range), a reflection point that wanders over the target's visible
outline, a slowly varying error on the lateral velocity; missed detections in bursts;
ghosts at roadside objects and clutter.
"""

from __future__ import annotations

import numpy as np
from pydantic import Field, NonNegativeFloat, PositiveFloat

from trackfw.simulate.params import FieldOfView, Fraction, Probability
from trackfw.simulate.sensors.base import (
    GHOST_ID,
    BoolArray,
    FloatArray,
    FrameTruth,
    IntArray,
    ObjectSensorConfig,
    ObjectSensorModel,
    Rows,
    line_of_sight,
    object_key,
)
from trackfw.simulate.sensors.processes import slow_noise

__all__ = ["RadarConfig", "RadarModel"]


class RadarConfig(ObjectSensorConfig):
    """The front long-range radar (ARS 308, -28..+28 degrees, 15 Hz).

    Its error model is :class:`RadarModel` (this module), where each parameter's role is
    written out.

    Attributes
    ----------
    range_noise_m : float
        Standard deviation of the white range error, m.
    azimuth_noise_deg : float
        Standard deviation of the white azimuth error, degrees.
    reflection_depth_bias : float
        The reflection is nearer than the box centre by this fraction of the box's
        half-depth along the line of sight.
    reflection_depth_wander : float
        Standard deviation of the slowly varying range offset of the reflection, as a
        fraction of the half-depth.
    reflection_side_wander : float
        When the side of the object is visible (an oblique view, in bends), the
        reflection also moves along it: standard deviation of that extra range offset,
        as a fraction of ``v * L / 2`` (``v`` the side's share of the visible outline).
    reflection_cross_wander_m : float
        Standard deviation of the slowly varying offset across the line of sight (glint
        across the outline), m (objects with a box only).
    reflection_wander_time_s : float
        Correlation time of the reflection offsets, s.
    range_rate_noise_mps : float
        Standard deviation of the white error on the radial velocity, m/s.
    range_rate_drift_mps : float
        Standard deviation of the slowly varying error on the radial velocity, m/s.
    tangential_velocity_noise_mps : float
        Standard deviation of the slowly varying error on the velocity across the line
        of sight that does not depend on range, m/s.
    azimuth_rate_noise_deg_s : float
        Standard deviation of the slowly varying error on the azimuth rate the radar's
        tracker derives the velocity across the line of sight from, degrees/s: the
        lateral velocity error is ``range`` times it.
    velocity_error_time_s : float
        Correlation time of the two slowly varying velocity errors, s.
    ghosts_per_frame : float
        Mean number of multipath ghosts per frame (Poisson), each at a static object in
        view with the velocity of a moving object in view.
    ghost_position_noise_m : float
        Standard deviation of a ghost's offset from its roadside object, m.
    polar : bool
        Emit the radar's object list as ``[range, azimuth, range_rate]`` (the recording
        format's polar measures) instead of Cartesian ``x, y, vx, vy``: the same errors,
        converted exactly. A tracker then needs a polar sensor model for the radar
        (``tracker=polar_radar``), and the raw radar is not scored (Cartesian only).
    """

    rate_hz: PositiveFloat = 15.0
    start_offset_s: NonNegativeFloat = 0.023
    latency_jitter_s: float = Field(default=0.008, ge=0.0, le=1.0)
    fov_deg: FieldOfView = (-28.0, 28.0)
    min_range_m: NonNegativeFloat = 1.0
    max_range_m: PositiveFloat = 200.0
    detection_probability: Probability = 0.98
    dropout_fraction: float = Field(default=0.03, ge=0.0, lt=1.0)
    dropout_mean_s: PositiveFloat = 0.6
    clutter_per_frame: NonNegativeFloat = 0.3
    range_noise_m: NonNegativeFloat = 0.1
    azimuth_noise_deg: NonNegativeFloat = 0.7
    reflection_depth_bias: Fraction = 0.0
    reflection_depth_wander: NonNegativeFloat = 0.25
    reflection_side_wander: NonNegativeFloat = 0.85
    reflection_cross_wander_m: NonNegativeFloat = 0.5
    reflection_wander_time_s: PositiveFloat = 0.8
    range_rate_noise_mps: NonNegativeFloat = 0.1
    range_rate_drift_mps: NonNegativeFloat = 0.34
    tangential_velocity_noise_mps: NonNegativeFloat = 0.4
    azimuth_rate_noise_deg_s: NonNegativeFloat = 0.7
    velocity_error_time_s: PositiveFloat = 1.0
    ghosts_per_frame: NonNegativeFloat = 0.1
    ghost_position_noise_m: NonNegativeFloat = 0.3
    polar: bool = False


class RadarModel(ObjectSensorModel[RadarConfig]):
    """Front radar: accurate range and range rate, noisy angle, wandering reflections.

    With true range ``r``, azimuth ``a``, velocity ``v`` (``relative_rate``), the
    half-depth ``h_d`` of the object's box along the line of sight, its length ``L`` and
    the side's share ``v_s`` of its visible outline (see :func:`line_of_sight`;
    ``v_s = 0`` seen from straight behind, about 0.5 in the bends)::

        r_m = r + h_d * (-reflection_depth_bias + clip(reflection_depth_wander * g1, +-1))
                + (L/2) * v_s * clip(reflection_side_wander * g3, +-1)
                + N(0, range_noise_m^2)
        a_m = a + N(0, azimuth_noise^2)
        c_m = reflection_cross_wander_m * g2                    (boxes only)
        v_r = v . (cos a, sin a)  + N(0, range_rate_noise_mps^2) + range_rate_drift_mps * h1
        v_t = v . (-sin a, cos a) + tangential_velocity_noise_mps * h3
                                  + r * azimuth_rate_noise * h2
        (x, y)   = r_m (cos a_m, sin a_m) + c_m (-sin a_m, cos a_m)
        (vx, vy) = v_r (cos a_m, sin a_m) + v_t (-sin a_m, cos a_m)

    ``g1..g3`` are slow unit processes of the object (:func:`slow_noise`) with correlation
    time ``reflection_wander_time_s``, ``h1..h3`` with ``velocity_error_time_s``. The
    reflection point moves over the target (along the line of sight, and along its side
    when the side is visible) and glints across it; the cross-range error from the
    azimuth noise is about ``r * azimuth_noise``: it grows with range, while the range
    and the radial velocity (Doppler) stay accurate. The lateral velocity comes from the
    radar's tracker (angle changes), so it is worse than the radial one, and worse at
    long range.

    Besides the misses of every sensor (random, and bursts), the radar has clutter and
    multipath **ghosts** (:meth:`ghosts`): echoes of a moving object placed at a roadside
    object, listed with ``truth_id`` -2. They are not static, so the evaluation's
    nearest-non-static rule would take one for the target if it were nearer; the
    roadside rows of the shipped scenarios lie outside the evaluation's 4 m gate around
    the target.

    Parameters
    ----------
    config : RadarConfig
        The parameters (:class:`RadarConfig`, above).
    """

    kind = "radar"

    def false_objects(self, truth: FrameTruth, rng: np.random.Generator) -> Rows:
        clutter = self.clutter(truth, rng)
        ghosts = self.ghosts(truth, rng)
        return Rows(**{f: np.concatenate((getattr(clutter, f), getattr(ghosts, f)))
                        for f in Rows.__dataclass_fields__})

    def ghosts(self, truth: FrameTruth, rng: np.random.Generator) -> Rows:
        """Multipath ghosts: at a static object in view, with a moving object's velocity.

        ``Poisson(ghosts_per_frame)`` per frame; each is placed at a static object in
        view (chosen uniformly, plus ``N(0, ghost_position_noise_m^2)`` on x and y) and
        carries the ``relative_rate`` velocity of a moving object in view (chosen
        uniformly): the echo of a car reflected by a guard-rail post or a sign. A frame
        without both kinds of objects in view has no ghost.
        """
        c = self.config
        K = truth.K
        view = self.in_view(truth.x, truth.y)

        def by_frame(mask: BoolArray) -> tuple[IntArray, IntArray, IntArray]:
            idx = np.flatnonzero(mask)
            idx = idx[np.argsort(truth.frame[idx], kind="stable")]
            count = np.bincount(truth.frame[idx], minlength=K)
            return idx, count, np.concatenate(([0], np.cumsum(count)[:-1])).astype(np.int64)

        st_idx, st_n, st_0 = by_frame(truth.static & view)
        mv_idx, mv_n, mv_0 = by_frame(~truth.static & view)
        n_g = rng.poisson(c.ghosts_per_frame, K) if K else np.zeros(0, np.int64)
        n_g = np.where((st_n > 0) & (mv_n > 0), n_g, 0)
        kg = np.repeat(np.arange(K), n_g).astype(np.int64)
        u = rng.random((2, kg.size))
        at = st_idx[st_0[kg] + (u[0] * st_n[kg]).astype(np.int64)]
        echo = mv_idx[mv_0[kg] + (u[1] * mv_n[kg]).astype(np.int64)]
        jitter = c.ghost_position_noise_m * rng.standard_normal((2, kg.size))
        z = np.zeros(kg.size)
        return Rows(frame=kg, x=truth.x[at] + jitter[0], y=truth.y[at] + jitter[1],
                     vx=truth.vx[echo].copy(), vy=truth.vy[echo].copy(),
                     truth_id=np.full(kg.size, GHOST_ID, np.int64), heading=z, length=z,
                     width=z, real=np.zeros(kg.size, bool))

    def corrupt(self, rows: Rows, truth: FrameTruth,
                rng: np.random.Generator) -> tuple[FloatArray, FloatArray, FloatArray,
                                                   FloatArray]:
        c = self.config
        n = rows.x.size
        t = truth.t[rows.frame]
        key = object_key(rows)
        a, h_d, side = line_of_sight(rows)
        g = slow_noise(key, t, c.reflection_wander_time_s, 3, rng)
        gv = slow_noise(key, t, c.velocity_error_time_s, 3, rng)
        e = rng.standard_normal((3, n))
        r = np.hypot(rows.x, rows.y)
        ca, sa = np.cos(a), np.sin(a)
        v_r = (rows.vx * ca + rows.vy * sa + c.range_rate_noise_mps * e[2]
               + c.range_rate_drift_mps * gv[0])
        v_t = (-rows.vx * sa + rows.vy * ca + c.tangential_velocity_noise_mps * gv[2]
               + r * np.deg2rad(c.azimuth_rate_noise_deg_s) * gv[1])
        r_m = (r + h_d * (-c.reflection_depth_bias
                          + np.clip(c.reflection_depth_wander * g[0], -1.0, 1.0))
               + 0.5 * rows.length * side * np.clip(c.reflection_side_wander * g[2], -1.0, 1.0)
               + c.range_noise_m * e[0])
        box = (rows.length > 0) | (rows.width > 0)
        c_m = np.where(box, c.reflection_cross_wander_m * g[1], 0.0)
        a_m = a + np.deg2rad(c.azimuth_noise_deg) * e[1]
        cm, sm = np.cos(a_m), np.sin(a_m)
        return (r_m * cm - c_m * sm, r_m * sm + c_m * cm,
                v_r * cm - v_t * sm, v_r * sm + v_t * cm)
