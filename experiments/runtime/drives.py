"""Whole simulated drives through the reference tracker: time against drive duration,
and a one-hour drive in six-minute windows (per-frame time and memory must stay flat).

Used by run.py (``--drives``); on its own: ``python experiments/runtime/drives.py``.
"""

from __future__ import annotations

import gc
import resource
import time
import tracemalloc

import numpy as np
import pandas as pd

import trackfw
from trackfw.pipeline import run_tracker
from trackfw.recording import iter_frames
from trackfw.simulate import load_scenario, simulate


def _tracker() -> trackfw.Tracker:
    return trackfw.build_tracker(trackfw.CONF_DIR + "/tracker/paper.yaml")


def drive_times(seed: int = 0) -> pd.DataFrame:
    """One row per drive of the highway and bend scenarios (7 each): duration, frames,
    tracking time (frames already in memory), x real time."""
    rows = []
    tracker = _tracker()
    for scenario in ("highway", "bend"):
        for rec in simulate(load_scenario(scenario), seed):
            frames = list(iter_frames(rec))
            gc.collect()
            t0 = time.perf_counter()
            run_tracker(tracker, frames)
            wall = time.perf_counter() - t0
            rows.append({"scenario": scenario, "drive": rec.name,
                         "duration_s": rec.duration_s, "frames": len(frames),
                         "tracking_s": wall, "x_real_time": rec.duration_s / wall,
                         "us_per_frame": 1e6 * wall / len(frames)})
    return pd.DataFrame(rows)


def hour_drive(seed: int = 0, window_s: float = 360.0) -> pd.DataFrame:
    """A one-hour highway drive tracked frame by frame, in windows of ``window_s``:
    median us per frame, tracks alive, and Python heap in use (tracemalloc) and the
    process's max RSS at the end of each window."""
    rec = simulate(load_scenario("highway", {"repetitions": 1, "duration_s": 3600.0}), seed)[0]
    frames = list(iter_frames(rec))
    tracker = _tracker()
    state = tracker.initial_state()
    t_start = frames[0].t
    rows, times = [], []
    window = 0
    tracemalloc.start()
    for frame in frames:
        t0 = time.perf_counter()
        state = tracker.update(state, frame)
        times.append(time.perf_counter() - t0)
        if frame.t - t_start >= (window + 1) * window_s:
            current, _ = tracemalloc.get_traced_memory()
            rows.append({"window": window, "t_end_s": frame.t - t_start,
                         "frames": len(times), "median_us_per_frame": 1e6 * np.median(times),
                         "p99_us_per_frame": 1e6 * np.quantile(times, 0.99),
                         "tracks": state.tracks.N, "heap_mb": current / 1e6,
                         "max_rss_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
                         / 1e3})
            times = []
            window += 1
    tracemalloc.stop()
    return pd.DataFrame(rows)


if __name__ == "__main__":
    with pd.option_context("display.width", 160):
        print(drive_times().to_string(index=False))
        print(hour_drive().to_string(index=False))
