"""Runtime benchmark: one fusion cycle, trackfw vs Stone Soup vs a filterpy loop.

The unit is one fusion cycle (one sensor frame through prediction, ego compensation,
cost, gate, assignment, update and track management) on the same seeded dense-traffic
scene for all three implementations (see ``impls.py`` for the common configuration).
Their outputs are checked equal before anything is timed.

Examples::

    python experiments/runtime/run.py --sizes 50 200 --out results.csv
    python experiments/runtime/run.py --sizes 10 50 200 1000 10000 \\
        --out experiments/runtime/results.csv --markdown experiments/runtime/RESULTS.md
    python experiments/runtime/run.py --profile 1000

Exit codes: 0 done; 1 the implementations disagree; 2 refused (a size would not fit in
memory, an implementation is not installed, bad arguments).
"""

from __future__ import annotations

import sys as _sys
from pathlib import Path as _Path

if __package__ in (None, ""):     # run as a file: the repository's experiments package
    _sys.path.insert(0, str(_Path(__file__).resolve().parents[2]))

import argparse
import cProfile
import csv
import gc
import json
import os
import platform
import pstats
import shlex
import statistics
import subprocess
import sys
import time
import tracemalloc
from dataclasses import dataclass, field
from importlib import metadata
from pathlib import Path
from typing import Any

import numpy as np
from scipy.optimize import nnls

from experiments.runtime import report
from experiments.runtime.impls import (
    DEFAULT_IMPLS,
    IMPLEMENTATIONS,
    Implementation,
    Settings,
    compare,
    paper_settings,
)
from experiments.runtime.report import HEADER, table_rows
from experiments.runtime.scene import Scene, expected_detections, make_scene

REPO = Path(__file__).resolve().parents[2]
CSV_COLUMNS = ("impl", "n_objects", "us_per_cycle", "peak_mem_mb")
DEFAULT_SIZES = (10, 50, 200, 1000, 10000)
# The estimates are fitted on the two sizes of each implementation, large enough to be in
# the regime of the large sizes (trackfw switches to its spatial pre-gate beyond
# Tracker.dense_pair_limit pairs) and small enough to cost seconds.
CALIBRATION_SIZES = {"trackfw": (1024, 2048), "trackfw_numpy": (1024, 2048),
                     "trackfw_general": (1024, 2048), "trackfw_driver": (1024, 2048),
                     "floor_call": (1024, 2048), "floor_api": (1024, 2048),
                     "filterpy_loop": (1024, 2048), "stonesoup": (96, 192),
                     "trackfw_best": (1024, 2048), "trackfw_best_numpy": (1024, 2048),
                     "trackfw_mht": (48, 96), "trackfw_mht_best": (48, 96),
                     "trackfw_pmbm": (48, 96),
                     "trackfw_gmphd": (48, 96)}
MEMORY_SAFETY = 1.5       # untraced native buffers (LAPACK, scipy's assignment), fragmentation
TRACED_SLOWDOWN = 3.0     # a cycle under tracemalloc, for the run-time estimate
MB = 1e6


@dataclass
class CostModel:
    """``a * N * M + b * (N + M)``, fitted on the calibration sizes (bytes or seconds)."""

    a: float
    b: float

    @classmethod
    def fit(cls, sizes: list[tuple[int, int]], values: list[float]) -> CostModel:
        """Non-negative least squares of ``a * N * M + b * (N + M)``."""
        A = np.array([[N * M, N + M] for N, M in sizes], dtype=float)
        coef, _ = nnls(A, np.asarray(values, float))
        return cls(float(coef[0]), float(coef[1]))

    def __call__(self, N: int, M: int) -> float:
        return self.a * N * M + self.b * (N + M)


@dataclass
class Task:
    """One implementation at one size, with its estimates and why it is skipped (if)."""

    impl: str
    N: int
    M_est: int
    mem_bytes: float
    cycle_s: float
    memory_skip: str | None = None
    time_skip: str | None = None

    @property
    def skip(self) -> str | None:
        return self.memory_skip or self.time_skip

    def judge_time(self, args: argparse.Namespace, cycle_s: float, basis: str) -> None:
        """Skip when the estimated total (check, warm-up, --min-reps turns of two cycles,
        the traced memory pass) exceeds --max-impl-minutes."""
        self.cycle_s = cycle_s
        total_s = cycle_s * (2 + 2 * args.min_reps + TRACED_SLOWDOWN)
        self.time_skip = None
        if total_s > 60.0 * args.max_impl_minutes:
            self.time_skip = (f"would run longer than --max-impl-minutes "
                              f"{args.max_impl_minutes:g}: estimated {cycle_s / 60:.3g} min "
                              f"per cycle ({basis}), {total_s / 60:.3g} min with the check, "
                              f"{args.min_reps} timed turns of two cycles and the memory pass")


@dataclass
class Result:
    impl: str
    N: int
    M: int
    times_s: list[float] = field(default_factory=list)
    back_to_back_s: list[float] = field(default_factory=list)
    peak_bytes: float | None = None
    input_bytes: float | None = None
    skip: str | None = None

    @property
    def us_per_cycle(self) -> float | None:
        return statistics.median(self.times_s) * 1e6 if self.times_s else None

    @property
    def us_back_to_back(self) -> float | None:
        return statistics.median(self.back_to_back_s) * 1e6 if self.back_to_back_s else None


def parse_args(argv: list[str] | None) -> argparse.Namespace:
    p = argparse.ArgumentParser(
        prog="python experiments/runtime/run.py",
        description=__doc__.split("\n\n")[0] if __doc__ else None,
        formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    p.add_argument("--sizes", type=int, nargs="+", default=list(DEFAULT_SIZES),
                   help="numbers of objects N (about as many detections)")
    p.add_argument("--out", type=Path, help="CSV to write (impl, n_objects, us_per_cycle, "
                   "peak_mem_mb; empty values for a skipped run)")
    p.add_argument("--markdown", type=Path,
                   help="also write the tables of the report (cycles.csv, drives.csv, "
                        "hour.csv, run.json) beside this path and the report itself "
                        "(report.py)")
    p.add_argument("--drives", action="store_true",
                   help="also time the 14 simulated drives and a one-hour drive (drives.py)")
    p.add_argument("--kitti", default=os.environ.get("TRACKFW_KITTI"), metavar="PATH",
                   help="with --drives, also the frames per second on the KITTI tracking "
                        "sequences of PATH (label_02/, poses/; default $TRACKFW_KITTI)")
    p.add_argument("--impls", nargs="+", choices=list(IMPLEMENTATIONS),
                   default=list(DEFAULT_IMPLS), help="implementations to run (default: "
                   f"{' '.join(DEFAULT_IMPLS)})")
    p.add_argument("--covariance", choices=("predicted", "innovation"), default="predicted",
                   help="covariance of cost and gate: H P H^T (the paper's) or S")
    p.add_argument("--seed", type=int, default=0, help="scene seed")
    p.add_argument("--budget-s", type=float, default=20.0,
                   help="timed repetitions per implementation and size go on until this "
                   "much time has passed (and at least --min-reps)")
    p.add_argument("--min-reps", type=int, default=3,
                   help="timed turns (of two cycles: interleaved, back to back) at least")
    p.add_argument("--max-reps", type=int, default=500, help="timed turns at most")
    p.add_argument("--max-impl-minutes", type=float, default=60.0,
                   help="skip an implementation at a size whose estimated total (check, "
                   "warm-up, --min-reps timed turns of two cycles, memory pass) exceeds this")
    p.add_argument("--memory-fraction", type=float, default=0.8,
                   help="refuse a size whose estimated peak exceeds this fraction of "
                   "MemAvailable")
    p.add_argument("--skip-oversize", action="store_true",
                   help="skip (and record as skipped) what does not fit in memory instead "
                   "of refusing the whole run")
    p.add_argument("--profile", type=int, metavar="N",
                   help="only profile trackfw at N objects with cProfile and print the top "
                   "functions")
    p.add_argument("--profile-reps", type=int, default=3, help="cycles under --profile")
    p.add_argument("--plan-only", action="store_true",
                   help="print the memory and time estimates of every run and stop")
    p.add_argument("--no-progress", action="store_true", help="no tqdm progress bar")
    args = p.parse_args(argv)
    if any(n < 1 for n in args.sizes):
        p.error(f"--sizes must be >= 1, got {args.sizes}")
    args.sizes = sorted(set(args.sizes))
    if args.profile is None and not args.plan_only and args.out is None and \
            args.markdown is None:
        p.error("give --out and/or --markdown (or --profile N)")
    if args.min_reps < 1 or args.max_reps < args.min_reps:
        p.error(f"need 1 <= --min-reps <= --max-reps, got {args.min_reps}, {args.max_reps}")
    return args


def fail(message: str, code: int) -> None:
    print(f"run.py: {message}", file=sys.stderr)
    raise SystemExit(code)


def mem_available_bytes() -> float:
    """``MemAvailable`` from ``/proc/meminfo`` (bytes)."""
    with open("/proc/meminfo") as fh:
        for line in fh:
            if line.startswith("MemAvailable:"):
                return float(line.split()[1]) * 1024.0
    raise RuntimeError("/proc/meminfo has no MemAvailable line")


def build_impls(names: list[str], settings: Settings) -> dict[str, Implementation]:
    impls = {}
    for name in names:
        try:
            impls[name] = IMPLEMENTATIONS[name](settings)
        except ImportError as err:
            fail(f"implementation '{name}' is not available ({err}); install it (pip install "
                 f"'stonesoup>=1.9,<1.10') or leave it out with --impls", 2)
    return impls


def traced_cycle(impl: Implementation, scene: Scene) -> tuple[float, float, object]:
    """Peak traced bytes of ``prepare`` + ``cycle``, the inputs' share, and the output."""
    gc.collect()
    tracemalloc.start()
    try:
        inputs = impl.prepare(scene)
        input_bytes = tracemalloc.get_traced_memory()[0]
        out = impl.cycle(inputs)
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    return float(peak), float(input_bytes), out


def calibrate(impls: dict[str, Implementation], settings: Settings,
              seed: int) -> dict[str, tuple[CostModel, CostModel]]:
    """(memory, time) models per implementation, fitted on its calibration scenes."""
    models = {}
    for name, impl in impls.items():
        mem, sec, sizes = [], [], []
        # untimed cycles first, at N = 10 and at the first calibration size: a compiled
        # implementation's first call of each driver it reaches (the reference driver at
        # N = 10; run_cycle past the pair limit) loads it, with an empty numba cache
        # compiles it, minutes that are not a cycle's cost (timed, they made the
        # estimate skip trackfw at N = 1000 and 10 000)
        for n in (10, CALIBRATION_SIZES[name][0]):
            impl.cycle(impl.prepare(make_scene(n, seed, settings.process_noise_var,
                                               settings.measurement_noise_var)))
        for n in CALIBRATION_SIZES[name]:
            scene = make_scene(n, seed, settings.process_noise_var,
                               settings.measurement_noise_var)
            inputs = impl.prepare(scene)
            t0 = time.perf_counter()
            impl.cycle(inputs)
            sec.append(time.perf_counter() - t0)
            mem.append(traced_cycle(impl, scene)[0])
            sizes.append((scene.N, scene.M))
        models[name] = (CostModel.fit(sizes, mem), CostModel.fit(sizes, sec))
    return models


def plan(args: argparse.Namespace, models: dict[str, tuple[CostModel, CostModel]]) -> list[Task]:
    """Every (implementation, size) with its estimates; refuses (exit 2) up front when a
    size would not fit in memory."""
    available = mem_available_bytes()
    limit = args.memory_fraction * available
    tasks, too_big = [], []
    for N in args.sizes:
        M = expected_detections(N)
        scene_bytes = 8.0 * (N * 20 + M * 5)
        for name in args.impls:
            mem_model, time_model = models[name]
            mem = MEMORY_SAFETY * mem_model(N, M) + scene_bytes
            cycle_s = time_model(N, M)
            task = Task(name, N, M, mem, cycle_s)
            if mem > limit:
                reason = (f"needs an estimated {mem / 1e9:.3g} GB, more than "
                          f"{args.memory_fraction:.0%} of the {available / 1e9:.3g} GB available")
                if args.skip_oversize:
                    task.memory_skip = reason
                else:
                    too_big.append(f"  {name} at N={N} (M~{M}): {reason}")
            task.judge_time(args, cycle_s,
                            f"extrapolated from N in {list(CALIBRATION_SIZES[name])}")
            tasks.append(task)
    if too_big:
        fail("refusing sizes that do not fit in memory (estimate = "
             f"{MEMORY_SAFETY} x the traced peak extrapolated as a N M + b (N + M) from "
             f"two calibration sizes, plus the scene):\n" + "\n".join(too_big)
             + "\n(--skip-oversize skips these and runs the rest)", 2)
    return tasks


def time_interleaved(impls: dict[str, Implementation], scene: Scene,
                     args: argparse.Namespace, warm_up: dict[str, bool]
                     ) -> tuple[dict[str, list[float]], dict[str, list[float]]]:
    """Timed cycles of every implementation in turn (one turn each per round, so that
    the machine's load falls on all alike), each until it has ``--min-reps`` turns and
    has run for ``--budget-s`` (or ``--max-reps``). A turn times two cycles, each on
    fresh inputs after a ``gc.collect()``: the first after the other implementations'
    turns (their code and data in the caches: the interleaved time), the second right
    after it (its own: the back-to-back time, as when one tracker runs frame after
    frame). Returns the two lists of times per implementation."""
    for name, impl in impls.items():
        if warm_up.get(name, True):
            impl.cycle(impl.prepare(scene))
    times: dict[str, list[float]] = {name: [] for name in impls}
    back_to_back: dict[str, list[float]] = {name: [] for name in impls}
    spent = dict.fromkeys(impls, 0.0)
    active = list(impls)
    while active:
        for name in list(active):
            for sample in (times, back_to_back):
                inputs = impls[name].prepare(scene)
                gc.collect()
                t0 = time.perf_counter()
                out = impls[name].cycle(inputs)
                dt = time.perf_counter() - t0
                del out, inputs
                sample[name].append(dt)
                spent[name] += dt
            n = len(times[name])
            if n >= args.max_reps or (n >= args.min_reps and spent[name] >= args.budget_s):
                active.remove(name)
    return times, back_to_back


def check_all(args: argparse.Namespace, settings: Settings, impls: dict[str, Implementation],
              tasks: list[Task]) -> dict[int, dict[str, float]]:
    """Phase 1, before any timing: at every size, one cycle by every implementation on the
    same scene; the outputs must agree (else exit 1). Each check's duration refines the
    time estimate of the larger sizes. Returns the check durations."""
    from tqdm import tqdm

    durations: dict[int, dict[str, float]] = {}
    basis: dict[str, tuple[int, float]] = {}    # impl -> (N * M, s) of its largest check
    for N in tqdm(args.sizes, desc="checking outputs", unit="size", disable=args.no_progress,
                  file=sys.stderr):
        scene = make_scene(N, args.seed, settings.process_noise_var,
                           settings.measurement_noise_var)
        size_tasks = [t for t in tasks if t.N == N]
        for task in size_tasks:
            # a check larger than the calibration scenes is the better basis (scaled by
            # N * M from a small run the estimate would be dominated by fixed costs)
            if task.impl in basis and task.memory_skip is None:
                pairs, seconds = basis[task.impl]
                if pairs >= max(CALIBRATION_SIZES[task.impl]) ** 2:
                    task.judge_time(args, seconds * N * scene.M / pairs,
                                    f"scaled by N * M from the check at N * M = {pairs}")
        outputs, durations[N] = {}, {}
        for task in size_tasks:
            if task.skip is None:
                t0 = time.perf_counter()
                outputs[task.impl] = impls[task.impl].run(scene)
                durations[N][task.impl] = time.perf_counter() - t0
                basis[task.impl] = (N * scene.M, durations[N][task.impl])
        for family in {impls[name].family for name in outputs}:
            members = [name for name in outputs if impls[name].family == family]
            ref_name = members[0]
            for name in members[1:]:
                problem = compare(outputs[ref_name], outputs[name])
                if problem is not None:
                    fail(f"N={N} seed={args.seed}: {name} disagrees with {ref_name}: "
                         f"{problem}", 1)
    return durations


def run_benchmark(args: argparse.Namespace, settings: Settings,
                  impls: dict[str, Implementation], tasks: list[Task],
                  check_s: dict[int, dict[str, float]]) -> list[Result]:
    """Phase 2: timed repetitions, then a separate traced pass for the peak memory."""
    from tqdm import tqdm

    results: list[Result] = []
    gc.collect()
    gc.freeze()  # the modules' objects out of the collector's way: collect() stays cheap
    bar = tqdm(total=len(tasks), desc="timing", unit="run", disable=args.no_progress,
               file=sys.stderr)
    for N in args.sizes:
        scene = make_scene(N, args.seed, settings.process_noise_var,
                           settings.measurement_noise_var)
        size_tasks = [t for t in tasks if t.N == N]
        bar.set_postfix_str(f"N={N}: timing, interleaved")
        times, back_to_back = time_interleaved(
            {t.impl: impls[t.impl] for t in size_tasks if t.skip is None}, scene, args,
            {k: v < 5.0 for k, v in check_s[N].items()})
        for task in size_tasks:
            res = Result(task.impl, N, scene.M, skip=task.skip)
            if task.skip is None:
                res.times_s = times[task.impl]
                res.back_to_back_s = back_to_back[task.impl]
                bar.set_postfix_str(f"N={N} {task.impl}: memory")
                res.peak_bytes, res.input_bytes, _ = traced_cycle(impls[task.impl], scene)
            results.append(res)
            bar.update()
    bar.close()
    return results


def write_csv(path: Path, results: list[Result]) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    with path.open("w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(CSV_COLUMNS)
        for r in results:
            us = r.us_per_cycle
            w.writerow([r.impl, r.N, "" if us is None else f"{us:.1f}",
                        "" if r.peak_bytes is None else f"{r.peak_bytes / MB:.3f}"])


def cycle_rows(results: list[Result]) -> list[dict[str, object]]:
    """The rows of cycles.csv: every implementation and size, at full precision."""
    return [{"impl": r.impl, "N": r.N, "M": r.M, "reps": len(r.times_s),
             "us_per_cycle": r.us_per_cycle, "us_back_to_back": r.us_back_to_back,
             "peak_mb": None if r.peak_bytes is None
             else r.peak_bytes / MB, "inputs_mb": None if r.input_bytes is None
             else r.input_bytes / MB, "skip": r.skip} for r in results]


def print_table(results: list[Result]) -> None:
    rows = [HEADER, *table_rows(cycle_rows(results))]
    widths = [max(len(row[i]) for row in rows) for i in range(len(HEADER))]
    for k, row in enumerate(rows):
        print("  ".join(c.rjust(w) for c, w in zip(row, widths, strict=True)))
        if k == 0:
            print("  ".join("-" * w for w in widths))
    for r in results:
        if r.skip:
            print(f"skipped: {r.impl} at N={r.N}: {r.skip}")


def _version(dist: str) -> str:
    try:
        return metadata.version(dist)
    except metadata.PackageNotFoundError:
        return "not installed"


def git_commit() -> str:
    """``git describe --always --dirty`` of the repository (read before the run writes
    its own tables, which would make every run "dirty")."""
    try:
        return subprocess.run(["git", "-C", str(REPO), "describe", "--always", "--dirty"],
                              capture_output=True, text=True, check=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return "unknown"


def environment(commit: str) -> dict[str, str]:
    cpu = "unknown"
    try:
        with open("/proc/cpuinfo") as fh:
            cpu = next((ln.split(":", 1)[1].strip() for ln in fh
                        if ln.startswith("model name")), cpu)
    except OSError:
        pass
    load = ", ".join(f"{v:.2f}" for v in os.getloadavg())
    return {
        "CPU": f"{cpu} ({os.cpu_count()} logical cores; load average {load} at the end)",
        "memory": f"{mem_available_bytes() / 1e9:.1f} GB available",
        "Python": platform.python_version(),
        "packages": ", ".join(f"{d} {_version(d)}" for d in
                              ("numpy", "scipy", "stonesoup", "filterpy", "trackfw")),
        "trackfw commit": commit,
    }


def profile(args: argparse.Namespace, settings: Settings) -> None:
    impl = IMPLEMENTATIONS["trackfw"](settings)
    scene = make_scene(args.profile, args.seed, settings.process_noise_var,
                       settings.measurement_noise_var)
    impl.cycle(impl.prepare(scene))  # warm-up
    inputs = [impl.prepare(scene) for _ in range(args.profile_reps)]
    prof = cProfile.Profile()
    prof.enable()
    for inp in inputs:
        impl.cycle(inp)
    prof.disable()
    print(f"trackfw, N={scene.N}, M={scene.M}, {args.profile_reps} cycles under cProfile")
    for key in ("cumulative", "tottime"):
        print(f"\n--- top 15 by {key} time ---")
        pstats.Stats(prof, stream=sys.stdout).strip_dirs().sort_stats(key).print_stats(15)


def in_fresh_interpreter(fn: Any, *args: Any) -> Any:
    """``fn(*args)`` in a fresh interpreter (multiprocessing's spawn), for the drives'
    timings: in this process, after the cycles phase (Stone Soup's objects, the filterpy
    loop's 1.7 GB at N = 10 000, the frozen heap), the same drives took some 15 % longer
    than on their own."""
    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor

    with ProcessPoolExecutor(1, mp_context=multiprocessing.get_context("spawn")) as pool:
        return pool.submit(fn, *args).result()


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    commit = git_commit()
    args = parse_args(argv)
    settings = paper_settings(args.covariance)
    if args.profile is not None:
        profile(args, settings)
        return 0
    impls = build_impls(args.impls, settings)
    print("calibrating the memory and time estimates ...", file=sys.stderr)
    models = calibrate(impls, settings, args.seed)
    tasks = plan(args, models)
    if args.plan_only:
        for t in tasks:
            print(f"{t.impl:>14s} N={t.N:<6d} M~{t.M_est:<6d} memory ~{t.mem_bytes / 1e9:8.3g} GB"
                  f"  cycle ~{t.cycle_s:8.3g} s  {'skip: ' + t.skip if t.skip else 'run'}")
        return 0
    check_s = check_all(args, settings, impls, tasks)
    results = run_benchmark(args, settings, impls, tasks, check_s)
    print_table(results)
    if args.out is not None:
        write_csv(args.out, results)
    drives = hour = kitti = None
    start_up: dict[str, float] = {}
    if args.drives:
        from experiments.runtime.drives import drive_times, hour_drive, kitti_fps, start_up_times
        print("timing whole drives (in a fresh interpreter) ...", file=sys.stderr)
        drives = in_fresh_interpreter(drive_times, args.seed)
        hour = in_fresh_interpreter(hour_drive, args.seed)
        print(drives.to_string(index=False), hour.to_string(index=False), sep="\n")
        if args.kitti:
            print("timing KITTI ...", file=sys.stderr)
            kitti = in_fresh_interpreter(kitti_fps, args.kitti)
            print(kitti.to_string(index=False))
        print("timing the compiled path's start-up ...", file=sys.stderr)
        start_up = start_up_times()
        print(start_up)
    if args.markdown is not None:
        import pandas as pd

        tables = args.markdown.parent
        tables.mkdir(parents=True, exist_ok=True)
        pd.DataFrame(cycle_rows(results)).to_csv(tables / "cycles.csv", index=False)
        for name, df in (("drives", drives), ("hour", hour), ("kitti", kitti)):
            if df is not None:
                df.to_csv(tables / f"{name}.csv", index=False)
            elif (tables / f"{name}.csv").exists():
                (tables / f"{name}.csv").unlink()
        run = {"command": "python experiments/runtime/run.py " + shlex.join(argv),
               "environment": environment(commit), "seed": args.seed,
               "covariance": args.covariance, "budget_s": args.budget_s,
               "min_reps": args.min_reps, "start_up": start_up}
        (tables / "run.json").write_text(json.dumps(run, indent=1) + "\n")
        report.main(args.markdown)
    return 0


if __name__ == "__main__":
    sys.exit(main())
