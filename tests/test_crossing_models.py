"""experiments/crossing/models.py: its trackers are run.py's with another motion model,
and its reading follows the numbers (a bar met is said to be met)."""

from __future__ import annotations

import sys
from pathlib import Path

import pandas as pd
import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from experiments.crossing.models import (  # noqa: E402
    MOTIONS,
    closeness,
    make_tracker,
    reading,
)
from trackfw.errors import ConfigError  # noqa: E402
from trackfw.motion import ConstantTurn  # noqa: E402


def _tables(swaps: dict[tuple[str, str], int], map_swaps: dict[float, int],
            runs: int = 20) -> tuple[pd.DataFrame, pd.DataFrame]:
    rows = [{"method": m, "motion": mo, "scenario": "crossing", "seed": s,
             "principal_swapped": float(s < n)}
            for (m, mo), n in swaps.items() for s in range(runs)]
    maps = [{"q": q, "seed": s, "map_swapped": s < n, "map_gain": 1.0}
            for q, n in map_swaps.items() for s in range(runs)]
    return pd.DataFrame(rows), pd.DataFrame(maps)


def test_reading_says_which_pairs_meet_the_bar_and_when_none_does() -> None:
    none = {("mht", "cv 2"): 7, ("pmbm", "cv 2"): 11, ("mht", "ct"): 9}
    df, mp = _tables(none, {0.2: 3, 2.0: 9})
    text = " ".join(reading(df, mp))
    assert "None is within issue 18's 1 of 20" in text
    assert "fewest at q = 0.2 (3)" in text and "No q of these" in text
    assert "swap in 7-11 of the 20" in text and "fewest `mht` with `cv 2` (7)" in text
    df, mp = _tables({**none, ("mht", "ct"): 1}, {0.2: 1, 2.0: 9})
    text = " ".join(reading(df, mp))
    assert "Within issue 18's 1 of 20: `mht` with `ct`." in text
    assert "No q of these" not in text


def test_trackers_take_the_named_motion_and_the_pmbm_refuses_an_imm() -> None:
    mht = make_tracker("mht", MOTIONS["ct"][0]())
    assert isinstance(mht.motion, ConstantTurn)
    with pytest.raises((ConfigError, ValueError), match="single motion model"):
        make_tracker("pmbm", MOTIONS["imm cv"][0]())


def test_the_crossing_brings_the_cars_within_the_noise() -> None:
    d_min, close_s = closeness()
    assert 0.0 < d_min < 0.5          # offset 0.5 m along track at the lane's middle
    assert 0.2 < close_s < 2.0
