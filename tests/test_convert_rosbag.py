"""trackfw-convert rosbag: ROS 1 bags, ROS 2 sqlite3 bags and MCAP bags, written here with
rosbags' writers and converted back."""

from __future__ import annotations

import copy
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
import pytest

pytest.importorskip("rosbags")

from bag_factory import (  # noqa: E402
    ROUND_TRIP_MAP,
    msgs_for,
    write_bag,
    write_map,
    write_messages,
)
from recording_factory import Drive, make_recording  # noqa: E402

from trackfw.cli.convert import main as convert_main  # noqa: E402
from trackfw.convert.rosbag import bag_recording  # noqa: E402
from trackfw.recording import Recording, load_recording, validate_recording  # noqa: E402

STORAGES = ["ros1", "sqlite3", "mcap"]


@pytest.fixture(scope="module")
def original() -> Recording:
    """A curved drive, a position-only lidar (ids 7 and 100) and a Cartesian radar."""
    rec = make_recording(drive=Drive(yaw_rate_rps=0.2, heading0_rad=0.3),
                         lidar_measures=("x", "y"), noise_std_m=0.2, duration_s=1.0, seed=3)
    det = rec.detections.copy()
    det.loc[det["sensor"] == "radar", "object_id"] = 3   # derived_object_msgs ids are uint32
    rec.detections = det
    return validate_recording(rec)


def _shifted(rec: Recording, table: str, t0: float) -> pd.DataFrame:
    df = getattr(rec, table).copy()
    df["t"] = df["t"] - t0
    return df.reset_index(drop=True)


@pytest.mark.parametrize("storage", STORAGES)
def test_round_trip(tmp_path: Path, original: Recording, storage: str) -> None:
    bag = write_bag(original, tmp_path / "drive", storage)  # type: ignore[arg-type]
    out = tmp_path / "rec"
    convert_main(["rosbag", str(bag), str(out), "--map", str(write_map(tmp_path / "map.yaml"))])
    back = load_recording(out)
    t0 = float(original.ego_rtk["t"].min())     # the earliest stamp: the converted clock's 0
    assert back.extra_metadata["time_origin_ns"] == round(t0 * 1e9)
    for table in ("ego_rtk", "odometry", "target_rtk", "frames", "detections"):
        want = _shifted(original, table, t0)
        got = getattr(back, table)[list(want.columns)].reset_index(drop=True)
        pd.testing.assert_frame_equal(got, want, check_exact=False, rtol=0, atol=1e-9,
                                      check_dtype=False)
    for name, info in original.sensors.items():
        assert back.sensors[name].measures == info.measures
        assert back.sensors[name].rate_hz == info.rate_hz
    lidar = back.detections[back.detections["sensor"] == "lidar"]
    np.testing.assert_array_equal(lidar["score"], 0.9)  # the hypothesis score, an extra column


def test_definitions_from_the_bag_and_field_paths(tmp_path: Path) -> None:
    """A type that is not built in, read from the definition the bag carries."""
    types = {"acme_msgs/msg/Blip": "float64 dist_x\nfloat64 dist_y\nuint16 slot\n",
             "acme_msgs/msg/BlipList": "std_msgs/Header header\nacme_msgs/Blip[] blips\n"}
    m, store = msgs_for("mcap", types)
    blip, blips = store.types["acme_msgs/msg/Blip"], store.types["acme_msgs/msg/BlipList"]
    msgs: list[tuple[str, str, int, Any]] = []
    base = 1_700_000_000_000_000_000
    for k in range(5):
        ns = base + k * 100_000_000
        msgs.append(("/ego", "nav_msgs/msg/Odometry", ns,
                     m.odometry(ns, 2.0 * k * 0.1, 0.0, 0.0, 20.0, 0.0, 0.0)))
        objs = [blip(dist_x=10.0 + k, dist_y=-1.5, slot=4), blip(dist_x=30.0, dist_y=2.0 + k,
                                                                 slot=9)][: 1 + (k % 2)]
        msgs.append(("/blips", "acme_msgs/msg/BlipList", ns,
                     blips(header=m.header(ns, "base_link"), blips=objs)))
    bag = write_messages(msgs, tmp_path / "acme", "mcap", store)
    mapping = {"ego": {"topic": "/ego"},
               "sensors": {"radar": {"topic": "/blips", "kind": "radar", "rate_hz": 10.0,
                                     "fov_deg": [-60.0, 60.0], "max_range_m": 100.0,
                                     "objects": "blips",
                                     "fields": {"x": "dist_x", "y": "dist_y",
                                                "object_id": "slot"}}}}
    rec = validate_recording(bag_recording(bag, write_map(tmp_path / "m.yaml", mapping)))
    assert rec.sensors["radar"].measures == ("x", "y")
    det = rec.detections
    assert len(det) == 1 + 2 + 1 + 2 + 1
    np.testing.assert_allclose(det["x"], [10, 11, 30, 12, 13, 30, 14])
    np.testing.assert_array_equal(det["object_id"], [4, 4, 9, 4, 4, 9, 4])
    np.testing.assert_allclose(det["t"].unique(), np.arange(5) * 0.1, atol=1e-12)
    # no odometry topic: speed and yaw rate from the ego odometry's twist
    np.testing.assert_allclose(rec.odometry["speed"], 20.0)


def _navsat(m: Any, store: Any, ns: int, lat: float, lon: float, alt: float) -> Any:
    status = store.types["sensor_msgs/msg/NavSatStatus"](status=0, service=1)
    return store.types["sensor_msgs/msg/NavSatFix"](
        header=m.header(ns, "gps"), status=status, latitude=lat, longitude=lon, altitude=alt,
        position_covariance=np.zeros(9), position_covariance_type=0)


def test_navsatfix_to_enu_and_radar_tracks_with_mount(tmp_path: Path) -> None:
    """Two RTK receivers (ego and target NavSatFix), a radar in its own frame."""
    import pymap3d

    m, store = msgs_for("sqlite3")
    origin = (49.0, 8.4, 110.0)
    t = np.arange(20) * 0.1
    ego_e, ego_n = 15.0 * t, 0.5 * t      # course atan2(0.5, 15)
    tgt_e, tgt_n = 25.0 + 12.0 * t, 2.0 + 0.0 * t
    uuid_a, uuid_b = np.arange(16, dtype=np.uint8), np.arange(16, 32, dtype=np.uint8)
    track = store.types["radar_msgs/msg/RadarTrack"]
    tracks = store.types["radar_msgs/msg/RadarTracks"]
    uuid = store.types["unique_identifier_msgs/msg/UUID"]
    msgs: list[tuple[str, str, int, Any]] = []
    for k, tk in enumerate(t):
        ns = 1_000_000_000 + int(round(tk * 1e9))
        for topic, e, n in (("/ego/fix", ego_e[k], ego_n[k]), ("/target/fix", tgt_e[k],
                                                                 tgt_n[k])):
            lat, lon, alt = pymap3d.enu2geodetic(e, n, 0.0, *origin)
            msgs.append((topic, "sensor_msgs/msg/NavSatFix", ns,
                         _navsat(m, store, ns, float(lat), float(lon), float(alt))))
        objs = [track(uuid=uuid(uuid=u), position=m.point(20.0 - k * 0.3, y),
                      velocity=m.vec(-3.0, 0.0), acceleration=m.vec(), size=m.vec(),
                      classification=0, position_covariance=np.zeros(6, np.float32),
                      velocity_covariance=np.zeros(6, np.float32),
                      acceleration_covariance=np.zeros(6, np.float32),
                      size_covariance=np.zeros(6, np.float32))
                for u, y in ((uuid_b, 1.0), (uuid_a, -1.0))]
        msgs.append(("/radar/tracks", "radar_msgs/msg/RadarTracks", ns,
                     tracks(header=m.header(ns, "radar"), tracks=objs)))
    bag = write_messages(msgs, tmp_path / "rtk", "sqlite3", store)
    mapping = {"enu_origin": list(origin), "ego": {"topic": "/ego/fix"},
               "targets": {0: {"topic": "/target/fix"}},
               "sensors": {"radar": {"topic": "/radar/tracks", "kind": "radar",
                                     "rate_hz": 10.0, "fov_deg": [-45.0, 45.0],
                                     "max_range_m": 150.0, "velocity": "relative",
                                     "frame_id": "radar",
                                     "mount": {"x_m": 3.5, "y_m": 0.0, "yaw_deg": 90.0}}}}
    rec = validate_recording(bag_recording(bag, write_map(tmp_path / "m.yaml", mapping)))
    np.testing.assert_allclose(rec.ego_rtk["east"], ego_e, atol=1e-6)
    np.testing.assert_allclose(rec.ego_rtk["north"], ego_n, atol=1e-6)
    np.testing.assert_allclose(rec.ego_rtk["heading"], np.arctan2(0.5, 15.0), atol=1e-6)
    np.testing.assert_allclose(rec.odometry["speed"], np.hypot(15.0, 0.5), atol=1e-5)
    assert rec.target_rtk is not None
    np.testing.assert_allclose(rec.target_rtk["east"], tgt_e, atol=1e-6)
    np.testing.assert_allclose(rec.target_rtk["v_east"], 12.0, atol=1e-5)
    det = rec.detections
    np.testing.assert_array_equal(det["object_id"][:4], [0, 1, 0, 1])  # uuids by appearance
    # mounted 3.5 m ahead, turned 90 degrees left: sensor (20, 1) -> ego (3.5 - 1, 20)
    np.testing.assert_allclose(det[["x", "y"]].to_numpy()[:2], [[2.5, 20.0], [4.5, 20.0]],
                               atol=1e-12)
    np.testing.assert_allclose(det[["vx", "vy"]].to_numpy()[:2], [[0.0, -3.0]] * 2, atol=1e-9)


def _error(tmp_path: Path, bag: Path, mapping: dict[str, Any],
           capsys: pytest.CaptureFixture[str]) -> str:
    out = tmp_path / "bad-out"
    with pytest.raises(SystemExit) as ex:
        convert_main(["rosbag", str(bag), str(out), "--map",
                      str(write_map(tmp_path / "bad.yaml", mapping))])
    assert ex.value.code == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "Traceback" not in err
    assert not out.exists()
    return err


@pytest.fixture(scope="module")
def ros1_bag(tmp_path_factory: pytest.TempPathFactory, original: Recording) -> Path:
    return write_bag(original, tmp_path_factory.mktemp("bag") / "drive", "ros1")


def test_unknown_topic(tmp_path: Path, ros1_bag: Path, capsys: pytest.CaptureFixture[str]
                       ) -> None:
    mapping = copy.deepcopy(ROUND_TRIP_MAP)
    mapping["sensors"]["radar"]["topic"] = "/radar/objcts"
    err = _error(tmp_path, ros1_bag, mapping, capsys)
    assert str(ros1_bag) in err and "no topic '/radar/objcts' in the bag" in err
    assert "/radar/objects" in err          # the topics it has


def test_field_path_that_does_not_exist(tmp_path: Path, ros1_bag: Path,
                                        capsys: pytest.CaptureFixture[str]) -> None:
    mapping = copy.deepcopy(ROUND_TRIP_MAP)
    mapping["sensors"]["radar"]["fields"] = {"x": "pose.postion.x", "y": "pose.position.y"}
    err = _error(tmp_path, ros1_bag, mapping, capsys)
    assert "topic '/radar/objects'" in err and "'x: pose.postion.x'" in err
    assert "has no field 'postion'" in err


def test_frame_id_and_message_type(tmp_path: Path, ros1_bag: Path,
                                   capsys: pytest.CaptureFixture[str]) -> None:
    mapping = copy.deepcopy(ROUND_TRIP_MAP)
    mapping["sensors"]["lidar"]["frame_id"] = "velodyne"
    err = _error(tmp_path, ros1_bag, mapping, capsys)
    assert "topic '/lidar/detections', message 0: header.frame_id 'base_link'" in err
    mapping = copy.deepcopy(ROUND_TRIP_MAP)
    mapping["ego"]["topic"] = "/vehicle/twist"
    err = _error(tmp_path, ros1_bag, mapping, capsys)
    assert "topic '/vehicle/twist' (ego) is geometry_msgs/TwistStamped" in err


def test_bad_map_and_bag(tmp_path: Path, ros1_bag: Path,
                         capsys: pytest.CaptureFixture[str]) -> None:
    mapping = copy.deepcopy(ROUND_TRIP_MAP)
    mapping["sensors"]["radar"]["rate_hz"] = -1
    err = _error(tmp_path, ros1_bag, mapping, capsys)
    assert "bad.yaml: sensors.radar.rate_hz" in err
    err = _error(tmp_path, tmp_path / "missing.bag", ROUND_TRIP_MAP, capsys)
    assert "missing.bag: no such bag" in err
    junk = tmp_path / "junk.bag"
    junk.write_bytes(b"not a bag at all")
    err = _error(tmp_path, junk, ROUND_TRIP_MAP, capsys)
    assert "junk.bag: cannot read the bag" in err
