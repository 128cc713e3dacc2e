"""trackfw-convert kitti: small KITTI-format files written here (the real data's licence
keeps it out of the repository and the tests)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from trackfw.cli.convert import main as convert_main
from trackfw.convert.kitti import kitti_recording, read_kitti_objects
from trackfw.errors import ConfigError, RecordingError
from trackfw.pipeline import drop_low_scores, load_recordings
from trackfw.recording import ground_truth, load_recording, validate_recording

N = 12                     # frames
YAW_RATE = 0.1             # rad/s, the ego turns left
SPEED = 8.0                # m/s


def _ego_pose(k: int) -> tuple[float, float, float]:
    """Ego (camera) east, north, heading at frame k: a circle."""
    t = k / 10.0
    h = YAW_RATE * t
    r = SPEED / YAW_RATE
    return r * np.sin(h), r * (1.0 - np.cos(h)), h


def _pose_line(k: int) -> str:
    """T_world_camera (world = first camera: x right, y down, z forward)."""
    e, n, h = _ego_pose(k)
    # camera axes in the world: forward z_c -> (east, north) = (cos h, sin h) =
    # world (z, -x); right x_c -> ego -y
    c, s = np.cos(h), np.sin(h)
    R = np.array([[c, 0.0, -s], [0.0, 1.0, 0.0], [s, 0.0, c]])  # world_x = -north, world_z = east
    t = np.array([-n, 0.0, e])
    return " ".join(f"{v:.12f}" for v in np.column_stack([R, t]).ravel())


def _car_world(track: int, k: int) -> tuple[float, float]:
    """World east, north of a car: constant velocity."""
    t = k / 10.0
    if track == 0:
        return 15.0 + 10.0 * t, 1.0 + 0.5 * t
    return 30.0 + 2.0 * t, -3.0


def _label(k: int, track: int, kind: str, e: float, n: float, extra: str = "") -> str:
    ee, en, h = _ego_pose(k)
    c, s = np.cos(-h), np.sin(-h)
    x = c * (e - ee) - s * (n - en)          # ego frame
    y = s * (e - ee) + c * (n - en)
    cam_x, cam_z = -y, x
    return (f"{k} {track} {kind} 0 0 -1.57 100 150 200 250 1.5 1.7 4.2 {cam_x:.9f} 1.6 "
            f"{cam_z:.9f} -1.5708{extra}")


@pytest.fixture()
def kitti(tmp_path: Path) -> dict[str, Path]:
    labels, dets = [], []
    for k in range(N):
        for track in (0, 1):
            if track == 1 and k < 3:
                continue                         # car 1 appears at frame 3
            e, n = _car_world(track, k)
            labels.append(_label(k, track, "Car", e, n))
            dets.append(_label(k, -1, "Car", e, n, f" {0.9 - 0.5 * track:.2f}"))
        labels.append(f"{k} -1 DontCare -1 -1 -10 1 1 2 2 -1000 -1000 -1000 -10 -1 -1 -1")
        labels.append(_label(k, 5, "Pedestrian", 12.0, 4.0))
        dets.append(_label(k, -1, "Pedestrian", 12.0, 4.0, " 0.8"))
    p = {"labels": tmp_path / "0007.txt", "poses": tmp_path / "poses.txt",
         "dets": tmp_path / "det.txt"}
    p["labels"].write_text("\n".join(labels) + "\n")
    p["poses"].write_text("\n".join(_pose_line(k) for k in range(N)) + "\n")
    p["dets"].write_text("\n".join(dets) + "\n")
    return p


def test_labels_poses_and_detector_file(kitti: dict[str, Path], tmp_path: Path,
                                        capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "rec"
    convert_main(["kitti", str(kitti["labels"]), str(out), "--poses", str(kitti["poses"]),
                  "--detections", str(kitti["dets"])])
    assert "2 targets" in capsys.readouterr().out
    rec = load_recording(out)
    assert rec.sensors["lidar"].measures == ("x", "y")
    assert rec.sensors["lidar"].rate_hz == 10.0
    np.testing.assert_allclose(rec.frames["t"], np.arange(N) / 10.0)        # t = frame / 10
    assert rec.target_rtk is not None
    assert sorted(rec.target_rtk["target_id"].unique()) == [0, 1]           # Car only
    assert rec.targets[0].model_extra == {"type": "Car"}
    # ego: the circle, yaw rate and speed from the poses
    e, n, h = np.array([_ego_pose(k) for k in range(N)]).T
    np.testing.assert_allclose(rec.ego_rtk[["east", "north", "heading"]], np.c_[e, n, h],
                               atol=1e-8)
    np.testing.assert_allclose(rec.odometry["yaw_rate"][1:-1], YAW_RATE, rtol=1e-3)
    np.testing.assert_allclose(rec.odometry["speed"][1:-1], SPEED, rtol=2e-3)
    # targets: world positions and velocities from the labels
    car0 = rec.target_rtk[rec.target_rtk["target_id"] == 0]
    np.testing.assert_allclose(car0[["east", "north"]],
                               [_car_world(0, k) for k in range(N)], atol=1e-7)
    np.testing.assert_allclose(car0[["v_east", "v_north"]], [[10.0, 0.5]] * N, atol=1e-5)
    # rotation_y -pi/2: the box points along the camera's z axis, i.e. the ego's heading
    np.testing.assert_allclose(car0["heading"], h, atol=1e-4)
    # ground truth by composition of movements gives back the labelled (z, -x)
    lab = read_kitti_objects(kitti["labels"])
    car1 = lab[lab["track_id"] == 1]
    gt = ground_truth(rec, car1["frame"].to_numpy() / 10.0, target_id=1)
    np.testing.assert_allclose(gt[:, :2], np.c_[car1["z"], -car1["x"]], atol=1e-7)
    # detections: Car rows of the detector file, score kept, no track id
    det = rec.detections
    assert len(det) == N + (N - 3)
    np.testing.assert_array_equal(det["object_id"], -1)
    assert sorted(det["score"].unique()) == [0.4, 0.9]
    kept = drop_low_scores(rec, 0.5)
    assert len(kept.detections) == N and len(kept.frames) == N
    validate_recording(kept)
    assert len(load_recordings(out, min_score=0.5)[0].detections) == N


def test_classes_and_min_score_without_scores(kitti: dict[str, Path]) -> None:
    rec = kitti_recording(kitti["labels"], poses=kitti["poses"], detections=kitti["dets"],
                          classes=("Car", "Pedestrian"))
    assert rec.target_rtk is not None and 5 in set(rec.target_rtk["target_id"])
    assert len(rec.detections) == 2 * N + (N - 3)
    sim = kitti_recording(kitti["labels"], poses=kitti["poses"], simulate="lidar")
    with pytest.raises(ConfigError, match="data.min_score: recording 'kitti-0007' has no "
                                          "detection column 'score'"):
        drop_low_scores(sim, 0.5)


def test_simulated_lidar_is_seeded(kitti: dict[str, Path]) -> None:
    a = kitti_recording(kitti["labels"], poses=kitti["poses"], simulate="lidar", seed=1)
    b = kitti_recording(kitti["labels"], poses=kitti["poses"], simulate="lidar", seed=1)
    c = kitti_recording(kitti["labels"], poses=kitti["poses"], simulate="lidar", seed=2)
    assert a.sensors["lidar"].measures == ("x", "y")
    assert a.detections.equals(b.detections) and not a.detections.equals(c.detections)
    validate_recording(a)
    # every detection is a labelled car, seen by the calibrated lidar model (reference
    # point pulled toward the sensor by a fraction of the half-length, ~0.4 m)
    lab = read_kitti_objects(kitti["labels"])
    lab = lab[lab["type"] == "Car"]
    for row in a.detections.itertuples():
        cars = lab[lab["frame"] == row.frame]
        d = np.hypot(cars["z"] - row.x, -cars["x"] - row.y).min()
        assert d < 2.0
    assert 0.9 * len(lab) <= len(a.detections) <= len(lab)
    radar = kitti_recording(kitti["labels"], poses=kitti["poses"], simulate="radar",
                            simulate_options={"clutter_per_frame": 1.0})
    assert list(radar.sensors) == ["radar"]     # named after its kind by default
    assert radar.sensors["radar"].measures == ("x", "y", "vx", "vy")
    assert set(radar.detections["sensor"]) == set(radar.frames["sensor"]) == {"radar"}
    validate_recording(radar)
    named = kitti_recording(kitti["labels"], poses=kitti["poses"], simulate="radar",
                            sensor="front")
    assert list(named.sensors) == ["front"]
    assert list(a.sensors) == ["lidar"]


def _oxts_line(k: int, origin: tuple[float, float, float],
               antenna: tuple[float, float]) -> str:
    import pymap3d

    e, n, h = _ego_pose(k)
    c, s = np.cos(h), np.sin(h)
    ae, an = e + c * antenna[0] - s * antenna[1], n + s * antenna[0] + c * antenna[1]
    lat, lon, alt = pymap3d.enu2geodetic(ae, an, 0.0, *origin)
    v = [0.0] * 30
    v[0], v[1], v[2], v[5] = float(lat), float(lon), float(alt), h
    v[6], v[7], v[8], v[22] = SPEED * s, SPEED * c, SPEED, YAW_RATE   # vn, ve, vf, wu
    return " ".join(f"{x:.12f}" for x in v)


def test_oxts_ego_motion(kitti: dict[str, Path], tmp_path: Path) -> None:
    origin = (49.01, 8.43, 115.0)
    antenna = (-1.08, 0.32)
    oxts = tmp_path / "oxts.txt"
    oxts.write_text("\n".join(_oxts_line(k, origin, antenna) for k in range(N)) + "\n")
    rec = validate_recording(kitti_recording(kitti["labels"], oxts=oxts, simulate="lidar"))
    assert rec.rtk_antenna_m == antenna
    np.testing.assert_allclose(rec.odometry["speed"], SPEED)
    np.testing.assert_allclose(rec.ego_rtk["yaw_rate"], YAW_RATE)
    lab = read_kitti_objects(kitti["labels"])
    car0 = lab[lab["track_id"] == 0]
    gt = ground_truth(rec, car0["frame"].to_numpy() / 10.0, target_id=0)
    np.testing.assert_allclose(gt[:, :2], np.c_[car0["z"], -car0["x"]], atol=1e-6)
    assert rec.target_rtk is not None
    world = rec.target_rtk[rec.target_rtk["target_id"] == 0][["east", "north"]].to_numpy()
    e0, n0, _ = _ego_pose(0)
    c0 = np.cos(0.0)
    shift = np.array([e0 + c0 * antenna[0], n0 + antenna[1]])   # the ENU origin: first fix
    np.testing.assert_allclose(world + shift, [_car_world(0, k) for k in range(N)], atol=1e-5)


def _fails(args: list[str], capsys: pytest.CaptureFixture[str]) -> str:
    with pytest.raises(SystemExit) as ex:
        convert_main(args)
    assert ex.value.code == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "Traceback" not in err
    return err


def test_pose_file_shorter_than_the_labels(kitti: dict[str, Path], tmp_path: Path,
                                           capsys: pytest.CaptureFixture[str]) -> None:
    short = tmp_path / "short.txt"
    short.write_text("\n".join(kitti["poses"].read_text().splitlines()[:8]) + "\n")
    err = _fails(["kitti", str(kitti["labels"]), str(tmp_path / "o"), "--poses", str(short),
                  "--simulate", "lidar"], capsys)
    # frame 8's first line: 3 lines a frame before car 1 appears (frame 3), 4 after
    assert (f"{short}: 8 lines, but {kitti['labels']} has frame 8 (line {3 * 3 + 5 * 4 + 1}): "
            f"the pose file needs one line per frame") in err
    assert not (tmp_path / "o").exists()


def test_bad_kitti_files(kitti: dict[str, Path], tmp_path: Path,
                         capsys: pytest.CaptureFixture[str]) -> None:
    bad = tmp_path / "bad.txt"
    bad.write_text(kitti["labels"].read_text().replace(" Car ", " Car 0 ", 1))
    err = _fails(["kitti", str(bad), str(tmp_path / "o"), "--poses", str(kitti["poses"]),
                  "--simulate", "lidar"], capsys)
    assert f"{bad}: line 1: 18 fields, expected 17 for a label line" in err
    err = _fails(["kitti", str(kitti["labels"]), str(tmp_path / "o"), "--poses",
                  str(kitti["poses"]), "--detections", str(kitti["labels"])], capsys)
    assert "line 1: 17 fields, expected 18 for a detection line" in err
    poses = tmp_path / "p.txt"
    poses.write_text("1 0 0\n")
    err = _fails(["kitti", str(kitti["labels"]), str(tmp_path / "o"), "--poses", str(poses),
                  "--simulate", "lidar"], capsys)
    assert f"{poses}: line 1: 3 values, expected 12" in err
    err = _fails(["kitti", str(kitti["labels"]), str(tmp_path / "o"), "--poses",
                  str(kitti["poses"]), "--simulate", "lidar", "--simulate-option",
                  "position_noise_m=-1"], capsys)
    assert "lidar.position_noise_m" in err
    err = _fails(["kitti", str(kitti["labels"]), str(tmp_path / "o"),
                  "--simulate", "lidar"], capsys)
    assert "one of the arguments --poses --oxts is required" in err
    with pytest.raises(RecordingError, match="frame 3 after frame 5"):
        unordered = tmp_path / "u.txt"
        lines = kitti["labels"].read_text().splitlines()
        unordered.write_text("\n".join([lines[-1].replace("11 ", "5 ", 1)] + lines[10:]))
        read_kitti_objects(unordered)
