"""trackfw-convert udacity: both variants of the log (the earlier one has no yaw or
yaw-rate ground truth: L lines of 8 fields, R lines of 9) convert, say which they are,
and track."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from trackfw.cli.convert import main as convert_main
from trackfw.convert import read_udacity
from trackfw.errors import RecordingError
from trackfw.recording import load_recording

REPO = Path(__file__).resolve().parents[1]
LOG = REPO / "data" / "udacity" / "obj_pose-laser-radar-synthetic-input.txt"


def _earlier(path: Path) -> Path:
    """The shipped log without its last two fields (yaw_gt, yawrate_gt) on every line."""
    lines = [ln.split("\t")[:-2] for ln in LOG.read_text().splitlines() if ln.strip()]
    path.write_text("\n".join("\t".join(f) for f in lines) + "\n")
    return path


@pytest.fixture(scope="module")
def tracker():  # type: ignore[no-untyped-def]
    from hydra import compose, initialize_config_dir
    from omegaconf import OmegaConf

    import trackfw
    from trackfw.cli.simulate import register_configs

    register_configs()
    with initialize_config_dir(config_dir=str(REPO / "conf"), version_base=None):
        cfg = compose("config", overrides=["tracker=udacity"])
    return trackfw.build(OmegaConf.to_container(cfg.tracker, resolve=True))


@pytest.mark.parametrize("variant", ["current", "earlier"])
def test_both_variants_convert_and_track(tmp_path: Path, variant: str, tracker,  # type: ignore[no-untyped-def]
                                         capsys: pytest.CaptureFixture[str]) -> None:
    from trackfw.pipeline import track_and_score

    log = LOG if variant == "current" else _earlier(tmp_path / "earlier.txt")
    out = tmp_path / "rec"
    convert_main(["udacity", str(log), str(out)])
    said = capsys.readouterr().out
    assert f"{variant} variant" in said
    assert ("no yaw" in said) == (variant == "earlier")
    rec = load_recording(out)
    assert rec.extra_metadata["udacity_variant"] == variant
    assert rec.target_rtk is not None
    assert ("heading" in rec.target_rtk) == (variant == "current")
    assert read_udacity(log).attrs["variant"] == variant
    result = track_and_score(tracker, [rec], "udacity")
    fused = result.metrics[result.metrics["source"] == "fusion"].set_index("component")
    assert fused.loc["x", "n"] >= 499           # every line but the first (the birth)
    # the tuned filter's accuracy on this log (experiments/udacity: RMSE 0.065 m in x)
    assert fused.loc["x", "mse"] < 0.01 and fused.loc["y", "mse"] < 0.01


def test_a_file_mixing_the_variants_is_refused(tmp_path: Path) -> None:
    lines = LOG.read_text().splitlines()
    mixed = tmp_path / "mixed.txt"
    mixed.write_text("\n".join([lines[0], "\t".join(lines[1].split("\t")[:-2])]) + "\n")
    with pytest.raises(RecordingError, match=r"mixed.txt: line 2: R line has 9 fields, "
                                             r"expected 11 \(current variant, as line 1\)"):
        read_udacity(mixed)
    earlier = _earlier(tmp_path / "e.txt")
    np.testing.assert_array_equal(read_udacity(earlier)["yaw_gt"].isna(), True)
