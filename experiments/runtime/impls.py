"""One fusion cycle, three ways, on the same :class:`~experiments.runtime.scene.Scene`.

* ``trackfw``: :meth:`trackfw.Tracker.update` on a :class:`~trackfw.TrackTable`.
* ``stonesoup``: Stone Soup components composed into the same tracker: a
  ``KalmanPredictor`` with a linear-Gaussian constant-velocity transition (``F(dt)``,
  ``Q = P_S``), a ``KalmanUpdater`` (Joseph form), a ``DistanceHypothesiser`` with the
  ``SquaredMahalanobis`` measure inside a ``DistanceGater``, ``GNNWith2DAssignment``,
  a ``SimpleMeasurementInitiator`` and an ``UpdateTimeStepsDeleter``.
* ``filterpy_loop``: one filterpy ``KalmanFilter`` per track, a Python loop over the
  tracks for the distances and the updates, and scipy's Hungarian: what a user writes
  by hand.

The common configuration (the only one all three can express identically):

* prediction with ``F(dt)`` and the constant process noise ``Q = P_S`` of the lidar of
  ``conf/tracker/paper.yaml``; no ego motion (speed 0, yaw rate 0, so trackfw's ego
  compensation and velocity conversion are identities and the others skip them);
* cost ``d2 = y^T C^-1 y`` with ``C = H P H^T`` (``covariance="predicted"``, the paper's)
  or ``C = S = H P H^T + R`` (``"innovation"``);
* gate ``d2 < gamma``, ``gamma = chi2.ppf(0.9, 4)``, applied *before* the assignment;
* assignment: maximum number of gated pairs, then minimum total ``d2`` (trackfw
  ``GlobalNearestNeighbour(gate="before")``). Stone Soup's ``GNNWith2DAssignment``
  minimises the sum of the chosen distances plus ``missed_distance`` per unassigned
  track, so its miss cost is set to ``BIG > gamma * min(N, M)`` (a miss always costs more
  than any set of gated pairs can save) and the gate is a ``DistanceGater``; the
  filterpy loop gives the non-gated pairs the cost ``BIG`` in a dense matrix;
* Kalman update of every assigned track, deletion of every unassigned track, a new track
  ``x = z``, ``P = R`` (``H = I``) for every unassigned detection.

Outputs are compared through :class:`CycleOutput`, sorted by a key that is the input
track id for a continuing track and ``BIRTH_KEY + j`` for a track born from detection
``j``.
"""

from __future__ import annotations

import datetime as dtm
from abc import ABC, abstractmethod
from dataclasses import dataclass
from pathlib import Path
from typing import Any, ClassVar, Literal

import numpy as np
from numpy.typing import NDArray
from scipy.optimize import linear_sum_assignment
from scipy.stats import chi2

from experiments.runtime.scene import Scene
from trackfw import ConfigError, SensorFrame, Tracker, TrackerState, TrackTable, build_tracker
from trackfw.association import GlobalNearestNeighbour, MahalanobisCost
from trackfw.fast.jit import njit
from trackfw.gating import ChiSquareGate
from trackfw.management import PaperManagement
from trackfw.motion import ConstantVelocity
from trackfw.sensors import LinearSensor
from trackfw.tracks import CONFIRMED

Array = NDArray[np.float64]
CovarianceChoice = Literal["predicted", "innovation"]

REPO = Path(__file__).resolve().parents[2]
PAPER_CONFIG = REPO / "conf" / "tracker" / "paper.yaml"
SENSOR = "lidar"
MEASURES = ("x", "y", "vx", "vy")
BIRTH_KEY = 1 << 40
EPOCH = dtm.datetime(2020, 1, 1)


@dataclass(frozen=True)
class Settings:
    """The shared configuration, taken from the tracker of ``conf/tracker/paper.yaml``."""

    process_noise_var: tuple[float, ...]
    measurement_noise_var: tuple[float, ...]
    gate_probability: float
    unmeasured_var: float
    covariance: CovarianceChoice

    @property
    def gamma(self) -> float:
        """Gate threshold on ``d2`` (4 measured dimensions)."""
        return float(chi2.ppf(self.gate_probability, len(MEASURES)))


def paper_tracker() -> Tracker:
    """The reference tracker of ``conf/tracker/paper.yaml`` (missing stages: code defaults)."""
    tracker = build_tracker(PAPER_CONFIG)
    assert isinstance(tracker, Tracker)
    return tracker


def paper_settings(covariance: CovarianceChoice = "predicted") -> Settings:
    """The lidar noises and the gate probability of the paper configuration."""
    paper = paper_tracker()
    lidar = paper.sensor_model(SENSOR)
    if not isinstance(lidar, LinearSensor) or lidar.process_noise_var is None:
        raise ConfigError(f"{PAPER_CONFIG}: sensors.{SENSOR} must be a LinearSensor with "
                          f"process_noise_var, got {lidar!r}")
    if not isinstance(paper.gate, ChiSquareGate):
        raise ConfigError(f"{PAPER_CONFIG}: the gate must be a ChiSquareGate, got {paper.gate!r}")
    return Settings(
        process_noise_var=tuple(lidar.process_noise_var),
        measurement_noise_var=tuple(lidar.measurement_noise_var),
        gate_probability=paper.gate.probability,
        unmeasured_var=lidar.unmeasured_var,
        covariance=covariance,
    )


def miss_cost(settings: Settings, scene: Scene) -> float:
    """``BIG``: more than any set of gated pairs can cost (all ``d2 < gamma``)."""
    return 2.0 * settings.gamma * max(1, min(scene.N, scene.M)) + 1.0


@dataclass(frozen=True)
class CycleOutput:
    """The track list after the cycle, sorted by ``key``.

    ``key`` (K,) is the input track id of a continuing track and ``BIRTH_KEY + j`` for a
    track born from detection ``j``; ``x`` (K, 4), ``P`` (K, 4, 4).
    """

    key: NDArray[np.int64]
    x: Array
    P: Array

    @classmethod
    def sorted(cls, key: Any, x: Any, P: Any) -> CycleOutput:
        key = np.asarray(key, dtype=np.int64).reshape(-1)
        order = np.argsort(key, kind="stable")
        return cls(key=key[order], x=np.asarray(x, float).reshape(-1, 4)[order],
                   P=np.asarray(P, float).reshape(-1, 4, 4)[order])

    @property
    def n_continuing(self) -> int:
        return int((self.key < BIRTH_KEY).sum())


def compare(reference: CycleOutput, other: CycleOutput, atol: float = 1e-6) -> str | None:
    """``None`` when ``other`` equals ``reference`` (same keys, states within ``atol``),
    else what differs."""
    if reference.key.shape != other.key.shape or not np.array_equal(reference.key, other.key):
        only_ref = np.setdiff1d(reference.key, other.key)
        only_other = np.setdiff1d(other.key, reference.key)
        return (f"different track lists: {reference.key.size} vs {other.key.size} tracks; "
                f"keys only in the reference {only_ref[:5].tolist()}, only in the other "
                f"{only_other[:5].tolist()}")
    for name in ("x", "P"):
        a, b = getattr(reference, name), getattr(other, name)
        err = np.abs(a - b)
        if err.size and not err.max() <= atol:
            row = int(np.unravel_index(np.argmax(err), err.shape)[0])
            return (f"{name} differs by up to {err.max():.3g} > {atol:g} "
                    f"(track key {int(reference.key[row])})")
    return None


class Implementation(ABC):
    """One way of running one fusion cycle.

    ``prepare`` builds this implementation's own representation of the scene's tracks
    and detections (not timed; called before every timed cycle because two of the
    representations are mutated by the cycle); ``cycle`` is the timed fusion cycle;
    ``canonical`` turns its output into a :class:`CycleOutput`.
    """

    name: ClassVar[str]
    #: implementations of one family compute the same cycle (checked equal before timing)
    family: ClassVar[str] = "reference"

    def __init__(self, settings: Settings) -> None:
        self.settings = settings

    @abstractmethod
    def prepare(self, scene: Scene) -> Any: ...

    @abstractmethod
    def cycle(self, inputs: Any) -> Any: ...

    @abstractmethod
    def canonical(self, output: Any, scene: Scene) -> CycleOutput: ...

    def run(self, scene: Scene) -> CycleOutput:
        """One untimed cycle on ``scene``, canonicalised (for the equality check)."""
        return self.canonical(self.cycle(self.prepare(scene)), scene)


class TrackfwImpl(Implementation):
    """``Tracker.update`` of the paper configuration with the common deltas."""

    name = "trackfw"

    def __init__(self, settings: Settings) -> None:
        super().__init__(settings)
        self.tracker = build_trackfw(settings)

    def prepare(self, scene: Scene) -> tuple[TrackerState, SensorFrame]:
        # Through the public constructor: ids 0 .. N-1 (the scene's), next_id = N; in
        # the representation the tracker's state has between its frames (packed
        # buffers on the compiled path).
        tracks = own_table(self.tracker, TrackTable.empty(4).append_new(
            scene.x, scene.P, scene.t_prev, status=CONFIRMED))
        return TrackerState(tracks=tracks, t=scene.t_prev), scene_frame(scene)

    def cycle(self, inputs: tuple[TrackerState, SensorFrame]) -> TrackerState:
        state, frame = inputs
        return self.tracker.update(state, frame)

    def canonical(self, output: TrackerState, scene: Scene) -> CycleOutput:
        tracks = output.tracks
        born = tracks.track_id >= scene.N
        key = tracks.track_id.copy()
        # A new track's state is its detection (H = I): find the detection's row.
        row_of = {z.tobytes(): j for j, z in enumerate(scene.z)}
        key[born] = [BIRTH_KEY + row_of[x[:4].tobytes()] for x in tracks.x[born]]
        return CycleOutput.sorted(key, tracks.x[:, :4], tracks.P[:, :4, :4])


def scene_frame(scene: Scene) -> SensorFrame:
    """The scene's detections as the one sensor frame of a benchmark cycle."""
    return SensorFrame(t=scene.t, sensor=SENSOR, frame=1, z=scene.z, measures=MEASURES,
                       object_id=np.full(scene.M, -1, dtype=np.int64), speed_mps=0.0,
                       yaw_rate_rps=0.0, kind=SENSOR)


def own_table(tracker: Tracker, tracks: TrackTable) -> TrackTable:
    """``tracks`` as ``tracker`` keeps them between frames: packed views on its compiled
    path (``trackfw.fast.table``), the arrays themselves on the numpy path."""
    if not tracker.path_for(SENSOR, SENSOR, MEASURES).startswith("compiled"):
        return tracks
    from trackfw.fast.table import as_packed
    return as_packed(tracks, getattr(tracker.motion, "r", 0))


def build_trackfw(settings: Settings) -> Tracker:
    """The paper tracker with the common deltas: the gate before the assignment, the
    chosen covariance for cost and gate, the lidar only."""
    paper = paper_tracker()
    if not isinstance(paper.motion, ConstantVelocity) or not paper.motion.uses_sensor_noise:
        raise ConfigError(f"{PAPER_CONFIG}: the benchmark needs ConstantVelocity with the "
                          f"sensor's P_S, got {paper.motion!r}")
    if not isinstance(paper.manager, PaperManagement):
        raise ConfigError(f"{PAPER_CONFIG}: the benchmark needs PaperManagement, got "
                          f"{paper.manager!r}")
    fields = {name: getattr(paper, name) for name in Tracker.model_fields}
    fields.update(
        cost=MahalanobisCost(covariance=settings.covariance),
        gate=ChiSquareGate(probability=settings.gate_probability,
                           covariance=settings.covariance),
        associator=GlobalNearestNeighbour(gate="before"),
        sensors={SENSOR: paper.sensor_model(SENSOR)},
    )
    return Tracker(**fields)   # every other field (motion, ego, manager, ...) the paper's


class FilterpyLoopImpl(Implementation):
    """A filterpy ``KalmanFilter`` per track and scipy's Hungarian, written by hand."""

    name = "filterpy_loop"

    def prepare(self, scene: Scene) -> dict[str, Any]:
        from filterpy.kalman import KalmanFilter

        F, H = scene.F(), np.eye(4)
        filters = []
        for i in range(scene.N):
            kf = KalmanFilter(dim_x=4, dim_z=4)
            kf.x = scene.x[i].reshape(4, 1).copy()
            kf.P = scene.P[i].copy()
            kf.F, kf.Q, kf.H, kf.R = F, scene.Q, H, scene.R
            filters.append((int(scene.track_id[i]), kf))
        return {"filters": filters, "Z": scene.z, "big": miss_cost(self.settings, scene),
                "F": F, "Q": scene.Q, "H": H, "R": scene.R}

    def cycle(self, inputs: dict[str, Any]) -> list[tuple[int, Any]]:
        from filterpy.kalman import KalmanFilter

        filters, Z = inputs["filters"], inputs["Z"]
        gamma = self.settings.gamma
        with_noise = self.settings.covariance == "innovation"
        N, M = len(filters), Z.shape[0]
        cost = np.empty((N, M))
        for i, (_, kf) in enumerate(filters):
            kf.predict()
            Y = Z - (kf.H @ kf.x).T                          # (M, 4) innovations
            C = kf.H @ kf.P @ kf.H.T
            if with_noise:
                C = C + kf.R
            cost[i] = np.einsum("ij,jk,ik->i", Y, np.linalg.inv(C), Y)
        gated = cost < gamma
        rows, cols = linear_sum_assignment(np.where(gated, cost, inputs["big"]))
        ok = gated[rows, cols]
        out = []
        for i, j in zip(rows[ok], cols[ok], strict=True):
            track_id, kf = filters[i]
            kf.update(Z[j])
            out.append((track_id, kf))
        unassigned = np.ones(M, dtype=bool)
        unassigned[cols[ok]] = False
        H, R = inputs["H"], inputs["R"]
        for j in np.flatnonzero(unassigned):
            kf = KalmanFilter(dim_x=4, dim_z=4)
            kf.x = (H.T @ Z[j]).reshape(4, 1)
            kf.P = H.T @ R @ H
            kf.F, kf.Q, kf.H, kf.R = inputs["F"], inputs["Q"], H, R
            out.append((BIRTH_KEY + int(j), kf))
        return out

    def canonical(self, output: list[tuple[int, Any]], scene: Scene) -> CycleOutput:
        if not output:
            return CycleOutput.sorted([], np.zeros((0, 4)), np.zeros((0, 4, 4)))
        key = [k for k, _ in output]
        return CycleOutput.sorted(key, [kf.x.ravel() for _, kf in output],
                                  [kf.P for _, kf in output])


class StoneSoupImpl(Implementation):
    """Stone Soup's components composed into the same tracker."""

    name = "stonesoup"

    def __init__(self, settings: Settings) -> None:
        super().__init__(settings)
        import stonesoup  # noqa: F401  (fail early with ImportError when absent)

    def _components(self, scene: Scene) -> tuple[Any, ...]:
        """Predictor, updater, associator, initiator, deleter and measurement model for
        the scene's ``dt`` and noises (``BIG`` depends on the scene's size)."""
        from stonesoup.dataassociator.neighbour import GNNWith2DAssignment
        from stonesoup.deleter.time import UpdateTimeStepsDeleter
        from stonesoup.gater.distance import DistanceGater
        from stonesoup.hypothesiser.distance import DistanceHypothesiser
        from stonesoup.initiator.simple import SimpleMeasurementInitiator
        from stonesoup.measures import SquaredMahalanobis
        from stonesoup.models.measurement.linear import LinearGaussian
        from stonesoup.models.transition.linear import (
            LinearGaussianTimeInvariantTransitionModel,
        )
        from stonesoup.predictor.kalman import KalmanPredictor
        from stonesoup.types.state import GaussianState
        from stonesoup.updater.kalman import KalmanUpdater

        transition = LinearGaussianTimeInvariantTransitionModel(
            transition_matrix=scene.F(), covariance_matrix=scene.Q)
        measurement = LinearGaussian(ndim_state=4, mapping=(0, 1, 2, 3), noise_covar=scene.R)
        predictor = KalmanPredictor(transition)
        updater = KalmanUpdater(measurement, use_joseph_cov=True)
        hypothesiser = DistanceHypothesiser(
            predictor, updater, measure=SquaredMahalanobis(),
            missed_distance=miss_cost(self.settings, scene))
        gater = DistanceGater(hypothesiser, measure=SquaredMahalanobis(),
                              gate_threshold=self.settings.gamma)
        associator = GNNWith2DAssignment(gater)
        initiator = SimpleMeasurementInitiator(
            prior_state=GaussianState(np.zeros((4, 1)),
                                      np.eye(4) * self.settings.unmeasured_var),
            measurement_model=measurement)
        deleter = UpdateTimeStepsDeleter(time_steps_since_update=1)
        return updater, associator, initiator, deleter, measurement

    def prepare(self, scene: Scene) -> tuple[tuple[Any, ...], set[Any], set[Any], Any]:
        from stonesoup.types.detection import Detection
        from stonesoup.types.state import GaussianState
        from stonesoup.types.track import Track

        components = self._components(scene)
        measurement = components[-1]
        t_prev = EPOCH + dtm.timedelta(seconds=scene.t_prev)
        t = EPOCH + dtm.timedelta(seconds=scene.t)
        tracks = {Track([GaussianState(scene.x[i].reshape(4, 1).copy(), scene.P[i].copy(),
                                       timestamp=t_prev)], id=str(int(scene.track_id[i])))
                  for i in range(scene.N)}
        detections = {Detection(scene.z[j].reshape(4, 1).copy(), timestamp=t,
                                measurement_model=measurement, metadata={"row": j})
                      for j in range(scene.M)}
        return components, tracks, detections, t

    def cycle(self, inputs: tuple[tuple[Any, ...], set[Any], set[Any], Any]) -> set[Any]:
        from stonesoup.types.hypothesis import SingleHypothesis

        (updater, associator, initiator, deleter, _), tracks, detections, t = inputs
        predicted_cov = self.settings.covariance == "predicted"
        # measurement_noise=False reaches KalmanUpdater.predict_measurement, so the
        # measure sees H P H^T; the update then needs S with R: a fresh hypothesis.
        kwargs = {"measurement_noise": False} if predicted_cov else {}
        hypotheses = associator.associate(tracks, detections, t, **kwargs)
        used = set()
        for track, hypothesis in hypotheses.items():
            if hypothesis:
                if predicted_cov:
                    hypothesis = SingleHypothesis(hypothesis.prediction, hypothesis.measurement)
                track.append(updater.update(hypothesis))
                used.add(hypothesis.measurement)
            else:
                track.append(hypothesis.prediction)
        tracks = tracks - deleter.delete_tracks(tracks)
        return tracks | initiator.initiate(detections - used, t)

    def canonical(self, output: set[Any], scene: Scene) -> CycleOutput:
        if not output:
            return CycleOutput.sorted([], np.zeros((0, 4)), np.zeros((0, 4, 4)))
        ids = {str(int(i)) for i in scene.track_id}
        key = [int(tr.id) if tr.id in ids
               else BIRTH_KEY + tr.state.hypothesis.measurement.metadata["row"]
               for tr in output]
        return CycleOutput.sorted(key, [tr.state_vector.ravel() for tr in output],
                                  [np.asarray(tr.covar) for tr in output])


class TrackfwNumpyImpl(TrackfwImpl):
    """The same tracker on its numpy path (``Tracker(path="numpy")``)."""

    name = "trackfw_numpy"

    def __init__(self, settings: Settings) -> None:
        super().__init__(settings)
        self.tracker = self.tracker.model_copy(update={"path": "numpy"})


class TrackfwGeneralImpl(TrackfwImpl):
    """The same tracker on the compiled path's general driver (``Tracker(path="general")``:
    ``run_cycle`` instead of the reference combination's ``run_reference_cycle``)."""

    name = "trackfw_general"

    def __init__(self, settings: Settings) -> None:
        super().__init__(settings)
        self.tracker = self.tracker.model_copy(update={"path": "general"})


def composed_tracker(name: str) -> Tracker:
    """``tracker=NAME`` as ``trackfw-run`` composes it, lidar only."""
    from omegaconf import OmegaConf

    from trackfw.cli.compose import compose

    node = compose([f"tracker={name}"]).tracker
    tracker = build_tracker(OmegaConf.to_container(node, resolve=True))
    assert isinstance(tracker, Tracker)
    return tracker.model_copy(update={"sensors": {SENSOR: tracker.sensor_model(SENSOR)}})


class TrackfwBestImpl(TrackfwImpl):
    """A ``tracker=best`` cycle (IMM CV + CT, M-of-N, gate-first GNN, exact ego) on the
    same scene: the tracks enter as confirmed IMM tracks (both models at the scene's
    state, turn rate 0 with variance ``unmodelled_var``, five hits)."""

    name = "trackfw_best"
    family = "best"

    def __init__(self, settings: Settings) -> None:
        Implementation.__init__(self, settings)
        self.tracker = composed_tracker("best")   # IMM, exact ego, gate-first GNN, M-of-N

    def prepare(self, scene: Scene) -> tuple[TrackerState, SensorFrame]:
        from dataclasses import replace

        motion = self.tracker.motion
        n = motion.n
        x = np.zeros((scene.N, n))
        x[:, :4] = scene.x
        P = np.zeros((scene.N, n, n))
        P[:, :4, :4] = scene.P
        for k in range(4, n):
            P[:, k, k] = getattr(motion, "unmodelled_var", 1.0)
        tracks = self.tracker.initial_state().tracks.append_new(x, P, scene.t_prev,
                                                                status=CONFIRMED)
        tracks = own_table(self.tracker, replace(tracks, hits=tracks.hits + 4,
                                                 history=tracks.history * 31))
        return TrackerState(tracks=tracks, t=scene.t_prev), scene_frame(scene)


class TrackfwBestNumpyImpl(TrackfwBestImpl):
    """The ``tracker=best`` cycle on its numpy path."""

    name = "trackfw_best_numpy"

    def __init__(self, settings: Settings) -> None:
        super().__init__(settings)
        self.tracker = self.tracker.model_copy(update={"path": "numpy"})


#: frames of the deferred-decision trackers' warm-up before the timed cycle
WARM_UP_FRAMES = 8


class TrackfwDriverImpl(TrackfwImpl):
    """``trackfw``'s cycle without :meth:`Tracker.update`'s Python: the compiled driver
    that ``Tracker.update`` runs (``trackfw.fast.path.compiled_update``), called through
    its entry point with the arguments that function passes, on the same packed table.
    Its outputs are ``trackfw``'s (checked equal); what the two differ by is the Python
    around the call (experiments/runtime/floor.py)."""

    name = "trackfw_driver"

    def __init__(self, settings: Settings) -> None:
        super().__init__(settings)
        self.entry: Any = None

    def prepare(self, scene: Scene) -> tuple[Any, ...]:  # type: ignore[override]
        from trackfw.fast import path
        from trackfw.fast.cycle import run_cycle
        from trackfw.fast.reference import run_reference_cycle
        from trackfw.fast.table import packed

        state, frame = super().prepare(scene)
        compiled = self.tracker.frame_assembly(frame)
        if compiled is None:
            raise ConfigError(f"{self.name}: the benchmark's tracker has no compiled path "
                              "(numba absent or disabled)")
        F, I = packed(state.tracks, 0)
        z = np.ascontiguousarray(frame.z, dtype=np.float64)
        driver = (run_reference_cycle if F.shape[0] * z.shape[0] <= compiled.reference_pairs
                  else run_cycle)
        ws = path._workspaces()
        fov = frame.fov_deg
        dt = 0.0 if state.t is None else frame.t - state.t
        return (driver,
                (compiled.ci, compiled.cf, F, I, z, float(dt), float(frame.t),
                 float(frame.speed_mps), float(frame.yaw_rate_rps), float(fov[0]),
                 float(fov[1]), float(frame.max_range_m), int(state.tracks.next_id),
                 ws[0], ws[1]))

    def cycle(self, inputs: tuple[Any, ...]) -> Any:  # type: ignore[override]
        driver, args = inputs
        if self.entry is None:
            # the first call as Tracker.update's (under the compile lock; it finds the
            # overload's entry point), the later ones through that entry point
            from trackfw.fast import path
            out = path._call_cycle(driver, args)
            self.entry = path._ENTRIES.get(driver) or driver
            return out
        return self.entry(*args)

    def canonical(self, output: Any, scene: Scene) -> CycleOutput:  # type: ignore[override]
        from trackfw.fast.table import unpack

        Fo, Io, next_id = output[0], output[1], output[2]
        tracks = unpack(Fo, Io, self.tracker.motion.n, 0, next_id, None)
        return super().canonical(TrackerState(tracks=tracks), scene)


class FloorCallImpl(TrackfwImpl):
    """A floor, not a tracker: what any compiled cycle behind trackfw's API pays with
    no tracking arithmetic at all. The packed table of ``trackfw``'s state in, one
    compiled call (through its entry point, as ``Tracker.update``'s) that returns a
    copy of it, out. Its outputs are not a cycle's (a family of its own: not compared)."""

    name = "floor_call"
    family = "floor_call"

    def __init__(self, settings: Settings) -> None:
        super().__init__(settings)
        self.entry: Any = None

    def _call(self, F: np.ndarray, I: np.ndarray, z: np.ndarray) -> Any:
        if self.entry is None:
            from trackfw.fast.jit import entry_point
            out = _copy_table(F, I, z)
            self.entry = entry_point(_copy_table, (F, I, z)) or _copy_table
            return out
        return self.entry(F, I, z)

    def cycle(self, inputs: tuple[TrackerState, SensorFrame]) -> Any:  # type: ignore[override]
        from trackfw.fast.table import packed

        state, frame = inputs
        F, I = packed(state.tracks, 0)
        return self._call(F, I, frame.z)

    def canonical(self, output: Any, scene: Scene) -> CycleOutput:  # type: ignore[override]
        return CycleOutput.sorted(np.arange(scene.N), scene.x, scene.P)


class FloorApiImpl(FloorCallImpl):
    """:class:`FloorCallImpl` plus what ``Tracker.update`` returns around the call: the
    copy as a new ``TrackTable`` (``trackfw.fast.table.unpack``) in a new
    ``TrackerState``, as the compiled path builds them."""

    name = "floor_api"
    family = "floor_api"

    def cycle(self, inputs: tuple[TrackerState, SensorFrame]) -> Any:  # type: ignore[override]
        from trackfw.fast.table import packed, unpack

        state, frame = inputs
        tracks = state.tracks
        F, I = packed(tracks, 0)
        Fo, Io = self._call(F, I, frame.z)
        return TrackerState(tracks=unpack(Fo, Io, tracks.n, 0, tracks.next_id,
                                          tracks.mode_prob_birth), t=frame.t,
                            nis=np.zeros(0))


@njit
def _copy_table(F: np.ndarray, I: np.ndarray, z: np.ndarray
                ) -> tuple[np.ndarray, np.ndarray]:
    """The floors' compiled call: a copy of the packed table (``z`` passed, unread)."""
    return F.copy(), I.copy()


class DeferredImpl(Implementation):
    """A frame of a deferred-decision tracker (``tracker=mht``, ``mht_best``, ``pmbm``,
    ``gmphd``, as shipped, lidar only) on the same scene. Their state is not a track
    table (trees of track hypotheses, a multi-Bernoulli mixture, an intensity), so the
    scene's tracks cannot be handed over: ``WARM_UP_FRAMES`` frames before the scene's detections
    (every vehicle detected, at the scene's track means moved back along their
    velocities, with the scene's measurement noise from a generator seeded by the
    scene's seed) build the state, untimed and once per scene; the timed cycle is the
    scene's frame on a copy of it. Each is a family of its own: its outputs are not
    compared with the reference cycle's (another algorithm)."""

    tracker_name: ClassVar[str]

    def __init__(self, settings: Settings) -> None:
        super().__init__(settings)
        self.tracker = composed_tracker(self.tracker_name)
        self._warm: dict[tuple[int, int, int], TrackerState] = {}

    def warm_state(self, scene: Scene) -> TrackerState:
        key = (scene.seed, scene.N, scene.M)
        if key not in self._warm:
            rng = np.random.default_rng(scene.seed + 1)
            L = np.linalg.cholesky(scene.R)
            state = self.tracker.initial_state()
            for k in range(WARM_UP_FRAMES, 0, -1):
                back = scene.x.copy()
                back[:, :2] -= k * scene.dt * scene.x[:, 2:4]
                z = back + rng.standard_normal(back.shape) @ L.T
                frame = SensorFrame(t=scene.t - k * scene.dt, sensor=SENSOR, frame=-k, z=z,
                                    measures=MEASURES,
                                    object_id=np.full(scene.N, -1, dtype=np.int64),
                                    speed_mps=0.0, yaw_rate_rps=0.0, kind=SENSOR)
                state = self.tracker.update(state, frame)
            self._warm[key] = state
        return self._warm[key]

    def prepare(self, scene: Scene) -> tuple[TrackerState, SensorFrame]:
        import copy

        return copy.deepcopy(self.warm_state(scene)), scene_frame(scene)

    def cycle(self, inputs: tuple[TrackerState, SensorFrame]) -> TrackerState:
        state, frame = inputs
        return self.tracker.update(state, frame)

    def canonical(self, output: TrackerState, scene: Scene) -> CycleOutput:
        tracks = output.tracks
        return CycleOutput.sorted(tracks.track_id.copy(), tracks.x[:, :4], tracks.P[:, :4, :4])


class MhtImpl(DeferredImpl):
    """``tracker=mht``: track-oriented MHT (trackfw.rfs.TrackOrientedMHT)."""

    name = "trackfw_mht"
    family = "mht"
    tracker_name = "mht"


class MhtBestImpl(DeferredImpl):
    """``tracker=mht_best``: the track-oriented MHT with tracker=best's IMM and error
    states, birth gate and duplicate deletion."""

    name = "trackfw_mht_best"
    family = "mht_best"
    tracker_name = "mht_best"


class PmbmImpl(DeferredImpl):
    """``tracker=pmbm``: the PMBM filter (trackfw.rfs.PoissonMultiBernoulliMixture)."""

    name = "trackfw_pmbm"
    family = "pmbm"
    tracker_name = "pmbm"


class GmphdImpl(DeferredImpl):
    """``tracker=gmphd``: the GM-PHD filter (trackfw.rfs.GaussianMixturePHD)."""

    name = "trackfw_gmphd"
    family = "gmphd"
    tracker_name = "gmphd"


IMPLEMENTATIONS: dict[str, type[Implementation]] = {
    cls.name: cls for cls in (TrackfwImpl, TrackfwNumpyImpl, TrackfwGeneralImpl,
                              TrackfwDriverImpl, FloorCallImpl, FloorApiImpl,
                              StoneSoupImpl, FilterpyLoopImpl,
                              TrackfwBestImpl, TrackfwBestNumpyImpl, MhtImpl, MhtBestImpl,
                              PmbmImpl, GmphdImpl)}
#: what run.py times without --impls (the deferred-decision trackers on request:
#: experiments/runtime/DEFERRED.md)
DEFAULT_IMPLS: tuple[str, ...] = ("trackfw", "trackfw_numpy", "stonesoup", "filterpy_loop",
                                  "trackfw_best", "trackfw_best_numpy")
