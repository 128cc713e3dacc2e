"""The paper's list update (section III (c))."""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from trackfw.fast import layout as kernels
from trackfw.fast.spec import KernelSpec, unchanged_verbs
from trackfw.management.base import FrameOutcome, TrackManager
from trackfw.tracks import CONFIRMED, TrackTable


class PaperManagement(TrackManager):
    """Keep associated tracks (Kalman-corrected), delete the others, start new ones.

    Every new track is confirmed at once: the paper relies on the sensors' own trackers
    to suppress spurious objects, and outputs every object of the fused list.
    """

    def manage(self, outcome: FrameOutcome) -> TrackTable:
        predicted, ti = outcome.predicted, outcome.association.track_index
        if predicted.mode_x is None:
            # one table built at once (the same as take, replace, then append_new below)
            K, B, t = ti.shape[0], outcome.x_birth.shape[0], outcome.t
            ones = np.ones(B, dtype=np.int64)
            return TrackTable(
                x=np.concatenate([outcome.x_updated, outcome.x_birth]),
                P=np.concatenate([outcome.P_updated, outcome.P_birth]),
                track_id=np.concatenate([
                    predicted.track_id[ti],
                    np.arange(predicted.next_id, predicted.next_id + B, dtype=np.int64)]),
                born_t=np.concatenate([predicted.born_t[ti], np.full(B, t)]),
                hits=np.concatenate([predicted.hits[ti] + 1, ones]),
                misses=np.zeros(K + B, dtype=np.int64),
                status=np.concatenate([predicted.status[ti],
                                       np.full(B, CONFIRMED, dtype=np.int8)]),
                history=np.concatenate([(predicted.history[ti] << 1) | 1, ones]),
                last_hit_t=np.full(K + B, t),
                mode_prob_birth=predicted.mode_prob_birth,
                next_id=predicted.next_id + B,
            )
        kept = predicted.take(ti)
        kept = replace(
            kept.with_state(outcome.x_updated, outcome.P_updated),
            hits=kept.hits + 1,
            misses=kept.misses * 0,
            history=(kept.history << 1) | 1,
            last_hit_t=np.full(kept.N, outcome.t),
        )
        return kept.append_new(outcome.x_birth, outcome.P_birth, outcome.t, status=CONFIRMED)

    def kernel(self) -> KernelSpec | None:
        if not unchanged_verbs(self, PaperManagement, ("manage",)):
            return None
        return KernelSpec(kernels.MANAGER_PAPER)
