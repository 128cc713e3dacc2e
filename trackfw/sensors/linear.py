"""Cartesian object-list sensors (the paper's lidar and radar: ``H = I_4``)."""

from __future__ import annotations

from functools import cached_property, lru_cache

import numpy as np
from pydantic import Field, field_validator

from trackfw import kalman
from trackfw.errors import ConfigError
from trackfw.fast import layout as kernels
from trackfw.fast.spec import KernelSpec, unchanged_verbs
from trackfw.kalman import Array
from trackfw.physical import MAX_VARIANCE
from trackfw.sensors.base import SENSOR_STATE, MeasurementPrediction, SensorModel


@lru_cache(maxsize=64)
def selection_matrix(measures: tuple[str, ...]) -> Array:
    """``H`` (m, 4) picking ``measures`` out of ``[x, y, vx, vy]`` (cached: read only)."""
    unknown = [c for c in measures if c not in SENSOR_STATE]
    if unknown:
        raise ConfigError(f"LinearSensor cannot use measurement columns {unknown}: it handles "
                          f"the Cartesian {list(SENSOR_STATE)} only (a polar radar needs "
                          f"trackfw.sensors.PolarRadar)")
    H = np.zeros((len(measures), 4))
    for i, c in enumerate(measures):
        H[i, SENSOR_STATE.index(c)] = 1.0
    H.flags.writeable = False
    return H


@lru_cache(maxsize=64)
def _birth_covariance(noise_var: tuple[float, ...], unmeasured_var: float,
                      measures: tuple[str, ...]) -> Array:
    """``H^T R H + unmeasured_var (I - H^T H)`` (4, 4) of a new track (cached: read only)."""
    H = selection_matrix(measures)
    R = np.diag(np.asarray(noise_var, float))
    P0 = H.T @ R @ H + unmeasured_var * (np.eye(4) - H.T @ H)
    P0.flags.writeable = False
    return P0


class LinearSensor(SensorModel):
    """A sensor reporting some of ``x, y, vx, vy`` with diagonal noise ``N_S``.

    ``measurement_noise_var`` holds one variance per column the sensor reports, in the
    order ``x, y, vx, vy`` restricted to those it measures (m^2, (m/s)^2), for the
    recording's ``relative_rate`` velocities.

    ``azimuth_noise_var`` and ``azimuth_rate_noise_var`` add the cross-range noise of a
    sensor that measures angles (a radar's azimuth noise ``sigma_theta``, its azimuth-rate
    noise ``sigma_omega``), which grows with the range ``r`` of the object from the
    sensor (at the ego origin). With ``u`` the unit vector across the line of sight,
    the noise of track ``i`` is ``N_S + H G_i H^T``, where ``G_i`` holds
    ``sigma_theta^2 r_i^2 u u^T`` on the position block and ``sigma_omega^2 r_i^2 u u^T``
    on the velocity block (``r^2 u u^T = [[y^2, -x y], [-x y, x^2]]`` at the predicted
    position). Both default to 0: the constant ``N_S`` of the paper. With either set,
    the sensor must measure ``x`` and ``y``; the compiled path (:mod:`trackfw.fast`)
    builds the same ``R_i`` from each track's predicted sensor quantities.
    """

    measurement_noise_var: tuple[float, ...] = Field(
        description="diagonal of N_S, one variance per measured column")
    azimuth_noise_var: float = Field(
        default=0.0, ge=0.0, le=MAX_VARIANCE, allow_inf_nan=False,
        description="cross-range position noise per squared range, rad^2 (a radar's "
                    "azimuth variance); 0 = none")
    azimuth_rate_noise_var: float = Field(
        default=0.0, ge=0.0, le=MAX_VARIANCE, allow_inf_nan=False,
        description="cross-range velocity noise per squared range, (rad/s)^2 (a radar's "
                    "azimuth-rate variance); 0 = none")

    @field_validator("measurement_noise_var", "process_noise_var")
    @classmethod
    def _non_negative(cls, v: tuple[float, ...] | None) -> tuple[float, ...] | None:
        if v is None:
            return v
        if not v:
            raise ValueError("must not be empty")
        bad = [x for x in v if not (0 <= x <= MAX_VARIANCE)]
        if bad:
            raise ValueError(f"variances must be finite and >= 0, got {bad[0]} (at most "
                             f"{MAX_VARIANCE:g})")
        return v

    @field_validator("measurement_noise_var")
    @classmethod
    def _positive(cls, v: tuple[float, ...]) -> tuple[float, ...]:
        if any(x <= 0 for x in v):
            raise ValueError(f"measurement variances must be > 0, got {list(v)}")
        return v

    @cached_property
    def _noise(self) -> Array:
        R = np.diag(np.asarray(self.measurement_noise_var, float))
        R.flags.writeable = False
        return R

    def adapted_to(self, measures: tuple[str, ...]) -> LinearSensor | None:
        """Itself when ``measurement_noise_var`` has one entry per column of ``measures``;
        for a subset of ``x, y, vx, vy`` and a model with the four variances, a copy with
        the variances of those columns; None for non-Cartesian columns or any other
        count. An ``error`` keeps the columns of ``measures``."""
        m = tuple(measures)
        if not m or not set(m) <= set(SENSOR_STATE):
            return None
        error = None if self.error is None else self.error.restricted(m)
        if len(self.measurement_noise_var) == len(m):
            return self if error is self.error else self.model_copy(update={"error": error})
        if len(self.measurement_noise_var) == len(SENSOR_STATE):
            var = tuple(self.measurement_noise_var[SENSOR_STATE.index(c)] for c in m)
            return self.model_copy(update={"measurement_noise_var": var, "error": error})
        return None

    def _R(self, measures: tuple[str, ...]) -> Array:
        if len(self.measurement_noise_var) != len(measures):
            raise ConfigError(
                f"measurement_noise_var has {len(self.measurement_noise_var)} entries but the "
                f"sensor measures {len(measures)} columns {list(measures)}")
        return self._noise

    @property
    def range_dependent(self) -> bool:
        """Whether the noise grows with range (``azimuth_noise_var`` or
        ``azimuth_rate_noise_var`` set)."""
        return self.azimuth_noise_var > 0 or self.azimuth_rate_noise_var > 0

    def cross_range_noise(self, s: Array) -> Array:
        """``G`` (N, 4, 4): the cross-range noise at the sensor quantities ``s`` (N, 4)
        (see the class notes)."""
        x, y = s[:, 0], s[:, 1]
        G = np.zeros((s.shape[0], 4, 4))
        block = np.stack([np.stack([y * y, -x * y], -1), np.stack([-x * y, x * x], -1)], -2)
        G[:, :2, :2] = self.azimuth_noise_var * block
        G[:, 2:, 2:] = self.azimuth_rate_noise_var * block
        return G

    def _check_range_columns(self, measures: tuple[str, ...]) -> None:
        if self.range_dependent and ("x" not in measures or "y" not in measures):
            raise ConfigError(f"azimuth_noise_var / azimuth_rate_noise_var need a sensor that "
                              f"measures x and y; this one measures {list(measures)}")

    def _noise_at(self, s: Array, measures: tuple[str, ...]) -> Array:
        """The noise (m, m), or (N, m, m) when it depends on range."""
        R = self._R(measures)
        if not self.range_dependent:
            return R
        self._check_range_columns(measures)
        H = selection_matrix(measures)
        return R + H @ self.cross_range_noise(s) @ H.T

    def measure(self, s: Array, Ps: Array, measures: tuple[str, ...]) -> MeasurementPrediction:
        H = selection_matrix(measures)
        PsHt = kalman.right_matmul(Ps, H.T)
        return MeasurementPrediction(z_pred=s @ H.T, Pzz=H @ PsHt, Psz=PsHt,
                                     R=self._noise_at(s, measures), H=H)

    def initiate(self, z: Array, measures: tuple[str, ...]) -> tuple[Array, Array]:
        self._R(measures)    # checks the number of columns
        H = selection_matrix(measures)
        P0 = _birth_covariance(tuple(self.measurement_noise_var), self.unmeasured_var,
                               tuple(measures))
        s = z @ H
        P = np.repeat(P0[None], z.shape[0], axis=0)
        if self.range_dependent and z.shape[0]:
            R = self._noise_at(s, measures)
            P = P + H.T @ (R - self._R(measures)) @ H
        return s, P

    def kernel(self, measures: tuple[str, ...]) -> KernelSpec | None:
        """The measured columns' places in ``s = [x, y, vx, vy]``; the noise diagonal,
        ``unmeasured_var``, ``azimuth_noise_var`` and ``azimuth_rate_noise_var`` (the
        compiled cycle builds ``R_i`` as :meth:`measure` and :meth:`initiate` do). Bad
        columns raise as :meth:`measure` does."""
        if not unchanged_verbs(self, LinearSensor, ("measure", "initiate", "process_noise",
                                                    "cross_range_noise")):
            return None
        selection_matrix(measures)
        self._R(measures)
        self._check_range_columns(measures)
        if len(set(measures)) != len(measures):
            return None
        return KernelSpec(kernels.SENSOR_LINEAR,
                          ints=tuple(SENSOR_STATE.index(c) for c in measures),
                          floats=(*self.measurement_noise_var, self.unmeasured_var,
                                  self.azimuth_noise_var, self.azimuth_rate_noise_var))
