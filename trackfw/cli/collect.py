"""``trackfw-collect``: a Hydra multirun of ``trackfw-run`` as one table.

::

    trackfw-collect multirun/ablations/association [multirun/ablations/motion ...]
    trackfw-collect multirun/ablations/association --out summary.csv

prints one row per (sweep, configuration, scenario): the fused MSE per component, the
better raw sensor's, the fused availability and longest outage, the tracker's time per
frame, and whether fusion beats the better sensor on all four components
(:func:`summary_table`); ``--out`` also writes it as CSV. A directory that does not
exist, holds no finished job, or holds an unreadable result file prints
``trackfw-collect: error: <message>`` on one line and exits with status 2.
The ablation experiment (experiments/ablations/) builds its RESULTS.md on
:func:`collect` and :func:`summary_table`.

Each finished job directory holds ``metrics.csv``, ``availability.csv``,
``runtime.csv`` and ``.hydra/overrides.yaml``. A job's *configuration label* is its
overrides minus the ones that only select data (``scenario``, ``scenario.*``,
``experiment``, ``seed``, ``data.path``): for example ``association=pda``.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Iterable
from pathlib import Path
from typing import NoReturn

import pandas as pd
import yaml

from trackfw.errors import TrackfwError

DATA_KEYS = ("scenario", "experiment", "seed", "data.path", "hydra.", "figures", "progress")


def config_label(overrides: Iterable[str]) -> str:
    """The overrides that change the tracker, joined by spaces ('paper' if none)."""
    keep = []
    for o in overrides:
        key = o.split("=", 1)[0].lstrip("+~")
        if key.startswith(DATA_KEYS) or key in DATA_KEYS:
            continue
        keep.append(o)
    return " ".join(sorted(keep)) or "paper"


def job_dirs(multirun: str | Path) -> list[Path]:
    """Finished job directories (those with ``metrics.csv``) under ``multirun``."""
    root = Path(multirun)
    if not root.is_dir():
        raise TrackfwError(f"{root}: no such multirun directory")
    return sorted(p.parent for p in root.rglob("metrics.csv"))


def _read(path: Path, read):  # type: ignore[no-untyped-def]
    try:
        return read(path)
    except (OSError, ValueError, yaml.YAMLError) as err:
        first = str(err).strip().splitlines()[0] if str(err).strip() else type(err).__name__
        raise TrackfwError(f"{path}: cannot read it ({first})") from None


def collect(multiruns: Iterable[str | Path]) -> dict[str, pd.DataFrame]:
    """``metrics``, ``availability``, ``runtime`` and ``mot`` (``mot_metrics.csv``) tables
    of every finished job.

    Each table gains the columns ``experiment`` (the multirun directory's name),
    ``config`` (:func:`config_label`) and ``job`` (the job directory).
    """
    parts: dict[str, list[pd.DataFrame]] = {"metrics": [], "availability": [], "runtime": [],
                                            "mot": []}
    files = {"metrics": "metrics.csv", "availability": "availability.csv",
             "runtime": "runtime.csv", "mot": "mot_metrics.csv"}
    for multirun in multiruns:
        for job in job_dirs(multirun):
            overrides_file = job / ".hydra" / "overrides.yaml"
            overrides = _read(overrides_file, lambda f: yaml.safe_load(f.read_text())) \
                if overrides_file.is_file() else []
            label = config_label(overrides or [])
            for name in parts:
                f = job / files[name]
                if not f.is_file():
                    continue
                df = _read(f, pd.read_csv)
                df.insert(0, "config", label)
                df.insert(0, "experiment", Path(multirun).name)
                df["job"] = str(job)
                parts[name].append(df)
    if not parts["metrics"]:
        raise TrackfwError(f"no finished job (metrics.csv) under {[str(m) for m in multiruns]}")
    return {k: pd.concat(v, ignore_index=True) if v else pd.DataFrame() for k, v in parts.items()}


MOT_SUMMARY = ("mota", "idf1", "hota", "gospa", "fp_per_min", "idsw_per_min")
"""The fused multi-object metrics of :func:`summary_table` (docs/evaluation.md)."""


def summary_table(tables: dict[str, pd.DataFrame]) -> pd.DataFrame:
    """One row per (experiment, config, scenario): fused MSE per component, the better
    single sensor's MSE, the fused availability, the fused multi-object metrics over every
    scored object (:data:`MOT_SUMMARY`, pooled over the runs) and the tracker's time per
    frame."""
    m = tables["metrics"]
    fused = m[m["source"] == "fusion"].pivot_table(
        index=["experiment", "config", "scenario"], columns="component", values="mse")
    sensors = m[m["source"] != "fusion"].groupby(["scenario", "source", "component"])["mse"] \
        .first().unstack("component")
    best = sensors.groupby("scenario").min()
    out = fused.reset_index()
    for comp in ("x", "y", "vx", "vy"):
        out[f"best_sensor_{comp}"] = out["scenario"].map(best[comp])
    a = tables["availability"]
    av = a[a["source"] == "fusion"].set_index(["experiment", "config", "scenario"])
    out = out.join(av[["availability", "longest_outage_s"]], on=["experiment", "config",
                                                                 "scenario"])
    mot = tables.get("mot", pd.DataFrame())
    if len(mot):
        pooled = mot[(mot["source"] == "fusion") & (mot["run"] == "all")].pivot_table(
            index=["experiment", "config", "scenario"], columns="metric", values="value")
        pooled["fp_per_min"] = 60.0 * pooled["fp"] / pooled["duration_s"]
        out = out.join(pooled[list(MOT_SUMMARY)], on=["experiment", "config", "scenario"])
    r = tables["runtime"]
    if len(r):
        rt = r.groupby(["experiment", "config", "scenario"])[["tracking_s", "frames"]].sum()
        rt["us_per_frame"] = 1e6 * rt["tracking_s"] / rt["frames"]
        out = out.join(rt["us_per_frame"], on=["experiment", "config", "scenario"])
    out["beats_best_sensor"] = [
        all(row[c] < row[f"best_sensor_{c}"] for c in ("x", "y", "vx", "vy"))
        for _, row in out.iterrows()]
    return out


def format_summary(table: pd.DataFrame) -> str:
    """The summary table as text, numbers to 4 significant digits."""
    from trackfw.evaluation.tables import format_significant

    with pd.option_context("display.width", 200, "display.max_columns", 30):
        return table.to_string(index=False, float_format=format_significant)


PROG = "trackfw-collect"
COLUMNS = ["experiment", "config", "scenario", "x", "y", "vx", "vy", "availability",
           "longest_outage_s", *MOT_SUMMARY, "us_per_frame", "beats_best_sensor"]


class _Parser(argparse.ArgumentParser):
    """Usage errors as one line (``trackfw-collect: error: ...``) and exit status 2."""

    def error(self, message: str) -> NoReturn:
        print(f"{PROG}: error: {message} (see {PROG} --help)", file=sys.stderr)
        sys.exit(2)


def main(argv: list[str] | None = None) -> int:
    """Console entry point (``trackfw-collect DIR [DIR ...] [--out CSV]``)."""
    ap = _Parser(prog=PROG, description="One table of the finished jobs of trackfw-run "
                                        "multiruns (fused MSE, availability, multi-object metrics, "
                                        "time per frame).")
    ap.add_argument("multirun", nargs="+", type=Path,
                    help="multirun directories (hydra.sweep.dir of trackfw-run experiment=...)")
    ap.add_argument("--out", type=Path, default=None, help="also write the table as CSV")
    args = ap.parse_args(argv)
    try:
        summary = summary_table(collect(args.multirun))
    except TrackfwError as err:
        print(f"{PROG}: error: {err}", file=sys.stderr)
        return 2
    table = summary[[c for c in COLUMNS if c in summary]]
    print(format_summary(table))
    if args.out is not None:
        from trackfw.cli.common import write_csv

        write_csv(table, args.out)
        print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
