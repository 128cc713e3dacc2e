"""Hydra callbacks of ``trackfw-run`` (``hydra.callbacks`` in conf/config.yaml)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from hydra.experimental.callback import Callback
from omegaconf import DictConfig

__all__ = ["SweepSummary"]


class SweepSummary(Callback):
    """At the end of a ``-m`` sweep, print one table of every finished job of its sweep
    directory (``trackfw-collect``'s: fused MSE per component, the better sensor's,
    availability, time per frame, 4 significant digits)."""

    def on_multirun_end(self, config: DictConfig, **kwargs: Any) -> None:
        from trackfw.cli.collect import COLUMNS, collect, format_summary, summary_table
        from trackfw.errors import TrackfwError

        sweep = Path(str(config.hydra.sweep.dir))
        try:
            summary = summary_table(collect([sweep]))
        except TrackfwError as err:
            print(f"sweep summary: {err}")
            return
        table = summary[[c for c in COLUMNS if c in summary and c != "experiment"]]
        print(f"sweep summary ({sweep}; trackfw-collect {sweep} --out FILE.csv writes it):")
        print(format_summary(table))
