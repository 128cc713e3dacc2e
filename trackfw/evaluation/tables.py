"""Summary tables of a per-frame evaluation: MSE (paper, section IV) and availability."""

from __future__ import annotations

import numpy as np
import pandas as pd

__all__ = [
    "COMPONENTS",
    "PAPER_SOURCE_ORDER",
    "availability_table",
    "format_mse_table",
    "format_significant",
    "mse_table",
    "order_sources",
]

COMPONENTS: tuple[str, ...] = ("x", "y", "vx", "vy")
"""State components scored, in the order of the paper's tables."""

PAPER_SOURCE_ORDER: tuple[str, ...] = ("radar", "lidar", "fusion")
"""Source names (case-insensitive) put first, in this order, in tables and figures."""

_GT_COLUMNS = tuple(f"gt_{c}" for c in COMPONENTS)


def order_sources(sources: list[str] | tuple[str, ...] | pd.Index) -> list[str]:
    """Order source names as in the paper: radar, lidar, fusion, then the others.

    Parameters
    ----------
    sources : sequence of str
        Distinct source names.

    Returns
    -------
    list of str
        The names matching ``radar``, ``lidar``, ``fusion`` (case-insensitive) in that
        order, then the others in their given order.
    """
    names = list(dict.fromkeys(str(s) for s in sources))
    rank = {name: i for i, name in enumerate(PAPER_SOURCE_ORDER)}
    return sorted(names, key=lambda s: (rank.get(s.lower(), len(rank)), names.index(s)))


def _require(per_frame: pd.DataFrame, columns: tuple[str, ...], what: str) -> None:
    missing = [c for c in columns if c not in per_frame.columns]
    if missing:
        raise ValueError(f"{what}: per-frame table lacks column(s) {missing}; it has "
                         f"{list(per_frame.columns)}")


def _has_gt(per_frame: pd.DataFrame) -> np.ndarray:
    return np.all(np.isfinite(per_frame[list(_GT_COLUMNS)].to_numpy(dtype=np.float64)), axis=1)


def mse_table(per_frame: pd.DataFrame) -> pd.DataFrame:
    """Mean squared error of each component, per scenario and source (paper, section IV).

    ``MSE on q = (1/N) sum_t (q_source_t - q_RTK_t)^2`` over the ``N`` found frames of all
    runs of the scenario pooled together (every sample weighs the same, so a longer run
    weighs more). A found frame whose estimate or ground truth of ``q`` is NaN is left
    out of that component's sum and count.

    Parameters
    ----------
    per_frame : DataFrame
        Per-frame rows as returned by :func:`trackfw.evaluation.evaluate_source`,
        concatenated over sources and runs, with an added ``scenario`` column. Needs
        ``scenario, source, found, x, y, vx, vy, gt_x, gt_y, gt_vx, gt_vy``.

    Returns
    -------
    DataFrame
        Long format, columns ``scenario, source, component, mse, n``: one row per scenario,
        source and component (``x, y, vx, vy``); ``mse`` in m^2 or (m/s)^2, NaN when
        ``n == 0``. Scenarios in order of appearance, sources by :func:`order_sources`.
    """
    _require(per_frame, ("scenario", "source", "found", *COMPONENTS, *_GT_COLUMNS), "mse_table")
    found = per_frame["found"].to_numpy(dtype=bool)
    est = per_frame[list(COMPONENTS)].to_numpy(dtype=np.float64)
    ref = per_frame[list(_GT_COLUMNS)].to_numpy(dtype=np.float64)
    err2 = (est - ref) ** 2
    ok = found[:, None] & np.isfinite(err2)
    sq = pd.DataFrame(np.where(ok, err2, 0.0), columns=list(COMPONENTS))
    cnt = pd.DataFrame(ok.astype(np.int64), columns=list(COMPONENTS))
    keys = [per_frame["scenario"].to_numpy(), per_frame["source"].astype(str).to_numpy()]
    sums = sq.groupby(keys, sort=False).sum()
    counts = cnt.groupby(keys, sort=False).sum()
    rows: list[dict[str, object]] = []
    for scenario in pd.unique(per_frame["scenario"]):
        in_scn = sums.index.get_level_values(0) == scenario
        for source in order_sources(sums.index[in_scn].get_level_values(1)):
            for comp in COMPONENTS:
                n = int(counts.loc[(scenario, source), comp])
                s = float(sums.loc[(scenario, source), comp])
                rows.append({"scenario": scenario, "source": source, "component": comp,
                             "mse": s / n if n else np.nan, "n": n})
    return pd.DataFrame(rows, columns=["scenario", "source", "component", "mse", "n"])


def _longest_outage(t_gt: np.ndarray, t_found: np.ndarray) -> float:
    """Longest gap between found times, with the span ends as sentinels (sorted input)."""
    if t_gt.size == 0:
        return float("nan")
    marks = np.concatenate([t_gt[:1], t_found, t_gt[-1:]])
    return float(np.max(np.diff(marks)))


def availability_table(per_frame: pd.DataFrame) -> pd.DataFrame:
    """Availability and longest outage of the target, per scenario and source.

    Only frames with ground truth (all of ``gt_x, gt_y, gt_vx, gt_vy`` finite) count.

    - ``availability`` = number of found frames / number of frames with ground truth,
      pooled over all runs of the scenario; NaN if no frame has ground truth.
    - ``longest_outage_s``: within one run, let ``T0`` and ``T1`` be the times of its
      first and last frame with ground truth and ``f_1 <= ... <= f_k`` the times of its
      found frames. The outages are ``f_1 - T0``, ``f_(i+1) - f_i`` and ``T1 - f_k``
      (just ``T1 - T0`` when ``k == 0``); the run's longest outage is the largest of them,
      and the table reports the largest over runs. A source that finds the target in every
      frame thus reports its frame period, not 0.

    Parameters
    ----------
    per_frame : DataFrame
        Per-frame rows (see :func:`mse_table`); needs ``scenario, source, t, found`` and the
        ground-truth columns. Runs are told apart by the ``run`` column when present
        (:func:`trackfw.evaluation.evaluate_source` fills it with the recording name);
        without it each (scenario, source) is taken as one run.

    Returns
    -------
    DataFrame
        Columns ``scenario, source, availability, longest_outage_s, n_frames, n_found``
        (``n_frames``: frames with ground truth; ``n_found``: of those, frames where the
        target was found), ordered as in :func:`mse_table`.
    """
    _require(per_frame, ("scenario", "source", "t", "found", *_GT_COLUMNS), "availability_table")
    df = pd.DataFrame({
        "scenario": per_frame["scenario"].to_numpy(),
        "source": per_frame["source"].astype(str).to_numpy(),
        "run": (per_frame["run"].astype(str).to_numpy() if "run" in per_frame.columns
                else np.zeros(len(per_frame), dtype=np.int64)),
        "t": per_frame["t"].to_numpy(dtype=np.float64),
        "found": per_frame["found"].to_numpy(dtype=bool),
    })
    df = df[_has_gt(per_frame)].sort_values("t", kind="stable")
    columns = ["scenario", "source", "availability", "longest_outage_s", "n_frames", "n_found"]
    per_run: dict[tuple[object, str], list[tuple[int, int, float]]] = {}
    for (scenario, source, _run), g in df.groupby(["scenario", "source", "run"], sort=False):
        t = g["t"].to_numpy()
        f = g["found"].to_numpy()
        per_run.setdefault((scenario, str(source)), []).append(
            (t.size, int(f.sum()), _longest_outage(t, t[f])))
    rows: list[dict[str, object]] = []
    for scenario in pd.unique(per_frame["scenario"]):
        present = per_frame.loc[per_frame["scenario"] == scenario, "source"].astype(str)
        for source in order_sources(pd.unique(present).tolist()):
            runs = per_run.get((scenario, source), [])
            n_frames = sum(r[0] for r in runs)
            n_found = sum(r[1] for r in runs)
            rows.append({
                "scenario": scenario, "source": source,
                "availability": n_found / n_frames if n_frames else np.nan,
                "longest_outage_s": max((r[2] for r in runs), default=np.nan),
                "n_frames": n_frames, "n_found": n_found,
            })
    return pd.DataFrame(rows, columns=columns)


def _display(source: str) -> str:
    return source.capitalize() if source.lower() in PAPER_SOURCE_ORDER else source


def format_significant(value: float, digits: int = 4) -> str:
    """``value`` with ``digits`` significant digits, trailing zeros kept (``0.2873``,
    ``1.000``, ``12.50``); a value of ``10**digits`` or more as an integer (``28616``)."""
    if not np.isfinite(value):
        return str(value)
    if value != 0 and abs(value) >= 10 ** digits:
        return f"{value:.0f}"
    return f"{value:#.{digits}g}".rstrip(".")


def format_mse_table(metrics: pd.DataFrame, precision: int | None = None,
                     digits: int = 4) -> str:
    """Render :func:`mse_table` output as the paper's tables, one block per scenario.

    Rows ``MSE on x``, ``MSE on y``, ``MSE on vx``, ``MSE on vy``; columns the sources,
    Radar, Lidar, Fusion first (names ``radar``, ``lidar``, ``fusion`` are shown
    capitalised, others as given); a missing or NaN value is shown as ``n/a``.

    Parameters
    ----------
    metrics : DataFrame
        Output of :func:`mse_table` (columns ``scenario, source, component, mse``).
    precision : int, optional
        Decimals shown; default: ``digits`` significant digits (:func:`format_significant`).
    digits : int, default 4
        Significant digits shown when ``precision`` is not given (the Udacity projects
        compare RMSE to 4).

    Returns
    -------
    str
        Plain-text tables, each preceded by a ``scenario: <name>`` line, separated by a
        blank line; no trailing newline.
    """
    _require(metrics, ("scenario", "source", "component", "mse"), "format_mse_table")
    blocks: list[str] = []
    for scenario in pd.unique(metrics["scenario"]):
        m = metrics[metrics["scenario"] == scenario]
        sources = order_sources(pd.unique(m["source"].astype(str)).tolist())
        value = {(str(s), str(c)): float(v)
                 for s, c, v in zip(m["source"], m["component"], m["mse"], strict=True)}
        head = ["", *(_display(s) for s in sources)]
        body = [[f"MSE on {c}", *(
            "n/a" if not np.isfinite(value.get((s, c), np.nan))
            else (f"{value[(s, c)]:.{precision}f}" if precision is not None
                  else format_significant(value[(s, c)], digits))
            for s in sources)] for c in COMPONENTS]
        widths = [max(len(r[i]) for r in [head, *body]) for i in range(len(head))]
        lines = [f"scenario: {scenario}"]
        for r in [head, *body]:
            lines.append("  ".join([r[0].ljust(widths[0]),
                                    *(v.rjust(w) for v, w in zip(r[1:], widths[1:], strict=True))]
                                   ).rstrip())
        blocks.append("\n".join(lines))
    return "\n\n".join(blocks)
