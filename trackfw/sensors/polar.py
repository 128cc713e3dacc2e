"""A polar radar: range, azimuth and range rate, by EKF linearisation or unscented transform.

The measurement function of ``s = [x, y, vx, vy]`` (ego frame, ``relative_rate``
velocity, so that ``d(range)/dt`` is the range rate)::

    range      = r = sqrt(x^2 + y^2)
    azimuth    = atan2(y, x)
    range_rate = (x vx + y vy) / r

restricted to the columns a frame ``measures`` (any subset, in that order). Equations
as implemented and the Udacity benchmark: ``docs/nonlinear.md``.

References: Bar-Shalom, Li & Kirubarajan, *Estimation with Applications to Tracking and
Navigation*, 2001, sec. 10.3 (EKF); Julier & Uhlmann 2004 and van der Merwe 2004 (scaled
unscented transform, ``filterpy.kalman.MerweScaledSigmaPoints``).
"""

from __future__ import annotations

from typing import Literal

import numpy as np
from pydantic import Field, field_validator

from trackfw.errors import ConfigError
from trackfw.fast import layout as kernels
from trackfw.fast.spec import KernelSpec, unchanged_verbs
from trackfw.geometry import POLAR_COLUMNS
from trackfw.kalman import Array
from trackfw.physical import MAX_VARIANCE
from trackfw.sensors.base import MeasurementPrediction, SensorModel


def _check_measures(measures: tuple[str, ...]) -> None:
    unknown = [c for c in measures if c not in POLAR_COLUMNS]
    if unknown or not measures:
        raise ConfigError(f"PolarRadar cannot use measurement columns {list(measures)}: it "
                          f"handles a non-empty subset of the polar {list(POLAR_COLUMNS)} "
                          f"(a Cartesian sensor needs trackfw.sensors.LinearSensor)")


def polar_measurement(s: Array, measures: tuple[str, ...], min_range_m: float) -> Array:
    """``h(s)``: the polar measurements of states ``s`` (..., 4), shape (..., m).

    The azimuth is ``atan2(y, x)`` in [-pi, pi] (0 at the origin). The range rate
    divides by ``max(r, min_range_m)``: within ``min_range_m`` of the sensor it is
    ``(x vx + y vy) / min_range_m``, continuous and zero at the origin (where the true
    range rate has no defined direction).
    """
    _check_measures(measures)
    x, y, vx, vy = s[..., 0], s[..., 1], s[..., 2], s[..., 3]
    r = np.hypot(x, y)
    cols: list[Array] = []
    for c in measures:
        if c == "range":
            cols.append(r)
        elif c == "azimuth":
            cols.append(np.arctan2(y, x))
        else:
            cols.append((x * vx + y * vy) / np.maximum(r, min_range_m))
    return np.stack(cols, axis=-1)


def polar_jacobian(s: Array, measures: tuple[str, ...], min_range_m: float) -> Array:
    """``dh/ds`` of :func:`polar_measurement` at ``s`` (N, 4), shape (N, m, 4).

    With ``r_c = max(r, min_range_m)``::

        d range      / d(x, y, vx, vy) = [x, y, 0, 0] / r_c
        d azimuth    / d(x, y, vx, vy) = [-y, x, 0, 0] / r_c^2
        d range_rate / d(x, y, vx, vy) = [y (vx y - vy x) / r_c^3, x (vy x - vx y) / r_c^3,
                                          x / r_c, y / r_c]

    which is the exact derivative for ``r >= min_range_m``. Closer to the sensor (where
    the derivatives of range and azimuth do not exist at ``r = 0``) the range and
    azimuth rows shrink linearly to zero and the range-rate row is the derivative of
    the clamped range rate ``(x vx + y vy) / min_range_m`` (``[vx, vy, x, y] / min_range_m``):
    finite everywhere, so a track at the sensor gets a finite gain instead of NaN.
    """
    _check_measures(measures)
    x, y, vx, vy = s[:, 0], s[:, 1], s[:, 2], s[:, 3]
    r = np.hypot(x, y)
    rc = np.maximum(r, min_range_m)
    near = r < min_range_m
    zero = np.zeros_like(x)
    rows: list[Array] = []
    for c in measures:
        if c == "range":
            rows.append(np.stack([x / rc, y / rc, zero, zero], axis=-1))
        elif c == "azimuth":
            rows.append(np.stack([-y / rc ** 2, x / rc ** 2, zero, zero], axis=-1))
        else:
            cross = vx * y - vy * x
            dx = np.where(near, vx / rc, y * cross / rc ** 3)
            dy = np.where(near, vy / rc, -x * cross / rc ** 3)
            rows.append(np.stack([dx, dy, x / rc, y / rc], axis=-1))
    return np.stack(rows, axis=1)


def merwe_weights(n: int, alpha: float, beta: float, kappa: float) -> tuple[Array, Array, float]:
    """Weights of the scaled unscented transform (van der Merwe 2004).

    ``lambda = alpha^2 (n + kappa) - n``, ``c = n + lambda``;
    ``Wm = [lambda / c, 1 / (2c), ...]``, ``Wc = Wm`` except
    ``Wc[0] = lambda / c + 1 - alpha^2 + beta``. Returns ``(Wm, Wc, c)``, the weights
    (2n + 1,) and the spread factor ``c`` (sigma points at ``mean +- sqrt(c) L[:, k]``).
    Identical to ``filterpy.kalman.MerweScaledSigmaPoints``.
    """
    lam = alpha ** 2 * (n + kappa) - n
    c = n + lam
    Wm = np.full(2 * n + 1, 0.5 / c)
    Wc = Wm.copy()
    Wm[0] = lam / c
    Wc[0] = lam / c + 1.0 - alpha ** 2 + beta
    return Wm, Wc, c


def sigma_points(s: Array, Ps: Array, c: float) -> Array:
    """Sigma points of ``N`` Gaussians, shape (N, 2n + 1, n).

    ``[s, s + sqrt(c) L[:, 0], ..., s + sqrt(c) L[:, n-1], s - sqrt(c) L[:, 0], ...]`` with
    ``Ps = L L^T`` (Cholesky), the order of ``filterpy.kalman.MerweScaledSigmaPoints``.
    """
    L = np.linalg.cholesky(c * Ps)                              # (N, n, n)
    cols = np.swapaxes(L, -1, -2)                               # row k = column k of L
    return np.concatenate([s[:, None, :], s[:, None, :] + cols, s[:, None, :] - cols], axis=1)


def circular_mean(a: Array, w: Array) -> Array:
    """Weighted mean of angles ``a`` (..., K) over the last axis: ``atan2(sum w sin a,
    sum w cos a)`` (the direction of the weighted mean of the unit vectors)."""
    return np.asarray(np.arctan2(np.sin(a) @ w, np.cos(a) @ w), float)


def wrap(a: Array) -> Array:
    """Angles wrapped to [-pi, pi)."""
    return np.asarray((a + np.pi) % (2 * np.pi) - np.pi, float)


class PolarRadar(SensorModel):
    """A radar reporting ``[range, azimuth, range_rate]`` (any subset, in that order).

    ``measurement_noise_var`` holds one variance per column the frames report, in the
    frame's column order (m^2, rad^2, (m/s)^2), for the recording's ``relative_rate``
    velocities (for a polar sensor ``relative`` and ``relative_rate`` range rates are
    equal). The azimuth column is reported in ``MeasurementPrediction.angular`` so that
    the tracker wraps its innovations to [-pi, pi).

    ``method="ekf"`` linearises ``h`` at the predicted state (:func:`polar_jacobian`);
    ``method="ukf"`` propagates the ``2n + 1 = 9`` scaled sigma points of ``s``
    (``alpha``, ``beta``, ``kappa`` as in ``filterpy.kalman.MerweScaledSigmaPoints``),
    averages the azimuths of the sigma points on the circle and wraps their residuals.
    The defaults ``alpha = 1, beta = 2, kappa = 0`` put the points at ``+-2 sigma``
    (``n = 4``) with positive weights ``1/8`` (and ``Wc[0] = 2``), so the predicted
    covariance is positive semi-definite by construction; the often quoted
    ``alpha = 1e-3`` gives ``Wm[0] = -1e6`` and covariances that are differences of huge
    numbers (and can fail to be positive definite), which buys nothing here: the state
    is 4-dimensional and the sigma points at 2 sigma already sample the curvature of the
    polar map. Either way the result is exact for the linear part.

    Zero range: ``h`` and its Jacobian divide by ``max(r, min_range_m)`` (documented in
    :func:`polar_measurement` and :func:`polar_jacobian`), and :meth:`initiate` uses
    ``max(range, min_range_m)`` in the Jacobian of the inverse map, so a detection at
    zero range starts a track with a positive definite covariance. Nothing in this
    model produces NaN or infinity at the sensor's origin.
    """

    measurement_noise_var: tuple[float, ...] = Field(
        description="variance of each measured column, in the frames' column order "
                    "(m^2 for range, rad^2 for azimuth, (m/s)^2 for range_rate)")
    method: Literal["ekf", "ukf"] = "ekf"
    alpha: float = Field(default=1.0, gt=0, description="sigma-point spread (UKF)")
    beta: float = Field(default=2.0, ge=0, description="prior knowledge of the "
                        "distribution, 2 for a Gaussian (UKF)")
    kappa: float = Field(default=0.0, description="secondary scaling (UKF); "
                         "alpha^2 (4 + kappa) must be > 0")
    min_range_m: float = Field(default=0.1, gt=0, description="range below which the "
                               "range-rate and Jacobian denominators are clamped, m")

    def adapted_to(self, measures: tuple[str, ...]) -> PolarRadar | None:
        """Itself for polar columns with one variance each, else None."""
        m = tuple(measures)
        if m and set(m) <= set(POLAR_COLUMNS) and len(self.measurement_noise_var) == len(m):
            return self
        return None

    @field_validator("measurement_noise_var")
    @classmethod
    def _positive(cls, v: tuple[float, ...]) -> tuple[float, ...]:
        if not v:
            raise ValueError("must not be empty")
        bad = [x for x in v if not (0 < x <= MAX_VARIANCE)]
        if bad:
            raise ValueError(f"measurement variances must be finite and > 0, got {bad[0]} "
                             f"(at most {MAX_VARIANCE:g})")
        return v

    @field_validator("kappa")
    @classmethod
    def _spread(cls, v: float) -> float:
        if 4 + v <= 0:
            raise ValueError(f"kappa must be > -4 (the spread alpha^2 (n + kappa) must be "
                             f"positive for n = 4), got {v}")
        return v

    def _R(self, measures: tuple[str, ...]) -> Array:
        _check_measures(measures)
        if len(self.measurement_noise_var) != len(measures):
            raise ConfigError(
                f"measurement_noise_var has {len(self.measurement_noise_var)} entries but the "
                f"sensor measures {len(measures)} columns {list(measures)}")
        return np.diag(np.asarray(self.measurement_noise_var, float))

    @staticmethod
    def _angular(measures: tuple[str, ...]) -> tuple[int, ...]:
        return (measures.index("azimuth"),) if "azimuth" in measures else ()

    def kernel(self, measures: tuple[str, ...]) -> KernelSpec | None:
        """The compiled kernel of the EKF or the UKF (``trackfw.fast``): each measured
        column's index in ``POLAR_COLUMNS``, the noise diagonal, ``unmeasured_var``,
        ``min_range_m`` and the UKF's weights ``Wm[0]``, ``Wc[0]``, ``1 / (2 c)`` and its
        spread ``c`` (:func:`merwe_weights`). None for frames without both range and
        azimuth (:meth:`initiate` refuses them) and for a subclass that changes a verb.
        Bad columns raise as :meth:`measure` does."""
        if not unchanged_verbs(self, PolarRadar, ("measure", "initiate", "process_noise")):
            return None
        self._R(measures)
        if ("range" not in measures or "azimuth" not in measures
                or len(set(measures)) != len(measures)):
            return None
        Wm, Wc, c = merwe_weights(4, self.alpha, self.beta, self.kappa)
        return KernelSpec(kernels.SENSOR_POLAR if self.method == "ekf"
                          else kernels.SENSOR_POLAR_UKF,
                          ints=tuple(POLAR_COLUMNS.index(c) for c in measures),
                          floats=(*self.measurement_noise_var, self.unmeasured_var, 0.0, 0.0,
                                  self.min_range_m, float(Wm[0]), float(Wc[0]), float(Wm[1]),
                                  c))

    def measure(self, s: Array, Ps: Array, measures: tuple[str, ...]) -> MeasurementPrediction:
        """Predicted polar measurements of ``N`` tracks (EKF or UKF).

        EKF: ``z_pred = h(s)``, ``Pzz = J Ps J^T``, ``Psz = Ps J^T`` with ``J`` the
        Jacobian at ``s``. UKF: sigma points ``X_k`` of ``(s, Ps)``, ``Z_k = h(X_k)``,
        ``z_pred = sum Wm_k Z_k`` (the azimuth by its circular mean),
        ``Pzz = sum Wc_k dZ_k dZ_k^T``, ``Psz = sum Wc_k (X_k - s) dZ_k^T`` with
        ``dZ_k = Z_k - z_pred``, azimuth residuals wrapped. ``H`` is None (non-linear).
        """
        R = self._R(measures)
        angular = self._angular(measures)
        if self.method == "ekf":
            J = polar_jacobian(s, measures, self.min_range_m)
            Jt = np.swapaxes(J, -1, -2)
            Psz = Ps @ Jt
            return MeasurementPrediction(
                z_pred=polar_measurement(s, measures, self.min_range_m),
                Pzz=0.5 * (J @ Psz + np.swapaxes(J @ Psz, -1, -2)), Psz=Psz, R=R,
                angular=angular)
        Wm, Wc, c = merwe_weights(4, self.alpha, self.beta, self.kappa)
        X = sigma_points(s, Ps, c)                                  # (N, 9, 4)
        Z = polar_measurement(X, measures, self.min_range_m)        # (N, 9, m)
        z_pred = np.einsum("k,nkm->nm", Wm, Z)
        for j in angular:
            z_pred[:, j] = circular_mean(Z[:, :, j], Wm)
        dZ = Z - z_pred[:, None, :]
        for j in angular:
            dZ[:, :, j] = wrap(dZ[:, :, j])
        dX = X - s[:, None, :]
        Pzz = np.einsum("k,nki,nkj->nij", Wc, dZ, dZ)
        Psz = np.einsum("k,nki,nkj->nij", Wc, dX, dZ)
        return MeasurementPrediction(z_pred=z_pred, Pzz=Pzz, Psz=Psz, R=R, angular=angular)

    def initiate(self, z: Array, measures: tuple[str, ...]) -> tuple[Array, Array]:
        """New tracks from polar detections ``z`` (K, m).

        Position ``r (cos a, sin a)``; velocity ``rr (cos a, sin a)``, the radial range
        rate along the azimuth, with the tangential part unknown: zero mean and variance
        ``unmeasured_var`` along ``(-sin a, cos a)``. Without ``range_rate`` the velocity
        is zero with ``unmeasured_var`` in both components. The covariance is
        ``G R G^T`` (``G`` the Jacobian of this inverse map with respect to the measured
        columns, using ``max(r, min_range_m)`` for the lever arm of the azimuth) plus the
        tangential (or full) velocity variance. Needs ``range`` and ``azimuth``: a
        sensor without both cannot place a new track.
        """
        R = self._R(measures)
        if "range" not in measures or "azimuth" not in measures:
            raise ConfigError(f"PolarRadar cannot start tracks from measures {list(measures)}: "
                              f"placing a new track needs range and azimuth")
        K = z.shape[0]
        r = z[:, measures.index("range")]
        a = z[:, measures.index("azimuth")]
        has_rr = "range_rate" in measures
        rr = z[:, measures.index("range_rate")] if has_rr else np.zeros(K)
        ca, sa = np.cos(a), np.sin(a)
        rc = np.maximum(np.abs(r), self.min_range_m)
        s0 = np.stack([r * ca, r * sa, rr * ca, rr * sa], axis=-1)
        G = np.zeros((K, 4, len(measures)))
        ir, ia = measures.index("range"), measures.index("azimuth")
        G[:, 0, ir], G[:, 1, ir] = ca, sa
        G[:, 0, ia], G[:, 1, ia] = -rc * sa, rc * ca
        if has_rr:
            irr = measures.index("range_rate")
            G[:, 2, irr], G[:, 3, irr] = ca, sa
            G[:, 2, ia], G[:, 3, ia] = -rr * sa, rr * ca
            t = np.stack([-sa, ca], axis=-1)
            vel = self.unmeasured_var * t[:, :, None] * t[:, None, :]
        else:
            vel = np.broadcast_to(self.unmeasured_var * np.eye(2), (K, 2, 2))
        P0 = G @ R @ np.swapaxes(G, -1, -2)
        P0[:, 2:, 2:] += vel
        return s0, 0.5 * (P0 + np.swapaxes(P0, -1, -2))
