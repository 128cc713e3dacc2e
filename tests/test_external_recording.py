"""``trackfw-run data.path=DIR`` scores a recording written by another program.

The recording here is written with the standard library only (``csv``, ``random``,
``recording.yaml`` as text), following docs/recording.md and nothing
of trackfw's writer: sensor names other than ``lidar``/``radar`` (the tracker finds
their models by kind), an RTK antenna away from the ego reference point, a target
whose reported point is behind its antenna, a Unix-time epoch, frame counters that do
not start at 0, empty ``object_id`` cells, extra columns and extra metadata keys.

The drive is exact geometry: the ego drives straight at 20 m/s on a heading of
0.4 rad; the target is 30 m ahead in the left lane (3.5 m) at 18 m/s. The sensors add
Gaussian noise of known standard deviation, so each raw sensor's MSE is close to its
variance and the fused track must be as good.
"""

from __future__ import annotations

import csv
import math
import os
import random
import subprocess
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import pandas as pd
import pytest
from scipy.stats import chi2

TRACKFW_RUN = str(Path(sys.executable).with_name("trackfw-run"))

T0 = 1_700_000_000.0          # Unix time: any epoch is allowed
DURATION_MS = 4000
HEADING = 0.4                 # rad, ego and target, straight road
EGO_SPEED, TARGET_SPEED = 20.0, 18.0
GAP_M, LANE_M = 30.0, 3.5     # target ahead and to the left (ego frame, y left)
ANTENNA = (1.5, 0.3)          # ego RTK antenna in the ego frame
REFERENCE = (-2.0, 0.0)       # target: reported point from its antenna, body frame
#: sensor: (kind, rate in Hz, first frame counter, position std m, velocity std m/s)
SENSORS = {"roof_lidar": ("lidar", 20, 500, 0.2, 0.3),
           "front_radar": ("radar", 10, 70000, 0.4, 0.15)}
RADAR_EMPTY_EVERY = 5         # every 5th radar frame holds no object


def _rot(psi: float, u: tuple[float, float]) -> tuple[float, float]:
    c, s = math.cos(psi), math.sin(psi)
    return c * u[0] - s * u[1], s * u[0] + c * u[1]


def _ego_ref(tau: float) -> tuple[float, float]:
    """World position of the ego reference point at ``tau`` s into the drive."""
    return (100.0 + EGO_SPEED * tau * math.cos(HEADING),
            -50.0 + EGO_SPEED * tau * math.sin(HEADING))


def _truth(tau: float) -> tuple[float, float, float, float]:
    """Ego-frame x, y, vx, vy (relative_rate) of the target's reported point."""
    return GAP_M - (EGO_SPEED - TARGET_SPEED) * tau, LANE_M, TARGET_SPEED - EGO_SPEED, 0.0


def _write(path: Path, header: list[str], rows: Sequence[Sequence[object]]) -> None:
    with path.open("w", newline="") as f:
        w = csv.writer(f)
        w.writerow(header)
        w.writerows(rows)


def write_external_recording(root: Path, name: str, seed: int) -> Path:
    """Write one recording with the standard library only; return its directory."""
    rng = random.Random(seed)
    root.mkdir(parents=True)
    u = (math.cos(HEADING), math.sin(HEADING))
    ex, ey = _rot(HEADING, ANTENNA)

    ego, target = [], []
    for ms in range(0, DURATION_MS + 1, 10):            # RTK at 100 Hz
        tau, t = ms / 1000.0, T0 + ms / 1000.0
        px, py = _ego_ref(tau)
        ego.append([t, px + ex, py + ey, EGO_SPEED * u[0], EGO_SPEED * u[1], HEADING, 4])
        x, y, _, _ = _truth(tau)
        wx, wy = _rot(HEADING, (x, y))
        bx, by = _rot(HEADING, REFERENCE)
        target.append([t, 0, px + wx - bx, py + wy - by, TARGET_SPEED * u[0],
                       TARGET_SPEED * u[1], HEADING, 12])
    _write(root / "ego_rtk.csv", ["t", "east", "north", "v_east", "v_north", "heading",
                                  "fix_quality"], ego)
    _write(root / "target_rtk.csv", ["t", "target_id", "east", "north", "v_east", "v_north",
                                     "heading", "satellites"], target)
    _write(root / "odometry.csv", ["t", "speed", "yaw_rate"],
           [[T0 + ms / 1000.0, EGO_SPEED, 0.0] for ms in range(0, DURATION_MS + 1, 20)])

    frames: list[tuple[int, int, str, int]] = []     # (ms, sensor order, sensor, frame)
    for order, (sensor, (_, hz, first, _, _)) in enumerate(SENSORS.items()):
        for k, ms in enumerate(range(0, DURATION_MS + 1, 1000 // hz)):
            frames.append((ms, order, sensor, first + k))
    frames.sort()
    frame_rows, det_rows = [], []
    for ms, _, sensor, frame in frames:
        kind, _, first, sd_p, sd_v = SENSORS[sensor]
        tau, t = ms / 1000.0, T0 + ms / 1000.0
        frame_rows.append([t, sensor, frame, ms])
        k = frame - first
        objects = []
        if not (kind == "radar" and k % RADAR_EMPTY_EVERY == RADAR_EMPTY_EVERY - 1):
            objects.append((_truth(tau), 7 if kind == "lidar" else ""))
        if kind == "lidar" and k % 4 == 0:                # a static pole, right of the road
            objects.append(((40.0 - EGO_SPEED * tau, -6.0, -EGO_SPEED, 0.0), 900))
        for (x, y, vx, vy), object_id in objects:
            det_rows.append([t, sensor, frame, x + rng.gauss(0, sd_p), y + rng.gauss(0, sd_p),
                             vx + rng.gauss(0, sd_v), vy + rng.gauss(0, sd_v), object_id,
                             round(rng.uniform(-5, 15), 1)])
    _write(root / "frames.csv", ["t", "sensor", "frame", "stamp_ms"], frame_rows)
    _write(root / "detections.csv", ["t", "sensor", "frame", "x", "y", "vx", "vy", "object_id",
                                     "rcs_dbsm"], det_rows)

    (root / "recording.yaml").write_text(f"""\
# written by a converter that is not trackfw
format: trackfw-recording
version: 1
name: {name}
description: straight road, target in the left lane
vehicle: test car 2            # an extra key: allowed and kept
sensors:
  roof_lidar:
    kind: lidar
    rate_hz: 20
    fov_deg: [-180, 180]
    max_range_m: 120
    mounting: roof             # an extra key of a sensor
  front_radar:
    kind: radar
    rate_hz: 10.0
    fov_deg: [-28.0, 28.0]
    max_range_m: 200.0
    measures: [x, y, vx, vy]
    velocity: relative_rate
ego:
  rtk_antenna_m: [{ANTENNA[0]}, {ANTENNA[1]}]
targets:
  0:
    reference_offset_m: [{REFERENCE[0]}, {REFERENCE[1]}]
""")
    return root


def _run(tmp_path: Path, data: Path) -> tuple[pd.DataFrame, pd.DataFrame]:
    out = tmp_path / "out"
    env = {k: v for k, v in os.environ.items() if k != "HYDRA_FULL_ERROR"}
    proc = subprocess.run([TRACKFW_RUN, f"data.path={data}", f"hydra.run.dir={out}",
                           "figures=false"], capture_output=True, text=True, timeout=300,
                          cwd=tmp_path, env=env)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert "Traceback" not in proc.stdout + proc.stderr
    return pd.read_csv(out / "metrics.csv"), pd.read_csv(out / "availability.csv")


def _mse(metrics: pd.DataFrame, source: str, component: str) -> float:
    row = metrics[(metrics["source"] == source) & (metrics["component"] == component)]
    assert len(row) == 1, (source, component)
    return float(row["mse"].iloc[0])


def _check_metrics(metrics: pd.DataFrame, runs: int) -> None:
    assert set(metrics["source"]) == {"front_radar", "roof_lidar", "fusion"}
    n_lidar = DURATION_MS // 50 + 1
    for sensor, (_, _, _, sd_p, sd_v) in SENSORS.items():
        for component, sd in (("x", sd_p), ("y", sd_p), ("vx", sd_v), ("vy", sd_v)):
            row = metrics[(metrics["source"] == sensor) & (metrics["component"] == component)]
            n = int(row["n"].iloc[0])
            # n * MSE / sd^2 of n exact-truth Gaussian errors is chi-square with n dof:
            # the 1e-4 and 1 - 1e-4 quantiles bound it. A wrong antenna or reference
            # offset (1.5 m, 2 m) or a wrong rotation would put MSE on x or y above 1.
            lo, hi = chi2.ppf([1e-4, 1 - 1e-4], n) / n * sd**2
            assert lo < _mse(metrics, sensor, component) < hi, (sensor, component, lo, hi)
    lidar_n = metrics[(metrics["source"] == "roof_lidar")]["n"]
    assert (lidar_n == runs * n_lidar).all()
    for component in ("x", "y"):
        worst = max(SENSORS[s][3] for s in SENSORS) ** 2
        assert _mse(metrics, "fusion", component) < worst, component
    for component in ("vx", "vy"):
        worst = max(SENSORS[s][4] for s in SENSORS) ** 2
        assert _mse(metrics, "fusion", component) < 2 * worst, component


def _check_availability(availability: pd.DataFrame, runs: int) -> None:
    a: dict[Any, dict[Any, Any]] = availability.set_index("source").to_dict("index")
    assert set(a) == {"front_radar", "roof_lidar", "fusion"}
    n_radar = DURATION_MS // 100 + 1
    empty = sum(1 for k in range(n_radar) if k % RADAR_EMPTY_EVERY == RADAR_EMPTY_EVERY - 1)
    assert a["roof_lidar"]["availability"] == pytest.approx(1.0)
    assert a["front_radar"]["n_frames"] == runs * n_radar
    assert a["front_radar"]["n_found"] == runs * (n_radar - empty)
    assert a["fusion"]["availability"] > 0.8   # the paper drops a track at a miss


def test_external_csv_recording_is_scored(tmp_path: Path) -> None:
    root = write_external_recording(tmp_path / "converted-drive", "converted-01", seed=1)
    metrics, availability = _run(tmp_path, root)
    assert set(metrics["scenario"]) == {"converted-drive"}
    _check_metrics(metrics, runs=1)
    _check_availability(availability, runs=1)


def test_directory_of_external_recordings(tmp_path: Path) -> None:
    drives = tmp_path / "drives"
    for i in range(3):
        write_external_recording(drives / f"drive-{i:02d}", f"converted-{i:02d}", seed=10 + i)
    (drives / "notes.txt").write_text("not a recording: ignored")
    (drives / "scratch").mkdir()           # a directory without recording.yaml: ignored
    metrics, availability = _run(tmp_path, drives)
    assert set(metrics["scenario"]) == {"drives"}
    _check_metrics(metrics, runs=3)
    _check_availability(availability, runs=3)


def test_external_recording_loads_as_written(tmp_path: Path) -> None:
    """What the loader keeps of the converter's extras, and the ground truth it derives."""
    import numpy as np

    from trackfw.recording import ground_truth, iter_frames, load_recording

    rec = load_recording(write_external_recording(tmp_path / "d", "converted", seed=2))
    assert rec.extra_metadata["vehicle"] == "test car 2"
    assert rec.sensors["roof_lidar"].model_extra == {"mounting": "roof"}
    assert {"fix_quality"} <= set(rec.ego_rtk.columns)
    assert {"rcs_dbsm"} <= set(rec.detections.columns)
    assert {"stamp_ms"} <= set(rec.frames.columns)
    radar = rec.detections[rec.detections["sensor"] == "front_radar"]
    assert (radar["object_id"] == -1).all()
    taus = np.array([0.0, 1.234, 4.0])
    gt = ground_truth(rec, T0 + taus)
    expected = np.array([_truth(float(tau)) for tau in taus])
    np.testing.assert_allclose(gt, expected, atol=1e-4)  # t ~ 1.7e9: ulp 2.4e-7 s
    frames = list(iter_frames(rec))
    assert len(frames) == len(rec.frames)
    assert {f.kind for f in frames} == {"lidar", "radar"}
