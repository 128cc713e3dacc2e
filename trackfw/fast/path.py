"""The compiled path of one frame: the packed table in, one driver call, views out."""

from __future__ import annotations

import threading

import numpy as np

from trackfw.fast.cycle import run_cycle
from trackfw.fast.table import packed, unpack
from trackfw.tracks import TrackTable

_WORK = threading.local()


def _workspaces() -> list[np.ndarray]:
    """This thread's reusable workspaces (float64, int64), grown on demand."""
    ws = getattr(_WORK, "arrays", None)
    if ws is None:
        ws = _WORK.arrays = [np.empty(1 << 14), np.empty(1 << 12, np.int64)]
    return ws  # type: ignore[no-any-return]


def compiled_update(ci: np.ndarray, cf: np.ndarray, r: int, tracks: TrackTable,
                    z: np.ndarray, dt: float, t: float, speed_mps: float, yaw_rate_rps: float,
                    fov_deg: tuple[float, float], max_range_m: float) -> TrackTable:
    """The track table after one frame, by :func:`~trackfw.fast.cycle.run_cycle`
    (``ci``, ``cf`` from :func:`~trackfw.fast.spec.assemble`; ``r`` models)."""
    F, I = packed(tracks, r)
    if not (z.flags.c_contiguous and z.flags.writeable):   # one compiled signature
        z = np.array(z, dtype=np.float64)
    ws = _workspaces()
    Fo, Io, next_id, need_f, need_i = run_cycle(
        ci, cf, F, I, z, dt, t, speed_mps, yaw_rate_rps, fov_deg[0], fov_deg[1],
        max_range_m, tracks.next_id, ws[0], ws[1])
    if need_f > ws[0].shape[0]:
        ws[0] = np.empty(2 * need_f)
    if need_i > ws[1].shape[0]:
        ws[1] = np.empty(2 * need_i, np.int64)
    return unpack(Fo, Io, tracks.n, r, next_id, tracks.mode_prob_birth)
