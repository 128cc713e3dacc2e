"""Tests of trackfw.evaluation: target selection, MSE and availability tables."""

from __future__ import annotations

import logging

import numpy as np
import pandas as pd
import pytest
from pydantic import ValidationError

from trackfw.errors import TrackfwError
from trackfw.evaluation import (
    PER_FRAME_COLUMNS,
    EvaluationConfig,
    availability_table,
    evaluate_sensors,
    evaluate_source,
    format_mse_table,
    format_significant,
    match_target,
    mse_table,
    over_ground_velocity,
    sensor_objects,
)
from trackfw.recording import Recording, SensorInfo, validate_recording

# ---------------------------------------------------------------------------------------
# match_target


def _gt(F: int, x: float = 20.0, y: float = 0.0) -> np.ndarray:
    g = np.zeros((F, 4))
    g[:, 0], g[:, 1] = x, y
    return g


def _moving(x: float, y: float) -> list[float]:
    """Relative_rate velocity 0: with the ego at 10 m/s and no yaw rate, it is moving."""
    return [x, y, 0.0, 0.0]


def test_nearest_non_static_is_chosen() -> None:
    F = 2
    speed = np.full(F, 10.0)  # ego at 10 m/s: an object with relative velocity 0 moves
    obj_frame = np.array([0, 0, 0, 1, 1])
    obj_state = np.array([
        _moving(23.0, 0.0), _moving(20.5, 0.5), _moving(18.0, 0.0),
        _moving(19.0, 0.0), _moving(21.5, 0.0),
    ])
    found, est = match_target(np.arange(F) * 0.1, obj_frame, obj_state, _gt(F),
                              speed, np.zeros(F))
    assert found.tolist() == [True, True]
    np.testing.assert_array_equal(est[0], obj_state[1])
    np.testing.assert_array_equal(est[1], obj_state[3])


def test_object_order_does_not_matter() -> None:
    rng = np.random.default_rng(7)
    F, K = 30, 200
    obj_frame = rng.integers(0, F, K)
    obj_state = np.column_stack([rng.uniform(15, 25, K), rng.uniform(-5, 5, K),
                                 rng.normal(0, 3, K), rng.normal(0, 3, K)])
    args = (np.arange(F) * 0.1, _gt(F), np.full(F, 5.0), rng.normal(0, 0.1, F))
    found, est = match_target(args[0], obj_frame, obj_state, *args[1:])
    perm = rng.permutation(K)
    found_p, est_p = match_target(args[0], obj_frame[perm], obj_state[perm], *args[1:])
    np.testing.assert_array_equal(found, found_p)
    np.testing.assert_array_equal(est, est_p)
    # brute force per frame
    sp, om = args[2], args[3]
    for f in range(F):
        k = np.flatnonzero(obj_frame == f)
        v = over_ground_velocity(obj_state[k], np.full(k.size, sp[f]), np.full(k.size, om[f]))
        d = np.hypot(obj_state[k, 0] - 20.0, obj_state[k, 1])
        ok = (np.hypot(v[:, 0], v[:, 1]) >= 1.5) & (d <= 4.0)
        if ok.any():
            assert found[f]
            np.testing.assert_array_equal(est[f], obj_state[k[ok][np.argmin(d[ok])]])
        else:
            assert not found[f]


def test_static_object_ignored_even_if_nearer() -> None:
    # ego at 10 m/s straight: an object with relative_rate vx = -10 stands still.
    speed = np.array([10.0])
    obj_state = np.array([[20.0, 0.0, -10.0, 0.0],   # static, exactly at the gt
                          [22.0, 0.0, -2.0, 0.0]])   # moving at 8 m/s over ground
    found, est = match_target([0.0], [0, 0], obj_state, _gt(1), speed, [0.0])
    assert found[0]
    np.testing.assert_array_equal(est[0], obj_state[1])


def test_static_rule_uses_yaw_rate() -> None:
    # A fixed world point seen from an ego turning at omega with speed s has
    # dr/dt = (-s, 0) + omega * (y, -x); over-ground velocity must come out 0.
    s, om = 8.0, 0.2
    x, y = 15.0, 3.0
    fixed = np.array([[x, y, -s + om * y, -om * x]])
    np.testing.assert_allclose(over_ground_velocity(fixed, np.array([s]), np.array([om])),
                               [[0.0, 0.0]], atol=1e-12)
    gt = np.array([[x, y, 0.0, 0.0]])
    found, _ = match_target([0.0], [0], fixed, gt, [s], [om])
    assert not found[0]
    found, _ = match_target([0.0], [0], fixed, gt, [s], [om], static_speed_mps=0.0)
    assert found[0]


def test_gate_respected() -> None:
    obj_state = np.array([_moving(24.5, 0.0)])
    found, est = match_target([0.0], [0], obj_state, _gt(1), [10.0], [0.0])
    assert not found[0] and np.isnan(est).all()
    found, _ = match_target([0.0], [0], obj_state, _gt(1), [10.0], [0.0], gate_m=5.0)
    assert found[0]
    found, _ = match_target([0.0], [0], np.array([_moving(24.0, 0.0)]), _gt(1), [10.0], [0.0])
    assert found[0]  # at exactly gate_m: accepted


def test_empty_frames_and_no_objects() -> None:
    F = 3
    found, est = match_target(np.arange(F), [1], np.array([_moving(20.0, 0.0)]), _gt(F),
                              np.full(F, 10.0), np.zeros(F))
    assert found.tolist() == [False, True, False]
    assert np.isnan(est[[0, 2]]).all()
    found, est = match_target(np.arange(F), np.zeros(0, dtype=int), np.zeros((0, 4)), _gt(F),
                              np.full(F, 10.0), np.zeros(F))
    assert not found.any() and est.shape == (F, 4) and np.isnan(est).all()
    found, est = match_target([], np.zeros(0, dtype=int), np.zeros((0, 4)), np.zeros((0, 4)),
                              [], [])
    assert found.shape == (0,) and est.shape == (0, 4)


def test_nan_ground_truth_frames_excluded() -> None:
    F = 3
    gt = _gt(F)
    gt[1] = np.nan
    obj_frame = np.array([0, 1, 2])
    obj_state = np.array([_moving(20.0, 0.0)] * 3)
    found, est = match_target(np.arange(F), obj_frame, obj_state, gt, np.full(F, 10.0),
                              np.zeros(F))
    assert found.tolist() == [True, False, True]
    assert np.isnan(est[1]).all()


def test_nan_position_never_chosen_nan_velocity_not_static() -> None:
    obj_state = np.array([[np.nan, 0.0, 0.0, 0.0], [21.0, 0.0, np.nan, np.nan]])
    found, est = match_target([0.0], [0, 0], obj_state, _gt(1), [10.0], [0.0])
    assert found[0] and est[0, 0] == 21.0


def test_ties_go_to_first_object() -> None:
    obj_state = np.array([_moving(21.0, 0.0), _moving(19.0, 0.0)])
    _, est = match_target([0.0], [0, 0], obj_state, _gt(1), [10.0], [0.0])
    assert est[0, 0] == 21.0


@pytest.mark.parametrize("kwargs, match", [
    ({"obj_frame": [3]}, "outside"),
    ({"obj_frame": [-1]}, "outside"),
    ({"obj_frame": [0.0]}, "integers"),
    ({"gt": np.zeros((2, 3))}, "gt must have shape"),
    ({"speed": np.zeros(3)}, "speed"),
    ({"obj_state": np.zeros((1, 3))}, "obj_state"),
    ({"gate_m": 0.0}, "gate_m"),
])
def test_bad_inputs_raise(kwargs: dict[str, object], match: str) -> None:
    args: dict[str, object] = {
        "frame_t": [0.0, 0.1], "obj_frame": [0], "obj_state": np.array([_moving(20.0, 0.0)]),
        "gt": _gt(2), "speed": np.zeros(2), "yaw_rate": np.zeros(2),
    }
    args.update(kwargs)
    with pytest.raises(ValueError, match=match):
        match_target(**args)  # type: ignore[arg-type]


# ---------------------------------------------------------------------------------------
# EvaluationConfig


def test_config_defaults_and_validation() -> None:
    cfg = EvaluationConfig()
    assert cfg.gate_m == 4.0 and cfg.static_speed_mps == 1.5
    assert EvaluationConfig(static_speed_mps=0.0).static_speed_mps == 0.0
    with pytest.raises(ValidationError, match="gate_m"):
        EvaluationConfig(gate_m=0.0)
    with pytest.raises(ValidationError, match="static_speed_mps"):
        EvaluationConfig(static_speed_mps=-1.0)
    with pytest.raises(ValidationError, match="gate"):
        EvaluationConfig(gate=3.0)  # type: ignore[call-arg]
    with pytest.raises(ValidationError):
        cfg.gate_m = 2.0  # type: ignore[misc]


# ---------------------------------------------------------------------------------------
# tables


def _rows(scenario: str, source: str, run: str, t: list[float], found: list[bool],
          est: list[list[float]], gt: list[list[float]]) -> pd.DataFrame:
    e = np.array(est, dtype=float)
    g = np.array(gt, dtype=float)
    return pd.DataFrame({
        "scenario": scenario, "source": source, "run": run, "t": t, "target_id": 0,
        "found": found, "x": e[:, 0], "y": e[:, 1], "vx": e[:, 2], "vy": e[:, 3],
        "gt_x": g[:, 0], "gt_y": g[:, 1], "gt_vx": g[:, 2], "gt_vy": g[:, 3],
    })


N4 = [np.nan] * 4
Z4 = [0.0] * 4


def _per_frame() -> pd.DataFrame:
    # scenario "hw": radar in two runs, lidar in one; scenario "bend": fusion only.
    return pd.concat([
        _rows("hw", "lidar", "r1", [0.0, 0.1, 0.2], [True, True, False],
              [[1.0, 0.0, 0.0, 0.0], [0.0, 2.0, 0.0, 0.0], N4], [Z4, Z4, Z4]),
        _rows("hw", "radar", "r1", [0.0, 0.5, 1.0, 1.5], [True, False, False, True],
              [[10.0, 1.0, 0.5, 0.0], N4, N4, [12.0, 1.0, 1.0, 0.0]],
              [[11.0, 1.0, 0.0, 0.0], Z4, Z4, [10.0, 1.0, 0.0, 0.0]]),
        _rows("hw", "radar", "r2", [100.0, 100.5, 101.0, 101.5, 102.0],
              [False, True, True, False, False],
              [N4, [3.0, 0.0, 0.0, 0.0], [0.0, 0.0, 0.0, 0.0], N4, N4],
              [N4, Z4, Z4, Z4, N4]),
        _rows("bend", "fusion", "r3", [0.0, 1.0], [False, False], [N4, N4], [Z4, Z4]),
    ], ignore_index=True)


def test_mse_table_hand_computed() -> None:
    m = mse_table(_per_frame())
    assert list(m.columns) == ["scenario", "source", "component", "mse", "n"]
    assert m[["scenario", "source"]].drop_duplicates().values.tolist() == [
        ["hw", "radar"], ["hw", "lidar"], ["bend", "fusion"]]
    got = m.set_index(["scenario", "source", "component"])
    # radar, pooled over r1 (2 found) and r2 (2 found): x errors -1, 2, 3, 0
    assert got.loc[("hw", "radar", "x"), "mse"] == pytest.approx((1 + 4 + 9 + 0) / 4)
    assert got.loc[("hw", "radar", "x"), "n"] == 4
    assert got.loc[("hw", "radar", "y"), "mse"] == pytest.approx(0.0)
    assert got.loc[("hw", "radar", "vx"), "mse"] == pytest.approx((0.25 + 1.0) / 4)
    # lidar: x errors 1, 0; y errors 0, 2
    assert got.loc[("hw", "lidar", "x"), "mse"] == pytest.approx(0.5)
    assert got.loc[("hw", "lidar", "y"), "mse"] == pytest.approx(2.0)
    assert got.loc[("hw", "lidar", "vy"), "n"] == 2
    # fusion: nothing found
    assert pd.isna(got.loc[("bend", "fusion", "x"), "mse"])
    assert got.loc[("bend", "fusion", "x"), "n"] == 0


def test_mse_skips_nan_component() -> None:
    pf = _rows("s", "lidar", "r", [0.0, 1.0], [True, True],
               [[1.0, 1.0, np.nan, 0.0], [2.0, 1.0, 1.0, 0.0]], [Z4, Z4])
    got = mse_table(pf).set_index("component")
    assert got.loc["x", "mse"] == pytest.approx(2.5) and got.loc["x", "n"] == 2
    assert got.loc["vx", "mse"] == pytest.approx(1.0) and got.loc["vx", "n"] == 1


def test_availability_table_hand_computed() -> None:
    a = availability_table(_per_frame())
    assert list(a.columns) == ["scenario", "source", "availability", "longest_outage_s",
                               "n_frames", "n_found"]
    got = a.set_index(["scenario", "source"])
    # radar: r1 4 gt frames, 2 found; r2 3 gt frames (100.5..101.5), 2 found -> 4/7
    assert got.loc[("hw", "radar"), "availability"] == pytest.approx(4 / 7)
    assert got.loc[("hw", "radar"), "n_frames"] == 7
    # r1 outages: 0, 1.5, 0 ; r2: 0 (start 100.5), 0.5, 0.5 (end 101.5) -> 1.5
    assert got.loc[("hw", "radar"), "longest_outage_s"] == pytest.approx(1.5)
    # lidar: found at 0.0, 0.1, span ends at 0.2 -> gaps 0, 0.1, 0.1
    assert got.loc[("hw", "lidar"), "availability"] == pytest.approx(2 / 3)
    assert got.loc[("hw", "lidar"), "longest_outage_s"] == pytest.approx(0.1)
    # fusion: never found -> whole span
    assert got.loc[("bend", "fusion"), "availability"] == 0.0
    assert got.loc[("bend", "fusion"), "longest_outage_s"] == pytest.approx(1.0)


def test_availability_runs_are_separate() -> None:
    # Without the run column the two radar runs merge into one span: the outage from
    # t=1.5 to t=100.5 is then counted.
    pf = _per_frame().drop(columns="run")
    got = availability_table(pf).set_index(["scenario", "source"])
    assert got.loc[("hw", "radar"), "longest_outage_s"] == pytest.approx(99.0)


def test_availability_no_ground_truth() -> None:
    pf = _rows("s", "radar", "r", [0.0, 1.0], [False, False], [N4, N4], [N4, N4])
    got = availability_table(pf).iloc[0]
    assert np.isnan(got["availability"]) and np.isnan(got["longest_outage_s"])
    assert got["n_frames"] == 0


def test_format_mse_table() -> None:
    m = pd.DataFrame({
        "scenario": "hw", "component": ["x", "y", "vx", "vy"] * 4,
        "source": np.repeat(["fusion", "lidar", "gnn2", "radar"], 4),
        "mse": [0.39, 0.21, 0.19, 0.27, 0.55, 0.16, 0.28, 0.31, 1, 2, 3, np.nan,
                0.33, 0.43, 0.15, 0.25],
        "n": 10,
    })
    text = format_mse_table(m)
    lines = text.splitlines()
    assert lines[0] == "scenario: hw"
    assert lines[1].split() == ["Radar", "Lidar", "Fusion", "gnn2"]
    assert lines[2].split() == ["MSE", "on", "x", "0.3300", "0.5500", "0.3900", "1.000"]
    assert lines[5].split() == ["MSE", "on", "vy", "0.2500", "0.3100", "0.2700", "n/a"]
    assert len(lines) == 6
    two = format_mse_table(pd.concat([m, m.assign(scenario="bend")]), precision=3)
    assert "\n\nscenario: bend\n" in two and "0.330 " in two
    assert format_significant(28615.72) == "28616"
    assert format_significant(12.5) == "12.50"
    assert format_significant(0.000123456) == "0.0001235"


def test_missing_column_raises() -> None:
    with pytest.raises(ValueError, match="scenario"):
        mse_table(_per_frame().drop(columns="scenario"))


# ---------------------------------------------------------------------------------------
# integration with trackfw.recording


def _recording() -> Recording:
    """Ego heading north at 10 m/s; the target 20 m ahead, 1 m to the left, same velocity.

    Ground truth x=20, y=1, vx=vy=0, known from t=0.5 s (target RTK span 0.5..2.0 s).
    lidar (10 Hz, relative_rate): target at +(0.2, 0.1, 0.1, 0), a nearer static post and
    a far moving object; frames 5..7 (t 0.5..0.7) are empty. radar (5 Hz, over_ground):
    target at -(0.2, 0.1), and a static object exactly at the ground truth. pradar: polar.
    """
    t_rtk = np.arange(41) / 20.0
    ego = pd.DataFrame({"t": t_rtk, "east": 100.0, "north": 200.0 + 10.0 * t_rtk,
                        "v_east": 0.0, "v_north": 10.0, "heading": np.pi / 2})
    tt = t_rtk[t_rtk >= 0.5]
    target = pd.DataFrame({"t": tt, "east": 99.0, "north": 220.0 + 10.0 * tt, "v_east": 0.0,
                           "v_north": 10.0, "target_id": 0})
    odo = pd.DataFrame({"t": t_rtk, "speed": 10.0, "yaw_rate": 0.0})
    frames, det = [], []
    for k in range(21):
        t = k / 10.0
        frames.append(("lidar", k, t))
        if not 5 <= k <= 7:
            det += [("lidar", k, t, 20.2, 1.1, 0.1, 0.0), ("lidar", k, t, 19.9, 1.0, -10.0, 0.0),
                    ("lidar", k, t, 30.0, -3.0, 2.0, 0.0)]
    for k in range(11):
        t = k / 5.0
        frames += [("radar", k, t), ("pradar", k, t)]
        det += [("radar", k, t, 19.8, 0.9, 10.0, 0.0), ("radar", k, t, 20.0, 1.0, 0.0, 0.0)]
    fr = pd.DataFrame(frames, columns=["sensor", "frame", "t"]).sort_values("t", kind="stable")
    dt = pd.DataFrame(det, columns=["sensor", "frame", "t", "x", "y", "vx", "vy"])
    polar = fr[fr["sensor"] == "pradar"].assign(range=20.0, azimuth=0.05, range_rate=0.0)
    dt = pd.concat([dt, polar], ignore_index=True).sort_values("t", kind="stable")
    sensors = {
        "lidar": SensorInfo(kind="lidar", rate_hz=10.0, fov_deg=(-180.0, 180.0),
                            max_range_m=200.0),
        "radar": SensorInfo(kind="radar", rate_hz=5.0, fov_deg=(-28.0, 28.0),
                            max_range_m=200.0, velocity="over_ground"),
        "pradar": SensorInfo(kind="radar", rate_hz=5.0, fov_deg=(-28.0, 28.0),
                             max_range_m=200.0, measures=("range", "azimuth", "range_rate")),
    }
    rec = Recording(name="unit-run", sensors=sensors, ego_rtk=ego, odometry=odo,
                    detections=dt.reset_index(drop=True), frames=fr.reset_index(drop=True),
                    target_rtk=target)
    return validate_recording(rec)


def test_sensor_objects_converts_velocity() -> None:
    rec = _recording()
    frame_t, obj = sensor_objects(rec, "radar")
    np.testing.assert_allclose(frame_t, np.arange(11) / 5.0)
    assert list(obj.columns) == ["frame_index", "t", "x", "y", "vx", "vy", "object_id"]
    np.testing.assert_array_equal(obj["frame_index"], np.repeat(np.arange(11), 2))
    # over_ground (10, 0) -> relative_rate (0, 0); a static (0, 0) -> (-10, 0)
    np.testing.assert_allclose(obj[["vx", "vy"]].to_numpy()[:2], [[0.0, 0.0], [-10.0, 0.0]])
    assert (obj["object_id"] == -1).all()
    with pytest.raises(TrackfwError, match="measures"):
        sensor_objects(rec, "pradar")
    with pytest.raises(TrackfwError, match="no sensor 'camera'"):
        sensor_objects(rec, "camera")


def test_evaluate_recording_end_to_end(caplog: pytest.LogCaptureFixture) -> None:
    rec = _recording()
    with caplog.at_level(logging.WARNING, logger="trackfw.evaluation"):
        pf = evaluate_sensors(rec, config=EvaluationConfig())
    assert "pradar" in caplog.text
    assert list(pf.columns) == list(PER_FRAME_COLUMNS)
    assert set(pf["source"]) == {"lidar", "radar"} and (pf["run"] == "unit-run").all()
    lidar = pf[pf["source"] == "lidar"].reset_index(drop=True)
    assert len(lidar) == 21
    # ground truth: NaN before t=0.5, then (20, 1, 0, 0)
    assert lidar.loc[:4, ["gt_x", "gt_y", "gt_vx", "gt_vy"]].isna().all().all()
    np.testing.assert_allclose(lidar.loc[5:, ["gt_x", "gt_y", "gt_vx", "gt_vy"]],
                               np.tile([20.0, 1.0, 0.0, 0.0], (16, 1)), atol=1e-9)
    assert lidar["found"].tolist() == [False] * 8 + [True] * 13
    np.testing.assert_allclose(lidar.loc[8:, ["x", "y", "vx", "vy"]],
                               np.tile([20.2, 1.1, 0.1, 0.0], (13, 1)))

    pf["scenario"] = "straight"
    m = mse_table(pf).set_index(["source", "component"])
    assert m.loc[("lidar", "x"), "mse"] == pytest.approx(0.04)
    assert m.loc[("lidar", "y"), "mse"] == pytest.approx(0.01)
    assert m.loc[("lidar", "vx"), "mse"] == pytest.approx(0.01)
    assert m.loc[("lidar", "x"), "n"] == 13
    assert m.loc[("radar", "x"), "mse"] == pytest.approx(0.04)
    assert m.loc[("radar", "vx"), "mse"] == pytest.approx(0.0, abs=1e-12)
    assert m.loc[("radar", "x"), "n"] == 8  # radar frames t = 0.6, 0.8, ..., 2.0
    a = availability_table(pf).set_index("source")
    assert a.loc["lidar", "availability"] == pytest.approx(13 / 16)
    assert a.loc["lidar", "longest_outage_s"] == pytest.approx(0.3)
    assert a.loc["radar", "availability"] == 1.0
    assert a.loc["radar", "longest_outage_s"] == pytest.approx(0.2)
    assert format_mse_table(mse_table(pf)).splitlines()[1].split() == ["Radar", "Lidar"]

    # a tighter gate loses the lidar target (0.22 m away); a zero static threshold makes the
    # nearer static post the lidar target
    tight = evaluate_sensors(rec, ["lidar"], EvaluationConfig(gate_m=0.2))
    assert not tight["found"].any()
    loose = evaluate_sensors(rec, ["lidar"], EvaluationConfig(static_speed_mps=0.0))
    assert (loose.loc[loose["found"], "vx"] == -10.0).all()


def test_evaluate_source_tracker_output() -> None:
    rec = _recording()
    frame_t = np.array([0.0, 1.0, 1.5])
    objects = pd.DataFrame({"frame_index": [1, 1, 2], "x": [20.5, 40.0, 19.0],
                            "y": [1.0, 1.0, 1.0], "vx": [0.0, 0.0, 0.0], "vy": [0.0, 0.0, 0.0]})
    pf = evaluate_source("fusion", frame_t, objects, rec, target_id=0)
    assert pf["found"].tolist() == [False, True, True]
    np.testing.assert_allclose(pf["x"].to_numpy(), [np.nan, 20.5, 19.0])
    with pytest.raises(ValueError, match="frame_index"):
        evaluate_source("fusion", frame_t, objects.drop(columns="frame_index"), rec)
    with pytest.raises(TrackfwError, match="target_id"):
        evaluate_source("fusion", frame_t, objects, rec, target_id=3)
