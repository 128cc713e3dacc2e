"""The Gaussian-mixture PHD filter (Vo & Ma 2006), with labelled components.

The state is the PHD (intensity) ``D(x) = sum_j w^(j) N(x; m^(j), P^(j))`` of the set
of objects: its integral over a region is the expected number of objects in it. Each
frame (Vo & Ma, "The Gaussian mixture probability hypothesis density filter", IEEE
Trans. Signal Processing 54(11), 2006, Tables I-III):

- prediction: ``w = p_S w``, each component by the motion model and the ego stage;
- update with the detections ``Z``: the missed copies ``(1 - p_D) w^(j)`` and, for each
  ``z`` and ``j``, ``w^(j)(z) = p_D w^(j) q^(j)(z) / (kappa + p_D sum_l w^(l) q^(l)(z))``
  with ``q^(j)(z) = N(z; eta^(j), S^(j))`` and the Kalman-updated mean and covariance;
- births (adaptive, :class:`~trackfw.rfs.base.RandomFiniteSetTracker`);
- pruning (``w < T`` dropped), merging (components within Mahalanobis distance ``U`` of
  the heaviest, on each component's own covariance, become one, moment matched), and the
  ``J_max`` heaviest kept (Table II);
- extraction: the components with ``w > 0.5`` (Table III, one estimate per component);
  with ``report_coast_s``, only those detected within that long (outside every sensor's
  coverage ``p_D`` is 0 and only ``p_S`` lowers ``w``: a component of weight 1 stays
  above 0.5 for 68 predictions).

Identities: each component carries a label (Panta, Clark & Vo 2009, "Data association
and track management for the Gaussian mixture probability hypothesis density filter",
IEEE Trans. AES 45(3)): a birth gets a new one, an updated or missed copy keeps its
parent's, a merged component takes the heaviest member's. The estimates are reported
as tracks with their label as the id; when two extracted components share a label,
the heavier one is reported.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace

import numpy as np
from numpy.typing import NDArray
from pydantic import Field

from trackfw import kalman
from trackfw.errors import ConfigError
from trackfw.frames import SensorFrame
from trackfw.kalman import Array
from trackfw.management.m_of_n import detected_within
from trackfw.motion import PredictedMeasurement
from trackfw.rfs.base import RandomFiniteSetTracker
from trackfw.tracker import TrackerState
from trackfw.tracks import CONFIRMED, TENTATIVE, TrackTable


@dataclass(frozen=True)
class PHDState(TrackerState):
    """The GM-PHD's state: ``tracks`` holds the extracted estimates (what is reported),
    ``mixture`` the components (a track table: means, covariances, labels as
    ``track_id``, hit counts) and ``w`` (J,) their weights."""

    mixture: TrackTable | None = None
    w: Array = field(default_factory=lambda: np.zeros(0))


def gaussian_log_likelihood(y: Array, S: Array) -> Array:
    """``log N(y; 0, S)`` of innovations ``y`` (J, M, m) with covariances ``S`` (J, m, m);
    (J, M)."""
    L = np.asarray(np.linalg.cholesky(S), np.float64)
    m = S.shape[-1]
    half_log_det = np.log(np.diagonal(L, axis1=-2, axis2=-1)).sum(axis=-1)      # (J,)
    d2 = kalman.whitened_sq(y, L[:, None])
    return np.asarray(-0.5 * d2 - half_log_det[:, None] - 0.5 * m * np.log(2.0 * np.pi))


@dataclass(frozen=True)
class PHDUpdate:
    """The updated components of one frame (Vo & Ma 2006, Table I, step 4).

    ``parent`` (J (1 + M),) is the predicted component each comes from and ``det`` the
    detection (-1: the missed copy); the first ``J`` rows are the missed copies, then
    detection by detection (``J`` rows each). ``explained`` (M,) is
    ``sum_j w^(j)(z)``: the share of each detection the intensity accounts for (the rest
    is clutter or a new object).
    """

    w: Array
    m: Array
    P: Array
    parent: NDArray[np.intp]
    det: NDArray[np.intp]
    explained: Array


def phd_update(w: Array, m: Array, P: Array, z: Array, pred: PredictedMeasurement,
               p_D: Array, kappa: float) -> PHDUpdate:
    """The GM-PHD update of the components ``w (J,), m (J, n), P (J, n, n)`` with the
    detections ``z (M, m)``.

    ``pred`` is the sensor's prediction of the components (``eta = z_pred``,
    ``S = Pzz + R``, the cross-covariance for the gain ``K = Pxz S^-1``), ``p_D`` (J,)
    their detection probabilities and ``kappa`` the clutter intensity (per unit
    measurement volume, uniform).
    """
    J, M = m.shape[0], z.shape[0]
    S = pred.Pzz + pred.R
    y = kalman.wrap_angles(z[None, :, :] - pred.z_pred[:, None, :], pred.angular)  # (J, M, m)
    q = np.exp(gaussian_log_likelihood(y, S)) if J else np.zeros((0, M))
    num = (p_D * w)[:, None] * q                                                   # (J, M)
    w_z = num / (kappa + num.sum(axis=0))[None, :]
    K = np.linalg.solve(S, pred.Pxz.swapaxes(-1, -2)).swapaxes(-1, -2)           # (J, n, m)
    m_z = m[:, None, :] + np.einsum("jnk,jdk->jdn", K, y)                         # (J, M, n)
    _, P_z = kalman.gain_update(m, P, np.zeros((J, S.shape[-1])), pred.Pzz, pred.Pxz,
                                pred.R, pred.H)
    parent = np.concatenate([np.arange(J), np.tile(np.arange(J), M)]).astype(np.intp)
    det = np.concatenate([np.full(J, -1), np.repeat(np.arange(M), J)]).astype(np.intp)
    return PHDUpdate(
        w=np.concatenate([(1.0 - p_D) * w, w_z.T.ravel()]),
        m=np.concatenate([m, m_z.swapaxes(0, 1).reshape(J * M, m.shape[1])]),
        P=np.concatenate([P, np.tile(P_z, (M, 1, 1))]),
        parent=parent, det=det, explained=w_z.sum(axis=0))


def prune_and_merge(w: Array, m: Array, P: Array, T: float, U: float,
                    J_max: int) -> tuple[Array, Array, Array, NDArray[np.intp]]:
    """Pruning and merging of a Gaussian mixture (Vo & Ma 2006, Table II).

    The components with ``w > T`` are kept; then, heaviest first, the heaviest remaining
    component ``j`` and every remaining ``i`` with
    ``(m_i - m_j)^T P_i^-1 (m_i - m_j) <= U`` become one component: ``w = sum w_i``,
    ``m = sum w_i m_i / w``, ``P = sum w_i (P_i + (m - m_i)(m - m_i)^T) / w``. Of the
    merged components the ``J_max`` heaviest are kept (weights not renormalised).

    Returns
    -------
    w, m, P : (J', ), (J', n), (J', n, n)
        The reduced mixture, heaviest first.
    lead : (J',) intp
        The index (into the input) of each merged component's heaviest member.
    """
    I = np.flatnonzero(w > T)
    I = I[np.argsort(-w[I], kind="stable")]
    if I.size == 0:
        n = m.shape[1]
        return np.zeros(0), np.zeros((0, n)), np.zeros((0, n, n)), np.zeros(0, np.intp)
    wi, mi, Pi = w[I], m[I], P[I]
    L = np.asarray(np.linalg.cholesky(Pi), np.float64)
    left = np.ones(I.size, dtype=bool)
    out_w, out_m, out_P, lead = [], [], [], []
    while left.any():
        j = int(np.flatnonzero(left)[0])                 # sorted: the heaviest remaining
        cand = np.flatnonzero(left)
        d2 = kalman.whitened_sq(mi[cand] - mi[j], L[cand])
        group = cand[d2 <= U]
        wg = wi[group]
        w_sum = float(wg.sum())
        m_bar = (wg[:, None] * mi[group]).sum(axis=0) / w_sum
        dm = m_bar - mi[group]
        P_bar = (wg[:, None, None] * (Pi[group] + dm[:, :, None] * dm[:, None, :])).sum(
            axis=0) / w_sum
        out_w.append(w_sum)
        out_m.append(m_bar)
        out_P.append(kalman.symmetrize(P_bar))
        lead.append(I[j])
        left[group] = False
    W = np.array(out_w)
    keep = np.argsort(-W, kind="stable")[:J_max]
    return (W[keep], np.array(out_m)[keep], np.array(out_P)[keep],
            np.array(lead, dtype=np.intp)[keep])


class GaussianMixturePHD(RandomFiniteSetTracker):
    """The Gaussian-mixture PHD filter (Vo & Ma 2006) as a tracker (``tracker=gmphd``).

    Parameters (besides :class:`~trackfw.rfs.base.RandomFiniteSetTracker`'s ``p_D``,
    ``p_S``, ``kappa`` and birth weight): ``prune_threshold`` ``T``, ``merge_threshold``
    ``U`` (squared Mahalanobis distance), ``max_components`` ``J_max`` and
    ``extraction_threshold`` (0.5 in Vo & Ma's Table III), and ``report_coast_s``: an
    estimate only within this long of its component's last detection (None: whenever
    its weight is above the threshold). See :mod:`trackfw.rfs.gmphd` and docs/rfs.md.

    The PHD carries no track identities; the labels of Panta, Clark & Vo (2009) give
    them (one label per birth, inherited by updates, the heaviest member's after a
    merge). Every sensor's frames update the same intensity in turn (the iterated
    corrector for several sensors, which depends on their order).
    """

    prune_threshold: float = Field(default=1.0e-5, gt=0.0, lt=1.0)
    merge_threshold: float = Field(default=4.0, ge=0.0)
    max_components: int = Field(default=1000, ge=1)
    extraction_threshold: float = Field(default=0.5, gt=0.0)
    report_coast_s: float | None = Field(default=None, gt=0.0)

    def initial_state(self) -> PHDState:
        empty = self.motion.initial_tracks()
        return PHDState(tracks=empty, mixture=empty, w=np.zeros(0))

    def update(self, state: TrackerState, frame: SensorFrame) -> PHDState:
        """One GM-PHD cycle: prediction to ``frame.t``, update with its detections,
        births, pruning and merging, extraction."""
        if not isinstance(state, PHDState) or state.mixture is None:
            raise ConfigError(f"{type(self).__name__}.update needs the state its "
                              f"initial_state() returns, got {type(state).__name__}")
        sensor, dt = self._frame_dt(state, frame)
        mix, w = state.mixture, state.w * self.survival_probability
        if mix.N:
            mix = self._predict(mix, sensor, frame, dt)
        T, c = self.sensor_map(frame.speed_mps, frame.yaw_rate_rps)
        pred = self._measurement(sensor, T, c, frame.measures, mix.x, mix.P)
        up = phd_update(w, mix.x, mix.P, frame.z, pred, self.p_D(mix.x, frame),
                        self.frame_clutter_density(frame))
        detected = up.det >= 0
        grown = mix.take(up.parent)
        grown = replace(grown.with_state(up.m, up.P),
                        hits=grown.hits + detected,
                        misses=np.where(detected, 0, grown.misses + 1),
                        history=(grown.history << 1) | detected,
                        last_hit_t=np.where(detected, frame.t, grown.last_hit_t))
        x_b, P_b = self._births(sensor, frame.z, frame)
        w_b = self.birth_weight * np.clip(1.0 - up.explained, 0.0, 1.0)
        grown = grown.append_new(x_b, P_b, frame.t, status=TENTATIVE)
        w_all = np.concatenate([up.w, w_b])
        w_new, m_new, P_new, lead = prune_and_merge(
            w_all, grown.x, grown.P, self.prune_threshold, self.merge_threshold,
            self.max_components)
        mix = grown.take(lead).with_state(m_new, P_new)
        return PHDState(tracks=self.extract(mix, w_new, frame.t), t=frame.t, mixture=mix,
                        w=w_new)

    def extract(self, mixture: TrackTable, w: Array, t: float) -> TrackTable:
        """The estimates at ``t``: the components with ``w > extraction_threshold`` (and,
        with ``report_coast_s``, detected within it), one per label (the heaviest;
        ``mixture`` is heaviest first), reported as confirmed tracks."""
        pick = np.flatnonzero((w > self.extraction_threshold)
                              & detected_within(mixture.last_hit_t, t, self.report_coast_s))
        _, first = np.unique(mixture.track_id[pick], return_index=True)
        pick = np.sort(pick[first])
        out = mixture.take(pick)
        return replace(out, status=np.full(out.N, CONFIRMED, dtype=np.int8))
