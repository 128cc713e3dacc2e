"""M-of-N confirmation with coasting."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
from pydantic import Field, model_validator

from trackfw.fast import layout as kernels
from trackfw.fast.spec import KernelSpec, unchanged_verbs
from trackfw.gating.chi2 import chi2_threshold
from trackfw.management.base import FrameOutcome, TrackManager
from trackfw.tracks import COASTING, CONFIRMED, TENTATIVE, TrackTable

_BYTE_POPCOUNT = np.array([bin(i).count("1") for i in range(256)], dtype=np.int64)
HISTORY_BITS = 52     # exact in float64, for the bit length below


def _popcount(v: np.ndarray) -> np.ndarray:
    """Number of set bits of non-negative int64 values (a byte lookup table)."""
    b = np.ascontiguousarray(v.astype(np.int64)).view(np.uint8).reshape(-1, 8)
    return _BYTE_POPCOUNT[b].sum(axis=1).reshape(v.shape)


def _bit_length(v: np.ndarray) -> np.ndarray:
    """Bit length of non-negative values below 2**52 (0 for 0)."""
    return np.frexp(v.astype(np.float64))[1].astype(np.int64)


class MOfNManagement(TrackManager):
    """Tentative tracks confirmed after ``confirm_hits`` hits in ``confirm_window`` frames
    (the birth counts as the first, so ``confirm_hits=1`` confirms at birth); confirmed
    tracks coast through misses.

    A frame counts for a track only when the track lies inside the reporting sensor's
    field of view and range (a radar that cannot see a track is no evidence against
    it). A confirmed track that misses becomes ``COASTING`` (predicted, not corrected)
    and is deleted after ``max_misses`` consecutive misses or ``max_coast_s`` seconds
    without a hit, whichever comes first. A tentative track is deleted as soon as it
    can no longer reach ``confirm_hits`` within its window, or ``max_coast_s`` after its
    last hit (outside every sensor's coverage its frames are never counted). A frame
    with no detection at all counts as a miss for no track: a blacked-out sensor reports
    empty frames. Track ids are stable.

    A confirmed or coasting track is output (:meth:`reported`) while its last hit is at
    most ``report_coast_s`` old; after that it is still kept, and can be hit again, until
    ``max_misses`` or ``max_coast_s`` deletes it (a track outside every sensor's coverage
    counts no miss and stays ``CONFIRMED``). With a long ``max_coast_s`` this keeps
    the identity of an object that leaves every sensor's coverage for a while (outside
    it no frame counts a miss) without outputting a prediction nobody checks.

    Every detection that no track took starts a track, unless ``birth_gate_probability``
    is set: then one that lies inside the position gate of a kept track starts none
    (:func:`birth_gated`). A track whose full gate missed one detection of its object
    (a jump of the sensor's velocity, a track in the wrong mode of an IMM) would
    otherwise get a second track on the same object, which then takes its detections:
    a duplicate, and an identity switch when the first one stops being output.
    """

    confirm_hits: int = Field(default=3, ge=1, le=HISTORY_BITS)
    confirm_window: int = Field(default=5, ge=1, le=HISTORY_BITS)
    max_misses: int = Field(default=5, ge=1)
    max_coast_s: float = Field(default=1.0, gt=0)
    report_coast_s: float | None = Field(
        default=None, gt=0,
        description="output a coasting track only while its last hit is at most this old, "
                    "s; None: output every coasting track")
    min_hit_probability: float = Field(
        default=0.0, ge=0.0, le=1.0,
        description="soft association (PDA, JPDA): an updated track counts a hit only when "
                    "its probability of being detected, 1 - miss_weight, reaches this; "
                    "below it the track keeps its correction and counts a miss")
    birth_gate_probability: float | None = Field(
        default=None, gt=0, lt=1,
        description="a detection that no track took starts no track when it lies inside "
                    "this chi-square gate (2 dof: the ego-plane position, covariance the "
                    "track's plus the birth's) of a kept track; None: every one starts one")
    birth_gate_max_m: float | None = Field(
        default=None, gt=0,
        description="with birth_gate_probability: only tracks at most this far (m) from "
                    "the detection keep it from starting a track (a long-coasting track's "
                    "wide covariance would otherwise keep every detection near it from "
                    "starting one); None: no cap")

    @model_validator(mode="after")
    def _check(self) -> MOfNManagement:
        if self.confirm_hits > self.confirm_window:
            raise ValueError(f"confirm_hits ({self.confirm_hits}) must not exceed "
                             f"confirm_window ({self.confirm_window})")
        if self.birth_gate_max_m is not None and self.birth_gate_probability is None:
            raise ValueError(f"birth_gate_max_m ({self.birth_gate_max_m}) needs "
                             "birth_gate_probability")
        if self.report_coast_s is not None and self.report_coast_s > self.max_coast_s:
            raise ValueError(f"report_coast_s ({self.report_coast_s}) must not exceed "
                             f"max_coast_s ({self.max_coast_s})")
        return self

    def reported(self, tracks: TrackTable, t: float | np.ndarray) -> np.ndarray:
        out = tracks.status != TENTATIVE
        if self.report_coast_s is not None:
            out &= t - tracks.last_hit_t <= self.report_coast_s
        return out

    def manage(self, outcome: FrameOutcome) -> TrackTable:
        tracks = outcome.predicted
        N = tracks.N
        hit = np.zeros(N, dtype=bool)
        ti = outcome.association.track_index
        hit[ti] = outcome.association.detected(self.min_hit_probability)
        # a miss counts only inside the sensor's coverage, and not in an empty frame
        counted = hit if outcome.n_detections == 0 else hit | outcome.coverage()
        x, P = tracks.x.copy(), tracks.P.copy()
        x[ti], P[ti] = outcome.x_updated, outcome.P_updated
        history = np.where(counted, (tracks.history << 1) | hit.astype(np.int64), tracks.history)
        history &= np.int64((1 << HISTORY_BITS) - 1)
        misses = np.where(hit, 0, tracks.misses + counted.astype(np.int64))
        last_hit_t = np.where(hit, outcome.t, tracks.last_hit_t)
        window = np.int64((1 << self.confirm_window) - 1)
        recent_hits = _popcount(history & window)
        status = tracks.status.copy()
        tentative = status == TENTATIVE
        status[tentative & (recent_hits >= self.confirm_hits)] = CONFIRMED
        status[(status != TENTATIVE) & hit] = CONFIRMED
        status[(status == CONFIRMED) & ~hit & counted] = COASTING
        # frames seen since birth, capped by the window: how many more chances remain
        seen = np.minimum(_bit_length(history), self.confirm_window)
        can_still_confirm = recent_hits + (self.confirm_window - seen) >= self.confirm_hits
        keep = np.where(
            status == TENTATIVE,
            can_still_confirm & (outcome.t - last_hit_t <= self.max_coast_s),
            (misses < self.max_misses) & (outcome.t - last_hit_t <= self.max_coast_s))
        new = replace(tracks, x=x, P=P, hits=tracks.hits + hit, misses=misses, status=status,
                      history=history, last_hit_t=last_hit_t).take(keep)
        # a birth is the track's first hit: with confirm_hits=1 it is confirmed already
        born = CONFIRMED if self.confirm_hits == 1 else TENTATIVE
        x_birth, P_birth = outcome.x_birth, outcome.P_birth
        if self.birth_gate_probability is not None and new.N and len(x_birth):
            free = ~birth_gated(x_birth, P_birth, new.x, new.P,
                                chi2_threshold(self.birth_gate_probability, 2),
                                self.birth_gate_max_m)
            x_birth, P_birth = x_birth[free], P_birth[free]
        return new.append_new(x_birth, P_birth, outcome.t, status=born)

    def kernel(self) -> KernelSpec | None:
        """``confirm_hits, confirm_window, max_misses``, ``max_coast_s`` and the birth
        gate's threshold (0: none) and cap (0: none) (with a hard association every
        updated track counts a hit, so ``min_hit_probability`` has no part in the
        compiled cycle)."""
        if not unchanged_verbs(self, MOfNManagement, ("manage",)):
            return None
        gamma = (0.0 if self.birth_gate_probability is None
                 else chi2_threshold(self.birth_gate_probability, 2))
        return KernelSpec(kernels.MANAGER_M_OF_N,
                          ints=(self.confirm_hits, self.confirm_window, self.max_misses),
                          floats=(self.max_coast_s, gamma, self.birth_gate_max_m or 0.0))


def birth_gated(x_birth: np.ndarray, P_birth: np.ndarray, x: np.ndarray, P: np.ndarray,
                gamma: float, max_m: float | None) -> np.ndarray:
    """(B,) whether each birth ``x_birth[b]`` lies inside the position gate of some track:
    ``e^T (P_b + P_i)^-1 e <= gamma`` on the ego-plane position ``e = p_b - p_i`` (state
    rows 0 and 1), and ``|e| <= max_m`` when given. The 2 x 2 inverse in closed form, as
    the compiled cycle computes it."""
    e = x_birth[:, None, :2] - x[None, :, :2]
    S = P_birth[:, None, :2, :2] + P[None, :, :2, :2]
    a, b, c = S[..., 0, 0], S[..., 0, 1], S[..., 1, 1]
    d2 = (c * e[..., 0] ** 2 - 2.0 * b * e[..., 0] * e[..., 1] + a * e[..., 1] ** 2) / (
        a * c - b * b)
    near = d2 <= gamma
    if max_m is not None:
        near &= (e ** 2).sum(axis=2) <= max_m * max_m
    return np.asarray(near.any(axis=1))
