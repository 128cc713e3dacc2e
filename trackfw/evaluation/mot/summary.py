"""Every multi-object metric of a source over its runs, as one long table."""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
import pandas as pd

from trackfw.evaluation.mot.clear import OVERALL, clear_mot
from trackfw.evaluation.mot.config import MotConfig
from trackfw.evaluation.mot.gospa import GospaFrames, gospa_frames, gospa_summary
from trackfw.evaluation.mot.hota import hota
from trackfw.evaluation.mot.scene import MotScene, scored_scene

__all__ = ["MOT_COLUMNS", "SUMMARY_METRICS", "format_mot_table", "mot_metrics"]

MOT_COLUMNS: tuple[str, ...] = ("run", "metric", "value")
"""Columns of :func:`mot_metrics`' table (``trackfw-run`` adds ``scenario, source``)."""

SUMMARY_METRICS: tuple[str, ...] = ("mota", "idf1", "hota", "gospa", "idsw_per_min",
                                    "idsw_in_view_per_min", "fp_per_frame")
"""Metrics printed by :func:`format_mot_table`."""


def mot_metrics(scenes: Mapping[str, MotScene], config: MotConfig | None = None,
                ) -> tuple[pd.DataFrame, dict[str, GospaFrames]]:
    """CLEAR MOT, IDF1, HOTA and GOSPA of one source, per run and pooled.

    Each scene is first reduced by :func:`scored_scene` (tracks on ignored objects
    removed), then scored by :func:`trackfw.evaluation.mot.clear_mot` (motmetrics),
    :func:`trackfw.evaluation.mot.hota` (TrackEval) and
    :func:`trackfw.evaluation.mot.gospa_frames`. Derived: ``idsw_per_min`` (identity
    switches per minute of drive, the duration being first to last frame; split into
    ``idsw_in_view_per_min`` and ``idsw_reentry_per_min``) and
    ``fp_per_frame``; ``n_frames`` and ``duration_s``.

    Parameters
    ----------
    scenes : mapping of str to MotScene
        One scene per run (key: the run's name; must not be ``"all"``).
    config : MotConfig, optional
        Defaults to ``MotConfig()``.

    Returns
    -------
    table : DataFrame
        Columns :data:`MOT_COLUMNS`: one row per run and metric, then the rows of run
        ``"all"`` (pooled over the runs).
    gospa : dict of str to GospaFrames
        The per-frame GOSPA of each run.
    """
    cfg = config or MotConfig()
    if OVERALL in scenes:
        raise ValueError(f"mot_metrics: a run may not be named {OVERALL!r}")
    scored = {k: scored_scene(s, cfg.max_distance_m) for k, s in scenes.items()}
    clear = clear_mot(scored, cfg.max_distance_m, cfg.reentry_s)
    hot = hota(scored, cfg.max_distance_m)
    frames = {k: gospa_frames(s, cfg.gospa_c_m, cfg.gospa_p) for k, s in scored.items()}
    gos = gospa_summary(frames)
    n_frames = {k: s.n_frames for k, s in scored.items()}
    duration = {k: s.duration_s for k, s in scored.items()}
    n_frames[OVERALL] = sum(n_frames.values())
    duration[OVERALL] = sum(duration.values())
    rows = []
    for run in [*scenes, OVERALL] if scenes else []:
        values = {**clear[run], **hot[run], **gos[run]}
        minutes = duration[run] / 60.0
        for key in ("idsw", "idsw_in_view", "idsw_reentry"):
            values[f"{key}_per_min"] = values[key] / minutes if minutes > 0 else np.nan
        values["fp_per_frame"] = (values["fp"] / n_frames[run] if n_frames[run] else np.nan)
        values["n_frames"] = float(n_frames[run])
        values["duration_s"] = duration[run]
        rows += [{"run": run, "metric": m, "value": v} for m, v in values.items()]
    return pd.DataFrame(rows, columns=list(MOT_COLUMNS)), frames


def format_mot_table(table: pd.DataFrame, metrics: tuple[str, ...] = SUMMARY_METRICS,
                     digits: int = 4) -> str:
    """The pooled (run ``"all"``) values of ``metrics``, one row per source (and scenario),
    each with ``digits`` significant digits.

    ``table`` needs ``source, run, metric, value`` (and optionally ``scenario``), as in
    ``mot_metrics.csv``.
    """
    t = table[table["run"] == OVERALL]
    keys = ["scenario", "source"] if "scenario" in t.columns else ["source"]
    wide = t.pivot_table(index=keys, columns="metric", values="value", sort=False)
    cols = [m for m in metrics if m in wide.columns]
    shown = wide[cols].reset_index()
    from trackfw.evaluation.tables import format_significant

    return shown.to_string(index=False, float_format=lambda v: format_significant(v, digits))
