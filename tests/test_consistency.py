"""Filter consistency: with the model the filter assumes, its covariance is honest.

Monte Carlo over independent runs of one target whose truth is drawn from exactly the
filter's model (constant velocity or constant acceleration with continuous white-noise
process noise, initial velocity from the birth prior, asynchronous sensors with the
filter's ``R``). The NEES ``e^T P^-1 e`` averaged over the runs at each update must lie
in its two-sided 95 % chi-square band (``chi2(n R) / R`` for ``R`` runs) at about 95 %
of the updates (at least 85 % is asked: the per-update means are correlated in time),
and its overall mean must be the state dimension (Bar-Shalom, Li &
Kirubarajan 2001, sec. 5.4). This is what the one-hour drive of
experiments/reliability cannot show with the simulator's biased, time-correlated
sensor errors (its NEES section), shown where the model holds.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.stats import chi2

from trackfw import SensorFrame, Tracker
from trackfw.association import MahalanobisCost
from trackfw.ego import ExactEgoCompensation
from trackfw.gating import ChiSquareGate
from trackfw.management import MOfNManagement
from trackfw.motion import ConstantAcceleration, ConstantVelocity, MotionModel
from trackfw.sensors import LinearSensor

RUNS = 100
DURATION_S = 6.0
ACCEL_PSD = 0.5          # (m/s^2)^2/Hz (CV) or (m/s^3)^2/Hz (CA), per axis
BIRTH_VAR = 4.0          # (m/s)^2 for the unmeasured velocity (and (m/s^2)^2 for CA)
LIDAR_STD = 0.3          # m, x and y
RADAR_STD = np.array([0.6, 0.6, 0.3, 0.3])   # m, m, m/s, m/s


def schedule() -> list[tuple[str, float]]:
    """Lidar at 25 Hz, radar at 15 Hz with an offset: asynchronous, as the paper's."""
    lidar = [("lidar", 0.04 * k) for k in range(int(DURATION_S / 0.04))]
    radar = [("radar", 0.013 + k / 15) for k in range(int(DURATION_S * 15))]
    return sorted(lidar + radar, key=lambda s: s[1])


def tracker(motion: MotionModel) -> Tracker:
    return Tracker(
        motion=motion, ego=ExactEgoCompensation(),
        cost=MahalanobisCost(covariance="innovation"),
        gate=ChiSquareGate(covariance="innovation", probability=0.999999),
        manager=MOfNManagement(confirm_hits=1, confirm_window=1, max_misses=10**6,
                               max_coast_s=1e9),
        sensors={"lidar": LinearSensor(measurement_noise_var=(LIDAR_STD ** 2,) * 2,
                                       unmeasured_var=BIRTH_VAR),
                 "radar": LinearSensor(measurement_noise_var=tuple(RADAR_STD ** 2),
                                       unmeasured_var=BIRTH_VAR)})


def nees_runs(motion: MotionModel, seed: int, tr: Tracker | None = None,
              strict: bool = True) -> np.ndarray:
    """(RUNS, updates) NEES of the reported ``[x, y, vx, vy]`` after every update, the
    truth drawn from ``motion``'s model, tracked by ``tr`` (default ``tracker(motion)``);
    ``strict``: the target must never get a second track."""
    rng = np.random.default_rng(seed)
    tr = tr if tr is not None else tracker(motion)
    times = schedule()
    n = motion.n
    out = np.zeros((RUNS, len(times)))
    for r in range(RUNS):
        state = tr.initial_state()
        x = np.zeros(n)
        t_prev = times[0][1]
        for k, (sensor, t) in enumerate(times):
            if k == 0:
                # the birth prior: position from the first (lidar) detection, the rest
                # from N(0, BIRTH_VAR), which is what the filter assumes at birth
                x[:2] = [20.0, 3.0]
                x[2:] = rng.normal(0.0, np.sqrt(BIRTH_VAR), n - 2)
            else:
                dt = t - t_prev
                x = motion.transition(dt) @ x + rng.multivariate_normal(np.zeros(n),
                                                                        motion.noise(dt))
            t_prev = t
            s = x[:4]
            if sensor == "lidar":
                z = s[:2] + rng.normal(0.0, LIDAR_STD, 2)
                measures: tuple[str, ...] = ("x", "y")
            else:
                z = s + rng.normal(0.0, RADAR_STD)
                measures = ("x", "y", "vx", "vy")
            frame = SensorFrame(t=t, sensor=sensor, frame=k, z=z[None, :], measures=measures,
                                object_id=np.array([-1]), speed_mps=0.0, yaw_rate_rps=0.0)
            state = tr.update(state, frame)
            assert not strict or state.tracks.N == 1, "the single target must keep one track"
            est, P = tr.report(state.tracks, frame)
            i = int(np.argmin(state.tracks.track_id))      # the target's first track
            e = est[i] - s
            out[r, k] = e @ np.linalg.solve(P[i], e)
    return out


@pytest.mark.parametrize("motion", [
    ConstantVelocity(process_noise="continuous_white_noise", accel_noise_psd=ACCEL_PSD),
    ConstantAcceleration(process_noise="continuous_white_noise", accel_noise_psd=ACCEL_PSD),
], ids=["cv", "ca"])
def test_nees_is_inside_its_chi_square_band(motion: MotionModel) -> None:
    nees = nees_runs(motion, seed=11)
    mean_over_runs = nees.mean(axis=0)
    lo, hi = chi2.ppf([0.025, 0.975], 4 * RUNS) / RUNS
    inside = (mean_over_runs >= lo) & (mean_over_runs <= hi)
    # 95 % expected; the per-update means are correlated in time, so the fraction of a
    # consistent filter varies (0.91-0.99 over seeds 11-13 here)
    assert inside.mean() >= 0.85, (inside.mean(), mean_over_runs.min(), mean_over_runs.max())
    # the overall mean: 4 (the reported state's dimension), within its sampling error
    assert nees.mean() == pytest.approx(4.0, rel=0.06)


def test_an_overconfident_filter_fails_the_same_check() -> None:
    """The check can fail: on the same truth, a filter told the lidar is 3 times more
    precise than it is leaves the band."""
    motion = ConstantVelocity(process_noise="continuous_white_noise", accel_noise_psd=ACCEL_PSD)
    honest = tracker(motion)
    liar = honest.model_copy(update={"sensors": {
        **honest.sensors,
        "lidar": LinearSensor(measurement_noise_var=((LIDAR_STD / 3) ** 2,) * 2,
                              unmeasured_var=BIRTH_VAR)}})
    nees = nees_runs(motion, seed=11, tr=liar, strict=False)
    lo, hi = chi2.ppf([0.025, 0.975], 4 * RUNS) / RUNS
    mean_over_runs = nees.mean(axis=0)
    assert ((mean_over_runs >= lo) & (mean_over_runs <= hi)).mean() < 0.5
    assert nees.mean() > 6.0
