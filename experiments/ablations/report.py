"""The report step of the ablations: summary.csv and sensors.csv -> RESULTS.md, figures/.

    python experiments/ablations/report.py      # or: python -m experiments.ablations.report

reads the tables that the compute step (run.py: the sweeps, then ``trackfw-collect``'s
summary) wrote beside this file, and writes RESULTS.md (keeping its hand-written analysis
after the ``<!-- analysis -->`` marker) and one figure per sweep.
"""

from __future__ import annotations

import sys as _sys
from pathlib import Path as _Path

if __package__ in (None, ""):     # run as a file: the repository's experiments package
    _sys.path.insert(0, str(_Path(__file__).resolve().parents[2]))

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import pandas as pd  # noqa: E402

from experiments.tables import markdown_table, require  # noqa: E402
from trackfw.cli.collect import MOT_SUMMARY  # noqa: E402

HERE = Path(__file__).resolve().parent
COMPONENTS = ("x", "y", "vx", "vy")




def plot_experiment(summary: pd.DataFrame, sensors: pd.DataFrame, experiment: str,
                    path: Path) -> Path:
    """Fused MSE per component per configuration; the single sensors as reference lines."""
    sub = summary[summary["experiment"] == experiment]
    scenarios = sorted(sub["scenario"].unique())
    fig, axes = plt.subplots(len(scenarios), 4, figsize=(14, 3.2 * len(scenarios)),
                             squeeze=False)
    for r, scen in enumerate(scenarios):
        s = sub[sub["scenario"] == scen]
        for c, comp in enumerate(COMPONENTS):
            ax = axes[r][c]
            ax.bar(range(len(s)), s[comp], color="tab:blue")
            ax.set_xticks(range(len(s)), s["config"], rotation=30, ha="right", fontsize=7)
            for src, colour in (("radar", "tab:green"), ("lidar", "tab:red")):
                ref = sensors[(sensors["scenario"] == scen) & (sensors["source"] == src)
                              & (sensors["component"] == comp)]["mse"]
                if len(ref):
                    ax.axhline(float(ref.iloc[0]), color=colour, ls="--", label=src)
            ax.set_title(f"{scen}: MSE {comp}", fontsize=9)
            if r == 0 and c == 0:
                ax.legend(fontsize=7)
    fig.suptitle(f"ablation: {experiment} (fusion bars; dashed: raw sensors)")
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=90)
    plt.close(fig)
    return path


def write_results(summary: pd.DataFrame, sensors: pd.DataFrame, out_dir: Path) -> Path:
    """RESULTS.md and figures/ in ``out_dir`` from the summary table
    (``trackfw.cli.collect.summary_table``) and the raw sensors' MSE rows."""
    lines = [
        "# Ablations",
        "",
        "Regenerate (all sweeps, then this file and the figures):",
        "",
        "    python experiments/ablations/run.py",
        "",
        "Each row is one configuration (the Hydra overrides from the reference `tracker=paper`),",
        "scored over the 7 runs of each scenario (seed 0). MSE columns are the fused target's;",
        "`best_sensor_*` is the better raw sensor; `beats_best_sensor` is true when fusion is",
        "below it on all four components. `mota`, `idf1`, `hota`, `gospa` (m, c = 2 m, p = 2),",
        "`fp_per_min` (false tracks) and `idsw_per_min` (identity switches) score the fused",
        "output against every object of the scene, pooled over the 7 runs",
        "(docs/evaluation.md). `us_per_frame` is the tracker's wall time per frame",
        "on this machine (2 cores, jobs run two at a time: indicative only).",
        "",
        "## Raw sensors (reference lines)",
        "",
        markdown_table(sensors.pivot_table(index=["scenario", "source"], columns="component",
                                           values="mse").reset_index()[
            ["scenario", "source", *COMPONENTS]]),
        "",
    ]
    cols = ["config", "scenario", *COMPONENTS, "availability", "longest_outage_s",
            *MOT_SUMMARY, "us_per_frame", "beats_best_sensor"]
    for exp in summary["experiment"].unique():
        sub = summary[summary["experiment"] == exp]
        fig = plot_experiment(summary, sensors, exp, out_dir / "figures" / f"{exp}.png")
        lines += [f"## {exp}", "", markdown_table(sub[[c for c in cols if c in sub]]), "",
                  f"![{exp}](figures/{fig.name})", ""]
    out = out_dir / "RESULTS.md"
    text = "\n".join(lines) + "\n"
    marker = "<!-- analysis -->"
    if out.is_file() and marker in out.read_text():
        text += out.read_text().split(marker, 1)[1].join([marker, ""])
    out.write_text(text)
    return out


def main(directory: Path = HERE) -> Path:
    """RESULTS.md and figures/ of ``directory`` from its summary.csv and sensors.csv."""
    require(directory, ("summary.csv", "sensors.csv"), "python experiments/ablations/run.py")
    summary = pd.read_csv(directory / "summary.csv")
    sensors = pd.read_csv(directory / "sensors.csv")
    out = write_results(summary, sensors, directory)
    print(f"wrote {out}")
    return out


if __name__ == "__main__":
    from experiments.tables import no_arguments
    no_arguments(__doc__)
    main()
