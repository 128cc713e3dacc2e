"""Where a tracker's compiled frames spend their time: a ``perf`` profile of its drives.

numba's machine code is loaded from its cache into anonymous memory, where ``perf``
finds no symbol. This script keeps the object code numba loads (the cached drivers and
their callees), writes the symbols' addresses into ``/tmp/perf-<pid>.map`` (perf's map
of code without a file), then tracks the simulated drives of ``--scenario`` over and
over with ``tracker=--tracker`` while ``perf record`` samples the process (its CPU clock,
``--seconds`` long). The table gives each symbol's share of the samples: the compiled
kernels by their Python names (``trackfw.fast.stages.imm_predict_rows``; a kernel inlined
into another, ``njit(inline="always")``, counts in its caller), the interpreter's and
the libraries' own by theirs.

    python experiments/runtime/perf_profile.py --tracker best --scenario bend \\
        --markdown experiments/runtime/perf_profile.md

Needs ``perf`` (linux-tools) allowed to sample this process and ``nm`` (binutils), and
numba's compiled path (not ``NUMBA_DISABLE_JIT=1``); uses numba internals (its code
library's deserialisation) to see the object code.
"""

from __future__ import annotations

import sys as _sys
from pathlib import Path as _Path

if __package__ in (None, ""):     # run as a file: the repository's experiments package
    _sys.path.insert(0, str(_Path(__file__).resolve().parents[2]))

import argparse
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

from experiments.tables import command_line, publish

#: the object code of every code library numba deserialised (its name, the ELF bytes)
_OBJECTS: list[tuple[str, bytes]] = []


def keep_object_code() -> None:
    """From now on, keep the object code of each code library numba loads from its
    cache (``CPUCodeLibrary._unserialize`` of an ``"object"`` state)."""
    from numba.core import codegen

    unserialize = codegen.CPUCodeLibrary._unserialize.__func__   # type: ignore[attr-defined]

    def keeping(cls: Any, cg: Any, state: Any) -> Any:
        library = unserialize(cls, cg, state)
        name, kind, data = state
        if kind == "object":
            _OBJECTS.append((name, data[0]))
        return library

    codegen.CPUCodeLibrary._unserialize = classmethod(keeping)  # type: ignore[assignment]


def _function_symbols(obj: bytes) -> list[tuple[int, int, str]]:
    """``(offset, size, name)`` of the functions an object file defines (``nm``)."""
    with tempfile.NamedTemporaryFile(suffix=".o") as f:
        f.write(obj)
        f.flush()
        out = subprocess.run(["nm", "-S", "--defined-only", f.name], capture_output=True,
                             text=True, check=True).stdout
    symbols = []
    for line in out.splitlines():
        parts = line.split()
        if len(parts) == 4 and parts[2] in "tTWw":
            symbols.append((int(parts[0], 16), int(parts[1], 16), parts[3]))
    return symbols


def write_perf_map(path: Path) -> int:
    """The symbols of the kept object code at their addresses in this process, into
    ``path`` (perf's ``start size name`` lines). Each object's load address comes from
    one of its symbols that numba's execution engine resolves. Returns the symbols
    written."""
    from numba.core.registry import cpu_target

    engine = cpu_target.target_context.codegen()._engine._ee
    lines = []
    for _, obj in _OBJECTS:
        symbols = _function_symbols(obj)
        base = None
        for offset, _, name in symbols:
            address = engine.get_function_address(name)
            if address:
                base = address - offset
                break
        if base is not None:
            lines += [f"{base + offset:x} {size:x} {name}" for offset, size, name in symbols]
    path.write_text("\n".join(lines) + "\n")
    return len(lines)


_NAME = re.compile(r"(\d+)")


def python_name(symbol: str) -> str:
    """A numba symbol's Python name: ``_ZN7trackfw4fast6stages16imm_predict_rowsB4v141...``
    -> ``trackfw.fast.stages.imm_predict_rows`` (the nested name's parts, up to the ABI
    tags; ``cpython.`` and ``cfunc.`` wrappers say so); any other symbol unchanged."""
    prefix = ""
    if symbol.startswith("cfunc."):
        prefix, symbol = "cfunc ", symbol[len("cfunc."):]
    if not symbol.startswith("_ZN"):
        return prefix + symbol
    parts, at = [], 3
    while at < len(symbol) and symbol[at].isdigit():
        m = _NAME.match(symbol, at)
        assert m is not None
        size = int(m.group(1))
        at = m.end()
        parts.append(symbol[at:at + size])
        at += size
    name = ".".join(p.replace("_3clocals_3e", "<locals>") for p in parts)
    if name.startswith("cpython."):
        return f"{prefix}{name[len('cpython.'):]} (Python wrapper)"
    return prefix + name


def top_symbols(perf_data: Path, top: int) -> list[tuple[float, str]]:
    """``(share %, Python name)`` of the ``top`` symbols of a ``perf record`` file."""
    out = subprocess.run(["perf", "report", "-i", str(perf_data), "--no-children",
                          "--sort", "sym", "--stdio"], capture_output=True, text=True,
                         check=True).stdout
    rows: dict[str, float] = {}
    for line in out.splitlines():
        m = re.match(r"\s*([\d.]+)%\s+\[[.k]\]\s+(\S+)", line)
        if m:   # code perf has no symbol for, at its addresses: one row
            name = ("(code without a symbol)" if re.fullmatch(r"0x[0-9a-f]+", m.group(2))
                    else python_name(m.group(2)))
            rows[name] = rows.get(name, 0.0) + float(m.group(1))
    return sorted(((share, name) for name, share in rows.items()), reverse=True)[:top]


def profile(tracker_name: str, scenario: str, seconds: float, seed: int, top: int,
            frequency: int) -> tuple[list[tuple[float, str]], dict[str, Any]]:
    """The profile's rows and what it ran (frames, drives, tracked passes)."""
    from experiments.runtime.drives import _tracker
    from trackfw.pipeline import run_tracker
    from trackfw.recording import iter_frames
    from trackfw.simulate import load_scenario, simulate

    keep_object_code()
    tracker = _tracker(tracker_name)
    recordings = list(simulate(load_scenario(scenario), seed))
    drives = [list(iter_frames(rec)) for rec in recordings]
    run_tracker(tracker, drives[0][:50])          # the drivers loaded (or compiled)
    pid = os.getpid()
    perf_map = Path(f"/tmp/perf-{pid}.map")
    with tempfile.TemporaryDirectory(prefix="trackfw-perf-") as tmp:
        data = Path(tmp) / "perf.data"
        try:
            n_symbols = write_perf_map(perf_map)
            if not n_symbols:
                raise RuntimeError("no compiled code to map: the drivers were compiled in "
                                   "this process (their machine code is mapped when loaded "
                                   "from numba's cache); run the command again")
            run_tracker(tracker, drives[0])           # warm, before the samples
            recorder = subprocess.Popen(
                ["perf", "record", "-q", "-e", "cpu-clock", "-F", str(frequency), "-p",
                 str(pid), "-o", str(data), "--", "sleep", str(seconds)],
                stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
            passes = 0
            t0 = time.perf_counter()
            while recorder.poll() is None:
                for frames in drives:
                    run_tracker(tracker, frames)
                passes += 1
                if time.perf_counter() - t0 > seconds + 60:   # perf never ended
                    recorder.kill()
            _, err = recorder.communicate()
            if recorder.returncode != 0 or not data.exists():
                raise RuntimeError(f"perf record failed (exit {recorder.returncode}): "
                                   f"{err.strip().splitlines()[-1] if err.strip() else ''}")
            rows = top_symbols(data, top)
        finally:
            perf_map.unlink(missing_ok=True)
    return rows, {"frames": sum(len(f) for f in drives), "drives": len(drives),
                  "passes": passes, "symbols": n_symbols}


def markdown(rows: list[tuple[float, str]], info: dict[str, Any], args: argparse.Namespace,
             command: str | None) -> str:
    lines = [f"# Where tracker={args.tracker}'s frames spend their time", ""]
    if command:
        lines += ["Written by `experiments/runtime/perf_profile.py`; regenerate with:", "",
                  "```bash", command, "```", ""]
    lines += [f"The {info['drives']} simulated {args.scenario} drives of seed {args.seed} "
              f"({info['frames']:,} frames), tracked by `run_tracker` over and over "
              f"({info['passes']} passes) while `perf record` sampled the process's CPU "
              f"clock at {args.frequency} Hz for {args.seconds:g} s. Shares of the "
              "samples; a compiled kernel inlined into another counts in its caller. "
              f"{info['symbols']} symbols of numba's loaded code were mapped.", "",
              "| share % | symbol |", "|---|---|"]
    lines += [f"| {share:.2f} | `{name}` |" for share, name in rows]
    return "\n".join(lines) + "\n"


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--tracker", default="best", help="tracker=NAME as trackfw-run composes it")
    ap.add_argument("--scenario", default="bend", choices=("highway", "bend"),
                    help="the simulated drives to track")
    ap.add_argument("--seconds", type=float, default=15.0, help="how long perf samples")
    ap.add_argument("--frequency", type=int, default=4000, help="samples a second")
    ap.add_argument("--seed", type=int, default=0, help="the drives' seed")
    ap.add_argument("--top", type=int, default=30, help="symbols in the table")
    ap.add_argument("--markdown", type=Path, help="write the table here")
    args = ap.parse_args(argv)
    if not 0 < args.seconds <= 600 or not 1 <= args.frequency <= 20000 or args.top < 1:
        ap.error(f"--seconds must be in (0, 600], --frequency in [1, 20000] and --top >= 1 "
                 f"(got {args.seconds}, {args.frequency}, {args.top})")
    import trackfw

    trackers = sorted(p.stem for p in (Path(trackfw.CONF_DIR) / "tracker").glob("*.yaml"))
    if args.tracker not in trackers:
        ap.error(f"--tracker {args.tracker!r} is not one of conf/tracker: {trackers}")
    missing = [tool for tool in ("perf", "nm") if shutil.which(tool) is None]
    if missing:
        print(f"perf_profile.py: {' and '.join(missing)} not found on PATH (perf: linux-tools, "
              "nm: binutils)", file=sys.stderr)
        return 2
    from trackfw.fast.jit import available

    if not available():
        print("perf_profile.py: numba is absent or disabled (NUMBA_DISABLE_JIT): there is no "
              "compiled code to profile", file=sys.stderr)
        return 2
    from trackfw import ConfigError

    try:
        rows, info = profile(args.tracker, args.scenario, args.seconds, args.seed, args.top,
                             args.frequency)
    except ConfigError as err:
        print(f"perf_profile.py: {err}", file=sys.stderr)
        return 2
    except (RuntimeError, subprocess.CalledProcessError) as err:
        print(f"perf_profile.py: {err}", file=sys.stderr)
        return 1
    command = command_line("experiments/runtime/perf_profile.py", argv)
    text = markdown(rows, info, args, command)
    return publish(text, args.markdown)


if __name__ == "__main__":
    raise SystemExit(main())
