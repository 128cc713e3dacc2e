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
:meth:`Calibration.tracker_config` is a tracker config (``defaults: [paper]`` plus the
``sensors`` block) that ``trackfw-run --config-dir=DIR tracker=NAME`` accepts.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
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
    "SensorNoise",
    "estimate_noise",
    "measurement_residuals",
    "process_residuals",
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
        Columns ``t, x, y, vx, vy`` (residuals, ``relative_rate`` velocities), one row per
        frame where the target was found.
    """
    _require_ground_truth(recording)
    pf = evaluate_sensors(recording, [sensor], config, target_id)
    pf = pf[pf["found"].to_numpy(dtype=bool)]
    out = pd.DataFrame({"t": pf["t"].to_numpy(dtype=np.float64)})
    for c in COMPONENTS:
        out[c] = pf[c].to_numpy(dtype=np.float64) - pf[f"gt_{c}"].to_numpy(dtype=np.float64)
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
                      target_id: int = 0) -> FloatArray:
    """Residuals of the constant-velocity prediction between successive frame times.

    For each pair ``(t0, t1)`` of successive times of ``frame_t``: the ground-truth state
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

    Returns
    -------
    ndarray, shape (P, 4)
        Residuals on ``x, y, vx, vy`` (m, m/s) for the pairs where both ground truths
        are known.
    """
    _require_ground_truth(recording)
    t = np.asarray(frame_t, dtype=np.float64).reshape(-1)
    if t.size < 2:
        return np.zeros((0, 4))
    s = _tracking_state(recording, t, target_id)
    dt = np.diff(t)
    speed, yaw = odometry_at(recording, t[1:])
    theta = np.asarray(yaw, np.float64).reshape(-1) * dt
    d = np.asarray(speed, np.float64).reshape(-1) * dt
    px = s[:-1, 0] + dt * s[:-1, 2] - d * np.cos(theta)
    py = s[:-1, 1] + dt * s[:-1, 3] - d * np.sin(theta)
    c, sn = np.cos(theta), np.sin(theta)   # R(-theta) = [[c, s], [-s, c]]
    pred = np.stack([c * px + sn * py, -sn * px + c * py,
                     c * s[:-1, 2] + sn * s[:-1, 3], -sn * s[:-1, 2] + c * s[:-1, 3]], axis=1)
    res = s[1:] - pred
    return res[np.all(np.isfinite(res), axis=1)]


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
        Mean square of the prediction residuals over the sensor's frame period.
    period_s : float
        Median frame period of the sensor, s.
    n_measurement, n_process : int
        Number of residuals behind each estimate.
    """

    sensor: str
    measurement_var: FloatArray
    measurement_bias: FloatArray
    process_var: FloatArray
    period_s: float
    n_measurement: int
    n_process: int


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
    """

    sensors: dict[str, SensorNoise]
    inflation: float
    recordings: list[tuple[str, float]] = field(default_factory=list)

    def noise_values(self) -> dict[str, dict[str, list[float]]]:
        """The inflated diagonals: ``{sensor: {"process_noise_var": [...],
        "measurement_noise_var": [...]}}``, rounded to four significant digits."""
        def r(v: FloatArray) -> list[float]:
            return [float(f"{float(x) * self.inflation:.4g}") for x in v]

        return {name: {"process_noise_var": r(n.process_var),
                       "measurement_noise_var": r(n.measurement_var)}
                for name, n in self.sensors.items()}

    def table(self) -> pd.DataFrame:
        """One row per sensor and component: raw and inflated values."""
        rows = []
        for name, n in self.sensors.items():
            for k, c in enumerate(COMPONENTS):
                rows.append({"sensor": name, "component": c,
                             "measurement_bias": n.measurement_bias[k],
                             "measurement_var_raw": n.measurement_var[k],
                             "process_var_raw": n.process_var[k],
                             "measurement_noise_var": n.measurement_var[k] * self.inflation,
                             "process_noise_var": n.process_var[k] * self.inflation})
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
            "# sensor's frame period, in the tracking frame (velocity over ground).",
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
                f"{n.n_process} pairs",
                f"    measurement_noise_var: {_fmt(v['measurement_noise_var'])}"
                f"  # raw {_fmt(n.measurement_var)}, bias {_fmt(n.measurement_bias)}, "
                f"{n.n_measurement} frames",
            ]
        return "\n".join(lines) + "\n"


def estimate_noise(recordings: Sequence[Recording], config: EvaluationConfig | None = None,
                   inflation: float = 1.5, sensors: Sequence[str] | None = None,
                   target_id: int = 0) -> Calibration:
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
    out: dict[str, SensorNoise] = {}
    for name in names:
        meas, proc, periods = [], [], []
        for rec in recordings:
            meas.append(measurement_residuals(rec, name, config, target_id)[list(COMPONENTS)]
                        .to_numpy())
            fr = rec.frames[rec.frames["sensor"].astype(str) == name]
            t = np.sort(fr["t"].to_numpy(dtype=np.float64))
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
        out[name] = SensorNoise(
            sensor=name, measurement_var=np.mean(m ** 2, axis=0),
            measurement_bias=np.mean(m, axis=0), process_var=np.mean(p ** 2, axis=0),
            period_s=float(np.median(np.concatenate(periods))), n_measurement=len(m),
            n_process=len(p))
    return Calibration(sensors=out, inflation=float(inflation),
                       recordings=[(r.name, r.duration_s) for r in recordings])


def write_tracker_config(calibration: Calibration, path: str | Path,
                         base: str = "paper") -> Path:
    """Write :meth:`Calibration.tracker_config` to ``path`` atomically
    (:func:`trackfw.atomic.write_atomic`); return the path."""
    from trackfw.atomic import write_atomic

    text = calibration.tracker_config(base)
    p = Path(path)
    write_atomic(p, lambda tmp: tmp.write_text(text, encoding="utf-8"))
    return p
