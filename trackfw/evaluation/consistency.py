"""Filter consistency: NEES of the fused estimate against the ground truth, NIS of the
innovations per sensor, and their chi-square bands (Bar-Shalom, Li & Kirubarajan 2001,
section 5.4)."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import pandas as pd
from numpy.typing import NDArray
from scipy.optimize import linear_sum_assignment

from trackfw.evaluation.mot.config import MotConfig
from trackfw.evaluation.mot.truth import truth_rows
from trackfw.recording.model import Recording

__all__ = ["CONSISTENCY_METRICS", "COV_COLUMNS", "chi2_band", "consistency_summary",
           "consistency_table", "match_pairs", "normalised_squares", "track_covariances"]

CONSISTENCY_METRICS: tuple[str, ...] = ("mean", "dof", "in_band", "band_lo", "band_hi", "n")
"""Values of :func:`consistency_summary`."""


def chi2_band(dof: int, probability: float = 0.95) -> tuple[float, float]:
    """Two-sided interval holding ``probability`` of a chi-square variable with ``dof``
    degrees of freedom: ``(ppf((1 - p) / 2), ppf((1 + p) / 2))``."""
    from trackfw.gating.chi2 import chi2_threshold

    return (chi2_threshold((1.0 - probability) / 2.0, dof),
            chi2_threshold((1.0 + probability) / 2.0, dof))


def normalised_squares(err: NDArray[np.float64], cov: NDArray[np.float64]) -> NDArray[np.float64]:
    """``e_k^T C_k^-1 e_k`` for errors ``(K, n)`` and covariances ``(K, n, n)``."""
    if err.shape[0] == 0:
        return np.zeros(0)
    sol = np.linalg.solve(cov, err[:, :, None])[:, :, 0]
    return np.einsum("ki,ki->k", err, sol)


def consistency_summary(values: NDArray[np.float64], dof: int,
                        probability: float = 0.95) -> dict[str, float]:
    """Mean of the normalised squares and the share of them inside the chi-square band
    (:func:`chi2_band`); a consistent filter has mean ``dof`` and share ``probability``.
    Non-finite values are left out; ``mean`` and ``in_band`` are NaN without values."""
    v = np.asarray(values, dtype=np.float64)
    v = v[np.isfinite(v)]
    lo, hi = chi2_band(dof, probability)
    n = v.size
    return {"mean": float(v.mean()) if n else float("nan"), "dof": float(dof),
            "in_band": float(np.mean((v >= lo) & (v <= hi))) if n else float("nan"),
            "band_lo": lo, "band_hi": hi, "n": float(n)}


def match_pairs(gt_frame: NDArray[np.int64], gt_xy: NDArray[np.float64],
                hyp_frame: NDArray[np.int64], hyp_xy: NDArray[np.float64],
                max_distance_m: float) -> tuple[NDArray[np.intp], NDArray[np.intp]]:
    """Per frame, the minimum-total-distance one-to-one assignment of objects to ground
    truth among pairs at most ``max_distance_m`` apart; returns row indices
    ``(gt_rows, hyp_rows)`` of the matched pairs (any input order)."""
    gi_all, hi_all = [], []
    frames = np.intersect1d(gt_frame, hyp_frame)
    g_order = np.argsort(gt_frame, kind="stable")
    h_order = np.argsort(hyp_frame, kind="stable")
    gb = np.searchsorted(gt_frame[g_order], frames, side="left")
    ge = np.searchsorted(gt_frame[g_order], frames, side="right")
    hb = np.searchsorted(hyp_frame[h_order], frames, side="left")
    he = np.searchsorted(hyp_frame[h_order], frames, side="right")
    big = 1e6 * max(max_distance_m, 1.0)
    for a, b, c, d in zip(gb, ge, hb, he, strict=True):
        g, h = g_order[a:b], h_order[c:d]
        dist = np.hypot(gt_xy[g, None, 0] - hyp_xy[None, h, 0],
                        gt_xy[g, None, 1] - hyp_xy[None, h, 1])
        ok = dist <= max_distance_m
        r, k = linear_sum_assignment(np.where(ok, dist, big))
        keep = ok[r, k]
        gi_all.append(g[r[keep]])
        hi_all.append(h[k[keep]])
    if not gi_all:
        return np.zeros(0, np.intp), np.zeros(0, np.intp)
    return np.concatenate(gi_all).astype(np.intp), np.concatenate(hi_all).astype(np.intp)




COV_COLUMNS: tuple[tuple[str, int, int], ...] = (
    ("var_x", 0, 0), ("var_y", 1, 1), ("var_vx", 2, 2), ("var_vy", 3, 3),
    ("cov_x_y", 0, 1), ("cov_x_vx", 0, 2), ("cov_x_vy", 0, 3), ("cov_y_vx", 1, 2),
    ("cov_y_vy", 1, 3), ("cov_vx_vy", 2, 3))
"""Columns of ``tracks.parquet`` holding the reported covariance of ``x, y, vx, vy``."""


def track_covariances(tracks: pd.DataFrame) -> NDArray[np.float64]:
    """The (H, 4, 4) covariances of ``x, y, vx, vy`` from a track table's
    :data:`COV_COLUMNS` (off-diagonal terms 0 where the table has only ``var_*``)."""
    P = np.zeros((len(tracks), 4, 4))
    for name, i, j in COV_COLUMNS:
        if name in tracks.columns:
            v = tracks[name].to_numpy(dtype=np.float64)
            P[:, i, j] = P[:, j, i] = v
    return P


def consistency_table(recording: Recording, frame_t: NDArray[np.float64], tracks: pd.DataFrame,
                      nis: pd.DataFrame | None, sensors: Sequence[str],
                      config: MotConfig | None = None, probability: float = 0.95,
                      ) -> pd.DataFrame:
    """NEES of the fused estimate and NIS per sensor of one run, long format.

    - **NEES** (``source = fusion``, 4 degrees of freedom): in each output frame, the
      reported tracks are matched one-to-one to the *scored* ground-truth objects
      (:func:`trackfw.evaluation.mot.truth_rows`) by minimum total centre distance among
      pairs within ``max_distance_m`` (:func:`match_pairs`); for each pair,
      ``e^T P^-1 e`` with ``e`` the error of ``x, y, vx, vy`` (``relative_rate``) and ``P``
      the reported covariance.
    - **NIS** (``source = <sensor>``, the sensor's measurement dimension): ``y^T S^-1 y``
      of every innovation that updated a track (``nis``: columns ``sensor, nis, dof``).

    Returns
    -------
    DataFrame
        Columns ``source, quantity, metric, value`` (``quantity`` ``nees`` or ``nis``;
        metrics of :func:`consistency_summary`).
    """
    cfg = config or MotConfig()
    rows = truth_rows(recording, frame_t, sensors, cfg)
    keep = rows.scored
    g_frame, g_state = rows.frame[keep], rows.state[keep]
    h_frame = tracks["output_frame"].to_numpy(dtype=np.int64)
    h_state = tracks[["x", "y", "vx", "vy"]].to_numpy(dtype=np.float64)
    gi, hi = match_pairs(g_frame, g_state[:, :2], h_frame, h_state[:, :2], cfg.max_distance_m)
    P = track_covariances(tracks.iloc[hi]) if hi.size else np.zeros((0, 4, 4))
    values = normalised_squares(h_state[hi] - g_state[gi], P)
    out = [("fusion", "nees", consistency_summary(values, 4, probability))]
    if nis is not None and len(nis):
        values_nis = nis["nis"].to_numpy(dtype=np.float64)
        keys = nis[["sensor", "dof"]].astype({"sensor": str, "dof": np.int64})
        for sensor, dof in sorted(set(keys.itertuples(index=False, name=None))):
            sel = ((keys["sensor"] == sensor) & (keys["dof"] == dof)).to_numpy()
            out.append((str(sensor), "nis",
                        consistency_summary(values_nis[sel], int(dof), probability)))
    return pd.DataFrame([{"source": s, "quantity": q, "metric": m, "value": v}
                         for s, q, summary in out for m, v in summary.items()],
                        columns=["source", "quantity", "metric", "value"])
