"""experiments/best/report.py: RESULTS.md from the tables its compute step writes."""

from __future__ import annotations

from pathlib import Path

import pandas as pd

from experiments.best import report


def _scores() -> pd.DataFrame:
    rows = []
    mse = {"radar": [0.3, 0.3, 0.1, 0.3], "lidar": [0.5, 0.1, 0.3, 0.3]}
    fused = {("best", "highway"): [0.2, 0.09, 0.05, 0.2],     # 4 of 4 below
             ("best", "bend"): [0.2, 0.2, 0.05, 0.2],          # y above the lidar's 0.1
             ("paper", "highway"): [0.4, 0.2, 0.2, 0.3], ("paper", "bend"): [0.4, 0.2, 0.2, 0.3]}
    for (tracker, scen), f in fused.items():
        for source, values in {**mse, "fusion": f}.items():
            rows += [{"tracker": tracker, "scenario": scen, "source": source,
                      "metric": f"mse_{c}", "value": v}
                     for c, v in zip(("x", "y", "vx", "vy"), values, strict=True)]
        mot = {"mota": 0.9, "idf1": 0.95 if tracker == "best" else 0.2, "hota": 0.7,
               "gospa": 3.0, "fp": 60.0, "duration_s": 120.0, "idsw_per_min": 0.5,
               "idsw_in_view_per_min": 0.5, "idsw_reentry_per_min": 0.0}
        rows += [{"tracker": tracker, "scenario": scen, "source": "fusion", "metric": k,
                  "value": v} for k, v in mot.items()]
    return pd.DataFrame(rows)


def test_report_counts_the_components_and_states_each_target(tmp_path: Path) -> None:
    _scores().to_csv(tmp_path / "scores.csv", index=False)
    text = report.main(tmp_path).read_text()
    assert ("Below the better raw sensor: tracker=best on 7 of 8 components, tracker=paper "
            "on 0 of 8 components." in text)
    assert "- tracker=best, MSE: 7 of 8 components (7 of 8 met; all 8 missed)." in text
    assert ("- tracker=best, bend: IDF1 0.95 (met); identity switches 0.5 per minute (met)"
            in text)
    assert "tracker=paper, bend" not in text          # the targets are stated for best only
    assert "No sweep has run" in text
    assert "| best | highway | 0.9 | 0.95 | 0.7 | 3 | 30 |" in text     # fp_per_min = 60 * 60 / 120
