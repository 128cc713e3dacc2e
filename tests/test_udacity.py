"""The Udacity log: converter, ``trackfw-convert``, and the benchmark's regression numbers."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from experiments.udacity.run import (
    BEST_PUBLISHED,
    CLASSIC_PUBLISHED,
    Benchmark,
    CTParams,
    classic_cv,
    ct_setup,
)
from trackfw.cli.convert import main as convert_main
from trackfw.convert import convert_udacity, read_udacity, udacity_recording
from trackfw.errors import RecordingError
from trackfw.recording import ground_truth, iter_frames, load_recording

REPO = Path(__file__).resolve().parents[1]
LOG = REPO / "data" / "udacity" / "obj_pose-laser-radar-synthetic-input.txt"


@pytest.fixture(scope="module")
def bench() -> Benchmark:
    return Benchmark.load(LOG)


def test_data_and_licence_are_shipped() -> None:
    assert LOG.stat().st_size == 66250
    licence = (LOG.parent / "LICENSE-udacity.txt").read_text()
    assert "MIT License" in licence and "Udacity" in licence
    assert "CarND-Extended-Kalman-Filter-Project" in (LOG.parent / "README.md").read_text()


@pytest.mark.parametrize("fmt", ["parquet", "csv"])
def test_round_trip(tmp_path: Path, fmt: str) -> None:
    log = read_udacity(LOG)
    rec = load_recording(convert_udacity(LOG, tmp_path / "u", fmt))  # type: ignore[arg-type]
    assert rec.frames.groupby("sensor").size().to_dict() == {"lidar": 250, "radar": 250}
    assert len(rec.detections) == 500
    assert rec.sensors["lidar"].measures == ("x", "y")
    assert rec.sensors["radar"].measures == ("range", "azimuth", "range_rate")
    assert rec.extra_metadata["time_origin_us"] == 1477010443000000
    for table in (rec.ego_rtk, rec.odometry):
        assert len(table) == 500
        num = table.drop(columns="t").to_numpy(float)
        np.testing.assert_array_equal(num, 0.0)
    frames = list(iter_frames(rec))
    assert [f.sensor for f in frames[:4]] == ["lidar", "radar", "lidar", "radar"]
    t = np.array([f.t for f in frames])
    np.testing.assert_allclose(t, (log["t_us"] - log["t_us"][0]) / 1e6, rtol=0, atol=1e-12)
    assert t[-1] == pytest.approx(24.95)
    np.testing.assert_allclose(ground_truth(rec, t),
                               log[["x_gt", "y_gt", "vx_gt", "vy_gt"]].to_numpy(), atol=1e-12)
    z_radar = np.concatenate([f.z for f in frames if f.sensor == "radar"])
    np.testing.assert_array_equal(z_radar, log.loc[log.sensor == "radar",
                                                   ["range", "azimuth", "range_rate"]])
    assert int((np.abs(z_radar[:, 1]) > np.pi).sum()) == 3       # kept as logged
    z_lidar = np.concatenate([f.z for f in frames if f.sensor == "lidar"])
    np.testing.assert_array_equal(z_lidar, log.loc[log.sensor == "lidar", ["x", "y"]])


@pytest.mark.parametrize("text, message", [
    ("X\t1\t2\t0\t0\t0\t0\t0\t0\t0\n", "line 1: unknown sensor 'X'"),
    ("L\t1\t2\t0\t0\t0\t0\t0\t0\n", "line 1: L line has 9 fields, expected 10"),
    ("L\t1\tabc\t0\t0\t0\t0\t0\t0\t0\n", "line 1: y 'abc' is not a number"),
    ("L\t1\t2\t1.5\t0\t0\t0\t0\t0\t0\n", "line 1: timestamp '1.5' is not an integer"),
    ("L\t1\tnan\t0\t0\t0\t0\t0\t0\t0\n", "line 1: y is nan"),
    ("L\t1\t2\t100\t0\t0\t0\t0\t0\t0\nL\t1\t2\t50\t0\t0\t0\t0\t0\t0\n",
     "line 2: timestamp 50 goes back in time"),
    ("\n", "no measurement line"),
])
def test_bad_logs_name_the_line(tmp_path: Path, text: str, message: str) -> None:
    bad = tmp_path / "bad.txt"
    bad.write_text(text)
    with pytest.raises(RecordingError, match="bad.txt") as err:
        udacity_recording(bad)
    assert message in str(err.value)


def test_cli_converts_and_fails_on_one_line(tmp_path: Path,
                                            capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "rec"
    convert_main(["udacity", str(LOG), str(out), "--format", "csv"])
    assert "250 lidar + 250 radar frames" in capsys.readouterr().out
    assert (out / "recording.yaml").is_file() and (out / "frames.csv").is_file()
    cases = [
        (["udacity", str(LOG), str(out)], "exists and is not empty; pass --overwrite"),
        (["udacity", str(tmp_path / "missing.txt"), str(tmp_path / "x")], "missing.txt"),
        (["nuscenes", "a", "b"], "invalid choice: 'nuscenes'"),
        (["udacity", str(LOG)], "required: out_dir"),
        (["udacity", str(LOG), str(tmp_path / "y"), "--format", "xml"], "invalid choice"),
    ]
    for argv, message in cases:
        with pytest.raises(SystemExit) as exit_:
            convert_main(argv)
        assert exit_.value.code == 2
        err = capsys.readouterr().err
        assert err.startswith("trackfw-convert: error: ") and message in err
        assert err.count("\n") == 1 and "Traceback" not in err
    assert not (tmp_path / "x").exists() and not (tmp_path / "y").exists()
    convert_main(["udacity", str(LOG), str(out), "--overwrite"])
    assert (out / "frames.parquet").is_file() and not (out / "frames.csv").exists()


def test_classic_cv_ekf_reproduces_the_published_rmse(bench: Benchmark) -> None:
    """The Udacity EKF (constant velocity, discrete white noise 9 (m/s^2)^2, P0 = diag(1, 1,
    1000, 1000)): within 0.002 of the published numbers, pinned to 1e-6 (deterministic)."""
    score = bench.run(classic_cv("ekf"))
    assert np.all(np.abs(score.rmse - CLASSIC_PUBLISHED) < 0.002)
    np.testing.assert_allclose(score.rmse, [0.09722562, 0.08537612, 0.45085468, 0.43958819],
                               atol=1e-6)
    assert score.rows == 500 and len(score.nis["radar"]) == 250
    assert score.nis_inside("radar") >= 0.8       # the projects' consistency criterion


def test_tuned_ct_ukf(bench: Benchmark) -> None:
    """The tuned CT UKF (tuned process and measurement noise): pinned (regression), better
    than the classic EKF and than the best published causal result on all four."""
    score = bench.run(ct_setup(CTParams(), "ukf"))
    np.testing.assert_allclose(score.rmse, [0.06465176, 0.07911289, 0.29294509, 0.16705094],
                               atol=1e-6)
    assert np.all(score.rmse < CLASSIC_PUBLISHED)
    assert np.all(score.rmse < BEST_PUBLISHED)
    assert 0.8 <= score.nis_inside("radar") <= 0.95     # overconfident in azimuth: 83 %
    lidar_only = bench.run(ct_setup(CTParams(), "ukf"), ["lidar"])
    assert lidar_only.rows == 250
    assert np.all(score.rmse < lidar_only.rmse)


def test_udacity_option_is_the_tuned_setup() -> None:
    """conf/tracker/udacity.yaml, composed as trackfw-run composes it, builds the tracker
    of ct_setup(CTParams()): the command line runs the benchmark's best configuration."""
    from omegaconf import OmegaConf

    import trackfw
    from experiments.udacity.run import _same
    from trackfw.cli.compose import compose

    cfg = compose(["tracker=udacity"])
    tracker = trackfw.build(OmegaConf.to_container(cfg.tracker, resolve=True))
    assert _same(tracker.model_dump(serialize_as_any=True),
                 ct_setup(CTParams()).tracker.model_dump(serialize_as_any=True))
    assert tracker.motion.birth_var == {"omega": CTParams().turn_rate_var}


def test_single_sensor_runs_use_their_rows(bench: Benchmark) -> None:
    radar_only = bench.run(classic_cv("ekf"), ["radar"])
    assert radar_only.rows == 250 and set(radar_only.nis) == {"radar"}
    assert len(radar_only.nis["radar"]) == 249       # no NIS at the birth


def test_nonlinear_doc_example_runs(capsys: pytest.CaptureFixture[str]) -> None:
    import re

    text = (REPO / "docs" / "nonlinear.md").read_text()
    block = re.search(r"```python\n(.*?)```\s*<!-- example: nonlinear", text, re.S)
    assert block is not None
    namespace: dict[str, object] = {}
    exec(compile(block.group(1), "docs/nonlinear.md", "exec"), namespace)
    x = namespace["state"].tracks.x  # type: ignore[attr-defined]
    assert x.shape == (1, 5)
    np.testing.assert_allclose(x[0], [10 * np.cos(0.3), 10 * np.sin(0.3), -np.cos(0.3),
                                      -np.sin(0.3), 0.0], atol=1e-12)
