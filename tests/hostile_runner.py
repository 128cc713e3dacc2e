"""The client of tests/hostile/runner.py: run ``trackfw-run`` jobs in forked children
with resource limits (tests/test_hostile.py, tests/test_kill.py)."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path
from typing import Any

RUNNER = Path(__file__).resolve().parent / "hostile" / "runner.py"
CPU_S = 10
MEMORY = 2**30


class Runner:
    """The runner process (tests/hostile/runner.py), one per module."""

    def __init__(self) -> None:
        env = {**os.environ, "NUMBA_DISABLE_JIT": "1", "OPENBLAS_NUM_THREADS": "1",
               "MPLBACKEND": "Agg"}
        env.pop("HYDRA_FULL_ERROR", None)
        self.proc = subprocess.Popen([sys.executable, str(RUNNER)],
                                     stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True,
                                     env=env)
        assert self.proc.stdout is not None
        assert json.loads(self.proc.stdout.readline()) == {"ready": True}

    def run(self, argv: list[str], cwd: Path, interrupt: str | None = None,
            kill_after_s: float | None = None) -> dict[str, Any]:
        """One job: ``code, stdout, stderr, cpu_s, rss_growth_kb, wall_s``."""
        assert self.proc.stdin is not None and self.proc.stdout is not None
        job = {"argv": argv, "cwd": str(cwd), "cpu_s": CPU_S, "mem_bytes": MEMORY,
               "interrupt": interrupt, "kill_after_s": kill_after_s}
        self.proc.stdin.write(json.dumps(job) + "\n")
        self.proc.stdin.flush()
        return json.loads(self.proc.stdout.readline())  # type: ignore[no-any-return]

    def close(self) -> None:
        assert self.proc.stdin is not None
        self.proc.stdin.close()
        self.proc.wait(timeout=60)
