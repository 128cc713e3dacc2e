"""tracker=best's stages as they were before its re-entry changes (experiments/best/
RESULTS.md: a stationary mode, the gate's cap, a longer coast, the birth gate): what the experiments
measured on it pin (experiments/correlated's shipped tracker, experiments/bend_imm's
base), so that running them again answers the same question."""

from __future__ import annotations

import copy
from pathlib import Path
from typing import Any

import yaml

CONF = Path(__file__).resolve().parents[2] / "conf"


def earlier_stages() -> dict[str, Any]:
    """The stages that changed, as tracker-node entries: the IMM of CV and CT
    (conf/motion/imm_cv_ct.yaml, whole), no cap on the gate, ``max_coast_s`` 14.6, no
    birth gate."""
    return {"motion": yaml.safe_load((CONF / "motion" / "imm_cv_ct.yaml").read_text()),
            "gate": {"max_distance_m": None},
            "manager": {"max_coast_s": 14.6, "birth_gate_probability": None,
                        "birth_gate_max_m": None}}


def with_earlier_stages(node: dict[str, Any]) -> dict[str, Any]:
    """A copy of the tracker node ``node`` (tracker=best's) with :func:`earlier_stages`:
    the motion replaced, the gate's and the manager's fields set."""
    out = copy.deepcopy(node)
    for stage, values in earlier_stages().items():
        out[stage] = values if stage == "motion" else {**out[stage], **values}
    return out
