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
from dataclasses import dataclass, field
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
from trackfw.fast.spec import Assembly, assemble
from trackfw.frames import SensorFrame
from trackfw.gating import ChiSquareGate, Gate
from trackfw.geometry import VelocityFrame, affine_to_over_ground, affine_to_relative_rate
from trackfw.kalman import Array
from trackfw.management import FrameOutcome, PaperManagement, TrackManager
from trackfw.motion import ConstantVelocity, MotionModel, PredictedMeasurement
from trackfw.sensors import SensorModel
from trackfw.tracks import TrackTable

log = logging.getLogger(__name__)

_CARTESIAN = ("x", "y", "vx", "vy")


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


_NO_NIS = np.zeros(0)
_NO_NIS.flags.writeable = False


def _compiled_update(compiled: Assembly, tracks: TrackTable, frame: SensorFrame,
                     dt: float) -> TrackTable:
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
    path: Literal["auto", "numpy"] = Field(
        default="auto", description="auto: the compiled cycle (trackfw.fast) when every "
        "component has a kernel and numba is available, else numpy; numpy: always numpy")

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
        model = self.sensors.get(sensor) or self.sensors.get(kind)
        if model is None:
            raise ConfigError(
                f"tracker.sensors has no model for sensor '{sensor}' (kind '{kind}'); "
                f"configured: {sorted(self.sensors)}")
        return model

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
        return assemble(
            motion=self.motion.kernel(), ego=self.ego.kernel(),
            sensor=sensor.kernel(measures), cost=self.cost.kernel(),
            gate=self.active_gate.kernel(len(measures)), associator=self.associator.kernel(),
            manager=self.manager.kernel(), state_names=self.motion.state_names,
            measures=measures,
            process_noise_var=sensor.process_noise_var if self.motion.uses_sensor_noise
            else None, birth_var=self.motion.birth_var,
            over_ground=self.velocity == "over_ground", dense_pair_limit=self.dense_pair_limit)

    def path_for(self, sensor: str, kind: str, measures: tuple[str, ...]) -> str:
        """``"compiled"`` or ``"numpy"`` with the reason: the path of this sensor's frames."""
        found = self.compiled_kernels(self.sensor_model(sensor, kind), tuple(measures))
        return "compiled" if found.ci is not None else f"numpy ({found.reason})"

    @cached_property
    def _lanes(self) -> dict[tuple[int, str, str, tuple[str, ...]],
                             tuple[SensorModel, Assembly]]:
        """Per sensor name, kind and measured columns of a frame: its sensor model and
        compiled configuration (keyed by the tracker too, as :attr:`_assemblies`)."""
        return {}

    def _lane(self, frame: SensorFrame) -> tuple[SensorModel, Assembly]:
        key = (id(self), frame.sensor, frame.kind, frame.measures)
        found = self._lanes.get(key)
        if found is None:
            sensor = self.sensor_model(frame.sensor, frame.kind)
            found = self._lanes[key] = (sensor, self.compiled_kernels(sensor, frame.measures))
        return found

    def initial_state(self) -> TrackerState:
        """An empty track list (the motion model's table)."""
        return TrackerState(tracks=self.motion.initial_tracks())

    def update(self, state: TrackerState, frame: SensorFrame) -> TrackerState:
        """One fusion cycle: the fused list after the sensor frame ``frame``.

        Prediction to ``frame.t`` with the sensor's process noise and ego compensation
        with the frame's odometry (the motion model's ``predict_tracks``), the sensor's
        prediction, cost, gate, association, correction (the motion model's
        ``correct_tracks``) and track management. Frames must come in non-decreasing
        time order.
        """
        found = self._lanes.get((id(self), frame.sensor, frame.kind, frame.measures))
        sensor, compiled = self._lane(frame) if found is None else found
        tracks = state.tracks
        dt = 0.0 if state.t is None else frame.t - state.t
        if dt < 0:
            raise ConfigError(f"frames must be in time order: frame at t={frame.t} after "
                              f"t={state.t}")
        if compiled.ci is not None:
            return TrackerState(_compiled_update(compiled, tracks, frame, dt), frame.t,
                                _NO_NIS)
        tracks = self._predict(tracks, sensor, frame, dt)
        T, c = self.sensor_map(frame.speed_mps, frame.yaw_rate_rps)
        measure = partial(self._measurement, sensor, T, c, frame.measures)
        pred = measure(tracks.x, tracks.P)
        z = frame.z
        pairs = self._candidates(pred.z_pred, pred.Pzz, z, pred.R, frame.measures, pred.angular)
        assoc = self.associator.associate(pairs, self.cost.cost(pairs),
                                          self.active_gate.admit(pairs))
        nis = self._nis(pred, z, assoc.track_index, assoc.detection_index)
        tracks, x_upd, P_upd = self.motion.correct_tracks(tracks, assoc, z, pred, measure)
        x_birth, P_birth = self._births(sensor, z[assoc.unassigned_detections(frame.M)],
                                        frame)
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
        names = self.motion.state_names
        Q = sensor.process_noise(tracks.n) if self.motion.uses_sensor_noise else None

        def compensate(x: Array, P: Array) -> tuple[Array, Array]:
            return self.ego.compensate(x, P, names, frame.speed_mps, frame.yaw_rate_rps, dt)

        return self.motion.predict_tracks(tracks, dt, Q, compensate)

    def _measurement(self, sensor: SensorModel, T: Array, c: Array, measures: tuple[str, ...],
                     x: Array, P: Array) -> PredictedMeasurement:
        """The sensor's prediction for states ``x, P`` with the state/measurement
        cross-covariance; with a linear sensor also ``H`` in the state (for Joseph)."""
        Ps = kalman.right_matmul(T @ P, T.T)
        pred = sensor.measure(x @ T.T + c, Ps, measures)
        if pred.H is not None:
            H_full = pred.H @ T
            return PredictedMeasurement(pred.z_pred, pred.Pzz, pred.R,
                                        kalman.right_matmul(P, H_full.T), H_full, pred.angular)
        return PredictedMeasurement(pred.z_pred, pred.Pzz, pred.R,
                                    P @ T.T @ np.linalg.solve(Ps, pred.Psz), None, pred.angular)

    @cached_property
    def _sensor_rows(self) -> tuple[Array, list[int]]:
        """``E`` (4, n) selecting ``x, y, vx, vy`` from the state, and their indices."""
        idx = [self.motion.index(c) for c in _CARTESIAN]
        E = np.zeros((4, self.motion.n))
        E[np.arange(4), idx] = 1.0
        return E, idx

    def sensor_map(self, speed_mps: float, yaw_rate_rps: float) -> tuple[Array, Array]:
        """``(T, c)``: the sensor quantities ``s = [x, y, vx, vy]`` (``relative_rate``
        velocity) of a state ``x`` are ``T x + c``; ``T`` is (4, n). Both are cached by
        value and read only."""
        return _state_to_sensor(tuple(self._sensor_rows[1]), self.motion.n, self.velocity,
                                speed_mps, yaw_rate_rps)

    def _births(self, sensor: SensorModel, z: Array, frame: SensorFrame) -> tuple[Array, Array]:
        """States of new tracks from unassociated detections, in the tracking frame."""
        s0, Ps0 = sensor.initiate(z, frame.measures)
        if self.velocity == "over_ground":
            A, b = affine_to_over_ground(frame.speed_mps, frame.yaw_rate_rps)
            s0, Ps0 = s0 @ A.T + b, kalman.right_matmul(A @ Ps0, A.T)
        n = self.motion.n
        E, idx = self._sensor_rows
        if n == 4 and idx == [0, 1, 2, 3]:
            return s0, Ps0
        x0 = s0 @ E
        P0 = E.T @ Ps0 @ E
        P0 += sensor.unmeasured_var * (np.eye(n) - E.T @ E)
        for name, var in self.motion.birth_var.items():   # uncorrelated: only the diagonal
            i = self.motion.index(name)
            P0[:, i, i] = var
        return x0, P0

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

    def report_rows(self, tracks: TrackTable, speed_mps: Array,
                    yaw_rate_rps: Array) -> tuple[Array, Array]:
        """:meth:`report` of many frames at once: row ``k`` of ``tracks`` at the odometry
        ``speed_mps[k]``, ``yaw_rate_rps[k]`` (K,) of its frame. The same values, bit for
        bit, as :meth:`report` frame by frame: ``T`` selects ``x, y, vx, vy`` and, with
        over-ground velocity, adds ``w y`` to ``vx`` and ``-w x`` to ``vy``; numpy's
        products sum from zero over the columns, so each entry here is that sum of the
        terms where ``T`` is not zero (the others add zeros: no change; at most two
        terms, so their order does not matter)."""
        i0, i1, i2, i3 = self._sensor_rows[1]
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
