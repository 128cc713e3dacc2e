"""Which block of the state the one-hour drive's NEES excess is in (a diagnosis).

    python experiments/correlated/nees_blocks.py                 # nees_blocks.csv
    python experiments/correlated/nees_blocks.py --mean-square   # nees_blocks_mean_square.csv

(about 2 min each)
The tracker of ``hour.py`` (the robust configuration with every noise from the separate
calibration drive, error states along / across the line of sight) on the first
``--minutes`` (default 10) of the same drive (seed 0, same traffic); the fused target
as there (the nearest non-static reported track within 4 m of the ground truth). Per
block of ``x, y, vx, vy`` (all, position, velocity, each component): the mean of
``e_b^T P_bb^-1 e_b`` (its degrees of freedom for a consistent filter), the error's mean,
its mean square and the tracker's mean reported variance.
"""

from __future__ import annotations

import sys as _sys
from pathlib import Path as _Path

if __package__ in (None, ""):     # run as a file: the repository's experiments package
    _sys.path.insert(0, str(_Path(__file__).resolve().parents[2]))

import argparse
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from experiments.correlated.hour import calibrated_tracker
from experiments.reliability.long_run import drive, fused_target
from experiments.reliability.suite import CALIBRATION_S

HERE = Path(__file__).resolve().parent
BLOCKS = {"x, y, vx, vy": [0, 1, 2, 3], "x, y": [0, 1], "vx, vy": [2, 3], "x": [0],
          "y": [1], "vx": [2], "vy": [3]}


def target_errors(tracker: Any, rec: Any) -> tuple[np.ndarray, np.ndarray]:
    """Errors (K, 4) and reported covariances (K, 4, 4) of the fused target
    (:func:`experiments.reliability.long_run.fused_target`, frame by frame)."""
    from trackfw.recording import ground_truth, iter_frames
    from trackfw.tracks import TENTATIVE

    ft = np.sort(rec.frames["t"].to_numpy(dtype=np.float64), kind="stable")
    gt = np.asarray(ground_truth(rec, ft), dtype=np.float64)
    state = tracker.initial_state()
    errors, covariances = [], []
    for k, frame in enumerate(iter_frames(rec)):
        state = tracker.update(state, frame)
        found = fused_target(tracker, state.tracks.take(state.tracks.status != TENTATIVE),
                             frame, gt[k])
        if found is not None:
            errors.append(found[0])
            covariances.append(found[1])
    return np.array(errors), np.array(covariances)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("--minutes", type=float, default=10.0)
    ap.add_argument("--mean-square", action="store_true",
                    help="as hour.py --mean-square")
    args = ap.parse_args(argv)
    tracker, _ = calibrated_tracker(drive(CALIBRATION_S, False, 1),
                                    equivalent_white=not args.mean_square)
    E, P = target_errors(tracker, drive(60.0 * args.minutes, False, 0))
    rows = []
    for name, idx in BLOCKS.items():
        e, S = E[:, idx], P[:, idx][:, :, idx]
        nees = np.einsum("ni,ni->n", e, np.linalg.solve(S, e[..., None])[..., 0])
        rows.append({"block": name, "dof": len(idx), "nees_mean": float(nees.mean()),
                     "error_mean": ", ".join(f"{v:.3g}" for v in e.mean(axis=0)),
                     "error_mean_square": ", ".join(f"{v:.3g}" for v in (e * e).mean(axis=0)),
                     "reported_var": ", ".join(f"{v:.3g}" for v in
                                               np.diagonal(S, axis1=1, axis2=2).mean(axis=0)),
                     "frames": len(E), "minutes": args.minutes,
                     "N_S without error states": "mean square" if args.mean_square
                     else "equivalent white"})
    name = "nees_blocks_mean_square.csv" if args.mean_square else "nees_blocks.csv"
    pd.DataFrame(rows).to_csv(HERE / name, index=False)
    print(pd.DataFrame(rows).to_string(index=False))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
