"""Random processes of the sensor error models: slow wander, bursts of misses.

Both run per object over a whole run, so a sensor's temporal errors do not depend on
how the run is computed.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = ["burst_dropouts", "slow_noise"]

FloatArray = NDArray[np.float64]
BoolArray = NDArray[np.bool_]

_RFF_TERMS = 12


def slow_noise(ids: ArrayLike, t: ArrayLike, time_s: float, n: int,
               rng: np.random.Generator) -> FloatArray:
    """``n`` independent slowly varying unit processes per object, sampled at ``t``.

    Each object (``ids``) gets its own smooth stationary signal per component: a sum of
    twelve random cosines (random Fourier features of the squared-exponential kernel
    ``exp(-dt^2 / (2 time_s^2))``): ``g(t) = sqrt(2/12) sum_k cos(w_k t + phi_k)``,
    ``w_k ~ N(0, 1 / time_s^2)``, ``phi_k ~ U(0, 2 pi)``. Its time average is 0 and its
    mean square is 1; its correlation falls to ``exp(-1/2)`` at a lag of ``time_s``.

    Parameters
    ----------
    ids : array_like of int, shape (N,)
        Object of each sample (any integers).
    t : array_like, shape (N,)
        Sample times, s.
    time_s : float
        Correlation time, s (> 0).
    n : int
        Number of independent components.
    rng : numpy.random.Generator
        Source of the frequencies and phases (``2 * n * 12`` draws per distinct id).

    Returns
    -------
    ndarray, shape (n, N)
    """
    ids_a = np.asarray(ids).reshape(-1)
    t_a = np.asarray(t, dtype=np.float64).reshape(-1)
    uniq, inv = np.unique(ids_a, return_inverse=True)
    omega = rng.standard_normal((n, uniq.size, _RFF_TERMS)) / time_s
    phase = rng.uniform(0.0, 2.0 * np.pi, (n, uniq.size, _RFF_TERMS))
    out = np.zeros((n, t_a.size))
    for k in range(_RFF_TERMS):
        out += np.cos(omega[:, inv, k] * t_a + phase[:, inv, k])
    return np.asarray(out * np.sqrt(2.0 / _RFF_TERMS), dtype=np.float64)


def burst_dropouts(ids: ArrayLike, t: ArrayLike, fraction: float, mean_s: float,
                   rng: np.random.Generator) -> BoolArray:
    """Whether each sample falls in a dropout of its object (a burst of misses).

    Per object, a two-state continuous-time Markov process alternates *good* periods
    and *dropouts* with exponential durations: mean ``mean_s`` for a dropout and
    ``mean_s (1 - fraction) / fraction`` for a good period, so that a fraction
    ``fraction`` of the time is in dropouts. The process starts in its stationary
    distribution at the first sample time.

    Parameters
    ----------
    ids : array_like of int, shape (N,)
        Object of each sample.
    t : array_like, shape (N,)
        Sample times, s.
    fraction : float
        Long-run fraction of time in dropouts, in [0, 1).
    mean_s : float
        Mean duration of a dropout, s (> 0).
    rng : numpy.random.Generator
        Source of the durations.

    Returns
    -------
    ndarray of bool, shape (N,)
    """
    ids_a = np.asarray(ids).reshape(-1)
    t_a = np.asarray(t, dtype=np.float64).reshape(-1)
    if fraction <= 0.0 or t_a.size == 0:
        return np.zeros(t_a.size, dtype=bool)
    uniq, inv = np.unique(ids_a, return_inverse=True)
    t0, span = float(t_a.min()), float(t_a.max() - t_a.min())
    mean_good = mean_s * (1.0 - fraction) / fraction
    start_bad = rng.random(uniq.size) < fraction
    n_cyc = int(np.ceil(2.0 * span / (mean_s + mean_good))) + 8
    # durations of the alternating states, starting with the initial state
    means = np.where((np.arange(2 * n_cyc)[None, :] % 2 == 0) == start_bad[:, None],
                     mean_s, mean_good)
    ends = np.cumsum(rng.exponential(1.0, (uniq.size, 2 * n_cyc)) * means, axis=1)
    while np.any(ends[:, -1] <= span):  # rare: extend until every object is covered
        more = np.cumsum(rng.exponential(1.0, (uniq.size, 2 * n_cyc)) * means, axis=1)
        ends = np.concatenate([ends, ends[:, -1:] + more], axis=1)
        means = np.concatenate([means, means], axis=1)
    width = float(ends[:, -1].max()) + 1.0
    flat = (ends + width * np.arange(uniq.size)[:, None]).ravel()
    pos = np.searchsorted(flat, (t_a - t0) + width * inv, side="right")
    passed = pos - inv * ends.shape[1]
    return np.asarray(start_bad[inv] ^ (passed % 2 == 1), dtype=bool)
