"""The compiled path of one frame: the packed table in, one driver call, views out."""

from __future__ import annotations

import threading

import numpy as np

from trackfw.fast.cycle import run_cycle
from trackfw.fast.spec import Assembly
from trackfw.fast.table import packed, unpack
from trackfw.frames import SensorFrame
from trackfw.tracks import TrackTable

_WORK = threading.local()


def _workspaces() -> list[np.ndarray]:
    """This thread's reusable workspaces (float64, int64), grown on demand."""
    ws = getattr(_WORK, "arrays", None)
    if ws is None:
        ws = _WORK.arrays = [np.empty(1 << 14), np.empty(1 << 12, np.int64)]
    return ws  # type: ignore[no-any-return]


def compiled_update(compiled: Assembly, tracks: TrackTable, frame: SensorFrame,
                    dt: float) -> tuple[TrackTable, np.ndarray]:
    """The track table after ``frame`` (``dt`` after the last one) and the NIS of its
    updates, by :func:`~trackfw.fast.cycle.run_cycle` with the configuration
    ``compiled`` (:func:`~trackfw.fast.spec.assemble`)."""
    r = compiled.r
    F, I = packed(tracks, r)
    z = frame.z
    flags = z.flags
    if not (flags.c_contiguous and flags.writeable):   # one compiled signature
        z = np.array(z, dtype=np.float64)
    ws = getattr(_WORK, "arrays", None) or _workspaces()
    fov = frame.fov_deg
    Fo, Io, next_id, need_f, need_i, nis = run_cycle(
        compiled.ci, compiled.cf, F, I, z, dt, frame.t, frame.speed_mps,
        frame.yaw_rate_rps, fov[0], fov[1], frame.max_range_m, tracks.next_id, ws[0], ws[1])
    if need_f > ws[0].shape[0]:
        ws[0] = np.empty(2 * need_f)
    if need_i > ws[1].shape[0]:
        ws[1] = np.empty(2 * need_i, np.int64)
    return unpack(Fo, Io, tracks.n, r, next_id, tracks.mode_prob_birth), nis
