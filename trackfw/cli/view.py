"""``trackfw-view``: a finished ``trackfw-run`` directory as a rerun recording.

::

    trackfw-view outputs/2026-12-16/17-00-00              # writes RUN_DIR/scene.rrd
    trackfw-view RUN_DIR --run highway-01 --out scene.rrd
    rerun RUN_DIR/scene.rrd                               # opens it in the viewer

Reads the run's ``tracks.parquet``, ``ground_truth.parquet``, ``gospa.parquet`` and
``config.yaml``; the detections and the ego path come from the run's recordings, loaded
again from ``data.path`` or simulated again from the config's scenario and seed (the
simulator is deterministic), with the config's faults injected again. Writes the scene of
one run (default the first) with :func:`trackfw.viz.write_scene` (docs/viewer.md). A
missing file, an unknown run or a missing rerun SDK prints ``trackfw-view: error:
<message>`` on one line and exits with status 2.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any, NoReturn

from trackfw.errors import TrackfwError

PROG = "trackfw-view"


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> NoReturn:
        print(f"{PROG}: error: {message} (see {PROG} --help)", file=sys.stderr)
        sys.exit(2)


def recordings_of(config: dict[str, Any]) -> list[Any]:
    """The recordings a run with this composed config tracked (before its faults)."""
    data = config.get("data") or {}
    if data.get("path"):
        from trackfw.pipeline import load_recordings

        return load_recordings(Path(str(data["path"])),
                               on_invalid_rows=data.get("on_invalid_rows", "error"),
                               min_score=data.get("min_score"))
    from trackfw.simulate import scenario_from_config, simulate

    return simulate(scenario_from_config(config.get("scenario") or {}), int(config["seed"]))


def view(run_dir: Path, out: Path | None = None, run: str | None = None) -> Path:
    """Write the scene of ``run`` (default the first) of ``run_dir``; returns the file."""
    import pandas as pd
    import yaml

    from trackfw.viz import require_rerun, write_scene

    require_rerun()
    files = {n: run_dir / n for n in ("config.yaml", "tracks.parquet",
                                      "ground_truth.parquet", "gospa.parquet")}
    for name, f in files.items():
        if not f.is_file():
            raise TrackfwError(f"{f}: no such file (not a finished trackfw-run directory: "
                               f"it needs {name})")
    config = yaml.safe_load(files["config.yaml"].read_text())
    tracks = pd.read_parquet(files["tracks.parquet"])
    runs = list(dict.fromkeys(tracks["run"].astype(str)))
    name = run if run is not None else (runs[0] if runs else "")
    if name not in runs:
        raise TrackfwError(f"--run: {name!r} is not a run of {run_dir} (runs: {runs})")
    recs = recordings_of(config)
    if config.get("faults"):
        from trackfw.faults import from_config, inject

        recs, _ = inject(recs, from_config(config["faults"]), seed=int(config["seed"]))
    rec = next((r for r in recs if r.name == name), None)
    if rec is None:
        raise TrackfwError(f"{run_dir}: its recordings have no run {name!r} "
                           f"(found {[r.name for r in recs]})")
    truth = pd.read_parquet(files["ground_truth.parquet"])
    gospa = pd.read_parquet(files["gospa.parquet"])
    return write_scene(out or run_dir / "scene.rrd", tracks[tracks["run"] == name],
                       truth[truth["run"] == name], rec,
                       gospa[(gospa["run"] == name) & (gospa["source"] == "fusion")])


def main(argv: list[str] | None = None) -> int:
    """Console entry point (``trackfw-view RUN_DIR [--run NAME] [--out FILE.rrd]``)."""
    ap = _Parser(prog=PROG, description="A trackfw-run directory as a rerun recording "
                                        "(detections, tracks with ids, velocities and "
                                        "covariance ellipses, truth, ego path, metrics).")
    ap.add_argument("run_dir", type=Path, help="a finished trackfw-run output directory")
    ap.add_argument("--run", default=None, help="which run (recording) of it; default the first")
    ap.add_argument("--out", type=Path, default=None, help="the .rrd file; default "
                                                           "RUN_DIR/scene.rrd")
    args = ap.parse_args(argv)
    try:
        path = view(args.run_dir, args.out, args.run)
    except TrackfwError as err:
        print(f"{PROG}: error: {err}", file=sys.stderr)
        return 2
    print(f"wrote {path} (open it with: rerun {path})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
