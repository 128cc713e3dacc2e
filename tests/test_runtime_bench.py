"""The runtime benchmark's harness (experiments/runtime): equal outputs, memory refusal.

No timing is asserted. Stone Soup is optional (CI does not install it): its cases skip
cleanly without it, the filterpy-loop-vs-trackfw equality always runs.
"""

from __future__ import annotations

import csv
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from experiments.runtime.impls import (
    IMPLEMENTATIONS,
    CycleOutput,
    compare,
    paper_settings,
)
from experiments.runtime.scene import Scene, make_scene

REPO = Path(__file__).resolve().parents[1]
COVARIANCES = ("predicted", "innovation")


def scene_for(n: int, seed: int, covariance: str) -> Scene:
    s = paper_settings(covariance)  # type: ignore[arg-type]
    return make_scene(n, seed, s.process_noise_var, s.measurement_noise_var)


def run_impl(name: str, scene: Scene, covariance: str) -> CycleOutput:
    return IMPLEMENTATIONS[name](paper_settings(covariance)).run(scene)  # type: ignore[arg-type]


def test_scene_is_seeded() -> None:
    a, b = scene_for(30, 4, "predicted"), scene_for(30, 4, "predicted")
    np.testing.assert_array_equal(a.z, b.z)
    np.testing.assert_array_equal(a.P, b.P)
    assert a.N == 30 and a.M > 0
    assert np.all(np.linalg.eigvalsh(a.P) > 0)


@pytest.mark.parametrize("covariance", COVARIANCES)
@pytest.mark.parametrize("seed", [0, 1])
@pytest.mark.parametrize("n", [10, 30])
def test_filterpy_loop_equals_trackfw(n: int, seed: int, covariance: str) -> None:
    scene = scene_for(n, seed, covariance)
    ref = run_impl("trackfw", scene, covariance)
    other = run_impl("filterpy_loop", scene, covariance)
    assert compare(ref, other) is None
    # the scene exercises updates and births (and, with the paper's covariance, deletions)
    assert ref.n_continuing > 0 and ref.key.size > ref.n_continuing
    if covariance == "predicted":
        assert ref.n_continuing < n


@pytest.mark.parametrize("covariance", COVARIANCES)
@pytest.mark.parametrize("seed", [0, 1])
@pytest.mark.parametrize("n", [10, 30])
def test_stonesoup_equals_trackfw(n: int, seed: int, covariance: str) -> None:
    pytest.importorskip("stonesoup")
    scene = scene_for(n, seed, covariance)
    assert compare(run_impl("trackfw", scene, covariance),
                   run_impl("stonesoup", scene, covariance)) is None


def conflict_scene() -> Scene:
    """Two tracks, two detections, predicted covariance ``C = I`` (``dt = 0``, ``P = I - Q``):
    ``d2(A, 1) = 0.1``, ``d2(B, 1) = d2(A, 2) = 7``, ``d2(B, 2) = 28.1``; gamma = 7.78.

    Max-cardinality min-cost takes A-2 and B-1 (total 14); a miss cost of gamma per track
    (Stone Soup's GNN with ``missed_distance=gamma``) would take A-1 and drop B (7.88).
    """
    s = paper_settings("predicted")
    Q, R = np.diag(s.process_noise_var), np.diag(s.measurement_noise_var)
    a, b = np.sqrt(0.1), np.sqrt(7.0)
    x = np.array([[0.0, 0.0, 0.0, 0.0], [a, b, 0.0, 0.0]])
    z = np.array([[a, 0.0, 0.0, 0.0], [0.0, -b, 0.0, 0.0]])
    P = np.broadcast_to(np.eye(4) - Q, (2, 4, 4)).copy()
    return Scene(x=x, P=P, track_id=np.arange(2), z=z, det_object=np.array([1, 0]), Q=Q,
                 R=R, dt=0.0, t_prev=0.0, n_lanes=1, seed=-1)


@pytest.mark.parametrize("name", ["trackfw", "filterpy_loop", "stonesoup"])
def test_assignment_is_max_cardinality_then_min_cost(name: str) -> None:
    if name == "stonesoup":
        pytest.importorskip("stonesoup")
    out = run_impl(name, conflict_scene(), "predicted")
    assert out.key.tolist() == [0, 1]
    if name != "trackfw":
        assert compare(run_impl("trackfw", conflict_scene(), "predicted"), out) is None


def test_compare_reports_differences() -> None:
    ref = run_impl("trackfw", scene_for(10, 0, "predicted"), "predicted")
    moved = CycleOutput(ref.key, ref.x + 1e-3, ref.P)
    assert "x differs" in (compare(ref, moved) or "")
    fewer = CycleOutput(ref.key[1:], ref.x[1:], ref.P[1:])
    assert "different track lists" in (compare(ref, fewer) or "")


def run_script(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "experiments.runtime.run", *args],
                          capture_output=True, text=True, timeout=300, cwd=REPO)


def test_absurd_size_is_refused_up_front(tmp_path: Path) -> None:
    out = tmp_path / "r.csv"
    proc = run_script("--sizes", "10", str(10**7), "--impls", "trackfw", "filterpy_loop",
                      "--out", str(out), "--no-progress")
    assert proc.returncode == 2, proc.stderr
    assert "N=10000000" in proc.stderr
    assert "needs an estimated" in proc.stderr and "GB" in proc.stderr
    assert not out.exists()        # refused before any work, nothing written


def test_csv_has_one_row_per_impl_and_size(tmp_path: Path) -> None:
    out = tmp_path / "r.csv"
    md = tmp_path / "r.md"
    proc = run_script("--sizes", "5", "12", "--impls", "trackfw", "filterpy_loop", "--out",
                      str(out), "--markdown", str(md), "--budget-s", "0", "--min-reps", "1",
                      "--no-progress")
    assert proc.returncode == 0, proc.stderr
    with out.open() as fh:
        rows = list(csv.DictReader(fh))
    assert list(rows[0]) == ["impl", "n_objects", "us_per_cycle", "peak_mem_mb"]
    assert [(r["impl"], r["n_objects"]) for r in rows] == [
        ("trackfw", "5"), ("filterpy_loop", "5"), ("trackfw", "12"), ("filterpy_loop", "12")]
    assert all(float(r["us_per_cycle"]) > 0 and float(r["peak_mem_mb"]) > 0 for r in rows)
    assert "python experiments/runtime/run.py --sizes 5 12" in md.read_text()


@pytest.mark.parametrize("n", [10, 30])
def test_best_cycle_compiled_equals_numpy(n: int) -> None:
    """The benchmark's tracker=best cycle: compiled and numpy paths agree."""
    scene = scene_for(n, 0, "predicted")
    ref = run_impl("trackfw_best_numpy", scene, "predicted")
    got = run_impl("trackfw_best", scene, "predicted")
    assert compare(ref, got, atol=1e-9) is None
    assert ref.n_continuing > 0 and ref.key.size > ref.n_continuing
    assert compare(run_impl("trackfw_numpy", scene, "predicted"),
                   run_impl("trackfw", scene, "predicted"), atol=1e-9) is None


@pytest.mark.parametrize("name", ["trackfw_mht", "trackfw_mht_best", "trackfw_pmbm",
                                  "trackfw_gmphd"])
def test_deferred_cycle_starts_from_a_warm_state_and_leaves_it_unchanged(name: str) -> None:
    """The deferred-decision trackers' benchmark frame: the warm-up makes a track of every
    vehicle, and each timed frame starts from a copy of that state (so every repetition
    times the same frame)."""
    scene = scene_for(12, 0, "predicted")
    impl = IMPLEMENTATIONS[name](paper_settings("predicted"))
    warm = impl.warm_state(scene)    # type: ignore[attr-defined]
    assert warm.tracks.N == scene.N
    ids = warm.tracks.track_id.copy()
    first = impl.run(scene)
    second = impl.run(scene)
    assert compare(first, second, atol=0.0) is None
    assert np.array_equal(impl.warm_state(scene).tracks.track_id, ids)   # type: ignore[attr-defined]
    assert first.key.size > 0
    assert set(first.key.tolist()) & set(ids.tolist())   # the warmed tracks continue


def test_cold_table_has_every_measurement_and_refuses_bad_arguments(tmp_path: Path) -> None:
    """experiments/runtime/cold.py: one table per heap, a row per measured call with its
    three conditions' timings (no timing asserted); bad arguments exit 2 with one line."""
    out = tmp_path / "cold.md"
    done = subprocess.run([sys.executable, str(REPO / "experiments/runtime/cold.py"),
                           "--reps", "5", "--heap", "0", "100", "--evict-mb", "1", "--markdown",
                           str(out)],
                          capture_output=True, text=True, cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    text = out.read_text()
    assert text.count("## ") == 2 and "--heap 0 100" in text
    rows = [line for line in text.splitlines() if line.startswith("| ") and "warm" not in line]
    assert len(rows) == 2 * 6
    assert all(len(r.split("|")) == 9 for r in rows)
    assert "after 1 MB of other data were written" in text
    updates = [r for r in rows if r.startswith("| Tracker.update")]
    assert len(updates) == 2 * 2 and sum("general driver" in r for r in updates) == 2
    # the compiled call timed inside every Tracker.update (a number in each condition);
    # with numba absent or disabled there is none (the numpy path: "-")
    from trackfw.fast.jit import available
    assert all((" - " not in r) is available() for r in updates), updates
    bad = subprocess.run([sys.executable, str(REPO / "experiments/runtime/cold.py"),
                          "--reps", "1"], capture_output=True, text=True, cwd=tmp_path)
    assert bad.returncode == 2 and "--reps must be >= 5" in bad.stderr
    assert "Traceback" not in bad.stderr
    bad = subprocess.run([sys.executable, str(REPO / "experiments/runtime/cold.py"),
                          "--evict-mb", "0"], capture_output=True, text=True, cwd=tmp_path)
    assert bad.returncode == 2 and "--evict-mb" in bad.stderr and "0.0" in bad.stderr
    assert "Traceback" not in bad.stderr


def test_driver_slot_equals_trackfw_and_floors_return_the_table() -> None:
    """floor.py's slots: ``trackfw_driver`` (the compiled driver called directly with
    Tracker.update's arguments) computes trackfw's cycle; the two floors do no tracking:
    they hand back the input table, unchanged, as a copy."""
    from trackfw.fast.jit import available
    if not available():
        pytest.skip("numba absent or disabled: no compiled driver to call")
    scene = scene_for(50, 1, "predicted")
    assert compare(run_impl("trackfw", scene, "predicted"),
                   run_impl("trackfw_driver", scene, "predicted"), atol=0.0) is None
    from trackfw.fast.table import packed
    settings = paper_settings("predicted")
    for name in ("floor_call", "floor_api"):
        impl = IMPLEMENTATIONS[name](settings)
        for _ in range(2):     # the first call (dispatch) and one through the entry point
            state, frame = impl.prepare(scene)
            F_in, I_in = packed(state.tracks, 0)
            out = impl.cycle((state, frame))
            if name == "floor_call":
                F, I = out
                assert np.array_equal(F, F_in) and np.array_equal(I, I_in)
                assert not np.shares_memory(F, F_in)
            else:
                assert np.array_equal(out.tracks.x, state.tracks.x)
                assert np.array_equal(out.tracks.track_id, state.tracks.track_id)
                assert out.t == frame.t
                assert not np.shares_memory(packed(out.tracks, 0)[0], F_in)

def test_floor_table_has_every_slot_and_refuses_bad_arguments(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """experiments/runtime/floor.py: a row per slot with its two times, the neighbours'
    and the bars' columns, a row per round and slot (no timing asserted); bad arguments
    exit 2 with one line."""
    from trackfw.fast.jit import available
    script = str(REPO / "experiments/runtime/floor.py")
    if not available():
        done = subprocess.run([sys.executable, script, "--rounds", "1", "--budget-s", "0.01",
                               "--neighbours", "filterpy_loop"], capture_output=True,
                              text=True, cwd=tmp_path)
        assert done.returncode == 2 and "no compiled path" in done.stderr
        assert "Traceback" not in done.stderr
        return
    out = tmp_path / "floor.md"
    done = subprocess.run([sys.executable, script, "--rounds", "2", "--budget-s", "0.01",
                           "--neighbours", "filterpy_loop", "--markdown", str(out),
                           "--no-progress"], capture_output=True, text=True, cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    text = out.read_text()
    assert "--rounds 2 --budget-s 0.01 --neighbours filterpy_loop" in text
    summary = [line for line in text.splitlines() if line.startswith("| ")
               and line.split("|")[1].strip() in ("trackfw", "trackfw_driver", "floor_api",
                                                   "floor_call")]
    assert [line.split("|")[1].strip() for line in summary] == [
        "trackfw", "trackfw_driver", "floor_api", "floor_call"]
    # slot, two times, filterpy's time, its ratio and its bar's time
    assert all(len(line.split("|")) == 8 for line in summary)
    assert "filterpy_loop / 50 us" in text
    per_round = [line for line in text.splitlines() if line.startswith("| 1 |")
                 or line.startswith("| 2 |")]
    assert len(per_round) == 2 * 4
    # the refusals, in process (each a subprocess would import trackfw again): a
    # neighbour's library missing (Stone Soup, the bench extra) and bad arguments
    from experiments.runtime import floor
    with pytest.MonkeyPatch.context() as mp:
        mp.setitem(sys.modules, "stonesoup", None)   # import stonesoup: ImportError
        assert floor.main(["--rounds", "1", "--budget-s", "0.01", "--neighbours",
                           "stonesoup"]) == 2
    assert "pip install -e '.[bench]'" in capsys.readouterr().err
    for argv, field in ((["--rounds", "0"], "--rounds"),
                        (["--neighbours", "trackfw"], "trackfw"),
                        (["--budget-s", "-1"], "-1.0")):
        with pytest.raises(SystemExit) as refused:
            floor.main(argv)
        assert refused.value.code == 2
        assert field in capsys.readouterr().err


def test_profile_names_numba_symbols_and_refuses_without_its_tools(
        capsys: pytest.CaptureFixture[str]) -> None:
    """experiments/runtime/perf_profile.py: a numba symbol reads as the kernel's Python name
    (wrappers said so, other symbols kept); without perf or nm, or with bad arguments,
    it exits 2 with one line (perf itself is not run here)."""
    from experiments.runtime import perf_profile as profile

    kernel = ("_ZN7trackfw4fast6stages16imm_predict_rowsB4v141B48c8tJTIeFIjxB2IKSgI4CrvSC"
              "Kg1MMYiAhicRsBpNAA_3d_3dE5ArrayIxLi1E1C8readonly7alignedE")
    assert profile.python_name(kernel) == "trackfw.fast.stages.imm_predict_rows"
    assert profile.python_name("_ZN7cpython7trackfw4fast6frames10run_framesB2v1B52c8tJT") \
        == "trackfw.fast.frames.run_frames (Python wrapper)"
    assert profile.python_name("cfunc._ZN7trackfw4fast6frames10run_framesB2v1B5") \
        == "cfunc trackfw.fast.frames.run_frames"
    assert profile.python_name("_ZN5numba4misc9mergesort19make_mergesort_impl12_3clocals_3e"
                               "18argmergesort_innerB4v182") \
        == "numba.misc.mergesort.make_mergesort_impl.<locals>.argmergesort_inner"
    assert profile.python_name("hypot@@GLIBC_2.35") == "hypot@@GLIBC_2.35"
    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(profile.shutil, "which", lambda tool: None if tool == "perf" else tool)
        assert profile.main(["--seconds", "1"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "perf not found on PATH" in err
    for argv, field in ((["--seconds", "0"], "--seconds"), (["--top", "0"], "--top"),
                        (["--scenario", "city"], "city"), (["--tracker", "nope"], "nope")):
        with pytest.raises(SystemExit) as refused:
            profile.main(argv)
        assert refused.value.code == 2
        assert field in capsys.readouterr().err
