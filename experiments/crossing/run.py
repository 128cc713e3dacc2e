"""Two close targets: GNN track swaps against JPDA/PDA coalescence.

Two scenarios, tracked in the ego frame of a straight-driving ego by the same tracker
with three association strategies (gate-first GNN, JPDA, PDA), plus two options that
came out of this experiment (GNN on the likelihood cost,
:class:`trackfw.association.NegLogLikelihoodCost`, ``association=gnn_nll``; JPDA with
``MOfNManagement(min_hit_probability=0.5)``):

``side_by_side``
    Two cars in adjacent lanes; the left one drifts towards the right one (a lane change
    begun and abandoned) so that they drive side by side ``--gap`` m apart for several
    seconds while the left one slowly passes.
``crossing``
    A car overtakes another and changes lanes through it: it crosses the other's lane
    just ahead of it (``--crossing-offset`` m at mid-change), left lane to right lane.

Three more trackers defer or avoid the single-frame decision (``mht``,
:class:`trackfw.rfs.TrackOrientedMHT`; ``gmphd``, :class:`trackfw.rfs.GaussianMixturePHD`;
``pmbm``, :class:`trackfw.rfs.PoissonMultiBernoulliMixture`), with the same motion and
sensor models. Every run is also scored with the multi-object metrics of ``trackfw-run``
(MOTA, IDF1, HOTA, GOSPA: :func:`multi_object_metrics`).

Detections are lidar-like: Cartesian positions ``(x, y)`` with Gaussian noise, 25 Hz,
with a detection probability and Poisson clutter uniform over the field of view; frames
are built directly as :class:`trackfw.SensorFrame` from a seeded ``numpy`` Generator, the
same detections for the three strategies. Measured per Monte Carlo run (see
:func:`run_metrics`): identity switches (a track id whose nearest truth changes),
coalescence (the two tracks' distance against the truths' while close), merged and
duplicate tracks.

The compute step: ``results.csv`` (one row per run), ``run.json`` (the setup and
provenance) and ``typical_run.png``; it ends with the report step (``report.py``:
those files -> ``RESULTS.md``). Regenerate everything with::

    python experiments/crossing/run.py --seeds 20

(about 40 min on two shared cores). ``--seeds 2 --conditions lidar --out /tmp/crossing`` is
a quick check.
"""

from __future__ import annotations

import sys as _sys
from pathlib import Path as _Path

if __package__ in (None, ""):     # run as a file: the repository's experiments package
    _sys.path.insert(0, str(_Path(__file__).resolve().parents[2]))

import argparse
import json
import logging
import shlex
import sys
import time
from collections.abc import Callable
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np
import pandas as pd

from experiments.crossing import report
from experiments.provenance import environment
from trackfw import SensorFrame, Tracker
from trackfw.association import (
    Associator,
    GlobalNearestNeighbour,
    JointProbabilisticDataAssociation,
    MahalanobisCost,
    NegLogLikelihoodCost,
    ProbabilisticDataAssociation,
)
from trackfw.evaluation.mot import MotScene, mot_metrics
from trackfw.gating import ChiSquareGate
from trackfw.management import MOfNManagement
from trackfw.motion import ConstantVelocity
from trackfw.pipeline import run_tracker
from trackfw.rfs import GaussianMixturePHD, PoissonMultiBernoulliMixture, TrackOrientedMHT
from trackfw.sensors import LinearSensor

HERE = Path(__file__).resolve().parent

log = logging.getLogger("crossing")

METHODS = ("gnn_gate_first", "jpda", "pda", "gnn_nll", "jpda_hit", "mht", "gmphd", "pmbm")
SCENARIOS = ("side_by_side", "crossing")
RATE_HZ = 25.0
FOV_X = (0.0, 80.0)            # clutter region, ego frame, m
FOV_Y = (-10.0, 10.0)
LANE_M = 3.5


# ---------------------------------------------------------------- scenarios


def smoothstep(t: np.ndarray, t0: float, duration: float) -> tuple[np.ndarray, np.ndarray]:
    """A cosine ramp from 0 (before ``t0``) to 1 (after ``t0 + duration``) and its rate."""
    s = np.clip((t - t0) / duration, 0.0, 1.0)
    ramp = 0.5 * (1 - np.cos(np.pi * s))
    rate = np.where((s > 0) & (s < 1), 0.5 * np.pi / duration * np.sin(np.pi * s), 0.0)
    return ramp, rate


@dataclass(frozen=True)
class Scenario:
    """Two targets over ground; the ego drives straight along x at ``ego_speed_mps``."""

    name: str
    duration_s: float
    ego_speed_mps: float
    truth: Callable[[np.ndarray], np.ndarray]      # t (T,) -> (T, 2, 4) over ground
    close_m: float                                 # "close" while the truths are nearer
    description: str

    def times(self) -> np.ndarray:
        return np.arange(0.0, self.duration_s, 1.0 / RATE_HZ)

    def ego_frame(self, t: np.ndarray) -> np.ndarray:
        """(T, 2, 4): positions and relative-rate velocities in the ego frame."""
        s = self.truth(t).copy()
        s[:, :, 0] -= self.ego_speed_mps * t[:, None]
        s[:, :, 2] -= self.ego_speed_mps
        return s


def side_by_side(gap_m: float) -> Scenario:
    def truth(t: np.ndarray) -> np.ndarray:
        s = np.zeros((t.size, 2, 4))
        s[:, 0, 0] = 30.0 + 24.0 * t                     # right lane, 24 m/s
        s[:, 0, 1] = -LANE_M / 2
        s[:, 0, 2] = 24.0
        s[:, 1, 0] = 27.0 + 24.5 * t                     # left lane, passes at 0.5 m/s
        s[:, 1, 2] = 24.5
        inn, v_in = smoothstep(t, 1.5, 2.0)              # drifts in ...
        out, v_out = smoothstep(t, 9.5, 2.0)             # ... and back out
        s[:, 1, 1] = LANE_M / 2 - (LANE_M - gap_m) * (inn - out)
        s[:, 1, 3] = -(LANE_M - gap_m) * (v_in - v_out)
        return s

    close = gap_m + 0.5
    return Scenario("side_by_side", 13.0, 24.0, truth, close_m=close, description=(
        f"cars in lanes {LANE_M} m apart at 24 and 24.5 m/s, the faster 3 m behind; it drifts "
        f"in to {gap_m} m lateral separation (t = 1.5-3.5 s), holds it while passing, and "
        f"drifts back out (t = 9.5-11.5 s); close while within {close} m"))


def crossing(offset_m: float, relative_speed_mps: float = 2.0,
             lane_change_s: float = 5.0) -> Scenario:
    v_a, t_cross = 22.0, 5.0
    v_b = v_a + relative_speed_mps
    lead = relative_speed_mps * t_cross - offset_m    # B is offset_m ahead of A mid-change

    def truth(t: np.ndarray) -> np.ndarray:
        s = np.zeros((t.size, 2, 4))
        s[:, 0, 0] = 35.0 + v_a * t                      # middle lane
        s[:, 0, 2] = v_a
        s[:, 1, 0] = 35.0 - lead + v_b * t               # overtakes ...
        ramp, rate = smoothstep(t, t_cross - lane_change_s / 2, lane_change_s)
        s[:, 1, 1] = LANE_M - 2 * LANE_M * ramp          # ... from the left lane to the right
        s[:, 1, 3] = -2 * LANE_M * rate
        s[:, 1, 2] = v_b
        return s

    return Scenario("crossing", 2 * t_cross, 22.5, truth, close_m=4.0, description=(
        f"a car at {v_b:g} m/s overtakes one at {v_a:g} m/s in the middle lane, changing "
        f"lanes from the left lane to the right one ({2 * LANE_M:g} m in {lane_change_s:g} s) "
        f"through the other's lane, {offset_m:g} m ahead of it at mid-change (closest "
        f"approach about {offset_m:g} m); close while within 4 m"))


# ---------------------------------------------------------------- detections and tracker


@dataclass(frozen=True)
class Condition:
    """The sensor and the association model's matching assumptions."""

    sigma_x_m: float
    sigma_y_m: float
    detection_probability: float
    clutter_per_frame: float
    gate_probability: float

    @property
    def clutter_density(self) -> float:
        """False detections per m^2 of the (x, y) measurement space."""
        area = (FOV_X[1] - FOV_X[0]) * (FOV_Y[1] - FOV_Y[0])
        return self.clutter_per_frame / area


# lidar: about the project's lidar position noise (conf/tracker/paper.yaml: N_S x, y
# variances 0.6, 0.2 m^2; 0.83, 0.21 once recalibrated); noisy: about 1.6 times those
# standard deviations (far range, rain, one car partly hiding the other); default_gate:
# the shipped PDA/JPDA gate (P_G 0.99) with four times the clutter.
CONDITIONS = {
    "lidar": Condition(0.77, 0.45, 0.9, 0.5, 0.999),
    "noisy": Condition(1.2, 0.8, 0.9, 0.5, 0.999),
    "default_gate": Condition(0.77, 0.45, 0.9, 2.0, 0.99),
}


def make_frames(scn: Scenario, cond: Condition,
                rng: np.random.Generator) -> tuple[list[SensorFrame], np.ndarray]:
    """Lidar frames of ``scn`` and the truth (T, 2, 4) in the ego frame."""
    t = scn.times()
    truth = scn.ego_frame(t)
    frames = []
    for k, tk in enumerate(t.tolist()):
        seen = rng.uniform(size=2) < cond.detection_probability
        z_true = truth[k, seen, :2] + rng.normal(size=(int(seen.sum()), 2)) * \
            [cond.sigma_x_m, cond.sigma_y_m]
        n_c = int(rng.poisson(cond.clutter_per_frame))
        z_clut = np.column_stack([rng.uniform(*FOV_X, n_c), rng.uniform(*FOV_Y, n_c)])
        z = np.concatenate([z_true, z_clut])
        ids = np.r_[np.flatnonzero(seen), np.full(n_c, -1)].astype(np.int64)
        order = rng.permutation(z.shape[0])                # no information in the order
        frames.append(SensorFrame(t=tk, sensor="lidar", frame=k, z=z[order],
                                  measures=("x", "y"), object_id=ids[order],
                                  speed_mps=scn.ego_speed_mps, yaw_rate_rps=0.0, kind="lidar"))
    return frames, truth


def make_tracker(method: str, cond: Condition, accel_noise_psd: float) -> Tracker:
    """The same tracker for every method but the associator (the random-finite-set
    trackers, which have no associator and no manager, get the same motion and sensor
    models and the condition's P_D, clutter density and gate)."""
    pg = cond.gate_probability
    assoc: Associator
    pd_, lam = cond.detection_probability, cond.clutter_density
    sensor = LinearSensor(measurement_noise_var=(cond.sigma_x_m ** 2, cond.sigma_y_m ** 2),
                          unmeasured_var=25.0)
    motion = ConstantVelocity(process_noise="continuous_white_noise",
                              accel_noise_psd=accel_noise_psd)
    if method == "gmphd":
        return GaussianMixturePHD(motion=motion, sensors={"lidar": sensor},
                                  detection_probability=pd_, clutter_density=lam)
    if method == "mht":
        return TrackOrientedMHT(motion=motion, sensors={"lidar": sensor},
                                detection_probability=pd_, clutter_density=lam,
                                gate_probability=pg)
    if method == "pmbm":
        return PoissonMultiBernoulliMixture(motion=motion, sensors={"lidar": sensor},
                                            detection_probability=pd_, clutter_density=lam,
                                            gate_probability=pg)
    if method in ("gnn_gate_first", "gnn_nll"):
        assoc = GlobalNearestNeighbour(gate="before")
    elif method in ("jpda", "jpda_hit"):
        assoc = JointProbabilisticDataAssociation(detection_probability=pd_, gate_probability=pg,
                                                  clutter_density=lam)
    elif method == "pda":
        assoc = ProbabilisticDataAssociation(detection_probability=pd_, gate_probability=pg,
                                             clutter_density=lam)
    else:
        raise ValueError(f"method must be one of {METHODS}, got {method!r}")
    return Tracker(
        motion=motion,
        cost=NegLogLikelihoodCost() if method == "gnn_nll" else MahalanobisCost(
            covariance="innovation"),
        gate=ChiSquareGate(covariance="innovation", probability=pg),
        associator=assoc, sensors={"lidar": sensor},
        manager=MOfNManagement(min_hit_probability=0.5 if method == "jpda_hit" else 0.0))


# ---------------------------------------------------------------- metrics


def label_tracks(pos: np.ndarray, truth_pos: np.ndarray, gate_m: float) -> np.ndarray:
    """Index of the truth each track (pos (n, 2)) unambiguously follows, -1 if none.

    A track follows its nearest truth when that one is within ``gate_m`` and at most half
    as far as the other: a track between the two (coalesced, or at the crossing point)
    has no label, so noise near the crossing counts no switch.
    """
    d = np.linalg.norm(pos[:, None, :] - truth_pos[None, :, :], axis=2)   # (n, 2)
    near = d.argmin(axis=1)
    ok = (d.min(axis=1) < gate_m) & (d.min(axis=1) <= 0.5 * d.max(axis=1))
    return np.where(ok, near, -1)


def sustained_switches(labels: np.ndarray, min_frames: int) -> int:
    """Changes of label between runs of at least ``min_frames`` equal labels (shorter
    runs, a brush past the other truth, are dropped first)."""
    if labels.size == 0:
        return 0
    starts = np.flatnonzero(np.r_[True, labels[1:] != labels[:-1]])
    lengths = np.diff(np.r_[starts, labels.size])
    runs = labels[starts][lengths >= min_frames]
    return int(np.count_nonzero(np.diff(runs)))


def split_frames(tracks: pd.DataFrame, T: int) -> list[tuple[np.ndarray, np.ndarray]]:
    """Per output frame: (positions (n, 2), track ids (n,)) of the reported tracks."""
    k = tracks["output_frame"].to_numpy(dtype=np.intp)
    order = np.argsort(k, kind="stable")
    pos = tracks[["x", "y"]].to_numpy(dtype=float)[order]
    ids = tracks["track_id"].to_numpy(dtype=np.int64)[order]
    bounds = np.searchsorted(k[order], np.arange(T + 1))
    return [(pos[a:b], ids[a:b]) for a, b in zip(bounds[:-1], bounds[1:], strict=True)]


def principal_tracks(frames: list[tuple[np.ndarray, np.ndarray]], labels: list[np.ndarray],
                     start: int) -> list[int]:
    """The track id that follows each truth at the first frame from ``start`` on."""
    principal = [-1, -1]
    for j in range(2):
        for (_, ids), lab in zip(frames[start:], labels[start:], strict=True):
            cand = ids[(lab == j) & (ids != principal[1 - j])]
            if cand.size:
                principal[j] = int(cand.min())
                break
    return principal


def run_metrics(tracks: pd.DataFrame, truth: np.ndarray, close_m: float, gate_m: float = 3.0,
                min_frames: int = 12, warmup_s: float = 1.5) -> dict[str, float]:
    """The failure modes of one run, from the reported (confirmed, coasting) tracks.

    Labels: a track follows a truth when it is unambiguously nearer it
    (:func:`label_tracks`). The *principal* track of a truth is the one that follows it
    at the end of the ``warmup_s`` start-up, before the targets are close.

    * ``principal_swapped``: a principal track's label changes (between stretches of at
      least ``min_frames`` = 0.5 s): the classic track swap.
    * ``any_switch``: the same over every track id, duplicates and clutter tracks too.
    * ``principal_merged``: for at least ``min_frames`` frames both principal tracks follow
      the same truth (coalescence ending with both tracks on one target).
    * ``sep_ratio``, ``coalesced_frac``, ``pull_in_m``: while the truths are within
      ``close_m`` and both principal tracks exist: the ratio of the summed track-to-track
      distances to the summed truth distances (1: faithful, < 1: pulled together), the
      share of frames with the tracks less than half as far apart as the truths, the mean
      of truth minus track separation.
    * ``duplicate_frac``: share of frames in which a truth is followed by a principal track
      and another one (a second track on one target).
    * ``principal_lost``: a principal track deleted before the end.
    * ``pos_err_m``: mean distance of each principal track to the truth it started on.
    """
    T = truth.shape[0]
    start = int(round(warmup_s * RATE_HZ))
    truth_sep = np.linalg.norm(truth[:, 0, :2] - truth[:, 1, :2], axis=1)
    frames = split_frames(tracks, T)
    labels = [label_tracks(pos, truth[k, :, :2], gate_m) if ids.size else ids
              for k, (pos, ids) in enumerate(frames)]
    principal = principal_tracks(frames, labels, start)
    all_ids = np.concatenate([ids for _, ids in frames])
    all_lab = np.concatenate(labels)
    frame_of = np.repeat(np.arange(T), [ids.size for _, ids in frames])
    switches = {}
    for tid in np.unique(all_ids).tolist():                   # frames are in time order
        lab = all_lab[(all_ids == tid) & (frame_of >= start)]
        switches[tid] = sustained_switches(lab[lab >= 0], min_frames)
    p_switch = sum(switches.get(p, 0) for p in principal if p >= 0)
    lost = any(p < 0 or frame_of[all_ids == p].max() < T - 1 for p in principal)
    p_lab = np.full((T, 2), -1)                                # label of each principal
    p_pos = np.full((T, 2, 2), np.nan)
    duplicated = np.zeros(T, dtype=bool)
    for k in range(start, T):
        (pos, ids), lab = frames[k], labels[k]
        for j, p in enumerate(principal):
            hit = ids == p
            if p >= 0 and hit.any():
                p_lab[k, j] = lab[hit][0]
                p_pos[k, j] = pos[hit][0]
        others = ~np.isin(ids, principal)
        duplicated[k] = bool(np.isin(lab[others], p_lab[k][p_lab[k] >= 0]).any())
    both = (p_lab[:, 0] >= 0) & (p_lab[:, 0] == p_lab[:, 1])
    run_len = np.diff(np.flatnonzero(np.diff(np.r_[0, both.astype(np.int8), 0])))[::2]
    merged = bool(run_len.size and run_len.max() >= min_frames)
    close = (truth_sep < close_m) & ~np.isnan(p_pos[:, :, 0]).any(axis=1)
    close[:start] = False
    st = np.linalg.norm(p_pos[close, 0] - p_pos[close, 1], axis=1)
    sr = truth_sep[close]
    err = [np.linalg.norm(p_pos[start:, j] - truth[start:, j, :2], axis=1) for j in range(2)]
    err_all = np.concatenate(err)
    n_after = T - start
    return {
        "principal_swapped": float(p_switch > 0),
        "principal_switches": float(p_switch),
        "any_switch": float(sum(switches.values()) > 0),
        "id_switches": float(sum(switches.values())),
        "principal_merged": float(merged),
        "sep_ratio": float(st.sum() / sr.sum()) if st.size else np.nan,
        "coalesced_frac": float(np.mean(st < 0.5 * sr)) if st.size else np.nan,
        "pull_in_m": float(np.mean(sr - st)) if st.size else np.nan,
        "min_track_sep_m": float(st.min()) if st.size else np.nan,
        "close_frames": float(close.sum()),
        "duplicate_frac": float(duplicated[start:].mean()) if n_after else np.nan,
        "principal_lost": float(lost),
        "pos_err_m": float(np.nanmean(err_all)) if np.isfinite(err_all).any() else np.nan,
        "n_track_ids": float(np.unique(all_ids).size),
    }


# ---------------------------------------------------------------- experiment


MOT_SUMMARY = ("mota", "idf1", "hota", "gospa")


def multi_object_metrics(tracks: pd.DataFrame, truth: np.ndarray) -> dict[str, float]:
    """MOTA, IDF1, HOTA and GOSPA of the run, both truths and every reported track
    scored (:func:`trackfw.evaluation.mot.mot_metrics` with its default matching: 2 m,
    GOSPA c = 2 m, p = 2), as every ``trackfw-run`` scores a drive."""
    T = truth.shape[0]
    scene = MotScene.from_arrays(
        frame_t=np.arange(T) / RATE_HZ, gt_frame=np.repeat(np.arange(T), 2),
        gt_id=np.tile([0, 1], T), gt_xy=truth[:, :, :2].reshape(-1, 2),
        hyp_frame=tracks["output_frame"].to_numpy(np.int64),
        hyp_id=tracks["track_id"].to_numpy(np.int64),
        hyp_xy=tracks[["x", "y"]].to_numpy(np.float64))
    table, _ = mot_metrics({"run": scene})
    values = table[table["run"] == "run"].set_index("metric")["value"]
    return {name: float(values[name]) for name in MOT_SUMMARY}


def run_one(scn: Scenario, cond: Condition, method: str, seed: int,
            q: float) -> tuple[dict[str, float], pd.DataFrame, np.ndarray]:
    """One Monte Carlo run; the detections depend on the seed and scenario only."""
    rng = np.random.default_rng([seed, SCENARIOS.index(scn.name)])
    frames, truth = make_frames(scn, cond, rng)
    tracks, _ = run_tracker(make_tracker(method, cond, q), frames)
    return ({**run_metrics(tracks, truth, scn.close_m), **multi_object_metrics(tracks, truth)},
            tracks, truth)


def figure(path: Path, runs: dict[tuple[str, str], tuple[pd.DataFrame, np.ndarray]],
           scns: dict[str, Scenario], title: str) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(3, len(METHODS), figsize=(4.3 * len(METHODS), 10),
                             sharex="row", sharey="row", constrained_layout=True)
    cmap = plt.get_cmap("tab10")
    rows = [("crossing", "y"), ("side_by_side", "y"), ("side_by_side", "sep")]
    for r, (name, what) in enumerate(rows):
        t_all = scns[name].times()
        start = int(round(1.5 * RATE_HZ))
        for c, method in enumerate(METHODS):
            ax = axes[r, c]
            tracks, truth = runs[(name, method)]
            T = truth.shape[0]
            frames = split_frames(tracks, T)
            labels = [label_tracks(p, truth[k, :, :2], 3.0) if i.size else i
                      for k, (p, i) in enumerate(frames)]
            principal = principal_tracks(frames, labels, start)
            if what == "y":
                for j in range(2):
                    ax.plot(t_all, truth[:, j, 1], color="0.55", lw=5, alpha=0.45,
                            label="truths" if j == 0 else None)
                near = tracks[(tracks["y"].abs() < 6.5) & tracks["x"].between(0, 80)]
                n = 0
                role = {principal[0]: " (principal A)", principal[1]: " (principal B)"}
                for tid in np.unique(near["track_id"].to_numpy(dtype=np.int64)).tolist():
                    g = near[near["track_id"] == tid]
                    if len(g) < 10:
                        continue
                    ax.plot(g["t"], g["y"], ".", ms=2.2, color=cmap(n % 10),
                            label=f"id {tid}{role.get(tid, '')}")
                    n += 1
                ax.set_ylabel("lateral y, ego frame (m)" if c == 0 else "")
                ax.set_title(f"{name}: {method}", fontsize=10)
                ax.legend(fontsize=6.5, loc="upper right", markerscale=4, ncol=2)
            else:
                sep_true = np.linalg.norm(truth[:, 0, :2] - truth[:, 1, :2], axis=1)
                ax.plot(t_all, sep_true, color="0.3", lw=2, label="truths")
                pts = []
                for k, (pos, ids) in enumerate(frames):
                    if principal[0] in ids and principal[1] in ids:
                        a, b = pos[ids == principal[0]][0], pos[ids == principal[1]][0]
                        pts.append((t_all[k], float(np.linalg.norm(a - b))))
                if pts:
                    s = np.array(pts)
                    ax.plot(s[:, 0], s[:, 1], ".", ms=2.5, color="C3",
                            label="principal tracks")
                ax.axhspan(0, scns[name].close_m, color="C0", alpha=0.06)
                ax.set_ylabel("separation (m)" if c == 0 else "")
                ax.set_xlabel("t (s)")
                ax.set_title(f"{name}: {method}, separation", fontsize=10)
                ax.legend(fontsize=7, loc="upper right")
    fig.suptitle(title, fontsize=11)
    fig.savefig(path, dpi=110)
    plt.close(fig)



def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=(__doc__ or "").split("\n\n")[0],
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--seeds", type=int, default=20, help="Monte Carlo runs per cell")
    p.add_argument("--conditions", nargs="+", default=list(CONDITIONS), choices=list(CONDITIONS))
    p.add_argument("--out", type=Path, default=HERE, help="output directory")
    p.add_argument("--gap", type=float, default=2.5, help="side-by-side lateral gap, m")
    p.add_argument("--crossing-offset", type=float, default=0.5,
                   help="crossing: how far ahead the overtaker is at mid-lane-change, m")
    p.add_argument("--q", type=float, default=2.0, help="accel_noise_psd, m^2/s^3")
    p.add_argument("--figure-condition", default=None, choices=list(CONDITIONS),
                   help="default: noisy if it is run, else the first of --conditions")
    p.add_argument("--figure-seed", type=int, default=None,
                   help="default: 2, or the last seed when fewer are run")
    args = p.parse_args(argv)
    if args.seeds < 1:
        p.error(f"--seeds must be at least 1, got {args.seeds}")
    if args.figure_condition is None:
        args.figure_condition = "noisy" if "noisy" in args.conditions else args.conditions[0]
    if args.figure_seed is None:
        args.figure_seed = min(2, args.seeds - 1)
    if args.figure_condition not in args.conditions or args.figure_seed >= args.seeds:
        p.error("--figure-condition must be one of --conditions and --figure-seed < --seeds")
    logging.basicConfig(level=logging.INFO, format="%(message)s")
    scns = {"side_by_side": side_by_side(args.gap), "crossing": crossing(args.crossing_offset)}
    args.out.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    rows = []
    keep: dict[tuple[str, str], tuple[pd.DataFrame, np.ndarray]] = {}
    for cname in args.conditions:
        cond = CONDITIONS[cname]
        for name in SCENARIOS:
            for method in METHODS:
                for seed in range(args.seeds):
                    m, tracks, truth = run_one(scns[name], cond, method, seed, args.q)
                    rows.append({"condition": cname, "scenario": name, "method": method,
                                 "seed": seed, **asdict(cond), **m})
                    if cname == args.figure_condition and seed == args.figure_seed:
                        keep[(name, method)] = (tracks, truth)
                log.info("%s %s %s done (%.0f s)", cname, name, method, time.perf_counter() - t0)
    df = pd.DataFrame(rows)
    df.to_csv(args.out / "results.csv", index=False, float_format="%.4g")
    fig_name = "typical_run.png"
    figure(args.out / fig_name, keep, scns,
           f"Condition {args.figure_condition}, seed {args.figure_seed}: tracks (one colour "
           "per id) and truths")
    cmd = "python experiments/crossing/run.py " + " ".join(shlex.quote(a) for a in sys.argv[1:])
    run = {
        "command": cmd.strip(), "environment": environment(),
        "elapsed_s": time.perf_counter() - t0, "figure": fig_name,
        "seeds": args.seeds, "conditions": args.conditions, "q": args.q,
        "figure_condition": args.figure_condition, "figure_seed": args.figure_seed,
        "rate_hz": RATE_HZ, "fov_x": list(FOV_X), "fov_y": list(FOV_Y),
        "scenarios": {name: {"duration_s": scn.duration_s, "description": scn.description}
                      for name, scn in scns.items()},
        "condition_table": {name: {**asdict(c), "clutter_density": c.clutter_density}
                            for name, c in CONDITIONS.items() if name in args.conditions},
    }
    (args.out / "run.json").write_text(json.dumps(run, indent=1) + "\n")
    report.main(args.out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
