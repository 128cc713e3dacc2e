"""What the seed-1 studies of experiments/best share: the tracker of a candidate (a
shipped configuration plus Hydra overrides of its tracker node) and one row of fused
scores per candidate and scenario."""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from typing import Any

#: the fused multi-object metrics each row keeps (pooled over the runs)
METRICS = ("idf1", "hota", "gospa", "mota", "fp", "fn", "idsw_per_min",
           "idsw_in_view_per_min", "idsw_reentry_per_min")


#: the studies of tracker=best_errors in the order they ran, each with the override that
#: undoes what it shipped in conf/tracker/best_errors.yaml (None: it shipped nothing there)
STUDIES = (("reid_reach", None),
           ("reid_choice", "++tracker.manager.reidentify_choice=unique"),
           ("per_model", None),
           ("reid_static", "++tracker.manager.reidentify_static_max_m=null"),
           ("confirm_gate", "++tracker.manager.confirm_gate=false"
                            " ++tracker.manager.confirm_gate_max_speed_mps=null"))


def as_of(study: str, tracker: str) -> list[str]:
    """The overrides that take ``tracker=<tracker>`` back to what it was when ``study``
    ran: the knobs the studies after it shipped, undone (tracker=best_errors only; the
    other bases ship none of them), so that a study run again scores the base it scored."""
    names = [name for name, _ in STUDIES]
    if tracker != "best_errors":
        return []
    return [o for _, undo in STUDIES[names.index(study) + 1:] if undo is not None
            for o in undo.split()]


def build_tracker(name: str, overrides: list[str]) -> Any:
    """``tracker=<name>`` with further Hydra overrides of the tracker node, built."""
    import trackfw
    from trackfw.cli.compose import tracker_node
    return trackfw.build(tracker_node([f"tracker={name}", *overrides]))


def score_row(name: str, overrides: list[str], scenario: str, recordings: list[Any],
              components: bool = False, tracker: str = "best_white") -> dict[str, Any]:
    """``tracker=<tracker>`` (default best_white: the base of the seed-1 studies) plus
    ``overrides`` on ``recordings``: :data:`METRICS` of the fusion, its ``mse_ratio``
    (the followed car's fused MSE over the better raw sensor's, the mean over x, y, vx,
    vy), with ``components`` each component's ratio (``ratio_<c>``), and the seconds it
    took; printed in one line."""
    from trackfw.evaluation.objective import mse_ratio, mse_ratios
    from trackfw.pipeline import track_and_score

    t0 = time.perf_counter()
    res = track_and_score(build_tracker(tracker, overrides), recordings, scenario)
    mot = res.mot[(res.mot["source"] == "fusion") & (res.mot["run"] == "all")
                  ].set_index("metric")["value"]
    per = mse_ratios(res.metrics) if components else {}
    row = {"candidate": name, "scenario": scenario, "tracker": tracker,
           "overrides": " ".join(overrides),
           **{m: float(mot[m]) for m in METRICS},
           "mse_ratio": float(mse_ratio(res.metrics, "mean")),
           **{f"ratio_{k}": v for k, v in per.items()},
           "seconds": time.perf_counter() - t0}
    print(f"{name:36s} {scenario:8s} idf1 {row['idf1']:.4f} idsw/min "
          f"{row['idsw_per_min']:.2f} (in view {row['idsw_in_view_per_min']:.2f}, "
          f"re-entry {row['idsw_reentry_per_min']:.2f}) hota {row['hota']:.4f} "
          f"gospa {row['gospa']:.3f} mse ratio {row['mse_ratio']:.4f}"
          + "".join(f" {k} {v:.3f}" for k, v in per.items()), flush=True)
    return row


def identity_by_knob(table: Any, knob: str) -> Any:
    """A seed-1 study's rows (one per base, ``knob`` value and scenario) pivoted: index
    (base, knob value), columns (``idsw_per_min`` / ``hota``, scenario)."""
    return table.pivot_table(index=["base", knob], columns="scenario",
                             values=["idsw_per_min", "hota"])


def fewer_switches(candidate: Any, reference: Any, hota_slack: float = 0.005) -> bool:
    """The studies' rule: ``candidate`` (a row of :func:`identity_by_knob`) has fewer
    identity switches a minute summed over the scenarios than ``reference``, with HOTA on
    none more than ``hota_slack`` below it."""
    return bool(candidate["idsw_per_min"].sum() < reference["idsw_per_min"].sum()
                and (candidate["hota"] >= reference["hota"] - hota_slack).all())


def study_parser(doc: str | None, bases: Sequence[str], out: str,
                 jobs: int = 1) -> Any:
    """The command line every seed-1 study here shares: ``--bases`` (of ``bases``),
    ``--out`` (default ``out``), ``--jobs`` (default ``jobs``); ``doc`` as its help."""
    import argparse

    ap = argparse.ArgumentParser(description=doc,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--bases", nargs="*", default=list(bases), choices=list(bases))
    ap.add_argument("--out", default=out)
    ap.add_argument("--jobs", type=int, default=jobs, help=f"processes (default {jobs})")
    return ap


def run_study(score: Callable[..., dict[str, Any]], bases: Sequence[str],
              values: Sequence[Any], jobs: int, out: str,
              picks: Callable[[Any], Any], keep_other: str | None = None) -> int:
    """A seed-1 study's grid: ``score(base, value, scenario)`` for every base, knob value
    and scenario (highway, bend) on ``jobs`` processes, the rows written to the CSV
    ``out`` and the study's ``picks`` of them printed. With ``keep_other`` (the knob's
    column) the rows of ``out`` of the bases and values not run now are kept."""
    from concurrent.futures import ProcessPoolExecutor
    from pathlib import Path

    import pandas as pd

    tasks = [(b, v, s) for b in bases for v in values for s in ("highway", "bend")]
    with ProcessPoolExecutor(max_workers=jobs) as pool:
        rows = list(pool.map(score, *zip(*tasks, strict=True)))
    table = pd.DataFrame(rows)
    if keep_other is not None and Path(out).is_file():
        old = pd.read_csv(out)
        kept = ~(old["base"].isin(bases) & old[keep_other].isin(values))
        table = pd.concat([old[kept], table], ignore_index=True)
    table.to_csv(out, index=False)
    print(picks(table).to_string(index=False))
    return 0
