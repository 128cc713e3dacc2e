"""Reading, validating, writing and iterating recordings (docs/recording.md)."""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml
from recording_factory import Drive, make_recording, rot

from trackfw.errors import RecordingError
from trackfw.recording import (
    Recording,
    SensorInfo,
    from_relative_rate,
    iter_frames,
    load_recording,
    odometry_at,
    to_relative_rate,
    validate_recording,
    write_recording,
)

POLAR = ("range", "azimuth", "range_rate")


@pytest.fixture
def rec() -> Recording:
    return make_recording()


def _csv_recording(tmp_path: Path, rec: Recording | None = None) -> Path:
    return write_recording(rec if rec is not None else make_recording(), tmp_path / "rec", "csv")


def _edit_csv(root: Path, table: str, edit: Callable[[pd.DataFrame], pd.DataFrame | None]) -> None:
    """Rewrite ``table.csv`` with ``edit`` applied (values as text, so anything can go in)."""
    path = root / f"{table}.csv"
    df = pd.read_csv(path, dtype=str, keep_default_na=False)
    out = edit(df)
    (out if out is not None else df).to_csv(path, index=False)


def _edit_yaml(root: Path, edit: Callable[[dict], object]) -> None:
    """Rewrite ``recording.yaml`` after ``edit`` changed its mapping in place."""
    path = root / "recording.yaml"
    data = yaml.safe_load(path.read_text())
    edit(data)
    path.write_text(yaml.safe_dump(data, sort_keys=False))


def _raises(root: Path, *parts: str) -> RecordingError:
    with pytest.raises(RecordingError) as info:
        load_recording(root)
    msg = str(info.value)
    for part in parts:
        assert part in msg, f"{part!r} not in {msg!r}"
    return info.value


def _first_row(df: pd.DataFrame, mask: pd.Series) -> int:
    return int(np.flatnonzero(mask.to_numpy())[0])


# --------------------------------------------------------------------------- round trip


@pytest.mark.parametrize("fmt", ["parquet", "csv"])
def test_round_trip(tmp_path: Path, fmt: str) -> None:
    rec = make_recording(radar_measures=POLAR, radar_velocity="over_ground",
                         rtk_antenna_m=(1.5, -0.2), reference_offset_m=(-2.0, 0.0),
                         noise_std_m=0.3, seed=3)
    rec.detections["snr_db"] = np.linspace(0.0, 1.0, len(rec.detections))  # extra column
    rec.sensors["radar"] = SensorInfo.model_validate({**rec.sensors["radar"].model_dump(),
                                                      "mount": "front bumper"})
    rec.extra_metadata.update({"site": "Satory", "ego": {"model": "Renault Zoe"}})
    path = write_recording(rec, tmp_path / "drive", fmt)
    assert {p.name for p in path.iterdir()} == {
        "recording.yaml", *(f"{t}.{fmt}" for t in
                            ("ego_rtk", "target_rtk", "odometry", "detections", "frames"))}
    back = load_recording(path)
    expected = validate_recording(rec)
    for table in ("ego_rtk", "target_rtk", "odometry", "detections", "frames"):
        pd.testing.assert_frame_equal(getattr(back, table), getattr(expected, table),
                                      check_exact=True)
    assert back.sensors == rec.sensors
    assert back.sensors["radar"].model_extra == {"mount": "front bumper"}
    assert back.targets == rec.targets
    assert back.rtk_antenna_m == (1.5, -0.2)
    assert (back.name, back.description) == (rec.name, rec.description)
    assert back.extra_metadata == {"site": "Satory", "ego": {"model": "Renault Zoe"}}
    assert back.path == path
    # and a second write of what was read is identical again
    again = load_recording(write_recording(back, tmp_path / "again", fmt))
    pd.testing.assert_frame_equal(again.detections, back.detections, check_exact=True)


def test_write_leaves_no_temporary_files_and_refuses_to_overwrite(tmp_path: Path,
                                                                 rec: Recording) -> None:
    write_recording(rec, tmp_path / "r")
    assert [p.name for p in tmp_path.iterdir()] == ["r"]
    with pytest.raises(RecordingError, match="not empty"):
        write_recording(rec, tmp_path / "r", "csv")
    write_recording(dataclasses.replace(rec, name="second"), tmp_path / "r", "csv",
                    overwrite=True)
    assert load_recording(tmp_path / "r").name == "second"
    assert not (tmp_path / "r" / "frames.parquet").exists()
    assert [p.name for p in tmp_path.iterdir()] == ["r"]
    (tmp_path / "empty").mkdir()
    write_recording(rec, tmp_path / "empty")  # an empty directory is replaced
    assert load_recording(tmp_path / "empty").name == rec.name


def test_interrupted_write_leaves_nothing_that_loads(tmp_path: Path, rec: Recording,
                                                     monkeypatch: pytest.MonkeyPatch) -> None:
    calls = []

    def dying_to_csv(self: pd.DataFrame, *args: object, **kwargs: object) -> None:
        calls.append(1)
        if len(calls) == 3:
            raise KeyboardInterrupt  # as if killed in the middle
        original(self, *args, **kwargs)

    original = pd.DataFrame.to_csv
    monkeypatch.setattr(pd.DataFrame, "to_csv", dying_to_csv)
    with pytest.raises(KeyboardInterrupt):
        write_recording(rec, tmp_path / "r", "csv")
    assert list(tmp_path.iterdir()) == []
    # an existing recording survives a failed overwrite
    monkeypatch.setattr(pd.DataFrame, "to_csv", original)
    write_recording(rec, tmp_path / "r", "csv")
    calls.clear()
    monkeypatch.setattr(pd.DataFrame, "to_csv", dying_to_csv)
    with pytest.raises(KeyboardInterrupt):
        write_recording(dataclasses.replace(rec, name="new"), tmp_path / "r", "csv",
                        overwrite=True)
    assert [p.name for p in tmp_path.iterdir()] == ["r"]
    assert load_recording(tmp_path / "r").name == rec.name


def test_write_validates_first(tmp_path: Path, rec: Recording) -> None:
    rec.odometry.loc[3, "speed"] = np.nan
    with pytest.raises(RecordingError, match=r"odometry\.csv, column 'speed', row 3"):
        write_recording(rec, tmp_path / "r", "csv")
    assert not (tmp_path / "r").exists()
    with pytest.raises(ValueError, match="format"):
        write_recording(make_recording(), tmp_path / "r", "json")  # type: ignore[arg-type]


def test_optional_parts(tmp_path: Path) -> None:
    rec = make_recording()
    rec.target_rtk = rec.target_rtk.drop(columns=["target_id", "heading"])  # type: ignore[union-attr]
    rec.detections = rec.detections.drop(columns=["object_id"])
    root = _csv_recording(tmp_path, rec)
    back = load_recording(root)
    assert back.target_rtk is not None
    assert back.target_rtk["target_id"].dtype == np.int64
    assert (back.target_rtk["target_id"] == 0).all()
    assert all((f.object_id == -1).all() for f in iter_frames(back))
    (root / "target_rtk.csv").unlink()
    back = load_recording(root)
    assert back.target_rtk is None and not back.has_ground_truth


def test_minimal_yaml_uses_defaults(tmp_path: Path) -> None:
    root = _csv_recording(tmp_path)
    (root / "recording.yaml").write_text(
        "format: trackfw-recording\nversion: 1\nname: minimal\nsensors:\n"
        "  lidar: {kind: lidar, rate_hz: 25, fov_deg: [-180, 180], max_range_m: 200}\n"
        "  radar: {kind: radar, rate_hz: 15, fov_deg: [-28, 28], max_range_m: 200}\n")
    back = load_recording(root)
    assert back.sensors["radar"].measures == ("x", "y", "vx", "vy")
    assert back.sensors["radar"].velocity == "relative_rate"
    assert back.rtk_antenna_m == (0.0, 0.0) and back.targets == {} and back.description == ""


def test_empty_object_id_is_minus_one(tmp_path: Path) -> None:
    root = _csv_recording(tmp_path)

    def blank(df: pd.DataFrame) -> None:
        df.loc[df["sensor"] == "radar", "object_id"] = ""

    _edit_csv(root, "detections", blank)
    back = load_recording(root)
    assert back.detections["object_id"].dtype == np.int64
    assert (back.detections.loc[back.detections["sensor"] == "radar", "object_id"] == -1).all()


def test_empty_detections_table_is_allowed(tmp_path: Path) -> None:
    rec = make_recording()
    rec.detections = rec.detections.iloc[:0]
    back = load_recording(_csv_recording(tmp_path, rec))
    frames = list(iter_frames(back))
    assert len(frames) == len(back.frames) and all(f.M == 0 for f in frames)


# --------------------------------------------------------------------------- validation: files


def test_missing_directory_and_files(tmp_path: Path) -> None:
    _raises(tmp_path / "nowhere", "nowhere", "not found")
    root = _csv_recording(tmp_path)
    (root / "odometry.csv").unlink()
    _raises(root, "odometry.parquet", "odometry.csv", "missing required file")
    (root / "recording.yaml").unlink()
    _raises(root, "recording.yaml", "missing")


def test_table_stored_twice(tmp_path: Path, rec: Recording) -> None:
    root = _csv_recording(tmp_path, rec)
    rec.frames.to_parquet(root / "frames.parquet")
    _raises(root, "frames.parquet", "frames.csv", "both")


def test_truncated_parquet(tmp_path: Path, rec: Recording) -> None:
    root = write_recording(rec, tmp_path / "r")
    data = (root / "detections.parquet").read_bytes()
    (root / "detections.parquet").write_bytes(data[: len(data) // 2])
    _raises(root, "detections.parquet", "cannot read the Parquet file")


def test_empty_csv_file(tmp_path: Path) -> None:
    root = _csv_recording(tmp_path)
    (root / "frames.csv").write_text("")
    _raises(root, "frames.csv", "empty")


@pytest.mark.parametrize("table", ["ego_rtk", "odometry", "frames"])
def test_tables_that_need_rows(tmp_path: Path, table: str) -> None:
    root = _csv_recording(tmp_path)
    _edit_csv(root, table, lambda df: df.iloc[:0])
    _raises(root, f"{table}.csv", "no rows")


# --------------------------------------------------------------------------- validation: columns


@pytest.mark.parametrize("table,column", [
    ("ego_rtk", "heading"), ("ego_rtk", "t"), ("target_rtk", "v_north"), ("odometry", "yaw_rate"),
    ("detections", "frame"), ("detections", "sensor"), ("frames", "t"), ("detections", "vx"),
])
def test_missing_required_column(tmp_path: Path, table: str, column: str) -> None:
    root = _csv_recording(tmp_path)
    _edit_csv(root, table, lambda df: df.drop(columns=[column]))
    err = _raises(root, f"{table}.csv", f"column '{column}'", "missing required column")
    assert err.column == column and err.file.endswith(f"{table}.csv")


@pytest.mark.parametrize("table,column,row", [
    ("ego_rtk", "east", 7), ("target_rtk", "t", 0), ("odometry", "speed", 4),
    ("detections", "x", 3), ("detections", "range_rate", 5), ("frames", "t", 2),
])
def test_non_numeric_value(tmp_path: Path, table: str, column: str, row: int) -> None:
    rec = make_recording(radar_measures=POLAR)
    root = _csv_recording(tmp_path, rec)

    def put(df: pd.DataFrame) -> None:
        df.loc[row, column] = "12,5"

    _edit_csv(root, table, put)
    err = _raises(root, f"{table}.csv", f"column '{column}', row {row}", "non-numeric", "'12,5'")
    assert (err.column, err.row) == (column, row)


@pytest.mark.parametrize("table,column,row,value", [
    ("ego_rtk", "north", 5, ""), ("ego_rtk", "v_east", 0, "inf"), ("odometry", "yaw_rate", 9, ""),
    ("target_rtk", "east", 11, "-inf"), ("frames", "t", 3, ""),
])
def test_nan_or_infinite_in_required_column(tmp_path: Path, table: str, column: str, row: int,
                                            value: str) -> None:
    root = _csv_recording(tmp_path)

    def put(df: pd.DataFrame) -> None:
        df.loc[row, column] = value

    _edit_csv(root, table, put)
    _raises(root, f"{table}.csv", f"column '{column}', row {row}",
            "empty (NaN)" if value == "" else "infinite")


def test_detections_measured_columns_must_be_finite(tmp_path: Path) -> None:
    rec = make_recording(radar_measures=POLAR)
    root = _csv_recording(tmp_path, rec)
    det = load_recording(root).detections
    # The radar's rows leave x, y, vx, vy empty and the lidar's leave the polar columns empty.
    assert det.loc[det["sensor"] == "radar", "x"].isna().all()
    assert det.loc[det["sensor"] == "lidar", "range"].isna().all()
    lidar_row = _first_row(det, (det["sensor"] == "lidar") & (det.index > 4))
    radar_row = _first_row(det, (det["sensor"] == "radar") & (det.index > 6))

    def put(df: pd.DataFrame) -> None:
        df.loc[radar_row, "azimuth"] = ""
        df.loc[lidar_row, "vy"] = "nan"

    _edit_csv(root, "detections", put)
    first, col = min((lidar_row, "vy"), (radar_row, "azimuth"))
    _raises(root, "detections.csv", f"column '{col}', row {first}", "measures")


def test_optional_yaw_rate_all_or_nothing(tmp_path: Path) -> None:
    root = _csv_recording(tmp_path)

    def blank_all(df: pd.DataFrame) -> None:
        df["yaw_rate"] = ""

    _edit_csv(root, "ego_rtk", blank_all)
    load_recording(root)  # an entirely empty optional column counts as absent

    def one(df: pd.DataFrame) -> None:
        df["yaw_rate"] = "0.0"
        df.loc[6, "yaw_rate"] = ""

    _edit_csv(root, "ego_rtk", one)
    _raises(root, "ego_rtk.csv", "column 'yaw_rate', row 6")


@pytest.mark.parametrize("table,column", [
    ("detections", "frame"), ("frames", "frame"), ("target_rtk", "target_id"),
    ("detections", "object_id"),
])
def test_integer_columns(tmp_path: Path, table: str, column: str) -> None:
    root = _csv_recording(tmp_path)

    def put(df: pd.DataFrame) -> None:
        df.loc[2, column] = "1.5"

    _edit_csv(root, table, put)
    _raises(root, f"{table}.csv", f"column '{column}', row 2", "non-integer")


@pytest.mark.parametrize("table", ["ego_rtk", "target_rtk", "odometry", "detections", "frames"])
def test_decreasing_t(tmp_path: Path, table: str) -> None:
    root = _csv_recording(tmp_path)
    row = 8

    def swap(df: pd.DataFrame) -> None:
        # move the t of row 8 back before row 7's (detections: a frame later than row 7's)
        t7 = float(df.loc[row - 1, "t"])
        df.loc[row, "t"] = repr(t7 - 0.5)

    _edit_csv(root, table, swap)
    _raises(root, f"{table}.csv", f"column 't', row {row}", "decreases")


def test_loader_sorts_nothing(tmp_path: Path) -> None:
    rec = make_recording()
    rec.odometry = rec.odometry.iloc[::-1].reset_index(drop=True)
    with pytest.raises(RecordingError, match=r"odometry\.parquet, column 't', row 1"):
        validate_recording(rec)


# --------------------------------------------------------------------------- validation: cross


def test_detection_frame_missing_from_frames(tmp_path: Path) -> None:
    root = _csv_recording(tmp_path)
    rec = load_recording(root)
    det, frames = rec.detections, rec.frames
    victim = int(det.loc[det["sensor"] == "radar", "frame"].iloc[2])
    row = _first_row(det, (det["sensor"] == "radar") & (det["frame"] == victim))
    frames = frames[~((frames["sensor"] == "radar") & (frames["frame"] == victim))]
    frames.to_csv(root / "frames.csv", index=False)
    _raises(root, "detections.csv", f"column 'frame', row {row}", "missing from frames.csv",
            f"frame {victim} of sensor 'radar'")


def test_rows_of_one_frame_with_different_t(tmp_path: Path) -> None:
    root = _csv_recording(tmp_path)
    det = load_recording(root).detections
    # lidar frame 0 has two rows (target and clutter): row 1 is its second row
    assert list(det.loc[:1, "frame"]) == [0, 0] and list(det.loc[:1, "sensor"]) == ["lidar"] * 2

    def shift(df: pd.DataFrame) -> None:
        df.loc[0, "t"] = repr(float(df.loc[0, "t"]) - 1e-4)

    _edit_csv(root, "detections", shift)
    _raises(root, "detections.csv", "column 't', row 1", "different t")


def test_detection_t_differs_from_frame_t(tmp_path: Path) -> None:
    root = _csv_recording(tmp_path)
    det = load_recording(root).detections
    row = _first_row(det, det["sensor"] == "radar")

    def shift(df: pd.DataFrame) -> None:
        df.loc[row, "t"] = repr(float(df.loc[row, "t"]) + 1e-4)

    _edit_csv(root, "detections", shift)
    _raises(root, "detections.csv", f"column 't', row {row}", "differs from", "frames.csv")


def test_duplicate_frame(tmp_path: Path) -> None:
    root = _csv_recording(tmp_path)

    def dup(df: pd.DataFrame) -> None:
        df.loc[4, ["sensor", "frame"]] = df.loc[2, ["sensor", "frame"]].to_numpy()

    frames = load_recording(root).frames
    assert frames.loc[2, "sensor"] == frames.loc[4, "sensor"]
    _edit_csv(root, "frames", dup)
    _raises(root, "frames.csv", "column 'frame', row 4", "appears twice")


@pytest.mark.parametrize("table", ["detections", "frames"])
def test_undeclared_sensor(tmp_path: Path, table: str) -> None:
    root = _csv_recording(tmp_path)

    def rename(df: pd.DataFrame) -> None:
        df.loc[5, "sensor"] = "camera"

    _edit_csv(root, table, rename)
    _raises(root, f"{table}.csv", "column 'sensor', row 5", "'camera'", "not declared")


def test_empty_sensor_name(tmp_path: Path) -> None:
    root = _csv_recording(tmp_path)

    def blank(df: pd.DataFrame) -> None:
        df.loc[3, "sensor"] = ""

    _edit_csv(root, "frames", blank)
    _raises(root, "frames.csv", "column 'sensor', row 3", "empty sensor name")


def test_reference_offset_needs_target_heading(tmp_path: Path) -> None:
    rec = make_recording(reference_offset_m=(-1.0, 0.0))
    root = _csv_recording(tmp_path, rec)

    def blank(df: pd.DataFrame) -> None:
        df.loc[12, "heading"] = ""

    _edit_csv(root, "target_rtk", blank)
    _raises(root, "target_rtk.csv", "column 'heading', row 12", "reference_offset_m")
    _edit_csv(root, "target_rtk", lambda df: df.drop(columns=["heading"]))
    _raises(root, "target_rtk.csv", "column 'heading'", "reference_offset_m")
    # with a zero offset the heading is not needed
    _edit_yaml(root, lambda d: d.pop("targets"))
    load_recording(root)


# --------------------------------------------------------------------------- validation: yaml


@pytest.mark.parametrize("edit,parts", [
    (lambda d: d.update(format="other-format"), ["format", "'other-format'"]),
    (lambda d: d.pop("format"), ["format", "None"]),
    (lambda d: d.update(version=2), ["version", "unsupported version 2"]),
    (lambda d: d.pop("name"), ["name"]),
    (lambda d: d.update(sensors={}), ["sensors"]),
    (lambda d: d["sensors"]["radar"].update(fov_deg=[28.0, -28.0]),
     ["sensors.radar.fov_deg", "[28.0, -28.0]"]),
    (lambda d: d["sensors"]["radar"].update(fov_deg=[1.0, 2.0, 3.0]),
     ["sensors.radar.fov_deg", "[1.0, 2.0, 3.0]"]),
    (lambda d: d["sensors"]["radar"].update(rate_hz=-15.0), ["sensors.radar.rate_hz", "-15.0"]),
    (lambda d: d["sensors"]["lidar"].update(kind="sonar"), ["sensors.lidar.kind", "'sonar'"]),
    (lambda d: d["sensors"]["lidar"].update(measures=["x", "range"]),
     ["sensors.lidar.measures", "['x', 'range']"]),
    (lambda d: d["sensors"]["lidar"].update(velocity="absolute"),
     ["sensors.lidar.velocity", "'absolute'"]),
    (lambda d: d["sensors"]["lidar"].update(measures=["x", "vx"], velocity="relative"),
     ["sensors.lidar.velocity", "['y']"]),
    (lambda d: d["ego"].update(rtk_antenna_m=[1.0]), ["ego.rtk_antenna_m", "[1.0]"]),
    (lambda d: d["ego"].update(rtk_antenna_m=[1.0, float("nan")]), ["ego.rtk_antenna_m"]),
    (lambda d: d["targets"].update({"lead": {}}), ["targets", "'lead'"]),
    (lambda d: d["targets"][0].update(reference_offset_m="front"),
     ["targets.0.reference_offset_m", "'front'"]),
])
def test_bad_recording_yaml(tmp_path: Path, edit: Callable[[dict], object],
                            parts: list[str]) -> None:
    root = _csv_recording(tmp_path)
    _edit_yaml(root, edit)
    _raises(root, "recording.yaml", *parts)


def test_yaml_not_a_mapping_or_not_yaml(tmp_path: Path) -> None:
    root = _csv_recording(tmp_path)
    (root / "recording.yaml").write_text("- 1\n- 2\n")
    _raises(root, "recording.yaml", "must be a mapping", "list")
    (root / "recording.yaml").write_text("format: [unclosed\n")
    _raises(root, "recording.yaml", "not valid YAML")


def test_yaml_is_never_executed(tmp_path: Path) -> None:
    root = _csv_recording(tmp_path)
    marker = tmp_path / "executed"
    (root / "recording.yaml").write_text(
        f"!!python/object/apply:os.system ['touch {marker}']\n")
    _raises(root, "recording.yaml", "not valid YAML")
    assert not marker.exists()


# --------------------------------------------------------------------------- iteration


def test_iter_frames_order_and_contents(rec: Recording) -> None:
    frames = list(iter_frames(rec))
    assert len(frames) == len(rec.frames)
    t = np.array([f.t for f in frames])
    assert (np.diff(t) >= 0).all()
    assert [(f.sensor, f.frame) for f in frames] == list(
        zip(rec.frames["sensor"], rec.frames["frame"], strict=True))
    assert sum(f.M for f in frames) == len(rec.detections)
    lidar0 = frames[0]
    assert (lidar0.sensor, lidar0.frame, lidar0.M) == ("lidar", 0, 2)
    np.testing.assert_array_equal(lidar0.object_id, [7, 100])
    np.testing.assert_allclose(lidar0.z[0], [30.0, 0.0, -2.0, 0.0])
    assert lidar0.kind == "lidar" and lidar0.fov_deg == (-180.0, 180.0)
    assert frames[1].sensor == "radar" and frames[1].t == frames[0].t  # tie: table order
    with pytest.raises(ValueError):
        lidar0.z[0, 0] = 1.0  # read-only views of shared arrays


def test_iter_frames_empty_frames(rec: Recording) -> None:
    radar = [f for f in iter_frames(make_recording(radar_measures=POLAR))
             if f.sensor == "radar"]
    empty = [f for f in radar if f.M == 0]
    assert [f.frame for f in empty] == [k for k in range(len(radar)) if k % 4 == 3]
    assert all(f.z.shape == (0, 3) and f.object_id.shape == (0,) for f in empty)
    assert all(f.measures == POLAR for f in radar)


def test_iter_frames_ties_and_unsorted_table(rec: Recording) -> None:
    # a radar frame listed before the lidar frame of the same time keeps its place
    swapped = rec.frames.copy()
    swapped.iloc[[0, 1]] = swapped.iloc[[1, 0]].to_numpy()
    frames = list(iter_frames(dataclasses.replace(rec, frames=swapped)))
    assert [f.sensor for f in frames[:2]] == ["radar", "lidar"]
    # an in-memory table out of time order is iterated in time order, ties stable
    shuffled = rec.frames.sample(frac=1.0, random_state=np.random.default_rng(4))
    out = list(iter_frames(dataclasses.replace(rec, frames=shuffled)))
    t = [f.t for f in out]
    assert t == sorted(t)
    ties = [(f.sensor, f.frame) for f in out if f.t == rec.frames["t"].iloc[0]]
    first = shuffled[shuffled["t"] == rec.frames["t"].iloc[0]]
    assert ties == list(zip(first["sensor"], first["frame"], strict=True))


def test_iter_frames_measure_order_and_missing_object_id() -> None:
    rec = make_recording(lidar_measures=("vy", "y", "x"))
    rec.detections = rec.detections.drop(columns=["object_id"])
    frame = next(f for f in iter_frames(rec) if f.sensor == "lidar")
    assert frame.measures == ("vy", "y", "x")
    np.testing.assert_allclose(frame.z[0], [0.0, 0.0, 30.0])
    np.testing.assert_array_equal(frame.object_id, [-1, -1])


def test_odometry_rule(rec: Recording) -> None:
    rec.odometry = pd.DataFrame({"t": [1000.5, 1001.0, 1001.0, 1001.5],
                                 "speed": [10.0, 11.0, 12.0, 13.0],
                                 "yaw_rate": [0.1, 0.2, 0.3, 0.4]})
    speed, yaw = odometry_at(rec, [999.0, 1000.5, 1000.7, 1001.0, 1001.2, 1009.0, np.nan])
    np.testing.assert_array_equal(speed[:6], [10.0, 10.0, 10.0, 12.0, 12.0, 13.0])
    np.testing.assert_array_equal(yaw[:6], [0.1, 0.1, 0.1, 0.3, 0.3, 0.4])
    assert np.isnan(speed[6]) and np.isnan(yaw[6])
    assert odometry_at(rec, 1001.6)[0].shape == ()
    for f in iter_frames(rec):
        expected = odometry_at(rec, f.t)
        assert (f.speed_mps, f.yaw_rate_rps) == (float(expected[0]), float(expected[1]))
    assert next(iter(iter_frames(rec))).speed_mps == 10.0  # frame before all odometry


@pytest.mark.parametrize("lidar_velocity,radar_velocity", [
    ("relative", "over_ground"), ("over_ground", "relative"), ("relative_rate", "relative_rate")])
@pytest.mark.parametrize("radar_measures", [("x", "y", "vx", "vy"), POLAR])
def test_iter_frames_converts_velocities(lidar_velocity: str, radar_velocity: str,
                                         radar_measures: tuple[str, ...]) -> None:
    drive = Drive(yaw_rate_rps=0.25, ego_speed_mps=15.0, target_speed_mps=17.0)
    rec = make_recording(drive=drive, lidar_velocity=lidar_velocity,  # type: ignore[arg-type]
                         radar_velocity=radar_velocity,  # type: ignore[arg-type]
                         radar_measures=radar_measures, clutter_every=0)
    raw = rec.detections
    for f in iter_frames(rec):
        if f.M == 0:
            continue
        truth = drive.truth(np.array([f.t]))[0]
        if f.measures == POLAR:
            x, y, vx, vy = truth
            r = np.hypot(x, y)
            truth = np.array([r, np.arctan2(y, x), (x * vx + y * vy) / r])
        np.testing.assert_allclose(f.z[0], truth, atol=1e-9)
    # the stored values really are in the declared convention: R(-psi) v_T for over_ground
    if radar_velocity == "over_ground":
        radar = raw[raw["sensor"] == "radar"]
        t = radar["t"].to_numpy()
        pE, _, psi, _ = drive.ego(t)
        pT, vT, _, _ = drive.target(t)
        og = rot(-psi, vT)
        if radar_measures == POLAR:
            r = rot(-psi, pT - pE)
            e = r / np.linalg.norm(r, axis=1)[:, None]
            np.testing.assert_allclose(radar["range_rate"], (og * e).sum(axis=1), atol=1e-9)
        else:
            np.testing.assert_allclose(radar[["vx", "vy"]].to_numpy(), og, atol=1e-9)


def test_velocity_conversion_formulas() -> None:
    measures = ("x", "y", "vx", "vy")
    z = np.array([[10.0, 2.0, 1.0, -1.0], [5.0, -3.0, 0.0, 0.5]])
    speed, w = np.array([20.0, 10.0]), np.array([0.1, -0.2])
    rel = to_relative_rate(z, measures, "relative", speed, w)
    np.testing.assert_allclose(rel[:, 2], z[:, 2] + w * z[:, 1])
    np.testing.assert_allclose(rel[:, 3], z[:, 3] - w * z[:, 0])
    og = to_relative_rate(z, measures, "over_ground", speed, w)
    np.testing.assert_allclose(og[:, 2], z[:, 2] - speed + w * z[:, 1])
    np.testing.assert_allclose(og[:, 3], z[:, 3] - w * z[:, 0])
    np.testing.assert_array_equal(og[:, :2], z[:, :2])
    for conv in ("relative", "over_ground", "relative_rate"):
        back = from_relative_rate(to_relative_rate(z, measures, conv, speed, w),  # type: ignore[arg-type]
                                  measures, conv, speed, w)  # type: ignore[arg-type]
        np.testing.assert_allclose(back, z, atol=1e-12)
    polar = np.array([[10.0, 0.5, 2.0]])
    np.testing.assert_allclose(to_relative_rate(polar, POLAR, "relative", 20.0, 0.3), polar)
    np.testing.assert_allclose(to_relative_rate(polar, POLAR, "over_ground", 20.0, 0.3),
                               [[10.0, 0.5, 2.0 - 20.0 * np.cos(0.5)]])
    with pytest.raises(ValueError, match="needs"):
        to_relative_rate(z[:, [0, 2]], ("x", "vx"), "relative", 1.0, 0.1)


def test_iter_frames_large_recording() -> None:
    """A 6-minute drive: ~14,400 frames and 100,000 detections, every one delivered once."""
    rec = make_recording(duration_s=360.0, rtk_hz=10.0, radar_measures=POLAR,
                         radar_velocity="over_ground", lidar_velocity="relative")
    rng = np.random.default_rng(11)
    fr = rec.frames
    idx = np.sort(rng.integers(0, len(fr), 100_000))
    det = pd.DataFrame({"t": fr["t"].to_numpy()[idx], "sensor": fr["sensor"].to_numpy()[idx],
                        "frame": fr["frame"].to_numpy()[idx]})
    for col in ("x", "y", "vx", "vy", "range", "azimuth", "range_rate"):
        det[col] = rng.normal(size=len(det))
    rec = validate_recording(dataclasses.replace(rec, detections=det))
    n_frames = n_det = 0
    for f in iter_frames(rec):
        n_frames += 1
        n_det += f.M
    assert (n_frames, n_det) == (len(fr), 100_000)


def test_iter_frames_rejects_inconsistent_in_memory_recording(rec: Recording) -> None:
    bad = dataclasses.replace(rec, frames=rec.frames.iloc[1:])
    with pytest.raises(RecordingError, match="missing from the frames table"):
        iter_frames(bad)  # raised at the call, before the first frame
