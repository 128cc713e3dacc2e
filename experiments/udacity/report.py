"""The report step of the Udacity benchmark: results.csv, ctrv.csv, sweep.csv,
neighbourhood.csv and run.json -> RESULTS.md.

    python experiments/udacity/report.py     # or: python -m experiments.udacity.report

``run.py`` (the compute step) writes those tables beside RESULTS.md and ends by calling
this; ``--no-sweep`` runs write no sweep.csv or neighbourhood.csv, and the report then
has no search section.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from experiments.tables import require

HERE = Path(__file__).resolve().parent
COMPONENTS = ("px", "py", "vx", "vy")


def rmse_of(row: pd.Series, suffix: str = "") -> np.ndarray:
    """The RMSE of px, py, vx, vy of one row of results.csv (``suffix="_after"``: without
    the initial transient)."""
    return row[[f"{c}{suffix}" for c in COMPONENTS]].to_numpy(dtype=np.float64)


def _fmt(v: np.ndarray) -> str:
    return " | ".join(f"{x:.4f}" for x in v)


def cli_paragraph(run: dict[str, Any]) -> str:
    """The paragraph on ``trackfw-run tracker=udacity`` (run.py's ``cli_check``)."""
    c = run["cli"]
    same_config, CLI_CONFIG, BEST_NAME = c["same_config"], run["cli_config"], run["best_name"]
    rmse, here, diff = np.array(c["rmse"]), np.array(c["here"]), c["max_difference"]
    return (
        "```bash\n"
        "trackfw-convert udacity data/udacity/obj_pose-laser-radar-synthetic-input.txt "
        "/tmp/udacity\n"
        f"trackfw-run data.path=/tmp/udacity tracker={CLI_CONFIG}\n"
        "```\n\n"
        f"`conf/tracker/{CLI_CONFIG}.yaml` holds the tuned values; the tracker trackfw-run "
        f"composes from it is {'identical to' if same_config else '**not** the same as'} "
        f"the `{BEST_NAME}` setup of this run. Its `tracks.parquet` has {c['rows']} rows "
        f"({'one per line' if c['one_per_line'] else 'not one per line'}; "
        f"the track is confirmed at birth, `confirm_hits: 1`); over those lines, "
        f"against the log's ground truth: {_fmt(rmse)} (px, py, vx, vy; this run's "
        f"estimates on the same lines: {_fmt(here)}, largest difference {diff:.1e}). "
        f"trackfw-run's own metrics (the paper's target matching) do not apply to this "
        f"log: RMSE as the projects compute it is what this script reports.")


def write_results(out: Path, run: dict[str, Any], results: pd.DataFrame, ctrv: pd.DataFrame,
                  tuning: tuple[pd.DataFrame, pd.DataFrame] | None) -> None:
    """Write RESULTS.md: the reproduction, every run, the comparison, the sweep."""
    CLASSIC_PUBLISHED = np.array(run["classic_published"])
    BEST_PUBLISHED = np.array(run["best_published"])
    BEST_NAME, PROCESS_NAME = run["best_name"], run["process_name"]
    TRANSIENT_S, SHORT, GRID = run["transient_s"], run["short"], run["grid"]
    seconds, emp = run["elapsed_s"], run["empirical_noise"]
    fused = results[results["run"] == "fused"].set_index("setup")
    classic = rmse_of(fused.iloc[0])
    best_fused, proc = fused.loc[BEST_NAME], fused.loc[PROCESS_NAME]
    cli = cli_paragraph(run)
    lines = [
        "# The Udacity lidar/radar fusion benchmark",
        "",
        "Regenerate (writes this file and its tables: `results.csv`, `ctrv.csv`, `sweep.csv`, "
        "`neighbourhood.csv`, `run.json`; about 3 to 4 min on a shared 2-core machine; "
        "`--no-sweep --out DIR/RESULTS.md`, the fixed configurations only, 20 s; "
        "`python experiments/udacity/report.py`: this file again from the tables):",
        "",
        "```bash",
        "python experiments/udacity/run.py",
        "```",
        "",
        f"Environment: {run['environment']}. Deterministic: no random numbers anywhere; run "
        f"time here {seconds:.0f} s.",
        "",
        "Data: `data/udacity/obj_pose-laser-radar-synthetic-input.txt` (Udacity, MIT; "
        "500 lines, 250 lidar and 250 radar, one every 50 ms, one target on a figure "
        "eight), converted by `trackfw-convert udacity` into a recording (sensors at rest "
        "at the origin) and run through `trackfw.Tracker` with one never-deleted track. "
        "RMSE as the Udacity projects compute it: the estimate after each measurement "
        "against the ground truth of that line, over every line the run used (500 fused, "
        "250 for a single sensor), the initialising line included. NIS band: fraction of "
        "updates with NIS in 0.352..7.815 (radar, 3 dof) or 0.103..5.991 (lidar, 2 dof), "
        "the 5th to 95th percentiles, so about 90 % for a consistent filter. How it is "
        "computed and why: docs/nonlinear.md.",
        "",
        "## Reproduction of the classic constant-velocity EKF",
        "",
        "| | px | py | vx | vy |",
        "|---|---|---|---|---|",
        f"| published | {_fmt(CLASSIC_PUBLISHED)} |",
        f"| trackfw, CV EKF classic | {_fmt(classic)} |",
        f"| difference | {_fmt(classic - CLASSIC_PUBLISHED)} |",
        "",
        "Classic settings: `ConstantVelocity(process_noise='discrete_white_noise', "
        "accel_noise_psd=9)` (Udacity's `noise_ax = noise_ay = 9` with "
        "`Q = [[dt^4/4, dt^3/2], [dt^3/2, dt^2]] * 9` per axis, filterpy's "
        "`Q_discrete_white_noise`), lidar `R = diag(0.0225, 0.0225)`, radar "
        "`R = diag(0.09, 0.0009, 0.09)`, `PolarRadar(method='ekf')`, the first measurement "
        "initialises the state (a lidar one: `(px, py, 0, 0)`) with "
        "`P0 = diag(1, 1, 1000, 1000)`. With trackfw's own initiation instead "
        "(`P0 = diag(R_lidar, 1000, 1000)`) the same filter gives the row "
        "'CV EKF, trackfw initiation' below: the initial position variance alone moves "
        "vy by 0.018.",
        "",
        "## All runs",
        "",
        "| setup | run | px | py | vx | vy | radar NIS in band | lidar NIS in band | "
        "radar NIS mean |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for _, r in results.iterrows():
        band = {s: (f"{r[f'{s}_nis_in_band'] * 100:.1f} %"
                    if np.isfinite(r[f"{s}_nis_in_band"]) else "-") for s in ("radar", "lidar")}
        nis_mean = f"{r['radar_nis_mean']:.2f}" if np.isfinite(r["radar_nis_mean"]) else "-"
        lines.append(f"| {r['setup']} | {r['run']} | {_fmt(rmse_of(r))} | {band['radar']} | "
                     f"{band['lidar']} | {nis_mean} |")
    lines += ["", "Setups:", ""]
    for name, note in run["setups"].items():
        lines.append(f"- **{name}**: {note}")
    lines += [
        "",
        f"Without the initial transient (lines at t >= {TRANSIENT_S:g} s; the filters "
        "start at zero velocity when the first line is a lidar one, as in the fused and "
        "lidar-only runs, whereas the radar-only run starts from the range rate along "
        "the bearing, so its first velocity error is about 1 m/s instead of 5.2):",
        "",
        "| setup | run | px | py | vx | vy |",
        "|---|---|---|---|---|---|",
    ]
    for _, r in results.iterrows():
        lines.append(f"| {r['setup']} | {r['run']} | {_fmt(rmse_of(r, '_after'))} |")
    wins = rmse_of(best_fused) < BEST_PUBLISHED
    searched = tuning is not None
    lines += [
        "",
        "## Against the best published causal result",
        "",
        "| | px | py | vx | vy | worst ratio | radar NIS in band |",
        "|---|---|---|---|---|---|---|",
        f"| best published (CTRV UKF) | {_fmt(BEST_PUBLISHED)} | 1 | |",
        f"| trackfw CT UKF, tuned process noise, the log's measurement noise | "
        f"{_fmt(rmse_of(proc))} | {proc['worst_ratio']:.4f} | "
        f"{proc['radar_nis_in_band'] * 100:.1f} % |",
        f"| **trackfw CT UKF, tuned** (`tracker=udacity`) | {_fmt(rmse_of(best_fused))} | "
        f"{best_fused['worst_ratio']:.4f} | {best_fused['radar_nis_in_band'] * 100:.1f} % |",
        "| better than published | " + " | ".join("yes" if w else "**no**" for w in wins)
        + " | | |",
        "",
    ]
    if wins.all():
        lines.append("trackfw's best configuration beats the best published causal result on "
                     "all four components (worst ratio "
                     f"{best_fused['worst_ratio']:.4f}).")
    else:
        lines.append(
            f"trackfw's best does **not** beat the best published result on all four "
            f"(worst ratio {best_fused['worst_ratio']:.4f}): it misses "
            + ", ".join(c for c, w in zip(COMPONENTS, wins, strict=True) if not w) + ".")
    lines += [
        "",
        "**What was tuned, on what.** Everything on this same log (the only one; an "
        "in-sample tuning, as the published numbers are), minimising the worst ratio "
        "`max_i RMSE_i / best_published_i` of the fused run, "
        + ("by the search below" if searched else
           "by the search of `run.py` (this run skipped it, `--no-sweep`, and used its last "
           "choices, `PROCESS_ONLY` and the defaults of `CTParams`)")
        + f". Tuned: the acceleration PSD q_a ((m/s^2)^2/Hz per axis, continuous white "
        f"noise), the turn-rate PSD q_w ((rad/s^2)^2/Hz), the velocity variance at birth "
        f"P0_v ((m/s)^2) and the turn-rate variance at birth P0_w ((rad/s)^2, "
        f"`ConstantTurn.birth_var`), and the **measurement noise the filter assumes**: "
        f"the lidar std sd_lidar (m, both axes) and the radar stds sd_r (m), sd_az (rad), "
        f"sd_rr (m/s). The chosen values ({run['best']}) are not the log's noise: the "
        f"log's stated stds are 0.15 m; 0.3 m, 0.03 rad, 0.3 m/s, and the measurements "
        f"of the log against its ground truth have stds {emp['lidar_x']:.3f} m, "
        f"{emp['lidar_y']:.3f} m (lidar x, y), {emp['range']:.3f} m, "
        f"{emp['azimuth']:.4f} rad, {emp['range_rate']:.3f} m/s (radar). The tuned filter "
        f"trusts the azimuth more than its noise warrants and the range and range rate "
        f"less, which makes up for what a Cartesian constant-turn model gets wrong about "
        f"this target (the published CTRV model has noise on the speed and the yaw "
        f"acceleration instead); the price is consistency: "
        f"{best_fused['radar_nis_in_band'] * 100:.1f} % of the radar NIS in the 90 % band "
        f"(mean {best_fused['radar_nis_mean']:.2f} for 3 dof), against "
        f"{proc['radar_nis_in_band'] * 100:.1f} % with the log's noise. Not tuned: the "
        f"UKF's sigma points (alpha = 1, beta = 2, kappa = 0), the model (one constant-turn "
        f"model; no smoothing: every estimate uses the lines up to its own). "
        f"With the log's measurement noise, tuning the process noise alone gives the row "
        f"above, which misses px and py.",
    ]
    lines += ["", "## The best configuration from the command line", "", cli]
    lines += [
        "",
        "## Reference: a CTRV UKF outside trackfw",
        "",
        "`experiments/udacity/ctrv.py`, plain numpy: the Udacity UKF project's filter "
        "(state `[px, py, v, yaw, yaw_rate]`, augmented sigma points, "
        "`lambda = 3 - n_aug`, initialised from the first lidar line with "
        "`v = yaw = yaw_rate = 0`), fused run, same scoring.",
        "",
        "| P0 | std_a | std_yawdd | px | py | vx | vy | worst ratio |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for _, r in ctrv.iterrows():
        lines.append(f"| {r['P0']} | {r['std_a']:g} | {r['std_yawdd']:g} | "
                     f"{_fmt(r[list(COMPONENTS)].to_numpy(float))} | {r['worst_ratio']:.4f} |")
    if tuning is not None:
        evals, neigh = tuning
        cols = [*SHORT, *COMPONENTS, "worst_ratio", "radar_nis_in_band"]

        def row(r: pd.Series, first: list[str]) -> str:
            return "| " + " | ".join(
                [f"{r[c]}" for c in first]
                + [f"{r[c]:g}" if c in SHORT else f"{r[c]:.4f}" for c in cols]) + " |"

        stages = evals.groupby("stage", sort=False).size()
        lines += [
            "",
            f"## The search ({len(evals)} CT UKF runs, fused, "
            f"{len(evals.drop(columns=['stage', 'evaluation']).drop_duplicates())} distinct)",
            "",
            "Three stages, each a run of the fused log per setting "
            "(`experiments/udacity/run.py`: `search`, `grid`):",
            "",
            f"1. **{stages.index[0]}** ({stages.iloc[0]} runs): a greedy search on the "
            "lattice `LADDERS` over q_a, q_w, P0_v, P0_w, from "
            f"{run['search_start']} (mid-ladder, the log's measurement noise): for each "
            "parameter in turn, step to the neighbouring rung that lowers the worst ratio "
            "and keep stepping while it does; repeat until no one-rung move lowers it.",
            f"2. **{stages.index[1]}** ({stages.iloc[1]} runs): every combination of "
            + ", ".join(f"{SHORT[k]} in {{{', '.join(f'{v:g}' for v in vals)}}}"
                        for k, vals in GRID.items())
            + ", the rest at stage 1's choice (the greedy search alone stalls where px "
            "and py are both binding, since one parameter at a time trades one against "
            "the other).",
            f"3. **{stages.index[2]}** ({stages.iloc[2]} runs): the greedy search of "
            "stage 1 over all eight parameters, from stage 2's best.",
            "",
            "Best 12 settings:",
            "",
            "| stage | " + " | ".join(cols) + " |",
            "|" + "---|" * (len(cols) + 1),
        ]
        top = evals.sort_values("worst_ratio", kind="stable").drop_duplicates(list(SHORT))
        for _, r in top.head(12).iterrows():
            lines.append(row(r, ["stage"]))
        lines += [
            "",
            "Every one-rung neighbour of the choice (each parameter one rung down and up "
            "the ladder, the others at the choice; all worse, so the choice is a local "
            "minimum of the lattice):",
            "",
            "| parameter | value | px | py | vx | vy | worst_ratio | radar_nis_in_band |",
            "|---|---|---|---|---|---|---|---|",
        ]
        for _, r in neigh.iterrows():
            lines.append(f"| {SHORT[r['parameter']]} | {r['value']:g} | "
                         + " | ".join(f"{r[c]:.4f}" for c in
                                      [*COMPONENTS, "worst_ratio", "radar_nis_in_band"])
                         + " |")
        lines += ["", "Every run of the search, in order: `experiments/udacity/sweep.csv`."]
    lines.append("")
    out.write_text("\n".join(lines))


def main(out: Path = HERE / "RESULTS.md") -> Path:
    """``out`` (RESULTS.md) from the tables beside it."""
    d = out.parent
    require(d, ("run.json", "results.csv", "ctrv.csv"), "python experiments/udacity/run.py")
    run = json.loads((d / "run.json").read_text())
    tuning = ((pd.read_csv(d / "sweep.csv"), pd.read_csv(d / "neighbourhood.csv"))
              if run["searched"] else None)
    write_results(out, run, pd.read_csv(d / "results.csv"), pd.read_csv(d / "ctrv.csv"),
                  tuning)
    print(f"wrote {out}")
    return out


if __name__ == "__main__":
    main()
