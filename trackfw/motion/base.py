"""Base of the motion models: a model owns its whole cycle over a track table.

The tracker calls three verbs of :class:`MotionModel`, the same for a single model and a
multiple-model filter (the base implements the single-model cycle; an interacting
multiple model overrides all three, :mod:`trackfw.motion.imm`):

- :meth:`~MotionModel.initial_tracks`: the empty track table the model works on;
- :meth:`~MotionModel.predict_tracks`: the table predicted by ``dt`` and expressed in the
  new ego frame (the ego stage is handed in, bound to the frame, as a
  :data:`Compensate`);
- :meth:`~MotionModel.correct_tracks`: the Kalman correction of the associated tracks
  (hard or soft association) from the reporting sensor's :class:`PredictedMeasurement`
  of the tracks, and a :data:`Measure` for any other states the model corrects (an
  IMM's modes).

``predict`` (arrays in, arrays out) is the per-model transition the single-model cycle
is built on.
"""

from __future__ import annotations

from abc import abstractmethod
from collections.abc import Callable
from dataclasses import dataclass
from functools import lru_cache
from math import factorial
from typing import ClassVar, Literal

import numpy as np
from numpy.typing import NDArray
from pydantic import Field, model_validator

from trackfw import kalman
from trackfw.association.base import Association
from trackfw.components import Component
from trackfw.fast import layout as kernels
from trackfw.fast.spec import KernelSpec, unchanged_verbs
from trackfw.kalman import Array
from trackfw.physical import MAX_VARIANCE
from trackfw.sensors.errors import SensorError
from trackfw.tracks import TrackTable

ProcessNoiseChoice = Literal["sensor", "continuous_white_noise", "discrete_white_noise"]
#: the state components a sensor model's ``initiate`` returns
_SENSOR_COMPONENTS = ("x", "y", "vx", "vy")


@dataclass(frozen=True)
class PredictedMeasurement:
    """The reporting sensor's prediction for ``N`` states, against the tracking state.

    What a correction needs; the tracker builds it from the sensor model and the velocity
    frame's map of the state to the sensor quantities.

    Attributes
    ----------
    z_pred : ndarray, shape (N, m)
        Predicted measurements.
    Pzz : ndarray, shape (N, m, m)
        Their covariance without the measurement noise (``H P H^T`` for a linear sensor).
    R : ndarray, shape (m, m) or (N, m, m)
        Measurement noise covariance: one for every row, or one per row for a noise that
        depends on the state (a radar's cross-range noise grows with range).
    Pxz : ndarray, shape (N, n, m)
        State/measurement cross-covariance.
    H : ndarray, shape (m, n), or None
        The measurement matrix in the tracking state for a linear sensor (the update then
        takes the Joseph form); None for a non-linear one.
    angular : tuple of int
        Measurement columns holding angles (their innovations are wrapped).
    """

    z_pred: Array
    Pzz: Array
    R: Array
    Pxz: Array
    H: Array | None
    angular: tuple[int, ...]

    def noise(self, rows: NDArray[np.intp]) -> Array:
        """The measurement noise of the rows ``rows``: ``R`` itself when it is shared,
        (K, m, m) otherwise."""
        return self.R if self.R.ndim == 2 else self.R[rows]


#: The ego stage of one step, bound by the tracker to the frame's odometry and ``dt``:
#: means (K, n) and covariances (K, n, n) in the previous ego frame -> the same in the
#: frame of the new frame time (:meth:`trackfw.ego.EgoCompensation.compensate`).
Compensate = Callable[[Array, Array], tuple[Array, Array]]
#: The sensor stage of one frame, bound by the tracker: means (K, n) and covariances
#: (K, n, n) -> their :class:`PredictedMeasurement`.
Measure = Callable[[Array, Array], PredictedMeasurement]


def white_noise_block(order: int, dt: float, psd: float, continuous: bool) -> Array:
    """Per-axis process noise of a kinematic chain of ``order + 1`` derivatives.

    ``continuous=True``: continuous white noise on the highest derivative with power
    spectral density ``psd`` (Bar-Shalom 2001, sec. 6.2.2 / 6.2.3;
    ``filterpy.common.Q_continuous_white_noise``), entries
    ``psd dt^(2 order + 1 - i - j) / ((order - i)! (order - j)! (2 order + 1 - i - j))``.
    ``continuous=False``: piecewise-constant white acceleration of variance ``psd`` per
    step (``filterpy.common.Q_discrete_white_noise``): ``psd G G^T`` with
    ``G = [dt^2/2, dt]`` (constant velocity) or ``[dt^2/2, dt, 1]`` (constant
    acceleration).
    """
    k = order + 1
    Q = np.zeros((k, k))
    if continuous:
        for i in range(k):
            for j in range(k):
                p = 2 * order + 1 - i - j
                Q[i, j] = psd * dt ** p / (factorial(order - i) * factorial(order - j) * p)
    else:
        G = np.array([0.5 * dt ** 2, dt, 1.0])[:k]
        Q = psd * np.outer(G, G)
    return Q


@lru_cache(maxsize=64)
def _planar_noise(order: int, dt: float, psd: float, continuous: bool) -> Array:
    """``white_noise_block`` on both axes, ordered x, y, vx, vy, (ax, ay) (cached by
    value: read only; an IMM asks for it every frame)."""
    Q = np.asarray(np.kron(white_noise_block(order, dt, psd, continuous), np.eye(2)), float)
    Q.flags.writeable = False
    return Q


class MotionModel(Component):
    """A motion model propagates track states over a time step in a fixed frame.

    Subclasses declare ``state_names`` (their state order, position first, then
    velocity, then acceleration, each as an ``x, y`` pair; measurement matrices are
    built from these names) and the transition :meth:`transition`. The model does not
    know about the ego vehicle: compensation for the ego motion is the job of
    :class:`trackfw.ego.EgoCompensation`, applied after the prediction.

    ``process_noise="sensor"`` is the paper's: the constant diagonal ``P_S`` of the
    sensor whose frame triggers the step, whatever the step length. The white-noise
    options scale with ``dt`` from ``accel_noise_psd`` (for constant velocity: the
    acceleration's spectral density in (m/s^2)^2/Hz, or its per-step variance in
    (m/s^2)^2 for ``discrete_white_noise``; for constant acceleration: the jerk's).

    ``birth_var`` gives a new track's variance of the state components beyond
    ``x, y, vx, vy`` (which the sensor's ``initiate`` returns), by name; the tracker
    fills the others with the sensor's ``unmeasured_var``. They start at zero mean,
    uncorrelated with the rest.
    """

    state_names: ClassVar[tuple[str, ...]]
    order: ClassVar[int]
    #: whether :meth:`correct_tracks` takes a soft association (PDA/JPDA weights over
    #: several detections per track); the tracker refuses a soft associator otherwise
    accepts_soft_association: ClassVar[bool] = True

    process_noise: ProcessNoiseChoice = "sensor"
    accel_noise_psd: float | None = Field(default=None, gt=0, le=MAX_VARIANCE)
    birth_var: dict[str, float] = Field(
        default_factory=dict,
        description="variance at birth of state components that no sensor initialises, by "
                    "name (for example {'omega': 0.1} for ConstantTurn, in (rad/s)^2); "
                    "the components not named get the sensor's unmeasured_var")

    @model_validator(mode="after")
    def _check_noise(self) -> MotionModel:
        if self.process_noise != "sensor" and self.accel_noise_psd is None:
            raise ValueError(f"process_noise={self.process_noise!r} needs accel_noise_psd")
        return self

    @model_validator(mode="after")
    def _check_birth_var(self) -> MotionModel:
        for name, var in self.birth_var.items():
            if name not in self.state_names or name in _SENSOR_COMPONENTS:
                free = [c for c in self.state_names if c not in _SENSOR_COMPONENTS]
                raise ValueError(f"birth_var: '{name}' is not a state component the sensors "
                                 f"leave unset; {type(self).__name__} has {free or 'none'} "
                                 f"(x, y, vx, vy come from the sensor's initiate)")
            if not (0 < var <= MAX_VARIANCE):
                raise ValueError(f"birth_var['{name}'] must be a finite variance > 0, got {var} "
                                 f"(at most {MAX_VARIANCE:g})")
        return self

    @property
    def n(self) -> int:
        """State dimension."""
        return len(self.state_names)

    @property
    def uses_sensor_noise(self) -> bool:
        return self.process_noise == "sensor"

    @property
    def associates_per_model(self) -> bool:
        """Whether the cost and the gate of a track/detection pair take the likeliest of
        the track's per-model predictions (``mode_x, mode_P`` of the table) instead of
        their mixture (``x, P``): a multiple-model filter may say so; False here."""
        return False

    @property
    def association_min_probability(self) -> float:
        """With :attr:`associates_per_model`: the least probability of a model whose
        prediction takes part (0: every model's)."""
        return 0.0

    @property
    def association_after_s(self) -> float:
        """With :attr:`associates_per_model`: only tracks whose last hit is at least this
        old (s) associate per model, the others by their mixture (0: every track)."""
        return 0.0

    @abstractmethod
    def transition(self, dt: float) -> Array:
        """The (n, n) transition matrix for a step of ``dt`` seconds."""

    def jacobian(self, x: Array, dt: float) -> Array:
        """``df/dx`` of the transition at the states ``x`` (N, n): (n, n) when it does not
        depend on the state (the default: :meth:`transition`), else (N, n, n). What the
        cross-covariance of the state with the error states of a sensor
        (:meth:`with_error_states`) is propagated with; a model whose :meth:`predict` is
        not ``transition`` must override it."""
        return self.transition(dt)

    def with_error_states(self, names: tuple[str, ...],
                          errors: tuple[SensorError, ...]) -> MotionModel:
        """This model over the state extended by the sensors' error states ``names``
        (one per column of each of ``errors``, in order): a declaration the tracker uses
        when a sensor has an ``error`` (:class:`~trackfw.motion.ErrorAugmented`; an IMM
        extends each of its models)."""
        from trackfw.motion.augmented import ErrorAugmented
        return ErrorAugmented(model=self, error_names=names, errors=errors)

    @property
    def label(self) -> str:
        """The model's name in outputs (an IMM's ``p_mode<j>_<label>`` columns)."""
        return type(self).__name__

    def noise(self, dt: float) -> Array:
        """The (n, n) white-noise process covariance of a step of ``dt`` seconds (cached
        by value: read only)."""
        assert self.accel_noise_psd is not None
        return _planar_noise(self.order, dt, self.accel_noise_psd,
                             self.process_noise == "continuous_white_noise")

    def predict(self, x: Array, P: Array, dt: float, Q: Array | None) -> tuple[Array, Array]:
        """Propagate ``N`` states by ``dt`` seconds.

        Parameters
        ----------
        x : ndarray, shape (N, n)
        P : ndarray, shape (N, n, n)
        dt : float
            Time step, s (>= 0).
        Q : ndarray, shape (n, n), or None
            The sensor's ``P_S``, used when ``process_noise="sensor"``.

        Returns
        -------
        x, P : the predicted means (N, n) and covariances (N, n, n).
        """
        if self.uses_sensor_noise:
            if Q is None:
                raise ValueError("process_noise='sensor' needs the sensor's P_S")
            return kalman.predict(x, P, self.transition(dt), Q)
        return kalman.predict(x, P, self.transition(dt), self.noise(dt))

    # -- the cycle over a track table ----------------------------------------------------
    def initial_tracks(self) -> TrackTable:
        """The empty track table of this model (``n`` state components)."""
        return TrackTable.empty(self.n)

    def predict_tracks(self, tracks: TrackTable, dt: float, Q: Array | None,
                       compensate: Compensate) -> TrackTable:
        """``tracks`` predicted by ``dt`` seconds (:meth:`predict`, with the sensor's
        ``P_S`` ``Q`` when ``process_noise="sensor"``), then mapped into the new ego frame
        by ``compensate``."""
        x, P = self.predict(tracks.x, tracks.P, dt, Q)
        x, P = compensate(x, P)
        return tracks.with_state(x, P)

    def correct_tracks(self, tracks: TrackTable, association: Association, z: Array,
                       predicted: PredictedMeasurement,
                       measure: Measure) -> tuple[TrackTable, Array, Array]:
        """The Kalman correction of the ``K`` tracks that ``association`` updates.

        Parameters
        ----------
        tracks : TrackTable
            The ``N`` predicted tracks.
        association : Association
            Which detection updates which track; with ``weights`` (a soft association),
            the PDA update with every detection (Bar-Shalom & Fortmann 1988).
        z : ndarray, shape (M, m)
            The frame's detections.
        predicted : PredictedMeasurement
            The sensor's prediction for ``tracks.x, tracks.P`` (all ``N`` rows).
        measure : Measure
            The sensor's prediction for other states (not needed by a single model).

        Returns
        -------
        tracks : TrackTable
            The table the track manager builds on (for a single model: ``tracks``).
        x, P : ndarrays, shapes (K, n), (K, n, n)
            The corrected states of ``tracks.take(association.track_index)``.
        """
        ti, di = association.track_index, association.detection_index
        if not len(ti):
            return tracks, tracks.x[:0], tracks.P[:0]
        x, P, pm = tracks.x[ti], tracks.P[ti], predicted
        if association.weights is not None and association.miss_weight is not None:
            nu_all = kalman.wrap_angles(z[None, :, :] - pm.z_pred[ti][:, None, :], pm.angular)
            x, P = kalman.update_pda(x, P, nu_all, pm.Pzz[ti], pm.Pxz[ti], pm.noise(ti),
                                     association.weights, association.miss_weight)
        else:
            y = kalman.wrap_angles(z[di] - pm.z_pred[ti], pm.angular)
            x, P = kalman.gain_update(x, P, y, pm.Pzz[ti], pm.Pxz[ti], pm.noise(ti), pm.H)
        return tracks, x, P

    def track_columns(self, tracks: TrackTable) -> dict[str, Array]:
        """The model's own output columns for the rows of ``tracks``, by column name, each
        of shape (N,) (:func:`trackfw.pipeline.run_tracker` appends them to its table);
        none for a single model."""
        return {}

    def index(self, name: str) -> int:
        """Position of state component ``name`` (for example ``"vx"``)."""
        return self.state_names.index(name)

    #: the verbs a compiled kernel of a model reproduces (a subclass that overrides one
    #: of them runs on the numpy path)
    _KERNEL_VERBS: ClassVar[tuple[str, ...]] = (
        "predict", "transition", "noise", "initial_tracks", "predict_tracks",
        "correct_tracks")

    def kernel(self, state_names: tuple[str, ...] | None = None) -> KernelSpec | None:
        """The compiled kernel of this model (:mod:`trackfw.fast`), or None, the default:
        the tracker then runs the numpy path. ``state_names`` is the state the model
        predicts in (an IMM's common state; by default its own)."""
        return None

    def _model_kernel(self, kind: int, defined_by: type, state_names: tuple[str, ...] | None,
                      second_noise: float = 0.0) -> KernelSpec | None:
        """The spec of a standard model: noise kind and its state indices in
        ``state_names``; ``accel_noise_psd`` and the model's second noise parameter
        (ConstantTurn's ``turn_rate_noise_psd``, Stationary's ``velocity_var``)."""
        if not unchanged_verbs(self, defined_by, self._KERNEL_VERBS):
            return None
        names = state_names or self.state_names
        return KernelSpec(kind, ints=(kernels.NOISE_KINDS[self.process_noise],
                                      *(names.index(c) for c in self.state_names)),
                          floats=(self.accel_noise_psd or 0.0, second_noise))
