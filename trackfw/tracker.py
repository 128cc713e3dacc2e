"""The tracker: components wired into one fusion cycle per sensor frame.

A :class:`Tracker` holds its components (configuration only); the run-time state is a
:class:`TrackerState` passed in and returned by the one verb, :meth:`Tracker.update`::

    state = tracker.initial_state()
    for frame in iter_frames(recording):
        state = tracker.update(state, frame)
        state.tracks.x          # (N, 4) fused objects, ego frame
"""

from __future__ import annotations

import logging
from collections.abc import Callable
from dataclasses import dataclass, field, replace
from functools import cached_property, lru_cache, partial
from typing import Literal

import numpy as np
from numpy.typing import NDArray
from pydantic import Field, model_validator

from trackfw import kalman
from trackfw.association import (
    Associator,
    Cost,
    GlobalNearestNeighbour,
    MahalanobisCost,
    PairSet,
)
from trackfw.components import Component
from trackfw.ego import EgoCompensation, PaperEgoCompensation
from trackfw.errors import ConfigError
from trackfw.fast import layout as kernels
from trackfw.fast.spec import Assembly, ErrorStates, assemble
from trackfw.frames import SensorFrame
from trackfw.gating import ChiSquareGate, Gate
from trackfw.geometry import VelocityFrame, affine_to_over_ground, affine_to_relative_rate
from trackfw.kalman import Array
from trackfw.management import FrameOutcome, PaperManagement, TrackManager
from trackfw.motion import ConstantVelocity, MotionModel, PredictedMeasurement
from trackfw.sensors import SensorError, SensorModel
from trackfw.tracks import TrackTable

log = logging.getLogger(__name__)

_CARTESIAN = ("x", "y", "vx", "vy")


@dataclass(frozen=True)
class FrameErrors:
    """The reporting sensor's error states in one frame's columns.

    ``B`` (m, d) puts the states on the measured columns (its ``sensor`` frame);
    ``idx`` (d,) is their place in the tracking state; ``mean``, ``birth_var`` (d,)
    their prior; ``line_of_sight`` the (along, across) state pairs with the rows of the
    measured ``x``-like and ``y``-like columns, rotated per track by :meth:`at`
    (with ``angular``, the across states scaled by the range);
    ``association_margin`` the error's ``SensorError.association_margin``.
    """

    B: Array
    idx: NDArray[np.intp]
    mean: Array
    birth_var: Array
    line_of_sight: tuple[tuple[int, int, int, int], ...] = ()
    association_margin: float = 0.0
    angular: bool = False

    def association_noise(self, R: Array, s: Array) -> Array:
        """The measurement noise the cost and the gate see: ``R`` plus
        ``association_margin B Sigma B^T`` (``Sigma`` the errors' stationary variances)
        at the sensor quantities ``s`` (N, 4)."""
        if self.association_margin == 0:
            return R
        B = self.at(s)
        return R + self.association_margin * ((B * self.birth_var) @ np.swapaxes(B, -1, -2))

    def at(self, s: Array) -> Array:
        """``B`` for objects at the sensor quantities ``s`` (N, 4): ``B`` itself, or one
        (N, m, d) with every line-of-sight pair rotated by the azimuth of ``s`` (with
        ``angular``, its across column times the range ``|s_xy|``: an angle's effect)."""
        if not self.line_of_sight:
            return self.B
        rxy = np.hypot(s[:, 0], s[:, 1])   # (cos, sin) of the azimuth: (x, y) / |xy|
        at_origin = rxy == 0.0             # (azimuth 0 at the origin, as arctan2's)
        safe = np.where(at_origin, 1.0, rxy)
        c = np.where(at_origin, 1.0, s[:, 0] / safe)
        sn = np.where(at_origin, 0.0, s[:, 1] / safe)
        r = rxy if self.angular else 1.0
        out = np.repeat(self.B[None], s.shape[0], axis=0)
        for ja, jc, rx, ry in self.line_of_sight:
            out[:, rx, ja], out[:, ry, ja] = c, sn          # along: (cos, sin)
            out[:, rx, jc], out[:, ry, jc] = -sn * r, c * r  # across: (-sin, cos) (x r)
        return out


#: per lane (sensor name, kind, measured columns): the sensor model, its compiled
#: configuration and its error states in those columns
_Lane = tuple[SensorModel, Assembly, FrameErrors | None]


@dataclass(frozen=True)
class TrackerState:
    """Run-time state between two frames: the track table and the last frame time.

    ``nis`` (K,) holds a diagnostic of the last frame: the normalised innovation squared
    ``y^T S^-1 y`` (``S = H P H^T + R``) of each track updated by that frame, with its
    assigned detection (the most likely one of a soft association); its degrees of
    freedom are the frame's number of measured columns.
    """

    tracks: TrackTable
    t: float | None = None
    nis: Array = field(default_factory=lambda: np.zeros(0))


def _state(tracks: TrackTable, t: float, nis: Array) -> TrackerState:
    """``TrackerState(tracks, t, nis)`` without the frozen dataclass's ``__init__`` and its
    three ``object.__setattr__`` calls (0.7 us; this, 0.35 us): the compiled frame's."""
    state = object.__new__(TrackerState)
    d = state.__dict__
    d["tracks"] = tracks
    d["t"] = t
    d["nis"] = nis
    return state


def _compiled_update(compiled: Assembly, tracks: TrackTable, frame: SensorFrame,
                     dt: float) -> tuple[TrackTable, Array]:
    """:func:`trackfw.fast.path.compiled_update`, imported (with numba) on first use."""
    global _compiled_update
    from trackfw.fast.path import compiled_update
    _compiled_update = compiled_update
    return compiled_update(compiled, tracks, frame, dt)


@lru_cache(maxsize=64)
def _state_to_sensor(rows: tuple[int, ...], n: int, velocity: str, speed_mps: float,
                     yaw_rate_rps: float) -> tuple[Array, Array]:
    """:meth:`Tracker.sensor_map` for the state rows ``rows`` of ``x, y, vx, vy`` in an
    ``n``-dimensional state (cached by value: read only)."""
    E = np.zeros((4, n))
    E[np.arange(4), list(rows)] = 1.0
    if velocity == "relative_rate":
        T, c = E, np.zeros(4)
    else:
        A, c = affine_to_relative_rate(speed_mps, yaw_rate_rps)
        T = A @ E
    T.flags.writeable = c.flags.writeable = False
    return T, c


class Tracker(Component):
    """A multi-sensor, multi-object tracker built from one component per stage.

    The defaults are the paper's reference configuration (Hajri & Rahal, section III):
    constant velocity, the paper's ego compensation, Mahalanobis cost on the predicted
    covariance, Hungarian assignment then a 0.9 chi-square gate, and the paper's list
    update. ``sensors`` maps a sensor name (or, as a fallback, a sensor kind such as
    ``radar``) to its :class:`~trackfw.sensors.SensorModel`.

    ``velocity`` is the tracking frame of the state's velocity. The paper's equations
    (prediction ``p + dt v``, then subtraction of the ego displacement) hold for the
    target's over-ground velocity expressed in the ego frame, so that is the reference:
    ``relative_rate`` detections are converted to it before the update, and the output
    is converted back to ``relative_rate`` (the ground truth's convention).
    ``velocity="relative_rate"`` tracks ``dr/dt`` of the ego frame instead, with the
    constant-velocity assumption on the relative motion and no ego compensation
    (:class:`~trackfw.ego.NoEgoCompensation`).

    The tracker never asks what a component is; the components declare what it needs:
    the motion model runs its own cycle over the track table (``initial_tracks``,
    ``predict_tracks`` with the ego stage handed in, ``correct_tracks``, so an IMM's
    mixing and per-model correction live in the model); a soft associator (``soft``)
    needs a motion model that takes one (``accepts_soft_association``), and an
    associator that names the gate its weights assume (``required_gate()``, PDA and
    JPDA) gets it: :attr:`active_gate` is that gate, else ``gate``; the ego
    compensation declares the velocity frame it is for (``state_velocity``).

    ``path="auto"`` runs the compiled cycle of :mod:`trackfw.fast` (numba) for a sensor
    when every component declares a kernel (``kernel()``: the standard components do)
    and numba is available, and the numpy path otherwise, for instance for a user's own
    component; both give the same tracks (tests/test_fast.py). ``path="numpy"`` always
    runs the numpy path. :meth:`path_for` says which one a sensor's frames take.

    Up to ``dense_pair_limit`` track/detection pairs, every pair is a candidate (the
    paper's full Hungarian). Beyond it, candidates come from a k-d tree pre-gate with the
    gate's own reach (:meth:`~trackfw.gating.Gate.search_radius`): exact for gate-first
    strategies; with the paper's assign-then-gate, pairs that the gate would reject
    anyway no longer take part in the assignment.
    """

    motion: MotionModel = Field(default_factory=ConstantVelocity)
    ego: EgoCompensation = Field(default_factory=PaperEgoCompensation)
    cost: Cost = Field(default_factory=MahalanobisCost)
    gate: Gate = Field(default_factory=ChiSquareGate)
    associator: Associator = Field(default_factory=GlobalNearestNeighbour)
    manager: TrackManager = Field(default_factory=PaperManagement)
    sensors: dict[str, SensorModel]
    velocity: VelocityFrame = "over_ground"
    dense_pair_limit: int = Field(default=4096, ge=0)
    path: Literal["auto", "general", "numpy"] = Field(
        default="auto", description="auto: the compiled cycle (trackfw.fast) when every "
        "component has a kernel and numba is available, else numpy; general: the same, "
        "but the general driver (run_cycle) also for the reference combination, which "
        "otherwise has its own (trackfw.fast.reference; for benchmarks and tests); "
        "numpy: always numpy")

    @model_validator(mode="after")
    def _check_parts(self) -> Tracker:
        if not self.sensors:
            raise ValueError("sensors: at least one sensor model is needed")
        motion = type(self.motion).__name__
        ego = type(self.ego).__name__
        associator = type(self.associator).__name__
        if self.ego.state_velocity != self.velocity:
            if self.velocity == "relative_rate":
                raise ValueError(
                    f"velocity='relative_rate' tracks the relative motion, which needs an ego "
                    f"compensation for states of that velocity (NoEgoCompensation), got ego "
                    f"{ego}, made for velocity={self.ego.state_velocity!r} (command line: "
                    f"velocity=relative_rate)")
            raise ValueError(
                f"velocity={self.velocity!r} needs an ego compensation (paper or exact), got "
                f"{ego}, made for velocity={self.ego.state_velocity!r}")
        if self.associator.soft and not self.motion.accepts_soft_association:
            raise ValueError(f"associator {associator} (soft association) with motion {motion} "
                             f"is not supported: {motion} corrects with one detection per "
                             f"track; use a hard association (gnn, gnn_gate_first, nn)")
        required = self.associator.required_gate()
        if required is not None and self.gate != required and self.gate != ChiSquareGate():
            log.warning("associator %s brings its own gate %r; the tracker's gate %r is not "
                        "used", associator, required, self.gate)
        for name, sensor in self.sensors.items():
            if not self.motion.uses_sensor_noise:
                continue
            got = sensor.process_noise_var
            if got is None or len(got) != self.motion.n:
                raise ValueError(
                    f"sensors.{name}.process_noise_var has {0 if got is None else len(got)} "
                    f"entries but motion model {motion} (process_noise='sensor') has the "
                    f"{self.motion.n}-dimensional state {list(self.motion.state_names)}")
        return self

    def sensor_model(self, sensor: str, kind: str = "other") -> SensorModel:
        """The model of ``sensor``, looked up by name, then by kind."""
        return self.sensors[self.sensor_key(sensor, kind)]

    def sensor_key(self, sensor: str, kind: str = "other") -> str:
        """The key in ``sensors`` of ``sensor``'s model: its name, else its kind."""
        for key in (sensor, kind):
            if self.sensors.get(key) is not None:
                return key
        raise ConfigError(
            f"tracker.sensors has no model for sensor '{sensor}' (kind '{kind}'); "
            f"configured: {sorted(self.sensors)}")

    @cached_property
    def error_layout(self) -> dict[str, SensorError]:
        """The sensors with an ``error``, by key of ``sensors`` and in its order: their
        states follow the motion model's components in the tracking state, named
        ``err_<key>_<column>`` (their places: :attr:`_error_index`)."""
        return {key: model.error for key, model in self.sensors.items()
                if model.error is not None}

    @cached_property
    def filter_motion(self) -> MotionModel:
        """The motion model the cycle runs: ``motion`` itself, or, when some sensor has an
        ``error``, ``motion`` over the state extended by the error states
        (:meth:`~trackfw.motion.MotionModel.with_error_states`)."""
        if not self.error_layout:
            return self.motion
        names = tuple(f"err_{key}_{c}" for key, error in self.error_layout.items()
                      for c in error.columns)
        return self.motion.with_error_states(names, tuple(self.error_layout.values()))

    @cached_property
    def _error_index(self) -> dict[str, NDArray[np.intp]]:
        """:attr:`error_layout`'s indices in :attr:`filter_motion`'s state (an IMM's
        common state orders its components by model)."""
        names = self.filter_motion.state_names
        return {key: np.array([names.index(f"err_{key}_{c}") for c in error.columns])
                for key, error in self.error_layout.items()}

    @cached_property
    def active_gate(self) -> Gate:
        """The gate in use: the associator's :meth:`~trackfw.association.Associator.
        required_gate` if it names one (a soft associator's weights assume their gate),
        else ``gate``."""
        required = self.associator.required_gate()
        return self.gate if required is None else required

    @cached_property
    def _assemblies(self) -> dict[tuple[int, int, tuple[str, ...]], Assembly]:
        """The compiled configuration per sensor model and measurement columns (keyed by
        the tracker too: ``model_copy`` hands the cache to the copy)."""
        return {}

    def compiled_kernels(self, sensor: SensorModel, measures: tuple[str, ...]) -> Assembly:
        """The compiled cycle's parameters for frames of ``sensor`` with columns
        ``measures`` (built once from the components' ``kernel()`` declarations), or an
        :class:`~trackfw.fast.spec.Assembly` without them saying why the numpy path runs."""
        key = (id(self), id(sensor), measures)
        found = self._assemblies.get(key)
        if found is None:
            found = self._assemblies[key] = self._assemble(sensor, measures)
        return found

    def _assemble(self, sensor: SensorModel, measures: tuple[str, ...]) -> Assembly:
        if self.path == "numpy":
            return Assembly(None, None, "path='numpy'")
        from trackfw.fast.jit import available
        if not available():
            return Assembly(None, None, "numba is not installed or is disabled "
                                        "(NUMBA_DISABLE_JIT)")
        errors = None
        if self.error_layout:
            errors, why = self._error_states(sensor, measures)
            if errors is None:
                return Assembly(None, None, why)
        motion = self.filter_motion
        noise = None
        if motion.uses_sensor_noise and sensor.process_noise_var is not None:
            pad = max(0, motion.n - len(sensor.process_noise_var))   # no P_S on error states
            noise = (*sensor.process_noise_var, *(0.0,) * pad)
        found = assemble(
            motion=motion.kernel(), ego=self.ego.kernel(),
            sensor=sensor.kernel(measures), cost=self.cost.kernel(),
            gate=self.active_gate.kernel(len(measures)), associator=self.associator.kernel(),
            manager=self.manager.kernel(), state_names=motion.state_names,
            measures=measures, process_noise_var=noise, birth_var=self.motion.birth_var,
            over_ground=self.velocity == "over_ground", dense_pair_limit=self.dense_pair_limit,
            errors=errors)
        if self.path == "general":   # no driver of the reference combination's own
            found = replace(found, reference_pairs=-1)
        return found

    def _error_states(self, sensor: SensorModel, measures: tuple[str, ...]
                      ) -> tuple[ErrorStates | None, str]:
        """The error states for the compiled cycle with frames of ``sensor`` in the
        columns ``measures`` (:class:`~trackfw.fast.spec.ErrorStates`), or None and why."""
        idx: list[int] = []
        kind: list[int] = []
        tau: list[float] = []
        q: list[float] = []
        first: dict[str, int] = {}
        for key, error in self.error_layout.items():
            law = error.kernel()
            if law is None:
                return None, f"the error {type(error).__name__} has no compiled kernel"
            first[key] = len(idx)
            idx += [int(i) for i in self._error_index[key]]
            kind += [law.kernel] * error.d
            tau += law.floats[:error.d]
            q += law.floats[error.d:]
        mean = np.concatenate([e.prior_mean for e in self.error_layout.values()])
        birth = np.concatenate([e.birth_var for e in self.error_layout.values()])
        keys = [k for k, v in self.sensors.items() if v is sensor]
        if len(keys) > 1:     # one model object under several keys: whose error states?
            return None, f"one sensor model under the keys {keys} with error states"
        own = self.error_layout.get(keys[0]) if keys else None
        lane: tuple[int, ...] = ()
        columns: tuple[int, ...] = ()
        pairs: tuple[tuple[int, int, int, int], ...] = ()
        frame, margin = kernels.ERR_FRAME_SENSOR, 0.0
        if own is not None:
            if any(c not in measures for c in own.columns):
                return None, "the frames lack a column of the sensor's error"
            fe = self._errors_in(keys[0], own, measures)
            lane = tuple(range(first[keys[0]], first[keys[0]] + own.d))
            columns = tuple(int(row) for row in np.argmax(fe.B, axis=0))
            pairs = fe.line_of_sight
            frame = (kernels.ERR_FRAME_SENSOR if not pairs else
                     kernels.ERR_FRAME_ANGULAR if fe.angular else
                     kernels.ERR_FRAME_LINE_OF_SIGHT)
            margin = fe.association_margin
        return ErrorStates(tuple(idx), tuple(kind), tuple(tau), tuple(q),
                           tuple(float(v) for v in mean), tuple(float(v) for v in birth),
                           lane, columns, frame, pairs, margin), ""

    def path_for(self, sensor: str, kind: str, measures: tuple[str, ...]) -> str:
        """``"compiled"`` or ``"numpy"`` with the reason: the path of this sensor's frames."""
        found = self.compiled_kernels(self.sensor_model(sensor, kind), tuple(measures))
        return "compiled" if found.ci is not None else f"numpy ({found.reason})"

    @cached_property
    def _lanes(self) -> dict[tuple[int, str, str, tuple[str, ...]], _Lane]:
        """Per sensor name, kind and measured columns of a frame: its sensor model,
        compiled configuration and error states (keyed by the tracker too, as
        :attr:`_assemblies`)."""
        return {}

    def _lane(self, frame: SensorFrame) -> _Lane:
        key = (id(self), frame.sensor, frame.kind, frame.measures)
        found = self._lanes.get(key)
        if found is None:
            name = self.sensor_key(frame.sensor, frame.kind)
            sensor = self.sensors[name]
            found = self._lanes[key] = (sensor, self.compiled_kernels(sensor, frame.measures),
                                        self._frame_errors(name, frame))
        return found

    def frame_assembly(self, frame: SensorFrame) -> Assembly | None:
        """The compiled configuration of ``frame``'s sensor (its lane), or None when
        its frames take the numpy path (``trackfw.pipeline.run_tracker`` runs the
        compiled ones many at a time)."""
        compiled = self._lane(frame)[1]
        return compiled if compiled.ci is not None else None

    def initial_state(self) -> TrackerState:
        """An empty track list (the motion model's table)."""
        return TrackerState(tracks=self.filter_motion.initial_tracks())

    def update(self, state: TrackerState, frame: SensorFrame) -> TrackerState:
        """One fusion cycle: the fused list after the sensor frame ``frame``.

        Prediction to ``frame.t`` with the sensor's process noise and ego compensation
        with the frame's odometry (the motion model's ``predict_tracks``), the sensor's
        prediction, cost, gate, association, correction (the motion model's
        ``correct_tracks``) and track management. Frames must come in non-decreasing
        time order.
        """
        found = self._lanes.get((id(self), frame.sensor, frame.kind, frame.measures))
        sensor, compiled, errors = self._lane(frame) if found is None else found
        tracks = state.tracks
        dt = 0.0 if state.t is None else frame.t - state.t
        if dt < 0:
            raise ConfigError(f"frames must be in time order: frame at t={frame.t} after "
                              f"t={state.t}")
        if compiled.ci is not None:
            updated, nis = _compiled_update(compiled, tracks, frame, dt)
            return _state(updated, frame.t, nis)
        tracks = self._predict(tracks, sensor, frame, dt)
        T, c = self.sensor_map(frame.speed_mps, frame.yaw_rate_rps)
        measure = partial(self._measurement, sensor, T, c, frame.measures, errors=errors)
        pred = measure(tracks.x, tracks.P)
        z = frame.z
        R_assoc = pred.R if errors is None else errors.association_noise(
            pred.R, tracks.x @ T.T + c)
        if self.filter_motion.associates_per_model and tracks.N and frame.M:
            pairs, cost, admit = self._per_model_pairs(tracks, measure, T, c, z, frame,
                                                       errors, pred, R_assoc)
        else:
            pairs = self._candidates(pred.z_pred, pred.Pzz, z, R_assoc, frame.measures,
                                     pred.angular)
            cost, admit = self.cost.cost(pairs), self.active_gate.admit(pairs)
        assoc = self.associator.associate(pairs, cost, admit)
        nis = self._nis(pred, z, assoc.track_index, assoc.detection_index)
        tracks, x_upd, P_upd = self.filter_motion.correct_tracks(tracks, assoc, z, pred,
                                                                 measure)
        x_birth, P_birth = self._births(sensor, z[assoc.unassigned_detections(frame.M)],
                                        frame, errors)
        outcome = FrameOutcome(
            t=frame.t, predicted=tracks, association=assoc, x_updated=x_upd,
            P_updated=P_upd, x_birth=x_birth, P_birth=P_birth,
            fov_deg=frame.fov_deg, max_range_m=frame.max_range_m, n_detections=frame.M,
        )
        return TrackerState(tracks=self.manager.manage(outcome), t=frame.t, nis=nis)

    @staticmethod
    def _nis(pred: PredictedMeasurement, z: Array, ti: NDArray[np.intp],
             di: NDArray[np.intp]) -> Array:
        """``y^T S^-1 y`` of the pairs ``(ti, di)`` (see :class:`TrackerState`)."""
        if not len(ti):
            return np.zeros(0)
        y = kalman.wrap_angles(z[di] - pred.z_pred[ti], pred.angular)
        L = np.asarray(np.linalg.cholesky(pred.Pzz[ti] + pred.noise(ti)), float)
        return kalman.whitened_sq(y, L)

    def _predict(self, tracks: TrackTable, sensor: SensorModel, frame: SensorFrame,
                 dt: float) -> TrackTable:
        """The motion model's prediction to the frame time, with the ego stage bound to
        the frame's odometry."""
        if not tracks.N:
            return tracks
        motion = self.filter_motion
        names = motion.state_names
        Q = sensor.process_noise(self.motion.n) if motion.uses_sensor_noise else None
        if Q is not None and Q.shape[0] != tracks.n:      # error states: no P_S on them
            Q = np.pad(Q, (0, tracks.n - Q.shape[0]))

        def compensate(x: Array, P: Array) -> tuple[Array, Array]:
            return self.ego.compensate(x, P, names, frame.speed_mps, frame.yaw_rate_rps, dt)

        return motion.predict_tracks(tracks, dt, Q, compensate)

    def _frame_errors(self, key: str, frame: SensorFrame) -> FrameErrors | None:
        """The error states of sensor model ``key`` in the columns of ``frame``, or None
        (raises when the frames lack a column of the error)."""
        error = self.error_layout.get(key)
        if error is None:
            return None
        unknown = [c for c in error.columns if c not in frame.measures]
        if unknown:
            raise ConfigError(
                f"tracker.sensors.{key}.error.columns: {unknown} not measured by sensor "
                f"'{frame.sensor}' (its frames have {list(frame.measures)})")
        return self._errors_in(key, error, frame.measures)

    def _errors_in(self, key: str, error: SensorError, measures: tuple[str, ...]
                   ) -> FrameErrors:
        """``error`` (sensor model ``key``'s, every column in ``measures``) in the
        columns ``measures``: what the numpy path and the compiled assembly both use."""
        B = np.zeros((len(measures), error.d))
        for j, column in enumerate(error.columns):
            B[measures.index(column), j] = 1.0
        rows = tuple((ja, jc, measures.index(error.columns[ja]),
                      measures.index(error.columns[jc]))
                     for ja, jc in error.line_of_sight_pairs)
        return FrameErrors(B, self._error_index[key], error.prior_mean, error.birth_var, rows,
                           error.association_margin, error.frame == "angular")

    def _measurement(self, sensor: SensorModel, T: Array, c: Array, measures: tuple[str, ...],
                     x: Array, P: Array,
                     errors: FrameErrors | None = None
                     ) -> PredictedMeasurement:
        """The sensor's prediction for states ``x, P`` with the state/measurement
        cross-covariance; with a linear sensor also ``H`` in the state (for Joseph).

        With the sensor's error states ``errors`` (:class:`FrameErrors`) the measurement is
        ``h(s) + B e``: with ``G`` the sensor's (linearised) measurement matrix in the
        state (``H T``; ``Psz^T Ps^-1 T`` for a non-linear sensor), ``z_pred += B e``,
        ``Pzz += G P_xe B^T + B P_ex G^T + B P_ee B^T``, ``Pxz += P_:e B^T``, ``H += B``
        on the error columns. Line-of-sight errors have one ``B`` per track, at the
        azimuth of its predicted position (taken as known: the update is then the
        general ``P - K S K^T``, not Joseph's, which needs one ``H``)."""
        Ps = kalman.right_matmul(T @ P, T.T)
        s = x @ T.T + c
        pred = sensor.measure(s, Ps, measures)
        if pred.H is not None:
            H_full = pred.H @ T
            Pxz = kalman.right_matmul(P, H_full.T)
        else:
            H_full = None
            Gt = T.T @ np.linalg.solve(Ps, pred.Psz)            # (N, n, m)
            Pxz = P @ Gt
        if errors is None:
            return PredictedMeasurement(pred.z_pred, pred.Pzz, pred.R, Pxz, H_full, pred.angular)
        idx = errors.idx
        B = errors.at(s)                                        # (m, d) or (N, m, d)
        Bt = np.swapaxes(B, -1, -2)
        PxeBt = P[:, :, idx] @ Bt                               # (N, n, m)
        GPxeBt = np.swapaxes(Pxz, 1, 2)[:, :, idx] @ Bt         # G P_xe B^T = (P G^T)^T_e B^T
        Pzz = pred.Pzz + GPxeBt + np.swapaxes(GPxeBt, 1, 2) + B @ P[:, idx][:, :, idx] @ Bt
        z_pred = pred.z_pred + (x[:, idx] @ B.T if B.ndim == 2
                                else np.einsum("nij,nj->ni", B, x[:, idx]))
        if H_full is not None and B.ndim == 3:
            H_full = None
        elif H_full is not None:
            H_full = H_full.copy()
            H_full[:, idx] += B
        return PredictedMeasurement(z_pred, kalman.symmetrize(Pzz), pred.R, Pxz + PxeBt,
                                    H_full, pred.angular)

    @cached_property
    def _sensor_rows(self) -> tuple[Array, list[int]]:
        """``E`` (4, n) selecting ``x, y, vx, vy`` from the state, and their indices."""
        idx = [self.filter_motion.index(c) for c in _CARTESIAN]
        E = np.zeros((4, self.filter_motion.n))
        E[np.arange(4), idx] = 1.0
        return E, idx

    def sensor_map(self, speed_mps: float, yaw_rate_rps: float) -> tuple[Array, Array]:
        """``(T, c)``: the sensor quantities ``s = [x, y, vx, vy]`` (``relative_rate``
        velocity) of a state ``x`` are ``T x + c``; ``T`` is (4, n). Both are cached by
        value and read only."""
        return _state_to_sensor(tuple(self._sensor_rows[1]), self.filter_motion.n, self.velocity,
                                speed_mps, yaw_rate_rps)

    def _births(self, sensor: SensorModel, z: Array, frame: SensorFrame,
                errors: FrameErrors | None = None) -> tuple[Array, Array]:
        """States of new tracks from unassociated detections, in the tracking frame.

        With error states: every sensor's start at their prior mean and variance,
        uncorrelated; the reporting sensor's (``errors``) error ``e`` is in the detection
        (``z = h(s) + B e + v``), so ``s`` starts from ``z - B mu`` with covariance
        ``P_s + J B Sigma B^T J^T`` and ``Cov(s, e) = -J B Sigma`` (``J = ds/dz`` of the
        sensor's ``initiate``, by central differences; exact for a linear sensor)."""
        if not z.shape[0]:
            errors = None
        if errors is None:
            s0, Ps0 = sensor.initiate(z, frame.measures)
            Pse = None
        else:
            B = (errors.at(sensor.initiate(z, frame.measures)[0]) if errors.line_of_sight
                 else errors.B)                                          # (m, d) / (K, m, d)
            z = z - np.einsum("...ij,j->...i", B, errors.mean)
            s0, Ps0 = sensor.initiate(z, frame.measures)
            JB = self._initiate_jacobian(sensor, z, frame.measures) @ B    # (K, 4, d)
            Sigma = errors.birth_var
            Ps0 = Ps0 + np.matmul(JB * Sigma, np.swapaxes(JB, 1, 2))
            Pse = -(JB * Sigma)
        if self.velocity == "over_ground":
            A, b = affine_to_over_ground(frame.speed_mps, frame.yaw_rate_rps)
            s0, Ps0 = s0 @ A.T + b, kalman.right_matmul(A @ Ps0, A.T)
            Pse = None if Pse is None else A @ Pse
        motion = self.filter_motion
        n = motion.n
        E, idx = self._sensor_rows
        if n == 4 and idx == [0, 1, 2, 3]:
            return s0, Ps0
        x0 = s0 @ E
        P0 = E.T @ Ps0 @ E
        P0 += sensor.unmeasured_var * (np.eye(n) - E.T @ E)
        for name, var in self.motion.birth_var.items():   # uncorrelated: only the diagonal
            i = motion.index(name)
            P0[:, i, i] = var
        for key, error in self.error_layout.items():
            ie = self._error_index[key]
            x0[:, ie] = error.prior_mean
            P0[:, ie, ie] = error.birth_var
        if Pse is not None and errors is not None:
            ie = errors.idx
            cross = E.T @ Pse                                              # (K, n, d)
            P0[:, :, ie] += cross
            P0[:, ie, :] += np.swapaxes(cross, 1, 2)
        return x0, P0

    @staticmethod
    def _initiate_jacobian(sensor: SensorModel, z: Array, measures: tuple[str, ...]) -> Array:
        """``ds/dz`` (K, 4, m) of ``sensor.initiate`` at the detections ``z`` (K, m), by
        central differences (step ``1e-4 (1 + |z|)``)."""
        K, m = z.shape
        h = 1e-4 * (1.0 + np.abs(z))                                       # (K, m)
        steps = np.zeros((m, K, m))
        steps[np.arange(m), :, np.arange(m)] = h.T
        plus, _ = sensor.initiate((z[None] + steps).reshape(m * K, m), measures)
        minus, _ = sensor.initiate((z[None] - steps).reshape(m * K, m), measures)
        d = (plus - minus).reshape(m, K, 4) / (2.0 * h.T[:, :, None])     # (m, K, 4)
        return np.transpose(d, (1, 2, 0))

    def _per_model_pairs(self, tracks: TrackTable,
                         measure: Callable[[Array, Array], PredictedMeasurement], T: Array,
                         c: Array, z: Array, frame: SensorFrame,
                         errors: FrameErrors | None, pred: PredictedMeasurement,
                         R_assoc: Array) -> tuple[PairSet, Array, NDArray[np.bool_]]:
        """The candidate pairs with each pair's cost and gate decision from the likeliest
        of its track's per-model predictions (``associates_per_model``): each model's
        prediction is a candidate of its own (``N r`` rows), scored by the cost and the
        gate; a pair is admitted when some model's is, with the least cost among the
        admitted ones (else among all); with ``association_min_probability`` only the
        models at least that likely take part; with ``association_after_s`` only the
        tracks whose last hit is at least that old, the others by their mixture. The
        pairs returned carry the mixture's innovations (the associators read only their
        indices)."""
        assert tracks.mode_x is not None and tracks.mode_P is not None
        N, r, n = tracks.mode_x.shape
        M = z.shape[0]
        measures = frame.measures
        xs, Ps = tracks.mode_x.reshape(N * r, n), tracks.mode_P.reshape(N * r, n, n)
        pm = measure(xs, Ps)
        R_m = pm.R if errors is None else errors.association_noise(pm.R, xs @ T.T + c)
        pp = self._candidates(pm.z_pred, pm.Pzz, z, R_m, measures, pm.angular)
        cost_m, admit_m = self.cost.cost(pp), self.active_gate.admit(pp)
        p_min = self.filter_motion.association_min_probability
        if p_min > 0:       # the models too unlikely take no part (one always does)
            assert tracks.mode_prob is not None
            unlikely = tracks.mode_prob.reshape(N * r)[pp.track] < p_min
            cost_m = np.where(unlikely, np.inf, cost_m)
            admit_m = admit_m & ~unlikely
        key = (pp.track // r) * M + pp.det
        after = self.filter_motion.association_after_s
        if after > 0:       # the tracks hit lately: their mixture's pairs instead
            recent = frame.t - tracks.last_hit_t < after
            mixed = self._candidates(pred.z_pred, pred.Pzz, z, R_assoc, measures, pred.angular)
            own = recent[mixed.track]
            per = ~recent[pp.track // r]
            key = np.concatenate([key[per], mixed.track[own] * M + mixed.det[own]])
            cost_m = np.concatenate([cost_m[per], self.cost.cost(mixed)[own]])
            admit_m = np.concatenate([admit_m[per], self.active_gate.admit(mixed)[own]])
        order = np.lexsort((cost_m, ~admit_m, key))    # per pair: admitted first, then cheapest
        _, first = np.unique(key[order], return_index=True)
        pick = order[first]                            # sorted by key: track, then detection
        track, det = (key[pick] // M).astype(np.intp), (key[pick] % M).astype(np.intp)
        y = kalman.wrap_angles(z[det] - pred.z_pred[track], pred.angular)
        pairs = PairSet(N=N, M=M, track=track, det=det, y=y, HPHt=pred.Pzz, R=R_assoc,
                        measures=measures)
        return pairs, cost_m[pick], admit_m[pick]

    def _candidates(self, z_pred: Array, Pzz: Array, z: Array, R: Array,
                    measures: tuple[str, ...], angular: tuple[int, ...]) -> PairSet:
        """Every pair for small problems; spatially pre-gated pairs beyond
        ``dense_pair_limit`` (when the gate can bound its reach)."""
        if z_pred.shape[0] * z.shape[0] > self.dense_pair_limit:
            radius = self.active_gate.search_radius(Pzz, R, measures)
            if radius is not None:
                return PairSet.near_pairs(z_pred, Pzz, z, R, measures, radius, angular)
        return PairSet.all_pairs(z_pred, Pzz, z, R, measures, angular)

    def report(self, tracks: TrackTable, frame: SensorFrame) -> tuple[Array, Array]:
        """Track means (N, 4) and covariances (N, 4, 4) of ``[x, y, vx, vy]`` in the
        ``relative_rate`` convention (the recording format's), at ``frame``'s odometry."""
        T, c = self.sensor_map(frame.speed_mps, frame.yaw_rate_rps)
        return tracks.x @ T.T + c, T @ tracks.P @ T.T

    def report_rows(self, tracks: TrackTable, speed_mps: Array, yaw_rate_rps: Array,
                    rows: NDArray[np.intp] | None = None) -> tuple[Array, Array]:
        """:meth:`report` of many frames at once: row ``k`` of ``tracks`` (of
        ``tracks.take(rows)`` with ``rows``) at the odometry ``speed_mps[k]``,
        ``yaw_rate_rps[k]`` (K,) of its frame. The same values, bit for bit, as
        :meth:`report` frame by frame: ``T`` selects ``x, y, vx, vy`` and, with
        over-ground velocity, adds ``w y`` to ``vx`` and ``-w x`` to ``vy``; numpy's
        products sum from zero over the columns, so each entry here is that sum of the
        terms where ``T`` is not zero (the others add zeros: no change; at most two
        terms, so their order does not matter). The rows of a compiled path's table
        are read in place (:func:`trackfw.fast.report.report_packed`, the same sums)."""
        i0, i1, i2, i3 = self._sensor_rows[1]
        if rows is not None:
            from trackfw.fast.table import buffers
            bufs = buffers(tracks)
            if bufs is not None:
                from trackfw.fast.report import report_packed
                return report_packed(bufs[0], np.asarray(rows, np.int64), tracks.n,
                                     np.array([i0, i1, i2, i3], np.int64),
                                     self.velocity == "over_ground",
                                     np.asarray(speed_mps, float),
                                     np.asarray(yaw_rate_rps, float))
            x, P = tracks.x[rows], tracks.P[rows]    # only the two fields reported
        else:
            x, P = tracks.x, tracks.P
        K = x.shape[0]
        if self.velocity != "over_ground":
            xo = np.stack([0.0 + x[:, i0], 0.0 + x[:, i1], 0.0 + x[:, i2], 0.0 + x[:, i3]],
                          axis=1) + 0.0
            TP = 0.0 + P[:, [i0, i1, i2, i3], :]
            return xo, 0.0 + TP[:, :, [i0, i1, i2, i3]]
        w = np.asarray(yaw_rate_rps, float).reshape(K, 1) + 0.0     # T's entries w, -w
        v = -w + 0.0
        s = -np.asarray(speed_mps, float)
        xo = np.empty((K, 4))
        xo[:, 0] = (0.0 + x[:, i0]) + 0.0
        xo[:, 1] = (0.0 + x[:, i1]) + 0.0
        xo[:, 2] = ((0.0 + x[:, i1] * w[:, 0]) + x[:, i2]) + s
        xo[:, 3] = ((0.0 + x[:, i0] * v[:, 0]) + x[:, i3]) + 0.0
        TP = np.empty((K, 4, P.shape[2]))                              # T P
        TP[:, 0] = 0.0 + P[:, i0]
        TP[:, 1] = 0.0 + P[:, i1]
        TP[:, 2] = (0.0 + w * P[:, i1]) + P[:, i2]
        TP[:, 3] = (0.0 + v * P[:, i0]) + P[:, i3]
        Po = np.empty((K, 4, 4))                                       # (T P) T^T
        Po[:, :, 0] = 0.0 + TP[:, :, i0]
        Po[:, :, 1] = 0.0 + TP[:, :, i1]
        Po[:, :, 2] = (0.0 + TP[:, :, i1] * w) + TP[:, :, i2]
        Po[:, :, 3] = (0.0 + TP[:, :, i0] * v) + TP[:, :, i3]
        return xo, Po
