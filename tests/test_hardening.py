"""Issue 16's policies as units: the message policy, bounded YAML, the run manifest, the
validated SensorFrame and the tracker guard of the pipeline (docs/reliability.md).
The end-to-end cases are the corpus of tests/test_hostile.py."""

from __future__ import annotations

import sys
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
import yaml
from recording_factory import make_recording

from trackfw import CONF_DIR, build_tracker
from trackfw.cli.common import report_errors
from trackfw.errors import (
    MESSAGE_LIMIT,
    FrameError,
    RecordingError,
    TrackfwError,
    clip,
    one_line,
)
from trackfw.frames import SensorFrame
from trackfw.manifest import code_digest, input_digest, invalidate, verify, write_manifest
from trackfw.pipeline import run_tracker, track_and_score
from trackfw.recording import iter_frames, write_recording
from trackfw.tracker import Tracker, TrackerState
from trackfw.yamlsafe import YamlBoundError, YamlLimits, load_yaml_bounded

# ---------------------------------------------------------------- the message policy


def test_messages_are_one_bounded_line() -> None:
    err = TrackfwError("a\nb\t c " + "x" * 10_000)
    assert "\n" not in str(err) and len(str(err)) <= MESSAGE_LIMIT
    assert str(err).startswith("a b c x") and str(err).endswith("…")
    assert one_line("short") == "short"


def test_clip_walks_no_more_than_a_few_elements() -> None:
    nested: list[object] = ["lol"] * 9
    for _ in range(12):            # 9**12 elements if walked
        nested = [nested] * 9
    shown = clip(nested)
    assert len(shown) <= 60 and shown.startswith("[[[")
    assert clip(np.float64(1.5)) == "1.5"
    assert len(clip("x" * 1000)) <= 60 and "..." in clip("x" * 1000)


def test_recording_error_keeps_its_location() -> None:
    err = RecordingError("/data/d/odometry.csv", "bad " * 200, column="speed", row=3)
    text = str(err)
    assert text.startswith("/data/d/odometry.csv, column 'speed', row 3: bad bad")
    assert len(text) <= MESSAGE_LIMIT + 60


def test_ctrl_c_is_one_line_and_status_130(capsys: pytest.CaptureFixture[str]) -> None:
    def interrupted() -> None:
        raise KeyboardInterrupt

    with pytest.raises(SystemExit) as exc:
        report_errors("trackfw-run", interrupted)
    assert exc.value.code == 130
    assert capsys.readouterr().err == "trackfw-run: interrupted\n"


def test_file_system_errors_are_one_line(tmp_path: Path,
                                         capsys: pytest.CaptureFixture[str]) -> None:
    (tmp_path / "f").write_text("x")

    with pytest.raises(SystemExit) as exc:
        report_errors("trackfw-run", lambda: (tmp_path / "f" / "out").mkdir())
    assert exc.value.code == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "Not a directory" in err


# ---------------------------------------------------------------- bounded YAML


def _bomb(levels: int) -> str:
    lines = ["x0: &l0 [" + ", ".join(["lol"] * 9) + "]"]
    lines += [f"x{i}: &l{i} [" + ", ".join([f"*l{i - 1}"] * 9) + "]" for i in range(1, levels + 1)]
    return "\n".join(lines) + f"\nv: *l{levels}\n"


@pytest.mark.parametrize(("text", "fragment"), [
    (_bomb(8), "expands to more than 100000 nodes"),
    ("[" * 300 + "]" * 300, "nested deeper than 32 levels"),
    ("a: " + "{b: " * 100 + "1" + "}" * 100, "nested deeper than 32 levels"),
    ("a: &a [1, *a]", "recursive alias"),
    ("a: !!python/object/apply:os.system [true]", "could not determine a constructor"),
    ("a: [1, 2", "not valid YAML"),
])
def test_bounded_yaml_refuses(text: str, fragment: str) -> None:
    with pytest.raises(YamlBoundError, match=fragment.replace("(", r"\(")):
        load_yaml_bounded(text)


def test_bounded_yaml_reads_what_safe_load_reads() -> None:
    text = (Path(CONF_DIR) / "config.yaml").read_text()
    assert load_yaml_bounded(text) == yaml.safe_load(text)
    shared = "a: &x {k: [1, 2]}\nb: *x\nc: *x\n"
    assert load_yaml_bounded(shared) == yaml.safe_load(shared)
    assert load_yaml_bounded(_bomb(3)) == yaml.safe_load(_bomb(3))   # ~15,000 nodes: allowed
    with pytest.raises(YamlBoundError, match="larger than 10 bytes"):
        load_yaml_bounded("a: 123456789", YamlLimits(max_bytes=10))


# ---------------------------------------------------------------- the run manifest


def test_manifest_accepts_only_the_same_config_input_and_outputs(tmp_path: Path) -> None:
    rec = tmp_path / "drive"
    write_recording(make_recording(duration_s=0.3, seed=1), rec, "csv")
    out = tmp_path / "out"
    out.mkdir()
    for name in ("metrics.csv", "tracks.parquet"):
        (out / name).write_text(name)
    digest = input_digest(rec)
    write_manifest(out, ["tracks.parquet", "metrics.csv"], "cfg: 1\n", digest)
    assert verify(out, "cfg: 1\n", digest) and verify(out)
    assert not verify(out, "cfg: 2\n", digest)
    assert not verify(out, "cfg: 1\n", input_digest(None))
    assert not verify(out, "cfg: 1\n", digest, code_digest())   # written without a code
    write_manifest(out, ["tracks.parquet", "metrics.csv"], "cfg: 1\n", digest, "code 1")
    assert verify(out, "cfg: 1\n", digest, "code 1")
    assert not verify(out, "cfg: 1\n", digest, "code 2")        # trackfw edited: run again
    (out / "tracks.parquet").write_text("tracks.parquet, altered")
    assert not verify(out)
    (out / "tracks.parquet").write_text("tracks.parquet")
    assert verify(out)
    odo = rec / "odometry.csv"                          # a recording edited in place
    odo.write_text(odo.read_text().replace("20.0", "20.5", 1))
    assert input_digest(rec) != digest
    invalidate(out)
    assert not (out / "manifest.json").exists() and not (out / "metrics.csv").exists()
    assert not verify(out)


# ---------------------------------------------------------------- SensorFrame


def _frame(**kw: object) -> SensorFrame:
    base: dict[str, object] = dict(t=1.0, sensor="lidar", frame=3, z=np.zeros((2, 4)),
                                   measures=("x", "y", "vx", "vy"),
                                   object_id=np.array([-1, 7]), speed_mps=10.0,
                                   yaw_rate_rps=0.0)
    return SensorFrame(**{**base, **kw})  # type: ignore[arg-type]


@pytest.mark.parametrize(("kw", "fragment"), [
    ({"z": np.zeros((2, 3))}, "z: expected shape (M, 4)"),
    ({"z": np.zeros(4)}, "z: expected shape (M, 4)"),
    ({"z": np.array([[0.0, np.nan, 0.0, 0.0], [0.0] * 4])}, "z: non-finite value nan at row 0"),
    ({"z": [["a", "b", "c", "d"]]}, "z: expected an (M, m) array of numbers"),
    ({"object_id": np.array([1, 2, 3])}, "object_id: expected shape (2,)"),
    ({"object_id": np.array([0.5, 1.0])}, "object_id: expected an (M,) array of integers"),
    ({"t": float("nan")}, "t: expected a finite number"),
    ({"speed_mps": float("inf")}, "speed_mps: expected a finite number"),
    ({"yaw_rate_rps": "fast"}, "yaw_rate_rps: expected a finite number"),
    ({"fov_deg": (10.0, -10.0)}, "fov_deg: expected lo < hi"),
])
def test_sensor_frame_validates_its_arrays(kw: dict[str, object], fragment: str) -> None:
    with pytest.raises(FrameError) as exc:
        _frame(**kw)
    assert fragment in str(exc.value)
    assert str(exc.value).startswith("SensorFrame(sensor 'lidar', frame 3).")


def test_sensor_frame_converts_plain_lists() -> None:
    f = _frame(z=[[1, 2, 3, 4]], object_id=[5])
    assert f.z.dtype == np.float64 and f.object_id.dtype == np.int64 and f.M == 1


# ---------------------------------------------------------------- the tracker guard


class _FailsAt(Tracker):
    """A tracker whose update raises on one frame, as scipy does on absurd values."""

    fail_frame: int = -1

    def update(self, state: TrackerState, frame: SensorFrame) -> TrackerState:
        if frame.sensor == "radar" and frame.frame == self.fail_frame:
            raise np.linalg.LinAlgError("Matrix is not positive definite")
        return super().update(state, frame)


def _tracker(fail_frame: int) -> Tracker:
    base = build_tracker(CONF_DIR + "/tracker/paper.yaml")
    fields = {k: getattr(base, k) for k in type(base).model_fields}
    return _FailsAt(**fields, fail_frame=fail_frame)


def test_a_frame_the_tracker_cannot_process_is_dropped_and_counted() -> None:
    rec = make_recording(duration_s=1.0, noise_std_m=0.1, seed=3)
    frames = list(iter_frames(rec))
    tracks, out = run_tracker(_tracker(2), frames)
    assert len(out) == len(frames) - 1
    res = track_and_score(_tracker(2), [rec], "s")
    table = res.runtime_table("s")
    assert table["dropped_frames"].tolist() == [1]
    assert table["frames"].tolist() == [len(frames)]
    with pytest.raises(RecordingError, match="the tracker dropped 1 frame"):
        track_and_score(_tracker(2), [rec], "s", strict=True)
    clean = track_and_score(_tracker(-1), [rec], "s")
    assert clean.runtime_table("s")["dropped_frames"].tolist() == [0]


def test_an_absurd_but_finite_frame_never_raises() -> None:
    """A detection at 1e155 m: the pipeline drops what cannot be processed and the
    output stays finite (on either path of the tracker)."""
    rec = make_recording(duration_s=1.0, noise_std_m=0.1, seed=3)
    frames = list(iter_frames(rec))
    k = next(i for i, f in enumerate(frames) if f.M)
    frames[k] = replace(frames[k], z=np.full_like(frames[k].z, 1e155))
    tracks, out = run_tracker(build_tracker(CONF_DIR + "/tracker/paper.yaml"), frames)
    assert np.isfinite(tracks[["x", "y", "vx", "vy"]].to_numpy()).all()
    assert len(out) >= len(frames) - 2


if __name__ == "__main__":
    sys.exit(pytest.main([__file__]))
