"""The report step of experiments/correlated: trials.csv, scores.csv and hour.json (and,
for one comparison, experiments/reliability's long_run.json) -> RESULTS.md.

    python experiments/correlated/report.py     # or: python -m experiments.correlated.report

keeps the hand-written analysis after the ``<!-- analysis -->`` marker.
"""

from __future__ import annotations

import sys as _sys
from pathlib import Path as _Path

if __package__ in (None, ""):     # run as a file: the repository's experiments package
    _sys.path.insert(0, str(_Path(__file__).resolve().parents[2]))

import json
import platform
from pathlib import Path

import pandas as pd
import yaml

from experiments.tables import markdown_table, require, write_keeping_analysis

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[1]
COMPONENTS = ("x", "y", "vx", "vy")
MOT_SHOWN = ("mota", "idf1", "hota", "gospa", "fp_per_min", "idsw_per_min",
             "idsw_in_view_per_min", "idsw_reentry_per_min")


def mse_rows(scores: pd.DataFrame) -> tuple[pd.DataFrame, dict[str, int]]:
    """Fused MSE per tracker and scenario beside the better raw sensor's; per tracker,
    how many of the 8 components are strictly below it."""
    mse = scores[scores["metric"].str.startswith("mse_")].assign(
        component=lambda d: d["metric"].str[4:])
    rows, wins = [], {}
    for (tracker, scen), sub in mse.groupby(["tracker", "scenario"], sort=False):
        row: dict[str, object] = {"tracker": tracker, "scenario": scen}
        for c in COMPONENTS:
            part = sub[sub["component"] == c].set_index("source")["value"]
            raw = part.drop("fusion")
            better = float(raw.min())
            fused = float(part["fusion"])
            below = fused < better
            wins[str(tracker)] = wins.get(str(tracker), 0) + int(below)
            row[c] = f"{fused:.4f} / {better:.4f} ({raw.idxmin()}){' **below**' if below else ''}"
        rows.append(row)
    return pd.DataFrame(rows), wins


def pivot(scores: pd.DataFrame, metrics: tuple[str, ...], source: str = "fusion"
          ) -> pd.DataFrame:
    sub = scores[(scores["source"] == source) & scores["metric"].isin(metrics)]
    out = sub.pivot_table(index=["tracker", "scenario"], columns="metric", values="value",
                          sort=False).reset_index()
    return out[["tracker", "scenario", *[m for m in metrics if m in out.columns]]]


def reliability_comparison(path: Path) -> str:
    """The sentence comparing with experiments/reliability's one-hour drive, from its
    ``long_run.json`` (empty if that is missing)."""
    if not path.is_file():
        return ""
    data = json.loads(path.read_text())
    m, c = data["main"], data["consistent"]
    chosen = next(row for row in data["trials"] if row["chosen"])
    return (" For comparison, experiments/reliability/RESULTS.md: the robust tracker with "
            f"N_S the raw MSE, white: NEES mean {m['nees_mean']:.1f}, "
            f"{100 * m['nees_in_band']:.1f} % in the band; with N_S x "
            f"{chosen['r_scale']:.3g} and P_S x {chosen['q_scale']:.3g}, chosen by a "
            f"{data['search']['n_trials']}-trial search for a mean NEES of 4 on the "
            f"calibration drive: {c['nees_mean']:.1f}, {100 * c['nees_in_band']:.1f} %.")


def write_results(directory: Path) -> Path:
    scores = pd.read_csv(directory / "scores.csv")
    trials = pd.read_csv(directory / "trials.csv") if (directory / "trials.csv").is_file() \
        else None
    shipped = (ROOT / "conf" / "tracker" / "correlated.yaml").read_text()
    scales = next(x for x in shipped.splitlines() if x.startswith("# scales: "))[10:]
    sensors = yaml.safe_load(shipped)["sensors"]
    lines = [
        "# Correlated sensor errors: error states against tracker=best_white (issue 17)",
        "",
        "Regenerate (about 2 h on two shared cores: the study 30 min, the scoring "
        "12, each hour 20-30, the block diagnoses 2 each):",
        "",
        "    python experiments/correlated/run.py && python experiments/correlated/hour.py "
        "&& python experiments/correlated/hour.py --mean-square "
        "&& python experiments/correlated/hour.py --process-steps fused --every-error "
        "&& python experiments/correlated/hour.py --process-horizon memory "
        "&& python experiments/correlated/nees_blocks.py "
        "&& python experiments/correlated/nees_blocks.py --mean-square "
        "&& python experiments/correlated/report.py",
        "",
        "(`run.py --skip-tune`: keep the shipped `conf/tracker/correlated.yaml`; "
        "`report.py`: this file again from trials.csv, scores.csv, the hour JSONs and "
        "the block CSVs.)",
        "",
        f"Machine: {platform.machine()}, Python {platform.python_version()}.",
        "",
        "## What was tuned, on what",
        "",
        "Calibration and tuning drives: 2 highway and 2 bend recordings of seed 1 (the "
        "drives tracker=best_white was tuned on; `best` below is tracker=best_white, "
        "tracker=best when this ran); scoring: the seed-0 drives, 7 runs per "
        "scenario (the paper's tables). `trackfw-calibrate errors=true "
        "error_frame=line_of_sight inflation=1 base=best_white` on the seed-1 drives gives each "
        "sensor's error states (the lidar: x, y; its velocities, a held-and-redrawn value, "
        "stay white; the radar: x, y, vx, vy; along / across the line of sight). "
        "`tracker=correlated` is tracker=best_white with them and, on their columns, the "
        "white `N_S`; the other columns keep tracker=best_white's.",
        "",
    ]
    if trials is not None:
        pick = trials.loc[trials["objective"].idxmin()]
        lines += [
            f"Optuna TPE (seed 0), {len(trials)} trials (the first: the calibration as "
            "written, every scale 1), objective: per scenario the largest fused / better "
            "raw-sensor MSE ratio of the four components plus (1 - IDF1), averaged over "
            f"the two scenarios. Trial 0: {trials['objective'].iloc[0]:.4f}; the pick, "
            f"trial {int(pick['trial'])}: {pick['objective']:.4f}. Every trial is in "
            "trials.csv.",
            "",
        ]
    lines += [f"Shipped scales: {scales}. The shipped error states:", ""]
    for name, s in sensors.items():
        err = s.get("error")
        if err:
            lines.append(f"- {name}: columns {err['columns']} ({err['frame']}), mean "
                         f"{err['mean']}, variance {err['variance']}, time constant "
                         f"{err['time_constant_s']} s, association margin "
                         f"{err['association_margin']:.3g}; white N_S "
                         f"{s['measurement_noise_var']}")
    table, wins = mse_rows(scores)
    lines += [
        "",
        "## MSE against the better raw sensor (seed 0, 7 runs)",
        "",
        "Fused MSE / the better raw sensor's (which one), m^2 and (m/s)^2, the paper's "
        "target rule; **below**: strictly below it.",
        "",
        markdown_table(table),
        "",
        "Components strictly below the better sensor, of 8: "
        + ", ".join(f"{t} {w}" for t, w in wins.items()) + ".",
        "",
        "## Every object (fusion, pooled over the runs)",
        "",
        markdown_table(pivot(scores, MOT_SHOWN), ".4g"),
        "",
        "## Consistency",
        "",
        "NEES of the fused tracks matched to every scored object (4 dof; mean, share in "
        "the 95 % band) and NIS of every update per sensor (4 dof), means over the runs:",
        "",
    ]
    cons = scores[scores["metric"].str.startswith(("nees_", "nis_"))]
    cons = cons.pivot_table(index=["tracker", "scenario"], columns=["source", "metric"],
                            values="value", sort=False)
    cons.columns = [f"{s} {m}" for s, m in cons.columns]
    lines += [markdown_table(cons.reset_index(), ".3f"), "",
              "## Cost", "",
              "Tracking time per frame (wall clock, in-process, over the 14 runs):", "",
              markdown_table(pivot(scores, ("us_per_frame",)), ".0f"), ""]
    hours = {label: json.loads((directory / name).read_text())
             for label, name in (("equivalent white", "hour.json"),
                                 ("mean square", "hour_mean_square.json"),
                                 ("P_S over the fused steps; every error modelled",
                                  "hour_fused_every.json"),
                                 ("equivalent white; P_S over the filter's memory",
                                  "hour_memory.json"))
             if (directory / name).is_file()}
    if hours:
        lines += [
            "## The one-hour drive", "",
            "The drive of experiments/reliability (highway, seed 0, 3600 s, 144000 frames, "
            "dense traffic), the robust tracker with every noise from the separate "
            "5-minute calibration drive (seed 1) by `estimate_noise(errors=True, "
            "error_frame='line_of_sight', inflation=1)`: no manual inflation. N_S of the "
            "components without an error state (the lidar's velocities): the white "
            "variance of the same low-frequency power (`equivalent_white=True`, "
            "docs/calibration.md), or their mean square (`--mean-square`); or P_S over the "
            "fusing tracker's own steps and an error state for every correlated component, "
            "the lidar's held velocities included (`--process-steps fused --every-error`, "
            "experiments/correlated/hour.py); or P_S per step over the filter's memory "
            "(`--process-horizon memory`: `trackfw-calibrate process_horizon=memory`, "
            "docs/calibration.md)."
            + reliability_comparison(directory.parent / "reliability" / "long_run.json"), "",
            "| N_S without error states | command | NEES mean | in the 95 % band "
            "| above / below | per-minute mean | per-minute in band | position / velocity "
            "MSE | update time | path |",
            "|---|---|---|---|---|---|---|---|---|---|"]
        for label, h in hours.items():
            lines.append(
                f"| {label} | `{h['command']}` | {h['nees_mean']:.3g} | "
                f"{100 * h['nees_in_band']:.1f} % | {100 * h['nees_above']:.1f} / "
                f"{100 * h['nees_below']:.1f} % | {h['nees_window_mean_range'][0]:.3g} to "
                f"{h['nees_window_mean_range'][1]:.3g} | "
                f"{100 * h['nees_window_in_band_range'][0]:.1f} to "
                f"{100 * h['nees_window_in_band_range'][1]:.1f} % | {h['pos_mse']:.3g} m^2 / "
                f"{h['vel_mse']:.3g} (m/s)^2 | {h['update_us_mean']:.0f} us | {h['path']} |")
        lines += ["", "Issue 17's target (mean within 4 +- 10 %, at least 94 % in the band): "
                  + "; ".join(f"{label}: mean "
                              + ("met" if abs(h["nees_mean"] / 4 - 1) <= 0.1 else "missed")
                              + ", band " + ("met" if h["nees_in_band"] >= 0.94 else "missed")
                              for label, h in hours.items()) + ".", ""]
    blocks = {label: pd.read_csv(directory / name)
              for label, name in (("equivalent white", "nees_blocks.csv"),
                                  ("mean square", "nees_blocks_mean_square.csv"))
              if (directory / name).is_file()}
    if blocks:
        lines += ["Where the NEES excess is (`python experiments/correlated/nees_blocks.py "
                  "[--mean-square]`: the first 10 minutes of the same drive, the same "
                  "tracker; per block of the state, the mean NEES against its degrees of "
                  "freedom, the error's mean square and the mean reported variance):", ""]
        for label, b in blocks.items():
            lines += [f"N_S without error states: {label}", "",
                      markdown_table(b[["block", "dof", "nees_mean", "error_mean",
                                        "error_mean_square", "reported_var"]], ".3g"), ""]
    return write_keeping_analysis(directory / "RESULTS.md", "\n".join(lines) + "\n")


def main(directory: Path = HERE) -> Path:
    require(directory, ("scores.csv",), "python experiments/correlated/run.py")
    out = write_results(directory)
    print(f"wrote {out}")
    return out


if __name__ == "__main__":
    from experiments.tables import no_arguments
    no_arguments(__doc__)
    main()
