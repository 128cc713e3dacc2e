"""experiments/correlated/report.py: RESULTS.md from the tables its compute steps write."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import pandas as pd

from experiments.correlated import report


def _scores() -> pd.DataFrame:
    rows = []
    mse = {"radar": [0.3, 0.3, 0.1, 0.3], "lidar": [0.5, 0.1, 0.3, 0.3]}
    fused = {("best", "bend"): [0.2, 0.2, 0.05, 0.2],           # y above the lidar's 0.1
             ("correlated", "bend"): [0.2, 0.09, 0.05, 0.1]}    # 4 of 4 below
    for (tracker, scen), f in fused.items():
        for source, values in {**mse, "fusion": f}.items():
            rows += [{"tracker": tracker, "scenario": scen, "source": source,
                      "metric": f"mse_{c}", "value": v}
                     for c, v in zip(("x", "y", "vx", "vy"), values, strict=True)]
        rows += [{"tracker": tracker, "scenario": scen, "source": s, "metric": m, "value": v}
                 for s, m, v in (("fusion", "idf1", 0.95), ("fusion", "nees_mean", 4.2),
                                 ("fusion", "nees_in_band", 0.9), ("lidar", "nis_mean", 3.9),
                                 ("fusion", "us_per_frame", 1234.0))]
    return pd.DataFrame(rows)


def test_report_counts_components_and_judges_the_hour(tmp_path: Path) -> None:
    _scores().to_csv(tmp_path / "scores.csv", index=False)
    hour = {"command": "python experiments/correlated/hour.py", "nees_mean": 4.3,
            "nees_in_band": 0.93, "nees_above": 0.05, "nees_below": 0.02,
            "nees_window_mean_range": [3.0, 5.0], "nees_window_in_band_range": [0.9, 0.96],
            "pos_mse": 0.2, "vel_mse": 0.1, "update_us_mean": 1600.0, "path": "numpy (x)"}
    (tmp_path / "hour.json").write_text(json.dumps(hour))
    text = report.main(tmp_path).read_text()
    assert "Components strictly below the better sensor, of 8: best 3, correlated 4." in text
    assert "0.0900 / 0.1000 (lidar) **below**" in text
    assert "equivalent white: mean met, band missed." in text
    assert "| correlated | bend | 1234 |" in text


def test_committed_results_are_what_the_committed_tables_give(tmp_path: Path) -> None:
    """RESULTS.md as committed is report.py's output on the committed tables (the
    hand-written analysis after the marker kept)."""
    here = Path(report.__file__).parent
    out = tmp_path / "correlated"         # beside it, the reliability run it cites
    out.mkdir()
    (tmp_path / "reliability").mkdir()
    shutil.copy(here.parent / "reliability" / "long_run.json", tmp_path / "reliability")
    for p in here.iterdir():
        if p.suffix in (".csv", ".json", ".md"):
            shutil.copy(p, out / p.name)
    report.main(out)

    def body(p: Path) -> list[str]:        # the machine line is the reader's own
        return [x for x in p.read_text().splitlines() if not x.startswith("Machine: ")]

    assert body(out / "RESULTS.md") == body(here / "RESULTS.md")
