"""The floor of run.py's interleaved time: what a cycle costs there with no tracking in it.

run.py's ``median us/cycle`` times each implementation's cycle after the other
implementations' turns, so the CPU's caches hold little of its code and data. This puts
four things in turn into the slot ``trackfw`` has in run.py's default interleaving (first,
after ``trackfw_best_numpy``'s turn), beside the same neighbours, and times each the way
run.py does (``run.time_interleaved``), at N = 50 on run.py's scene:

* ``trackfw``: ``Tracker.update``, the reference cycle;
* ``trackfw_driver``: the compiled driver ``Tracker.update`` calls, called directly with
  the same arguments (the same outputs, checked): the cycle without the Python around it;
* ``floor_api``: no tracking at all; the packed table in, one compiled call returning a
  copy of it, the copy as a new ``TrackTable`` in a new ``TrackerState``: what any cycle
  behind trackfw's API pays;
* ``floor_call``: the same without the new state: the packed table in, the compiled copy
  out.

The slots take turns round by round (``--rounds``), each round one interleaving of the
slot and its neighbours. The table gives each slot's median over its rounds of run.py's
two times, the neighbours' cycles in those rounds, and the times the issue's bars allow:
``Stone Soup / 3000`` and ``filterpy loop / 50`` (experiments/runtime/analysis.md).

    python experiments/runtime/floor.py --markdown experiments/runtime/floor.md
"""

from __future__ import annotations

import sys as _sys
from pathlib import Path as _Path

if __package__ in (None, ""):     # run as a file: the repository's experiments package
    _sys.path.insert(0, str(_Path(__file__).resolve().parents[2]))

import argparse
import gc
import statistics
import sys
from pathlib import Path
from typing import Any

from experiments.tables import command_line, publish

#: what takes trackfw's place in turn
SLOTS = ("trackfw", "trackfw_driver", "floor_api", "floor_call")
#: the bars of issue 13 on the reference cycle at N = 50: times faster than each
BARS = {"stonesoup": 3000.0, "filterpy_loop": 50.0}


def measure(rounds: int, budget_s: float, neighbours: list[str], seed: int,
            progress: bool = False) -> list[dict[str, Any]]:
    """One row per round and slot: the slot's two medians (us) and each neighbour's
    interleaved median (us) in that round."""
    from experiments.runtime.impls import IMPLEMENTATIONS, compare, paper_settings
    from experiments.runtime.run import time_interleaved
    from experiments.runtime.scene import make_scene

    settings = paper_settings()
    scene = make_scene(50, seed, settings.process_noise_var, settings.measurement_noise_var)
    impls = {name: IMPLEMENTATIONS[name](settings) for name in (*SLOTS, *neighbours)}
    problem = compare(impls["trackfw"].run(scene), impls["trackfw_driver"].run(scene))
    if problem is not None:
        raise SystemExit(f"floor.py: trackfw_driver disagrees with trackfw: {problem}")
    timing = argparse.Namespace(budget_s=budget_s, min_reps=3, max_reps=500)
    gc.collect()
    gc.freeze()     # as run.py: the modules' objects out of the collector's way
    rows = []
    for k in range(rounds):
        for slot in SLOTS:
            order = {name: impls[name] for name in (slot, *neighbours)}
            times, back = time_interleaved(order, scene, timing, {})
            row: dict[str, Any] = {
                "round": k, "slot": slot,
                "interleaved_us": 1e6 * statistics.median(times[slot]),
                "back_to_back_us": 1e6 * statistics.median(back[slot])}
            for name in neighbours:
                row[name] = 1e6 * statistics.median(times[name])
            rows.append(row)
            if progress:
                print(f"round {k + 1}/{rounds}: {slot} {row['interleaved_us']:.1f} us "
                      "interleaved", file=sys.stderr)
    gc.unfreeze()
    return rows


def markdown(rows: list[dict[str, Any]], neighbours: list[str], command: str | None,
             rounds: int, budget_s: float) -> str:
    lines = ["# The floor of run.py's interleaved time", ""]
    if command:
        lines += ["Written by `experiments/runtime/floor.py`; regenerate with:", "",
                  "```bash", command, "```", ""]
    bars = [name for name in BARS if name in neighbours]
    lines += [f"N = 50 (run.py's scene, seed of the command). {rounds} rounds; in each, one "
              f"slot takes trackfw's place before {', '.join(neighbours)}, and every "
              f"implementation has its turns for at least {budget_s:g} s (run.py's "
              "`time_interleaved`). Medians over the rounds; the neighbours' columns are "
              "their interleaved medians in the slot's rounds.", "",
              "| slot | interleaved us | back to back us | "
              + " | ".join(f"{name} us" for name in neighbours)
              + "".join(f" | x {name} interleaved | {name} / {BARS[name]:g} us"
                        for name in bars) + " |",
              "|---" * (3 + len(neighbours) + 2 * len(bars)) + "|"]
    for slot in SLOTS:
        mine = [r for r in rows if r["slot"] == slot]
        if not mine:
            continue
        inter = statistics.median(r["interleaved_us"] for r in mine)
        cells = [f"{inter:.1f}",
                 f"{statistics.median(r['back_to_back_us'] for r in mine):.1f}"]
        cells += [f"{statistics.median(r[name] for r in mine):,.0f}" for name in neighbours]
        for name in bars:
            theirs = statistics.median(r[name] for r in mine)
            cells += [f"{theirs / inter:,.0f}x", f"{theirs / BARS[name]:.1f}"]
        lines.append(f"| {slot} | " + " | ".join(cells) + " |")
    lines += ["", "Each round:", "", "| round | slot | interleaved us | back to back us |",
              "|---|---|---|---|"]
    lines += [f"| {r['round'] + 1} | {r['slot']} | {r['interleaved_us']:.1f} | "
              f"{r['back_to_back_us']:.1f} |" for r in rows]
    return "\n".join(lines) + "\n"


def main(argv: list[str] | None = None) -> int:
    from experiments.runtime.impls import DEFAULT_IMPLS, IMPLEMENTATIONS

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rounds", type=int, default=3, help="interleavings per slot")
    ap.add_argument("--budget-s", type=float, default=3.0,
                    help="each implementation's turns go on at least this long a round "
                         "(or to 500 turns), as run.py's --budget-s (3: the value of "
                         "the command of experiments/runtime/RESULTS.md)")
    ap.add_argument("--neighbours", nargs="+",
                    default=[name for name in DEFAULT_IMPLS if name != "trackfw"],
                    help="the implementations after the slot in each interleaving "
                         "(default: run.py's default ones after trackfw)")
    ap.add_argument("--seed", type=int, default=0, help="scene seed")
    ap.add_argument("--markdown", type=Path, help="write the tables here")
    ap.add_argument("--no-progress", action="store_true", help="no line per slot")
    args = ap.parse_args(argv)
    wrong = [n for n in args.neighbours if n not in IMPLEMENTATIONS or n in SLOTS]
    if args.rounds < 1 or not 0 < args.budget_s <= 600 or wrong:
        ap.error(f"--rounds must be >= 1, --budget-s in (0, 600] and --neighbours among "
                 f"{sorted(set(IMPLEMENTATIONS) - set(SLOTS))} (got {args.rounds}, "
                 f"{args.budget_s}, {wrong or args.neighbours})")
    command = command_line("experiments/runtime/floor.py", argv)
    from trackfw import ConfigError

    try:
        rows = measure(args.rounds, args.budget_s, args.neighbours, args.seed,
                       progress=not args.no_progress)
    except ConfigError as err:      # numba absent or disabled: no compiled driver
        print(f"floor.py: {err}", file=sys.stderr)
        return 2
    except ImportError as err:      # a neighbour's library (Stone Soup: the bench extra)
        print(f"floor.py: a neighbour is not available ({err}); install it (pip install "
              "-e '.[bench]' for Stone Soup) or leave it out with --neighbours",
              file=sys.stderr)
        return 2
    text = markdown(rows, args.neighbours, command, args.rounds, args.budget_s)
    return publish(text, args.markdown)


if __name__ == "__main__":
    raise SystemExit(main())
