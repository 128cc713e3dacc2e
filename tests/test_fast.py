"""The compiled cycle (trackfw.fast) against the numpy path, the oracle.

``Tracker.update`` on the compiled path (``path="auto"``) must give the same tracks
(ids, hits, misses, status, history) and the same states and covariances within 1e-9
as the same tracker with ``path="numpy"``, frame after frame, on simulated drives and
on the dense benchmark scene (whose large sizes take the spatial pre-gate). No timing
is asserted. Compilation: the driver is compiled once per machine (numba's cache);
with numba absent or ``NUMBA_DISABLE_JIT=1`` the tracker runs the numpy path and the
kernels called directly run as Python, which is slow, so the drives are short.
"""

from __future__ import annotations

import math
import os
from pathlib import Path

import numpy as np
import pytest
from scipy.optimize import linear_sum_assignment as scipy_lsa

import trackfw
from trackfw.fast.jit import available
from trackfw.fast.lsap import linear_sum_assignment
from trackfw.recording import iter_frames
from trackfw.simulate import load_scenario, simulate
from trackfw.tracker import Tracker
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


def test_lsap_equals_scipy_on_track_like_costs() -> None:
    """Frames as tracker=paper's full matrices: most tracks near one detection, some
    with none near (missed, clutter's tracks), clutter detections; up to 40 x 40. Those
    rows need the long augmenting searches; ties of integer costs have the same optimum's
    total."""
    rng = np.random.default_rng(1)
    for trial in range(200):
        N = int(rng.integers(1, 40))
        truth = rng.uniform(0.0, 100.0, (N, 2))
        seen = rng.random(N) < 0.7
        clutter = rng.uniform(0.0, 100.0, (int(rng.integers(0, 10)), 2))
        dets = np.vstack([truth[seen] + rng.normal(0.0, 0.3, (seen.sum(), 2)), clutter])
        if not dets.shape[0]:
            continue
        C = ((truth[:, None, :] - dets[None, :, :]) ** 2).sum(-1) / 0.5
        if trial % 2:
            C = C.T.copy()
        r, c = scipy_lsa(C)
        rows = np.empty(min(C.shape), np.int64)
        cols = np.empty(min(C.shape), np.int64)
        assert linear_sum_assignment(C, rows, cols) == r.size
        np.testing.assert_array_equal(rows, r)
        np.testing.assert_array_equal(cols, c)
        T = np.round(C / 400.0)     # many ties: the optimum's total, any of its pairs
        k = linear_sum_assignment(T, rows, cols)
        r, c = scipy_lsa(T)
        assert k == r.size
        assert T[rows[:k], cols[:k]].sum() == T[r, c].sum()
        assert np.unique(cols[:k]).size == k


def test_lsap_infeasible() -> None:
    C = np.array([[np.inf, np.inf], [1.0, 2.0]])
    rows = np.empty(2, np.int64)
    assert linear_sum_assignment(C, rows, rows.copy()) == -1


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
    """Same ids (any row order), same counters, means within 1e-9 (plus 1e-9 of the
    value), covariances within 1e-9 of each matrix's largest entry (plus 1e-9): a
    track coasting for seconds out of coverage has covariances of 1e5, and the turn mode
    of a post of tracker=best coasting hundreds of frames gathers rounding that grows
    with them (1.4e-9 on an entry of 0.25 after about 600 frames of a 20 s bend drive;
    about 1e-11 more per 10 frames on another post's, whose largest entry is ~24)."""
    a, b = np.argsort(ref.track_id), np.argsort(got.track_id)
    np.testing.assert_array_equal(ref.track_id[a], got.track_id[b], err_msg=where)
    assert ref.next_id == got.next_id, where
    for name in INTS:
        np.testing.assert_array_equal(getattr(ref, name)[a], getattr(got, name)[b],
                                      err_msg=f"{where}: {name}")
    for name in FIELDS:
        va = getattr(ref, name)
        if va is None:
            continue
        vb = getattr(got, name)[b]
        va = va[a]
        if name in ("P", "mode_P"):
            # a covariance to 1e-9 of its own largest entry (an off-diagonal term near
            # zero cannot keep its own relative precision)
            scale = np.abs(va).max(axis=(-2, -1), keepdims=True) if va.size else 0.0
            bad = np.abs(vb - va) > 1e-9 * (1.0 + scale)
            assert not bad.any(), (f"{where}: {name} differs at {np.argwhere(bad)[:4]}: "
                                   f"{vb[bad][:4]} vs {va[bad][:4]}")
            continue
        np.testing.assert_allclose(vb, va, rtol=1e-9, atol=1e-9, err_msg=f"{where}: {name}")


def compare_on_frames(tracker: Tracker, frames: list, where: str) -> int:  # type: ignore[type-arg]
    """Run ``tracker`` (compiled where it can) and its numpy twin frame by frame;
    returns the largest number of tracks seen."""
    numpy_twin = tracker.model_copy(update={"path": "numpy"})
    expected = "compiled" if available() else "numpy"
    ref, got, most, nis_seen = numpy_twin.initial_state(), tracker.initial_state(), 0, 0
    for k, frame in enumerate(frames):
        if k == 0:
            assert tracker.path_for(frame.sensor, frame.kind, frame.measures).startswith(
                expected)
        ref, got = numpy_twin.update(ref, frame), tracker.update(got, frame)
        assert_same_tracks(ref.tracks, got.tracks, f"{where}, frame {k}")
        # the NIS of the frame's updates, as a multiset (the paths order pairs apart)
        assert ref.nis.shape == got.nis.shape, f"{where}, frame {k}: NIS count"
        np.testing.assert_allclose(np.sort(got.nis), np.sort(ref.nis), rtol=1e-9,
                                   atol=1e-12, err_msg=f"{where}, frame {k}: NIS")
        nis_seen += got.nis.size
        most = max(most, got.tracks.N)
    assert nis_seen > 0, f"{where}: no update had a NIS"
    return most


@pytest.fixture(scope="module")
def whole_drives() -> dict[str, list]:  # type: ignore[type-arg]
    out = {}
    for scenario in ("highway", "bend"):
        rec = simulate(load_scenario(scenario, {"repetitions": 1, "duration_s": 20.0}), 3)[0]
        out[scenario] = list(iter_frames(rec))
    return out


@pytest.fixture(scope="module")
def drives(whole_drives: dict) -> dict[str, list]:  # type: ignore[type-arg]
    return {scenario: frames[:FRAMES] for scenario, frames in whole_drives.items()}


CONFIGS = [
    ["tracker=paper"],
    ["tracker=best_white"],
    ["association=nn"],
    ["gating=euclidean"],
    ["association=gnn_nll"],
    ["association=gnn_gate_first", "gating=chi2_innovation", "motion=cv_wna"],
    ["motion=ca"],
    ["motion=ct"],
    ["motion=imm_cv_ca"],
    ["motion=imm_ct_stationary", "management=m_of_n", "ego=exact"],
    ["tracker=best_white", "++tracker.gate.max_distance_m=3.0"],
    ["association=gnn_gate_first", "gating=chi2_innovation", "++tracker.gate.max_distance_m=1.5"],
    ["management=m_of_n", "ego=exact"],
    # M-of-N's birth gate, with and without its distance cap
    ["tracker=best_white", "++tracker.manager.birth_gate_probability=0.99",
     "++tracker.manager.birth_gate_max_m=9.34"],
    ["management=m_of_n", "ego=exact", "++tracker.manager.birth_gate_probability=0.9"],
    ["velocity=relative_rate"],
    # the sensors' error states (state augmentation): the angular frame and the
    # re-identification (best), with the lidar's line-of-sight error too
    # (best_errors, 9 states), an IMM of CV and CT with a prior mean (correlated), and
    # the sensor frame's constant B on a single CV with a bias and a coloured error
    ["tracker=best"],
    ["tracker=best_errors"],
    ["tracker=best_errors", "++tracker.manager.reidentify_static_max_m=3.0"],
    ["tracker=correlated"],
    ["tracker=paper", "+tracker.sensors.radar.error={_target_:trackfw.sensors."
     "RandomWalkBias,columns:[vx,vy],initial_var:[0.1,0.05],walk_var_per_s:[0.01,0.02]}",
     "+tracker.sensors.lidar.error={_target_:trackfw.sensors.GaussMarkovError,columns:[x],"
     "mean:[0.2],variance:[0.3],time_constant_s:[2.0],association_margin:0.5}"],
    ["motion=ct", "management=m_of_n", "ego=exact", "+tracker.sensors.radar.error="
     "{_target_:trackfw.sensors.GaussMarkovError,frame:angular,columns:[x,y,vx,vy],"
     "variance:[0.2,0.0001,0.1,0.0002],time_constant_s:[1.0,2.0,1.5,1.2],"
     "association_margin:0.0}"],
    # PDA (every gated detection weighted; M-of-N's min_hit_probability on its miss weight)
    ["association=pda"],
    ["association=pda", "management=m_of_n", "ego=exact",
     "++tracker.manager.min_hit_probability=0.6"],
    ["association=pda", "motion=ct", "velocity=relative_rate",
     "++tracker.associator.detection_probability=1.0"],
]


@pytest.mark.parametrize("overrides", CONFIGS, ids=lambda o: " ".join(o))
def test_compiled_cycle_equals_numpy_on_drives(overrides: list[str], drives: dict) -> None:  # type: ignore[type-arg]
    tracker = composed_tracker(overrides)
    for scenario, frames in drives.items():
        assert compare_on_frames(tracker, frames, f"{overrides} {scenario}") > 0


#: the radar's range-dependent cross-range noise (LinearSensor.azimuth_noise_var and
#: azimuth_rate_noise_var): one R_i per track, on the compiled path too
RANGE_NOISE = ["++tracker.sensors.radar.azimuth_noise_var=0.000149",
               "++tracker.sensors.radar.azimuth_rate_noise_var=0.0015"]
RANGE_CONFIGS = [
    ["tracker=best_white"],      # IMM CV + CT, M-of-N, gate-first GNN on S, exact ego
    ["tracker=paper"],     # CV, the paper's ego, assign then gate on H P H^T
    ["motion=ca", "association=gnn_gate_first", "gating=chi2_innovation"],
    ["motion=ct", "management=m_of_n", "ego=exact", "association=gnn_nll"],
    ["motion=imm_cv_ca", "gating=chi2_innovation"],
    ["velocity=relative_rate", "gating=chi2_innovation",
     "++tracker.sensors.lidar.azimuth_noise_var=0.0003"],
]


def paths_of(tracker: Tracker, frames: list) -> set[str]:  # type: ignore[type-arg]
    return {tracker.path_for(f.sensor, f.kind, f.measures) for f in frames}


@pytest.mark.parametrize("overrides", RANGE_CONFIGS, ids=lambda o: " ".join(o))
def test_compiled_cycle_equals_numpy_with_range_dependent_noise(
        overrides: list[str], drives: dict, whole_drives: dict) -> None:  # type: ignore[type-arg]
    """The radar's R_i (association at the predicted state, each IMM mode's correction
    at the mode's state, births at the detection) on both paths: same tracks; for
    tracker=best_white over the whole drives."""
    if overrides == ["tracker=best_white"] and available():
        drives = whole_drives
    tracker = composed_tracker(overrides + RANGE_NOISE)
    assert tracker.sensors["radar"].range_dependent
    assert paths_of(tracker, drives["highway"]) == {"compiled" if available() else
                                                    "numpy (numba is not installed or is "
                                                    "disabled (NUMBA_DISABLE_JIT))"}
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
    ref = tracker.model_copy(update={"path": "numpy"}).update(state, frame).tracks
    got = tracker.update(state, frame).tracks
    assert_same_tracks(ref, got, f"scene N=300, gate {gate_order}")
    assert 0 < (ref.hits > 1).sum() < ref.N       # updates and births both happen


@pytest.mark.parametrize("gate_order", ["after", "before"])
def test_range_dependent_noise_with_the_spatial_pre_gate(gate_order: str) -> None:
    """The dense scene with R_i and the gate and cost on S = H P H^T + R_i: the grid
    pre-gate's reach holds R_i, and the updates and births use it, as the numpy path's."""
    from experiments.runtime.impls import TrackfwImpl, paper_settings
    from experiments.runtime.scene import make_scene
    from trackfw.association import GlobalNearestNeighbour, MahalanobisCost
    from trackfw.gating import ChiSquareGate
    from trackfw.sensors import LinearSensor

    settings = paper_settings()
    impl = TrackfwImpl(settings)
    sensors = {name: LinearSensor(**{**model.model_dump(), "azimuth_noise_var": 3e-4,
                                     "azimuth_rate_noise_var": 2e-3})
               for name, model in impl.tracker.sensors.items()}
    tracker = impl.tracker.model_copy(update={
        "associator": GlobalNearestNeighbour(gate=gate_order), "dense_pair_limit": 64,
        "sensors": sensors, "cost": MahalanobisCost(covariance="innovation"),
        "gate": ChiSquareGate(probability=0.99, covariance="innovation")})
    scene = make_scene(300, 1, settings.process_noise_var, settings.measurement_noise_var)
    state, frame = impl.prepare(scene)
    assert tracker.path_for(frame.sensor, frame.kind, frame.measures) == (
        "compiled" if available() else "numpy (numba is not installed or is disabled "
                                       "(NUMBA_DISABLE_JIT))")
    numpy_twin = tracker.model_copy(update={"path": "numpy"})
    ref = numpy_twin.update(state, frame).tracks
    got = tracker.update(state, frame).tracks
    assert_same_tracks(ref, got, f"scene N=300 with R_i, gate {gate_order}")
    assert 0 < (ref.hits > 1).sum() < ref.N


@pytest.mark.skipif(not available(), reason="numba absent or disabled: no compiled lane")
def test_the_cycle_runs_through_its_entry_point_as_through_the_dispatcher(
        drives: dict) -> None:  # type: ignore[type-arg]
    """After its first call, Tracker.update calls run_cycle's machine code by the entry
    point of the overload (trackfw.fast.path), not through numba's dispatch: the same
    tables as the dispatcher's, also for a table whose buffers are not in C order (made
    contiguous first) and for integer times and odometry."""
    from dataclasses import replace

    from trackfw.fast import path
    from trackfw.fast.cycle import run_cycle
    from trackfw.fast.table import packed, unpack
    tracker = composed_tracker(["tracker=best_white"])
    state = tracker.initial_state()
    for f in drives["highway"][:20]:
        state = tracker.update(state, f)
    entry = path._ENTRIES.get(run_cycle)
    assert entry is not None and entry is not run_cycle
    calls = []

    def counted(*args):  # type: ignore[no-untyped-def]
        calls.append(1)
        return entry(*args)

    frames = drives["highway"][20:40]
    by_entry, by_dispatch = state, state
    path._ENTRIES[run_cycle] = counted
    try:
        for k, f in enumerate(frames):
            if k == 5:   # buffers in Fortran order: copied to C order, same result
                F, I = packed(by_entry.tracks, getattr(tracker.motion, "r", 0))
                by_entry = replace(by_entry, tracks=unpack(
                    np.asfortranarray(F), np.asfortranarray(I), by_entry.tracks.n,
                    getattr(tracker.motion, "r", 0), by_entry.tracks.next_id,
                    by_entry.tracks.mode_prob_birth))
            # from frame 10 on, integer times and speeds to the entry point (exact in its
            # float64 parameters), their float values to the dispatcher (its overload)
            f_entry = f if k < 10 else replace(f, t=k - 8, speed_mps=int(f.speed_mps))
            f_dispatch = f if k < 10 else replace(f, t=float(k - 8),
                                                 speed_mps=float(int(f.speed_mps)))
            by_entry = tracker.update(by_entry, f_entry)
            path._ENTRIES[run_cycle] = None       # None: every call through the dispatcher
            by_dispatch = tracker.update(by_dispatch, f_dispatch)
            path._ENTRIES[run_cycle] = counted
            assert_same_tracks(by_dispatch.tracks, by_entry.tracks, f"frame {k}")
            assert np.array_equal(by_dispatch.nis, by_entry.nis)
    finally:
        path._ENTRIES[run_cycle] = entry
    assert len(calls) == len(frames) and by_entry.tracks.N > 0


#: configurations of the reference combination (trackfw.fast.reference): the paper's
#: tracker in both gate orders, both velocity conventions and every ego compensation
REFERENCE_CONFIGS = [
    ["tracker=paper"],
    ["tracker=paper", "association=gnn_gate_first"],
    ["tracker=paper", "velocity=relative_rate"],
    ["tracker=paper", "ego=exact", "association=gnn_gate_first"],
]


@pytest.mark.skipif(not available(), reason="numba absent or disabled: no compiled lane")
@pytest.mark.parametrize("overrides", REFERENCE_CONFIGS, ids=lambda o: " ".join(o))
def test_the_reference_driver_equals_run_cycle_bit_for_bit(
        overrides: list[str], whole_drives: dict) -> None:  # type: ignore[type-arg]
    """For the reference combination Tracker.update runs run_reference_cycle, the general
    driver with its other branches left out: on every frame of a drive of each scenario,
    both drivers on the same arguments return the same arrays, bit for bit; a frame
    with more pairs than the dense limit takes the general driver (its spatial grid)."""
    from trackfw.fast import path
    from trackfw.fast.cycle import run_cycle
    from trackfw.fast.reference import run_reference_cycle
    from trackfw.fast.table import packed
    tracker = composed_tracker(overrides)
    frames_checked = 0
    for scenario, frames in whole_drives.items():
        state = tracker.initial_state()
        for f in frames[:400]:
            compiled = tracker._lane(f)[1]
            assert compiled.reference_pairs == tracker.dense_pair_limit > 0
            F, I = packed(state.tracks, compiled.r)
            dt = 0.0 if state.t is None else f.t - state.t
            fov = f.fov_deg
            ws = [np.empty(1 << 14), np.empty(1 << 12, np.int64)]
            z = np.array(f.z, dtype=np.float64)   # C order, writeable: compiled_update's
            args = (compiled.ci, compiled.cf, F, I, z, float(dt), float(f.t),
                    float(f.speed_mps), float(f.yaw_rate_rps), float(fov[0]),
                    float(fov[1]), float(f.max_range_m), int(state.tracks.next_id))
            # through path._call: a first call in this process waits under its family's
            # compile lock (the suite compiles the drivers in subprocesses meanwhile)
            general = path._call(run_cycle, (*args, ws[0].copy(), ws[1].copy()))
            reference = path._call(run_reference_cycle, (*args, ws[0].copy(), ws[1].copy()))
            for a, b in zip(general[:3] + general[5:], reference[:3] + reference[5:],
                            strict=True):
                assert np.array_equal(a, b), (scenario, f.t)
            state = tracker.update(state, f)
            frames_checked += state.tracks.N > 0
    assert frames_checked > 500 and path._ENTRIES.get(run_reference_cycle) is not None
    # past the dense limit: the general driver, and the same tracks as the numpy path
    dense = tracker.model_copy(update={"dense_pair_limit": 4})
    assert compare_on_frames(dense, whole_drives["highway"][:60], "sparse") > 0


@pytest.mark.skipif(not available(), reason="numba absent or disabled: no compiled lane")
def test_path_general_runs_the_general_driver_with_the_same_tracks(
        drives: dict) -> None:  # type: ignore[type-arg]
    """Tracker(path="general") keeps the reference combination on run_cycle (the
    benchmark's trackfw_general): no reference pair limit, the same tracks."""
    paper = composed_tracker(["tracker=paper"])
    general = paper.model_copy(update={"path": "general"})
    frames = drives["highway"][:60]
    assert paper._lane(frames[0])[1].reference_pairs > 0
    assert general._lane(frames[0])[1].reference_pairs == -1
    assert general.path_for(frames[0].sensor, frames[0].kind, frames[0].measures) == "compiled"
    a, b = paper.initial_state(), general.initial_state()
    for k, f in enumerate(frames):
        a, b = paper.update(a, f), general.update(b, f)
        assert_same_tracks(a.tracks, b.tracks, f"frame {k}")
    assert a.tracks.N > 0


@pytest.mark.skipif(not available(), reason="numba absent or disabled: no compiled assembly")
def test_only_the_reference_combination_has_a_reference_pair_limit() -> None:
    """reference_pair_limit names the combination run_reference_cycle computes: any
    other stage (a model, the cost, the gate's covariance or cap, the manager, the
    association, the sensors' error states, range-dependent noise) takes the general
    driver."""
    from trackfw.fast.spec import reference_pair_limit
    frame = trackfw.SensorFrame(t=0.0, sensor="lidar", frame=0, z=np.ones((2, 4)),
                                measures=("x", "y", "vx", "vy"), object_id=np.full(2, -1),
                                speed_mps=1.0, yaw_rate_rps=0.0)
    for overrides in REFERENCE_CONFIGS:
        compiled = composed_tracker(overrides)._lane(frame)[1]
        assert compiled.ci is not None and compiled.cf is not None, overrides
        assert reference_pair_limit(compiled.ci, compiled.cf) > 0, overrides
    others = [["tracker=best_white"], ["motion=ca"], ["motion=ct"], ["gating=euclidean"],
              ["tracker.cost._target_=trackfw.association.NegLogLikelihoodCost"],
              ["tracker.cost.covariance=innovation"], ["association=nn"],
              ["management=m_of_n"],
              ["tracker=paper", "gating=chi2_innovation", "association=gnn_gate_first"],
              ["tracker=paper", "++tracker.gate.max_distance_m=3.0",
               "association=gnn_gate_first"],
              ["tracker=paper", "++tracker.sensors.lidar.azimuth_noise_var=0.0003"]]
    for overrides in others:
        compiled = composed_tracker(overrides)._lane(frame)[1]
        if compiled.ci is None:     # the numpy path: no driver at all
            continue
        assert compiled.cf is not None
        assert reference_pair_limit(compiled.ci, compiled.cf) == -1, overrides
        assert compiled.reference_pairs == -1, overrides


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
    # memory: the buffers once (the fields are views of them), a plain table's arrays
    assert back.nbytes == F.nbytes + I.nbytes + t.mode_prob_birth.nbytes
    assert t.nbytes == sum(v.nbytes for v in vars(t).values() if isinstance(v, np.ndarray))


def test_packed_table_is_a_table() -> None:
    """The compiled path's table (views made on first read) behaves as any table:
    concatenation (by buffers, or field by field when mixed), replace, pickle."""
    import dataclasses
    import pickle

    from trackfw.fast.table import pack, unpack
    rng = np.random.default_rng(2)
    parts = []
    for N in (2, 0, 3):
        t = TrackTable.empty(5, np.array([0.3, 0.7])).append_new(
            rng.normal(size=(N, 5)), np.broadcast_to(np.eye(5), (N, 5, 5)).copy(), 1.0)
        parts.append((t, unpack(*pack(t, 2), 5, 2, t.next_id, t.mode_prob_birth)))
    plain = TrackTable.concatenate([t for t, _ in parts])
    assert plain.N == 5 and plain.mode_x is not None and plain.mode_x.shape == (5, 2, 5)
    packed_ = [p for _, p in parts]
    assert_same_tracks(plain, type(packed_[0]).concatenate(packed_), "by buffers")
    assert_same_tracks(plain, type(packed_[0]).concatenate(
        [parts[0][0], *packed_[1:]]), "mixed")
    both = type(packed_[0]).concatenate(packed_)
    keep = np.array([True, False, False, True, True])
    assert_same_tracks(plain.take(keep), both.take(keep), "take by buffers")
    assert_same_tracks(plain.take(np.array([4, 0])), both.take(np.array([4, 0])), "take rows")
    copy = dataclasses.replace(packed_[2], hits=packed_[2].hits + 1)
    assert copy.N == 3 and copy.hits.tolist() == [2, 2, 2]
    assert_same_tracks(parts[2][0], dataclasses.replace(copy, hits=parts[2][0].hits), "replace")
    assert_same_tracks(parts[2][0], pickle.loads(pickle.dumps(packed_[2])), "pickle")


def test_compiled_tables_and_numpy_tables_mix(drives: dict) -> None:  # type: ignore[type-arg]
    """A table of packed views is an ordinary TrackTable to the numpy path, and a numpy
    table is packed for the compiled one: switching paths mid-drive changes nothing."""
    tracker = composed_tracker(["tracker=best_white"])
    numpy_twin = tracker.model_copy(update={"path": "numpy"})
    frames = drives["highway"][:30]
    ref, mixed = numpy_twin.initial_state(), tracker.initial_state()
    for k, f in enumerate(frames):
        ref = numpy_twin.update(ref, f)
        mixed = (tracker if k % 3 else numpy_twin).update(mixed, f)
        assert_same_tracks(ref.tracks, mixed.tracks, f"frame {k}")
    assert ref.tracks.N > 0


def test_a_users_own_component_takes_the_numpy_path() -> None:
    """A subclass that overrides a verb has no kernel (the kernel would not do what it
    does); a component without one (JPDA) sends the tracker to the numpy path, which
    says why."""
    from trackfw.association import JointProbabilisticDataAssociation
    from trackfw.motion import ConstantVelocity

    class SlowerVelocity(ConstantVelocity):
        def predict(self, x, P, dt, Q):  # type: ignore[no-untyped-def]
            return super().predict(x, P, 0.5 * dt, Q)

    assert ConstantVelocity().kernel() is not None
    assert SlowerVelocity().kernel() is None
    paper = composed_tracker(["tracker=paper"])
    own = paper.model_copy(update={"motion": SlowerVelocity()})
    jpda = paper.model_copy(update={"associator": JointProbabilisticDataAssociation(
        clutter_density=1e-3)})
    if available():   # without numba, that is the reason the tracker gives first
        assert own.path_for("lidar", "lidar", ("x", "y", "vx", "vy")).startswith(
            "numpy (no compiled kernel for the motion")
        assert "associator" in jpda.path_for("lidar", "lidar", ("x", "y", "vx", "vy"))
    forced = paper.model_copy(update={"path": "numpy"})
    assert forced.path_for("lidar", "lidar", ("x", "y", "vx", "vy")) == "numpy (path='numpy')"


@pytest.mark.parametrize("how", ["NUMBA_DISABLE_JIT=1", "numba missing"])
def test_without_numba_the_tracker_runs_the_numpy_path(how: str, tmp_path) -> None:  # type: ignore[no-untyped-def]
    """With numba disabled or not installed, the tracker says so and runs numpy."""
    import os
    import subprocess
    import sys

    code = (
        ("import sys; sys.modules['numba'] = None\n" if how == "numba missing" else "")
        + "import numpy as np, trackfw\n"
        "from trackfw.fast.jit import available\n"
        "t = trackfw.build_tracker(trackfw.CONF_DIR + '/tracker/paper.yaml')\n"
        "print(available(), t.path_for('lidar', 'lidar', ('x', 'y', 'vx', 'vy')))\n"
        "f = trackfw.SensorFrame(t=0.0, sensor='lidar', frame=0, z=np.ones((2, 4)), "
        "measures=('x', 'y', 'vx', 'vy'), object_id=np.full(2, -1), speed_mps=1.0, "
        "yaw_rate_rps=0.0)\n"
        "print(t.update(t.initial_state(), f).tracks.N)\n")
    env = dict(os.environ)
    if how == "NUMBA_DISABLE_JIT=1":
        env["NUMBA_DISABLE_JIT"] = "1"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         env=env, timeout=120, cwd=tmp_path)
    assert out.returncode == 0, out.stderr
    lines = out.stdout.split("\n")
    assert lines[0].startswith("False numpy (numba is not installed or is disabled")
    assert lines[1] == "2"


def test_the_cache_directory_is_writable() -> None:
    from trackfw.fast.jit import cache_dir
    directory = cache_dir()
    directory.mkdir(parents=True, exist_ok=True)
    probe = directory / ".trackfw-probe"
    probe.write_text("ok")
    probe.unlink()


def test_runtime_table_says_which_path(drives: dict) -> None:  # type: ignore[type-arg]
    from trackfw.pipeline import tracker_paths
    paper = composed_tracker(["tracker=paper"])
    frames = drives["highway"][:5]
    assert tracker_paths(paper, frames) == ("compiled" if available() else
                                            "numpy (numba is not installed or is "
                                            "disabled (NUMBA_DISABLE_JIT))")
    forced = paper.model_copy(update={"path": "numpy"})
    assert tracker_paths(forced, frames) == "numpy (path='numpy')"


#: the polar radar's EKF (tracker=polar_radar: CV, the paper's ego and list update) on a
#: simulated drive whose radar reports range, azimuth and range rate, and variants of
#: its other components
POLAR_CONFIGS = [
    ["tracker=polar_radar"],
    ["tracker=polar_radar", "velocity=relative_rate", "gating=chi2_innovation",
     "association=gnn_gate_first"],
    ["tracker=polar_radar", "management=m_of_n", "ego=exact", "association=gnn_nll"],
    ["tracker=polar_radar", "motion=ct", "association=nn"],
    ["tracker=polar_radar", "motion=ca", "gating=euclidean"],
    # an IMM: each mode's EKF at the mode's own state
    ["tracker=polar_radar", "motion=imm_cv_ct"],
    ["tracker=polar_radar", "motion=imm_ct_stationary", "management=m_of_n", "ego=exact"],
    # the UKF: its weights at the defaults and at other alpha, kappa; under an IMM
    ["tracker=polar_radar", "++tracker.sensors.radar.method=ukf"],
    ["tracker=polar_radar", "++tracker.sensors.radar.method=ukf", "motion=ct",
     "management=m_of_n", "ego=exact", "++tracker.sensors.radar.alpha=0.5",
     "++tracker.sensors.radar.kappa=1.0"],
    ["tracker=polar_radar", "++tracker.sensors.radar.method=ukf", "motion=imm_cv_ct"],
    # PDA's combined innovation with the wrapped azimuth
    ["tracker=polar_radar", "association=pda"],
]


@pytest.fixture(scope="module")
def polar_drives() -> dict[str, list]:  # type: ignore[type-arg]
    out = {}
    for scenario in ("highway", "bend"):
        rec = simulate(load_scenario(scenario, {"repetitions": 1, "duration_s": 20.0,
                                                "sensors.radar.polar": True}), 3)[0]
        out[scenario] = list(iter_frames(rec))[:FRAMES]
    return out


@pytest.mark.parametrize("overrides", POLAR_CONFIGS, ids=lambda o: " ".join(o))
def test_compiled_polar_ekf_equals_numpy_on_drives(overrides: list[str],
                                                   polar_drives: dict) -> None:  # type: ignore[type-arg]
    tracker = composed_tracker(overrides)
    radar = next(f for f in polar_drives["highway"] if f.sensor == "radar")
    assert radar.measures == ("range", "azimuth", "range_rate")
    assert tracker.path_for(radar.sensor, radar.kind, radar.measures) == (
        "compiled" if available() else
        "numpy (numba is not installed or is disabled (NUMBA_DISABLE_JIT))")
    for scenario, frames in polar_drives.items():
        assert compare_on_frames(tracker, frames, f"{overrides} {scenario}") > 0


POLAR3 = ("range", "azimuth", "range_rate")


def _behind_frames(rng: np.random.Generator) -> list:  # type: ignore[type-arg]
    """A car 30 m behind a standing ego, on its rear axis (2 cm off it) and standing too:
    with the azimuth noise its detections and the track's prediction jump between the
    two sides of the seam at -pi and pi, not always together; a radar seeing all around
    at 20 Hz."""
    frames = []
    for k in range(40):
        t = 0.05 * k
        x, y, vy = -30.0, 0.02, 0.0
        r = math.hypot(x, y)
        z = np.array([[r + 0.05 * rng.standard_normal(),
                       math.atan2(y, x) + 0.002 * rng.standard_normal(),
                       y * vy / r + 0.05 * rng.standard_normal()]])
        z[0, 1] = (z[0, 1] + math.pi) % (2 * math.pi) - math.pi
        frames.append(trackfw.SensorFrame(
            t=t, sensor="radar", frame=k, z=z, measures=POLAR3,
            object_id=np.zeros(1, np.int64), speed_mps=0.0, yaw_rate_rps=0.0, kind="radar",
            fov_deg=(-180.0, 180.0), max_range_m=200.0))
    return frames


@pytest.mark.parametrize("overrides", [["tracker=polar_radar"],
                                       ["tracker=polar_radar", "management=m_of_n",
                                        "association=gnn_gate_first"],
                                       ["tracker=polar_radar", "motion=imm_cv_ct"],
                                       ["tracker=polar_radar",
                                        "++tracker.sensors.radar.method=ukf"]],
                         ids=lambda o: " ".join(o))
def test_the_polar_ekf_wraps_the_azimuth_on_both_paths(overrides: list[str]) -> None:
    """Across the azimuth's seam at +-pi the innovation is wrapped (cost, gate, NIS and
    correction), on the compiled path as on the numpy one: one track keeps its id all
    along (without the wrap, the first detection past the seam is 2 pi away and starts
    a new track)."""
    frames = _behind_frames(np.random.default_rng(5))
    assert {np.sign(f.z[0, 1]) for f in frames} == {-1.0, 1.0}
    tracker = composed_tracker(overrides)
    ids = _ids_on_both_paths(tracker, frames)
    assert all(i == ids[-1] for i in ids[2:]) and len(ids[-1]) == 1, ids


@pytest.mark.parametrize("overrides", [["association=pda"],
                                       ["association=pda", "management=m_of_n",
                                        "++tracker.manager.min_hit_probability=0.5"]],
                         ids=lambda o: " ".join(o))
def test_compiled_pda_in_a_crowd_with_clutter(overrides: list[str]) -> None:
    """Five cars a metre or two apart and clutter among them: tracks whose gates hold
    several detections and detections in several gates (counted on the numpy path's
    associations), the same tracks on both paths."""
    rng = np.random.default_rng(11)
    lanes = np.array([[20.0, -1.5], [21.0, 0.0], [22.5, 1.2], [19.0, 1.0], [23.0, -0.4]])
    frames = []
    for k in range(40):
        t = 0.1 * k
        cars = lanes + np.array([0.5 * t, 0.0])
        rows = [[x + 0.1 * rng.standard_normal(), y + 0.1 * rng.standard_normal(),
                 0.5 + 0.2 * rng.standard_normal(), 0.2 * rng.standard_normal()]
                for x, y in cars if rng.random() < 0.9]
        rows += [[rng.uniform(18.0, 25.0), rng.uniform(-2.0, 2.0), rng.normal(0.5, 1.0),
                  rng.normal(0.0, 1.0)] for _ in range(rng.poisson(2.0))]
        frames.append(_lidar_frame(k, t, rows))
    seen = {"several_in_a_gate": 0, "shared": 0}
    tracker = composed_tracker(overrides)
    associate = tracker.associator.associate

    def spy(pairs, cost, admissible):  # type: ignore[no-untyped-def]
        out = associate(pairs, cost, admissible)
        if out.weights is not None:
            gated = out.weights > 0
            seen["several_in_a_gate"] += int((gated.sum(axis=1) > 1).sum())
            seen["shared"] += int((gated.sum(axis=0) > 1).sum())
        return out

    # on the instance: the class's verb stays the standard one, which has the kernel
    object.__setattr__(tracker.associator, "associate", spy)
    ids = _ids_on_both_paths(tracker, frames)
    assert max(len(i) for i in ids) >= 5
    assert seen["several_in_a_gate"] > 20 and seen["shared"] > 20, seen


def test_a_polar_radars_own_error_states_run_the_numpy_path() -> None:
    """What the compiled cycle does not have for a polar radar says so in path_for."""
    own = composed_tracker(["tracker=polar_radar", "+tracker.sensors.radar.error={_target_:"
                            "trackfw.sensors.GaussMarkovError,columns:[range],variance:[0.2],"
                            "time_constant_s:[1.0]}"])
    path = own.path_for("radar", "radar", POLAR3)
    assert path.startswith("numpy"), path
    if available():
        assert "a polar sensor's own error states" in path, path
        ekf = composed_tracker(["tracker=polar_radar"])
        assert ekf.path_for("radar", "radar", POLAR3) == "compiled"
        # no range: initiate cannot place a track, as on the numpy path
        no_range = composed_tracker(["tracker=polar_radar",
                                     "tracker.sensors.radar.measurement_noise_var=[4e-4,0.2]"])
        assert no_range.path_for("radar", "radar", ("azimuth", "range_rate")).startswith(
            "numpy")


def test_a_capped_gate_after_the_assignment_runs_the_numpy_path() -> None:
    """The chi-square gate's distance cap is compiled for gate-first GNN and NN only: the
    paper's assign-then-gate with a cap says so and runs the numpy path."""
    tracker = composed_tracker(["tracker=paper", "++tracker.gate.max_distance_m=3.0"])
    path = tracker.path_for("lidar", "linear", ("x", "y", "vx", "vy"))
    assert path.startswith("numpy"), path
    if available():
        assert "max_distance_m after the assignment" in path, path


def _run_both(tracker: Tracker, frames: list, monkeypatch: pytest.MonkeyPatch,  # type: ignore[type-arg]
              numpy_lane: str | None = None) -> tuple[tuple, tuple]:  # type: ignore[type-arg]
    """``_run_tracker`` many frames per compiled call (chunks of 37 frames, so that a
    drive spans several) and frame by frame (every frame's lane taken as numpy's);
    ``numpy_lane``: that sensor's frames frame by frame in both."""
    from trackfw import pipeline

    original = Tracker.frame_assembly

    def lanes(self: Tracker, frame) -> object:  # type: ignore[no-untyped-def]
        return None if frame.sensor == numpy_lane else original(self, frame)

    monkeypatch.setattr(pipeline, "_CHUNK_FRAMES", 37)
    monkeypatch.setattr(Tracker, "frame_assembly", lanes)
    batched = pipeline._run_tracker(tracker, frames)
    monkeypatch.setattr(Tracker, "frame_assembly", lambda self, frame: None)
    framewise = pipeline._run_tracker(tracker, frames)
    return batched, framewise


def _assert_same_run(a: tuple, b: tuple) -> None:  # type: ignore[type-arg]
    import pandas as pd

    for x, y in zip(a[:3], b[:3], strict=True):     # tracks, output frames, NIS: the same bits
        pd.testing.assert_frame_equal(x, y, check_exact=True)
    assert a[3] == b[3]
    assert len(a[0]) > 0 and len(a[2]) > 0


@pytest.mark.skipif(not available(), reason="numba absent or disabled: no compiled lane")
@pytest.mark.parametrize("overrides", [["tracker=paper"], ["tracker=best_white"]],
                         ids=lambda o: " ".join(o))
def test_run_tracker_many_frames_a_call_equals_frame_by_frame(
        overrides: list[str], drives: dict, monkeypatch: pytest.MonkeyPatch) -> None:  # type: ignore[type-arg]
    """run_tracker's chunks (trackfw.fast.path.compiled_frames: one compiled call for
    many frames) give what Tracker.update frame by frame gives, bit for bit, also when
    one sensor's frames take the frame-by-frame path in between."""
    tracker = composed_tracker(overrides)
    for frames in drives.values():
        _assert_same_run(*_run_both(tracker, frames, monkeypatch))
        _assert_same_run(*_run_both(tracker, frames, monkeypatch, numpy_lane="radar"))


@pytest.mark.skipif(not available(), reason="numba absent or disabled: no compiled lane")
def test_run_frames_runs_the_reference_driver_where_update_does(
        drives: dict, monkeypatch: pytest.MonkeyPatch,  # type: ignore[type-arg]
        caplog: pytest.LogCaptureFixture) -> None:
    """The many-frame drivers (their Python bodies, calling the compiled cycles, so
    that the calls can be counted): tracker=paper's highway frames all on
    run_reference_cycle (by run_reference_frames), path="general"'s all on run_cycle (by
    run_frames), the same tracks bit for bit; with a pair limit that some frames pass,
    run_reference_frames leaves those and the frames after them to run_frames, and the
    run equals the frame-by-frame one; a run that reaches run_frames so, with no cached
    run_frames, says that it compiles the general cycle."""
    import logging

    import pandas as pd

    from trackfw import pipeline
    from trackfw.fast import frames as frames_module
    from trackfw.fast import path

    calls = {"reference": 0, "general": 0}

    def counted(name: str, driver):  # type: ignore[no-untyped-def]
        def call(*args):  # type: ignore[no-untyped-def]
            calls[name] += 1
            return driver(*args)
        return call

    monkeypatch.setattr(path, "run_frames", frames_module.run_frames.py_func)
    monkeypatch.setattr(path, "run_reference_frames",
                        frames_module.run_reference_frames.py_func)
    monkeypatch.setattr(frames_module, "run_reference_cycle",
                        counted("reference", frames_module.run_reference_cycle))
    monkeypatch.setattr(frames_module, "run_cycle", counted("general", frames_module.run_cycle))
    frames = drives["highway"]
    paper = composed_tracker(["tracker=paper"])
    tracks, *_ = pipeline._run_tracker(paper, frames)
    assert calls == {"reference": len(frames), "general": 0}
    calls.update(reference=0, general=0)
    general = paper.model_copy(update={"path": "general"})
    tracks_general, *_ = pipeline._run_tracker(general, frames)
    assert calls == {"reference": 0, "general": len(frames)}
    assert len(tracks) > 0
    pd.testing.assert_frame_equal(tracks, tracks_general, check_exact=True)
    calls.update(reference=0, general=0)
    limited = composed_tracker(["tracker=paper", "++tracker.dense_pair_limit=200"])
    monkeypatch.setattr(path, "_READY", set())              # as in a fresh process
    monkeypatch.setattr(path, "cached", lambda driver: False)   # on a fresh machine
    with caplog.at_level(logging.INFO, logger="trackfw.fast.path"):
        batched, framewise = _run_both(limited, frames, monkeypatch)
    assert caplog.text.count("compiling the general cycle") == 1
    assert calls["reference"] > 0 and calls["general"] > 0
    assert calls["reference"] + calls["general"] == len(frames)
    _assert_same_run(batched, framewise)


@pytest.mark.skipif(not available(), reason="numba absent or disabled: no compiled lane")
def test_a_chunk_that_fails_runs_again_frame_by_frame(
        drives: dict, monkeypatch: pytest.MonkeyPatch) -> None:  # type: ignore[type-arg]
    """A chunk whose compiled call raises (what a frame the update drops raises) runs
    again frame by frame: the same output as without chunks."""
    from trackfw.fast import path

    tracker = composed_tracker(["tracker=best_white"])
    frames = drives["bend"]
    good = path.compiled_frames
    calls = []

    def second_fails(*args, **kwargs):  # type: ignore[no-untyped-def]
        calls.append(1)
        if len(calls) == 2:
            raise ZeroDivisionError("float division by zero")
        return good(*args, **kwargs)

    monkeypatch.setattr(path, "compiled_frames", second_fails)
    _assert_same_run(*_run_both(tracker, frames, monkeypatch))
    assert len(calls) >= 3


def test_run_tracker_refuses_frames_out_of_order_as_update_does() -> None:
    from trackfw.pipeline import run_tracker

    tracker = composed_tracker(["tracker=paper"])
    rec = simulate(load_scenario("highway", {"repetitions": 1, "duration_s": 2.0}), 0)[0]
    frames = list(iter_frames(rec))[:20]
    frames.insert(13, frames[3])    # back in time
    with pytest.raises(trackfw.ConfigError, match="time order"):
        run_tracker(tracker, frames)


def _lidar_frame(k: int, t: float, rows: list[list[float]]) -> trackfw.SensorFrame:
    """Frame ``k`` at ``t`` of a lidar measuring ``x, y, vx, vy`` (``rows``), the ego at
    10 m/s, a 120 degree, 200 m field of view."""
    z = np.array(rows).reshape(-1, 4)
    return trackfw.SensorFrame(t=t, sensor="lidar", frame=k, z=z, measures=CART4,
                               object_id=np.arange(len(z), dtype=np.int64), speed_mps=10.0,
                               yaw_rate_rps=0.0, kind="lidar", fov_deg=(-60.0, 60.0),
                               max_range_m=200.0)


def _ids_on_both_paths(tracker: Tracker, frames: list) -> list[list[int]]:  # type: ignore[type-arg]
    """The sorted track ids after each frame, ``tracker`` and its numpy twin giving the
    same tables within 1e-9 at every frame."""
    numpy_twin = tracker.model_copy(update={"path": "numpy"})
    ref, got = numpy_twin.initial_state(), tracker.initial_state()
    ids = []
    for k, f in enumerate(frames):
        ref, got = numpy_twin.update(ref, f), tracker.update(got, f)
        assert_same_tracks(ref.tracks, got.tracks, f"frame {k}")
        ids.append(sorted(got.tracks.track_id.tolist()))
    return ids


@pytest.mark.parametrize(("turn_mps2", "accel_mps2", "choice", "distractor", "reidentified"),
                         [(0.0, 0.0, "unique", False, True), (4.0, 0.0, "unique", False, False),
                          (4.0, 3.0, "unique", False, True), (4.0, 3.0, "unique", True, False),
                          (4.0, 3.0, "likeliest", True, True),
                          (4.0, 0.0, "likeliest", True, False)])
def test_reidentification_on_both_paths(turn_mps2: float, accel_mps2: float, choice: str,
                                        distractor: bool, reidentified: bool) -> None:
    """A car tracked for 1 s, out of sight for 2 s, back 3 m ahead of its prediction and,
    when it accelerated sideways at ``turn_mps2`` while unseen, 8 m and 8 m/s across
    (beyond the capped gate: a new track): once confirmed, the new track takes the lost
    one's identity when the 4-dof gate holds it, after the turn only with the manoeuvre's
    acceleration, on the compiled path as on the numpy path (same tables within 1e-9).
    With ``distractor`` a second car, 7 m to the side and moving across, was seen only for
    its first 0.5 s: its lost track's gate, wider by the manoeuvre over its longer gap,
    holds the new track too (d^2 6.7 against the first car's 7.8), so
    ``choice="unique"`` re-identifies neither and ``"likeliest"`` the first car
    (``d^2 + ln det S`` 16.0 against 16.6: the nearer in d^2 is the less likely)."""
    from trackfw.association import GlobalNearestNeighbour
    from trackfw.ego import ExactEgoCompensation
    from trackfw.gating import ChiSquareGate
    from trackfw.management import MOfNManagement
    from trackfw.motion import ConstantVelocity
    from trackfw.sensors import LinearSensor

    tracker = Tracker(
        sensors={"lidar": LinearSensor(process_noise_var=(0.01, 0.01, 0.05, 0.05),
                                       measurement_noise_var=(0.3, 0.3, 0.5, 0.5))},
        motion=ConstantVelocity(process_noise="continuous_white_noise", accel_noise_psd=0.5),
        ego=ExactEgoCompensation(), associator=GlobalNearestNeighbour(gate="before"),
        gate=ChiSquareGate(probability=0.99, covariance="innovation", max_distance_m=1.0),
        manager=MOfNManagement(confirm_hits=2, confirm_window=3, max_misses=50,
                               max_coast_s=20.0, report_coast_s=0.5,
                               reidentify_probability=0.99,
                               reidentify_accel_mps2=accel_mps2, reidentify_choice=choice))
    frames = []
    for k in range(41):                  # 10 Hz; seen for 1 s, unseen 2 s, seen again
        t = 0.1 * k
        seen = k <= 10 or k >= 31
        x = 20.0 + 5.0 * t + (3.0 if k >= 31 else 0.0)   # 15 m/s, ego at 10
        turned = max(t - 1.0, 0.0)                       # the turn began at t = 1 s
        y, vy = 2.0 + 0.5 * turn_mps2 * turned**2, turn_mps2 * turned
        rows = [[x, y, 15.0 - 10.0, vy]] if seen else []
        if distractor and k <= 5:        # 7 m to the side at 4 m/s across, seen 0.5 s
            rows.append([20.0 + 5.0 * t, -5.0 + 4.0 * t, 5.0, 4.0])
        frames.append(_lidar_frame(k, t, rows))
    ids = _ids_on_both_paths(tracker, frames)
    old = [0, 1] if distractor else [0]   # the first car's track 0 (and the second's 1)
    new = len(old)
    assert ids[31] == [*old, new]         # the new track, tentative, beside the lost ones
    # confirmed: it took the identity 0, or stays a track of its own beside the lost one
    assert ids[-1] == (old if reidentified else [*old, new])
    if available():
        assert tracker.path_for("lidar", "lidar", CART4) == "compiled"


@pytest.mark.parametrize(("motion", "static_max_m", "reidentified"),
                         [("cv", None, False), ("cv", 1.5, False), ("cv", 3.0, True),
                          ("imm", 3.0, True), ("imm", 1.5, False)])
def test_static_reidentification_on_both_paths(motion: str, static_max_m: float | None,
                                               reidentified: bool) -> None:
    """A post 60 m ahead (the ego at 10 m/s), seen for 1 s, unseen for 2 s, seen again
    2.2 m to the side of where it was (a reference point that slid along a parked car;
    beyond the capped gate: a new track): once confirmed, the new track takes the lost
    one's identity with ``reidentify_static_max_m`` of 3 m, not of 1.5 m, nor without it
    (the moving objects' gate would hold it, but posts are below the speed floor), with a
    constant velocity and with an IMM of it and a stationary model, on the compiled path
    as on the numpy path (same tables within 1e-9)."""
    from trackfw.association import GlobalNearestNeighbour
    from trackfw.ego import ExactEgoCompensation
    from trackfw.gating import ChiSquareGate
    from trackfw.management import MOfNManagement
    from trackfw.motion import ConstantVelocity, InteractingMultipleModel, Stationary
    from trackfw.sensors import LinearSensor

    cv = ConstantVelocity(process_noise="continuous_white_noise", accel_noise_psd=0.5)
    tracker = Tracker(
        sensors={"lidar": LinearSensor(process_noise_var=(0.01, 0.01, 0.05, 0.05),
                                       measurement_noise_var=(0.3, 0.3, 0.5, 0.5))},
        motion=(cv if motion == "cv" else InteractingMultipleModel(
            models=[cv, Stationary(velocity_var=0.01)],
            transition_matrix=[[0.95, 0.05], [0.05, 0.95]])),
        ego=ExactEgoCompensation(), associator=GlobalNearestNeighbour(gate="before"),
        gate=ChiSquareGate(probability=0.99, covariance="innovation", max_distance_m=1.0),
        manager=MOfNManagement(confirm_hits=2, confirm_window=3, max_misses=50,
                               max_coast_s=20.0, report_coast_s=0.5,
                               reidentify_probability=0.99,
                               reidentify_static_max_m=static_max_m))
    frames = []
    for k in range(41):                  # 10 Hz; seen for 1 s, unseen 2 s, seen again
        t = 0.1 * k
        seen = k <= 10 or k >= 31
        rows = [[60.0 - 10.0 * t + (2.0 if k >= 31 else 0.0), 2.0 + (1.0 if k >= 31 else 0.0),
                 -10.0, 0.0]] if seen else []
        frames.append(_lidar_frame(k, t, rows))
    ids = _ids_on_both_paths(tracker, frames)
    assert ids[31] == [0, 1]              # the new track, tentative, beside the lost one
    assert ids[-1] == ([0] if reidentified else [0, 1])
    if available():
        assert tracker.path_for("lidar", "lidar", CART4) == "compiled"


@pytest.mark.parametrize(("motion", "confirm_gate", "max_speed", "speed", "post_seen",
                          "duplicate"),
                         [("cv", False, None, 0.0, False, True),
                          ("cv", True, None, 0.0, False, False),
                          ("cv", True, None, 0.0, True, True),
                          ("imm", True, None, 0.0, False, False),
                          ("imm", False, None, 0.0, False, True),
                          ("cv", True, 3.0, 0.0, False, False),
                          ("cv", True, 3.0, 8.0, False, True),
                          ("cv", True, None, 8.0, False, False)])
def test_confirm_gate_on_both_paths(motion: str, confirm_gate: bool,
                                    max_speed: float | None, speed: float, post_seen: bool,
                                    duplicate: bool) -> None:
    """A post 60 m ahead (the ego at 10 m/s; or a car ahead at ``speed`` over ground),
    tracked for 1 s; a stray detection 4.5 m to its side (beyond the birth gate: a track
    is born), then, in a frame that misses the post (or, ``post_seen``, also detects
    it), a detection 2.4 m to its side that the new track takes: confirmed (2 hits of 3)
    3.2 m from the post's track, inside its birth gate (its position variance 1 m^2 in
    that frame). With ``MOfNManagement.confirm_gate`` the duplicate is deleted at its
    confirmation, without it kept; kept too when both tracks were hit in that frame (two
    detections: two objects), and with ``confirm_gate_max_speed_mps`` when they move
    faster; on the compiled path as on the numpy path (same tables within 1e-9), with a
    constant velocity and with an IMM of it and a stationary model."""
    from trackfw.association import GlobalNearestNeighbour
    from trackfw.ego import ExactEgoCompensation
    from trackfw.gating import ChiSquareGate
    from trackfw.management import MOfNManagement
    from trackfw.motion import ConstantVelocity, InteractingMultipleModel, Stationary
    from trackfw.sensors import LinearSensor

    cv = ConstantVelocity()             # the sensor's P_S: 0.5 m^2 a frame on x and y
    tracker = Tracker(
        sensors={"lidar": LinearSensor(process_noise_var=(0.5, 0.5, 0.05, 0.05),
                                       measurement_noise_var=(1.0, 1.0, 0.5, 0.5))},
        motion=(cv if motion == "cv" else InteractingMultipleModel(
            models=[cv, Stationary(process_noise="continuous_white_noise",
                                   accel_noise_psd=5.0, velocity_var=0.01)],
            transition_matrix=[[0.95, 0.05], [0.05, 0.95]])),
        ego=ExactEgoCompensation(), associator=GlobalNearestNeighbour(gate="before"),
        gate=ChiSquareGate(probability=0.99, covariance="innovation"),
        manager=MOfNManagement(confirm_hits=2, confirm_window=3, max_misses=50,
                               max_coast_s=20.0, birth_gate_probability=0.99,
                               confirm_gate=confirm_gate,
                               confirm_gate_max_speed_mps=max_speed))
    frames = []
    for k in range(16):                  # 10 Hz
        t = 0.1 * k
        post = [60.0 + (speed - 10.0) * t, 2.0, speed - 10.0, 0.0]
        rows = [post]
        if k == 10:                      # the stray detection
            rows.append([post[0], 6.5, speed - 10.0, 0.0])
        if k == 11:                      # the new track's second detection
            rows = [post] if post_seen else []
            rows.append([post[0], 4.4, speed - 10.0, 0.0])
        frames.append(_lidar_frame(k, t, rows))
    ids = _ids_on_both_paths(tracker, frames)
    assert ids[10] == [0, 1]              # the stray detection's track, tentative
    assert ids[-1] == ([0, 1] if duplicate else [0])
    if available():
        assert tracker.path_for("lidar", "lidar", CART4) == "compiled"


CART4 = ("x", "y", "vx", "vy")


@pytest.mark.skipif(not available(), reason="numba absent or disabled")
def test_jit_falls_back_when_numbas_internals_moved(tmp_path: Path) -> None:
    """``jit.view`` and ``njit(refcounts=False)`` use numba internals (an intrinsic, the
    private ``_nrt`` option); with ``TRACKFW_NUMBA_INTERNALS=0`` (for a numba that
    changed them) the kernels compile without: a kernel carving a view of a workspace
    and filling it gives the same array."""
    import subprocess
    import sys

    script = """
import numpy as np
from trackfw.fast import jit
assert not jit._INTRINSIC_VIEW and not jit._NRT_OPTION

@jit.njit(refcounts=False)
def fill(a):
    for i in range(a.shape[0]):
        for j in range(a.shape[1]):
            a[i, j] = 10 * i + j

view = jit.view                        # as trackfw.fast.cycle imports it

@jit.njit
def carve(ws):
    v = view(ws, 3, (2, 4))
    fill(v)
    return ws

print(carve(np.zeros(12)).tolist())
"""
    env = {**os.environ, "NUMBA_CACHE_DIR": str(tmp_path / "cache"),
           "TRACKFW_NUMBA_INTERNALS": "0"}
    path = tmp_path / "carve.py"          # a file: numba caches only functions of one
    path.write_text(script)
    out = subprocess.run([sys.executable, str(path)], capture_output=True, text=True,
                         env=env, timeout=300)
    assert out.returncode == 0, out.stderr
    expected = [0.0] * 3 + [0.0, 1.0, 2.0, 3.0, 10.0, 11.0, 12.0, 13.0] + [0.0]
    assert eval(out.stdout.strip()) == expected

