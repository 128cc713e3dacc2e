"""One KITTI tracking sequence as a recording.

Inputs (the KITTI tracking development kit's formats):

- ``label_02/NNNN.txt``: one labelled object per line, ``frame track_id type truncated
  occluded alpha x1 y1 x2 y2 h w l x y z rotation_y`` (17 fields), in camera coordinates
  (x right, y down, z forward, m; ``x y z`` the bottom centre of the box);
- ego motion from **either** a pose file (one 3x4 row-major camera-to-world matrix
  ``T_world_camera`` per frame, as ORB-SLAM and the KITTI odometry poses are written)
  **or** the sequence's OXTS file (``oxts/NNNN.txt``, 30 values a frame: latitude,
  longitude, altitude, roll, pitch, yaw, vn, ve, vf, ..., wu, ...);
- detections from a detector's output in the same format with ``track_id`` -1 and a
  ``score`` as an 18th field, or simulated from the labels with a calibrated error model
  of :mod:`trackfw.simulate` (seeded).

The recording:

- **Time base**: ``t = frame / 10`` s. KITTI records at a nominal 10 Hz and the tracking
  benchmark gives frame indices, not time stamps, so every table is on that clock (the
  raw drives' true intervals vary by a few ms around 0.1 s).
- **Ego frame**: the camera, x forward (camera z), y left (camera -x); heights (camera
  y) are dropped. A label at camera ``(x, y, z)`` is at ego ``(z, -x)``.
- **World frame** (``east``, ``north``): with a pose file, the first camera's ground
  plane, ``east`` = world z (the initial forward direction), ``north`` = world -x; the
  ego heading is the camera's forward axis in that plane,
  ``atan2(-R[0, 2], R[2, 2])``. With OXTS, the local ENU plane at the first fix
  (``pymap3d.geodetic2enu``), heading = OXTS yaw (0 east, counter-clockwise), velocities
  ``ve, vn``, yaw rate ``wu``, speed ``vf``; the OXTS unit sits at ``oxts_antenna_m`` in
  the ego (camera) frame (default: the KITTI set-up, 1.08 m behind and 0.32 m left of
  the left camera), kept as ``ego.rtk_antenna_m``. Roll and pitch are ignored (planar).
  Without OXTS velocities (pose file), the ego velocity and yaw rate are central
  differences of the poses.
- **Targets** (``target_rtk``): the labels of the chosen classes (default ``Car``;
  ``DontCare`` always dropped), ``target_id`` = the KITTI track id, placed in the world
  by the ego pose of their frame, ``heading`` = the box yaw in the world; velocities are
  central differences of each track's world positions over its labelled frames (zero for
  a track labelled once). Extra columns: ``length, width, height, truncated, occluded``.
  ``recording.yaml: targets.<id>.type`` keeps the class.
- **Detections**: one sensor (default name ``lidar``, kind ``lidar``), a frame per
  sequence frame (empty ones included), measuring ``[x, y]``; from a detector file the
  ``score`` is kept as an extra column (``trackfw-run data.min_score=...`` drops rows
  below a score at run time) and a track id other than -1 as ``object_id``.
"""

from __future__ import annotations

import math
import os
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any, Literal

import numpy as np
import pandas as pd
from pydantic import ValidationError

from trackfw.convert.common import FloatArray, ego_tables, per_object_derivative, rotate
from trackfw.errors import RecordingError
from trackfw.recording import Recording, SensorInfo, TargetInfo, write_recording

#: KITTI's nominal frame rate; ``t = frame / KITTI_RATE_HZ``
KITTI_RATE_HZ = 10.0
#: the fields of a label line (a detection line adds ``score``)
LABEL_FIELDS = ("frame", "track_id", "type", "truncated", "occluded", "alpha", "x1", "y1",
                "x2", "y2", "h", "w", "l", "x", "y", "z", "rotation_y")
#: the OXTS fields used (index in the 30 values of a line)
_OXTS = {"lat": 0, "lon": 1, "alt": 2, "yaw": 5, "vn": 6, "ve": 7, "vf": 8, "wu": 22}
#: the OXTS unit in the ego (left camera) frame of the KITTI set-up, m: from the devkit's
#: calib_imu_to_velo (IMU at (-0.81, 0.32) in the velodyne frame) and calib_velo_to_cam
#: (velodyne 0.27 m behind the camera)
KITTI_OXTS_ANTENNA_M = (-1.08, 0.32)
#: the left colour camera's horizontal field of view (image 1242 px, focal ~721 px)
KITTI_FOV_DEG = (-41.0, 41.0)
SimulatedSensor = Literal["lidar", "radar"]


def read_kitti_objects(path: str | os.PathLike[str], *, score: bool = False) -> pd.DataFrame:
    """A label file (``score=False``, 17 fields a line) or a detector's output file
    (``score=True``, 18: the score last) as a table, one row per line, columns
    :data:`LABEL_FIELDS` (+ ``score``). ``frame`` and ``track_id`` are int64, ``type``
    text, the rest float64; ``attrs["line"]`` holds each row's line number. Raises
    :class:`~trackfw.errors.RecordingError` naming the file and the line for a wrong
    number of fields, a non-numeric or non-finite value, a negative frame or a frame
    going backwards.
    """
    file = str(path)
    names = LABEL_FIELDS + (("score",) if score else ())
    try:
        text = Path(path).read_text()
    except OSError as err:
        raise RecordingError(file, f"cannot read the KITTI file: {err.strerror or err}") from None
    rows: list[list[Any]] = []
    line_numbers: list[int] = []
    last = -1
    for n, line in enumerate(text.splitlines(), start=1):
        fields = line.split()
        if not fields:
            continue
        if len(fields) != len(names):
            what = ("a detection line (KITTI tracking format with the score last)" if score
                    else "a label line")
            raise RecordingError(file, f"line {n}: {len(fields)} fields, expected {len(names)} "
                                       f"for {what}")
        row: list[Any] = []
        for name, v in zip(names, fields, strict=True):
            if name == "type":
                row.append(v)
                continue
            try:
                f = int(v) if name in ("frame", "track_id") else float(v)
            except ValueError:
                kind = "an integer" if name in ("frame", "track_id") else "a number"
                raise RecordingError(file, f"line {n}: {name} {v!r} is not {kind}") from None
            if isinstance(f, float) and not math.isfinite(f):
                raise RecordingError(file, f"line {n}: {name} is {v}, expected a finite number")
            row.append(f)
        if row[0] < 0:
            raise RecordingError(file, f"line {n}: frame {row[0]} is negative")
        if row[0] < last:
            raise RecordingError(file, f"line {n}: frame {row[0]} after frame {last} (the "
                                       f"lines must be in frame order)")
        last = row[0]
        rows.append(row)
        line_numbers.append(n)
    df = pd.DataFrame(rows, columns=list(names))
    df.attrs["line"] = line_numbers
    return df.astype({"frame": "int64", "track_id": "int64", "type": "object",
                      **{c: "float64" for c in names if c not in ("frame", "track_id",
                                                                   "type")}})


def _read_matrix(path: str | os.PathLike[str], width: int, what: str) -> FloatArray:
    """A whitespace-separated numeric file with ``width`` values a line, (K, width)."""
    file = str(path)
    try:
        lines = [ln.split() for ln in Path(path).read_text().splitlines() if ln.strip()]
    except OSError as err:
        raise RecordingError(file, f"cannot read the {what}: {err.strerror or err}") from None
    if not lines:
        raise RecordingError(file, f"the {what} has no line")
    out = np.empty((len(lines), width))
    for n, fields in enumerate(lines, start=1):
        if len(fields) != width:
            raise RecordingError(file, f"line {n}: {len(fields)} values, expected {width} for "
                                       f"the {what}")
        for j, v in enumerate(fields):
            try:
                out[n - 1, j] = float(v)
            except ValueError:
                raise RecordingError(file, f"line {n}: value {j + 1} ({v!r}) is not a "
                                           f"number") from None
        if not np.all(np.isfinite(out[n - 1])):
            raise RecordingError(file, f"line {n}: a value is not finite")
    return out


def read_poses(path: str | os.PathLike[str]) -> FloatArray:
    """A pose file: one 3x4 row-major ``T_world_camera`` a line; shape (K, 3, 4)."""
    return _read_matrix(path, 12, "pose file (12 values a line: a 3x4 row-major "
                                  "camera-to-world matrix)").reshape(-1, 3, 4)


def read_oxts(path: str | os.PathLike[str]) -> FloatArray:
    """A sequence's OXTS file (``oxts/NNNN.txt``): 30 values a line; shape (K, 30)."""
    return _read_matrix(path, 30, "OXTS file (30 values a line)")


def _check_length(n_frames: int, objects: pd.DataFrame, ego_file: str, obj_file: str,
                  what: str) -> None:
    """Every frame of ``objects`` (as read: ``attrs["line"]``) must have a line in the
    ego-motion file."""
    frames = objects["frame"].to_numpy()
    if len(frames) and int(frames.max()) >= n_frames:
        row = int(np.argmax(frames >= n_frames))
        line = objects.attrs.get("line", list(range(1, len(frames) + 1)))[row]
        raise RecordingError(ego_file, f"{n_frames} lines, but {obj_file} has frame "
                                       f"{int(frames[row])} (line {line}): the {what} needs "
                                       f"one line per frame of the sequence")


def _ego_from_poses(poses: FloatArray, t: FloatArray) -> tuple[pd.DataFrame, pd.DataFrame]:
    R, tr = poses[:, :, :3], poses[:, :, 3]
    heading = np.arctan2(-R[:, 0, 2], R[:, 2, 2])
    return ego_tables(t, tr[:, 2].copy(), -tr[:, 0], heading)


def _ego_from_oxts(oxts: FloatArray, t: FloatArray) -> tuple[pd.DataFrame, pd.DataFrame]:
    import pymap3d

    o = {k: oxts[:, i] for k, i in _OXTS.items()}
    e, n, _ = pymap3d.geodetic2enu(o["lat"], o["lon"], o["alt"], o["lat"][0], o["lon"][0],
                                   o["alt"][0])
    return ego_tables(t, np.asarray(e, np.float64), np.asarray(n, np.float64), o["yaw"],
                      v_east=o["ve"], v_north=o["vn"], yaw_rate=o["wu"], speed=o["vf"])


def _ego_frame(objects: pd.DataFrame) -> tuple[FloatArray, FloatArray]:
    """Camera (x right, z forward) to ego (x forward, y left)."""
    return objects["z"].to_numpy(np.float64), -objects["x"].to_numpy(np.float64)


def kitti_recording(labels: str | os.PathLike[str], *,
                    poses: str | os.PathLike[str] | None = None,
                    oxts: str | os.PathLike[str] | None = None,
                    detections: str | os.PathLike[str] | None = None,
                    simulate: SimulatedSensor | None = None,
                    simulate_options: Mapping[str, Any] | None = None,
                    seed: int = 0, classes: Sequence[str] = ("Car",),
                    sensor: str | None = None,
                    fov_deg: tuple[float, float] = KITTI_FOV_DEG,
                    max_range_m: float = 100.0,
                    oxts_antenna_m: tuple[float, float] = KITTI_OXTS_ANTENNA_M,
                    name: str | None = None) -> Recording:
    """One KITTI tracking sequence as an in-memory recording (see the module docstring).

    Exactly one of ``poses`` and ``oxts``, and exactly one of ``detections`` and
    ``simulate``, must be given. ``simulate`` is ``"lidar"`` (a position-only object list,
    :class:`trackfw.simulate.LidarModel`, measured ``[x, y]``) or ``"radar"``
    (:class:`trackfw.simulate.RadarModel`, ``[x, y, vx, vy]``), with the calibrated
    defaults of their configs at 10 Hz over ``fov_deg`` and ``max_range_m``, overridden by
    ``simulate_options`` (fields of :class:`~trackfw.simulate.LidarConfig` /
    :class:`~trackfw.simulate.RadarConfig`), drawing from ``numpy.random.default_rng(seed)``.
    The sensor is named ``sensor``; by default after its kind: ``"radar"`` for
    ``simulate="radar"``, else ``"lidar"`` (so that a tracker's radar model serves it).
    """
    if (poses is None) == (oxts is None):
        raise RecordingError(str(labels), "give the ego motion as exactly one of a pose file "
                                          "and an OXTS file")
    if (detections is None) == (simulate is None):
        raise RecordingError(str(labels), "give exactly one of a detection file and a "
                                          "simulated sensor (simulate='lidar')")
    if sensor is None:
        sensor = "radar" if simulate == "radar" else "lidar"
    lab_file = str(labels)
    lab = read_kitti_objects(labels)
    if poses is not None:
        P = read_poses(poses)
        n_frames, ego_file, what = len(P), str(poses), "pose file"
    else:
        X = read_oxts(oxts)  # type: ignore[arg-type]
        n_frames, ego_file, what = len(X), str(oxts), "OXTS file"
    _check_length(n_frames, lab, ego_file, lab_file, what)
    lab = lab[lab["type"].isin(list(classes)) & (lab["type"] != "DontCare")].reset_index(
        drop=True)
    t_frames = np.arange(n_frames) / KITTI_RATE_HZ
    if poses is not None:
        ego_rtk, odometry = _ego_from_poses(P, t_frames)
        antenna = (0.0, 0.0)
    else:
        ego_rtk, odometry = _ego_from_oxts(X, t_frames)
        antenna = (float(oxts_antenna_m[0]), float(oxts_antenna_m[1]))
    psi = ego_rtk["heading"].to_numpy()
    # the ego reference point (the camera) in the world: antenna minus R(psi) a
    ax, ay = rotate(psi, np.full(n_frames, antenna[0]), np.full(n_frames, antenna[1]))
    ref_e = ego_rtk["east"].to_numpy() - ax
    ref_n = ego_rtk["north"].to_numpy() - ay

    # targets in the world
    k = lab["frame"].to_numpy()
    xe, ye = _ego_frame(lab)
    de, dn = rotate(psi[k], xe, ye)
    east, north = ref_e[k] + de, ref_n[k] + dn
    t_lab = t_frames[k]
    ids = lab["track_id"].to_numpy()
    heading_ego = -(lab["rotation_y"].to_numpy() + np.pi / 2.0)
    heading = np.arctan2(np.sin(heading_ego + psi[k]), np.cos(heading_ego + psi[k]))
    target_rtk = pd.DataFrame({
        "t": t_lab, "target_id": ids, "east": east, "north": north,
        "v_east": per_object_derivative(t_lab, ids, east),
        "v_north": per_object_derivative(t_lab, ids, north),
        "heading": heading, "length": lab["l"].to_numpy(), "width": lab["w"].to_numpy(),
        "height": lab["h"].to_numpy(), "truncated": lab["truncated"].to_numpy(),
        "occluded": lab["occluded"].to_numpy()})
    first = lab.drop_duplicates("track_id")
    targets = {int(i): TargetInfo(type=str(c))  # type: ignore[call-arg]
               for i, c in zip(first["track_id"].to_numpy(), first["type"], strict=True)}

    frames = pd.DataFrame({"t": t_frames, "sensor": sensor,
                           "frame": np.arange(n_frames, dtype=np.int64)})
    if detections is not None:
        det = read_kitti_objects(detections, score=True)
        _check_length(n_frames, det, ego_file, str(detections), what)
        det = det[det["type"].isin(list(classes))].reset_index(drop=True)
        dx, dy = _ego_frame(det)
        det_table = pd.DataFrame({"t": t_frames[det["frame"].to_numpy()], "sensor": sensor,
                                  "frame": det["frame"].to_numpy(), "x": dx, "y": dy,
                                  "object_id": det["track_id"].to_numpy(),
                                  "score": det["score"].to_numpy()})
        info = SensorInfo(kind="lidar", rate_hz=KITTI_RATE_HZ, fov_deg=fov_deg,
                          max_range_m=max_range_m, measures=("x", "y"))
        source = f"detections from {Path(detections).name}"
    else:
        det_table, info = _simulate(simulate, simulate_options or {}, seed, sensor, fov_deg,  # type: ignore[arg-type]
                                    max_range_m, t_frames, ego_rtk, target_rtk, lab, psi)
        source = f"{simulate} detections simulated from the labels (seed {seed})"
    seq = Path(labels).stem
    return Recording(
        name=name or f"kitti-{seq}",
        description=f"KITTI tracking sequence {seq} ({', '.join(classes)}); {source}; "
                    f"converted by trackfw-convert kitti",
        sensors={sensor: info}, ego_rtk=ego_rtk, odometry=odometry, detections=det_table,
        frames=frames, target_rtk=target_rtk, targets=targets, rtk_antenna_m=antenna,
        extra_metadata={"source": "KITTI tracking (Geiger, Lenz, Urtasun, CVPR 2012), "
                                  "CC BY-NC-SA 3.0",
                        "time_base": "t = frame / 10 s (KITTI's nominal 10 Hz)",
                        "ego_motion": "poses" if poses is not None else "oxts",
                        "classes": list(classes)})


def _simulate(kind: SimulatedSensor, options: Mapping[str, Any], seed: int, sensor: str,
              fov_deg: tuple[float, float], max_range_m: float, t_frames: FloatArray,
              ego_rtk: pd.DataFrame, target_rtk: pd.DataFrame, lab: pd.DataFrame,
              psi: FloatArray) -> tuple[pd.DataFrame, SensorInfo]:
    """Detections of the labelled objects by a simulated sensor (see :func:`kitti_recording`)."""
    from trackfw.simulate import LidarConfig, LidarModel, RadarConfig, RadarModel
    from trackfw.simulate.sensors import FrameTruth

    base: dict[str, Any] = {"rate_hz": KITTI_RATE_HZ, "start_offset_s": 0.0,
                            "fov_deg": fov_deg, "max_range_m": max_range_m}
    cfg_cls = LidarConfig if kind == "lidar" else RadarConfig
    try:
        config = cfg_cls(**{**base, **dict(options)})
    except ValidationError as err:
        e = err.errors()[0]
        field = ".".join(str(p) for p in e["loc"])
        raise RecordingError("--simulate-option", f"{kind}.{field}: {e['msg']} "
                                                  f"(got {e.get('input')!r})") from None
    model = LidarModel(config) if kind == "lidar" else RadarModel(config)  # type: ignore[arg-type]
    k = lab["frame"].to_numpy()
    x, y = _ego_frame(lab)
    ve, vn = target_rtk["v_east"].to_numpy(), target_rtk["v_north"].to_numpy()
    ege, egn = ego_rtk["v_east"].to_numpy(), ego_rtk["v_north"].to_numpy()
    om = ego_rtk["yaw_rate"].to_numpy()
    rvx, rvy = rotate(-psi[k], ve - ege[k], vn - egn[k])
    ev_x, ev_y = rotate(-psi, ege, egn)
    truth = FrameTruth(
        t=t_frames, frame=k.astype(np.int64), x=x, y=y,
        vx=rvx + om[k] * y, vy=rvy - om[k] * x, truth_id=lab["track_id"].to_numpy(np.int64),
        heading=-(lab["rotation_y"].to_numpy() + np.pi / 2.0),
        length=lab["l"].to_numpy(np.float64), width=lab["w"].to_numpy(np.float64),
        static=np.zeros(len(lab), bool), ego_velocity=np.column_stack([ev_x, ev_y]),
        yaw_rate=om, ego_heading=psi)
    det = model.measure(truth, np.random.default_rng(seed))
    measures: tuple[str, ...] = ("x", "y") if kind == "lidar" else ("x", "y", "vx", "vy")
    table = pd.DataFrame({"t": t_frames[det.frame], "sensor": sensor, "frame": det.frame,
                          "x": det.x, "y": det.y})
    if kind == "radar":
        table["vx"], table["vy"] = det.vx, det.vy
    info = model.sensor_info().model_copy(update={"measures": measures,
                                                  "kind": kind})
    return table, info


def convert_kitti(labels: str | os.PathLike[str], out_dir: str | os.PathLike[str],
                  format: Literal["parquet", "csv"] = "parquet", *, overwrite: bool = False,
                  **options: Any) -> Path:
    """:func:`kitti_recording` written to ``out_dir`` (validated, atomic); returns the path."""
    return write_recording(kitti_recording(labels, **options), out_dir, format,
                           overwrite=overwrite)
