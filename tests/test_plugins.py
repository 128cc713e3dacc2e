"""User-written components plug in by ``_target_`` from outside trackfw: a multiple-model
motion model (tests/plugins/my_motion.py) and a soft associator
(tests/plugins/my_soft_association.py), run through ``trackfw-run`` and through
``build_tracker`` + ``run_tracker`` on simulated drives. The tracker never asks what they
are: they declare it (``accepts_soft_association``, ``soft``, ``required_gate``) and
implement the family's verbs."""

from __future__ import annotations

import logging
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml

from trackfw import ConfigError, build_tracker, run_tracker
from trackfw.gating import ChiSquareGate
from trackfw.recording import iter_frames
from trackfw.simulate import load_scenario, simulate

ROOT = Path(__file__).resolve().parents[1]
PAPER = ROOT / "conf" / "tracker" / "paper.yaml"
CV = {"_target_": "trackfw.motion.ConstantVelocity", "process_noise": "continuous_white_noise",
      "accel_noise_psd": 0.5}
BANK = "plugins.my_motion.StaticMultipleModel"
SOFT = "plugins.my_soft_association.LikelihoodWeighted"


def bank(psds: tuple[float, float], mu: tuple[float, float] = (0.5, 0.5)) -> dict:
    return {"_target_": BANK, "initial_probabilities": list(mu),
            "models": [{**CV, "accel_noise_psd": q} for q in psds]}


def tracker_with(**nodes: dict):
    cfg = yaml.safe_load(PAPER.read_text())
    cfg.update(nodes)
    return build_tracker(cfg)


@pytest.fixture(scope="module")
def drive() -> list:
    rec = simulate(load_scenario("bend", {"repetitions": 1, "duration_s": 12.0}), seed=0)[0]
    return list(iter_frames(rec))


def trackfw_run(tmp_path: Path, *overrides: str) -> Path:
    """``trackfw-run`` in this process (the plugins are importable from tests/)."""
    from trackfw.cli.run import main

    out = tmp_path / "out"
    root = logging.getLogger()
    saved = (root.level, list(root.handlers))
    try:
        main([*overrides, "scenario.repetitions=1", "scenario.duration_s=15", "seed=0",
              f"hydra.run.dir={out}", "figures=false", "skip_done=false"])
    finally:
        for handler in root.handlers:
            if handler not in saved[1]:
                handler.close()
        root.setLevel(saved[0])
        root.handlers[:] = saved[1]
    return out


def mse(metrics: pd.DataFrame, source: str, component: str) -> float:
    row = metrics[(metrics["source"] == source) & (metrics["component"] == component)]
    return float(row["mse"].iloc[0])


def test_user_multiple_model_with_equal_models_is_the_single_model(drive: list) -> None:
    """Two identical models: the per-model prediction, ego compensation, correction and
    mixture of the plug-in reproduce the single model to rounding, and the model
    probabilities stay at their prior."""
    single = run_tracker(tracker_with(motion=CV), drive)[0]
    multi = run_tracker(tracker_with(motion=bank((0.5, 0.5), (0.3, 0.7))), drive)[0]
    assert len(single) > 100
    assert list(multi.columns) == [*single.columns, "p_model0", "p_model1"]
    np.testing.assert_array_equal(multi["track_id"], single["track_id"])
    for c in ("x", "y", "vx", "vy", "var_x", "var_vy"):
        np.testing.assert_allclose(multi[c], single[c], rtol=1e-9, atol=1e-9)
    np.testing.assert_allclose(multi["p_model0"], 0.3, atol=1e-9)


def test_user_multiple_model_through_trackfw_run(tmp_path: Path) -> None:
    """A quiet and an agile model on the bend drive: the fused velocity beats the raw
    lidar's, the model probabilities are probabilities and both models take part."""
    node = ("{_target_: " + BANK + ", initial_probabilities: [0.5, 0.5], models: ["
            + ", ".join("{_target_: trackfw.motion.ConstantVelocity, process_noise: "
                        f"continuous_white_noise, accel_noise_psd: {q}}}" for q in (0.1, 20.0))
            + "]}")
    out = trackfw_run(tmp_path, "scenario=bend", "~tracker.motion", f"+tracker.motion={node}")
    tracks = pd.read_parquet(out / "tracks.parquet")
    p = tracks[["p_model0", "p_model1"]].to_numpy()
    np.testing.assert_allclose(p.sum(axis=1), 1.0, atol=1e-12)
    assert p.min() > 5e-4                      # floored at min_probability (then normalised)
    assert 0.05 < p[:, 0].mean() < 0.95        # neither model is ignored
    metrics = pd.read_csv(out / "metrics.csv")
    for c in ("vx", "vy"):
        assert mse(metrics, "fusion", c) < mse(metrics, "lidar", c)


def test_user_soft_associator_through_trackfw_run(tmp_path: Path) -> None:
    """The plug-in's weights go to the PDA update with the gate it declares: the fused
    estimate beats the raw lidar and tracks live long (they are updated)."""
    out = trackfw_run(tmp_path, "~tracker.associator",
                      "+tracker.associator={_target_: " + SOFT + ", gate_probability: 0.99}")
    tracks = pd.read_parquet(out / "tracks.parquet")
    assert tracks["hits"].max() > 100
    metrics = pd.read_csv(out / "metrics.csv")
    for c in ("x", "vx"):
        assert mse(metrics, "fusion", c) < mse(metrics, "lidar", c)


def test_user_soft_associator_brings_its_gate(drive: list) -> None:
    """The tracker gates with the associator's declared gate, not its own: a gate that
    admits nothing leaves every track without an update."""
    wide = tracker_with(associator={"_target_": SOFT, "gate_probability": 0.99})
    assert wide.active_gate == ChiSquareGate(probability=0.99, covariance="innovation")
    shut = tracker_with(associator={"_target_": SOFT, "gate_probability": 1e-12},
                        gate={"_target_": "trackfw.gating.ChiSquareGate", "probability": 0.99,
                              "covariance": "innovation"})
    assert run_tracker(wide, drive)[0]["hits"].max() > 50
    assert run_tracker(shut, drive)[0]["hits"].max() == 1


def test_user_soft_associator_with_user_multiple_model_is_refused() -> None:
    """The restriction comes from the declarations of both plug-ins."""
    with pytest.raises(ConfigError, match="LikelihoodWeighted.*StaticMultipleModel"):
        tracker_with(motion=bank((0.1, 20.0)), associator={"_target_": SOFT})
