"""experiments/crossing/likelihood.py: its filter's log-likelihood against filterpy's, and
its beam search for the likeliest history against brute force on a short run."""

from __future__ import annotations

import itertools
import sys
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from experiments.crossing.likelihood import (  # noqa: E402
    UNMEASURED_VAR,
    Filter,
    best_history,
    log_likelihood,
)
from trackfw.motion import ConstantVelocity  # noqa: E402

filterpy = pytest.importorskip("filterpy.kalman")

DT, Q_PSD = 0.04, 2.0
R = np.diag([1.44, 0.64])


def _detections(rng: np.random.Generator, n: int, start: tuple[float, float],
                velocity: tuple[float, float], miss: float) -> list[np.ndarray | None]:
    out: list[np.ndarray | None] = []
    for k in range(n):
        if rng.uniform() < miss:
            out.append(None)
            continue
        p = np.array(start) + k * DT * np.array(velocity)
        out.append(p + rng.normal(size=2) * np.sqrt(np.diag(R)))
    return out


def test_filter_log_likelihood_is_filterpys() -> None:
    rng = np.random.default_rng(3)
    zs = _detections(rng, 60, (10.0, 1.0), (-0.5, 0.2), miss=0.2)
    cv = ConstantVelocity(process_noise="continuous_white_noise", accel_noise_psd=Q_PSD)
    kf = filterpy.KalmanFilter(dim_x=4, dim_z=2)
    kf.F, kf.Q, kf.R, kf.H = cv.transition(DT), cv.noise(DT), R, np.eye(2, 4)
    total, born = 0.0, False
    for z in zs:
        if born:
            kf.predict()
        if z is None:
            continue
        if not born:
            kf.x = np.array([z[0], z[1], 0.0, 0.0])
            kf.P = np.diag([R[0, 0], R[1, 1], UNMEASURED_VAR, UNMEASURED_VAR])
            born = True
            continue
        kf.update(z)
        total += kf.log_likelihood
    assert log_likelihood(zs, DT, Q_PSD, R) == pytest.approx(total, abs=1e-9)


def test_beam_search_finds_the_brute_force_likeliest_history() -> None:
    rng = np.random.default_rng(5)
    n = 9
    own = [_detections(rng, n, (20.0, 0.0), (0.0, 0.0), miss=0.15),
           _detections(rng, n, (21.0, 0.5), (0.0, 0.0), miss=0.15)]
    own[0][0], own[1][0] = np.array([20.0, 0.0]), np.array([21.0, 0.5])   # both born at once
    # every labelling: in each later frame who takes which detection
    choices = []
    for k in range(1, n):
        z0, z1 = own[0][k], own[1][k]
        if z0 is not None and z1 is not None:
            choices.append([(z0, z1, 0), (z1, z0, 1)])
        elif z0 is not None or z1 is not None:
            z, who = (z0, 0) if z0 is not None else (z1, 1)
            choices.append([(z, None, who), (None, z, 1 - who)])
        else:
            choices.append([(None, None, -1)])
    best = -np.inf
    for pick in itertools.product(*choices):
        a, b = Filter(DT, Q_PSD, R), Filter(DT, Q_PSD, R)
        a.step(own[0][0])
        b.step(own[1][0])
        for za, zb, _ in pick:
            a.step(za)
            b.step(zb)
        best = max(best, a.ll + b.ll)
    ll, _ = best_history(own, DT, Q_PSD, R, beam=2 ** n)
    assert ll == pytest.approx(best, abs=1e-9)
    # a narrower beam can only find less
    assert best_history(own, DT, Q_PSD, R, beam=1)[0] <= ll + 1e-9
