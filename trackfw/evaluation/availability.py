"""Availability of a source where a healthy sensor sees the target.

The score of the fault experiments (experiments/reliability/run.py, tests/test_faults.py):
a fault that blinds one sensor should cost the fused track nothing while the other
sensor still sees the target, so the frames that count are those in which a healthy
sensor's last frame found it.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import pandas as pd

__all__ = ["availability_when_seen"]


def availability_when_seen(per_frame: pd.DataFrame, healthy: Sequence[str],
                           t0: float = -np.inf, t1: float = np.inf,
                           source: str = "fusion") -> tuple[int, int]:
    """Availability of ``source`` in the frames in which a healthy sensor sees the target.

    A frame of ``source`` at time ``t`` in ``[t0, t1]`` counts when, for at least one
    sensor of ``healthy``, that sensor's last frame at or before ``t`` found the target
    (its raw nearest non-static match, :func:`trackfw.evaluation.evaluate_sensors`).
    Runs (column ``run``) and targets (``target_id``) are matched separately.

    Parameters
    ----------
    per_frame : DataFrame
        Per-frame evaluation of the raw sensors and of ``source``
        (:attr:`trackfw.pipeline.RunResult.per_frame`): ``source, t, found``, and
        ``run``, ``target_id`` when there are several.
    healthy : sequence of str
        The raw sensors taken as the reference (the ones the fault leaves intact).
    t0, t1 : float
        Time interval of the frames of ``source`` that count, s (closed).
    source : str, default "fusion"
        The source scored.

    Returns
    -------
    n_frames : int
        Frames of ``source`` in the interval in which a healthy sensor sees the target.
    n_found : int
        Of those, frames in which ``source`` found the target.
    """
    keys = [c for c in ("run", "target_id") if c in per_frame.columns]
    groups = per_frame.groupby(keys, sort=False) if keys else [((), per_frame)]
    n_frames = n_found = 0
    for _, g in groups:
        src = g[g["source"].astype(str) == source]
        t = src["t"].to_numpy(dtype=np.float64)
        inside = (t >= t0) & (t <= t1)
        seen = np.zeros(t.size, dtype=bool)
        for name in healthy:
            h = g[g["source"].astype(str) == name].sort_values("t", kind="stable")
            ht = h["t"].to_numpy(dtype=np.float64)
            hf = h["found"].to_numpy(dtype=bool)
            if ht.size == 0:
                continue
            k = np.searchsorted(ht, t, side="right") - 1
            seen |= (k >= 0) & hf[np.clip(k, 0, None)]
        mask = inside & seen
        n_frames += int(mask.sum())
        n_found += int((mask & src["found"].to_numpy(dtype=bool)).sum())
    return n_frames, n_found
