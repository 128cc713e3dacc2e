"""experiments/kitti: the committed RESULTS.md is what report.py makes of the committed
tables, and the experiment refuses a missing KITTI folder in one line (the data itself
is never needed here)."""

from __future__ import annotations

from pathlib import Path

import pandas as pd
import pytest

from experiments.kitti import report
from experiments.kitti.definitions import CHOSEN, PAPER, START, TRIALS, overrides
from experiments.kitti.run import ENV, kitti_dir

HERE = Path(__file__).resolve().parents[1] / "experiments" / "kitti"


def _body(text: str) -> list[str]:
    """RESULTS.md without its provenance line (it names the commit)."""
    return [ln for ln in text.splitlines() if not ln.startswith("trackfw ")]


def test_results_are_the_report_of_the_committed_tables() -> None:
    metrics = pd.read_csv(HERE / "metrics.csv")
    runs = pd.read_csv(HERE / "configs.csv")
    text = report.report(metrics, pd.read_csv(HERE / "tuning.csv"), runs)
    assert _body(text) == _body((HERE / "RESULTS.md").read_text())
    # the claim of the issue: the chosen configuration beats the paper's on validation
    val = metrics[(metrics["split"] == "val") & (metrics["run"] == "all")]
    score = val.pivot_table(index="config", columns="metric", values="value")
    assert score.loc[CHOSEN, "mota"] > score.loc[PAPER, "mota"]
    assert score.loc[CHOSEN, "idf1"] > score.loc[PAPER, "idf1"]
    assert bool(runs["shipped_is_tuned"].iloc[0])         # tracker=lidar_mot is that point


def test_tuning_is_the_whole_study() -> None:
    """tuning.csv holds every trial of the study, the shipped point before it first."""
    tuning = pd.read_csv(HERE / "tuning.csv")
    assert list(tuning["trial"]) == list(range(TRIALS))
    assert tuning.loc[0, "overrides"] == " ".join(["tracker.manager.max_misses=1000",
                                                    *overrides(START)])
    assert (tuning["objective"] == (tuning["mota"] + tuning["idf1"]) / 2).all()


def test_missing_kitti_folder(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.delenv(ENV, raising=False)
    with pytest.raises(SystemExit, match=f"--kitti PATH or \\${ENV}"):
        kitti_dir(None)
    (tmp_path / "label_02").mkdir()
    with pytest.raises(SystemExit, match="poses: no such folder"):
        kitti_dir(str(tmp_path))
    (tmp_path / "poses").mkdir()
    monkeypatch.setenv(ENV, str(tmp_path))
    assert kitti_dir(None) == tmp_path
