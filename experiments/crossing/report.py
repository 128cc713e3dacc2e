"""The report step of the crossing experiment: results.csv and run.json -> RESULTS.md.

    python experiments/crossing/report.py     # or: python -m experiments.crossing.report

``run.py`` (the compute step) writes both files and ends by calling this.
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

SUMMARY = {  # column -> (heading, kind): "rate" runs with the event, "share", "value"
    "principal_swapped": ("track swap (principal)", "rate"),
    "any_switch": ("id switch (any track)", "rate"),
    "principal_merged": ("both tracks on one target", "rate"),
    "sep_ratio": ("track / truth separation, close", "value"),
    "coalesced_frac": ("coalesced close frames", "share"),
    "pull_in_m": ("pull-in, close (m)", "value"),
    "duplicate_frac": ("frames with a duplicate", "share"),
    "principal_lost": ("principal track lost", "rate"),
    "pos_err_m": ("position error (m)", "value"),
    "n_track_ids": ("track ids / run", "value"),
    "mota": ("MOTA", "value"),
    "idf1": ("IDF1", "value"),
    "hota": ("HOTA", "value"),
    "gospa": ("GOSPA (m)", "value"),
}


def wilson(k: int, n: int, z: float = 1.96) -> tuple[float, float]:
    """95 % Wilson interval of a binomial rate ``k / n``."""
    p = k / n
    den = 1 + z ** 2 / n
    mid = (p + z ** 2 / (2 * n)) / den
    half = z * np.sqrt(p * (1 - p) / n + z ** 2 / (4 * n ** 2)) / den
    return max(mid - half, 0.0), min(mid + half, 1.0)


def cell(values: pd.Series, kind: str) -> str:
    v = values.dropna()
    if v.empty:
        return "n/a"
    if kind == "rate":
        k, n = int(v.sum()), int(v.size)
        lo, hi = wilson(k, n)
        return f"{k}/{n} ({100 * lo:.0f}-{100 * hi:.0f} %)"
    if kind == "share":
        return f"{100 * v.mean():.0f} %"
    return f"{v.mean():.2f}"


def summary_table(df: pd.DataFrame) -> list[str]:
    heads = [SUMMARY[c][0] for c in SUMMARY]
    lines = ["| scenario | method | " + " | ".join(heads) + " |",
             "|---|---|" + "---|" * len(heads)]
    for (scn, method), g in df.groupby(["scenario", "method"], sort=False):
        lines.append(f"| {scn} | {method} | "
                     + " | ".join(cell(g[c], kind) for c, (_, kind) in SUMMARY.items()) + " |")
    return lines


def write_markdown(path: Path, run: dict[str, Any], df: pd.DataFrame) -> None:
    """RESULTS.md from the per-run table and ``run.json``."""
    scns, fig_name = run["scenarios"], run["figure"]
    lines = [
        "# Two close targets: GNN swaps, JPDA and PDA coalescence, deferred decisions",
        "",
        "Written by `experiments/crossing/run.py` (results.csv, this file and "
        f"`{fig_name}`); regenerate with:",
        "",
        "```bash",
        ("python experiments/crossing/likelihood.py && " if likelihood_rows(path.parent)
         is not None else "")
        + ("python experiments/crossing/models.py && " if models_rows(path.parent)
           is not None else "") + run["command"],
        "```",
        *(["", "(`likelihood.py` writes likelihood.csv and likelihood.md"
           + (", `models.py` models.csv, models_map.csv and models.md" if
              models_rows(path.parent) is not None else "")
           + ", which the deferred-decisions reading below quotes.)"]
          if likelihood_rows(path.parent) is not None else []),
        "",
        f"{run['environment']}; {run['elapsed_s'] / 60:.1f} min.",
        "",
        "## Setup",
        "",
        f"- `side_by_side` ({scns['side_by_side']['duration_s']:g} s): "
        f"{scns['side_by_side']['description']}.",
        f"- `crossing` ({scns['crossing']['duration_s']:g} s): {scns['crossing']['description']}.",
        f"- Ego straight along x. Lidar-like detections of positions `(x, y)` in the ego "
        f"frame at {run['rate_hz']:g} Hz, Gaussian noise, Poisson clutter uniform over x in "
        f"{run['fov_x']} m, y in {run['fov_y']} m, built as `SensorFrame`s from a seeded "
        "Generator; every method sees the same detections.",
        "- Tracker: `trackfw.Tracker` with constant velocity and continuous white-noise "
        f"acceleration (`accel_noise_psd` {run['q']:g} m^2/s^3), Mahalanobis cost and "
        "chi-square gate on the innovation covariance, `MOfNManagement` (3 of 5, delete after "
        "5 misses or 1 s), birth velocity variance 25 (m/s)^2. Only the associator differs: "
        "`GlobalNearestNeighbour(gate='before')` (`association=gnn_gate_first`), "
        "`JointProbabilisticDataAssociation` (exact events), `ProbabilisticDataAssociation`, "
        "the last two with the true P_D, gate probability and clutter density. Two more "
        "rows: `gnn_nll`, gate-first GNN on the cost `d2 + log|S_i|` "
        "(`trackfw.association.NegLogLikelihoodCost`, `association=gnn_nll`) instead of "
        "`d2`, and `jpda_hit`, JPDA whose manager counts a hit only when `1 - miss_weight "
        ">= 0.5` (`MOfNManagement(min_hit_probability=0.5)`, "
        "`tracker.manager.min_hit_probability=0.5`; every updated track keeps its "
        "correction).",
        "- Three trackers that defer or avoid the single-frame decision, with the same "
        "motion and sensor models and the condition's P_D, clutter density and gate (they "
        "have no associator and no manager, docs/association.md, docs/rfs.md): `mht`, "
        "`trackfw.rfs.TrackOrientedMHT` (`tracker=mht`'s defaults: N-scan 25 frames, 50 "
        "global hypotheses, new-target density 1e-6), `gmphd`, "
        "`trackfw.rfs.GaussianMixturePHD`, and `pmbm`, "
        "`trackfw.rfs.PoissonMultiBernoulliMixture` (20 global hypotheses), each with its "
        "shipped defaults otherwise.",
        f"- {run['seeds']} Monte Carlo runs (seeds 0-{run['seeds'] - 1}) per condition, scenario "
        "and method.",
        "",
        "| condition | sigma x, y (m) | P_D | clutter / frame (per m^2) | gate P_G |",
        "|---|---|---|---|---|",
    ]
    for name in run["conditions"]:
        c = run["condition_table"][name]
        lines.append(f"| {name} | {c['sigma_x_m']}, {c['sigma_y_m']} | "
                     f"{c['detection_probability']} | {c['clutter_per_frame']} "
                     f"({c['clutter_density']:.1e}) | {c['gate_probability']} |")
    lines += [
        "",
        "`lidar` has about the project's lidar position noise (`conf/tracker/paper.yaml`: "
        "N_S x, y variances 0.6, 0.2 m^2, 0.83, 0.21 after recalibration); `noisy` about 1.6 "
        "times its standard deviations (far range, rain, one car partly hiding the other); "
        "`default_gate` the gate probability of the shipped `association=pda` / "
        "`association=jpda` options with four times the clutter. `lidar` and `noisy` use "
        "P_G 0.999 so that a target's own detections rarely fall outside its gate (each such "
        "detection starts a track).",
        "",
        "## Metrics (per run, `run_metrics` in run.py)",
        "",
        "A track *follows* a truth when it is within 3 m of it and at most half as far from "
        "it as from the other (a track between the two follows neither). The *principal* "
        "track of a truth follows it at t = 1.5 s, before the targets are close.",
        "",
        "- **track swap**: a principal track's followed truth changes (between stretches of "
        "at least 0.5 s); **id switch (any track)**: the same for any track id, duplicates "
        "and clutter-born tracks included (the brief's \"a track id whose nearest truth "
        "changes\").",
        "- **both tracks on one target**: both principal tracks follow the same truth for "
        "at least 0.5 s (coalescence ending in a merge).",
        "- **coalescence**, while the truths are close and both principal tracks exist: "
        "*track / truth separation* is the summed track-to-track distance over the summed "
        "truth distance (1: faithful, below 1: pulled together), *coalesced close frames* "
        "the share with the tracks less than half as far apart as the truths, *pull-in* the "
        "mean of truth minus track separation.",
        "- **frames with a duplicate**: a second track follows a truth that a principal "
        "track follows; **principal track lost**: a principal deleted before the end; "
        "**position error**: mean distance of the principal tracks to their own truths.",
        "- **MOTA, IDF1, HOTA, GOSPA**: the multi-object metrics of every `trackfw-run` "
        "(`trackfw.evaluation.mot.mot_metrics`, docs/evaluation.md: 2 m matching, GOSPA "
        "c = 2 m, p = 2), both truths and every reported track scored, means over runs.",
        "",
        "Rates are runs with the event, with a 95 % Wilson interval; the other columns are "
        "means over runs. Per-run values: `results.csv`.",
        "",
    ]
    for name in run["conditions"]:
        sub = df[df["condition"] == name]
        lines += [f"## Results: {name}", "", *summary_table(sub), ""]
    lines += [
        f"![typical run]({fig_name})",
        "",
        f"`{fig_name}`: condition `{run['figure_condition']}`, seed {run['figure_seed']}: lateral "
        "position over time of the truths (grey) and of every track id near them (one colour "
        "each, the principal tracks named), and for `side_by_side` the principal tracks' "
        "separation against the truths' (shaded: close). The default seed, 2 of `noisy`, is "
        "the first in which gate-first GNN swaps at the crossing; it also shows the other "
        "modes that are common in that condition (see the table).",
        "",
        *findings(df, run["conditions"], likelihood_rows(path.parent),
                  models_rows(path.parent)),
    ]
    path.write_text("\n".join(lines) + "\n")


def likelihood_rows(directory: Path) -> pd.DataFrame | None:
    """likelihood.csv of ``directory`` (experiments/crossing/likelihood.py), if written."""
    path = directory / "likelihood.csv"
    return pd.read_csv(path) if path.is_file() else None


def models_rows(directory: Path) -> tuple[pd.DataFrame, pd.DataFrame] | None:
    """models.csv and models_map.csv of ``directory`` (experiments/crossing/models.py),
    if written."""
    runs, maps = directory / "models.csv", directory / "models_map.csv"
    if not (runs.is_file() and maps.is_file()):
        return None
    return pd.read_csv(runs), pd.read_csv(maps)


def models_sentence(models: tuple[pd.DataFrame, pd.DataFrame]) -> str:
    """What models.py found: the swaps under other q and other motion models."""
    runs, maps = models
    counts = maps.groupby("q")["map_swapped"].sum()
    n_map = int(maps.groupby("q").size().iloc[0])
    cross = runs[(runs["scenario"] == "crossing")
                 & (runs["motion"] != "cv 2")].groupby(["method", "motion"])
    swaps = cross["principal_swapped"].sum()
    n_runs = int(cross.size().iloc[0])
    others = sorted({str(m) for m in runs["motion"]} - {"cv 2"})
    return (" Nor is it a matter of the one motion model (`python "
            "experiments/crossing/models.py`, models.md): under constant velocity at q = "
            f"{', '.join(f'{q:g}' for q in counts.index)} m^2/s^3 the likeliest history ends "
            f"swapped in {int(counts.min())}-{int(counts.max())} of the {n_map} noisy "
            f"crossing runs, and `mht` and `pmbm` with the other models "
            f"({', '.join(f'`{m}`' for m in others)}; the PMBM takes no IMM) swap in "
            f"{int(swaps.min())}-{int(swaps.max())} of {n_runs}.")


def likelihood_sentence(df: pd.DataFrame, lk: pd.DataFrame) -> str:
    """What likelihood.py found about the deferred-decision trackers' crossing swaps."""
    parts = []
    for (cond, scn), g in lk.groupby(["condition", "scenario"], sort=False):
        seeds = set(g.loc[g["map_swapped"].astype(bool), "seed"].astype(int))
        runs = df[(df["condition"] == cond) & (df["scenario"] == scn)]
        said = []
        for method in ("mht", "pmbm"):
            swapped = set(runs.loc[(runs["method"] == method) & (runs["principal_swapped"] > 0),
                                   "seed"].astype(int))
            said.append(f"`{method}` swaps in {len(swapped)}, {len(swapped & seeds)} of them "
                        f"among those")
        parts.append(f"{cond} {str(scn).replace('_', ' ')}: the likeliest history ends swapped "
                     f"in {len(seeds)}/{len(g)} runs ({'; '.join(said)})")
    return (" Measured by `python experiments/crossing/likelihood.py` (likelihood.md: the "
            "likeliest labelling of the two targets' detections under the trackers' own "
            "motion and sensor models, by a beam search; a tracker that reports the "
            "likeliest history swaps there whatever its pruning): " + "; ".join(parts) + ".")


def findings(df: pd.DataFrame, conditions: list[str],
             lk: pd.DataFrame | None = None,
             models: tuple[pd.DataFrame, pd.DataFrame] | None = None) -> list[str]:
    """The reading of the tables, its numbers taken from them (true when re-run)."""
    g = df.groupby(["condition", "scenario", "method"])

    def rate(c: str, scn: str, m: str, col: str) -> str:
        v = g.get_group((c, scn, m))[col]
        return f"{int(v.sum())}/{v.size}"

    def mean(c: str, scn: str, m: str, col: str, pct: bool = False) -> str:
        v = float(g.get_group((c, scn, m))[col].mean())
        return f"{100 * v:.0f} %" if pct else f"{v:.2f}"

    out = ["## Reading", ""]
    for c in conditions:
        out += [
            f"**{c}.** Track swaps at the crossing: gate-first GNN "
            f"{rate(c, 'crossing', 'gnn_gate_first', 'principal_swapped')} runs, JPDA "
            f"{rate(c, 'crossing', 'jpda', 'principal_swapped')}, PDA "
            f"{rate(c, 'crossing', 'pda', 'principal_swapped')} (side by side: "
            f"{rate(c, 'side_by_side', 'gnn_gate_first', 'principal_swapped')}, "
            f"{rate(c, 'side_by_side', 'jpda', 'principal_swapped')}, "
            f"{rate(c, 'side_by_side', 'pda', 'principal_swapped')}). "
            "Track / truth separation while close, side by side and crossing: GNN "
            f"{mean(c, 'side_by_side', 'gnn_gate_first', 'sep_ratio')} and "
            f"{mean(c, 'crossing', 'gnn_gate_first', 'sep_ratio')}, JPDA "
            f"{mean(c, 'side_by_side', 'jpda', 'sep_ratio')} and "
            f"{mean(c, 'crossing', 'jpda', 'sep_ratio')}, PDA "
            f"{mean(c, 'side_by_side', 'pda', 'sep_ratio')} and "
            f"{mean(c, 'crossing', 'pda', 'sep_ratio')}; both tracks end on one target with "
            f"PDA in {rate(c, 'side_by_side', 'pda', 'principal_merged')} and "
            f"{rate(c, 'crossing', 'pda', 'principal_merged')} runs, with JPDA in "
            f"{rate(c, 'side_by_side', 'jpda', 'principal_merged')} and "
            f"{rate(c, 'crossing', 'jpda', 'principal_merged')}. JPDA has a duplicate track "
            f"in {mean(c, 'side_by_side', 'jpda', 'duplicate_frac', True)} and "
            f"{mean(c, 'crossing', 'jpda', 'duplicate_frac', True)} of the frames; with the "
            f"soft-hit manager (`jpda_hit`) in "
            f"{mean(c, 'side_by_side', 'jpda_hit', 'duplicate_frac', True)} and "
            f"{mean(c, 'crossing', 'jpda_hit', 'duplicate_frac', True)}, with swaps in "
            f"{rate(c, 'side_by_side', 'jpda_hit', 'principal_swapped')} and "
            f"{rate(c, 'crossing', 'jpda_hit', 'principal_swapped')} runs and both tracks on "
            f"one target in {rate(c, 'side_by_side', 'jpda_hit', 'principal_merged')} and "
            f"{rate(c, 'crossing', 'jpda_hit', 'principal_merged')}. GNN loses a principal "
            f"track in {rate(c, 'side_by_side', 'gnn_gate_first', 'principal_lost')} and "
            f"{rate(c, 'crossing', 'gnn_gate_first', 'principal_lost')} runs, on the "
            f"likelihood cost (`gnn_nll`) in "
            f"{rate(c, 'side_by_side', 'gnn_nll', 'principal_lost')} and "
            f"{rate(c, 'crossing', 'gnn_nll', 'principal_lost')}, which swaps in "
            f"{rate(c, 'crossing', 'gnn_nll', 'principal_swapped')} crossing runs.",
            "",
        ]
    deferred = [m for m in ("mht", "pmbm", "gmphd") if (conditions[0], "crossing", m) in g.groups]
    for c in conditions:
        if not deferred:
            break
        parts = []
        for m in deferred:
            parts.append(
                f"`{m}` swaps in {rate(c, 'side_by_side', m, 'principal_swapped')} side by "
                f"side and {rate(c, 'crossing', m, 'principal_swapped')} crossing runs, has a "
                f"duplicate in {mean(c, 'side_by_side', m, 'duplicate_frac', True)} and "
                f"{mean(c, 'crossing', m, 'duplicate_frac', True)} of the frames, both tracks "
                f"on one target in {rate(c, 'side_by_side', m, 'principal_merged')} and "
                f"{rate(c, 'crossing', m, 'principal_merged')} runs, loses a principal track "
                f"in {rate(c, 'side_by_side', m, 'principal_lost')} and "
                f"{rate(c, 'crossing', m, 'principal_lost')}; HOTA "
                f"{mean(c, 'side_by_side', m, 'hota')} and {mean(c, 'crossing', m, 'hota')}, "
                f"GOSPA {mean(c, 'side_by_side', m, 'gospa')} and "
                f"{mean(c, 'crossing', m, 'gospa')} m")
        out += [f"**{c}, deferred decisions.** " + "; ".join(parts) + ". (JPDA with the "
                f"soft-hit manager: HOTA {mean(c, 'side_by_side', 'jpda_hit', 'hota')} and "
                f"{mean(c, 'crossing', 'jpda_hit', 'hota')}, GOSPA "
                f"{mean(c, 'side_by_side', 'jpda_hit', 'gospa')} and "
                f"{mean(c, 'crossing', 'jpda_hit', 'gospa')} m; gate-first GNN: HOTA "
                f"{mean(c, 'side_by_side', 'gnn_gate_first', 'hota')} and "
                f"{mean(c, 'crossing', 'gnn_gate_first', 'hota')}.)", ""]
    out += [
        "What the runs show (from the per-run tables and figures of this experiment):",
        "",
        "- **GNN swaps** happen at the crossing: a hard decision is never revisited, so when "
        "the detections are ambiguous for a few frames each track can leave on the other "
        "target. They grow with the noise and hardly change with the likelihood cost.",
        "- **PDA coalescence**: a detection inside two gates counts fully for both tracks, so "
        "the tracks are pulled together while the targets are close and often end on one "
        "of them; with the larger noise this is the rule even side by side at 2.5 m.",
        "- **JPDA**: the joint events make every detection exclusive, and as long as only the "
        "two principal tracks exist JPDA keeps them apart (its separation ratio stays near "
        "1, and `jpda_hit` hardly ever swaps or merges). Its failures here come from track "
        "management: with soft association every track with a gated detection counts a hit, "
        "so a track born near a target (from clutter next to it, or from one of its "
        "detections outside its gate) is confirmed on that target's detections and lives "
        "on as a duplicate; duplicates take part in the joint events, share the targets' "
        "detections, and are behind JPDA's switches and merges. Counting a hit only when "
        "`1 - miss_weight >= 0.5` removes nearly all of them.",
        "- **GNN track loss**: a young track has a larger covariance, hence a smaller `d2` "
        "to a target's detections than the established track; GNN on `d2` gives it the "
        "detection and the established track starves and is deleted (a replacement, not a "
        "swap). The likelihood cost `d2 + log|S|` makes this rarer.",
        "- **Deferred decisions** (`mht`, `pmbm`): an ambiguous frame is not decided; its "
        "best assignments live on as global hypotheses and later frames reweigh them, and "
        "both trackers start, confirm and delete tracks by their own scores or existence "
        "probabilities, which keeps the duplicates of soft association away. A swap that "
        "remains is the association the motion model prefers over the whole ambiguity "
        "among the hypotheses kept (N-scan window, number of global hypotheses): with "
        "the noisy condition's 1.2 m along-track noise the two tracks' along-track "
        "velocities are uncertain enough for a swapped history to score higher than the "
        "true one." + ("" if lk is None else likelihood_sentence(df, lk))
        + ("" if models is None else models_sentence(models)),
        "- **GM-PHD** (`gmphd`) keeps no memory of a missed object: a miss drops its "
        "weight to about `(1 - P_D) w`, below the extraction threshold, so its estimates "
        "drop out in missed frames (principal tracks count as lost when the last frame "
        "is one), and its labels follow the mixture's components, which two close "
        "targets can exchange.",
        "",
    ]
    return out


def main(directory: Path = HERE) -> Path:
    """RESULTS.md of ``directory`` from its results.csv and run.json."""
    require(directory, ("run.json", "results.csv"), "python experiments/crossing/run.py --seeds 20")
    run = json.loads((directory / "run.json").read_text())
    df = pd.read_csv(directory / "results.csv")
    write_markdown(directory / "RESULTS.md", run, df)
    print(f"wrote {directory / 'RESULTS.md'}")
    return directory / "RESULTS.md"


if __name__ == "__main__":
    from experiments.tables import no_arguments
    no_arguments(__doc__)
    main()
