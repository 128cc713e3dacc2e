"""trackfw-convert objectlist: wide CAN object-list CSV exports read by a map file."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml

from trackfw.cli.convert import main as convert_main
from trackfw.convert.objectlist import SHIPPED_MAPS, load_map, objectlist_recording
from trackfw.errors import RecordingError
from trackfw.recording import load_recording, validate_recording


def _ars_export(path: Path, n_rows: int = 6, n_slots: int = 3) -> Path:
    """An export in the shipped ARS naming: slot s holds an object in rows where
    (row + s) is even; other rows have maintenance state 0 (empty)."""
    cols: dict[str, object] = {"tTimestamp": 5_000_000 + np.arange(n_rows) * 66_000,
                               "fEgoSpeed": np.full(n_rows, 10.0),
                               "fEgoYawRate": np.full(n_rows, 5.0)}
    for s in range(n_slots):
        used = (np.arange(n_rows) + s) % 2 == 0
        p = f"aObject[{s}]."
        cols[p + "General.eMaintenanceState"] = np.where(used, 2, 0)
        cols[p + "Kinematic.fDistX"] = 10.0 * (s + 1) + np.arange(n_rows)
        cols[p + "Kinematic.fDistY"] = np.full(n_rows, -1.0 + s)
        cols[p + "Kinematic.fVrelX"] = np.full(n_rows, -2.0)
        cols[p + "Kinematic.fVrelY"] = np.full(n_rows, 0.5)
        cols[p + "Attributes.fProbOfExist"] = np.full(n_rows, 0.99)
    pd.DataFrame(cols).to_csv(path, index=False)
    return path


def test_shipped_ars_map(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    csv = _ars_export(tmp_path / "ars.csv")
    out = tmp_path / "rec"
    convert_main(["objectlist", str(csv), str(out), "--map", "ars"])
    assert "wrote" in capsys.readouterr().out
    rec = load_recording(out)
    assert rec.sensors["radar"].measures == ("x", "y", "vx", "vy")
    assert rec.sensors["radar"].velocity == "relative"
    assert len(rec.frames) == 6                          # every row a frame, empty or not
    det = rec.detections
    # rows 0, 2, 4: slots 0 and 2; rows 1, 3, 5: slot 1
    assert det.groupby("frame")["object_id"].apply(list).to_dict() == {
        0: [0, 2], 1: [1], 2: [0, 2], 3: [1], 4: [0, 2], 5: [1]}
    np.testing.assert_allclose(det["x"][:3], [10.0, 30.0, 21.0])
    np.testing.assert_allclose(det["exist_prob"], 0.99)
    np.testing.assert_allclose(rec.frames["t"], np.arange(6) * 0.066, atol=1e-12)
    # odometry: 10 m/s, 5 deg/s, dead-reckoned into ego_rtk
    np.testing.assert_allclose(rec.odometry["yaw_rate"], np.deg2rad(5.0))
    np.testing.assert_allclose(rec.ego_rtk["heading"].iloc[-1], np.deg2rad(5.0) * 0.33)
    assert rec.target_rtk is None


def test_units_sign_and_nan_slots(tmp_path: Path) -> None:
    csv = tmp_path / "wide.csv"
    pd.DataFrame({"time_ms": [0, 100, 200],
                  "obj_1_dx": [36.0, np.nan, 30.0], "obj_1_dy": [1.0, np.nan, 2.0],
                  "obj_1_vx": [36.0, np.nan, 18.0],
                  "obj_2_dx": [5.0, 6.0, 7.0], "obj_2_dy": [0.0, -1.0, -2.0],
                  "obj_2_vx": [0.0, 0.0, 0.0]}).to_csv(csv, index=False)
    mapping = {"time": {"column": "time_ms", "unit": "ms"}, "slots": r"obj_(\d+)_",
               "fields": {"x": {"column": "obj_{slot}_dx"},
                          "y": {"column": "obj_{slot}_dy", "sign": -1},
                          "vx": {"column": "obj_{slot}_vx", "unit": "km/h"}},
               "sensor": {"name": "front", "kind": "radar", "rate_hz": 10,
                          "fov_deg": [-45, 45], "max_range_m": 100, "velocity": "over_ground"}}
    mp = tmp_path / "m.yaml"
    mp.write_text(yaml.safe_dump(mapping))
    rec = validate_recording(objectlist_recording(csv, mp))
    assert rec.sensors["front"].measures == ("x", "y", "vx")
    det = rec.detections
    assert list(zip(det["frame"], det["object_id"], strict=True)) == [
        (0, 1), (0, 2), (1, 2), (2, 1), (2, 2)]          # slot 1 empty (NaN) in row 1
    np.testing.assert_allclose(det["y"], [-1.0, 0.0, 1.0, -2.0, 2.0])   # y was to the right
    np.testing.assert_allclose(det["vx"], [10.0, 0.0, 0.0, 5.0, 0.0])   # km/h
    np.testing.assert_allclose(rec.frames["t"], [0.0, 0.1, 0.2])
    np.testing.assert_allclose(rec.ego_rtk[["east", "north", "heading"]], 0.0)


def _fails(args: list[str], capsys: pytest.CaptureFixture[str]) -> str:
    with pytest.raises(SystemExit) as ex:
        convert_main(args)
    assert ex.value.code == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "Traceback" not in err
    return err


def test_slot_pattern_that_matches_no_column(tmp_path: Path,
                                             capsys: pytest.CaptureFixture[str]) -> None:
    csv = tmp_path / "other.csv"
    pd.DataFrame({"tTimestamp": [0, 1], "Obj_DistLong_0": [1.0, 2.0]}).to_csv(csv, index=False)
    err = _fails(["objectlist", str(csv), str(tmp_path / "o"), "--map", "ars"], capsys)
    assert f"{csv}: the slot pattern 'aObject\\[(\\d+)\\]\\.'" in err
    assert "matches no column" in err and "'Obj_DistLong_0'" in err
    assert not (tmp_path / "o").exists()


def test_missing_field_column_and_bad_values(tmp_path: Path,
                                             capsys: pytest.CaptureFixture[str]) -> None:
    csv = _ars_export(tmp_path / "ars.csv")
    df = pd.read_csv(csv).drop(columns=["aObject[1].Kinematic.fVrelY"])
    df.to_csv(csv, index=False)
    err = _fails(["objectlist", str(csv), str(tmp_path / "o"), "--map", "ars"], capsys)
    assert "slot 1 has no column 'aObject[1].Kinematic.fVrelY'" in err and "fields.vy" in err
    csv = _ars_export(tmp_path / "ars2.csv")
    df = pd.read_csv(csv).astype({"aObject[2].Kinematic.fDistX": object})
    df.loc[3, "aObject[2].Kinematic.fDistX"] = "12,5"
    df.to_csv(csv, index=False)
    err = _fails(["objectlist", str(csv), str(tmp_path / "o"), "--map", "ars"], capsys)
    assert "column 'aObject[2].Kinematic.fDistX', row 3: value '12,5' is not a number" in err


def test_bad_map_files(tmp_path: Path) -> None:
    assert load_map("ars").sensor.name == "radar"
    assert SHIPPED_MAPS["ars"].is_file()
    base = yaml.safe_load(SHIPPED_MAPS["ars"].read_text())
    for change, msg in (
            ({"slots": "aObject"}, "slots: Value error, needs a group"),
            ({"fields": {"x": {"column": "x", "unit": "furlong"}}}, "unknown unit 'furlong'"),
            ({"fields": {"x": {"column": "aObject.fDistX"}}}, "has no {slot}"),
            ({"fields": {"x": {"column": "a{slot}"}, "range": {"column": "b{slot}"}}},
             "keys must be a non-empty subset")):
        mp = tmp_path / "m.yaml"
        mp.write_text(yaml.safe_dump({**base, **change}))
        with pytest.raises(RecordingError, match="m.yaml: ") as ex:
            load_map(mp)
        assert msg.removeprefix("slots: Value error, ") in str(ex.value)
