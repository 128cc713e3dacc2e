"""The compute step of the ablations: every sweep of conf/experiment/, collected into
summary.csv and sensors.csv here; then the report step (report.py) writes RESULTS.md.

    python experiments/ablations/run.py                  # all, joblib launcher, 2 jobs
    python experiments/ablations/run.py --only association motion
    python experiments/ablations/run.py --only best --update   # its rows only, the rest kept
    python experiments/ablations/run.py --launcher submitit_local
    python experiments/ablations/report.py               # RESULTS.md again from the CSVs

Each sweep is `trackfw-run experiment=NAME`; its multirun directory is fixed
(multirun/ablations/NAME), so re-running after an interruption resumes: finished jobs are
skipped. Then `trackfw.cli.collect` (what `trackfw-collect` prints) gives the summary:
one row per sweep, configuration and scenario.
"""

from __future__ import annotations

import sys as _sys
from pathlib import Path as _Path

if __package__ in (None, ""):     # run as a file: the repository's experiments package
    _sys.path.insert(0, str(_Path(__file__).resolve().parents[2]))

import argparse
import subprocess
import sys
from pathlib import Path

from experiments.ablations import report
from trackfw.cli.collect import collect, summary_table

ROOT = Path(__file__).resolve().parents[2]
HERE = Path(__file__).resolve().parent
EXPERIMENTS = ["association", "motion", "management", "ego", "process_noise", "gating",
               "velocity", "sensors", "best", "deferred"]


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("--only", nargs="*", default=None, help="experiments to run (default all)")
    ap.add_argument("--launcher", default=None, help="hydra/launcher option (default: joblib)")
    ap.add_argument("--multirun-root", default=str(ROOT / "multirun" / "ablations"))
    ap.add_argument("--collect-only", action="store_true")
    ap.add_argument("--update", action="store_true",
                    help="replace only the --only experiments' rows of summary.csv (the "
                         "others are kept from the file)")
    ap.add_argument("--extra", nargs="*", default=[], help="extra overrides for every job")
    args = ap.parse_args(argv)
    names = args.only or EXPERIMENTS
    root = Path(args.multirun_root)
    if not args.collect_only:
        for name in names:
            exe = Path(sys.executable).parent / "trackfw-run"
            cmd = [str(exe) if exe.exists() else "trackfw-run", f"experiment={name}",
                   f"hydra.sweep.dir={root / name}", *args.extra]
            if args.launcher:
                cmd.append(f"hydra/launcher={args.launcher}")
            print("+", " ".join(cmd), flush=True)
            rc = subprocess.call(cmd, cwd=ROOT)
            if rc:
                return rc
    tables = collect([root / n for n in names if (root / n).is_dir()])
    m = tables["metrics"]
    sensors = m[m["source"] != "fusion"].drop_duplicates(["scenario", "source", "component"])
    summary = summary_table(tables)
    if args.update:     # the raw sensors do not depend on the tracker: sensors.csv stays
        import pandas as pd
        kept = pd.read_csv(HERE / "summary.csv")
        summary = pd.concat([kept[~kept["experiment"].isin(names)], summary],
                            ignore_index=True)
        summary = summary.sort_values("experiment", kind="stable").reset_index(drop=True)
    else:
        sensors.drop(columns=["experiment", "config", "job"]).to_csv(HERE / "sensors.csv",
                                                                     index=False)
    summary.to_csv(HERE / "summary.csv", index=False)
    report.main(HERE)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
