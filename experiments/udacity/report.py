"""The report step of the Udacity benchmark: results.csv, ctrv.csv, sweep.csv,
sensitivity.csv and run.json -> RESULTS.md.

    python experiments/udacity/report.py     # or: python -m experiments.udacity.report

``run.py`` (the compute step) writes those tables beside RESULTS.md and ends by calling
this; ``--no-sweep`` runs write no sweep.csv or sensitivity.csv, and the report then
has no search section.
"""

from __future__ import annotations

import sys as _sys
from pathlib import Path as _Path

if __package__ in (None, ""):     # run as a file: the repository's experiments package
    _sys.path.insert(0, str(_Path(__file__).resolve().parents[2]))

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
    TRANSIENT_S, SHORT, search = run["transient_s"], run["short"], run["search"]
    seconds, emp = run["elapsed_s"], run["empirical_noise"]
    fused = results[results["run"] == "fused"].set_index("setup")
    classic = rmse_of(fused.iloc[0])
    best_fused, proc = fused.loc[BEST_NAME], fused.loc[PROCESS_NAME]
    cli = cli_paragraph(run)
    lines = [
        "# The Udacity lidar/radar fusion benchmark",
        "",
        "Regenerate (writes this file and its tables: `results.csv`, `ctrv.csv`, `sweep.csv`, "
        f"`sensitivity.csv`, `run.json`; {seconds / 60:.0f} min for this run on a shared "
        "2-core machine, nearly all of it the tuning; "
        "`--no-sweep --out DIR/RESULTS.md`, the fixed configurations only, about a minute; "
        "`python experiments/udacity/report.py`: this file again from the tables):",
        "",
        "```bash",
        "python experiments/udacity/run.py",
        "```",
        "",
        f"Environment: {run['environment']}. Deterministic: the only random numbers are "
        f"the tuning sampler's, seeded ({search['sampler']}); run time here {seconds:.0f} s.",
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
    log_noise = run["log_noise"]
    best_values = dict(p.split("=") for p in run["best"].split(", "))
    radar = {"range_std_m": "range", "azimuth_std_rad": "azimuth",
             "range_rate_std_mps": "range rate"}
    trusts = {w: [n for k, n in radar.items()
                  if (float(best_values[SHORT[k]]) < log_noise[k]) == (w == "more")]
              for w in ("more", "less")}
    trust = " and ".join(f"the {' and '.join(v)} {w}" for w, v in trusts.items() if v)
    proc_misses = [c for c, r, b in zip(COMPONENTS, rmse_of(proc), BEST_PUBLISHED, strict=True)
                   if r >= b]
    lines += [
        "",
        "**What was tuned, on what.** Everything on this same log: it is the only drive "
        "of this benchmark, there is no held-out one, so this is an in-sample tuning (as "
        "the published numbers are) and says how well the model can fit this log, not "
        "how well the tuning carries to another drive. Minimised: the worst ratio "
        "`max_i RMSE_i / best_published_i` of the fused run, "
        + ("by the two studies below" if searched else
           "by the two Optuna studies of `run.py` (this run skipped them, `--no-sweep`, "
           "and used their choices, `PROCESS_ONLY` and the defaults of `CTParams`)")
        + f". Tuned: the acceleration PSD q_a ((m/s^2)^2/Hz per axis, continuous white "
        f"noise), the turn-rate PSD q_w ((rad/s^2)^2/Hz), the velocity variance at birth "
        f"P0_v ((m/s)^2) and the turn-rate variance at birth P0_w ((rad/s)^2, "
        f"`ConstantTurn.birth_var`), and the **measurement noise the filter assumes**: "
        f"the lidar std sd_lidar (m, both axes) and the radar stds sd_r (m), sd_az (rad), "
        f"sd_rr (m/s). The chosen values ({run['best']}) are not the log's noise: the "
        f"log's stated stds are 0.15 m; 0.3 m, 0.03 rad, 0.3 m/s, and the measurements "
        f"of the log against its ground truth have stds {emp['lidar_x']:.3f} m, "
        f"{emp['lidar_y']:.3f} m (lidar x, y), {emp['range']:.3f} m, "
        f"{emp['azimuth']:.4f} rad, {emp['range_rate']:.3f} m/s (radar). Of the radar, "
        f"the tuned filter trusts {trust} than the log's noise warrants, which makes up "
        f"for what a Cartesian constant-turn model gets wrong about this target (the "
        f"published CTRV model has noise on the speed and the yaw acceleration instead); "
        f"the consistency: {best_fused['radar_nis_in_band'] * 100:.1f} % of the radar NIS "
        f"in the 90 % band (mean {best_fused['radar_nis_mean']:.2f} for 3 dof), against "
        f"{proc['radar_nis_in_band'] * 100:.1f} % with the log's noise. Not tuned: the "
        f"UKF's sigma points (alpha = 1, beta = 2, kappa = 0), the model (one constant-turn "
        f"model; no smoothing: every estimate uses the lines up to its own). "
        f"With the log's measurement noise, tuning the process noise alone gives the row "
        f"above, which "
        + (f"misses {', '.join(proc_misses)}." if proc_misses
           else "beats the published on all four.")
        + " The CTRV reference below is a few fixed settings of that filter, shown as "
        "they are, not a search.",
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
        evals, sens = tuning
        cols = [*SHORT, *COMPONENTS, "worst_ratio", "radar_nis_in_band"]

        def row(r: pd.Series, first: list[str]) -> str:
            return "| " + " | ".join(
                [f"{r[c]}" for c in first]
                + [f"{r[c]:g}" if c in SHORT else f"{r[c]:.4f}" for c in cols]) + " |"

        stages = search["stages"]
        names = [k for st in stages for k in st["parameters"]]
        space, step = search["space"], search["sensitivity_step"]
        trials = evals.groupby("stage", sort=False).size()
        distinct = len(evals.drop_duplicates(list(SHORT)))
        (s1, s2) = stages
        chosen = {st["stage"]: evals[evals["stage"] == st["stage"]]
                  .sort_values("worst_ratio", kind="stable").iloc[0] for st in stages}
        first = {st["stage"]: evals[evals["stage"] == st["stage"]].iloc[0] for st in stages}
        units = {"accel_noise_psd": "(m/s^2)^2/Hz", "turn_rate_noise_psd": "(rad/s^2)^2/Hz",
                 "velocity_var": "(m/s)^2", "turn_rate_var": "(rad/s)^2", "lidar_std_m": "m",
                 "range_std_m": "m", "azimuth_std_rad": "rad", "range_rate_std_mps": "m/s"}
        lines += [
            "",
            f"## The search ({len(evals)} CT UKF runs of the fused log, {distinct} distinct "
            "settings)",
            "",
            f"Two Optuna studies (`experiments/udacity/run.py`: `tune`), each "
            f"`{search['sampler']}`, direction minimise, objective the worst ratio of the "
            f"fused run on this log (the only one: no held-out drive). Every parameter is "
            f"sampled log-uniform in its range (all are scales: PSDs, variances, standard "
            f"deviations) and rounded to {search['digits']} significant digits before the "
            f"run; the ranges cover the values the hand-written lattice search that these "
            f"studies replaced could take.",
            "",
            f"1. **{s1['stage']}** ({trials[s1['stage']]} trials): "
            + ", ".join(SHORT[k] for k in s1["parameters"])
            + f", the measurement noise at the log's; first trial (enqueued) the lattice "
            f"search's choice for this stage ({search['lattice_process']}: worst ratio "
            f"{first[s1['stage']]['worst_ratio']:.4f}); best "
            f"{chosen[s1['stage']]['worst_ratio']:.4f} (trial {chosen[s1['stage']]['trial']}): "
            f"the row '{PROCESS_NAME}'.",
            f"2. **{s2['stage']}** ({trials[s2['stage']]} trials): all eight; first trials "
            f"(enqueued) the lattice search's final choice ({search['lattice_best']}: worst "
            f"ratio {first[s2['stage']]['worst_ratio']:.4f}, the shipped configuration "
            f"before these studies) and stage 1's best; best "
            f"{chosen[s2['stage']]['worst_ratio']:.4f} (trial "
            f"{chosen[s2['stage']]['trial']}): the row '{BEST_NAME}'.",
            "",
            f"| parameter | unit | range searched | {s1['stage']}: choice | "
            f"{s2['stage']}: choice |",
            "|---|---|---|---|---|",
        ]
        for k in dict.fromkeys(names):
            c1 = (f"{chosen[s1['stage']][k]:g}" if k in s1["parameters"]
                  else f"{chosen[s1['stage']][k]:g} (fixed)")
            lines.append(f"| {SHORT[k]} (`{k}`) | {units[k]} | {space[k][0]:g} .. "
                         f"{space[k][1]:g} | {c1} | {chosen[s2['stage']][k]:g} |")
        lines += [
            "",
            "Best 12 settings of both studies:",
            "",
            "| stage | trial | " + " | ".join(cols) + " |",
            "|" + "---|" * (len(cols) + 2),
        ]
        top = evals.sort_values("worst_ratio", kind="stable").drop_duplicates(list(SHORT))
        for _, r in top.head(12).iterrows():
            lines.append(row(r, ["stage", "trial"]))
        best_ratio = float(chosen[s2["stage"]]["worst_ratio"])
        better = sens[sens["worst_ratio"] < best_ratio - 1e-12]
        outside = sens[~sens["in_space"].astype(bool)]
        lines += [
            "",
            f"Sensitivity around the choice, evaluated explicitly (not from the study): each "
            f"parameter divided and multiplied by {step:g} (one step of ln {step:g} = "
            f"{np.log(step):.3f}; rounded as the study rounds), the others at the choice "
            f"(worst ratio {best_ratio:.4f}). "
            + ("All of these are worse, so the choice is a local minimum at this scale."
               if better.empty else
               f"{len(better)} of {len(sens)} are better than the choice ("
               + ", ".join(f"{SHORT[r['parameter']]}={r['value']:g}"
                           for _, r in better.iterrows())
               + "): the study did not reach a local minimum at this scale; the "
               "configuration shipped is the study's choice all the same, as the "
               "command computes it.")
            + ("" if outside.empty else
               " Outside the searched range: "
               + ", ".join(f"{SHORT[r['parameter']]}={r['value']:g}"
                           for _, r in outside.iterrows()) + "."),
            "",
            "| parameter | factor | value | px | py | vx | vy | worst_ratio | "
            "change | radar_nis_in_band |",
            "|---|---|---|---|---|---|---|---|---|---|",
        ]
        for _, r in sens.iterrows():
            lines.append(f"| {SHORT[r['parameter']]} | {r['factor']:.3g} | {r['value']:g} | "
                         + " | ".join(f"{r[c]:.4f}" for c in [*COMPONENTS, "worst_ratio"])
                         + f" | {r['worst_ratio'] - best_ratio:+.5f} | "
                         f"{r['radar_nis_in_band']:.4f} |")
        lines += ["", "Every trial of both studies, in order: `experiments/udacity/sweep.csv`; "
                  "the sensitivity runs: `experiments/udacity/sensitivity.csv`."]
    lines.append("")
    out.write_text("\n".join(lines))


def main(out: Path = HERE / "RESULTS.md") -> Path:
    """``out`` (RESULTS.md) from the tables beside it."""
    d = out.parent
    require(d, ("run.json", "results.csv", "ctrv.csv"), "python experiments/udacity/run.py")
    run = json.loads((d / "run.json").read_text())
    tuning = ((pd.read_csv(d / "sweep.csv"), pd.read_csv(d / "sensitivity.csv"))
              if run["searched"] else None)
    write_results(out, run, pd.read_csv(d / "results.csv"), pd.read_csv(d / "ctrv.csv"),
                  tuning)
    print(f"wrote {out}")
    return out


if __name__ == "__main__":
    from experiments.tables import no_arguments
    no_arguments(__doc__)
    main()
