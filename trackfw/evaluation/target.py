"""Which target of a multi-target recording the paper's single-target tables score."""

from __future__ import annotations

from collections.abc import Mapping

import pandas as pd

from trackfw.errors import RecordingError
from trackfw.recording.model import Recording

__all__ = ["evaluation_target"]


def evaluation_target(recording: Recording) -> int:
    """The ``target_id`` scored by the paper's tables (MSE, availability, figures).

    ``recording.yaml: evaluation: target_id`` when given, else the lowest id of
    ``target_rtk`` (0 when the table has no ``target_id`` column). The simulator writes
    ``evaluation: {target_id: 0}``, the followed car.

    Raises
    ------
    RecordingError
        If the recording has no ``target_rtk`` rows, or ``evaluation.target_id`` is not an
        integer of ``target_rtk.target_id``.
    """
    where = str(recording.path / "recording.yaml") if recording.path else "recording.yaml"
    tr = recording.target_rtk
    if tr is None or len(tr) == 0:
        raise RecordingError(where, "no target_rtk rows: nothing to evaluate against")
    ids = (sorted(int(i) for i in pd.unique(tr["target_id"])) if "target_id" in tr.columns
           else [0])
    node = recording.extra_metadata.get("evaluation")
    if node is None:
        return ids[0]
    if not isinstance(node, Mapping) or set(node) - {"target_id"}:
        raise RecordingError(where, f"evaluation: expected a mapping with the key target_id, "
                                    f"got {node!r}")
    value = node.get("target_id", ids[0])
    if isinstance(value, bool) or not isinstance(value, int) or int(value) not in ids:
        shown = ids if len(ids) <= 10 else [*ids[:10], "..."]
        raise RecordingError(where, f"evaluation.target_id: {value!r} is not a target_rtk "
                                    f"target_id (ids: {shown})")
    return int(value)
