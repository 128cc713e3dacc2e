"""The lidar: its parameters (:class:`LidarConfig`) and its error model (:class:`LidarModel`).

The fused 360-degree lidar object list: a precise contour, but a reference point that
wanders on the target's box with the viewing angle (a slowly varying bias along the
line of sight), and velocities from the lidar's own tracker, held between its updates
(piecewise constant, with jumps).
"""

from __future__ import annotations

import numpy as np
from pydantic import Field, NonNegativeFloat, PositiveFloat

from trackfw.simulate.params import FieldOfView, Fraction, Probability
from trackfw.simulate.sensors.base import (
    FloatArray,
    FrameTruth,
    ObjectSensorConfig,
    ObjectSensorModel,
    Rows,
    line_of_sight,
    object_key,
)
from trackfw.simulate.sensors.processes import slow_noise

__all__ = ["LidarConfig", "LidarModel"]


class LidarConfig(ObjectSensorConfig):
    """The fused lidar object list (five ibeo LUX, 360 degrees, 25 Hz).

    Its error model is :class:`LidarModel` (this module), where each parameter's role is
    written out.

    Attributes
    ----------
    position_noise_m : float
        Standard deviation of the white error on x and on y, m.
    reference_depth_bias : float
        The reported point is pulled toward the sensor by this fraction of the box's
        half-depth along the line of sight (half the length of a car seen from behind).
    reference_depth_wander : float
        Standard deviation of the slowly varying offset along the line of sight, as a
        fraction of the half-depth.
    reference_cross_wander_m : float
        Standard deviation of the slowly varying offset across the line of sight, m
        (objects with a box only).
    reference_wander_time_s : float
        Correlation time of the two wandering offsets, s.
    velocity_noise_mps : float
        Standard deviation of the error of each velocity update of the lidar's tracker,
        on each component of the velocity over ground, m/s.
    velocity_update_interval_s : float
        Mean time between two velocity updates of a track, s (at least one frame period);
        the velocity is held in between.
    velocity_track_loss_s : float
        An object unseen for longer than this starts a new track (and a new velocity
        estimate) when it reappears, s.
    """

    rate_hz: PositiveFloat = 25.0
    start_offset_s: NonNegativeFloat = 0.010
    latency_jitter_s: float = Field(default=0.004, ge=0.0, le=1.0)
    fov_deg: FieldOfView = (-180.0, 180.0)
    min_range_m: NonNegativeFloat = 0.5
    max_range_m: PositiveFloat = 100.0
    detection_probability: Probability = 0.995
    dropout_fraction: float = Field(default=0.003, ge=0.0, lt=1.0)
    dropout_mean_s: PositiveFloat = 0.15
    clutter_per_frame: NonNegativeFloat = 0.0
    position_noise_m: NonNegativeFloat = 0.05
    reference_depth_bias: Fraction = 0.2
    reference_depth_wander: NonNegativeFloat = 0.25
    reference_cross_wander_m: NonNegativeFloat = 0.37
    reference_wander_time_s: PositiveFloat = 1.5
    velocity_noise_mps: NonNegativeFloat = 0.52
    velocity_update_interval_s: PositiveFloat = 0.14
    velocity_track_loss_s: PositiveFloat = 0.2


class LidarModel(ObjectSensorModel[LidarConfig]):
    """Fused lidar object list: wandering reference point, held tracker velocities.

    **Position.** The lidar sees the near contour of an object precisely, but the
    reference point it reports (the centre of the box it fits) errs along the line of
    sight, where the object's depth is not observed. With the aspect angle ``b`` (the
    direction of the sensor seen from the object, in the object's body frame) and the
    half-depth of the box along the line of sight ``h_d = L/2 |cos b| + W/2 |sin b|``
    (for a car seen from behind, half its length)::

        e_los   = h_d * (-reference_depth_bias + clip(reference_depth_wander * g1, +-1))
        e_cross = (1 - v_s) * reference_cross_wander_m * g2     (boxes only)
        (x, y)_meas = (x, y) + e_los * u + e_cross * u_perp + N(0, position_noise_m^2 I)

    ``u`` the unit line of sight, ``g1, g2`` slow unit processes of the object
    (:func:`slow_noise`, correlation time ``reference_wander_time_s``), ``v_s`` the
    side's share of the visible outline (0 from straight behind: the lateral position
    of the fitted box is uncertain by the segmentation of the end face; when the side is
    visible too, its corner fixes it). The reported point is pulled toward the sensor
    and wanders on the box; the bias and the wander change with the viewing angle.

    **Velocity.** The lidar's own tracker estimates each object's velocity over ground
    (in the world) and updates that estimate only now and then: at each reported frame
    with probability ``1 / (rate_hz * velocity_update_interval_s)``, and always at the
    first frame of a track (a track starts when an object reappears after more than
    ``velocity_track_loss_s`` unseen). An update takes the true velocity over ground
    plus ``N(0, velocity_noise_mps^2 I)``; between updates the estimate is held fixed
    in the world, so the reported ``relative_rate`` velocity (the held estimate rotated
    into the current ego frame, minus the ego velocity, plus ``omega (y, -x)``) shows
    piecewise constant stretches and jumps, and lags the truth when the target
    accelerates or turns.

    Parameters
    ----------
    config : LidarConfig
        The parameters (:class:`LidarConfig`, above).
    """

    kind = "lidar"

    def corrupt(self, rows: Rows, truth: FrameTruth,
                rng: np.random.Generator) -> tuple[FloatArray, FloatArray, FloatArray,
                                                   FloatArray]:
        c = self.config
        n = rows.x.size
        t = truth.t[rows.frame]
        key = object_key(rows)
        az, h_d, side = line_of_sight(rows)
        g = slow_noise(key, t, c.reference_wander_time_s, 2, rng)
        box = (rows.length > 0) | (rows.width > 0)
        e_los = h_d * (-c.reference_depth_bias
                         + np.clip(c.reference_depth_wander * g[0], -1.0, 1.0))
        e_cross = np.where(box, (1.0 - side) * c.reference_cross_wander_m * g[1], 0.0)
        ca, sa = np.cos(az), np.sin(az)
        w = rng.standard_normal((2, n))
        x = rows.x + e_los * ca - e_cross * sa + c.position_noise_m * w[0]
        y = rows.y + e_los * sa + e_cross * ca + c.position_noise_m * w[1]

        # velocity: the lidar tracker's estimate over ground, held between its updates
        k = rows.frame
        om, ev = truth.yaw_rate[k], truth.ego_velocity[k]
        vog_x = rows.vx - om * rows.y + ev[:, 0]
        vog_y = rows.vy + om * rows.x + ev[:, 1]
        order = np.lexsort((k, key))
        ko, keyo = k[order], key[order]
        gap = max(int(round(c.velocity_track_loss_s * c.rate_hz)), 1)
        new_track = np.r_[True, (keyo[1:] != keyo[:-1]) | (np.diff(ko) > gap)]
        p_update = min(1.0, 1.0 / (c.rate_hz * c.velocity_update_interval_s))
        update = new_track | (rng.random(n) < p_update)
        e = c.velocity_noise_mps * rng.standard_normal((2, n))
        last = np.maximum.accumulate(np.where(update, np.arange(n), 0))
        src = order[last]                      # the row of the last update, per sorted row
        hx = vog_x[src] + e[0, last]
        hy = vog_y[src] + e[1, last]
        dpsi = truth.ego_heading[k[src]] - truth.ego_heading[ko]
        cd, sd = np.cos(dpsi), np.sin(dpsi)
        held_x, held_y = np.empty(n), np.empty(n)
        held_x[order] = cd * hx - sd * hy
        held_y[order] = sd * hx + cd * hy
        vx = held_x - ev[:, 0] + om * rows.y
        vy = held_y - ev[:, 1] - om * rows.x
        return x, y, vx, vy
