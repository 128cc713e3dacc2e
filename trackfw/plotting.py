"""Figures of an evaluation, in the layout of Hajri & Rahal, section IV.

Figures are drawn on :class:`matplotlib.figure.Figure` objects with the Agg canvas and
written to PNG; pyplot (and its global state, and any interactive backend) is never
used.
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path

import numpy as np
import pandas as pd
from matplotlib.axes import Axes
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from trackfw.atomic import write_atomic
from trackfw.evaluation.tables import COMPONENTS, order_sources
from trackfw.recording.model import Recording

__all__ = ["DEFAULT_OFFSETS", "SOURCE_COLOURS", "plot_birds_eye", "plot_components",
           "plot_ego_trajectory", "plot_track_identity"]

DEFAULT_OFFSETS: dict[str, float] = {"x": 4.0, "y": 4.0, "vx": 4.0, "vy": 4.0}
"""Vertical offset between the curves of two sources, per component (paper: 4)."""

SOURCE_COLOURS: dict[str, str] = {"radar": "green", "lidar": "red", "fusion": "blue"}
"""Colours of the paper's sources (case-insensitive names); RTK is black."""

_OTHER_COLOURS = ("darkorange", "purple", "brown", "teal", "magenta", "olive")
_UNITS = {"x": "m", "y": "m", "vx": "m/s", "vy": "m/s"}


def _save(fig: Figure, path: str | Path, dpi: int) -> Path:
    out = Path(path)
    FigureCanvasAgg(fig)
    write_atomic(out, lambda p: fig.savefig(p, dpi=dpi, format="png"))   # atomic, as every output
    return out


def _colours(sources: list[str]) -> dict[str, str]:
    others = [s for s in sources if s.lower() not in SOURCE_COLOURS]
    return {s: SOURCE_COLOURS.get(s.lower())
            or _OTHER_COLOURS[others.index(s) % len(_OTHER_COLOURS)] for s in sources}


def _draw_component(ax: Axes, per_frame: pd.DataFrame, sources: list[str], comp: str,
                    offset: float, t0: float) -> None:
    gt_col = f"gt_{comp}"
    # RTK: one continuous curve from the ground truth at every frame time of every source.
    gt = (per_frame[["t", gt_col]].dropna().drop_duplicates("t").sort_values("t"))
    t_gt = gt["t"].to_numpy(dtype=np.float64) - t0
    v_gt = gt[gt_col].to_numpy(dtype=np.float64)
    colours = _colours(sources)
    for level, source in enumerate(sources):
        rows = per_frame[per_frame["source"].astype(str) == source].sort_values("t")
        t = rows["t"].to_numpy(dtype=np.float64) - t0
        v = np.where(rows["found"].to_numpy(dtype=bool), rows[comp].to_numpy(dtype=np.float64),
                     np.nan)
        shift = level * offset
        label = {0: source, 1: f"{source} + offset"}.get(level, f"{source} + {level}*offset")
        ax.plot(t, v + shift, color=colours[source], marker="s", markersize=2.5, linewidth=0.8,
                label=label, zorder=2)
        ax.plot(t_gt, v_gt + shift, color="black", linewidth=1.0,
                label="RTK" if level == 0 else None, zorder=3)
    ax.set_title(f"{comp} ({_UNITS[comp]}), offset={offset:g}")
    ax.set_xlabel("time (s)")
    ax.set_ylabel(f"{comp} ({_UNITS[comp]})")
    ax.grid(True, linewidth=0.3)


def plot_components(
    per_frame: pd.DataFrame,
    path: str | Path,
    offsets: Mapping[str, float] | None = None,
    *,
    figsize: tuple[float, float] = (12.0, 8.0),
    dpi: int = 100,
) -> Path:
    """Draw the paper's four figures (x, y, vx, vy against time) as one 4-panel PNG.

    In each panel the first source (Radar, green) is drawn at its true value, the second
    (Lidar, red) shifted by ``+offset`` and the third (Fusion, blue) by ``+2*offset``;
    further sources continue at ``+3*offset``, ... in other colours. Sources are ordered
    radar, lidar, fusion, then the others (:func:`trackfw.evaluation.order_sources`).
    Estimates are small squares joined by lines, broken where the target was not found;
    the RTK ground truth is a continuous black curve under each source, shifted alike.
    Time is counted from the first frame of the table.

    Parameters
    ----------
    per_frame : DataFrame
        Per-frame rows of one run (one recording, one target) for one or more sources, as
        returned by :func:`trackfw.evaluation.evaluate_source` (columns ``source, t, found,
        x, y, vx, vy, gt_x, gt_y, gt_vx, gt_vy``).
    path : str or Path
        PNG file to write (conventionally ``components.png``); parent directories are
        created.
    offsets : mapping of str to float, optional
        Offset per component; missing components take :data:`DEFAULT_OFFSETS` (4).
    figsize : tuple of float, default (12, 8)
        Figure size, inches.
    dpi : int, default 100
        Resolution; the PNG is ``figsize * dpi`` pixels.

    Returns
    -------
    Path
        The written file.

    Raises
    ------
    ValueError
        If a column is missing, the table is empty, or it holds several runs or targets.
    """
    need = ("source", "t", "found", *COMPONENTS, *(f"gt_{c}" for c in COMPONENTS))
    missing = [c for c in need if c not in per_frame.columns]
    if missing:
        raise ValueError(f"plot_components: per-frame table lacks column(s) {missing}")
    if per_frame.empty:
        raise ValueError("plot_components: per-frame table is empty")
    for col in ("run", "target_id"):
        if col in per_frame.columns and per_frame[col].nunique() > 1:
            raise ValueError(f"plot_components: expects one run and one target, got "
                             f"{per_frame[col].nunique()} values of '{col}'")
    off = {**DEFAULT_OFFSETS, **(offsets or {})}
    sources = order_sources(pd.unique(per_frame["source"].astype(str)).tolist())
    t0 = float(per_frame["t"].min())
    fig = Figure(figsize=figsize)
    axes = fig.subplots(2, 2).ravel()
    for ax, comp in zip(axes, COMPONENTS, strict=True):
        _draw_component(ax, per_frame, sources, comp, float(off[comp]), t0)
    handles, labels = axes[0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="upper center", ncol=len(labels), fontsize="small",
               frameon=False)
    fig.tight_layout(rect=(0.0, 0.0, 1.0, 0.96))
    return _save(fig, path, dpi)


MAX_TRAJECTORIES = 60
"""The most target tracks :func:`plot_ego_trajectory` draws."""
STATIC_EXTENT_M = 1.0
"""An ego whose RTK track spans less than this is a static sensor."""


def plot_ego_trajectory(
    recording: Recording,
    path: str | Path,
    *,
    figsize: tuple[float, float] = (6.0, 6.0),
    dpi: int = 100,
) -> Path:
    """Draw the ego vehicle's RTK trajectory in the world plane (paper, Figure 9).

    East and north relative to the first RTK sample (so the drive starts at (0, 0)),
    equal aspect; the start is marked. The log of a static sensor (an ego that moves
    less than :data:`STATIC_EXTENT_M`, said in the title) would be one dot: the targets
    of ``target_rtk`` are drawn instead, thin, around it (the :data:`MAX_TRAJECTORIES`
    with the most samples).

    Parameters
    ----------
    recording : Recording
        The drive; its ``ego_rtk`` table (``east, north``) is drawn.
    path : str or Path
        PNG file to write; parent directories are created.
    figsize : tuple of float, default (6, 6)
        Figure size, inches.
    dpi : int, default 100
        Resolution; the PNG is ``figsize * dpi`` pixels.

    Returns
    -------
    Path
        The written file.

    Raises
    ------
    ValueError
        If the ego RTK track is empty.
    """
    rtk = recording.ego_rtk
    if len(rtk) == 0:
        raise ValueError(f"plot_ego_trajectory: recording '{recording.name}' has an empty "
                         f"ego_rtk table")
    east = rtk["east"].to_numpy(dtype=np.float64)
    north = rtk["north"].to_numpy(dtype=np.float64)
    east, north = east - east[0], north - north[0]
    e0, n0 = float(rtk["east"].iloc[0]), float(rtk["north"].iloc[0])
    fig = Figure(figsize=figsize)
    ax = fig.subplots()
    targets = recording.target_rtk
    static = float(np.hypot(np.ptp(east), np.ptp(north))) < STATIC_EXTENT_M
    if static and targets is not None and len(targets):
        sizes = targets.groupby("target_id").size().sort_values(ascending=False)
        shown = sizes.index[:MAX_TRAJECTORIES]
        label = "targets (RTK)" + ("" if len(sizes) <= len(shown)
                                   else f", {len(shown)} of {len(sizes)}")
        for k, tid in enumerate(shown):
            g = targets[targets["target_id"] == tid]
            ax.plot(g["east"].to_numpy(dtype=np.float64) - e0,
                    g["north"].to_numpy(dtype=np.float64) - n0, color="tab:blue",
                    linewidth=0.6, alpha=0.5, label=label if k == 0 else None)
    ax.plot(east, north, color="black", linewidth=1.2, label="ego (RTK)")
    ax.plot([0.0], [0.0], marker="o", color="green", linestyle="none",
            markersize=9 if static else 6, label="sensor (static)" if static else "start")
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("east (m)")
    ax.set_ylabel("north (m)")
    ax.set_title(f"ego trajectory: {recording.name}" + (" (static sensor: the ego does not "
                                                         "move)" if static else ""))
    ax.grid(True, linewidth=0.3)
    ax.legend(fontsize="small", loc="best")
    fig.tight_layout()
    return _save(fig, path, dpi)


# --------------------------------------------------------------------------- every object


_ID_PALETTE = tuple(i for i in range(20) if i not in (14, 15))   # tab20 without its greys


def _id_colour(ids: np.ndarray) -> np.ndarray:
    """A colour per track id (tab20 without its two greys, by id modulo 18)."""
    from matplotlib import colormaps

    idx = np.asarray(_ID_PALETTE)[np.asarray(ids, dtype=np.int64) % len(_ID_PALETTE)]
    return colormaps["tab20"](idx)


def plot_birds_eye(tracks: pd.DataFrame, truth: pd.DataFrame, path: str | Path,
                   window_s: tuple[float, float] | None = None, max_range_m: float = 100.0,
                   size_px: tuple[int, int] = (1200, 900), dpi: int = 100) -> Path:
    """Bird's-eye view of the reported tracks against the ground truth of every object,
    in the ego frame, over a time window of one run.

    Each ground-truth object is a thick grey line (its ego-frame positions over the
    window) with its id at its last position; each track a thin line of its own colour
    (by track id) with a dot at its last position. The ego is at the origin, x forward
    (to the right), y to the left (up). Axes clipped to ``max_range_m``.

    Parameters
    ----------
    tracks : DataFrame
        One run's reported tracks: ``t, track_id, x, y``.
    truth : DataFrame
        The run's ground truth: ``t, target_id, x, y`` (e.g. ``ground_truth.parquet``).
    path : str or path-like
        Output PNG.
    window_s : (float, float), optional
        Time window, s from the first track or truth time; default the first 3 s (on a
        highway a static object crosses 25 m of the view per second).
    max_range_m : float, default 100
        Half-width of the drawn area, m.

    Raises
    ------
    ValueError
        If a table lacks a column, or nothing lies in the window.
    """
    for name, df, cols in (("tracks", tracks, ("t", "track_id", "x", "y")),
                           ("truth", truth, ("t", "target_id", "x", "y"))):
        missing = [c for c in cols if c not in df.columns]
        if missing:
            raise ValueError(f"plot_birds_eye: {name} lacks column(s) {missing}")
    times = np.concatenate([tracks["t"].to_numpy(dtype=np.float64),
                            truth["t"].to_numpy(dtype=np.float64)])
    if times.size == 0:
        raise ValueError("plot_birds_eye: no tracks and no ground truth")
    t0 = float(np.min(times))
    lo, hi = window_s if window_s is not None else (0.0, 3.0)
    fig = Figure(figsize=(size_px[0] / dpi, size_px[1] / dpi), dpi=dpi)
    ax = fig.add_subplot(1, 1, 1)
    near = max_range_m

    def in_window(df: pd.DataFrame) -> pd.DataFrame:
        t = df["t"].to_numpy(dtype=np.float64) - t0
        x, y = df["x"].to_numpy(dtype=np.float64), df["y"].to_numpy(dtype=np.float64)
        keep = (t >= lo) & (t <= hi) & (np.abs(x) <= near) & (np.abs(y) <= near)
        return df[keep].sort_values("t", kind="stable")

    gt, tr = in_window(truth), in_window(tracks)
    if gt.empty and tr.empty:
        raise ValueError(f"plot_birds_eye: nothing within {near} m in the window "
                         f"[{lo}, {hi}] s")
    for tid, g in gt.groupby("target_id", sort=True):
        ax.plot(g["x"], g["y"], color="0.6", linewidth=4, alpha=0.6, solid_capstyle="round")
        ax.annotate(str(tid), (float(g["x"].iloc[-1]), float(g["y"].iloc[-1])), fontsize=7,
                    color="0.3")
    for tid, g in tr.groupby("track_id", sort=True):
        c = _id_colour(np.array([tid]))[0]
        ax.plot(g["x"], g["y"], color=c, linewidth=1.2)
        ax.plot(float(g["x"].iloc[-1]), float(g["y"].iloc[-1]), "o", color=c, markersize=3)
    ax.plot(0.0, 0.0, marker=">", color="black", markersize=9)
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("x (m, forward)")
    ax.set_ylabel("y (m, left)")
    ax.grid(True, alpha=0.3)
    ax.set_title(f"tracks (colour per track id) vs ground truth (grey, object id), "
                 f"t = {lo:g} to {hi:g} s; {tr['track_id'].nunique()} tracks, "
                 f"{gt['target_id'].nunique()} objects")
    fig.tight_layout()
    return _save(fig, path, dpi)


def plot_track_identity(gt_t: np.ndarray, gt_id: np.ndarray, track_id: np.ndarray,
                        path: str | Path, max_objects: int = 40,
                        size_px: tuple[int, int] = (1400, 900), dpi: int = 100) -> Path:
    """Track-identity timeline: which track held which object, frame by frame.

    One row per object (the ``max_objects`` objects with the most scored frames, ordered
    by first appearance); at each of its scored frames a mark coloured by the id of the
    track matched to it, light grey where none was; a black tick where the matched
    track changed (an identity switch or a re-acquisition by a new track).

    Parameters
    ----------
    gt_t, gt_id : ndarray, shape (G,)
        Time (s) and object id of each scored ground-truth row.
    track_id : ndarray of int, shape (G,)
        The track matched to each row, -1 where none (e.g. from
        :func:`trackfw.evaluation.consistency.match_pairs`).
    path : str or path-like
        Output PNG.

    Raises
    ------
    ValueError
        If the arrays differ in length or are empty.
    """
    t = np.asarray(gt_t, dtype=np.float64)
    oid = np.asarray(gt_id, dtype=np.int64)
    hid = np.asarray(track_id, dtype=np.int64)
    if not (t.size == oid.size == hid.size):
        raise ValueError("plot_track_identity: arrays differ in length")
    if t.size == 0:
        raise ValueError("plot_track_identity: no scored object")
    t0 = float(t.min())
    u, counts = np.unique(oid, return_counts=True)
    chosen = u[np.argsort(-counts, kind="stable")[:max_objects]]
    first = {o: float(t[oid == o].min()) for o in chosen}
    rows = sorted(chosen, key=lambda o: first[o])
    fig = Figure(figsize=(size_px[0] / dpi, size_px[1] / dpi), dpi=dpi)
    ax = fig.add_subplot(1, 1, 1)
    n_switch = 0
    for r, o in enumerate(rows):
        sel = np.flatnonzero(oid == o)
        sel = sel[np.argsort(t[sel], kind="stable")]
        tt, hh = t[sel] - t0, hid[sel]
        miss = hh < 0
        ax.scatter(tt[miss], np.full(miss.sum(), r), s=4, color="0.85", marker="s",
                   linewidths=0)
        ax.scatter(tt[~miss], np.full((~miss).sum(), r), s=6, c=_id_colour(hh[~miss]),
                   marker="s", linewidths=0)
        held = hh[~miss]
        change = np.flatnonzero(held[1:] != held[:-1]) + 1
        n_switch += change.size
        ax.scatter(tt[~miss][change], np.full(change.size, r), s=40, color="black",
                   marker="|", linewidths=1)
    ax.set_yticks(range(len(rows)), [str(o) for o in rows], fontsize=6)
    ax.set_ylim(-1, len(rows))
    ax.set_xlabel("time (s)")
    ax.set_ylabel("object id")
    ax.set_title(f"which track held which object (colour: track id; grey: missed; "
                 f"|: track changed, {n_switch} times) - {len(rows)} of {u.size} objects")
    fig.tight_layout()
    return _save(fig, path, dpi)
