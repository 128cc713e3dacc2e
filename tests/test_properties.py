"""Property-based tests (hypothesis): random valid recordings and tracker configs work;
random corruptions of them are refused with a message, never with a traceback.

- Valid recordings are drawn from the spec itself (docs/recording.md), not
  from trackfw's writer: 1-3 sensors with arbitrary names, kinds, Cartesian or polar
  ``measures``, any ``velocity`` convention their measures allow, any epoch, ties in
  ``t``, frames without detections, frame counters that do not start at 0, optional
  columns present or not, extra columns, each table as CSV or Parquet (written with
  pandas). They load and iterate.
- Corruptions (one random cell set to NaN, an infinity or text; two rows of different
  ``t`` swapped; one required column dropped) raise ``RecordingError`` naming the
  file, the column and, for a cell, its row. With ``on_invalid_rows="drop"`` the same
  corruptions give a recording that passes the strict checks again, or a
  ``RecordingError`` (when nothing valid is left), never anything else.
- Tracker configs (the fields of conf/tracker/paper.yaml and of the motion, gating,
  association and management options) build and run when every value is valid, and
  raise ``ConfigError`` naming the field when one is not; random garbage anywhere in
  the tree raises ``ConfigError`` or builds, never anything else.

Every test is derandomized (the same examples on every run) and small: the file runs
in well under 30 s.
"""

from __future__ import annotations

import logging
import math
import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
import pytest
import yaml
from hypothesis import HealthCheck, event, given, settings
from hypothesis import strategies as st
from recording_factory import make_recording

import trackfw
from trackfw import ConfigError, RecordingError, build_tracker, run_tracker
from trackfw.recording import (
    Recording,
    conversion_requirements,
    iter_frames,
    load_recording,
    validate_recording,
)

SETTINGS = settings(max_examples=30, deadline=None, derandomize=True, database=None,
                    suppress_health_check=[HealthCheck.too_slow,
                                           HealthCheck.function_scoped_fixture])
FAST = settings(SETTINGS, max_examples=30)

CARTESIAN = ("x", "y", "vx", "vy")
POLAR = ("range", "azimuth", "range_rate")
MEASURES = [("x", "y", "vx", "vy"), ("x", "y"), ("y", "x", "vy", "vx"), ("x", "y", "vx"),
            ("range", "azimuth", "range_rate"), ("range", "azimuth"), ("azimuth", "range")]
SENSOR_NAMES = ["lidar", "radar", "front_radar", "roof-lidar 2", "caméra", "7"]
REQUIRED = {"ego_rtk": ("t", "east", "north", "v_east", "v_north", "heading"),
            "target_rtk": ("t", "east", "north", "v_east", "v_north"),
            "odometry": ("t", "speed", "yaw_rate"),
            "frames": ("t", "sensor", "frame"),
            "detections": ("t", "sensor", "frame")}

# within the physical limits of the format (trackfw.physical: speeds up to 1e3 m/s)
finite = st.floats(-1e3, 1e3, allow_nan=False, allow_infinity=False)


# --------------------------------------------------------------------------- recordings


@dataclass
class Drawn:
    """A recording as it will be written: metadata mapping, tables, and storage."""

    meta: dict[str, Any]
    tables: dict[str, pd.DataFrame]
    formats: dict[str, str] = field(default_factory=dict)

    def measures(self, sensor: str) -> tuple[str, ...]:
        return tuple(self.meta["sensors"][sensor].get("measures", CARTESIAN))

    def write(self, root: Path) -> Path:
        root.mkdir(parents=True)
        (root / "recording.yaml").write_text(yaml.safe_dump(self.meta, sort_keys=False,
                                                            allow_unicode=True),
                                             encoding="utf-8")
        for name, df in self.tables.items():
            if self.formats.get(name, "csv") == "csv":
                df.to_csv(root / f"{name}.csv", index=False)
            else:
                df.to_parquet(root / f"{name}.parquet", index=False)
        return root


def _times(draw: st.DrawFn, n: int, t0: float, ties: bool = True) -> list[float]:
    """``n`` non-decreasing times from ``t0`` (ties allowed when ``ties``)."""
    steps = draw(st.lists(st.sampled_from([0.0, 0.01, 0.04, 0.1, 0.25]) if ties else
                          st.sampled_from([0.01, 0.04, 0.1, 0.25]), min_size=n, max_size=n))
    return [t0 + float(s) for s in np.cumsum(steps)]


@st.composite
def recordings(draw: st.DrawFn, csv_only: bool = False, full: bool = False) -> Drawn:
    """A valid recording. ``full``: every table present, with rows at two times at least
    (so that every corruption applies); ``csv_only``: every table stored as CSV."""
    t0 = draw(st.sampled_from([0.0, 1000.0, -50.0, 1.7e9]))
    names = draw(st.lists(st.sampled_from(SENSOR_NAMES), min_size=1, max_size=3, unique=True))
    sensors: dict[str, Any] = {}
    for name in names:
        measures = draw(st.sampled_from(MEASURES))
        velocity = draw(st.sampled_from(["relative_rate", "relative", "over_ground"]))
        if conversion_requirements(measures, velocity):  # type: ignore[arg-type]
            velocity = "relative_rate"
        lo = draw(st.floats(-180, -1))
        entry: dict[str, Any] = {
            "kind": draw(st.sampled_from(["lidar", "radar", "camera", "other"])),
            "rate_hz": draw(st.floats(0.5, 100)), "fov_deg": [lo, draw(st.floats(1, 180))],
            "max_range_m": draw(st.floats(1, 300))}
        if measures != CARTESIAN or draw(st.booleans()):
            entry["measures"] = list(measures)
        if velocity != "relative_rate" or draw(st.booleans()):
            entry["velocity"] = velocity
        sensors[name] = entry

    frames_rows: list[tuple[float, int, str, int]] = []
    for order, name in enumerate(names):
        n = draw(st.integers(2 if full and order == 0 else 1, 5))
        first = draw(st.integers(-3, 10**6))
        gaps = draw(st.lists(st.integers(1, 3), min_size=n, max_size=n))
        times = _times(draw, n, t0, ties=not (full and order == 0))
        for t, frame in zip(times, first + np.cumsum(gaps) - gaps[0], strict=True):
            frames_rows.append((t, order, name, int(frame)))
    frames_rows.sort()
    frames = pd.DataFrame({"t": [r[0] for r in frames_rows], "sensor": [r[2] for r in frames_rows],
                           "frame": [r[3] for r in frames_rows]})
    with_ids = draw(st.booleans())
    det: dict[str, list[Any]] = {c: [] for c in ("t", "sensor", "frame", *CARTESIAN, *POLAR,
                                                 "object_id")}
    for t, _, name, frame in frames_rows:
        measures = tuple(sensors[name].get("measures", CARTESIAN))
        for _ in range(draw(st.integers(1 if full else 0, 2))):
            det["t"].append(t)
            det["sensor"].append(name)
            det["frame"].append(frame)
            for col in CARTESIAN + POLAR:
                if col in measures:
                    value = draw(st.floats(0, 200) if col == "range" else
                                 st.floats(-3.1, 3.1) if col == "azimuth" else finite)
                else:
                    value = draw(st.sampled_from([math.nan, 1.5]))
                det[col].append(value)
            det["object_id"].append(draw(st.sampled_from([None, 3, 40])))
    detections = pd.DataFrame(det)
    detections["object_id"] = detections["object_id"].astype("Int64")
    used = [c for c in CARTESIAN + POLAR if any(c in tuple(s.get("measures", CARTESIAN))
                                               for s in sensors.values())]
    detections = detections[["t", "sensor", "frame", *used] +
                            (["object_id"] if with_ids else [])]
    if draw(st.booleans()):
        detections["comment"] = "extra column"

    n_ego = draw(st.integers(2 if full else 1, 6))
    te = _times(draw, n_ego, t0 - 0.5, ties=False)
    ego = pd.DataFrame({"t": te, **{c: draw(st.lists(finite, min_size=n_ego, max_size=n_ego))
                                    for c in ("east", "north", "v_east", "v_north")},
                        "heading": draw(st.lists(st.floats(-10, 10), min_size=n_ego,
                                                 max_size=n_ego))})
    if draw(st.booleans()):
        ego["yaw_rate"] = 0.05
    if draw(st.booleans()):  # an exact repeat of a sample is allowed
        ego = pd.concat([ego.iloc[:1], ego], ignore_index=True)
    n_odo = draw(st.integers(2 if full else 1, 4))
    odometry = pd.DataFrame({"t": _times(draw, n_odo, t0, ties=False),
                             "speed": draw(st.lists(st.floats(0, 60), min_size=n_odo,
                                                    max_size=n_odo)),
                             "yaw_rate": 0.0})
    tables = {"ego_rtk": ego, "odometry": odometry, "frames": frames, "detections": detections}
    meta: dict[str, Any] = {"format": "trackfw-recording", "version": 1,
                            "name": draw(st.sampled_from(["drive", "2024-05-01 run 3"])),
                            "sensors": sensors}
    if draw(st.booleans()):
        meta["ego"] = {"rtk_antenna_m": [draw(st.floats(-3, 3)), draw(st.floats(-1, 1))]}
    if full or draw(st.booleans()):
        ids = draw(st.lists(st.integers(0, 3), min_size=1, max_size=2, unique=True))
        n_t = draw(st.integers(2 if full else 1, 4))
        tt = _times(draw, n_t, t0, ties=False)
        target = pd.DataFrame([{"t": t, "target_id": i, "east": 1.0 + i, "north": 2.0,
                                "v_east": 20.0, "v_north": 0.0, "heading": 0.1}
                               for t in tt for i in ids])
        if ids == [0] and draw(st.booleans()):
            target = target.drop(columns=["target_id"])
        tables["target_rtk"] = target
        meta["targets"] = {int(ids[0]): {"reference_offset_m": [-1.0, 0.0]}}
    if csv_only:
        formats = {name: "csv" for name in tables}
    else:
        formats = {name: draw(st.sampled_from(["csv", "parquet"])) for name in tables}
    return Drawn(meta, tables, formats)


def _check_loaded(rec: Recording, drawn: Drawn) -> None:
    assert set(rec.sensors) == set(drawn.meta["sensors"])
    assert len(rec.frames) == len(drawn.tables["frames"])
    frames = list(iter_frames(rec))
    assert len(frames) == len(rec.frames)
    assert sum(f.z.shape[0] for f in frames) == len(rec.detections)
    assert all(np.diff([f.t for f in frames]) >= 0)
    for f in frames:
        assert f.z.shape[1] == len(drawn.measures(f.sensor))
        assert np.isfinite(f.z).all()


@SETTINGS
@given(drawn=recordings())
def test_valid_recording_loads_and_iterates(tmp_path_factory: pytest.TempPathFactory,
                                            drawn: Drawn) -> None:
    root = drawn.write(tmp_path_factory.mktemp("valid") / "rec")
    rec = load_recording(root)
    _check_loaded(rec, drawn)
    assert len(rec.detections) == len(drawn.tables["detections"])
    # the drop policy changes nothing in a valid recording
    again = load_recording(root, on_invalid_rows="drop")
    for table in ("ego_rtk", "odometry", "frames", "detections"):
        pd.testing.assert_frame_equal(getattr(again, table), getattr(rec, table))


# --------------------------------------------------------------------------- corruptions


@dataclass(frozen=True)
class Corruption:
    kind: str                   # "cell" | "swap" | "drop_column"
    table: str
    column: str
    row: int | None = None      # the corrupted cell's row (cells only)
    value: str = ""


@st.composite
def corruptions(draw: st.DrawFn, drawn: Drawn, kind: str, table: str) -> Corruption:
    """One corruption of ``kind`` in ``table`` that makes ``drawn`` invalid."""
    df = drawn.tables[table]
    required = list(REQUIRED[table])
    if table == "target_rtk" and "target_id" in df.columns:
        required.append("target_id")
    if table == "detections":
        required += sorted({c for s in set(df["sensor"]) for c in drawn.measures(s)})
    if kind == "drop_column":  # target_id is optional: without it every row is target 0
        return Corruption(kind, table, draw(st.sampled_from(
            [c for c in required if c != "target_id"])))
    if kind == "cell":
        col = draw(st.sampled_from(required))
        rows = list(range(len(df)))
        if table == "detections" and col not in REQUIRED["detections"]:
            rows = [i for i in rows if col in drawn.measures(df["sensor"].iloc[i])]
        value = draw(st.sampled_from(["", "inf", "-inf", "abc", "1,5", "12.5 m", "--"]))
        return Corruption(kind, table, col, draw(st.sampled_from(rows)), value)
    t = df["t"].to_numpy()
    i = draw(st.integers(0, len(t) - 2))
    later = [j for j in range(i + 1, len(t)) if t[j] > t[i]]
    if not later:  # t[i] is the last value: swap the first row with a later one instead
        i = 0
        later = [j for j in range(1, len(t)) if t[j] > t[0]]
    return Corruption(kind, table, "t", value=str((i, draw(st.sampled_from(later)))))


TABLES = ("ego_rtk", "target_rtk", "odometry", "frames", "detections")
PER_CASE = settings(SETTINGS, max_examples=5)


def _apply(root: Path, c: Corruption) -> None:
    """Apply the corruption to ``root/<table>.csv`` (cells rewritten as text)."""
    path = root / f"{c.table}.csv"
    df = pd.read_csv(path, dtype=str, keep_default_na=False)
    if c.kind == "cell":
        assert c.row is not None
        df.loc[c.row, c.column] = c.value
    elif c.kind == "swap":
        i, j = (int(v) for v in c.value.strip("()").split(","))
        order = list(range(len(df)))
        order[i], order[j] = j, i
        df = df.iloc[order]
    else:
        df = df.drop(columns=[c.column])
    df.to_csv(path, index=False)


@pytest.mark.parametrize("table", TABLES)
@pytest.mark.parametrize("kind", ["cell", "swap", "drop_column"])
@PER_CASE
@given(data=st.data(), drawn=recordings(csv_only=True, full=True))
def test_corrupted_recording_is_refused(tmp_path_factory: pytest.TempPathFactory, kind: str,
                                        table: str, data: st.DataObject, drawn: Drawn) -> None:
    c = data.draw(corruptions(drawn, kind, table), label="corruption")
    event(f"{c.kind} in {c.table}")
    root = drawn.write(tmp_path_factory.mktemp("bad") / "rec")
    _apply(root, c)
    with pytest.raises(RecordingError) as info:   # never any other exception
        load_recording(root)
    err = info.value
    assert Path(err.file).name == f"{c.table}.csv", (str(err), c)
    assert str(err).startswith(str(root / f"{c.table}.csv")), str(err)
    assert err.column == c.column, (str(err), c)
    if c.kind == "cell":
        assert err.row == c.row, (str(err), c)
    if c.kind == "swap":
        assert "t decreases" in str(err)
    assert "\n" not in str(err)


@pytest.mark.parametrize("table", TABLES)
@pytest.mark.parametrize("kind", ["cell", "swap"])
@PER_CASE
@given(data=st.data(), drawn=recordings(csv_only=True, full=True))
def test_drop_policy_returns_a_valid_recording(tmp_path_factory: pytest.TempPathFactory,
                                               caplog: pytest.LogCaptureFixture, kind: str,
                                               table: str, data: st.DataObject,
                                               drawn: Drawn) -> None:
    c = data.draw(corruptions(drawn, kind, table), label="corruption")
    event(f"{c.kind} in {c.table}")
    root = drawn.write(tmp_path_factory.mktemp("drop") / "rec")
    _apply(root, c)
    caplog.clear()
    with caplog.at_level(logging.WARNING, logger="trackfw.recording.load"):
        try:
            rec = load_recording(root, on_invalid_rows="drop")
        except RecordingError as err:   # nothing valid left: a table or a sensor emptied
            assert "no rows" in str(err) or "has no frame" in str(err), str(err)
            event("nothing left")
            return
    assert len(getattr(rec, c.table)) < len(drawn.tables[c.table])
    dropped = [r.getMessage() for r in caplog.records if r.levelno == logging.WARNING]
    assert any(m.startswith(str(root / f"{c.table}.csv") + ": dropped ") for m in dropped)
    checked = validate_recording(rec)   # what is left passes the strict checks
    assert len(list(iter_frames(checked))) == len(rec.frames)


def test_drop_policy_keeps_the_most_rows_in_time_order(tmp_path: Path) -> None:
    rec = make_recording(duration_s=1.0)
    root = tmp_path / "rec"
    from trackfw.recording import write_recording

    write_recording(rec, root, "csv")
    odo = pd.read_csv(root / "odometry.csv")
    t = odo["t"].to_numpy().copy()
    t[10] = t[-1] + 5.0            # one spike: only that row is dropped, not all after it
    odo["t"] = t
    odo.to_csv(root / "odometry.csv", index=False)
    loaded = load_recording(root, on_invalid_rows="drop")
    assert len(loaded.odometry) == len(odo) - 1
    assert 10 not in set(np.flatnonzero(np.isin(odo["t"], loaded.odometry["t"])))


def test_bad_policy_is_a_value_error(tmp_path: Path) -> None:
    with pytest.raises(ValueError, match="on_invalid_rows"):
        load_recording(tmp_path, on_invalid_rows="ignore")  # type: ignore[arg-type]


# --------------------------------------------------------------------------- safety


def test_yaml_python_tag_is_refused_and_not_run(tmp_path: Path) -> None:
    root = tmp_path / "rec"
    from trackfw.recording import write_recording

    write_recording(make_recording(duration_s=0.5), root, "csv")
    marker = tmp_path / "executed"
    meta = root / "recording.yaml"
    meta.write_text(meta.read_text() +
                    f"hook: !!python/object/apply:os.system ['touch {marker}']\n"
                    "obj: !!python/object:pathlib.PurePosixPath {}\n")
    with pytest.raises(RecordingError) as info:
        load_recording(root)
    assert "recording.yaml" in str(info.value) and "not valid YAML" in str(info.value)
    assert not marker.exists()


UNSAFE = re.compile(r"\bpickle\b|\byaml\.load\(|\byaml\.unsafe_load|\bUnsafeLoader\b|"
                    r"\bFullLoader\b|(?<![\w.])eval\(|(?<![\w.])exec\(|allow_pickle\s*=\s*True|"
                    r"read_pickle|\bmarshal\b|\bshelve\b")


def test_trackfw_never_unpickles_or_evaluates() -> None:
    package = Path(trackfw.__file__).parent
    hits = [f"{path.relative_to(package)}:{i}: {line.strip()}"
            for path in sorted(package.rglob("*.py"))
            for i, line in enumerate(path.read_text(encoding="utf-8").splitlines(), 1)
            if UNSAFE.search(line)]
    assert not hits, hits


# --------------------------------------------------------------------------- configs

_FRAMES = list(iter_frames(make_recording(duration_s=0.6, noise_std_m=0.1, seed=5)))

pos = st.floats(1e-3, 10.0)
unit = st.floats(0.01, 0.99)
non_positive = st.sampled_from([0.0, -1.0, -1e-9, math.nan, -math.inf])
not_a_number = st.sampled_from(["abc", None, [1.0], {"a": 1}])


def _variances(draw: st.DrawFn, n: int, zero_ok: bool) -> list[float]:
    return draw(st.lists(st.floats(0.0 if zero_ok else 1e-3, 10.0), min_size=n, max_size=n))


def _bad_variances(draw: st.DrawFn, n: int, zero_ok: bool) -> list[Any]:
    good = _variances(draw, n, zero_ok)
    bad = draw(st.sampled_from([-1.0, math.nan, math.inf] + ([] if zero_ok else [0.0])))
    good[draw(st.integers(0, n - 1))] = bad
    return draw(st.sampled_from([good, []]))


BROKEN = [None, "motion", "cost", "sensors", "gate", "associator", "manager", "ego", "extra"]


@st.composite
def tracker_configs(draw: st.DrawFn, broken: str | None = None,
                    ) -> tuple[dict[str, Any], tuple[str, ...] | None]:
    """A tracker config with the ``broken`` part made invalid (None: all valid) and what
    the error must name."""
    expect: tuple[str, ...] | None = None

    def bad(part: str) -> bool:
        return broken == part

    # motion: the paper's constant velocity with sensor noise, or white-noise models
    motion_kind = draw(st.sampled_from(["cv", "cv_wna", "ca"]))
    motion: dict[str, Any] = {"_target_": "trackfw.motion.ConstantVelocity" if motion_kind != "ca"
                              else "trackfw.motion.ConstantAcceleration"}
    if motion_kind != "cv":
        motion["process_noise"] = draw(st.sampled_from(["continuous_white_noise",
                                                        "discrete_white_noise"]))
        motion["accel_noise_psd"] = draw(pos)
    if bad("motion"):
        what = draw(st.sampled_from(["psd", "choice"]))
        if what == "psd":
            motion["process_noise"] = "continuous_white_noise"
            motion["accel_noise_psd"] = draw(non_positive | not_a_number)
            expect = ("tracker.motion", "accel_noise_psd")
        else:
            motion["process_noise"] = draw(st.sampled_from(["white", "", "Sensor"]))
            expect = ("tracker.motion", "process_noise")

    cost = {"_target_": "trackfw.association.MahalanobisCost",
            "covariance": draw(st.sampled_from(["predicted", "innovation"]))}
    if bad("cost"):
        cost["covariance"] = draw(st.sampled_from(["mahalanobis", "", "Predicted"]))
        expect = ("tracker.cost", "covariance")

    sensors: dict[str, Any] = {}
    for name in ("lidar", "radar"):
        sensors[name] = {"_target_": "trackfw.sensors.LinearSensor",
                         "measurement_noise_var": _variances(draw, 4, zero_ok=False)}
        if motion_kind == "cv" or draw(st.booleans()):
            sensors[name]["process_noise_var"] = _variances(draw, 4 if motion_kind != "ca" else 6,
                                                            zero_ok=True)
        if draw(st.booleans()):
            sensors[name]["unmeasured_var"] = draw(st.floats(1.0, 1e4))
    if bad("sensors"):
        name = draw(st.sampled_from(["lidar", "radar"]))
        what = draw(st.sampled_from(["measurement_noise_var", "process_noise_var",
                                     "unmeasured_var"]))
        if what == "measurement_noise_var":
            sensors[name][what] = _bad_variances(draw, 4, zero_ok=False)
        elif what == "process_noise_var":
            sensors[name][what] = _bad_variances(draw, 4, zero_ok=True)
        else:
            sensors[name][what] = draw(non_positive | not_a_number)
        expect = (f"tracker.sensors.{name}", what)

    assoc_kind = draw(st.sampled_from(["gnn", "nn", "pda"]))
    gate: dict[str, Any]
    if assoc_kind == "pda":
        p = draw(unit)
        associator: dict[str, Any] = {
            "_target_": "trackfw.association.ProbabilisticDataAssociation",
            "detection_probability": draw(st.floats(0.05, 1.0)), "gate_probability": p,
            "clutter_density": draw(st.floats(1e-8, 1e-2))}
        gate = {"_target_": "trackfw.gating.ChiSquareGate", "probability": p,
                "covariance": "innovation"}
    else:
        associator = ({"_target_": "trackfw.association.GlobalNearestNeighbour",
                       "gate": draw(st.sampled_from(["after", "before"]))}
                      if assoc_kind == "gnn" else
                      {"_target_": "trackfw.association.NearestNeighbour"})
        if draw(st.booleans()):
            gate = {"_target_": "trackfw.gating.ChiSquareGate", "probability": draw(unit),
                    "covariance": draw(st.sampled_from(["predicted", "innovation"]))}
            if draw(st.booleans()):
                gate["dof"] = draw(st.integers(1, 6))
        else:
            gate = {"_target_": "trackfw.gating.EuclideanGate",
                    "max_distance_m": draw(st.floats(0.1, 50))}
    if bad("associator"):
        if assoc_kind == "pda":
            what = draw(st.sampled_from(["detection_probability", "gate_probability",
                                         "clutter_density"]))
            associator[what] = draw(st.sampled_from([0.0, -0.5, math.nan, "high"] +
                                                    ([] if what == "clutter_density"
                                                     else [1.5])))
        elif assoc_kind == "gnn":
            what = "gate"
            associator[what] = draw(st.sampled_from(["first", "", None]))
        else:
            what = "max_pairs"   # not a field of NearestNeighbour: extra="forbid"
            associator[what] = 3
        expect = ("tracker.associator", what)
    if bad("gate"):
        if gate["_target_"].endswith("ChiSquareGate"):
            what = draw(st.sampled_from(["probability", "dof"]))
            gate[what] = (draw(st.sampled_from([1.5, 1.0, 0.0, -0.1, math.nan, "0.9x"]))
                          if what == "probability" else draw(st.sampled_from([0, -2, 1.5])))
        else:
            what = "max_distance_m"
            gate[what] = draw(non_positive | not_a_number)
        expect = ("tracker.gate", what)

    manager: dict[str, Any]
    if draw(st.booleans()):
        manager = {"_target_": "trackfw.management.PaperManagement"}
    else:
        window = draw(st.integers(1, 8))
        manager = {"_target_": "trackfw.management.MOfNManagement",
                   "confirm_hits": draw(st.integers(1, window)), "confirm_window": window,
                   "max_misses": draw(st.integers(1, 10)), "max_coast_s": draw(st.floats(0.05, 5))}
    if bad("manager"):
        if manager["_target_"].endswith("PaperManagement"):
            manager["max_misses"] = 2   # the paper's has no parameters
            expect = ("tracker.manager", "max_misses")
        else:
            what = draw(st.sampled_from(["confirm_hits", "confirm_window", "max_misses",
                                         "max_coast_s", "hits > window"]))
            if what == "hits > window":
                manager["confirm_hits"] = manager["confirm_window"] + 1
                what = "confirm_hits"
            elif what == "max_coast_s":
                manager[what] = draw(st.sampled_from([0, -1, math.nan, "three"]))
            else:
                manager[what] = draw(st.sampled_from([0, -1, 0.5, 63, "three"]))
            expect = ("tracker.manager", what)

    ego = {"_target_": draw(st.sampled_from(["trackfw.ego.PaperEgoCompensation",
                                             "trackfw.ego.ExactEgoCompensation"]))}
    if bad("ego"):
        ego["_target_"] = draw(st.sampled_from(["trackfw.ego.Nope", "nodots", "trackfw.nope.X"]))
        expect = ("tracker.ego._target_",)

    config: dict[str, Any] = {"_target_": "trackfw.Tracker", "motion": motion, "ego": ego,
                              "cost": cost, "gate": gate, "associator": associator,
                              "manager": manager, "sensors": sensors}
    if bad("extra"):
        where = draw(st.sampled_from(["gate", "cost", "root"]))
        if where == "root":
            config["gating"] = {"probability": 0.9}
            expect = ("tracker", "gating")
        else:
            config[where]["probabilty"] = 0.9
            expect = (f"tracker.{where}", "probabilty")
    return config, expect


@pytest.mark.parametrize("broken", BROKEN)
@given(data=st.data())
@settings(SETTINGS, max_examples=6)
def test_tracker_config_builds_and_runs_or_names_the_field(broken: str | None,
                                                           data: st.DataObject) -> None:
    config, expect = data.draw(tracker_configs(broken), label="config")
    event("valid" if expect is None else f"invalid {expect[0]}")
    if expect is None:
        tracker = build_tracker(config)
        tracks, out = run_tracker(tracker, _FRAMES)
        assert len(out) == len(_FRAMES)
        assert np.isfinite(tracks[["x", "y", "vx", "vy"]].to_numpy()).all()
        return
    with pytest.raises(ConfigError) as info:
        build_tracker(config)
    message = str(info.value)
    for part in expect:
        assert part in message, (part, message)
    assert "\n" not in message


# No "." in garbage text: a relative import path as ``_target_`` ("..x") is the known
# bug of test_relative_import_path_as_target_is_a_config_error.
garbage = st.one_of(st.none(), st.booleans(), st.integers(-10, 10),
                    st.floats(allow_nan=True, allow_infinity=True),
                    st.text(st.characters(blacklist_characters="."), max_size=5),
                    st.lists(st.floats(-2, 2), max_size=6), st.dictionaries(
                        st.sampled_from(["a", "_target_", "probability"]),
                        st.integers(0, 2), max_size=2))


@FAST
@given(data=st.data(), case=tracker_configs())
def test_garbage_anywhere_in_a_config_is_a_config_error(
        data: st.DataObject, case: tuple[dict[str, Any], tuple[str, ...] | None]) -> None:
    config, _ = case
    paths: list[tuple[str, ...]] = []

    def walk(node: Any, path: tuple[str, ...]) -> None:
        if isinstance(node, dict):
            for k, v in node.items():
                paths.append((*path, k))
                walk(v, (*path, k))
    walk(config, ())
    path = data.draw(st.sampled_from(paths), label="path")
    value = data.draw(garbage, label="value")
    node = config
    for key in path[:-1]:
        node = node[key]
    node[path[-1]] = value
    try:
        build_tracker(config)
    except ConfigError as err:
        assert "\n" not in str(err)


def test_relative_import_path_as_target_is_a_config_error() -> None:
    with pytest.raises(ConfigError):
        build_tracker({"_target_": "trackfw.Tracker", "gate": {"_target_": "..x"},
                       "sensors": {}})
