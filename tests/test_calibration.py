"""Noise calibration (trackfw.calibration) and the trackfw-calibrate app."""

from __future__ import annotations

import subprocess
import sys
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
import yaml
from recording_factory import Drive, make_recording  # noqa: E402

from trackfw.calibration import (  # noqa: E402
    estimate_noise,
    fused_steps,
    long_run_var,
    memory_horizons,
    memory_steps,
    process_residuals,
)
from trackfw.ego import PaperEgoCompensation  # noqa: E402
from trackfw.errors import TrackfwError  # noqa: E402
from trackfw.evaluation.matching import over_ground_velocity  # noqa: E402
from trackfw.motion import ConstantVelocity  # noqa: E402
from trackfw.recording import ground_truth, odometry_at, write_recording  # noqa: E402

SIGMA = np.array([0.3, 0.15, 0.4, 0.6])   # known noise on x, y, vx, vy


def noisy_recording(drive: Drive, duration_s: float = 120.0, seed: int = 0):  # noqa: ANN201
    """An exact synthetic drive whose detections get independent noise of std SIGMA."""
    rec = make_recording(drive=drive, duration_s=duration_s, seed=seed)
    det = rec.detections.copy()
    rng = np.random.default_rng(seed)
    det[["x", "y", "vx", "vy"]] += rng.standard_normal((len(det), 4)) * SIGMA
    return replace(rec, detections=det)


def test_calibration_recovers_known_measurement_noise() -> None:
    recs = [noisy_recording(Drive(yaw_rate_rps=0.0), seed=1),
            noisy_recording(Drive(yaw_rate_rps=0.05), seed=2)]
    cal = estimate_noise(recs, inflation=2.0)
    assert set(cal.sensors) == {"lidar", "radar"}
    for name, n in cal.sensors.items():
        np.testing.assert_allclose(n.measurement_var, SIGMA ** 2, rtol=0.08, err_msg=name)
        np.testing.assert_allclose(n.measurement_bias, 0.0, atol=0.03)
        values = cal.noise_values()[name]
        np.testing.assert_allclose(values["measurement_noise_var"], 2.0 * n.measurement_var,
                                   rtol=1e-3)
    assert cal.sensors["lidar"].period_s == pytest.approx(0.04)
    assert cal.sensors["radar"].period_s == pytest.approx(1.0 / 15.0)


def test_process_noise_is_the_cv_prediction_residual_in_the_tracking_frame() -> None:
    # straight drive, constant speeds: the constant-velocity prediction is exact
    straight = make_recording(drive=Drive(), duration_s=5.0)
    t = straight.frames.loc[straight.frames["sensor"] == "lidar", "t"].to_numpy()
    np.testing.assert_allclose(process_residuals(straight, t), 0.0, atol=1e-6)
    # on a circle the target's velocity turns by omega_T dt per step: |residual v| =
    # 2 v sin(omega_T dt / 2), omega_T = v * curvature
    drive = Drive(yaw_rate_rps=0.3, ego_speed_mps=15.0, target_speed_mps=15.0)
    rec = make_recording(drive=drive, duration_s=5.0)
    t = rec.frames.loc[rec.frames["sensor"] == "radar", "t"].to_numpy()
    res = process_residuals(rec, t)
    dt = 1.0 / 15.0
    w_t = drive.target_speed_mps * drive.curvature
    np.testing.assert_allclose(np.hypot(res[:, 2], res[:, 3]),
                               2 * drive.target_speed_mps * np.sin(w_t * dt / 2), rtol=1e-3)
    # ... and it is what the reference tracker's own components predict
    gt = ground_truth(rec, t)
    speed, yaw = odometry_at(rec, t)
    state = np.concatenate([gt[:, :2], over_ground_velocity(gt, speed, yaw)], axis=1)
    cv, ego = ConstantVelocity(), PaperEgoCompensation()
    for k in (3, 40):
        x, P = cv.predict(state[k:k + 1], np.eye(4)[None], t[k + 1] - t[k], np.zeros((4, 4)))
        x, _ = ego.compensate(x, P, cv.state_names, float(speed[k + 1]), float(yaw[k + 1]),
                              t[k + 1] - t[k])
        np.testing.assert_allclose(state[k + 1] - x[0], res[k], atol=1e-9)


def test_fused_process_steps_are_the_fusing_trackers_own_steps() -> None:
    # lidar at 25 Hz, radar at 15 Hz: each lidar frame's step starts at the frame
    # before it, of either sensor; on a circle the residual grows with the step
    drive = Drive(yaw_rate_rps=0.3, ego_speed_mps=15.0, target_speed_mps=15.0)
    rec = make_recording(drive=drive, duration_s=5.0)
    t0, t1 = fused_steps(rec, "lidar")
    every = np.sort(rec.frames["t"].to_numpy())
    lidar = np.sort(rec.frames.loc[rec.frames["sensor"] == "lidar", "t"].to_numpy())
    assert np.array_equal(t1, lidar[lidar > every[0]])
    for a, b in zip(t0, t1, strict=True):
        assert a == every[every < b].max() or (a == b and (every == b).sum() > 1)
    assert np.all(t1 - t0 <= 0.04 + 1e-9) and np.any(t1 - t0 < 0.04 - 1e-3)
    res = process_residuals(rec, t1, start_t=t0)
    w_t = drive.target_speed_mps * drive.curvature
    np.testing.assert_allclose(np.hypot(res[:, 2], res[:, 3]),
                               2 * drive.target_speed_mps * np.sin(w_t * (t1 - t0) / 2),
                               rtol=1e-3, atol=1e-9)
    # the fused P_S of the velocities: the mean square over those shorter steps
    fused = estimate_noise([rec], inflation=1.0, process_steps="fused")
    own = estimate_noise([rec], inflation=1.0)
    for name in ("lidar", "radar"):
        assert np.all(fused.sensors[name].process_var[2:] <
                      own.sensors[name].process_var[2:]), name
    np.testing.assert_allclose(fused.sensors["lidar"].process_var[2:],
                               np.mean(res[:, 2:] ** 2, axis=0), rtol=1e-12)
    # the written config says which steps its P_S is of
    assert "process_steps=fused" in fused.tracker_config()
    assert "sensor's frame period" in own.tracker_config()
    assert "process_steps" not in own.tracker_config()
    with pytest.raises(TrackfwError, match="process_steps: must be sensor or fused"):
        estimate_noise([rec], process_steps="every")


def test_long_run_variance_counts_lasting_errors_and_cancels_differenced_ones() -> None:
    rng = np.random.default_rng(3)
    white = rng.standard_normal((20000, 4)) * np.array([1.0, 2.0, 0.5, 0.1])
    # one step: the mean square; white noise: the same per step over any horizon
    np.testing.assert_allclose(long_run_var([white], 1), np.mean(white ** 2, axis=0),
                               rtol=1e-12)
    np.testing.assert_allclose(long_run_var([white], 20), [1.0, 4.0, 0.25, 0.01], rtol=0.06)
    # the sums of H successive values, by hand, on two series pooled window by window
    a, b = white[:50], white[50:80]
    sums = [x[k:k + 7].sum(axis=0) for x in (a, b) for k in range(len(x) - 6)]
    np.testing.assert_allclose(long_run_var([a, b], 7), np.mean(np.square(sums), axis=0) / 7,
                               rtol=1e-12)
    # a white error entering two successive steps with opposite signs (a ground truth's
    # own noise in differenced residuals) cancels to 2 / H of its share
    e = rng.standard_normal((20001, 4))
    diff = e[1:] - e[:-1]
    np.testing.assert_allclose(long_run_var([diff], 1), 2.0, rtol=0.05)
    np.testing.assert_allclose(long_run_var([diff], 40), 2.0 / 40, rtol=0.06)
    # a value held for 10 steps: a window starting j steps into a hold sums (10 - j) of
    # it and j of the next, so the long-run variance over 10 steps is the mean over j of
    # ((10 - j)^2 + j^2) / 10 = 6.7 times the mean square (a white filter would count
    # each hold as 10 independent values)
    held = np.repeat(rng.standard_normal((4000, 4)), 10, axis=0)
    lr = long_run_var([held], 10) / np.mean(held ** 2, axis=0)
    np.testing.assert_allclose(lr, 6.7, rtol=0.05)
    assert np.all(np.isnan(long_run_var([white[:3]], 5)))
    with pytest.raises(ValueError, match="steps must be >= 1"):
        long_run_var([white], 0)


def test_memory_steps_is_the_steady_state_gain_of_a_scalar_kalman_filter() -> None:
    for q, r in ((1e-3, 2.0), (0.5, 0.1), (1e-6, 1.0)):
        P = 1.0
        for _ in range(200000):
            prior = P + q
            K = prior / (prior + r)
            P = (1 - K) * prior
        assert memory_steps(q, r) == pytest.approx(1.0 / K, rel=1e-6)
    assert memory_steps(0.0, 1.0) == float("inf")
    # the fixed point: H = memory_steps(long_run_var(H), r) for a velocity whose steps
    # are white (every horizon gives the same variance): one pass
    rng = np.random.default_rng(4)
    steps = rng.standard_normal((40000, 4)) * np.sqrt([1e-3, 1e-3, 1e-3, 4e-3])
    hx, hy = memory_horizons([steps], [2.0, 2.0])
    assert hx == round(memory_steps(float(long_run_var([steps], hx)[2]), 2.0))
    assert hy == round(memory_steps(float(long_run_var([steps], hy)[3]), 2.0))
    assert hx > hy > 1     # a livelier velocity is averaged over fewer steps


def test_process_horizon_memory_writes_the_long_run_variance_and_says_so() -> None:
    drive = Drive(yaw_rate_rps=0.1, ego_speed_mps=15.0, target_speed_mps=12.0)
    rec = noisy_recording(drive, duration_s=60.0, seed=5)
    step = estimate_noise([rec], inflation=1.0)
    mem = estimate_noise([rec], inflation=1.0, process_horizon="memory")
    for name in ("lidar", "radar"):
        a, b = step.sensors[name], mem.sensors[name]
        assert a.process_horizon_steps is None
        hx, hy = b.process_horizon_steps[:2]
        assert b.process_horizon_steps == (hx, hy, hx, hy) and hx >= 1 and hy >= 1
        t = np.sort(rec.frames.loc[rec.frames["sensor"] == name, "t"].to_numpy())
        res = process_residuals(rec, t)
        np.testing.assert_allclose(a.process_var, np.mean(res ** 2, axis=0), rtol=1e-12)
        np.testing.assert_allclose(
            b.process_var, [long_run_var([res], h)[k]
                            for k, h in enumerate(b.process_horizon_steps)], rtol=1e-12)
        assert np.array_equal(a.measurement_var, b.measurement_var)
    # on a steady turn the velocity turns the same way at every step: over the memory
    # its residuals add up, so the per-step variance grows
    assert np.all(mem.sensors["lidar"].process_var[2:] > step.sensors["lidar"].process_var[2:])
    text = mem.tracker_config()
    assert "process_horizon=memory" in text and "H [" in text
    assert "process_horizon" not in step.tracker_config()
    with pytest.raises(TrackfwError, match="process_horizon: must be step or memory"):
        estimate_noise([rec], process_horizon="long")


def test_calibration_refuses_bad_input() -> None:
    rec = make_recording(duration_s=2.0)
    with pytest.raises(TrackfwError, match="ground truth"):
        estimate_noise([replace(rec, target_rtk=None)])
    with pytest.raises(TrackfwError, match="inflation"):
        estimate_noise([rec], inflation=0.5)
    with pytest.raises(TrackfwError, match="no recordings"):
        estimate_noise([])


# --------------------------------------------------------------------------- CLI


def test_cli_end_to_end_trackfw_run_accepts_the_result(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
        capsys: pytest.CaptureFixture[str]) -> None:
    from trackfw.cli.calibrate import main as calibrate
    from trackfw.cli.run import main as run

    monkeypatch.chdir(tmp_path)
    out = tmp_path / "calib" / "tracker" / "short.yaml"
    calibrate(["scenario=calibration", "scenario.duration_s=30", "seed=3", "inflation=2",
               f"out={out}"])
    printed = capsys.readouterr().out
    assert f"trackfw-run --config-dir={out.parent.parent} tracker=short" in printed
    written = yaml.safe_load(out.read_text())
    assert written["defaults"] == ["paper", "_self_"]
    lidar = written["sensors"]["lidar"]
    assert len(lidar["process_noise_var"]) == 4 and len(lidar["measurement_noise_var"]) == 4
    assert all(v > 0 for v in lidar["measurement_noise_var"])
    assert sorted(p.name for p in tmp_path.iterdir()) == ["calib"]   # nothing else written

    run([f"--config-dir={out.parent.parent}", "tracker=short", "scenario=highway",
         "scenario.repetitions=1", "scenario.duration_s=4", "figures=false",
         f"hydra.run.dir={tmp_path / 'run'}"])
    assert "MSE on x" in capsys.readouterr().out
    used = yaml.safe_load((tmp_path / "run" / ".hydra" / "config.yaml").read_text())
    assert used["tracker"]["sensors"]["lidar"]["measurement_noise_var"] == \
        lidar["measurement_noise_var"]
    assert used["tracker"]["_target_"] == "trackfw.Tracker"          # the rest is paper's
    assert (tmp_path / "run" / "metrics.csv").is_file()


def test_cli_without_ground_truth_explains_and_exits_2(tmp_path: Path) -> None:
    from trackfw.simulate import load_scenario, simulate

    rec = simulate(load_scenario("highway", {"repetitions": 1, "duration_s": 3.0}), seed=0)[0]
    write_recording(replace(rec, target_rtk=None), tmp_path / "drive")
    out = tmp_path / "c" / "tracker" / "x.yaml"
    exe = Path(sys.executable).parent / "trackfw-calibrate"
    cmd = [str(exe)] if exe.exists() else [sys.executable, "-m", "trackfw.cli.calibrate"]
    proc = subprocess.run([*cmd, f"data.path={tmp_path / 'drive'}", f"out={out}"],
                          cwd=tmp_path, capture_output=True, text=True, timeout=120)
    assert proc.returncode == 2 and proc.stdout == ""
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("trackfw-calibrate: error: "), proc.stderr
    assert "ground truth" in lines[0] and "Traceback" not in proc.stderr
    assert not out.exists()


@pytest.mark.parametrize(("args", "expect"), [
    (["out=somewhere/noise.yaml"], "out: must be a file DIR/tracker/NAME.yaml"),
    (["inflation=0.5"], "inflation"),
    (["inflation=abc"], "inflation"),
    (["base=nothing"], "base"),
    (["evaluation.gate_m=-1"], "gate_m"),
    (["data.path=/no/such/dir"], "/no/such/dir"),
    (["scenario.sensors.radar.rate_hz=-1"], "scenario.sensors.radar.rate_hz"),
    (["seed=-2"], "seed"),
])
def test_cli_user_errors_one_line(tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
                                  capsys: pytest.CaptureFixture[str], args: list[str],
                                  expect: str) -> None:
    from trackfw.cli.calibrate import main

    monkeypatch.chdir(tmp_path)
    out = [] if any(a.startswith("out=") for a in args) else [
        f"out={tmp_path / 'c' / 'tracker' / 'x.yaml'}"]
    with pytest.raises(SystemExit) as info:
        main(["scenario.duration_s=5", *args, *out])
    assert info.value.code == 2
    err = capsys.readouterr().err
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("trackfw-calibrate: error: "), err
    assert expect in lines[0]
    assert list(tmp_path.iterdir()) == []


def test_bad_evaluation_field_is_named_like_trackfw_run(tmp_path) -> None:
    import subprocess
    import sys
    from pathlib import Path

    exe = str(Path(sys.executable).with_name("trackfw-calibrate"))
    proc = subprocess.run([exe, "evaluation.gate_m=-1", f"out={tmp_path}/t/tracker/t.yaml"],
                          capture_output=True, text=True, timeout=300)
    assert proc.returncode == 2
    assert proc.stderr.strip() == ("trackfw-calibrate: error: evaluation.gate_m: Input should "
                                   "be greater than 0 (got -1)")


def _ar1(rng: np.random.Generator, n: int, period: float, tau: float, var: float,
         white: float) -> np.ndarray:
    a = np.exp(-period / tau)
    e = np.empty(n)
    e[0] = rng.normal(scale=np.sqrt(var))
    w = rng.normal(scale=np.sqrt(var * (1 - a * a)), size=n)
    for k in range(1, n):
        e[k] = a * e[k - 1] + w[k]
    return e + rng.normal(scale=np.sqrt(white), size=n)


def test_gauss_markov_fit_recovers_a_known_ar1_error_and_leaves_white_noise_white() -> None:
    from trackfw.calibration import fit_gauss_markov

    rng = np.random.default_rng(4)
    period = 0.04
    t = np.arange(20000) * period
    series = []
    for _ in range(3):                   # three drives, one with a gap: not bridged
        v = _ar1(rng, t.size, period, tau=1.5, var=0.3, white=0.02) + 0.2
        keep = (t < 300) | (t > 330)
        series.append((t[keep], v[keep]))
    fit = fit_gauss_markov(series, period, max_lag_s=3.0)
    assert fit.kept
    assert fit.mean == pytest.approx(0.2, abs=0.05)
    assert fit.time_constant_s == pytest.approx(1.5, rel=0.15)
    assert fit.correlated_var == pytest.approx(0.3, rel=0.15)
    assert fit.white_var == pytest.approx(0.02, rel=0.5)
    white = fit_gauss_markov([(t, rng.normal(scale=0.5, size=t.size))], period)
    assert not white.kept and white.correlated_var < 0.1 * white.total_var
    short = fit_gauss_markov([(t, _ar1(rng, t.size, period, tau=0.06, var=0.3, white=0.01))],
                             period)      # correlated over 1.5 frames only: stays white
    assert not short.kept
    # a value held for a few frames and redrawn (a lidar's velocity): exponentially
    # correlated over 8 frames, but its steps are mostly zero: no error state
    redraw = rng.random(t.size) < 1 / 8
    held = rng.normal(scale=0.5, size=t.size)[np.maximum.accumulate(
        np.where(redraw, np.arange(t.size), 0))]
    jumps = fit_gauss_markov([(t, held)], period)
    assert jumps.time_constant_s > 5 * period and jumps.correlated_var > 0.5 * jumps.total_var
    assert jumps.increment_shape < 0.2 and not jumps.kept
    assert fit.increment_shape == pytest.approx(0.70, abs=0.05)


def test_cli_errors_true_writes_error_states_that_trackfw_run_builds(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
        capsys: pytest.CaptureFixture[str]) -> None:
    from trackfw.builder import build_tracker
    from trackfw.cli.calibrate import main as calibrate

    monkeypatch.chdir(tmp_path)
    out = tmp_path / "calib" / "tracker" / "gm.yaml"
    calibrate(["scenario=calibration", "scenario.duration_s=60", "seed=3", "inflation=1",
               "errors=true", "error_frame=line_of_sight", f"out={out}"])
    capsys.readouterr()
    written = yaml.safe_load(out.read_text())
    lidar = written["sensors"]["lidar"]
    err = lidar["error"]
    assert err["_target_"] == "trackfw.sensors.GaussMarkovError"
    assert err["frame"] == "line_of_sight"
    # the simulated lidar's reference point wanders on the position (1.5 s), its held
    # velocities jump (a few frames): error states on x, y only; N_S keeps the white part
    assert err["columns"] == ["x", "y"]
    assert all(1.5 * 0.25 < tau < 1.5 * 4 for tau in err["time_constant_s"])
    assert lidar["measurement_noise_var"][0] < 0.2 * (err["variance"][0] +
                                                     lidar["measurement_noise_var"][0])
    from trackfw.cli.run import main as run
    run([f"--config-dir={out.parent.parent}", f"tracker={out.stem}", "scenario=highway",
         "scenario.repetitions=1", "scenario.duration_s=4", "figures=false",
         f"hydra.run.dir={tmp_path / 'run'}"])
    assert "MSE on x" in capsys.readouterr().out
    used = yaml.safe_load((tmp_path / "run" / ".hydra" / "config.yaml").read_text())
    tracker = build_tracker(used["tracker"])
    assert "err_lidar_x" in tracker.filter_motion.state_names
    assert tracker.sensors["lidar"].error.columns == ("x", "y")  # type: ignore[union-attr]
    with pytest.raises(SystemExit):
        calibrate(["scenario=calibration", "scenario.duration_s=5", "errors=maybe",
                   f"out={out}"])
    assert "errors: must be true or false, got 'maybe'" in capsys.readouterr().err


def test_equivalent_white_variance_has_the_same_low_frequency_power() -> None:
    """A short-correlated error left white: the white variance whose time average over
    many frames has the variance of the error's (the sum of the autocovariance)."""
    from trackfw.calibration import fit_gauss_markov

    rng = np.random.default_rng(8)
    period, tau, var = 0.04, 0.12, 0.4
    t = np.arange(60000) * period
    e = _ar1(rng, t.size, period, tau=tau, var=var, white=0.0)
    fit = fit_gauss_markov([(t, e)], period)
    assert not fit.kept                                  # 3 frames: too short for a state
    rho = np.exp(-period / tau)
    assert fit.equivalent_white_var(period) == pytest.approx(var * (1 + rho) / (1 - rho),
                                                             rel=0.15)
    block = e[: e.size // 200 * 200].reshape(-1, 200).mean(axis=1)   # 8 s averages
    assert block.var() * 200 == pytest.approx(fit.equivalent_white_var(period), rel=0.2)


def test_error_fit_without_objects_is_refused_and_a_flat_residual_keeps_its_mean_square() -> None:
    from trackfw.calibration import GaussMarkovFit, SensorNoise

    rec = noisy_recording(Drive(), duration_s=20.0)
    det = rec.detections.copy()
    det["truth_id"] = -1                                   # no object has a ground truth
    with pytest.raises(TrackfwError, match="error_objects=moving: no reported object has a "
                                           "ground truth"):
        estimate_noise([replace(rec, detections=det)], errors=True, error_objects="moving")
    flat = GaussMarkovFit(mean=float("nan"), total_var=float("nan"), correlated_var=0.0,
                          time_constant_s=0.04, white_var=float("nan"), kept=False, n_pairs=0)
    noise = SensorNoise(sensor="s", measurement_var=np.array([0.3, 0.2, 0.1, 0.4]),
                        measurement_bias=np.zeros(4), process_var=np.ones(4), period_s=0.04,
                        n_measurement=10, n_process=10, errors=(flat,) * 4,
                        equivalent_white=True)
    np.testing.assert_array_equal(noise.white_var, [0.3, 0.2, 0.1, 0.4])
