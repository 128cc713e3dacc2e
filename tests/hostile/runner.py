"""Run ``trackfw-run`` jobs in child processes with resource limits (tests/test_hostile.py).

    python tests/hostile/runner.py      # reads one JSON job per line on stdin

The runner imports trackfw once, then forks one child per job: the child sets its
limits (``RLIMIT_CPU``: CPU seconds; ``RLIMIT_AS``: its address space at the fork plus
the memory budget, so an allocation beyond the budget fails), sends its stdout and
stderr to files, changes to the job's directory and calls
``trackfw.cli.run.main(argv)``. The runner answers each job with one JSON line: the
exit status (or the signal that ended the child), its output, its CPU time and how far
its resident memory grew past what it inherited. A job may name a function
(``interrupt``) on whose first call the child sends itself SIGINT, as Ctrl-C would, or
a delay (``kill_after_s``) after which the runner kills it with SIGKILL.
Set ``NUMBA_DISABLE_JIT=1`` for it (the jobs test the input handling, not the kernels,
and a child must not spend its budget compiling them).
"""

from __future__ import annotations

import importlib
import json
import os
import resource
import signal
import sys
import tempfile
import time
import traceback
from pathlib import Path
from typing import Any


def _status_kb(field: str) -> int:
    for line in Path("/proc/self/status").read_text().splitlines():
        if line.startswith(field + ":"):
            return int(line.split()[1])
    return 0


def _arm_interrupt(target: str) -> None:
    module_name, _, attr = target.rpartition(".")
    module = importlib.import_module(module_name)
    original = getattr(module, attr)

    def interrupted(*args: Any, **kwargs: Any) -> Any:
        os.kill(os.getpid(), signal.SIGINT)
        time.sleep(0.5)           # the KeyboardInterrupt is raised here
        return original(*args, **kwargs)

    setattr(module, attr, interrupted)


def _child(job: dict[str, Any], out_path: str, err_path: str) -> None:
    code = 1
    try:
        budget = int(job["mem_bytes"])
        vm = _status_kb("VmSize") * 1024
        resource.setrlimit(resource.RLIMIT_AS, (vm + budget, vm + budget))
        cpu = int(job["cpu_s"])
        resource.setrlimit(resource.RLIMIT_CPU, (cpu, cpu + 2))
        out_fd = os.open(out_path, os.O_WRONLY | os.O_CREAT | os.O_TRUNC)
        err_fd = os.open(err_path, os.O_WRONLY | os.O_CREAT | os.O_TRUNC)
        os.dup2(out_fd, 1)
        os.dup2(err_fd, 2)
        sys.stdout = open(1, "w", closefd=False)   # noqa: SIM115
        sys.stderr = open(2, "w", closefd=False)   # noqa: SIM115
        os.chdir(job["cwd"])
        if job.get("interrupt"):
            # Ctrl-C as a terminal delivers it to a process with Python's default handler,
            # whatever SIGINT disposition this runner inherited from its parent
            signal.signal(signal.SIGINT, signal.default_int_handler)
            _arm_interrupt(job["interrupt"])
        from trackfw.cli.run import main

        try:
            main(list(job["argv"]))
            code = 0
        except SystemExit as exc:
            code = exc.code if isinstance(exc.code, int) else (0 if exc.code is None else 1)
    except BaseException:
        traceback.print_exc()
        code = 1
    finally:
        try:
            sys.stdout.flush()
            sys.stderr.flush()
        finally:
            os._exit(code)


def run_job(job: dict[str, Any]) -> dict[str, Any]:
    with tempfile.TemporaryDirectory() as tmp:
        out_path, err_path = os.path.join(tmp, "stdout"), os.path.join(tmp, "stderr")
        base_rss = _status_kb("VmRSS")
        pid = os.fork()
        if pid == 0:
            _child(job, out_path, err_path)
        start = time.monotonic()
        deadline = start + float(job.get("wall_s", 120))
        kill_at = start + float(job["kill_after_s"]) if job.get("kill_after_s") else None
        while True:
            done, status, usage = os.wait4(pid, os.WNOHANG)
            if done:
                break
            now = time.monotonic()
            if now > deadline or (kill_at is not None and now >= kill_at):
                os.kill(pid, signal.SIGKILL)    # a hang (not a timing check), or the job's kill
                done, status, usage = os.wait4(pid, 0)
                break
            time.sleep(0.002 if kill_at is not None else 0.02)
        wall = time.monotonic() - start
        result: dict[str, Any] = {
            "code": os.waitstatus_to_exitcode(status),
            "stdout": Path(out_path).read_text(errors="replace"),
            "stderr": Path(err_path).read_text(errors="replace"),
            "cpu_s": usage.ru_utime + usage.ru_stime,
            "rss_growth_kb": max(usage.ru_maxrss - base_rss, 0),
            "wall_s": wall,
        }
    return result


def main() -> None:
    import matplotlib

    matplotlib.use("Agg")
    import trackfw.cli.run  # noqa: F401  (imported once, before the forks)
    import trackfw.pipeline  # noqa: F401
    import trackfw.plotting  # noqa: F401

    print(json.dumps({"ready": True}), flush=True)
    for line in sys.stdin:
        if not line.strip():
            continue
        print(json.dumps(run_job(json.loads(line))), flush=True)


if __name__ == "__main__":
    main()
