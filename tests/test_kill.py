"""A run killed at random points never leaves a directory that ``skip_done`` accepts
unless every output is the complete run's (issue 16; docs/reliability.md).

One run directory, 20 trials: each runs ``trackfw-run`` on a small recording with one
of two configs (alternating, so the directory often holds a complete run of the other
config, or the remains of a killed one) and kills it with SIGKILL at a random point
(seeded) between the start and a little after the time a full run takes. After each
kill, for each config: if ``trackfw.manifest.verify`` (what ``skip_done`` asks) accepts
the directory for that config and input, then every deterministic output must equal,
byte for byte, the output of that config's complete reference run. At the end the
same command with ``skip_done=true`` finishes the job.
"""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import numpy as np
import pytest
from hostile_runner import Runner
from recording_factory import make_recording

from trackfw.manifest import MANIFEST, verify
from trackfw.recording import write_recording

TRIALS = 20
CONFIGS = ([], ["evaluation.gate_m=3.5", "evaluation.mot.max_distance_m=1.5"])
#: outputs whose bytes do not depend on the wall clock (runtime.csv holds tracking_s)
DETERMINISTIC = ("metrics.csv", "availability.csv", "mot_metrics.csv", "consistency.csv",
                 "tracks.parquet", "ground_truth.parquet", "gospa.parquet", "config.yaml")


@pytest.fixture(scope="module")
def runner() -> Runner:
    r = Runner()
    yield r  # type: ignore[misc]
    r.close()


def _argv(data: Path, out: Path, overrides: list[str]) -> list[str]:
    return [f"data.path={data}", f"hydra.run.dir={out}", "figures=false", *overrides]


def _accepted_as(out: Path, ref: Path) -> bool:
    """Whether ``skip_done`` would accept ``out`` for the config and input of ``ref``."""
    if not verify(out):
        return False
    doc, want = (json.loads((d / MANIFEST).read_text()) for d in (out, ref))
    return (doc["config_sha256"], doc["input_sha256"]) == \
        (want["config_sha256"], want["input_sha256"])


def test_a_killed_run_is_never_taken_for_a_complete_one(tmp_path: Path,
                                                        runner: Runner) -> None:
    data = tmp_path / "drive"
    write_recording(make_recording(duration_s=1.0, noise_std_m=0.1, seed=3), data, "csv")
    refs, full_s = [], 0.0
    for k, overrides in enumerate(CONFIGS):
        ref = tmp_path / f"ref{k}"
        res = runner.run(_argv(data, ref, overrides), tmp_path)
        assert res["code"] == 0, res["stderr"]
        refs.append(ref)
        full_s = max(full_s, res["wall_s"])
    out = tmp_path / "out"
    rng = np.random.default_rng(16)
    outcomes = {"killed": 0, "finished": 0, "accepted": 0}
    for trial in range(TRIALS):
        k = trial % 2
        at = float(rng.uniform(0.0, 1.1 * full_s))
        res = runner.run(_argv(data, out, CONFIGS[k]), tmp_path, kill_after_s=at)
        outcomes["killed" if res["code"] == -9 else "finished"] += 1
        assert res["code"] in (0, -9), res["stderr"]
        for ref in refs:
            if _accepted_as(out, ref):
                outcomes["accepted"] += 1
                for name in DETERMINISTIC:
                    assert (out / name).read_bytes() == (ref / name).read_bytes(), \
                        (trial, at, name)
    assert outcomes["killed"] >= TRIALS // 2, outcomes
    res = runner.run(_argv(data, out, CONFIGS[0]), tmp_path)
    assert res["code"] == 0 and _accepted_as(out, refs[0]), res["stdout"]
    res = runner.run(_argv(data, out, CONFIGS[0]), tmp_path)
    assert "already done" in res["stdout"]
    shutil.rmtree(out)
