"""KITTI tracking: the report step. Reads ``metrics.csv``, ``tuning.csv`` and
``configs.csv`` (written by ``run.py``) and writes ``RESULTS.md``.

    python experiments/kitti/report.py
"""

from __future__ import annotations

import sys as _sys
from pathlib import Path as _Path

if __package__ in (None, ""):     # run as a file: the repository's experiments package
    _sys.path.insert(0, str(_Path(__file__).resolve().parents[2]))

import argparse
from pathlib import Path

import pandas as pd

from experiments.kitti.definitions import (
    CHOSEN,
    CONFIRM,
    OBJECTIVE,
    PAPER,
    SAMPLER_SEED,
    SPACE,
    SPLITS,
    START,
    STARTUP_TRIALS,
    TRAIN,
    VAL,
)
from experiments.provenance import environment
from experiments.tables import require

HERE = Path(__file__).resolve().parent
METRICS = [("mota", "MOTA", "{:.3f}"), ("idf1", "IDF1", "{:.3f}"), ("hota", "HOTA", "{:.3f}"),
           ("gospa", "GOSPA (m)", "{:.3f}"), ("idsw", "IDsw", "{:.0f}"), ("fp", "FP", "{:.0f}"),
           ("fn", "FN", "{:.0f}")]


def _wide(metrics: pd.DataFrame, config: str, split: str) -> pd.DataFrame:
    m = metrics[(metrics["config"] == config) & (metrics["split"] == split)]
    return m.pivot_table(index="run", columns="metric", values="value", sort=False)


def _table(rows: list[list[str]], header: list[str]) -> str:
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(r) + " |" for r in rows]
    return "\n".join(lines)


def _cells(w: pd.Series) -> list[str]:
    return [fmt.format(w[m]) for m, _, fmt in METRICS]


def report(metrics: pd.DataFrame, tuning: pd.DataFrame, runs: pd.DataFrame) -> str:
    configs = list(runs["config"])
    overrides = dict(zip(runs["config"], runs["overrides"], strict=True))
    pooled = {(c, s): _wide(metrics, c, s).loc["all"] for c in configs for s in SPLITS}
    det = str(runs["detections"].iloc[0])
    min_score = runs["min_score"].iloc[0]
    out = ["# KITTI tracking: trackers scored on every car", ""]
    out += [
        "Produced by `python experiments/kitti/run.py --kitti PATH` (its compute step "
        "writes `tuning.csv`, `metrics.csv` and `configs.csv`, then `report.py` this "
        "file);",
        f"{environment()}.", "",
        "**Data.** The 21 KITTI tracking training sequences (labels and ORB-SLAM3 stereo "
        "ego poses), each converted by `trackfw-convert kitti` (t = frame / 10 s; "
        "targets: the `Car` labels, track id as target id). Detections: "
        + ("simulated from the labels with the calibrated lidar model "
           "(`--simulate lidar`, trackfw.simulate's `LidarModel` defaults at 10 Hz over the "
           "camera's -41..41 degrees, seed = the sequence number), measured `[x, y]`"
           if det == "simulated lidar" else f"a detector's output files in `{det}`, "
           f"measured `[x, y]`")
        + (f", detections below score {min_score} dropped" if pd.notna(min_score) else "")
        + ". The trackers see one position-only lidar.",
        "",
        f"**Split.** Tuned on the training half ({', '.join(TRAIN)}) only; reported on the "
        f"validation half ({', '.join(VAL)}).",
        "",
        "**Metrics** (`trackfw.evaluation.mot`, docs/evaluation.md): every labelled car in "
        "the sensor's coverage is scored; a track matches a car within 2 m (ego-plane "
        "centre distance); CLEAR MOT and IDF1 by motmetrics, HOTA by TrackEval, GOSPA "
        "(p = 2, c = 2 m) per frame, averaged. Pooled = over all sequences of the split.",
        "",
        "## Validation, pooled", "",
    ]
    rows = [[f"`{c}`", *_cells(pooled[(c, "val")]),
             f"{pooled[(c, 'train')]['mota']:.3f} / {pooled[(c, 'train')]['idf1']:.3f}"]
            for c in configs]
    out.append(_table(rows, ["configuration", *[h for _, h, _ in METRICS],
                             "train MOTA / IDF1"]))
    out += ["", "Configurations (Hydra overrides of `trackfw-run`):", ""]
    out += [f"- `{c}`: `{overrides[c]}`" for c in configs]
    out += ["", "`PAPER_LIDAR_XY` keeps the paper's calibrated lidar noise on x and y "
            "(the paper's lidar also measures velocity; this one does not)."]
    deferred = [c for c in ("mht", "mht_best", "pmbm", "gmphd") if c in configs]
    if deferred:
        out += ["", ", ".join(f"`{c}`" for c in deferred) + ": the deferred-decision "
                "trackers (docs/association.md) with their shipped parameters: their "
                "`clutter_density` (per m^2 (m/s)^2 for the simulated drives' "
                "four-column sensors; per m^2 on this position-only lidar), birth and "
                "existence thresholds were not tuned for these sequences."]
    nulls = [c for c in ("pmbm, report_coast_s null", "gmphd, report_coast_s null")
             if c in configs]
    if nulls:
        out += ["", ", ".join(f"`{c}`" for c in nulls) + ": without their "
                "`report_coast_s` (shipped: 1 s, docs/rfs.md), reporting every Bernoulli "
                "of the best hypothesis (every component) above the estimation "
                "(extraction) threshold. Outside the camera's view, where the labels end, "
                "`p_D` is 0 and only `p_S` per prediction lowers an existence (a weight), "
                "so they keep reporting a car that has left for some 6.8 s (68 "
                "predictions at 10 Hz): false track-frames."]

    chosen, paper = pooled[(CHOSEN, "val")], pooled[(PAPER, "val")]
    beats = {m: chosen[m] > paper[m] for m in ("mota", "idf1")}
    out += ["", "## The chosen configuration", "",
            f"`{CHOSEN}` (the tuning trial with the best pooled "
            f"({' + '.join(m.upper() for m in OBJECTIVE)}) / {len(OBJECTIVE)} on the training "
            f"half) against the paper's tracker on the validation half: MOTA "
            f"{chosen['mota']:.3f} vs {paper['mota']:.3f} "
            f"({'better' if beats['mota'] else 'NOT better'}), IDF1 {chosen['idf1']:.3f} vs "
            f"{paper['idf1']:.3f} ({'better' if beats['idf1'] else 'NOT better'}); identity "
            f"switches {chosen['idsw']:.0f} vs {paper['idsw']:.0f}, FP {chosen['fp']:.0f} vs "
            f"{paper['fp']:.0f}, FN {chosen['fn']:.0f} vs {paper['fn']:.0f}."]
    shipped = bool(runs["shipped_is_tuned"].iloc[0])
    out += ["", ("`conf/tracker/lidar_mot.yaml` ships this point: `trackfw-run "
                 "data.path=DIR tracker=lidar_mot` runs it." if shipped else
                 "**`conf/tracker/lidar_mot.yaml` is not this point** (run.py compares "
                 "the two trackers).")]
    out += ["", _limits(pooled, configs, tuning), "", _coasting(tuning)]

    out += ["", "## Validation, per sequence", ""]
    for c in configs:
        w = _wide(metrics, c, "val")
        rows = [[str(run), *_cells(w.loc[run])] for run in w.index]
        out += [f"### `{c}`", "", _table(rows, ["sequence", *[h for _, h, _ in METRICS]]), ""]

    top = tuning.sort_values(["objective", "trial"], ascending=[False, True], kind="stable")
    start = top[top["trial"] == 0].iloc[0]
    best = top.iloc[0]
    out += ["## Tuning (training half)", "", _search(tuning), "",
            f"Best trial {best.trial:.0f}: objective {best.objective:.4f} (MOTA {best.mota:.3f}, "
            f"IDF1 {best.idf1:.3f}); the first trial, the point shipped before this search, "
            f"{start.objective:.4f} (MOTA {start.mota:.3f}, IDF1 {start.idf1:.3f}). The five "
            "best trials and the worst by the objective, pooled over the training sequences "
            "(every trial in `tuning.csv`):", ""]
    rows = [[f"{r.trial:.0f}", f"`{r.overrides}`", f"{r.objective:.4f}", f"{r.mota:.3f}",
             f"{r.idf1:.3f}", f"{r.hota:.3f}", f"{r.idsw:.0f}", f"{r.fp:.0f}", f"{r.fn:.0f}"]
            for r in pd.concat([top.head(5), top.tail(1)]).itertuples()]
    out.append(_table(rows, ["trial", "overrides", "objective", "MOTA", "IDF1", "HOTA", "IDsw",
                             "FP", "FN"]))
    return "\n".join(out) + "\n"


def _search(tuning: pd.DataFrame) -> str:
    """What was searched, on what, how, and how many trials."""
    names = {"noise_var": "the lidar's x and y `measurement_noise_var` (one value for both, "
                          "m^2)",
             "gate_miss": "1 - `tracker.gate.probability`",
             "max_coast_s": "`tracker.manager.max_coast_s` (s)"}
    ranges = "; ".join(f"{names[k]} {lo:g} to {hi:g}" for k, (lo, hi) in SPACE.items())
    start = ", ".join(f"{k} {v}" for k, v in START.items())
    return (f"**Search.** One Optuna study of `tracker=lidar_mot` (with "
            "`tracker.manager.max_misses=1000`: deletion by `max_coast_s`) on the training "
            f"half only ({len(TRAIN)} sequences), maximising the pooled "
            f"({' + '.join(m.upper() for m in OBJECTIVE)}) / {len(OBJECTIVE)}: "
            f"{len(tuning)} trials, multivariate TPE sampler, seed {SAMPLER_SEED}, the first "
            f"{STARTUP_TRIALS} trials before it models the objective. Log-uniform: {ranges}; "
            f"categorical: the confirmation rule `confirm_hits/confirm_window` in "
            f"{', '.join(CONFIRM)}. Values are rounded to 4 significant digits before they "
            f"run (the overrides below are what ran). The first trial is the point shipped "
            f"before this search (the choice of the 32-point grid it replaced): {start}.")


def _limits(pooled: dict[tuple[str, str], pd.Series], configs: list[str],
            tuning: pd.DataFrame) -> str:
    """What limits the chosen configuration, from its own numbers."""
    c = pooled[(CHOSEN, "val")]
    best = str(tuning.loc[tuning["objective"].idxmax(), "overrides"])
    hits = _param(best, "tracker.manager.confirm_hits")
    n_gt, fn, fp, idsw = c["n_gt"], c["fn"], c["fp"], c["idsw"]
    return (
        "**What limits it.** Of the "
        f"{n_gt:.0f} scored car-frames, {fn:.0f} are missed ({fn / n_gt:.1%}) and "
        f"{fp:.0f} track-frames are false ({fp / n_gt:.1%} of the car-frames); identity "
        f"switches {idsw:.0f}. HOTA, which rewards localisation far tighter than the 2 m "
        f"of MOTA and IDF1, is lower: LocA {c['loca']:.3f}, DetA {c['deta']:.3f}, AssA "
        f"{c['assa']:.3f}; the lidar model reports a reference point pulled toward the "
        "sensor and wandering on the box (trackfw.simulate.LidarModel), not the label's "
        "centre, and the detections carry no velocity, so a new track's velocity is "
        "unknown until its second update. "
        + ("The false tracks grow with the coasting time (the table below): a"
           if _coast_rank(tuning) > 0 else "A")
        + " coasting track with no labelled car within 2 m (the car left "
        "the camera's view, or is occluded and no longer labelled) is a false one. "
        f"The chosen point confirms a track after {hits} detection(s)"
        + (" (at its first), which only works because the simulated detections have no "
           "clutter" if hits == "1" else "")
        + ": the simulated lidar sees every car in its field of view, occluded or not, "
        "with its calibrated defaults (no clutter, 99.5 % detection probability). A real "
        "detector misses occluded cars and adds false detections, so these numbers are "
        "an upper bound for the same trackers; on real detections, re-tune "
        "(`--detections DIR`, `--min-score`): confirmation and coasting will move.")


def _param(overrides: str, key: str) -> str:
    for item in overrides.split():
        if item.startswith(f"{key}="):
            return item.split("=", 1)[1]
    raise KeyError(key)


COAST = "tracker.manager.max_coast_s"


def _same_confirmation(tuning: pd.DataFrame) -> pd.DataFrame:
    """The trials with the chosen point's confirmation rule, by max_coast_s."""
    best = str(tuning.loc[tuning["objective"].idxmax(), "overrides"])
    rule = [_param(best, f"tracker.manager.confirm_{k}") for k in ("hits", "window")]
    keep = [[_param(str(o), f"tracker.manager.confirm_{k}") for k in ("hits", "window")]
            == rule for o in tuning["overrides"]]
    t = tuning[keep].copy()
    t["coast"] = [float(_param(str(o), COAST)) for o in t["overrides"]]
    return t.sort_values(["coast", "trial"], kind="stable")


def _coast_rank(tuning: pd.DataFrame, metric: str = "fp") -> float:
    """Spearman's rank correlation of max_coast_s and ``metric`` over those trials."""
    t = _same_confirmation(tuning)
    return float(t["coast"].rank().corr(t[metric].rank())) if len(t) > 2 else float("nan")


def _coasting(tuning: pd.DataFrame) -> str:
    """The tuning trials along max_coast_s, at the chosen confirmation rule."""
    t = _same_confirmation(tuning)
    best = str(tuning.loc[tuning["objective"].idxmax(), "overrides"])
    rule = "/".join(_param(best, f"tracker.manager.confirm_{k}") for k in ("hits", "window"))
    rows = [[f"{r.coast:g}", f"{r.trial:.0f}",
             _param(str(r.overrides), "tracker.sensors.lidar.measurement_noise_var"),
             _param(str(r.overrides), "tracker.gate.probability"), f"{r.mota:.3f}",
             f"{r.idf1:.3f}", f"{r.idsw:.0f}", f"{r.fp:.0f}", f"{r.fn:.0f}"]
            for r in t.itertuples()]
    lo, hi = t.iloc[0], t.iloc[-1]
    idsw = _coast_rank(tuning, "idsw")
    return ("How long a track may coast without a detection (`max_coast_s`) matters most "
            f"for the false tracks: over the {len(t)} trials with the chosen confirmation "
            f"rule {rule} (training half; the other parameters vary from trial to trial), "
            f"from {lo.coast:g} s to {hi.coast:g} s the false track-frames go from "
            f"{lo.fp:.0f} to {hi.fp:.0f} (Spearman's rank correlation of `max_coast_s` and "
            f"FP {_coast_rank(tuning):.2f}; a coasting track with no labelled car within "
            "2 m is a false track, e.g. past the last label of a car that left the view), "
            f"while the identity switches go from {lo.idsw:.0f} to {hi.idsw:.0f} (rank "
            f"correlation {idsw:.2f})"
            + (": a short coast ends the track of a car that is missed for longer"
               if idsw < 0 else "") + ".\n\n"
            + _table(rows, ["max_coast_s", "trial", "measurement_noise_var",
                            "gate probability", "MOTA", "IDF1", "IDsw", "FP", "FN"]))


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--dir", type=Path, default=HERE, help="where the CSV files are")
    ap.add_argument("--out", type=Path, default=None, help="default DIR/RESULTS.md")
    args = ap.parse_args(argv)
    tables = ("metrics.csv", "tuning.csv", "configs.csv")
    require(args.dir, tables, "python experiments/kitti/run.py")
    text = report(*(pd.read_csv(args.dir / name) for name in tables))
    out = args.out or args.dir / "RESULTS.md"
    out.write_text(text)
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
