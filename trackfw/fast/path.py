"""The compiled path of one frame: the packed table in, one driver call, views out."""

from __future__ import annotations

import logging
import os
import threading
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from trackfw.fast.cycle import run_cycle
from trackfw.fast.frames import run_frames, run_reference_frames
from trackfw.fast.jit import cached, compile_lock, entry_point
from trackfw.fast.reference import run_reference_cycle
from trackfw.fast.spec import Assembly
from trackfw.fast.table import packed, unpack
from trackfw.frames import SensorFrame
from trackfw.tracks import TrackTable

log = logging.getLogger(__name__)

_WORK = threading.local()
#: run_frames' output buffers are kept for the next chunk up to this size (a tracker=best
#: highway chunk needs 15 MB; a 512-frame chunk of a 10 000-object scene, about 0.9 GB, is not kept)
_KEEP_REPORTED_BYTES = 64 << 20

#: the drivers this process has called once (compiled or loaded from the cache): their
#: first call runs under :func:`~trackfw.fast.jit.compile_lock`
_READY: set[Any] = set()


def _call(driver: Any, args: tuple[Any, ...]) -> Any:
    """``driver(*args)``, its first call in this process under the compile lock of its
    family (the reference combination's drivers, or the general ones)."""
    if driver in _READY:
        return driver(*args)
    reference = driver is run_reference_cycle or driver is run_reference_frames
    with compile_lock("reference" if reference else "general"):
        out = driver(*args)
    _READY.add(driver)
    return out


#: each cycle driver's machine code for the argument types compiled_update passes (the
#: overload its first call chose), by its entry point (trackfw.fast.jit.entry_point): a
#: call through it skips numba's dispatch (the type of each of the 15 arguments and the
#: lookup of the overload), some 1-4 us of a cycle warm and more after numpy-heavy code
#: has left the caches cold (experiments/runtime/analysis.md). A driver's entry is None
#: for good when there is none (numba absent or disabled, TRACKFW_NUMBA_INTERNALS=0):
#: every call then dispatches.
_ENTRIES: dict[Any, Any] = {}


def _call_cycle(driver: Any, args: tuple[Any, ...]) -> Any:
    """``driver(*args)`` for compiled_update (``run_cycle`` or ``run_reference_cycle``),
    through its entry point once its first call has chosen the overload."""
    entry = _ENTRIES.get(driver, _call_cycle)
    if entry is not _call_cycle:
        return driver(*args) if entry is None else entry(*args)
    # the overload of float times and odometry and an int next id: every later call's
    # arguments convert to it exactly (an int given to a float64 parameter; a float
    # time given to the int64 parameter of a first call with int times would not)
    args = args[:5] + tuple(float(a) for a in args[5:12]) + (int(args[12]),) + args[13:]
    out = _call(driver, args)
    _ENTRIES[driver] = entry_point(driver, args)
    return out


#: ``TRACKFW_DRIVER_LOG=FILE``: every driver call appends the test running (pytest's
#: ``PYTEST_CURRENT_TEST``, which the command-line runs a test starts inherit) and the
#: driver's name to FILE, a line each: tests/driver_use.py's measurement of which tests
#: reach which driver family, by which tests/conftest.py orders the suite. Unset (the
#: default), the calls are not wrapped.
_DRIVER_LOG = os.environ.get("TRACKFW_DRIVER_LOG")


def _logged(call: Any) -> Any:
    """``call`` (``_call`` or ``_call_cycle``), each call logged to ``_DRIVER_LOG``."""
    def logged(driver: Any, args: tuple[Any, ...]) -> Any:
        with open(str(_DRIVER_LOG), "a") as log_file:
            log_file.write(f"{os.environ.get('PYTEST_CURRENT_TEST', '-')}\t"
                           f"{getattr(driver, '__name__', driver)}\n")
        return call(driver, args)
    return logged


if _DRIVER_LOG:
    _call, _call_cycle = _logged(_call), _logged(_call_cycle)


def _workspaces(name: str = "arrays", floats: int = 1 << 14,
                ints: int = 1 << 12) -> list[np.ndarray]:
    """This thread's reusable buffers ``name`` (float64, int64), grown on demand by their
    users: the cycle's workspaces, and ``"reported"``, run_frames' output rows."""
    ws = getattr(_WORK, name, None)
    if ws is None:
        ws = [np.empty(floats), np.empty(ints, np.int64)]
        setattr(_WORK, name, ws)
    return ws  # type: ignore[no-any-return]


def compiled_update(compiled: Assembly, tracks: TrackTable, frame: SensorFrame,
                    dt: float) -> tuple[TrackTable, np.ndarray]:
    """The track table after ``frame`` (``dt`` after the last one) and the NIS of its
    updates, by :func:`~trackfw.fast.cycle.run_cycle` with the configuration
    ``compiled`` (:func:`~trackfw.fast.spec.assemble`)."""
    r = compiled.r
    F, I = packed(tracks, r)
    if not (F.flags.c_contiguous and I.flags.c_contiguous):   # one compiled signature
        F, I = np.ascontiguousarray(F), np.ascontiguousarray(I)   # (the entry point's)
    z = frame.z    # float64, (M, m): SensorFrame's
    flags = z.flags
    if not (flags.c_contiguous and flags.writeable):
        z = np.array(z, dtype=np.float64)
    # the reference combination's own driver while its pairs are dense
    driver = (run_reference_cycle if F.shape[0] * z.shape[0] <= compiled.reference_pairs
              else run_cycle)
    ws = getattr(_WORK, "arrays", None) or _workspaces()
    fov = frame.fov_deg
    args = (compiled.ci, compiled.cf, F, I, z, dt, frame.t, frame.speed_mps,
            frame.yaw_rate_rps, fov[0], fov[1], frame.max_range_m, tracks.next_id, ws[0], ws[1])
    Fo, Io, next_id, need_f, need_i, nis = _call_cycle(driver, args)
    if need_f > ws[0].shape[0]:
        ws[0] = np.empty(2 * need_f)
    if need_i > ws[1].shape[0]:
        ws[1] = np.empty(2 * need_i, np.int64)
    return unpack(Fo, Io, tracks.n, r, next_id, tracks.mode_prob_birth), nis


def _given(vector: np.ndarray | None) -> np.ndarray:
    """A compiled configuration's vector (present: the caller took the compiled path)."""
    assert vector is not None
    return vector


@dataclass(frozen=True)
class FramesResult:
    """What :func:`compiled_frames` returns: the reported part of every frame's table
    (``PackedTrackTable.concatenate(modes=False)``: no per-model means and covariances)
    and its rows per frame, the NIS of every frame (``TrackerState.nis``, concatenated)
    and their number per frame, and the whole table after the last frame."""

    reported: TrackTable
    counts: np.ndarray
    nis: np.ndarray
    nis_counts: np.ndarray
    tracks: TrackTable


def frames_driver(assemblies: Sequence[Assembly]) -> str:
    """The many-frame driver :func:`compiled_frames` starts a chunk of these lanes with:
    ``"run_reference_frames"`` when every lane is the reference combination's (it
    leaves the frames from the first past the pair limit to ``run_frames``), else
    ``"run_frames"``."""
    reference = all(a.reference_pairs >= 0 for a in assemblies)
    return "run_reference_frames" if reference else "run_frames"


def compiled_frames(assemblies: Sequence[Assembly], lane: np.ndarray, tracks: TrackTable,
                    frames: Sequence[SensorFrame], t_prev: float | None) -> FramesResult:
    """The tracks after each of ``frames`` (frame ``k`` of the configuration
    ``assemblies[lane[k]]``, all of one tracker; the last frame before them at
    ``t_prev``, None for none), by one call of
    :func:`~trackfw.fast.frames.run_reference_frames` when every lane is the reference
    combination's (and one of :func:`~trackfw.fast.frames.run_frames` for the frames
    from the first past its pair limit), else of ``run_frames``: the same tables bit for
    bit as :func:`compiled_update` frame by frame, without a Python call per frame.
    Frames must be in time order (the caller checks).

    The result's ``reported`` table is a view of this thread's output buffers: read it
    before the next call in the thread (``run_tracker`` reports each chunk at once);
    ``tracks`` and the NIS are the caller's."""
    r = assemblies[0].r
    ci_all = np.stack([_given(a.ci) for a in assemblies])   # read only: as Tracker.update's
    cf_all = np.stack([_given(a.cf) for a in assemblies])
    ci_all.flags.writeable = cf_all.flags.writeable = False
    reference_pairs = np.array([a.reference_pairs for a in assemblies], np.int64)
    F, I = packed(tracks, r)
    K = len(frames)
    zrows = np.fromiter((f.z.shape[0] for f in frames), np.int64, K)
    sizes = np.fromiter((f.z.size for f in frames), np.int64, K)
    zstart = np.zeros(K, np.int64)
    np.cumsum(sizes[:-1], out=zstart[1:])
    zflat = (np.concatenate([f.z.ravel() for f in frames]).astype(np.float64, copy=False)
             if K else np.zeros(0))
    frame = np.empty((K, 7))
    frame[:, 1] = [f.t for f in frames]
    frame[0, 0] = 0.0 if t_prev is None else frame[0, 1] - t_prev
    frame[1:, 0] = frame[1:, 1] - frame[:-1, 1]
    frame[:, 2] = [f.speed_mps for f in frames]
    frame[:, 3] = [f.yaw_rate_rps for f in frames]
    frame[:, 4:6] = [f.fov_deg for f in frames]
    frame[:, 6] = [f.max_range_m for f in frames]
    ws = _workspaces()
    out = _workspaces("reported", 0, 0)
    lane = np.ascontiguousarray(lane, np.int64)
    done = 0
    if frames_driver(assemblies) == "run_reference_frames":
        (F_rep, I_rep, counts, nis, nis_counts, F, I, next_id, ws[0], ws[1], out[0],
         out[1], done) = _call(run_reference_frames, (
             ci_all, cf_all, reference_pairs, lane, F, I, zflat, zstart, zrows, frame,
             tracks.next_id, ws[0], ws[1], out[0], out[1]))
        if done < K and run_frames not in _READY and not cached("run_frames"):
            log.info("a frame of %d tracks and %d detections is past the reference "
                     "driver's pair limit (%d): compiling the general cycle for it, a few "
                     "minutes on its first use on this machine (numba caches it)",
                     F.shape[0], zrows[done], reference_pairs[lane[done]])
    else:
        next_id = tracks.next_id
    if done < K:    # run_cycle from frame `done` on (the same tables bit for bit); after
        # reference frames, into buffers of its own (F_rep is a view of out)
        fbuf, ibuf = (out[0], out[1]) if done == 0 else (np.empty(0), np.empty(0, np.int64))
        (F_more, I_more, counts_more, nis_more, nis_counts_more, F, I, next_id, ws[0],
         ws[1], fbuf, ibuf) = _call(run_frames, (
             ci_all, cf_all, lane[done:], F, I, zflat, zstart[done:], zrows[done:],
             frame[done:], next_id, ws[0], ws[1], fbuf, ibuf))
        if done == 0:
            out[0], out[1] = fbuf, ibuf
            F_rep, I_rep, counts, nis, nis_counts = (F_more, I_more, counts_more, nis_more,
                                                     nis_counts_more)
        else:
            F_rep, I_rep = np.concatenate([F_rep, F_more]), np.concatenate([I_rep, I_more])
            counts = np.concatenate([counts, counts_more])
            nis = np.concatenate([nis, nis_more])
            nis_counts = np.concatenate([nis_counts, nis_counts_more])
    if out[0].nbytes + out[1].nbytes > _KEEP_REPORTED_BYTES:   # not held for the thread's life
        out[0], out[1] = np.empty(0), np.empty(0, np.int64)    # (F_rep keeps it until read)
    n = tracks.n
    return FramesResult(
        unpack(F_rep, I_rep, n, r, next_id, tracks.mode_prob_birth, modes=False),
        counts, nis, nis_counts, unpack(F, I, n, r, next_id, tracks.mode_prob_birth))
