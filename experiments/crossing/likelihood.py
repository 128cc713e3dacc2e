"""Is the true history the likeliest? The crossing runs' track swaps against the model.

    python experiments/crossing/likelihood.py          # writes likelihood.csv, likelihood.md

A deferred-decision tracker (``mht``, ``pmbm``) keeps the association histories it
cannot yet tell apart and, in the end, reports the likeliest under its own model (the
constant-velocity motion with ``accel_noise_psd`` q, the sensor's noise, P_D and the
clutter density). If a swapped history is likelier than the true one, a tracker that
finds the likeliest history swaps: no pruning setting, N-scan window or number of
hypotheses removes that swap. This measures, for every run of ``run.py`` (same seeds,
same detections), the log-likelihood of the true labelling of the detections (each
target's detections to its own track) and of every swapped labelling (the two targets'
detections exchanged from frame ``tau`` on, for every ``tau``): two Kalman filters with
the trackers' motion and sensor models, born at their first detection as the trackers'
births (``x = z``, velocity variance ``unmeasured_var``), the sum of ``log N(z; H x, S)``
over their updates. The labellings have the same detections on tracks, misses and
clutter in every frame, so the detection, miss and clutter terms of the trackers'
scores are the same and cancel: the difference is the motion and sensor model's alone.
Then the likeliest labelling of all (a beam search, ``--beam`` hypotheses, over who takes
which of the two targets' detections in every frame): whether it ends swapped.
"""

from __future__ import annotations

import sys as _sys
from pathlib import Path as _Path

if __package__ in (None, ""):     # run as a file: the repository's experiments package
    _sys.path.insert(0, str(_Path(__file__).resolve().parents[2]))

import argparse
import time
from pathlib import Path

import numpy as np
import pandas as pd

from experiments.crossing.run import (
    CONDITIONS,
    SCENARIOS,
    crossing,
    make_frames,
    side_by_side,
)
from trackfw.motion import ConstantVelocity

HERE = Path(__file__).resolve().parent
UNMEASURED_VAR = 25.0      # the trackers' LinearSensor(unmeasured_var=25.0): a birth's velocity


class Filter:
    """One Kalman filter with the trackers' models, born at its first detection (which
    scores nothing, as a birth); ``ll`` sums ``log N(z; H x, S)`` of its updates."""

    def __init__(self, dt: float, q: float, R: np.ndarray) -> None:
        cv = ConstantVelocity(process_noise="continuous_white_noise", accel_noise_psd=q)
        self.F, self.Q = cv.transition(dt), cv.noise(dt)
        self.R = R
        self.x: np.ndarray | None = None
        self.P = np.zeros((4, 4))
        self.ll = 0.0

    def copy(self) -> Filter:
        out = object.__new__(Filter)
        out.__dict__.update(self.__dict__)
        return out

    def step(self, z: np.ndarray | None) -> None:
        """Frame ``k``: the prediction, then the update by ``z`` (or none)."""
        F, R = self.F, self.R
        if self.x is not None:
            self.x, self.P = F @ self.x, F @ self.P @ F.T + self.Q
        if z is None:
            return
        if self.x is None:
            self.x = np.array([z[0], z[1], 0.0, 0.0])
            self.P = np.diag([R[0, 0], R[1, 1], UNMEASURED_VAR, UNMEASURED_VAR])
            return
        P = self.P
        S = P[:2, :2] + R
        y = z - self.x[:2]
        Si = np.linalg.inv(S)
        self.ll += -0.5 * (y @ Si @ y + np.log(np.linalg.det(S)) + 2 * np.log(2 * np.pi))
        K = P[:, :2] @ Si
        self.x = self.x + K @ y
        IKH = np.eye(4)
        IKH[:, :2] -= K
        self.P = IKH @ P @ IKH.T + K @ R @ K.T


def log_likelihood(z_of: list[np.ndarray | None], dt: float, q: float,
                   R: np.ndarray) -> float:
    """The log-likelihood of one filter fed ``z_of[k]`` (or nothing) at frame ``k``."""
    return continued(Filter(dt, q, R), z_of)


def prefixes(z_of: list[np.ndarray | None], dt: float, q: float,
             R: np.ndarray) -> list[Filter]:
    """The filter after each prefix ``z_of[:k]``, ``k = 0 .. len``."""
    f = Filter(dt, q, R)
    out = [f.copy()]
    for z in z_of:
        f.step(z)
        out.append(f.copy())
    return out


def continued(f: Filter, z_of: list[np.ndarray | None]) -> float:
    """The log-likelihood of ``f`` fed on with ``z_of``."""
    g = f.copy()
    for z in z_of:
        g.step(z)
    return g.ll


def best_history(own: list[list[np.ndarray | None]], dt: float, q: float, R: np.ndarray,
                 beam: int) -> tuple[float, bool]:
    """The likeliest labelling of the two targets' detections (clutter left out) by a
    beam search: in each frame every hypothesis branches on who takes which detection
    (both ways when both are detected, either track when one is), and the ``beam``
    likeliest hypotheses are kept. Returns its log-likelihood and whether it ends
    swapped (the track born on target 0 holding target 1's last detection)."""
    # a hypothesis: (ll, filter born on target 0, on target 1, whose detection each got last)
    hyps: list[tuple[float, Filter, Filter, int, int]] = [
        (0.0, Filter(dt, q, R), Filter(dt, q, R), 0, 1)]
    for k in range(len(own[0])):
        z0, z1 = own[0][k], own[1][k]
        nxt: list[tuple[float, Filter, Filter, int, int]] = []
        for _, a, b, la, lb in hyps:
            options: list[tuple[np.ndarray | None, np.ndarray | None, int, int]] = []
            if a.x is None or b.x is None:     # before both births: each its own target's
                options.append((z0, z1, la if z0 is None else 0, lb if z1 is None else 1))
            elif z0 is not None and z1 is not None:
                options += [(z0, z1, 0, 1), (z1, z0, 1, 0)]
            elif z0 is not None or z1 is not None:
                z, who = (z0, 0) if z0 is not None else (z1, 1)
                options += [(z, None, who, lb), (None, z, la, who)]
            else:
                options.append((None, None, la, lb))
            for za, zb, na, nb in options:
                a2, b2 = a.copy(), b.copy()
                a2.step(za)
                b2.step(zb)
                nxt.append((a2.ll + b2.ll, a2, b2, na, nb))
        nxt.sort(key=lambda h: -h[0])
        hyps = nxt[:beam]
    ll, _, _, la, _ = hyps[0]
    return ll, la != 0


def run_likelihoods(scenario: str, condition: str, seed: int, q: float,
                    gap_m: float, offset_m: float, beam: int) -> dict[str, object]:
    """The true labelling's and the best swapped labelling's log-likelihood of one run."""
    scn = side_by_side(gap_m) if scenario == "side_by_side" else crossing(offset_m)
    cond = CONDITIONS[condition]
    rng = np.random.default_rng([seed, SCENARIOS.index(scn.name)])   # as run.py's run_one
    frames, _ = make_frames(scn, cond, rng)
    dt = float(frames[1].t - frames[0].t)
    R = np.diag([cond.sigma_x_m ** 2, cond.sigma_y_m ** 2])
    own: list[list[np.ndarray | None]] = [[], []]
    for f in frames:
        for target in (0, 1):
            rows = np.flatnonzero(f.object_id == target)
            own[target].append(f.z[rows[0]] if rows.size else None)
    true_ll = log_likelihood(own[0], dt, q, R) + log_likelihood(own[1], dt, q, R)
    best_swap, best_tau = -np.inf, -1
    head = [prefixes(own[0], dt, q, R), prefixes(own[1], dt, q, R)]
    for tau in range(1, len(frames)):
        ll = continued(head[0][tau], own[1][tau:]) + continued(head[1][tau], own[0][tau:])
        if ll > best_swap:
            best_swap, best_tau = ll, tau
    map_ll, map_swapped = best_history(own, dt, q, R, beam)
    return {"scenario": scenario, "condition": condition, "seed": seed,
            "true_ll": true_ll, "best_swap_ll": best_swap,
            "best_swap_t_s": float(frames[best_tau].t),
            "swap_likelier": bool(best_swap > true_ll),
            "map_ll": map_ll, "map_swapped": bool(map_swapped)}


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    p.add_argument("--seeds", type=int, default=20, help="runs per cell (run.py's seeds)")
    p.add_argument("--conditions", nargs="+", default=["noisy"], choices=list(CONDITIONS),
                   help="conditions of run.py (default noisy: issue 18's)")
    p.add_argument("--beam", type=int, default=100,
                   help="hypotheses kept by the search for the likeliest history")
    p.add_argument("--q", type=float, default=2.0, help="accel_noise_psd, m^2/s^3 (run.py's)")
    p.add_argument("--gap", type=float, default=2.5, help="side-by-side gap, m (run.py's)")
    p.add_argument("--crossing-offset", type=float, default=0.5,
                   help="crossing offset, m (run.py's)")
    p.add_argument("--out", type=Path, default=HERE, help="output directory")
    args = p.parse_args(argv)
    if args.seeds < 1 or args.beam < 1:
        p.error(f"--seeds and --beam must be >= 1, got {args.seeds}, {args.beam}")
    start = time.perf_counter()
    rows = [run_likelihoods(scn, cond, seed, args.q, args.gap, args.crossing_offset,
                            args.beam)
            for cond in args.conditions for scn in SCENARIOS for seed in range(args.seeds)]
    table = pd.DataFrame(rows)
    args.out.mkdir(parents=True, exist_ok=True)
    table.to_csv(args.out / "likelihood.csv", index=False)
    table["map_gain"] = table["map_ll"] - table["true_ll"]
    counts = table.groupby(["condition", "scenario"], sort=False).agg(
        runs=("seed", "size"), swap_likelier=("swap_likelier", "sum"),
        map_swapped=("map_swapped", "sum"),
        map_swapped_seeds=("seed", lambda s: " ".join(
            str(v) for v in s[table.loc[s.index, "map_swapped"]])),
        map_gain=("map_gain", "median")).reset_index()
    options = "" if args.seeds == 20 else f" --seeds {args.seeds}"
    if args.conditions != ["noisy"]:
        options += " --conditions " + " ".join(args.conditions)
    for flag, value, default in (("--q", args.q, 2.0), ("--gap", args.gap, 2.5),
                                 ("--beam", args.beam, 100),
                                 ("--crossing-offset", args.crossing_offset, 0.5)):
        if value != default:
            options += f" {flag} {value:g}"
    lines = ["# Crossing runs: is the true history the likeliest under the model?", "",
             "Written by `experiments/crossing/likelihood.py` (likelihood.csv, this file); "
             "regenerate with:", "", "```bash",
             f"python experiments/crossing/likelihood.py{options}", "```", "",
             f"q = {args.q:g} m^2/s^3 (run.py's trackers), side-by-side gap {args.gap:g} m, "
             f"crossing offset {args.crossing_offset:g} m, the detections of run.py's seeds "
             f"0-{args.seeds - 1}, beam {args.beam}; {time.perf_counter() - start:.0f} s.",
             "",
             "Two Kalman filters with the trackers' motion and sensor models, one born on "
             "each target's first detection, scored by the sum of log N(z; H x, S) of their "
             "updates over the run (the module docstring says how). *Single swap likelier*: "
             "runs in which exchanging the two targets' detections from some frame on scores "
             "higher than the true labelling. *Likeliest history swapped*: runs in which the "
             "likeliest labelling of the two targets' detections (a beam search over who "
             "takes which detection, every frame; clutter left out) ends with each track on "
             "the other target: a tracker that reports the likeliest history under these "
             "models swaps there, whatever its pruning. *Gain*: the median log-likelihood "
             "of that history above the true one (local exchanges of the noisy detections "
             "while the targets are close fit the models better than the truth).", "",
             "| condition | scenario | runs | single swap likelier | likeliest history "
             "swapped | seeds | gain (nats) |", "|---|---|---|---|---|---|---|"]
    lines += [f"| {r.condition} | {r.scenario} | {r.runs} | {r.swap_likelier} | "
              f"{r.map_swapped} | {str(r.map_swapped_seeds or '-')} | {r.map_gain:.1f} |"
              for r in counts.itertuples()]
    (args.out / "likelihood.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
