"""Estimation of the noise matrices ``P_S`` and ``N_S`` from drives with ground truth.

Hajri & Rahal (section IV): *"In order to estimate the uncertainty matrices P_S and N_S
for both Lidar and Radar involved in the algorithm, we used a ground truth collected
during 10 minutes. We set all off-diagonal entries of these matrices to 0 and tolerate
more error than the obtained values."* This module is that step (see
``docs/calibration.md``); ``trackfw-calibrate`` is its command-line app.

For each sensor measuring ``x, y, vx, vy``:

- **measurement noise** ``N_S``: the mean square of the residuals ``z - truth`` of the
  target as the sensor reports it, found in each frame by the evaluation's rule (the
  nearest non-static object within the gate, :func:`trackfw.evaluation.evaluate_sensors`),
  in the ``relative_rate`` convention the tracker receives its measurements in; the
  mean (the bias) is reported too, and is part of the mean square;
- **process noise** ``P_S``: the mean square of the residual of the constant-velocity
  prediction over the sensor's own frame period, in the tracking frame of the
  reference tracker (position in the ego frame, velocity over ground in the ego frame,
  docs/algorithm.md): from the ground truth at two successive frame times ``t0, t1``,
  predict ``p + dt v``, compensate the ego motion with the CAN odometry at ``t1`` as the
  paper does (``theta = omega dt``, ``d = speed dt``; subtract ``d (cos theta, sin
  theta)``, rotate by ``R(-theta)``), and compare with the ground truth at ``t1``.

Both keep the diagonal only and are multiplied by ``inflation`` (>= 1).

With ``errors=True``, each component's measurement residual is also split into a white
part and a first-order Gauss-Markov part (:func:`fit_gauss_markov`: the autocovariance of
the residual, pooled over the drives on the sensor's frame grid, fitted by
``C(0) = s_w^2 + s_c^2``, ``C(k) = s_c^2 exp(-k T / tau)`` for lags ``k T`` up to
``max_lag_s``); a component whose correlated part is at least ``min_correlated_fraction``
of its variance, with ``tau`` above one frame period, gets an error state
(:class:`trackfw.sensors.GaussMarkovError`: mean, variance, time constant) and keeps
only the white part in ``N_S``; the others keep the mean square.
:meth:`Calibration.tracker_config` is a tracker config (``defaults: [paper]`` plus the
``sensors`` block) that ``trackfw-run --config-dir=DIR tracker=NAME`` accepts.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np
import pandas as pd
from numpy.typing import NDArray

from trackfw.errors import ConfigError, RecordingError, TrackfwError
from trackfw.evaluation import EvaluationConfig, cartesian_sensors, evaluate_sensors
from trackfw.evaluation.matching import over_ground_velocity
from trackfw.recording import ground_truth, odometry_at
from trackfw.recording.model import CARTESIAN_COLUMNS, Recording

__all__ = [
    "Calibration",
    "GaussMarkovFit",
    "fit_gauss_markov",
    "SensorNoise",
    "estimate_noise",
    "measurement_residuals",
    "process_residuals",
    "long_run_var",
    "memory_horizons",
    "memory_steps",
]

FloatArray = NDArray[np.float64]
COMPONENTS = CARTESIAN_COLUMNS


def _name(recording: Recording) -> str:
    return str(recording.path) if recording.path is not None else recording.name


def _require_ground_truth(recording: Recording) -> None:
    if not recording.has_ground_truth:
        raise RecordingError(_name(recording),
                             "has no target_rtk table: noise calibration needs ground truth "
                             "(the target's RTK track) to compare the sensors with")


def measurement_residuals(recording: Recording, sensor: str,
                          config: EvaluationConfig | None = None,
                          target_id: int = 0) -> pd.DataFrame:
    """Residuals ``z - truth`` of the target in each frame where the sensor reports it.

    Parameters
    ----------
    recording : Recording
        A drive with ground truth.
    sensor : str
        A sensor measuring ``x, y, vx, vy``.
    config : EvaluationConfig, optional
        The target-selection rule (gate, static threshold).
    target_id : int
        The instrumented target.

    Returns
    -------
    DataFrame
        Columns ``t, x, y, vx, vy`` (residuals, ``relative_rate`` velocities),
        ``azimuth`` and ``range`` (of the target's true position from the ego origin, rad
        and m), one row per frame where the target was found.
    """
    _require_ground_truth(recording)
    pf = evaluate_sensors(recording, [sensor], config, target_id)
    pf = pf[pf["found"].to_numpy(dtype=bool)]
    out = pd.DataFrame({"t": pf["t"].to_numpy(dtype=np.float64)})
    for c in COMPONENTS:
        out[c] = pf[c].to_numpy(dtype=np.float64) - pf[f"gt_{c}"].to_numpy(dtype=np.float64)
    out["azimuth"] = np.arctan2(pf["gt_y"].to_numpy(dtype=np.float64),
                                pf["gt_x"].to_numpy(dtype=np.float64))
    out["range"] = np.hypot(pf["gt_x"].to_numpy(dtype=np.float64),
                            pf["gt_y"].to_numpy(dtype=np.float64))
    return out


def object_residuals(recording: Recording, sensor: str,
                     min_speed_mps: float = 0.0) -> list[pd.DataFrame]:
    """Residuals ``z - truth`` of every object the sensor reports with a ``truth_id`` that
    has a ground-truth track (``target_rtk``), one table per object as
    :func:`measurement_residuals` (``t, x, y, vx, vy, azimuth, range``); objects whose median
    over-ground speed is below ``min_speed_mps`` are left out (roadside objects)."""
    _require_ground_truth(recording)
    det = recording.detections
    det = det[(det["sensor"].astype(str) == sensor)]
    if "truth_id" not in det.columns or not set(COMPONENTS) <= set(det.columns):
        return []
    assert recording.target_rtk is not None
    known = {int(v) for v in recording.target_rtk["target_id"].unique()}
    out = []
    for key, g in det.groupby("truth_id", sort=True):
        tid = int(key)                              # type: ignore[arg-type]
        if tid not in known:
            continue
        g = g.sort_values("t", kind="stable").drop_duplicates("t")
        t = g["t"].to_numpy(dtype=np.float64)
        gt = ground_truth(recording, t, target_id=tid)
        if min_speed_mps > 0:
            speed, yaw = odometry_at(recording, t)
            v = over_ground_velocity(gt, np.asarray(speed, np.float64).reshape(t.size),
                                     np.asarray(yaw, np.float64).reshape(t.size))
            if not np.nanmedian(np.hypot(v[:, 0], v[:, 1])) >= min_speed_mps:
                continue
        res = pd.DataFrame({"t": t})
        for k, c in enumerate(COMPONENTS):
            res[c] = g[c].to_numpy(dtype=np.float64) - gt[:, k]
        res["azimuth"] = np.arctan2(gt[:, 1], gt[:, 0])
        res["range"] = np.hypot(gt[:, 0], gt[:, 1])
        finite = np.isfinite(res[list(COMPONENTS)].to_numpy()).all(axis=1)
        if finite.any():
            out.append(res.loc[finite].reset_index(drop=True))
    return out


def line_of_sight_residuals(residuals: pd.DataFrame) -> pd.DataFrame:
    """:func:`measurement_residuals` with the position and the velocity pairs turned into
    the line-of-sight axes: ``x, vx`` along, ``y, vy`` across (the frame of
    ``SensorError(frame='line_of_sight')``)."""
    a = residuals["azimuth"].to_numpy(dtype=np.float64)
    c, s = np.cos(a), np.sin(a)
    out = residuals.copy()
    for px, py in (("x", "y"), ("vx", "vy")):
        ex, ey = residuals[px].to_numpy(np.float64), residuals[py].to_numpy(np.float64)
        out[px], out[py] = c * ex + s * ey, -s * ex + c * ey
    return out


def _tracking_state(recording: Recording, t: FloatArray, target_id: int) -> FloatArray:
    """Ground truth at ``t`` in the tracking frame: ego-frame position, velocity over
    ground in the ego frame (converted with the CAN odometry, as the tracker does)."""
    gt = np.asarray(ground_truth(recording, t, target_id=target_id),
                    dtype=np.float64).reshape(t.size, 4)
    speed, yaw = odometry_at(recording, t)
    v_og = over_ground_velocity(gt, np.asarray(speed, np.float64).reshape(t.size),
                                np.asarray(yaw, np.float64).reshape(t.size))
    return np.concatenate([gt[:, :2], v_og], axis=1)


def process_residuals(recording: Recording, frame_t: Sequence[float] | FloatArray,
                      target_id: int = 0,
                      start_t: Sequence[float] | FloatArray | None = None) -> FloatArray:
    """Residuals of the constant-velocity prediction between successive frame times.

    For each pair ``(t0, t1)`` of successive times of ``frame_t`` (with ``start_t``: the
    pairs ``(start_t[k], frame_t[k])``, the tracker's prediction steps when it fuses
    several sensors, each from the frame before, of any sensor): the ground-truth state
    at ``t0`` in the tracking frame (:func:`_tracking_state`) is predicted to ``t1``
    (``p + dt v``, ``v``), mapped to the ego frame at ``t1`` with the paper's ego-motion
    compensation and the CAN odometry at ``t1``, and subtracted from the ground-truth
    state at ``t1``.

    Parameters
    ----------
    recording : Recording
        A drive with ground truth.
    frame_t : array_like, shape (F,)
        Increasing frame times of one sensor, s.
    target_id : int
        The instrumented target.
    start_t : array_like, shape (F,), optional
        The start of each step ending at ``frame_t[k]`` (``<= frame_t[k]``).

    Returns
    -------
    ndarray, shape (P, 4)
        Residuals on ``x, y, vx, vy`` (m, m/s) for the pairs where both ground truths
        are known.
    """
    _require_ground_truth(recording)
    t = np.asarray(frame_t, dtype=np.float64).reshape(-1)
    if start_t is None:
        if t.size < 2:
            return np.zeros((0, 4))
        t0, t1 = t[:-1], t[1:]
        s = _tracking_state(recording, t, target_id)
        s0, s1 = s[:-1], s[1:]
    else:
        t0, t1 = np.asarray(start_t, dtype=np.float64).reshape(-1), t
        if t0.size != t1.size or np.any(t0 > t1):
            raise ValueError("start_t: one start per frame time, none after it")
        if not t1.size:
            return np.zeros((0, 4))
        s0 = _tracking_state(recording, t0, target_id)
        s1 = _tracking_state(recording, t1, target_id)
    dt = t1 - t0
    speed, yaw = odometry_at(recording, t1)
    theta = np.asarray(yaw, np.float64).reshape(-1) * dt
    d = np.asarray(speed, np.float64).reshape(-1) * dt
    px = s0[:, 0] + dt * s0[:, 2] - d * np.cos(theta)
    py = s0[:, 1] + dt * s0[:, 3] - d * np.sin(theta)
    c, sn = np.cos(theta), np.sin(theta)   # R(-theta) = [[c, s], [-s, c]]
    pred = np.stack([c * px + sn * py, -sn * px + c * py,
                     c * s0[:, 2] + sn * s0[:, 3], -sn * s0[:, 2] + c * s0[:, 3]], axis=1)
    res = s1 - pred
    return res[np.all(np.isfinite(res), axis=1)]


def fused_steps(recording: Recording, sensor: str) -> tuple[FloatArray, FloatArray]:
    """The prediction steps ``(start, end)`` of a tracker that fuses every sensor of
    ``recording``, for the frames of ``sensor``: each of its frames (but the
    recording's first) ends a step from the frame before it, of any sensor (frames in
    time order; a frame at the same time as the one before it makes a step of zero
    length, to which the tracker adds ``P_S`` too)."""
    t_all = recording.frames["t"].to_numpy(dtype=np.float64)
    names = recording.frames["sensor"].astype(str).to_numpy()
    order = np.argsort(t_all, kind="stable")
    t_all, names = t_all[order], names[order]
    ends = np.flatnonzero(names == sensor)
    ends = ends[ends > 0]
    return t_all[ends - 1], t_all[ends]


def long_run_var(series: Sequence[FloatArray], steps: int) -> FloatArray:
    """(4,) the mean square of the sums of ``steps`` successive residuals, divided by
    ``steps``, over every window of each series (each (P, 4), one per drive).

    With ``steps = 1`` the mean square. It is the variance per step of a white noise whose
    sum over ``steps`` steps has the variance of the residuals' sum: residuals that
    keep their sign for a while (a smooth manoeuvre: accelerations correlated over many
    steps) count more than their mean square, and a white error of the ground truth
    itself, which enters two successive residuals with opposite signs, is cancelled to
    ``2 / steps`` of its share."""
    k = int(steps)
    if k < 1:
        raise ValueError(f"steps must be >= 1, got {steps!r}")
    total, count = np.zeros(4), 0
    for r in series:
        r = np.asarray(r, dtype=np.float64).reshape(-1, 4)
        if len(r) < k:
            continue
        c = np.concatenate([np.zeros((1, 4)), np.cumsum(r, axis=0)])
        s = c[k:] - c[:-k]
        total += np.sum(s * s, axis=0)
        count += len(s)
    return total / (k * count) if count else np.full(4, np.nan)


def memory_steps(q: float, r: float) -> float:
    """``1 / K`` of the steady-state Kalman gain of a random walk with variance ``q`` per
    step observed directly at every step with white noise of variance ``r``: the number
    of steps the filter averages over (``P^- = (q + sqrt(q^2 + 4 q r)) / 2``,
    ``K = P^- / (P^- + r)``); infinite for ``q = 0``."""
    if not (q > 0):
        return math.inf
    prior = 0.5 * (q + math.sqrt(q * q + 4.0 * q * r))
    return (prior + r) / prior


def memory_horizons(series: Sequence[FloatArray],
                    velocity_noise_var: Sequence[float] | FloatArray,
                    max_iterations: int = 50) -> tuple[int, int]:
    """The horizons (steps) of ``x``/``vx`` and ``y``/``vy`` for :func:`long_run_var`:
    the fixed point ``H = memory_steps(long_run_var(series, H)[v], r_v)`` of each
    velocity component ``v`` with its measurement noise ``r_v``, from ``H = 1`` (at most
    a quarter of the longest series; the last value if it does not settle)."""
    longest = max((len(r) for r in series), default=0)
    cap = max(1, longest // 4)
    out = []
    for axis in (0, 1):
        H = 1
        for _ in range(max_iterations):
            q = float(long_run_var(series, H)[2 + axis])
            m = memory_steps(q, float(velocity_noise_var[axis]))
            nxt = int(min(cap, max(1, round(m)))) if math.isfinite(m) else cap
            if nxt == H:
                break
            H = nxt
        out.append(H)
    return out[0], out[1]


@dataclass(frozen=True)
class SensorNoise:
    """Raw noise estimates of one sensor (diagonals, before inflation).

    Attributes
    ----------
    sensor : str
        Sensor name.
    measurement_var : ndarray, shape (4,)
        Mean square of the measurement residuals on ``x, y, vx, vy`` (m^2, (m/s)^2).
    measurement_bias : ndarray, shape (4,)
        Mean of the measurement residuals (m, m/s); part of ``measurement_var``.
    process_var : ndarray, shape (4,)
        Mean square of the prediction residuals over the sensor's frame period (the
        steps of ``process_steps``), or with ``process_horizon="memory"`` their
        :func:`long_run_var` over ``process_horizon_steps``.
    period_s : float
        Median frame period of the sensor, s.
    n_measurement, n_process : int
        Number of residuals behind each estimate.
    process_horizon_steps : tuple of 4 int, optional
        The horizons of ``process_var`` on ``x, y, vx, vy`` (``process_horizon="memory"``);
        None: the mean square of single steps.
    """

    sensor: str
    measurement_var: FloatArray
    measurement_bias: FloatArray
    process_var: FloatArray
    period_s: float
    n_measurement: int
    n_process: int
    errors: tuple[GaussMarkovFit, ...] | None = None
    error_frame: str = "sensor"
    equivalent_white: bool = False
    process_horizon_steps: tuple[int, int, int, int] | None = None

    @property
    def velocity_noise_var(self) -> FloatArray:
        """(2,) the velocity measurement noise a tracker meets: ``N_S`` of the velocity
        components (:attr:`white_var`) plus, where they have an error state, its
        variance (in the ``line_of_sight`` frame: along and across the line of sight)."""
        out = np.array(self.white_var[2:], dtype=np.float64)
        if self.errors is not None:
            for k in self.correlated:
                if k >= 2:
                    out[k - 2] += self.errors[k].correlated_var
        return out

    @property
    def correlated(self) -> list[int]:
        """The components with an error state (``errors`` fitted and kept; in the
        ``line_of_sight`` frame, both of a pair when either is kept)."""
        if self.errors is None:
            return []
        kept = {k for k, f in enumerate(self.errors) if f.kept}
        if self.error_frame == "line_of_sight":
            for pair in ((0, 1), (2, 3)):
                if kept & set(pair):
                    kept |= set(pair)
        return sorted(kept)

    @property
    def white_var(self) -> FloatArray:
        """``N_S``: the white part of the components with an error state; for the others
        the mean square, or, with ``equivalent_white``, the white variance with the same
        low-frequency power as the fitted error (:meth:`GaussMarkovFit.equivalent_white_var`)
        plus the mean's square."""
        out = np.array(self.measurement_var, dtype=np.float64)
        if self.errors is None:
            return out
        for k, fit in enumerate(self.errors):
            if k in self.correlated:
                out[k] = fit.white_var
            elif self.equivalent_white:
                equivalent = fit.mean ** 2 + fit.equivalent_white_var(self.period_s)
                if np.isfinite(equivalent) and equivalent > 0:   # else: the mean square
                    out[k] = equivalent
        return out


@dataclass(frozen=True)
class GaussMarkovFit:
    """A residual's split into white noise and a first-order Gauss-Markov error.

    Attributes
    ----------
    mean : float
        Mean of the residual.
    total_var : float
        Its variance ``C(0)`` (about the mean).
    correlated_var, time_constant_s : float
        ``s_c^2`` and ``tau`` of the fitted ``C(k) = s_c^2 exp(-k T / tau)``.
    white_var : float
        ``C(0) - s_c^2`` (at least 1 % of ``C(0)``).
    kept : bool
        Whether the component gets an error state.
    n_pairs : int
        Residual pairs behind the lag-one autocovariance.
    increment_shape : float
        :func:`increment_shape` of the residual (about 0.70 for the Gaussian increments
        of a Gauss-Markov error plus white noise).
    """

    mean: float
    total_var: float
    correlated_var: float
    time_constant_s: float
    white_var: float
    kept: bool
    n_pairs: int
    increment_shape: float = float("nan")

    def equivalent_white_var(self, period_s: float) -> float:
        """The variance of white noise at the frame period ``T`` with the same power at
        low frequencies as white part plus Gauss-Markov part:
        ``s_w^2 + s_c^2 (1 + rho) / (1 - rho)``, ``rho = exp(-T / tau)`` (the sum of the
        autocovariance over all lags). A filter whose time constant is long against
        ``tau`` averages such an error as it averages this white noise; taking the
        variance ``C(0)`` instead counts each held value as ``(1 + rho) / (1 - rho)``
        independent measurements (the simulated lidar's velocity: about 7)."""
        if self.correlated_var <= 0 or not np.isfinite(self.time_constant_s):
            return self.total_var
        rho = float(np.exp(-period_s / self.time_constant_s))
        return float(self.total_var - self.correlated_var
                     + self.correlated_var * (1 + rho) / (1 - rho))


def _grids(series: Sequence[tuple[FloatArray, FloatArray]], period_s: float,
           mean: float) -> list[FloatArray]:
    """Each drive's residuals minus ``mean`` on its frame grid (NaN where missing)."""
    out = []
    for t, v in series:
        if not t.size:
            continue
        k = np.round((t - t[0]) / period_s).astype(np.int64)
        grid = np.full(int(k.max()) + 1, np.nan)
        grid[k] = v - mean
        out.append(grid)
    return out


def increment_shape(series: Sequence[tuple[FloatArray, FloatArray]],
                    period_s: float) -> float:
    """``median |d| / RMS(d)`` of the one-frame increments ``d`` of residuals ``series``
    (pooled, on the frame grid of ``period_s``; the RMS without the largest 1 % of
    ``|d|``, so that a few frames on the wrong object do not count): about 0.70 for
    Gaussian increments, near 0 for a jump process (a value held for several frames and
    then redrawn: most steps are zero)."""
    d = np.concatenate([np.diff(g) for g in _grids(series, period_s, 0.0)] or [np.zeros(0)])
    a = np.abs(d[np.isfinite(d)])
    if not a.size:
        return float("nan")
    core = a[a <= np.quantile(a, 0.99)]
    rms = float(np.sqrt(np.mean(core * core)))
    return float(np.median(a) / rms) if rms > 0 else float("nan")


def autocovariance(series: Sequence[tuple[FloatArray, FloatArray]], period_s: float,
                   max_lag: int) -> tuple[float, FloatArray, NDArray[np.int64]]:
    """Pooled mean, autocovariance ``C(k)`` (k = 0..max_lag) and pair counts of residuals
    ``series`` (per drive: times (F,), values (F,)) on the frame grid of ``period_s``
    (each sample at ``round(t / period_s)``; missing frames are gaps, not bridged)."""
    values = np.concatenate([v for _, v in series]) if series else np.zeros(0)
    mean = float(values.mean()) if values.size else float("nan")
    C, n = np.zeros(max_lag + 1), np.zeros(max_lag + 1, dtype=np.int64)
    for grid in _grids(series, period_s, mean):
        for lag in range(min(max_lag, grid.size - 1) + 1):
            prod = grid[: grid.size - lag] * grid[lag:]
            ok = np.isfinite(prod)
            C[lag] += prod[ok].sum()
            n[lag] += int(ok.sum())
    return mean, np.where(n > 0, C / np.maximum(n, 1), np.nan), n


def fit_gauss_markov(series: Sequence[tuple[FloatArray, FloatArray]], period_s: float,
                     max_lag_s: float = 3.0, min_correlated_fraction: float = 0.1,
                     min_time_constant_periods: float = 5.0,
                     min_increment_shape: float = 0.5) -> GaussMarkovFit:
    """Split residuals into white noise and a first-order Gauss-Markov error.

    The autocovariance ``C(k)`` (:func:`autocovariance`) at lags ``1..K``
    (``K T <= max_lag_s``) is fitted by ``s_c^2 exp(-k T / tau)`` (least squares,
    ``scipy.optimize.curve_fit``, ``0 <= s_c^2 <= C(0)``, ``T / 2 <= tau <= 1000 s``); the
    white part is ``C(0) - s_c^2``. The component is kept for an error state when
    ``s_c^2 >= min_correlated_fraction C(0)``, ``tau >= min_time_constant_periods T`` and
    the shape of its one-frame increments (:func:`increment_shape`) is at least
    ``min_increment_shape``: an error that decorrelates within a few frames is close to
    white at the tracker's time scale, and a jump process (a lidar's velocity, held
    between the updates of its own tracker and redrawn at each: an exponential
    autocorrelation, but steps that are zero or large) breaks the Gaussian increments a
    Gauss-Markov state assumes, so a filter that models it rejects the jumps at the
    gate. Such a component keeps its mean square in ``N_S``.
    """
    from scipy.optimize import curve_fit

    K = max(2, int(max_lag_s / period_s))
    mean, C, n = autocovariance(series, period_s, K)
    lags = np.arange(1, K + 1)
    ok = np.isfinite(C[1:]) & (n[1:] >= 10)
    C0 = float(C[0])
    if not (np.isfinite(C0) and C0 > 0) or ok.sum() < 2:
        return GaussMarkovFit(mean, C0, 0.0, period_s, C0, False, int(n[1]) if K else 0)

    def model(k: FloatArray, s2: float, tau: float) -> FloatArray:
        return s2 * np.exp(-k * period_s / tau)

    c1 = float(np.clip(C[1], 1e-12 * C0, C0))
    rho = float(np.clip(c1 / C0, 1e-6, 1 - 1e-6))
    tau0 = float(np.clip(-period_s / np.log(rho), period_s, 100.0))
    try:
        (s2, tau), _ = curve_fit(model, lags[ok].astype(float), C[1:][ok], p0=(c1, tau0),
                                 bounds=([0.0, period_s / 2], [C0, 1000.0]))
    except (RuntimeError, ValueError):
        s2, tau = c1, tau0
    s2, tau = float(s2), float(tau)
    white = max(C0 - s2, 0.01 * C0)
    shape = increment_shape(series, period_s)
    kept = (s2 >= min_correlated_fraction * C0 and tau >= min_time_constant_periods * period_s
            and shape >= min_increment_shape)
    return GaussMarkovFit(mean, C0, s2, tau, white, kept, int(n[1]), shape)


def _fmt(values: FloatArray | Sequence[float]) -> str:
    return "[" + ", ".join(f"{float(v):.4g}" for v in values) + "]"


@dataclass(frozen=True)
class Calibration:
    """Noise estimates of every sensor and the inflation to apply.

    Attributes
    ----------
    sensors : dict of str to SensorNoise
        Raw estimates, by sensor.
    inflation : float
        Factor applied to every raw variance ("tolerate more error than the obtained
        values").
    recordings : list of (str, float)
        Names and durations (s) of the drives used.
    process_steps : str
        The steps ``P_S`` was estimated over (:func:`estimate_noise`).
    process_horizon : str
        ``step`` or ``memory``: ``P_S`` from single steps or over the filter's memory
        (:func:`estimate_noise`).
    """

    sensors: dict[str, SensorNoise]
    inflation: float
    recordings: list[tuple[str, float]] = field(default_factory=list)
    process_steps: str = "sensor"
    process_horizon: str = "step"

    def noise_values(self) -> dict[str, dict[str, list[float]]]:
        """The inflated diagonals: ``{sensor: {"process_noise_var": [...],
        "measurement_noise_var": [...]}}``, rounded to four significant digits."""
        def r(v: FloatArray) -> list[float]:
            return [float(f"{float(x) * self.inflation:.4g}") for x in v]

        return {name: {"process_noise_var": r(n.process_var),
                       "measurement_noise_var": r(n.white_var)}
                for name, n in self.sensors.items()}

    def error_values(self, name: str) -> dict[str, list[float] | list[str]] | None:
        """The ``GaussMarkovError`` fields of sensor ``name`` (variances inflated, four
        significant digits), or None without error states."""
        n = self.sensors[name]
        if not n.correlated or n.errors is None:
            return None
        fits = [n.errors[k] for k in n.correlated]

        def g(v: float) -> float:
            return float(f"{v:.4g}")

        return {"columns": [COMPONENTS[k] for k in n.correlated],
                "mean": [g(f.mean) for f in fits],
                "variance": [g(max(f.correlated_var, 1e-3 * f.total_var, 1e-9)
                               * self.inflation) for f in fits],
                "time_constant_s": [g(max(f.time_constant_s, n.period_s)) for f in fits]}

    def table(self) -> pd.DataFrame:
        """One row per sensor and component: raw and inflated values."""
        rows = []
        for name, n in self.sensors.items():
            for k, c in enumerate(COMPONENTS):
                row = {"sensor": name, "component": c,
                       "measurement_bias": n.measurement_bias[k],
                       "measurement_var_raw": n.measurement_var[k],
                       "process_var_raw": n.process_var[k],
                       "measurement_noise_var": n.white_var[k] * self.inflation,
                       "process_noise_var": n.process_var[k] * self.inflation}
                if n.errors is not None:
                    f = n.errors[k]
                    row.update({"correlated_var": f.correlated_var * self.inflation
                                if k in n.correlated else 0.0,
                                "time_constant_s": f.time_constant_s
                                if k in n.correlated else np.nan,
                                "increment_shape": f.increment_shape})
                rows.append(row)
        return pd.DataFrame(rows)

    def tracker_config(self, base: str = "paper") -> str:
        """A Hydra tracker config: ``base`` (``conf/tracker/BASE.yaml``) with these noises.

        Saved as ``DIR/tracker/NAME.yaml``, it is selected by ``trackfw-run
        --config-dir=DIR tracker=NAME``; it is also a valid YAML mapping whose
        ``sensors`` block has the shape of ``conf/tracker/paper.yaml``'s.
        """
        total = sum(d for _, d in self.recordings)
        names = ", ".join(n for n, _ in self.recordings)
        lines = [
            "# Noise matrices estimated by trackfw-calibrate (docs/calibration.md) from "
            f"{len(self.recordings)} drive(s)",
            f"# with ground truth, {total:.0f} s: {names}.",
            "# Diagonals only; every raw estimate multiplied by the inflation "
            f"{self.inflation:g}.",
            "# N_S: mean square of the sensor's target residuals (relative_rate velocities);",
            "# P_S: mean square of the constant-velocity prediction residual over the",
            ("# sensor's frame period" if self.process_steps == "sensor" else
             "# fusing tracker's steps to each of the sensor's frames (from the frame before,"
             "\n# of any sensor: process_steps=fused)")
            + ", in the tracking frame (velocity over ground)"
            + ("." if self.process_horizon == "step" else
               ";\n# per step over the filter's memory (process_horizon=memory: the mean "
               "square of the sums\n# of H successive residuals over H, H the steps a "
               "steady-state filter averages over)."),
            "# Use: trackfw-run --config-dir=DIR tracker=NAME (this file is DIR/tracker/"
            "NAME.yaml)",
            "defaults:",
            f"  - {base}",
            "  - _self_",
            "sensors:",
        ]
        values = self.noise_values()
        for name, n in self.sensors.items():
            v = values[name]
            lines += [
                f"  {name}:",
                "    _target_: trackfw.sensors.LinearSensor",
                f"    process_noise_var: {_fmt(v['process_noise_var'])}"
                f"  # raw {_fmt(n.process_var)}, period {n.period_s:.4g} s, "
                f"{n.n_process} {'pairs' if self.process_steps == 'sensor' else 'steps'}"
                + ("" if n.process_horizon_steps is None else
                   f", H {list(n.process_horizon_steps)} steps"),
                f"    measurement_noise_var: {_fmt(v['measurement_noise_var'])}"
                f"  # raw {_fmt(n.measurement_var)}, bias {_fmt(n.measurement_bias)}, "
                f"{n.n_measurement} frames" + (", white part where an error state"
                                               if n.correlated else ""),
            ]
            err = self.error_values(name)
            if err is not None:
                lines += ["    error:      # Gauss-Markov part of the residual "
                          "(autocovariance fit)",
                          "      _target_: trackfw.sensors.GaussMarkovError",
                          f"      frame: {n.error_frame}"]
                lines += [f"      {key}: [{', '.join(str(x) for x in val)}]"
                          for key, val in err.items()]
            elif n.errors is not None:
                lines += ["    error: null   # no component with a correlated part kept"]
        return "\n".join(lines) + "\n"


def estimate_noise(recordings: Sequence[Recording], config: EvaluationConfig | None = None,
                   inflation: float = 1.5, sensors: Sequence[str] | None = None,
                   target_id: int = 0, errors: bool = False, max_lag_s: float = 3.0,
                   min_correlated_fraction: float = 0.1, min_time_constant_periods: float = 5.0,
                   min_increment_shape: float = 0.5, error_frame: str = "sensor",
                   error_objects: str = "target", equivalent_white: bool = False,
                   static_speed_mps: float = 1.5, process_steps: str = "sensor",
                   process_horizon: str = "step") -> Calibration:
    """Estimate ``P_S`` and ``N_S`` (diagonals) of each sensor from drives with ground truth.

    Residuals are pooled over all recordings (every sample weighs the same).

    Parameters
    ----------
    recordings : sequence of Recording
        Drives with ground truth (``target_rtk``).
    config : EvaluationConfig, optional
        The target-selection rule used to find the target in each frame.
    inflation : float
        Factor (>= 1) applied to every raw variance.
    sensors : sequence of str, optional
        Sensors to calibrate; default every sensor measuring ``x, y, vx, vy`` (of the
        first recording).
    target_id : int
        The instrumented target.
    errors : bool
        Also fit each component's Gauss-Markov error (:func:`fit_gauss_markov`, with
        ``max_lag_s``, ``min_correlated_fraction``, ``min_time_constant_periods`` and
        ``min_increment_shape``), in
        the axes ``error_frame`` (``sensor``, or ``line_of_sight``: the residuals turned
        into along / across the line of sight, :func:`line_of_sight_residuals`; their white
        parts then stand for ``N_S`` on x, y and vx, vy), from the residuals of
        ``error_objects``: ``target`` (the instrumented target, as ``N_S``), ``moving``
        (every reported object with a ground truth moving at ``static_speed_mps`` or
        more, :func:`object_residuals`: the error law the tracker meets on every object,
        aspect changes and side views included) or ``all``. With ``equivalent_white``,
        a component that is correlated but gets no error state (too fast, or not
        Gaussian) takes, in ``N_S``, the white variance of the same low-frequency power
        (:meth:`GaussMarkovFit.equivalent_white_var`) instead of its mean square.
    process_steps : str
        The steps ``P_S`` is the mean square of: ``sensor``, between successive frames of
        the sensor (its own frame period); ``fused``, the steps of a tracker that fuses
        every sensor of the recording, each from the frame before, of any sensor
        (:func:`fused_steps`): the tracker adds the sensor's ``P_S`` at each of them, so
        with two sensors at the same rate the ``sensor`` estimate is added about twice
        per frame period of each.
    process_horizon : str
        ``step``: ``P_S`` is the mean square of the single steps' residuals. ``memory``:
        the variance per step of the white noise that moves the state as far as the
        residuals do over the filter's memory, :func:`long_run_var` over ``H`` steps,
        ``H`` the fixed point of :func:`memory_horizons` (the steps a steady-state
        filter of each velocity component averages over, with that variance and the
        sensor's velocity noise :attr:`SensorNoise.velocity_noise_var`); the position
        components take the horizon of their axis' velocity. A target's accelerations
        are correlated over many steps, so a white ``P_S`` of single steps lets the
        filter believe its velocity for longer than it holds; and the ground truth's own
        white error, which single steps count twice, cancels over ``H`` steps.

    Returns
    -------
    Calibration

    Raises
    ------
    TrackfwError
        No recordings, a recording without ground truth, an inflation below 1, or a
        sensor whose target is never found.
    """
    if not recordings:
        raise TrackfwError("no recordings to calibrate on")
    if not (isinstance(inflation, int | float) and math.isfinite(inflation)
            and inflation >= 1.0):
        raise ConfigError(f"inflation: must be a number >= 1 (the paper tolerates more "
                          f"error than the estimates), got {inflation!r}")
    for rec in recordings:
        _require_ground_truth(rec)
    names = list(sensors) if sensors is not None else cartesian_sensors(recordings[0])
    if not names:
        raise TrackfwError(f"recording '{recordings[0].name}' has no sensor measuring "
                           f"{list(COMPONENTS)} to calibrate")
    if not (math.isfinite(max_lag_s) and max_lag_s > 0):
        raise ConfigError(f"max_lag_s: must be a number > 0, got {max_lag_s!r}")
    if error_objects not in ("target", "moving", "all"):
        raise ConfigError(f"error_objects: must be target, moving or all, got "
                          f"{error_objects!r}")
    if error_frame not in ("sensor", "line_of_sight"):
        raise ConfigError(f"error_frame: must be sensor or line_of_sight, got {error_frame!r}")
    if process_steps not in ("sensor", "fused"):
        raise ConfigError(f"process_steps: must be sensor or fused, got {process_steps!r}")
    if process_horizon not in ("step", "memory"):
        raise ConfigError(f"process_horizon: must be step or memory, got {process_horizon!r}")
    if not (math.isfinite(min_time_constant_periods) and min_time_constant_periods >= 1):
        raise ConfigError(f"min_time_constant_periods: must be a number >= 1, got "
                          f"{min_time_constant_periods!r}")
    if not (0.0 <= min_correlated_fraction <= 1.0):
        raise ConfigError(f"min_correlated_fraction: must be in [0, 1], got "
                          f"{min_correlated_fraction!r}")
    out: dict[str, SensorNoise] = {}
    for name in names:
        meas, proc, periods, series = [], [], [], []
        for rec in recordings:
            res = measurement_residuals(rec, name, config, target_id)
            meas.append(res[list(COMPONENTS)].to_numpy())
            if errors and error_objects != "target":
                parts = object_residuals(rec, name, static_speed_mps
                                         if error_objects == "moving" else 0.0)
            else:
                parts = [res]
            series += [line_of_sight_residuals(r) if error_frame == "line_of_sight" else r
                       for r in parts]
            fr = rec.frames[rec.frames["sensor"].astype(str) == name]
            t = np.sort(fr["t"].to_numpy(dtype=np.float64))
            if process_steps == "fused":
                t0, t1 = fused_steps(rec, name)
                proc.append(process_residuals(rec, t1, target_id, start_t=t0))
            else:
                proc.append(process_residuals(rec, t, target_id))
            if t.size > 1:
                periods.append(np.diff(t))
        m = np.concatenate(meas) if meas else np.zeros((0, 4))
        p = np.concatenate(proc) if proc else np.zeros((0, 4))
        if len(m) == 0:
            raise TrackfwError(f"sensor '{name}': the target is never found in its object "
                               f"lists (nearest non-static object within the gate), so its "
                               f"noise cannot be estimated")
        if len(p) == 0:
            raise TrackfwError(f"sensor '{name}': fewer than two frames with ground truth, "
                               f"so its process noise cannot be estimated")
        period = float(np.median(np.concatenate(periods)))
        fits = None
        if errors and not any(len(r) for r in series):
            raise TrackfwError(f"sensor '{name}': error_objects={error_objects}: no reported "
                               f"object has a ground truth (detections' truth_id in "
                               f"target_rtk{', moving' if error_objects == 'moving' else ''}), "
                               f"so its errors cannot be fitted; use error_objects=target")
        if errors:
            fits = tuple(fit_gauss_markov(
                [(r["t"].to_numpy(np.float64), r[c].to_numpy(np.float64)) for r in series],
                period, max_lag_s, min_correlated_fraction, min_time_constant_periods,
                min_increment_shape) for c in COMPONENTS)
        noise = SensorNoise(
            sensor=name, measurement_var=np.mean(m ** 2, axis=0),
            measurement_bias=np.mean(m, axis=0), process_var=np.mean(p ** 2, axis=0),
            period_s=period, n_measurement=len(m), n_process=len(p), errors=fits,
            error_frame=error_frame, equivalent_white=equivalent_white)
        if process_horizon == "memory":
            hx, hy = memory_horizons(proc, noise.velocity_noise_var)
            on_x, on_y = long_run_var(proc, hx), long_run_var(proc, hy)
            var = np.array([on_x[0], on_y[1], on_x[2], on_y[3]])
            noise = replace(noise, process_var=var, process_horizon_steps=(hx, hy, hx, hy))
        out[name] = noise
    return Calibration(sensors=out, inflation=float(inflation),
                       recordings=[(r.name, r.duration_s) for r in recordings],
                       process_steps=process_steps, process_horizon=process_horizon)


def write_tracker_config(calibration: Calibration, path: str | Path,
                         base: str = "paper") -> Path:
    """Write :meth:`Calibration.tracker_config` to ``path`` atomically
    (:func:`trackfw.atomic.write_atomic`); return the path."""
    from trackfw.atomic import write_atomic

    text = calibration.tracker_config(base)
    p = Path(path)
    write_atomic(p, lambda tmp: tmp.write_text(text, encoding="utf-8"))
    return p
