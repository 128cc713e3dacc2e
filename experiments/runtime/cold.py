"""What one cycle costs when the caches are cold, as run.py times it.

run.py times each implementation's cycle after a ``gc.collect()``, interleaved with the
others (Stone Soup's 100 ms cycles in between): the CPU caches hold none of trackfw's
code or data when its cycle starts. This measures, for the reference cycle at N = 50
(run.py's scene and configuration), the median time of ``Tracker.update`` and of its one
compiled call (``trackfw.fast.path._call_cycle``), on the reference combination's own
driver and on the general one (``Tracker(path="general")``), back to back ("warm"), after a
``gc.collect()`` ("after gc": as run.py, after ``gc.freeze()`` of the modules' objects,
so that the collector walks only ``--heap`` small containers made after it), and after
``--evict-mb`` MB of other data were written and then a ``gc.collect()`` ("evicted": what
another implementation's cycle leaves in the caches), and, for scale, the same for a
compiled function that does nothing with the driver's argument list (15 arguments,
three arrays returned) or with none, for ``np.empty(3)`` and for a Python function that
does nothing.

    python experiments/runtime/cold.py --markdown experiments/runtime/cold.md
"""

from __future__ import annotations

import sys as _sys
from pathlib import Path as _Path

if __package__ in (None, ""):     # run as a file: the repository's experiments package
    _sys.path.insert(0, str(_Path(__file__).resolve().parents[2]))

import argparse
import gc
import time
from collections.abc import Callable
from functools import partial
from pathlib import Path
from typing import Any

import numpy as np

from experiments.tables import command_line, publish

#: the conditions of a measurement: back to back, after a gc.collect(), after other data
#: were written over the caches and a gc.collect()
CONDITIONS = ("warm", "after gc", "evicted")


def _median_us(fn: Callable[[], Any], reps: int, condition: str, evict: np.ndarray,
               inner: list[float] | None = None) -> tuple[float, float | None]:
    """Median microseconds of ``fn()`` over ``reps`` calls in ``condition``
    (:data:`CONDITIONS`; "evicted" adds one to every element of ``evict`` before each
    ``gc.collect()``), and of the times ``fn`` appended to ``inner`` meanwhile."""
    times = []
    if inner is not None:
        inner.clear()
    for _ in range(reps):
        if condition == "evicted":
            evict += 1.0
        if condition != "warm":
            gc.collect()
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return (1e6 * float(np.median(times)),
            1e6 * float(np.median(inner)) if inner else None)


def measure(reps: int, heap: int, evict_mb: float) -> list[dict[str, Any]]:
    from numba import njit

    import trackfw.fast.path as fast_path
    from experiments.runtime.impls import TrackfwGeneralImpl, TrackfwImpl, paper_settings
    from experiments.runtime.scene import make_scene

    settings = paper_settings()
    impls = {"reference driver": TrackfwImpl(settings),
             "general driver": TrackfwGeneralImpl(settings)}
    scene = make_scene(50, 0, settings.process_noise_var, settings.measurement_noise_var)
    inputs = {name: impl.prepare(scene) for name, impl in impls.items()}
    for name, impl in impls.items():
        impl.cycle(inputs[name])
    inner: list[float] = []
    call = fast_path._call_cycle

    def timed_call(driver: Any, args: tuple[Any, ...]) -> Any:
        t0 = time.perf_counter()
        out = call(driver, args)
        inner.append(time.perf_counter() - t0)
        return out

    @njit
    def nothing_compiled(ci, cf, F, I, z, dt, t, speed, yaw, fov0, fov1, rng, next_id,  # type: ignore[no-untyped-def]
                         ws, wi):
        return F[:0].copy(), I[:0].copy(), next_id, 0, 0, z[:0, 0].copy()

    args = (np.zeros(64, np.int64), np.zeros(64), np.zeros((50, 22)),
            np.zeros((50, 6), np.int64), np.zeros((48, 4)), 0.1, 1.0, 0.0, 0.0, -90.0, 90.0,
            100.0, 50, np.zeros(1 << 14), np.zeros(1 << 12, np.int64))
    nothing_compiled(*args)

    @njit
    def nothing_compiled_no_arguments():  # type: ignore[no-untyped-def]
        return 0

    nothing_compiled_no_arguments()

    def nothing_python() -> None:
        return None

    gc.collect()
    gc.freeze()     # as run.py: the modules' objects out of the collector's way
    keep = [{"a": k, "b": [k]} for k in range(heap)]   # a heap for gc.collect() to walk
    evict = np.zeros(max(1, int(evict_mb * 1e6 / 8)))
    rows = []
    fast_path._call_cycle = timed_call
    try:
        for name, impl in impls.items():
            for condition in CONDITIONS:
                total, driver = _median_us(partial(impl.cycle, inputs[name]), reps,
                                           condition, evict, inner)
                rows.append({"what": f"Tracker.update, reference cycle N = 50, {name}",
                             "condition": condition, "median_us": total,
                             "of_which_compiled_call_us": driver})
    finally:
        fast_path._call_cycle = call
    for_scale: list[tuple[str, Callable[[], Any]]] = [
        ("compiled function doing nothing (15 arguments, 3 arrays out)",
         lambda: nothing_compiled(*args)),
        ("compiled function doing nothing (no arguments)", nothing_compiled_no_arguments),
        ("np.empty(3)", lambda: np.empty(3)),
        ("Python function doing nothing", nothing_python)]
    for condition in CONDITIONS:
        for what, fn in for_scale:
            rows.append({"what": what, "condition": condition,
                         "median_us": _median_us(fn, reps, condition, evict)[0],
                         "of_which_compiled_call_us": None})
    del keep, evict
    gc.unfreeze()
    return rows


def markdown(rows: list[dict[str, Any]], command: str | None, reps: int, heap: int,
             evict_mb: float) -> str:
    lines = ["# One cycle with cold caches (run.py's method)", "",
             "Written by `experiments/runtime/cold.py`; regenerate with:", "", "```bash",
             command, "```", ""] if command else []
    lines += [f"## {heap:,} containers for the collector", "",
             f"Medians of {reps} calls each, back to back (warm), after a `gc.collect()` "
             f"(after gc; as run.py, the modules' objects frozen first, then {heap:,} small "
             "containers made for the collector to walk), and after "
             f"{evict_mb:g} MB of other data were written, then a `gc.collect()` (evicted: "
             "as after another implementation's cycle).", "",
             "| what | warm us | after gc us | evicted us | compiled call: warm us | "
             "after gc us | evicted us |",
             "|---|---|---|---|---|---|---|"]
    by_what: dict[str, dict[str, dict[str, Any]]] = {}
    for row in rows:
        by_what.setdefault(row["what"], {})[row["condition"]] = row

    def cell(v: float | None) -> str:
        return "-" if v is None else f"{v:.1f}"

    for what, by in by_what.items():
        cells = [cell(by[c]["median_us"]) for c in CONDITIONS] + [
            cell(by[c]["of_which_compiled_call_us"]) for c in CONDITIONS]
        lines.append(f"| {what} | " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--reps", type=int, default=400, help="calls per measurement")
    ap.add_argument("--heap", type=int, nargs="+", default=[0, 20_000, 200_000],
                    help="small containers made after gc.freeze(), alive while "
                         "gc.collect() runs (one table each)")
    ap.add_argument("--evict-mb", type=float, default=64.0,
                    help="MB of other data written before each call of the 'evicted' "
                         "condition (more than the last-level cache)")
    ap.add_argument("--markdown", type=Path, help="write the table here")
    args = ap.parse_args(argv)
    if args.reps < 5 or min(args.heap) < 0 or not 0 < args.evict_mb <= 4096:
        ap.error(f"--reps must be >= 5, --heap >= 0 and --evict-mb in (0, 4096] (got "
                 f"{args.reps}, {args.heap}, {args.evict_mb})")
    command = command_line("experiments/runtime/cold.py", argv)
    text = "\n".join(markdown(measure(args.reps, heap, args.evict_mb),
                              command if k == 0 else None, args.reps, heap, args.evict_mb)
                     for k, heap in enumerate(args.heap))
    return publish(text, args.markdown)


if __name__ == "__main__":
    raise SystemExit(main())
