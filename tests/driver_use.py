"""Which tests reach which family of compiled drivers: runs the suite with
``TRACKFW_DRIVER_LOG`` (trackfw/fast/path.py) and writes tests/driver_use.txt, by which
tests/conftest.py orders the suite (the tests that need no compiled driver first, then
those that need only the reference combination's, then those that need ``run_cycle`` or
``run_frames``, whose compilation is the longest).

Run from the repository, after a change of which tests use which tracker::

    python tests/driver_use.py            # the whole suite under -n auto, some 4 minutes

Extra arguments go to pytest. A test missing from the file only runs sooner (and waits
for the compilation it needs); one listed needlessly only later: an out-of-date file
costs time, not correctness. The file lists test functions (parametrisations merged),
one per line: ``reference`` or ``general``, a tab, the test's id.
"""

from __future__ import annotations

import os
import subprocess
import sys
import tempfile
from collections import defaultdict
from pathlib import Path

HERE = Path(__file__).resolve().parent
OUT = HERE / "driver_use.txt"
GENERAL = frozenset({"run_cycle", "run_frames"})
REFERENCE = frozenset({"run_reference_cycle", "run_reference_frames"})


def function_id(test: str) -> str:
    """``tests/test_x.py::test_y`` of a test id or a ``PYTEST_CURRENT_TEST`` value
    (``tests/test_x.py::test_y[param] (call)``)."""
    return test.split(" ")[0].split("[")[0]


def families(log_lines: list[str]) -> dict[str, str]:
    """Test function -> ``"general"`` or ``"reference"``, from the driver log's lines
    (``test<TAB>driver``; lines of no test, the suite's compiling subprocesses, are
    left out)."""
    drivers: dict[str, set[str]] = defaultdict(set)
    for line in log_lines:
        test, _, driver = line.rstrip("\n").rpartition("\t")
        if test and test != "-":
            drivers[function_id(test)].add(driver)
    return {test: "general" if used & GENERAL else "reference"
            for test, used in drivers.items() if used & (GENERAL | REFERENCE)}


def main(argv: list[str]) -> int:
    with tempfile.TemporaryDirectory() as tmp:
        log = Path(tmp) / "drivers.log"
        env = dict(os.environ, TRACKFW_DRIVER_LOG=str(log))
        cmd = [sys.executable, "-m", "pytest", "-n", "auto", "--maxprocesses", "4", "-q",
               "-p", "no:cacheprovider", *argv]
        rc = subprocess.call(cmd, cwd=HERE.parent, env=env)
        if rc != 0:
            print(f"driver_use: pytest exited with {rc}; {OUT} not written", file=sys.stderr)
            return rc
        found = families(log.read_text().splitlines() if log.exists() else [])
    lines = [f"{family}\t{test}" for test, family in sorted(found.items())]
    OUT.write_text("# written by python tests/driver_use.py: the test functions that reach "
                   "a compiled driver, by family\n" + "\n".join(lines) + "\n")
    print(f"driver_use: {len(lines)} test functions ({sum(f == 'general' for f in found.values())}"
          f" general) written to {OUT}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
