"""A short version of the one-hour drive of experiments/reliability/long_run.py.

Two and a half minutes of the ``highway`` scenario with the long run's dense traffic
(about 50 objects in each lidar frame), tracked by the robust configuration
(``management=m_of_n association=gnn_gate_first gating=chi2_innovation``): no NaN or
infinite value, every covariance symmetric positive definite with eigenvalues in sane
bounds, and a number of live tracks bounded by the scene. No timing assertion: times
are benchmarks (``long_run.py``), not tests.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pytest

from trackfw.recording import iter_frames
from trackfw.simulate import load_scenario, simulate
from trackfw.tracks import TENTATIVE

DURATION_S = 150.0
TRAFFIC = {"traffic": {                     # the same as long_run.TRAFFIC
    "statics": {"spacing_m": 12.0},
    "same_direction": {"per_min": 20.0},
    "oncoming": {"per_min": 30.0},
    "followers": {"count": 3},
}}
EIG_MIN = 1e-4     # m^2 or (m/s)^2: a covariance below this has collapsed
EIG_MAX = 1e3      # a track this uncertain (30 m, 30 m/s) is no information


@dataclass
class Run:
    n_tracks: np.ndarray          # (F,) live tracks after each frame
    n_detections: np.ndarray      # (F,)
    nonfinite: int
    asymmetry: float              # max |P - P^T|
    not_pd: int                   # covariances whose Cholesky factorisation fails
    eig_reported: tuple[float, float]
    eig_all: tuple[float, float]
    since_hit_s: float            # largest time since a live track's last hit
    max_coast_s: float
    frame_period_s: float


@pytest.fixture(scope="module")
def run() -> Run:
    from trackfw import build_tracker
    from trackfw.cli.compose import compose

    cfg = compose(["management=m_of_n", "association=gnn_gate_first", "gating=chi2_innovation"])
    tracker = build_tracker(cfg.tracker)
    rec = simulate(load_scenario("highway", {"repetitions": 1, "duration_s": DURATION_S,
                                             **TRAFFIC}), seed=4)[0]
    frames = list(iter_frames(rec))
    state = tracker.initial_state()
    n, m = np.zeros(len(frames), int), np.zeros(len(frames), int)
    nonfinite = not_pd = 0
    asym = since = 0.0
    rep = [np.inf, 0.0]
    every = [np.inf, 0.0]
    for k, frame in enumerate(frames):
        state = tracker.update(state, frame)
        T = state.tracks
        n[k], m[k] = T.N, frame.M
        if T.N == 0:
            continue
        nonfinite += int((~np.isfinite(T.x)).sum() + (~np.isfinite(T.P)).sum())
        asym = max(asym, float(np.abs(T.P - np.swapaxes(T.P, 1, 2)).max()))
        try:
            np.linalg.cholesky(T.P)
        except np.linalg.LinAlgError:
            not_pd += 1
        eig = np.linalg.eigvalsh(T.P)
        every = [min(every[0], eig.min()), max(every[1], eig.max())]
        shown = T.status != TENTATIVE
        if shown.any():
            rep = [min(rep[0], eig[shown].min()), max(rep[1], eig[shown].max())]
        since = max(since, float((frame.t - T.last_hit_t).max()))
    period = 1.0 / max(info.rate_hz for info in rec.sensors.values())
    return Run(n, m, nonfinite, asym, not_pd, (rep[0], rep[1]), (every[0], every[1]), since,
               float(tracker.manager.max_coast_s), period)  # type: ignore[attr-defined]


def test_the_scene_has_about_50_objects(run: Run) -> None:
    assert 40 <= np.median(run.n_detections) <= 80


def test_no_nan_or_infinite_value(run: Run) -> None:
    assert run.nonfinite == 0


def test_covariances_are_symmetric_positive_definite(run: Run) -> None:
    assert run.asymmetry < 1e-9
    assert run.not_pd == 0
    assert run.eig_all[0] > 0


def test_reported_covariances_neither_collapse_nor_blow_up(run: Run) -> None:
    lo, hi = run.eig_reported
    assert EIG_MIN < lo and hi < EIG_MAX, f"eigenvalues of reported tracks in [{lo}, {hi}]"


def test_live_tracks_are_bounded_by_the_scene(run: Run) -> None:
    """At most two tracks per object in view (a confirmed one and a tentative one from a
    split or a ghost), and no growth: the last minute holds no more than the first."""
    assert run.n_tracks.max() <= 2 * run.n_detections.max()
    minute = int(60.0 / (DURATION_S / len(run.n_tracks)))
    first, last = run.n_tracks[minute // 2:minute], run.n_tracks[-minute:]
    assert last.mean() <= 1.15 * first.mean() + 5


def test_every_live_track_was_seen_recently_and_stays_sane(run: Run) -> None:
    assert run.since_hit_s <= run.max_coast_s + run.frame_period_s
    assert run.eig_all[1] < EIG_MAX
