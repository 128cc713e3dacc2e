"""The tuning objective (trackfw.evaluation.objective), the scale factors of
``tuning.scale`` and an Optuna sweep of ``trackfw-run`` (tune extra)."""

from __future__ import annotations

import math
import subprocess
import sys
from pathlib import Path

import pandas as pd
import pytest
import yaml

from trackfw.cli.tuning import scaled_tracker
from trackfw.errors import ConfigError, TrackfwError
from trackfw.evaluation.objective import (
    TuningConfig,
    idf1_loss,
    mse_ratio,
    mse_ratios,
    nees_band,
    objective,
    objective_from_dir,
)


def metrics_table() -> pd.DataFrame:
    rows = []
    mse = {"radar": (1.0, 2.0, 0.5, 1.0), "lidar": (2.0, 1.0, 1.0, 0.25),
           "fusion": (0.5, 0.5, 0.5, 0.5)}
    for src, values in mse.items():
        for c, v in zip(("x", "y", "vx", "vy"), values, strict=True):
            rows.append({"scenario": "s", "source": src, "component": c, "mse": v, "n": 10})
    return pd.DataFrame(rows)


def mot_table(idf1: float) -> pd.DataFrame:
    return pd.DataFrame([
        {"scenario": "s", "source": "fusion", "run": "r0", "metric": "idf1", "value": 0.1},
        {"scenario": "s", "source": "fusion", "run": "all", "metric": "idf1", "value": idf1},
        {"scenario": "s", "source": "fusion", "run": "all", "metric": "mota", "value": 0.3},
    ])


def consistency_table(means: tuple[float, ...], ns: tuple[int, ...]) -> pd.DataFrame:
    rows = []
    for i, (m, n) in enumerate(zip(means, ns, strict=True)):
        for metric, v in (("mean", m), ("dof", 4.0), ("n", n), ("in_band", 0.9)):
            rows.append({"scenario": "s", "run": f"r{i}", "source": "fusion",
                         "quantity": "nees", "metric": metric, "value": v})
        rows.append({"scenario": "s", "run": f"r{i}", "source": "fusion", "quantity": "nis",
                     "metric": "mean", "value": 99.0})
    return pd.DataFrame(rows)


def test_mse_ratio_is_fused_over_the_better_sensor_per_component() -> None:
    m = metrics_table()
    # better sensor: x 1.0, y 1.0, vx 0.5, vy 0.25 -> ratios 0.5, 0.5, 1.0, 2.0
    assert mse_ratio(m, "mean") == pytest.approx(1.0)
    assert mse_ratio(m, "max") == pytest.approx(2.0)
    assert mse_ratios(m) == pytest.approx({"x": 0.5, "y": 0.5, "vx": 1.0, "vy": 2.0})


def test_mse_ratio_pools_scenarios_by_count() -> None:
    a, b = metrics_table(), metrics_table()
    b["scenario"] = "t"
    b.loc[b["source"] == "fusion", "mse"] = 1.5
    b["n"] = 30
    # fusion pooled: (0.5 * 10 + 1.5 * 30) / 40 = 1.25 on every component
    expect = sum(1.25 / v for v in (1.0, 1.0, 0.5, 0.25)) / 4
    assert mse_ratio(pd.concat([a, b]), "mean") == pytest.approx(expect)


def test_mse_ratio_without_fused_frames_is_infinite() -> None:
    m = metrics_table()
    m.loc[m["source"] == "fusion", "n"] = 0
    assert mse_ratio(m) == math.inf
    assert mse_ratios(m) == dict.fromkeys(("x", "y", "vx", "vy"), math.inf)
    with pytest.raises(TrackfwError, match="no raw sensor"):
        mse_ratio(m[m["source"] == "fusion"].assign(n=5))


def test_idf1_and_nees_terms() -> None:
    assert idf1_loss(mot_table(0.8)) == pytest.approx(0.2)
    with pytest.raises(TrackfwError, match="IDF1"):
        idf1_loss(mot_table(0.8).iloc[:1])
    # pooled mean NEES (2 * 10 + 8 * 30) / 40 = 6.5 against dof 4
    assert nees_band(consistency_table((2.0, 8.0), (10, 30))) == pytest.approx(
        abs(math.log(6.5 / 4.0)))
    assert nees_band(consistency_table((4.0,), (7,))) == 0.0


def test_weighted_objective_sums_the_weighted_terms() -> None:
    m, mot, cons = metrics_table(), mot_table(0.75), consistency_table((4.0 * math.e,), (5,))
    cfg = TuningConfig(objective="weighted", weights={"mse_ratio": 2.0, "idf1": 4.0,
                                                      "nees_band": 0.5})
    assert objective(m, mot, cons, cfg) == pytest.approx(2.0 * 1.0 + 4.0 * 0.25 + 0.5 * 1.0)
    assert objective(m, mot, cons, TuningConfig(objective="idf1")) == pytest.approx(0.25)
    assert objective(m, None, None) == pytest.approx(1.0)
    with pytest.raises(TrackfwError, match="weight > 0"):
        objective(m, mot, cons, TuningConfig(objective="weighted", weights={"idf1": 0.0}))
    with pytest.raises(TrackfwError, match="no table"):
        objective(m, None, None, TuningConfig(objective="nees_band"))


def test_tuning_config_refuses_bad_values() -> None:
    with pytest.raises(ValueError, match="objective"):
        TuningConfig(objective="rmse")  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="greater than or equal"):
        TuningConfig(weights={"idf1": -1.0})
    with pytest.raises(ValueError):
        TuningConfig(weights={"hota": 1.0})  # type: ignore[dict-item]


def test_objective_from_a_run_directory(tmp_path: Path) -> None:
    metrics_table().to_csv(tmp_path / "metrics.csv", index=False)
    mot_table(0.6).to_csv(tmp_path / "mot_metrics.csv", index=False)
    assert objective_from_dir(tmp_path) == pytest.approx(1.0)
    assert objective_from_dir(tmp_path, TuningConfig(objective="idf1")) == pytest.approx(0.4)
    with pytest.raises(TrackfwError, match="no table"):
        objective_from_dir(tmp_path, TuningConfig(objective="nees_band"))
    with pytest.raises(TrackfwError, match="metrics.csv: no such file"):
        objective_from_dir(tmp_path / "missing")


def test_scales_multiply_the_named_entries() -> None:
    node = {"sensors": {"radar": {"measurement_noise_var": [1.0, 2.0, 3.0, 4.0]}},
            "motion": {"accel_noise_psd": 0.5, "models": [{"q": 1.0}, {"q": 3.0}]}}
    out = scaled_tracker(node, {
        "r": {"paths": ["tracker.sensors.radar.measurement_noise_var"], "index": [2, 3],
              "factor": 10.0},
        "q": {"paths": ["tracker.motion.accel_noise_psd", "tracker.motion.models.1.q"],
              "index": None, "factor": 4.0}})
    assert out["motion"]["models"] == [{"q": 1.0}, {"q": 12.0}]
    assert out["sensors"]["radar"]["measurement_noise_var"] == [1.0, 2.0, 30.0, 40.0]
    assert out["motion"]["accel_noise_psd"] == 2.0
    assert node["motion"]["accel_noise_psd"] == 0.5       # a copy
    with pytest.raises(ConfigError, match="tuning.scale.q.paths: tracker.motion.nope"):
        scaled_tracker(node, {"q": {"paths": ["tracker.motion.nope"], "index": None,
                                    "factor": 2.0}})
    with pytest.raises(ConfigError, match="models.2.q: no such field"):
        scaled_tracker(node, {"q": {"paths": ["tracker.motion.models.2.q"], "index": None,
                                    "factor": 2.0}})
    with pytest.raises(ConfigError, match="out of range"):
        scaled_tracker(node, {"r": {"paths": ["tracker.sensors.radar.measurement_noise_var"],
                                    "index": [4], "factor": 2.0}})


@pytest.mark.parametrize("option, tracker", [("noise", "paper"), ("noise", "best"),
                                             ("imm_noise", "best")])
def test_every_tune_option_scales_fields_that_exist(option: str, tracker: str) -> None:
    """conf/tune/OPTION.yaml composes (with the Optuna sweeper) and every scale of it
    names fields of the tracker it is meant for; each factor moves its fields."""
    pytest.importorskip("hydra_plugins.hydra_optuna_sweeper")
    from omegaconf import OmegaConf

    from trackfw.cli.compose import compose
    from trackfw.cli.tuning import tuning_config

    cfg = compose([f"tune={option}", f"tracker={tracker}"])
    _, scales = tuning_config(cfg)
    assert scales
    node = OmegaConf.to_container(cfg.tracker, resolve=True)
    assert scaled_tracker(node, scales) == node                 # factors 1: unchanged
    for name, s in scales.items():
        moved = scaled_tracker(node, {name: {**s, "factor": 2.0}})
        assert moved != node, name


def trackfw_run(*args: str, cwd: Path) -> subprocess.CompletedProcess[str]:
    exe = Path(sys.executable).parent / "trackfw-run"
    return subprocess.run([str(exe), *args], cwd=cwd, capture_output=True, text=True,
                          timeout=600)


SMALL = ["scenario.repetitions=1", "scenario.duration_s=4"]


def test_a_run_without_the_objective_s_tables_still_succeeds(capsys) -> None:
    from trackfw.cli.run import _objective

    def fails() -> float:
        return mse_ratio(metrics_table().query("source == 'fusion'"))

    assert math.isnan(_objective(fails, "mse_ratio"))
    assert "tuning objective (mse_ratio): n/a (metrics table: no raw sensor" in \
        capsys.readouterr().out
    assert _objective(lambda: 0.25, "idf1") == 0.25


def test_a_bad_scale_is_one_line(tmp_path: Path) -> None:
    proc = trackfw_run(*SMALL, "figures=false", f"hydra.run.dir={tmp_path / 'run'}",
                       "+tuning.scale.r={paths: [tracker.sensors.radar.measurement_noise_var],"
                       " factor: -1}", cwd=tmp_path)
    assert proc.returncode == 2
    assert proc.stderr.strip() == ("trackfw-run: error: tuning.scale.r.factor: expected a "
                                   "number > 0, got -1")


def test_optuna_sweep_minimises_the_returned_objective(tmp_path: Path) -> None:
    pytest.importorskip("optuna")
    pytest.importorskip("hydra_plugins.hydra_optuna_sweeper")
    out = tmp_path / "sweep"
    args = ["tune=noise", *SMALL, "hydra.sweeper.n_trials=3", f"hydra.sweep.dir={out}"]
    proc = trackfw_run(*args, cwd=tmp_path)
    assert proc.returncode == 0, proc.stderr[-2000:]
    best = yaml.safe_load((out / "optimization_results.yaml").read_text())
    values = {}
    for job in sorted(p for p in out.iterdir() if p.is_dir()):
        cfg = yaml.safe_load((job / "config.yaml").read_text())
        assert cfg["seed"] == 1                    # the calibration drives
        values[job.name] = objective_from_dir(job)
        factor = cfg["tuning"]["scale"]["radar_N"]["factor"]
        paper = yaml.safe_load((Path(__file__).parents[1] / "conf" / "tracker" /
                                "paper.yaml").read_text())["sensors"]["radar"]
        tuned = yaml.safe_load((job / "tuned_tracker.yaml").read_text())
        assert tuned["sensors"]["radar"]["measurement_noise_var"] == pytest.approx(
            [v * factor for v in paper["measurement_noise_var"]])
    assert len(values) == 3
    assert best["best_value"] == pytest.approx(min(values.values()))
    # re-running the same sweep resumes it: every trial is found done, same best value
    again = trackfw_run(*args, cwd=tmp_path)
    assert again.returncode == 0, again.stderr[-2000:]
    assert again.stdout.count("already done") == 3
    assert yaml.safe_load((out / "optimization_results.yaml").read_text()) == best
