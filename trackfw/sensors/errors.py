"""Correlated sensor errors: the error states a sensor model may carry (``SensorModel.error``).

A sensor whose errors are not white (a reflection point that wanders over the object, a
box reference point pulled toward the sensor, velocities held between the updates of the
sensor's own tracker, a slowly drifting angle) breaks the white-noise assumption of the
Kalman filter: each of its updates pulls the track toward the same error. An error
component names the measured columns whose error is correlated in time and the law of
that error ``e`` (one state per column)::

    z = h(s) + e + v,      v ~ N(0, N_S) white (the sensor's measurement_noise_var)
    e_k = mu + a (e_{k-1} - mu) + w,   w ~ N(0, q)

with ``(a, q)`` per column from :meth:`SensorError.transition` over the step ``dt``. The
tracker appends the error states of every sensor that has one to each track's state
(per track and sensor: state augmentation, docs/algorithm.md "Correlated sensor errors")
and predicts them with the kinematics; only that sensor's frames observe them.

- :class:`GaussMarkovError`: first-order Gauss-Markov (AR(1)) coloured noise with a
  stationary variance and a time constant per column (``a = exp(-dt / tau)``,
  ``q = var (1 - a^2)``);
- :class:`RandomWalkBias`: a bias that is constant (``walk_var_per_s = 0``) or drifts
  as a random walk (``a = 1``, ``q = walk_var_per_s dt``), with a prior variance.

``mean`` (default zero) is the prior mean of the error (a known offset, for instance a
lidar's reference point pulled toward the sensor): states start there and a
Gauss-Markov error decays toward it.

``association_margin`` (default 1) widens what the cost and the gate see, not the
correction: the measurement noise plus that share of the error's stationary covariance
``B Sigma B^T``, i.e. the association of a filter that does not know the error state.
An error state calibrated on one object is exact only for errors like that object's;
another object's (a car passing alongside, whose reference point slides as its aspect
changes) can leave the tight innovation covariance of the augmented filter, fail the gate
and start a duplicate track (experiments/correlated/RESULTS.md measures tracker=correlated
with its tuned margin and with 0).

``frame`` says in which axes the error states of a Cartesian sensor lie: ``sensor`` (the
default: each state adds to its column), or ``line_of_sight``: the position pair
``x, y`` (and the velocity pair ``vx, vy``) of ``columns`` then read *along* and *across*
the line of sight from the sensor to the object, ``B = R(azimuth)`` per track, with the
azimuth of the track's predicted position: a reference point that slides along the
line of sight or a cross-range glint has the same law for every object, ahead,
beside or behind; or ``angular``: as ``line_of_sight``, but the *across* states are
angles, rad (and rad/s for ``vx, vy``), entering the measurement times the range of the
track's predicted position: an azimuth error or a drifting azimuth rate (a radar that
derives the cross-range velocity from angle changes) moves a target 150 m away ten times
as far as one 15 m away. ``trackfw-calibrate errors=true`` estimates the ``sensor``
and ``line_of_sight`` laws from drives with ground truth
(:func:`trackfw.calibration.fit_gauss_markov`); the ``angular`` law of a radar's velocity
is fitted the same way by ``experiments/best/radar_errors.py`` (the across residuals
divided by the range).
"""

from __future__ import annotations

from abc import abstractmethod
from typing import Literal

import numpy as np
from pydantic import Field, model_validator

from trackfw.components import Component
from trackfw.fast import layout as kernels
from trackfw.fast.spec import KernelSpec, unchanged_verbs
from trackfw.kalman import Array
from trackfw.physical import MAX_VARIANCE


def _finite(name: str, values: tuple[float, ...], positive: bool) -> None:
    for v in values:
        if not (np.isfinite(v) and (v > 0 if positive else v >= 0) and v <= MAX_VARIANCE):
            raise ValueError(f"{name} must be finite and {'> 0' if positive else '>= 0'} "
                             f"(at most {MAX_VARIANCE:g}), got {v}")


class SensorError(Component):
    """Base of the error components: the columns an error acts on and its law.

    ``columns`` are measured columns of the sensor (``x, y, vx, vy`` for a Cartesian
    sensor; ``range, azimuth, range_rate`` for a polar one), each at most once; every
    per-column tuple has one entry per column.
    """

    columns: tuple[str, ...] = Field(description="the measured columns whose error is "
                                     "correlated, one error state each")
    mean: tuple[float, ...] | None = Field(
        default=None, description="prior mean of each column's error (default 0), in the "
                                  "column's unit")
    association_margin: float = Field(
        default=1.0, ge=0.0, le=1000.0, allow_inf_nan=False,
        description="share of the error's stationary covariance B Sigma B^T added to the "
        "noise the cost and the gate see (not the correction): 1 = associate as if the "
        "error state were unknown, 0 = with the filter's own innovation covariance")
    frame: Literal["sensor", "line_of_sight", "angular"] = Field(
        default="sensor", description="sensor: each state adds to its column; "
        "line_of_sight: the x, y (vx, vy) states lie along and across the line of sight; "
        "angular: as line_of_sight, the across states in rad (rad/s) times the range")

    @model_validator(mode="after")
    def _check_columns(self) -> SensorError:
        if not self.columns:
            raise ValueError("columns: at least one measured column is needed")
        if len(set(self.columns)) != len(self.columns):
            raise ValueError(f"columns must be distinct, got {list(self.columns)}")
        if self.frame != "sensor":
            pairs = (("x", "y"), ("vx", "vy"))
            if not set(self.columns) <= {"x", "y", "vx", "vy"} or any(
                    (a in self.columns) != (b in self.columns) for a, b in pairs):
                raise ValueError(f"frame={self.frame!r} needs whole pairs of x, y and vx, vy "
                                 f"(along and across the line of sight), got columns "
                                 f"{list(self.columns)}")
        if self.mean is not None:
            self._check_length("mean", self.mean)
            if not all(np.isfinite(self.mean)):
                raise ValueError(f"mean must be finite, got {list(self.mean)}")
        return self

    def _check_length(self, name: str, values: tuple[float, ...]) -> None:
        if len(values) != len(self.columns):
            raise ValueError(f"{name} has {len(values)} entries but columns has "
                             f"{len(self.columns)} {list(self.columns)}")

    def restricted(self, columns: tuple[str, ...]) -> SensorError | None:
        """This error on the columns it shares with ``columns`` (a sensor whose frames
        report fewer columns), or None when it shares none."""
        keep = [i for i, c in enumerate(self.columns) if c in columns]
        if self.frame != "sensor":      # only whole pairs
            mate = {"x": "y", "y": "x", "vx": "vy", "vy": "vx"}
            keep = [i for i in keep if mate[self.columns[i]] in columns]
        if len(keep) == self.d:
            return self
        if not keep:
            return None
        update = {name: tuple(value[i] for i in keep)
                  for name, value in self.__dict__.items()
                  if isinstance(value, tuple) and len(value) == self.d}
        return self.model_validate({**self.model_dump(), **update})

    @property
    def line_of_sight_pairs(self) -> tuple[tuple[int, int], ...]:
        """With ``frame='line_of_sight'`` or ``'angular'``: the (along, across) state
        pairs, as indices into ``columns`` (position first); empty otherwise."""
        if self.frame == "sensor":
            return ()
        return tuple((self.columns.index(a), self.columns.index(b))
                     for a, b in (("x", "y"), ("vx", "vy")) if a in self.columns)

    @property
    def d(self) -> int:
        """Number of error states."""
        return len(self.columns)

    @property
    def prior_mean(self) -> Array:
        """``mu`` (d,)."""
        return np.zeros(self.d) if self.mean is None else np.asarray(self.mean, float)

    @property
    @abstractmethod
    def birth_var(self) -> Array:
        """Variance (d,) of the error states of a new track."""

    @abstractmethod
    def transition(self, dt: float) -> tuple[Array, Array]:
        """``(a, q)``, each (d,): the error's decay factor and the variance of its
        increment over a step of ``dt`` seconds."""

    def kernel(self) -> KernelSpec | None:
        """The law for the compiled cycle: its kind (``ERR_GAUSS_MARKOV``,
        ``ERR_RANDOM_WALK``) and ``floats`` the time constants then the variances (d
        each); None for a law the kernels have not got (the numpy path runs)."""
        return None


class GaussMarkovError(SensorError):
    """First-order Gauss-Markov (exponentially correlated, AR(1)) measurement error.

    ``variance`` is each column's stationary variance (unit^2), ``time_constant_s`` its
    correlation time ``tau`` (s): the autocorrelation is ``exp(-|lag| / tau)``.
    """

    variance: tuple[float, ...]
    time_constant_s: tuple[float, ...]

    @model_validator(mode="after")
    def _check_law(self) -> GaussMarkovError:
        self._check_length("variance", self.variance)
        self._check_length("time_constant_s", self.time_constant_s)
        _finite("variance", self.variance, positive=True)
        _finite("time_constant_s", self.time_constant_s, positive=True)
        return self

    @property
    def birth_var(self) -> Array:
        return np.asarray(self.variance, float)

    def transition(self, dt: float) -> tuple[Array, Array]:
        a = np.exp(-dt / np.asarray(self.time_constant_s, float))
        return a, np.asarray(self.variance, float) * (1.0 - a * a)

    def kernel(self) -> KernelSpec | None:
        """``tau`` and the stationary variance."""
        if not unchanged_verbs(self, GaussMarkovError, ("transition",)):
            return None
        return KernelSpec(kernels.ERR_GAUSS_MARKOV,
                          floats=(*self.time_constant_s, *self.variance))


class RandomWalkBias(SensorError):
    """A bias: constant (``walk_var_per_s`` 0) or a random walk, with prior variance
    ``initial_var`` (unit^2) and increment variance ``walk_var_per_s`` (unit^2/s)."""

    initial_var: tuple[float, ...]
    walk_var_per_s: tuple[float, ...] | None = None

    @model_validator(mode="after")
    def _check_law(self) -> RandomWalkBias:
        self._check_length("initial_var", self.initial_var)
        _finite("initial_var", self.initial_var, positive=True)
        if self.walk_var_per_s is not None:
            self._check_length("walk_var_per_s", self.walk_var_per_s)
            _finite("walk_var_per_s", self.walk_var_per_s, positive=False)
        return self

    @property
    def birth_var(self) -> Array:
        return np.asarray(self.initial_var, float)

    def transition(self, dt: float) -> tuple[Array, Array]:
        walk = np.zeros(self.d) if self.walk_var_per_s is None else np.asarray(
            self.walk_var_per_s, float)
        return np.ones(self.d), walk * dt

    def kernel(self) -> KernelSpec | None:
        """Time constants 0 (no decay) and the walk's variance per second."""
        if not unchanged_verbs(self, RandomWalkBias, ("transition",)):
            return None
        return KernelSpec(kernels.ERR_RANDOM_WALK,
                          floats=(*(0.0,) * self.d, *(self.walk_var_per_s or (0.0,) * self.d)))
