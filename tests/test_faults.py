"""Sensor, clock and transport faults (trackfw.faults) and what the tracker does with them.

Each fault is checked on a small synthetic recording (does what it says, keeps
the recording valid, leaves its input alone); the frame sequencer is checked for its
drop counts and its reordering; then the tracker runs on a short simulated drive under
every fault of issue 7: its output never holds a NaN or an infinite value, and the
robust configuration (m_of_n management, gate-first GNN, chi-square gate on the
innovation) keeps the target in at least 99 % of the frames in which a healthy sensor
sees it. experiments/reliability/run.py measures the same on longer drives.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np
import pandas as pd
import pytest
from pydantic import ValidationError
from recording_factory import make_recording

from trackfw import SensorFrame, Tracker, faults
from trackfw.errors import ConfigError
from trackfw.evaluation import availability_when_seen
from trackfw.faults import (
    ArrivalDelay,
    ClockOffset,
    ClutterBurst,
    DuplicateFrames,
    OdometryGap,
    RecordingFault,
    SensorBlackout,
    TransportFault,
)
from trackfw.management import MOfNManagement
from trackfw.pipeline import RunResult, track_and_score
from trackfw.recording import iter_frames, odometry_at, validate_recording
from trackfw.sequencing import OosmConfig, SequenceCounts, sequence_frames
from trackfw.simulate import load_scenario, simulate

TABLES = ("ego_rtk", "target_rtk", "odometry", "detections", "frames")


def snapshot(rec) -> dict[str, pd.DataFrame]:
    return {name: getattr(rec, name).copy() for name in TABLES}


def assert_unchanged(rec, before: dict[str, pd.DataFrame]) -> None:
    for name in TABLES:
        pd.testing.assert_frame_equal(getattr(rec, name), before[name])


RNG = np.random.default_rng(0)   # for the faults that draw nothing


@pytest.fixture()
def rec():
    return make_recording(duration_s=4.0, noise_std_m=0.1)


# --------------------------------------------------------------------------- recording faults


def test_sensor_blackout_removes_detections_and_keeps_frames(rec) -> None:
    before = snapshot(rec)
    t0 = float(rec.frames["t"].min()) + 1.0
    out = SensorBlackout(sensor="radar", start_s=1.0, duration_s=2.0).apply(rec, RNG)
    assert_unchanged(rec, before)
    validate_recording(out)
    pd.testing.assert_frame_equal(out.frames, rec.frames)
    det = out.detections
    radar_t = det.loc[det["sensor"] == "radar", "t"]
    assert not ((radar_t >= t0) & (radar_t < t0 + 2.0)).any()
    assert ((radar_t < t0) | (radar_t >= t0 + 2.0)).sum() == len(radar_t) > 0
    # the lidar is untouched, and every frame of the blackout still arrives, empty
    pd.testing.assert_frame_equal(det[det["sensor"] == "lidar"].reset_index(drop=True),
                                  rec.detections[rec.detections["sensor"] == "lidar"]
                                  .reset_index(drop=True))
    dark = [f for f in iter_frames(out) if f.sensor == "radar" and t0 <= f.t < t0 + 2.0]
    assert len(dark) == 30 and all(f.M == 0 for f in dark)
    assert out.extra_metadata["faults"][-1]["kind"] == "sensor_blackout"


def test_odometry_gap_holds_the_last_sample_before_it(rec) -> None:
    odo = rec.odometry.copy()
    odo["speed"] = 20.0 + 0.1 * np.arange(len(odo))        # a speed that changes every sample
    rec.odometry = odo
    before = snapshot(rec)
    t0 = float(odo["t"].iloc[50]) - 1e-9
    out = OdometryGap(start_s=t0 - float(rec.frames["t"].min()), duration_s=0.5).apply(rec, RNG)
    assert_unchanged(rec, before)
    validate_recording(out)
    assert len(out.odometry) == len(odo) - 25
    t = np.array([t0 + 0.1, t0 + 0.49])
    speed, _ = odometry_at(out, t)
    np.testing.assert_array_equal(speed, odo["speed"].iloc[49])
    with pytest.raises(ConfigError, match="removes every odometry sample"):
        OdometryGap(start_s=0.0, duration_s=1e9).apply(rec, RNG)


def test_clock_offset_shifts_one_sensor_and_keeps_tables_sorted(rec) -> None:
    before = snapshot(rec)
    out = ClockOffset(sensor="radar", offset_s=0.05).apply(rec, RNG)
    assert_unchanged(rec, before)
    validate_recording(out)                                   # non-decreasing t, consistent
    for table in ("frames", "detections"):
        new, old = getattr(out, table), getattr(rec, table)
        assert new["t"].is_monotonic_increasing
        for sensor, shift in (("radar", 0.05), ("lidar", 0.0)):
            a = new[new["sensor"] == sensor].sort_values(["frame", "t"])
            b = old[old["sensor"] == sensor].sort_values(["frame", "t"])
            np.testing.assert_allclose(a["t"].to_numpy(), b["t"].to_numpy() + shift)
            np.testing.assert_array_equal(a["frame"].to_numpy(), b["frame"].to_numpy())
    f_old = {f.frame: f for f in iter_frames(rec) if f.sensor == "radar"}
    for f in (f for f in iter_frames(out) if f.sensor == "radar"):
        assert f.t == pytest.approx(f_old[f.frame].t + 0.05)
        np.testing.assert_array_equal(f.z, f_old[f.frame].z)  # the same measurements, late


def test_clutter_burst_floods_one_frame(rec) -> None:
    before = snapshot(rec)
    t = float(rec.frames["t"].min()) + 1.001
    burst = ClutterBurst(sensor="lidar", at_s=1.001, n_objects=500)
    out = burst.apply(rec, np.random.default_rng(0))
    assert_unchanged(rec, before)
    validate_recording(out)
    assert len(out.detections) == len(rec.detections) + 500
    frames = {(f.sensor, f.frame): f for f in iter_frames(out)}
    old = {(f.sensor, f.frame): f for f in iter_frames(rec)}
    hit = out.extra_metadata["faults"][-1]
    key = ("lidar", hit["frame"])
    assert hit["t"] >= t and frames[key].M == old[key].M + 500
    assert all(frames[k].M == old[k].M for k in old if k != key)
    z = frames[key].z
    assert np.isfinite(z).all() and np.hypot(z[:, 0], z[:, 1]).max() <= 200.0
    np.testing.assert_array_equal(frames[key].object_id[-500:], -1)
    again = burst.apply(rec, np.random.default_rng(0))
    pd.testing.assert_frame_equal(again.detections, out.detections)   # seeded
    with pytest.raises(ConfigError, match="at_s: 1000000000.0 s after the first frame is after"):
        ClutterBurst(sensor="lidar", at_s=1e9).apply(rec, RNG)
    fr = rec.frames
    early = fr[(fr["sensor"] != "lidar") | (fr["t"] < t)].reset_index(drop=True)
    with pytest.raises(ConfigError, match="clutter_burst.t: sensor 'lidar' .* no frame at or"):
        ClutterBurst(sensor="lidar", at_s=1.001).apply(replace(rec, frames=early), RNG)


def test_clutter_burst_in_a_polar_sensor_is_in_its_own_measures() -> None:
    rec = make_recording(duration_s=1.0, radar_measures=("range", "azimuth", "range_rate"))
    out = ClutterBurst(sensor="radar", at_s=0.0, n_objects=50).apply(
        rec, np.random.default_rng(1))
    validate_recording(out)
    frame = next(f for f in iter_frames(out) if f.sensor == "radar" and f.M >= 50)
    assert np.all(np.abs(np.degrees(frame.z[-50:, 1])) <= 28.0)


def test_fault_arguments_are_checked(rec) -> None:
    with pytest.raises(ConfigError, match="sensor_blackout.sensor: 'sonar'"):
        SensorBlackout(sensor="sonar", start_s=0.0, duration_s=1.0).apply(rec, RNG)
    with pytest.raises(ConfigError, match="clock_offset.sensor: 'sonar'"):
        ClockOffset(sensor="sonar", offset_s=0.1).apply(rec, RNG)
    with pytest.raises(ValidationError, match="duration_s"):
        OdometryGap(start_s=0.0, duration_s=-1.0)
    with pytest.raises(ValidationError, match="offset_s"):
        ClockOffset(sensor="radar", offset_s=float("nan"))
    with pytest.raises(ValidationError, match="fraction"):
        DuplicateFrames(fraction=1.5)
    with pytest.raises(ValidationError, match="latency_s"):
        ArrivalDelay(latency_s=-0.1)


# --------------------------------------------------------------------------- transport faults


def stream(n: int = 200) -> list[SensorFrame]:
    """Lidar every 40 ms and radar every 66.7 ms, in time order."""
    t = np.r_[np.arange(n) * 0.04, np.arange(n) * 0.04 * 25 / 15]
    sensor = ["lidar"] * n + ["radar"] * n
    counter = list(range(n)) * 2
    order = np.argsort(t, kind="stable")
    return [SensorFrame(t=float(t[k]), sensor=sensor[k], frame=counter[k],
                        z=np.zeros((0, 4)), measures=("x", "y", "vx", "vy"),
                        object_id=np.zeros(0, np.int64), speed_mps=20.0, yaw_rate_rps=0.0)
            for k in order]


def test_duplicate_frames_and_the_sequencer_drops_them() -> None:
    frames = stream()
    dup = DuplicateFrames(fraction=0.25).apply(frames, np.random.default_rng(0))
    n_dup = len(dup) - len(frames)
    assert 60 < n_dup < 140
    for policy in ("drop", "reorder"):
        out, counts = sequence_frames(dup, policy, 0.1)      # type: ignore[arg-type]
        assert counts == SequenceCounts(late=0, duplicate=n_dup)
        assert [id(f) for f in out] == [id(f) for f in frames]
    only_radar = DuplicateFrames(fraction=1.0, sensor="radar").apply(
        frames, np.random.default_rng(0))
    assert len(only_radar) == len(frames) + 200


def test_a_duplicated_frame_does_not_update_the_tracks_twice(rec) -> None:
    tracker = Tracker(sensors={"lidar": _sensor(), "radar": _sensor()},
                      manager=MOfNManagement())
    frames = list(iter_frames(rec))
    dup = DuplicateFrames(fraction=1.0).apply(frames, np.random.default_rng(0))
    seq, counts = sequence_frames(dup)
    assert counts.duplicate == len(frames)
    clean = _final_hits(tracker, frames)
    assert _final_hits(tracker, seq) == clean
    # without the sequencer, a repeated frame is a second update at dt = 0
    assert _final_hits(tracker, dup) != clean


def _sensor():
    from trackfw.sensors import LinearSensor
    return LinearSensor(process_noise_var=[0.01, 0.01, 0.1, 0.1],
                        measurement_noise_var=[0.1, 0.1, 0.2, 0.2])


def _final_hits(tracker: Tracker, frames: list[SensorFrame]) -> list[int]:
    state = tracker.initial_state()
    for f in frames:
        state = tracker.update(state, f)
    return sorted(state.tracks.hits.tolist())


def test_arrival_order_makes_out_of_sequence_frames() -> None:
    frames = stream()
    delay = ArrivalDelay(latency_s=0.2, fraction=0.3)
    late = delay.apply(frames, np.random.default_rng(1))
    assert sorted(id(f) for f in late) == sorted(id(f) for f in frames)   # a permutation
    t = np.array([f.t for f in late])
    assert (np.diff(t) < 0).sum() > 20                     # out of sequence
    again = delay.apply(frames, np.random.default_rng(1))
    assert [id(f) for f in again] == [id(f) for f in late]
    assert [id(f) for f in ArrivalDelay(latency_s=0.0).apply(frames, np.random.default_rng(1))] \
        == [id(f) for f in frames]
    only = ArrivalDelay(latency_s=0.2, sensor="radar").apply(frames, np.random.default_rng(1))
    lidar = [f.t for f in only if f.sensor == "lidar"]
    assert lidar == sorted(lidar)


def test_drop_policy_counts_every_frame_older_than_the_last_one() -> None:
    frames = stream()
    late = ArrivalDelay(latency_s=0.2, fraction=0.3).apply(frames, np.random.default_rng(2))
    out, counts = sequence_frames(late, "drop")
    t = [f.t for f in out]
    assert t == sorted(t)
    assert counts.duplicate == 0 and counts.late == len(frames) - len(out) > 0
    # exactly the frames older than the newest one passed on before them
    newest, expected = -np.inf, 0
    for f in late:
        expected += f.t < newest
        newest = max(newest, f.t)
    assert counts.late == expected


def test_reorder_policy_restores_time_order_within_its_window() -> None:
    frames = stream()
    # every frame delayed by less than the window: all of them come out, in time order
    late = ArrivalDelay(latency_s=0.09, fraction=0.5).apply(frames, np.random.default_rng(3))
    out, counts = sequence_frames(late, "reorder", latency_s=0.1)
    assert counts == SequenceCounts()
    assert [f.t for f in out] == [f.t for f in frames]         # ties may swap sensors
    assert sorted(id(f) for f in out) == sorted(id(f) for f in frames)
    # delays beyond the window: what comes too late is dropped and counted, the rest ordered
    later = ArrivalDelay(latency_s=0.5, fraction=0.5).apply(frames, np.random.default_rng(3))
    out, counts = sequence_frames(later, "reorder", latency_s=0.1)
    t = [f.t for f in out]
    assert t == sorted(t) and counts.late == len(frames) - len(out) > 0
    dropped_by_drop = sequence_frames(later, "drop")[1].late
    assert counts.late < dropped_by_drop                   # the window saves frames
    # in-order input: both policies change nothing
    for policy in ("drop", "reorder"):
        same, c = sequence_frames(frames, policy, 0.1)      # type: ignore[arg-type]
        assert [id(f) for f in same] == [id(f) for f in frames] and c == SequenceCounts()


def test_sequencer_arguments_are_checked() -> None:
    with pytest.raises(ConfigError, match="data.oosm.policy"):
        sequence_frames(stream(3), "keep")                  # type: ignore[arg-type]
    with pytest.raises(ConfigError, match="data.oosm.latency_s"):
        sequence_frames(stream(3), "reorder", -1.0)
    with pytest.raises(ValueError):
        OosmConfig(policy="later")                          # type: ignore[arg-type]


# ------------------------------------------------------------------- the tracker under faults


def trackers() -> dict[str, Tracker]:
    from trackfw import build_tracker
    from trackfw.cli.compose import compose

    return {name: build_tracker(compose(overrides).tracker)
            for name, overrides in (("paper", []), ("robust", ["management=m_of_n",
                                                               "association=gnn_gate_first",
                                                               "gating=chi2_innovation"]))}


@dataclass(frozen=True)
class Case:
    """A fault on a drive: the recording or transport fault (and the seed of its draws),
    the policy, the healthy sensors and the window [t0, t1] (s after the first frame)
    scored."""

    fault: RecordingFault | TransportFault
    seed: int = 0
    oosm: OosmConfig | None = None
    healthy: tuple[str, ...] = ("lidar", "radar")
    window: tuple[float, float] = (2.0, 20.0)


T0 = 6.0      # s after the first frame: the fault starts once the tracks are established
CASES = {
    "radar blackout 10 s": Case(SensorBlackout(sensor="radar", start_s=T0, duration_s=10.0),
                                healthy=("lidar",), window=(T0, T0 + 10.0 + 3.0)),
    "lidar blackout 5 s": Case(SensorBlackout(sensor="lidar", start_s=T0, duration_s=5.0),
                               healthy=("radar",), window=(T0, T0 + 5.0 + 3.0)),
    "odometry gap 2 s": Case(OdometryGap(start_s=T0, duration_s=2.0),
                             window=(T0, T0 + 2.0 + 3.0)),
    "radar clock +50 ms": Case(ClockOffset(sensor="radar", offset_s=0.05), healthy=("lidar",)),
    "lidar clock +50 ms": Case(ClockOffset(sensor="lidar", offset_s=0.05), healthy=("radar",)),
    "duplicated frames 10 %": Case(DuplicateFrames(fraction=0.1), seed=5),
    "out of sequence, drop": Case(ArrivalDelay(latency_s=0.2, fraction=0.2), seed=6,
                                  oosm=OosmConfig(policy="drop")),
    "out of sequence, reorder 0.1 s": Case(ArrivalDelay(latency_s=0.2, fraction=0.2), seed=6,
                                           oosm=OosmConfig(policy="reorder", latency_s=0.1)),
    "500 clutter objects, lidar": Case(ClutterBurst(sensor="lidar", at_s=T0), seed=7,
                                       window=(T0, T0 + 3.0)),
    "500 clutter objects, radar": Case(ClutterBurst(sensor="radar", at_s=T0), seed=7,
                                       window=(T0, T0 + 3.0)),
}


@pytest.fixture(scope="module")
def drive():
    return simulate(load_scenario("highway", {"repetitions": 1, "duration_s": 20.0}), seed=3)[0]


@pytest.fixture(scope="module")
def results(drive) -> dict[tuple[str, str], RunResult]:
    """Every fault under both configurations (run once for the module)."""
    out = {}
    for config, tracker in trackers().items():
        for name, case in CASES.items():
            rec, transport = drive, None
            if isinstance(case.fault, RecordingFault):
                rec = case.fault.apply(drive, np.random.default_rng(case.seed))
            else:
                def transport(f, fault=case.fault, seed=case.seed):
                    return fault.apply(f, np.random.default_rng(seed))
            out[name, config] = track_and_score(tracker, [rec], "faults", oosm=case.oosm,
                                                transport=transport)
    return out


@pytest.mark.parametrize("config", ["paper", "robust"])
@pytest.mark.parametrize("fault", list(CASES))
def test_tracker_output_is_finite_under_every_fault(results, fault: str, config: str) -> None:
    res = results[fault, config]
    values = res.tracks[["x", "y", "vx", "vy", "var_x", "var_y", "var_vx", "var_vy"]]
    assert len(values) > 0 and np.isfinite(values.to_numpy(dtype=np.float64)).all()
    assert (values[["var_x", "var_y", "var_vx", "var_vy"]].to_numpy() > 0).all()
    fused = res.per_frame[res.per_frame["source"] == "fusion"]
    assert fused["found"].any()
    est = fused.loc[fused["found"], ["x", "y", "vx", "vy"]].to_numpy(dtype=np.float64)
    assert np.isfinite(est).all()


@pytest.mark.parametrize("fault", list(CASES))
def test_robust_configuration_keeps_the_target_available(results, drive, fault: str) -> None:
    """At least 99 % of the frames in which a healthy sensor sees the target (fault window
    plus 3 s of recovery; the whole drive after 2 s for the faults that last it)."""
    case = CASES[fault]
    start = float(drive.frames["t"].min())
    n, found = availability_when_seen(results[fault, "robust"].per_frame, case.healthy,
                                      start + case.window[0], start + case.window[1])
    assert n > 50
    assert found / n >= 0.99, f"{fault}: {found}/{n}"


def test_pipeline_counts_what_the_sequencer_drops(results) -> None:
    drop = results["out of sequence, drop", "robust"]
    reorder = results["out of sequence, reorder 0.1 s", "robust"]
    dup = results["duplicated frames 10 %", "robust"]
    (c_drop,), (c_reorder,), (c_dup,) = (r.oosm.values() for r in (drop, reorder, dup))
    assert c_drop.late > c_reorder.late > 0 and c_drop.duplicate == 0
    assert c_dup.duplicate > 0 and c_dup.late == 0
    table = drop.runtime_table("faults")
    assert table[["oosm_late", "oosm_duplicate"]].iloc[0].tolist() == [c_drop.late, 0]
    clean = results["radar clock +50 ms", "robust"].runtime_table("faults")
    assert clean[["oosm_late", "oosm_duplicate"]].iloc[0].tolist() == [0, 0]
    # the frames tracked are those the sequencer passed on
    assert dup.frames == results["radar blackout 10 s", "robust"].frames


# --------------------------------------------------------------------------- as configuration


def test_fault_times_count_from_the_first_frame(rec) -> None:
    """One config fits every drive: the same fault on a drive whose clock starts 100 s
    later does the same to it, 100 s later; a start after the end is refused."""
    shift = 100.0
    late = replace(rec, **{name: getattr(rec, name).assign(t=getattr(rec, name)["t"] + shift)
                           for name in TABLES})
    # (start and end times off the sensors' and the odometry's sampling grids)
    for fault, table in ((SensorBlackout(sensor="radar", start_s=1.005, duration_s=2.0),
                          "detections"),
                         (OdometryGap(start_s=1.005, duration_s=1.5), "odometry"),
                         (ClutterBurst(sensor="lidar", at_s=2.005, n_objects=30), "detections")):
        a = fault.apply(rec, np.random.default_rng(5))
        b = fault.apply(late, np.random.default_rng(5))
        assert len(getattr(a, table)) != len(getattr(rec, table))
        pd.testing.assert_frame_equal(getattr(b, table).drop(columns="t"),
                                      getattr(a, table).drop(columns="t"))
        np.testing.assert_allclose(getattr(b, table)["t"], getattr(a, table)["t"] + shift)
        log_a, log_b = a.extra_metadata["faults"][-1], b.extra_metadata["faults"][-1]
        key = "t" if "t" in log_a else "t0"
        assert log_b[key] == pytest.approx(log_a[key] + shift)
        start = "at_s" if "at_s" in type(fault).model_fields else "start_s"
        with pytest.raises(ConfigError, match=f"{start}: 60.0 s after the first frame is after "
                                              "the end of recording"):
            type(fault)(**{**fault.model_dump(), start: 60.0}).apply(rec, RNG)


def test_inject_applies_recording_faults_and_returns_the_transport(rec) -> None:
    plan = {"gap": faults.SensorBlackout(sensor="lidar", start_s=0.5, duration_s=1.0),
            "late": faults.ArrivalDelay(latency_s=0.3, fraction=0.5),
            "twice": faults.DuplicateFrames(fraction=0.2)}
    recs, transport = faults.inject([rec, rec], plan, seed=4)
    assert [len(r.detections) for r in recs] == [len(recs[0].detections)] * 2
    assert len(recs[0].detections) < len(rec.detections)
    assert transport is not None
    frames = list(iter_frames(recs[0]))
    sent = transport(frames)
    assert len(sent) > len(frames)                       # duplicates added
    assert [f.t for f in sent] != sorted(f.t for f in sent)   # and some out of order
    # deterministic: the same seed gives the same stream
    again = faults.inject([rec], plan, seed=4)[1]
    assert again is not None
    assert [f.t for f in again(frames)] == [f.t for f in sent]
    assert faults.inject([rec], {"gap": plan["gap"]}, seed=0)[1] is None


def test_inject_names_the_fault_that_does_not_fit(rec) -> None:
    with pytest.raises(ConfigError, match=r"faults\.bad: .*'sonar' is not a sensor"):
        faults.inject([rec], {"bad": faults.ClockOffset(sensor="sonar", offset_s=0.1)}, 0)
    with pytest.raises(ConfigError, match=r"faults\[0\].*'sonar'"):
        faults.inject([rec], [faults.DuplicateFrames(fraction=0.1, sensor="sonar")], 0)
    with pytest.raises(ConfigError, match=r"faults\[0\]: .* neither"):
        faults.inject([rec], [OosmConfig()], 0)  # type: ignore[list-item]


def test_every_shipped_fault_config_builds() -> None:
    from pathlib import Path

    import yaml

    from trackfw.builder import build

    conf = Path(__file__).resolve().parents[1] / "conf" / "faults"
    names = sorted(p.stem for p in conf.glob("*.yaml"))
    assert len(names) == 9
    for name in names:
        text = (conf / f"{name}.yaml").read_text()
        assert text.startswith(f"# @package faults.{name}\n"), name
        fault = build(yaml.safe_load(text), f"faults.{name}")
        assert isinstance(fault, RecordingFault | TransportFault), name


def test_faults_from_the_command_line(tmp_path) -> None:
    """``trackfw-run +faults=[...]``: the blackout empties the radar, the delays are
    counted by the out-of-sequence policy."""
    from trackfw.cli.run import main

    out = tmp_path / "out"
    main(["+faults=[radar_blackout,out_of_sequence]", "scenario.repetitions=1",
          "scenario.duration_s=30", f"hydra.run.dir={out}", "figures=false"])
    runtime = pd.read_csv(out / "runtime.csv")
    assert runtime["oosm_late"].iloc[0] > 0
    clean = tmp_path / "clean"
    main(["scenario.repetitions=1", "scenario.duration_s=30", f"hydra.run.dir={clean}",
          "figures=false"])
    assert pd.read_csv(clean / "runtime.csv")["oosm_late"].iloc[0] == 0
    avail = pd.read_csv(out / "availability.csv").set_index("source")["availability"]
    avail_clean = pd.read_csv(clean / "availability.csv").set_index("source")["availability"]
    # the radar sees nothing for 10 of the 30 s
    assert avail["radar"] < avail_clean["radar"] - 0.2
    assert "radar_blackout" in (out / "config.yaml").read_text()


def test_the_main_path_imports_no_fault_unless_asked(tmp_path) -> None:
    """``trackfw-run`` without ``+faults=`` (load or simulate, sequence, track, score)
    never imports :mod:`trackfw.faults` (a fresh interpreter, so other tests don't count)."""
    import subprocess
    import sys

    code = (
        "import sys\n"
        "from trackfw.cli.run import main\n"
        f"main(['scenario.repetitions=1', 'scenario.duration_s=3', 'figures=false',\n"
        f"      'hydra.run.dir={tmp_path / 'out'}'])\n"
        "print(sorted(m for m in sys.modules if m.startswith('trackfw.faults')))\n")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True)
    assert out.stdout.strip().splitlines()[-1] == "[]"
    assert (tmp_path / "out" / "metrics.csv").is_file()
