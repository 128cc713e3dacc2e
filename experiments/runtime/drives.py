"""Whole simulated drives through ``tracker=paper`` and ``tracker=best``: time against
drive duration, and a one-hour drive in six-minute windows (per-frame time and memory
must stay flat); the compiled path's cold compilation and cached start.

Used by run.py (``--drives``); on its own: ``python experiments/runtime/drives.py``.
"""

from __future__ import annotations

import sys as _sys
from pathlib import Path as _Path

if __package__ in (None, ""):     # run as a file: the repository's experiments package
    _sys.path.insert(0, str(_Path(__file__).resolve().parents[2]))

import gc
import resource
import time
import tracemalloc

import numpy as np
import pandas as pd

import trackfw
from trackfw.pipeline import run_tracker, tracker_paths
from trackfw.recording import iter_frames
from trackfw.simulate import load_scenario, simulate

#: the trackers whose drives have the radar report range, azimuth and range rate
#: (``scenario.sensors.radar.polar=true``, the same seed)
POLAR_TRACKERS = ("polar_radar", "polar_radar_numpy")


def _tracker(name: str = "paper") -> trackfw.Tracker:
    """``tracker=NAME`` as trackfw-run composes it (every sensor); ``NAME_numpy``: the
    same on the numpy path (``Tracker(path="numpy")``)."""
    from trackfw.cli.compose import tracker_node

    base = name.removesuffix("_numpy")
    tracker = trackfw.build_tracker(tracker_node([f"tracker={base}"]))
    return tracker.model_copy(update={"path": "numpy"}) if base != name else tracker


def drive_times(seed: int = 0, trackers: tuple[str, ...] = ("paper", "best_white", "best",
                                                            *POLAR_TRACKERS),
                repeats: int = 3) -> pd.DataFrame:
    """One row per tracker and drive of the highway and bend scenarios (7 each):
    duration, frames, tracking time (frames already in memory), x real time, path. Each
    drive is tracked ``repeats`` times by each tracker, the trackers in turn (interleaved;
    the first of each turn rotating), and ``tracking_s`` is the median of its repeats
    (``tracking_s_min`` and ``tracking_s_max`` their range): a drive of tracker=best
    takes some 0.2 s, in which the machine's other load moves a single timing by tens of
    per cent. The trackers of ``POLAR_TRACKERS`` track the same drive with a polar
    radar."""
    rows = []
    built = {name: _tracker(name) for name in trackers}
    names = list(built)
    for scenario in ("highway", "bend"):
        polar = ([list(iter_frames(r)) for r in simulate(
            load_scenario(scenario, {"sensors.radar.polar": True}), seed)]
            if set(names) & set(POLAR_TRACKERS) else [])
        for k, rec in enumerate(simulate(load_scenario(scenario), seed)):
            cartesian = list(iter_frames(rec))
            frames_of = {name: polar[k] if name in POLAR_TRACKERS else cartesian
                         for name in names}
            walls: dict[str, list[float]] = {name: [] for name in names}
            for name, tracker in built.items():
                run_tracker(tracker, frames_of[name][:50])   # first use: load the compiled cycle
            for turn in range(repeats):
                for name in names[turn % len(names):] + names[:turn % len(names)]:
                    gc.collect()
                    t0 = time.perf_counter()
                    run_tracker(built[name], frames_of[name])
                    walls[name].append(time.perf_counter() - t0)
            for name, tracker in built.items():
                frames = frames_of[name]
                wall = float(np.median(walls[name]))
                rows.append({"tracker": name, "scenario": scenario, "drive": rec.name,
                             "duration_s": rec.duration_s, "frames": len(frames),
                             "tracking_s": wall, "tracking_s_min": min(walls[name]),
                             "tracking_s_max": max(walls[name]),
                             "x_real_time": rec.duration_s / wall,
                             "us_per_frame": 1e6 * wall / len(frames),
                             "path": tracker_paths(tracker, frames)})
    return pd.DataFrame(rows)


def hour_drive(seed: int = 0, window_s: float = 360.0) -> pd.DataFrame:
    """A one-hour highway drive tracked frame by frame, in windows of ``window_s``:
    median us per frame, tracks alive, and Python heap in use (tracemalloc, started
    after the compiled cycle was loaded) and the process's max RSS at the end of each
    window."""
    rec = simulate(load_scenario("highway", {"repetitions": 1, "duration_s": 3600.0}), seed)[0]
    frames = list(iter_frames(rec))
    tracker = _tracker()
    for frame in frames[:50]:   # load the compiled cycle before the heap is traced
        tracker.update(tracker.initial_state(), frame)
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


#: the KITTI configurations timed (those of experiments/kitti: the paper's lidar noise on
#: x and y for the position-only lidar)
KITTI_CONFIGS = {"paper": ["tracker=paper", "tracker.sensors.lidar.measurement_noise_var="
                           "[0.8277,0.2111]"],
                 "best": ["tracker=best", "tracker.sensors.lidar.measurement_noise_var="
                          "[0.8277,0.2111]"]}


def kitti_fps(root: str) -> pd.DataFrame:
    """Frames per second of ``run_tracker`` on every KITTI tracking sequence of ``root``
    (``label_02/NNNN.txt`` and ``poses/NNNN.txt``; the cars, a simulated position-only
    lidar as in experiments/kitti, converted in memory, frames in memory): one row per
    configuration of :data:`KITTI_CONFIGS` and sequence, the configurations in turn."""
    from pathlib import Path

    from trackfw.cli.compose import tracker_node
    from trackfw.convert.kitti import kitti_recording
    from trackfw.pipeline import fit_sensor_models

    base = Path(root)
    built = {name: trackfw.build_tracker(tracker_node(over))
             for name, over in KITTI_CONFIGS.items()}
    rows = []
    for labels in sorted((base / "label_02").glob("*.txt")):
        seq = labels.stem
        rec = kitti_recording(labels, poses=base / "poses" / f"{seq}.txt", simulate="lidar",
                              seed=int(seq))
        frames = list(iter_frames(rec))
        for name, tracker in built.items():
            fitted = fit_sensor_models(tracker, rec)
            run_tracker(fitted, frames[:20])   # first use: load the compiled cycle
            gc.collect()
            t0 = time.perf_counter()
            run_tracker(fitted, frames)
            wall = time.perf_counter() - t0
            rows.append({"tracker": name, "sequence": seq, "frames": len(frames),
                         "tracking_s": wall, "fps": len(frames) / wall,
                         "path": tracker_paths(fitted, frames)})
    return pd.DataFrame(rows)


_START = """
import time
t0 = time.perf_counter()
import numpy as np, trackfw
from trackfw.cli.compose import tracker_node
t = trackfw.build_tracker(tracker_node(["tracker={name}"]))   # as trackfw-run composes it
f = trackfw.SensorFrame(t=0.0, sensor="lidar", frame=0, z=np.ones((2, 4)),
                        measures=("x", "y", "vx", "vy"), object_id=np.full(2, -1),
                        speed_mps=1.0, yaw_rate_rps=0.0)
s = t.update(t.initial_state(), f)
t1 = time.perf_counter()
t.update(s, f)
t2 = time.perf_counter()
from trackfw.pipeline import run_tracker
run_tracker(t, [f])
print(t1 - t0, t2 - t1, time.perf_counter() - t2)
"""


def start_up_times(trackers: tuple[str, ...] = ("paper", "best")) -> dict[str, float]:
    """Seconds from a fresh interpreter to the first compiled frame done: with an empty
    numba cache (cold compilation of the cycle) and again with the cache it left
    (``NUMBA_CACHE_DIR`` a temporary directory, one per tracker), the second frame's
    time, and the first ``run_tracker`` call's after them (its many-frame driver,
    ``run_reference_frames`` for tracker=paper and ``run_frames`` for the others,
    compiled or loaded on first use). Keys ``{label}_...`` for tracker=paper and
    ``{tracker}_{label}_...`` for the others (``label``: cold, cached). The tracker is
    composed as ``trackfw-run tracker=NAME`` composes it."""
    import os
    import subprocess
    import sys
    import tempfile

    out: dict[str, float] = {}
    for name in trackers:
        prefix = "" if name == "paper" else f"{name}_"
        with tempfile.TemporaryDirectory() as cache:
            env = dict(os.environ, NUMBA_CACHE_DIR=cache)
            for label in ("cold", "cached"):
                proc = subprocess.run([sys.executable, "-c", _START.format(name=name)],
                                      capture_output=True, text=True, env=env, check=True)
                first, second, chunk = proc.stdout.split()
                out[f"{prefix}{label}_start_s"] = float(first)
                out[f"{prefix}{label}_second_frame_s"] = float(second)
                out[f"{prefix}{label}_first_run_tracker_s"] = float(chunk)
    return out


if __name__ == "__main__":
    from experiments.tables import no_arguments
    no_arguments(__doc__)
    with pd.option_context("display.width", 160):
        print(drive_times().to_string(index=False))
        print(hour_drive().to_string(index=False))
