"""The tuning objective: one number (lower is better) from a run's result tables.

``trackfw-run`` returns it, so that a Hydra sweeper that minimises the task's return
value (``hydra/sweeper=optuna``) tunes any config field against it (docs/tuning.md).
Every term is computed from the tables the run writes (``metrics.csv``,
``mot_metrics.csv``, ``consistency.csv``), so a finished run directory gives the same
number again (:func:`objective_from_dir`).

``mse_ratio``
    The fused MSE of each component (``x, y, vx, vy``) divided by the better raw
    sensor's MSE of that component, pooled over the run's recordings, then the mean
    (``mse_reduce=mean``) or the largest (``max``) of the four ratios. Below 1: fusion
    beats the better sensor (on average, or on every component).
``idf1``
    ``1 - IDF1`` of the fusion over every scored object, pooled (``run = all``).
``nees_band``
    ``|ln(mean NEES / dof)|`` of the fused target (the NEES pooled over the runs, each
    weighted by its count): 0 for a filter whose mean NEES is its degrees of freedom, the
    centre of the chi-square band a consistent filter's NEES falls into; a factor ``e``
    too large or too small costs 1.
``weighted``
    ``sum_k weights[k] * term_k`` over the three terms above.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Annotated, Literal

import pandas as pd
from pydantic import BaseModel, ConfigDict, Field

from trackfw.errors import TrackfwError

__all__ = ["TERMS", "TuningConfig", "idf1_loss", "mse_ratio", "mse_ratios", "nees_band",
           "objective", "objective_from_dir", "objective_terms"]

TERMS: tuple[str, ...] = ("mse_ratio", "idf1", "nees_band")
"""The terms an objective can be made of (``weighted`` sums them)."""

FUSION = "fusion"
_COMPONENTS = ("x", "y", "vx", "vy")
_Weight = Annotated[float, Field(ge=0, allow_inf_nan=False)]
_Term = Literal["mse_ratio", "idf1", "nees_band"]


def _default_weights() -> dict[_Term, float]:
    return {"mse_ratio": 1.0, "idf1": 0.0, "nees_band": 0.0}


class TuningConfig(BaseModel):
    """What ``trackfw-run`` returns to a sweeper (the config node ``tuning``).

    Parameters
    ----------
    objective : {"mse_ratio", "idf1", "nees_band", "weighted"}, default "mse_ratio"
        The term returned, or their weighted sum (module docstring).
    weights : dict of str to float
        Weight of each term in ``weighted`` (keys among :data:`TERMS`, values >= 0);
        ignored by the other objectives.
    mse_reduce : {"mean", "max"}, default "mean"
        How ``mse_ratio`` reduces the four per-component ratios.
    """

    model_config = ConfigDict(frozen=True, extra="forbid")

    objective: Literal["mse_ratio", "idf1", "nees_band", "weighted"] = Field(
        default="mse_ratio", description="the number a sweep minimises")
    weights: dict[_Term, _Weight] = Field(
        default_factory=_default_weights,
        description="weight of each term of the weighted objective")
    mse_reduce: Literal["mean", "max"] = Field(
        default="mean", description="mean or largest of the per-component MSE ratios")



def mse_ratios(metrics: pd.DataFrame) -> dict[str, float]:
    """Fused MSE over the better raw sensor's, for each of ``x, y, vx, vy``.

    Parameters
    ----------
    metrics : DataFrame
        ``metrics.csv``: ``scenario, source, component, mse, n``. Rows of several
        scenarios are pooled (each MSE weighted by its count ``n``).

    Returns
    -------
    dict
        Component -> ratio; ``inf`` for a component the fusion has no scored frame of
        (every component when the fusion has none).
    """
    need = {"source", "component", "mse", "n"}
    if not need <= set(metrics.columns):
        raise TrackfwError(f"metrics table: expected columns {sorted(need)}, "
                           f"got {list(metrics.columns)}")
    m = metrics[metrics["n"] > 0]
    sse = (m["mse"] * m["n"]).groupby([m["source"], m["component"]]).sum()
    n = m["n"].groupby([m["source"], m["component"]]).sum()
    pooled = (sse / n).unstack("component")
    if FUSION not in pooled.index:
        return dict.fromkeys(_COMPONENTS, math.inf)
    sensors = [s for s in pooled.index if s != FUSION]
    if not sensors:
        raise TrackfwError("metrics table: no raw sensor to compare the fusion with")
    ratios = {}
    for c in _COMPONENTS:
        fused = float(pooled[c][FUSION]) if c in pooled.columns else math.nan
        best = float(pooled.loc[sensors, c].min()) if c in pooled.columns else math.nan
        ratios[c] = fused / best if math.isfinite(fused) and best > 0 else math.inf
    return ratios


def mse_ratio(metrics: pd.DataFrame, reduce: str = "mean") -> float:
    """:func:`mse_ratios` reduced (``mean``/``max``); ``inf`` when the fusion has no
    scored frame of some component.

    Parameters
    ----------
    metrics : DataFrame
        ``metrics.csv`` (see :func:`mse_ratios`).
    reduce : {"mean", "max"}
    """
    ratios = list(mse_ratios(metrics).values())
    if not all(math.isfinite(r) for r in ratios):
        return math.inf
    if reduce == "max":
        return max(ratios)
    if reduce == "mean":
        return sum(ratios) / len(ratios)
    raise TrackfwError(f"tuning.mse_reduce: expected 'mean' or 'max', got {reduce!r}")


def idf1_loss(mot: pd.DataFrame) -> float:
    """``1 - IDF1`` of the fusion, pooled over the runs (rows ``run = all``).

    Parameters
    ----------
    mot : DataFrame
        ``mot_metrics.csv``: ``scenario, source, run, metric, value``. Several scenarios:
        the mean of their pooled IDF1.
    """
    rows = mot[(mot["source"] == FUSION) & (mot["run"] == "all") & (mot["metric"] == "idf1")]
    if rows.empty:
        raise TrackfwError("mot_metrics table: no pooled IDF1 of the fusion (source fusion, "
                           "run all, metric idf1)")
    v = float(rows["value"].mean())
    return 1.0 - v if math.isfinite(v) else 1.0


def nees_band(consistency: pd.DataFrame) -> float:
    """``|ln(mean NEES / dof)|`` of the fused target, the NEES pooled over the runs.

    Parameters
    ----------
    consistency : DataFrame
        ``consistency.csv``: ``scenario, run, source, quantity, metric, value``.
    """
    c = consistency[(consistency["source"] == FUSION) & (consistency["quantity"] == "nees")]
    wide = c.pivot_table(index=["scenario", "run"], columns="metric", values="value")
    if wide.empty or not {"mean", "dof", "n"} <= set(wide.columns):
        raise TrackfwError("consistency table: no NEES of the fusion (mean, dof, n)")
    wide = wide[wide["n"] > 0]
    if wide.empty:
        return math.inf
    dof = set(wide["dof"])
    if len(dof) != 1:
        raise TrackfwError(f"consistency table: NEES of different dof {sorted(dof)}")
    mean = float((wide["mean"] * wide["n"]).sum() / wide["n"].sum())
    return abs(math.log(mean / dof.pop())) if mean > 0 else math.inf


def objective_terms(metrics: pd.DataFrame, mot: pd.DataFrame | None,
                    consistency: pd.DataFrame | None, config: TuningConfig,
                    names: tuple[str, ...] = TERMS) -> dict[str, float]:
    """The terms ``names`` of the objective (each needs its table; ``None``: not
    computed)."""
    out: dict[str, float] = {}
    if "mse_ratio" in names:
        out["mse_ratio"] = mse_ratio(metrics, config.mse_reduce)
    if "idf1" in names and mot is not None:
        out["idf1"] = idf1_loss(mot)
    if "nees_band" in names and consistency is not None:
        out["nees_band"] = nees_band(consistency)
    return out


def objective(metrics: pd.DataFrame, mot: pd.DataFrame | None,
              consistency: pd.DataFrame | None, config: TuningConfig | None = None) -> float:
    """The objective of ``config`` (default :class:`TuningConfig`) from a run's tables.

    Returns
    -------
    float
        Lower is better; ``inf`` when the fusion scored nothing.
    """
    config = config or TuningConfig()
    if config.objective == "weighted":
        used = tuple(k for k, w in config.weights.items() if w > 0)
        if not used:
            raise TrackfwError("tuning.weights: the weighted objective needs a weight > 0")
    else:
        used = (config.objective,)
    for name, table in (("idf1", mot), ("nees_band", consistency)):
        if name in used and table is None:
            raise TrackfwError(f"tuning.objective {name}: the run has no table for it")
    terms = objective_terms(metrics, mot, consistency, config, used)
    if config.objective != "weighted":
        return terms[config.objective]
    return sum(config.weights[k] * terms[k] for k in used)


def objective_from_dir(run_dir: str | Path, config: TuningConfig | None = None) -> float:
    """:func:`objective` of a finished run directory (its ``metrics.csv``,
    ``mot_metrics.csv`` and ``consistency.csv``)."""
    run_dir = Path(run_dir)

    def read(name: str, required: bool) -> pd.DataFrame | None:
        path = run_dir / name
        if not path.is_file():
            if required:
                raise TrackfwError(f"{path}: no such file (not a finished trackfw-run "
                                   f"directory)")
            return None
        try:
            return pd.read_csv(path)
        except (OSError, ValueError) as err:
            raise TrackfwError(f"{path}: cannot read it ({err})") from None

    metrics = read("metrics.csv", True)
    assert metrics is not None
    return objective(metrics, read("mot_metrics.csv", False),
                     read("consistency.csv", False), config)
