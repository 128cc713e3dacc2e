"""The compiled kernels (trackfw.fast) against the numpy path, the oracle.

The compiled cycle must give the same tracks (ids, hits, misses, status, history) and
the same states and covariances within 1e-9 as ``Tracker.update`` on the numpy path,
frame after frame, on simulated drives and on the dense benchmark scene (whose large
sizes take the spatial pre-gate). No timing is asserted. Compilation: the driver is
compiled once per machine (numba's cache); with numba absent or ``NUMBA_DISABLE_JIT=1``
the kernels run as Python, which is slow, so the drives are short.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.optimize import linear_sum_assignment as scipy_lsa

import trackfw
from trackfw.fast import layout as L
from trackfw.fast.jit import available
from trackfw.fast.lsap import linear_sum_assignment
from trackfw.fast.path import compiled_update
from trackfw.fast.spec import KernelSpec, assemble
from trackfw.recording import iter_frames
from trackfw.simulate import load_scenario, simulate
from trackfw.tracker import Tracker, TrackerState
from trackfw.tracks import TrackTable

FIELDS = ("x", "P", "born_t", "last_hit_t", "mode_x", "mode_P", "mode_prob")
INTS = ("hits", "misses", "status", "history")
FRAMES = 400 if available() else 40


def test_lsap_equals_scipy() -> None:
    rng = np.random.default_rng(0)
    for _ in range(300):
        nr, nc = rng.integers(1, 10, 2)
        C = rng.normal(size=(nr, nc)) * rng.uniform(0.1, 100.0)
        r, c = scipy_lsa(C)
        rows = np.empty(min(nr, nc), np.int64)
        cols = np.empty(min(nr, nc), np.int64)
        k = linear_sum_assignment(C, rows, cols)
        assert k == r.size
        np.testing.assert_array_equal(rows, r)
        np.testing.assert_array_equal(cols, c)


def test_lsap_infeasible() -> None:
    C = np.array([[np.inf, np.inf], [1.0, 2.0]])
    rows = np.empty(2, np.int64)
    assert linear_sum_assignment(C, rows, rows.copy()) == -1


# -- the standard components' kernel specs (interim: until the components declare them) --
_NOISE = {"sensor": L.NOISE_SENSOR, "continuous_white_noise": L.NOISE_CONTINUOUS,
          "discrete_white_noise": L.NOISE_DISCRETE}
_COV = {"predicted": L.COV_PREDICTED, "innovation": L.COV_INNOVATION}


def _motion(model, names):  # type: ignore[no-untyped-def]
    kind = type(model).__name__
    if kind == "InteractingMultipleModel":
        return KernelSpec(L.MOTION_IMM,
                          floats=(model.unmodelled_var, *model.Pi.ravel(), *model.mu0),
                          parts=tuple(_motion(m, names) for m in model.models))
    ids = {"ConstantVelocity": L.MOTION_CV, "ConstantAcceleration": L.MOTION_CA,
           "ConstantTurn": L.MOTION_CT}
    return KernelSpec(ids[kind], ints=(_NOISE[model.process_noise],
                                       *(names.index(c) for c in model.state_names)),
                      floats=(model.accel_noise_psd or 0.0,
                              getattr(model, "turn_rate_noise_psd", None) or 0.0))


def interim_assembly(tracker: Tracker, sensor: str, measures: tuple[str, ...]):  # type: ignore[no-untyped-def]
    s = tracker.sensors[sensor]
    egos = {"PaperEgoCompensation": L.EGO_PAPER, "ExactEgoCompensation": L.EGO_EXACT,
            "NoEgoCompensation": L.EGO_NONE}
    g, a, mg = tracker.gate, tracker.associator, tracker.manager
    gate = (KernelSpec(L.GATE_CHI2, ints=(_COV[g.covariance],),
                       floats=(g.threshold(len(measures)),))
            if type(g).__name__ == "ChiSquareGate" else
            KernelSpec(L.GATE_EUCLIDEAN, floats=(g.max_distance_m,)))
    assoc = (KernelSpec(L.ASSOC_GNN, ints=(int(a.gate == "before"),))
             if type(a).__name__ == "GlobalNearestNeighbour" else KernelSpec(L.ASSOC_NN))
    manager = (KernelSpec(L.MANAGER_PAPER) if type(mg).__name__ == "PaperManagement" else
               KernelSpec(L.MANAGER_M_OF_N,
                          ints=(mg.confirm_hits, mg.confirm_window, mg.max_misses),
                          floats=(mg.max_coast_s,)))
    costs = {"MahalanobisCost": L.COST_MAHALANOBIS, "NegLogLikelihoodCost": L.COST_NLL}
    return assemble(
        motion=_motion(tracker.motion, tracker.motion.state_names),
        ego=KernelSpec(egos[type(tracker.ego).__name__]),
        sensor=KernelSpec(L.SENSOR_LINEAR,
                          ints=tuple(("x", "y", "vx", "vy").index(c) for c in measures),
                          floats=(*s.measurement_noise_var, s.unmeasured_var)),
        cost=KernelSpec(costs[type(tracker.cost).__name__],
                        ints=(_COV[tracker.cost.covariance],)),
        gate=gate, associator=assoc, manager=manager,
        state_names=tracker.motion.state_names, measures=measures,
        process_noise_var=s.process_noise_var, birth_var=tracker.motion.birth_var,
        over_ground=tracker.velocity == "over_ground",
        dense_pair_limit=tracker.dense_pair_limit)


def composed_tracker(overrides: list[str]) -> Tracker:
    from hydra import compose, initialize_config_dir
    from omegaconf import OmegaConf

    from trackfw.cli.simulate import register_configs
    register_configs()
    with initialize_config_dir(config_dir=trackfw.CONF_DIR, version_base=None):
        node = compose(config_name="config", overrides=overrides).tracker
    tracker = trackfw.build_tracker(OmegaConf.to_container(node, resolve=True))
    assert isinstance(tracker, Tracker)
    return tracker


def assert_same_tracks(ref: TrackTable, got: TrackTable, where: str) -> None:
    """Same ids (any row order), same counters, states within 1e-9."""
    a, b = np.argsort(ref.track_id), np.argsort(got.track_id)
    np.testing.assert_array_equal(ref.track_id[a], got.track_id[b], err_msg=where)
    assert ref.next_id == got.next_id, where
    for name in INTS:
        np.testing.assert_array_equal(getattr(ref, name)[a], getattr(got, name)[b],
                                      err_msg=f"{where}: {name}")
    for name in FIELDS:
        va = getattr(ref, name)
        if va is not None:
            np.testing.assert_allclose(getattr(got, name)[b], va[a], rtol=0, atol=1e-9,
                                       err_msg=f"{where}: {name}")


def compare_on_frames(tracker: Tracker, frames: list, where: str) -> int:  # type: ignore[type-arg]
    """Run both paths frame by frame; returns the largest number of tracks seen."""
    r = getattr(tracker.motion, "r", 0)
    state = tracker.initial_state()
    table, t_prev, cache, most = state.tracks, None, {}, 0
    for k, frame in enumerate(frames):
        state = tracker.update(state, frame)
        key = (frame.sensor, frame.measures)
        if key not in cache:
            cache[key] = interim_assembly(tracker, frame.sensor, frame.measures)
        asm = cache[key]
        dt = 0.0 if t_prev is None else frame.t - t_prev
        table = compiled_update(asm.ci, asm.cf, r, table, frame.z, dt, frame.t,
                                frame.speed_mps, frame.yaw_rate_rps, frame.fov_deg,
                                frame.max_range_m)
        t_prev = frame.t
        assert_same_tracks(state.tracks, table, f"{where}, frame {k}")
        most = max(most, table.N)
    return most


@pytest.fixture(scope="module")
def drives() -> dict[str, list]:  # type: ignore[type-arg]
    out = {}
    for scenario in ("highway", "bend"):
        rec = simulate(load_scenario(scenario, {"repetitions": 1, "duration_s": 20.0}), 3)[0]
        out[scenario] = list(iter_frames(rec))[:FRAMES]
    return out


CONFIGS = [
    ["tracker=paper"],
    ["tracker=best"],
    ["association=nn"],
    ["gating=euclidean"],
    ["association=gnn_nll"],
    ["association=gnn_gate_first", "gating=chi2_innovation", "motion=cv_wna"],
    ["motion=ca"],
    ["motion=ct"],
    ["motion=imm_cv_ca"],
    ["management=m_of_n", "ego=exact"],
    ["frame=relative_rate"],
]


@pytest.mark.parametrize("overrides", CONFIGS, ids=lambda o: " ".join(o))
def test_compiled_cycle_equals_numpy_on_drives(overrides: list[str], drives: dict) -> None:  # type: ignore[type-arg]
    tracker = composed_tracker(overrides)
    for scenario, frames in drives.items():
        assert compare_on_frames(tracker, frames, f"{overrides} {scenario}") > 0


@pytest.mark.parametrize("gate_order", ["after", "before"])
def test_compiled_cycle_equals_numpy_with_the_spatial_pre_gate(gate_order: str) -> None:
    """The benchmark's dense traffic, beyond dense_pair_limit: the grid pre-gate equals
    the k-d tree's pairs, and the clusters are assigned alike."""
    from experiments.runtime.impls import TrackfwImpl, paper_settings
    from experiments.runtime.scene import make_scene
    from trackfw.association import GlobalNearestNeighbour

    settings = paper_settings()
    impl = TrackfwImpl(settings)
    tracker = impl.tracker.model_copy(update={
        "associator": GlobalNearestNeighbour(gate=gate_order), "dense_pair_limit": 64})
    scene = make_scene(300, 1, settings.process_noise_var, settings.measurement_noise_var)
    state, frame = impl.prepare(scene)
    ref = tracker.update(state, frame).tracks
    asm = interim_assembly(tracker, frame.sensor, frame.measures)
    got = compiled_update(asm.ci, asm.cf, 0, state.tracks, frame.z, frame.t - scene.t_prev,
                          frame.t, 0.0, 0.0, frame.fov_deg, frame.max_range_m)
    assert_same_tracks(ref, got, f"scene N=300, gate {gate_order}")
    assert 0 < (ref.hits > 1).sum() < ref.N       # updates and births both happen


def test_packed_table_round_trip() -> None:
    from trackfw.fast.table import pack, packed, unpack
    rng = np.random.default_rng(1)
    x = rng.normal(size=(3, 5))
    P = np.broadcast_to(np.eye(5), (3, 5, 5)).copy()
    t = TrackTable.empty(5, np.array([0.3, 0.7])).append_new(x, P, 2.0)
    F, I = pack(t, 2)
    back = unpack(F, I, 5, 2, t.next_id, t.mode_prob_birth)
    assert_same_tracks(t, back, "round trip")
    assert packed(back, 2)[0] is F                 # the buffers travel with the table
    back.x[0, 0] = 42.0                            # a view: edits reach the buffer
    assert F[0, 0] == 42.0
    assert back.status.dtype == np.int8 and back.status.tolist() == t.status.tolist()


def test_state_with_the_compiled_table_runs_on_the_numpy_path(drives: dict) -> None:  # type: ignore[type-arg]
    """A table made of packed views is an ordinary TrackTable to the numpy path."""
    tracker = composed_tracker(["tracker=best"])
    frames = drives["highway"][:30]
    asm = {f.sensor: interim_assembly(tracker, f.sensor, f.measures) for f in frames}
    table, t_prev = tracker.initial_state().tracks, None
    for f in frames[:20]:
        a = asm[f.sensor]
        table = compiled_update(a.ci, a.cf, 2, table, f.z, 0.0 if t_prev is None else
                                f.t - t_prev, f.t, f.speed_mps, f.yaw_rate_rps, f.fov_deg,
                                f.max_range_m)
        t_prev = f.t
    state = TrackerState(tracks=table, t=t_prev)
    for f in frames[20:]:
        state = tracker.update(state, f)
    assert state.tracks.N > 0
