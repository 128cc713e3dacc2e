"""The report step of experiments/best: trials.csv and scores.csv -> RESULTS.md.

    python experiments/best/report.py      # or: python -m experiments.best.report

keeps the hand-written analysis after the ``<!-- analysis -->`` marker.
"""

from __future__ import annotations

import sys as _sys
from pathlib import Path as _Path

if __package__ in (None, ""):     # run as a file: the repository's experiments package
    _sys.path.insert(0, str(_Path(__file__).resolve().parents[2]))

from pathlib import Path

import pandas as pd
import yaml

from experiments.tables import markdown_table as _table
from experiments.tables import require, write_keeping_analysis

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[1]
COMPONENTS = ("x", "y", "vx", "vy")
def markdown_table(df: pd.DataFrame) -> str:
    return _table(df, ".4g")


IDSW_WEIGHT = 0.01
"""The pick: the trial with the least ``objective + IDSW_WEIGHT * idsw_per_min``."""
MOT_SHOWN = ("mota", "idf1", "hota", "gospa", "fp_per_min", "idsw_per_min",
             "idsw_in_view_per_min", "idsw_reentry_per_min")




def mse_table(scores: pd.DataFrame) -> tuple[pd.DataFrame, dict[str, int], int]:
    """Fused MSE of each tracker beside the better raw sensor's; how many of the 8
    components each tracker has below it (``wins``, by tracker)."""
    mse = scores[scores["metric"].str.startswith("mse_")].assign(
        component=lambda d: d["metric"].str[4:])
    rows: list[dict[str, object]] = []
    wins: dict[str, int] = {}
    for (tracker, scen), sub in mse.groupby(["tracker", "scenario"], sort=False):
        row: dict[str, object] = {"tracker": tracker, "scenario": scen}
        for comp in COMPONENTS:
            c = sub[sub["component"] == comp].set_index("source")["value"]
            sensors = c.drop("fusion")
            better = float(sensors.min())
            row[comp] = float(c["fusion"])
            row[f"better_sensor_{comp}"] = f"{better:.4g} ({sensors.idxmin()})"
            wins[str(tracker)] = wins.get(str(tracker), 0) + int(c["fusion"] < better)
        rows.append(row)
    return pd.DataFrame(rows), wins, 4 * mse["scenario"].nunique()


def mot_table(scores: pd.DataFrame) -> pd.DataFrame:
    mot = scores[scores["source"].eq("fusion") & ~scores["metric"].str.startswith("mse_")]
    wide = mot.pivot_table(index=["tracker", "scenario"], columns="metric", values="value",
                           sort=False)
    wide["fp_per_min"] = 60.0 * wide["fp"] / wide["duration_s"]
    return wide[list(MOT_SHOWN)].reset_index()


def search_section(trials: pd.DataFrame | None) -> list[str]:
    spec = yaml.safe_load((ROOT / "conf" / "tune" / "best.yaml").read_text())
    sweeper = spec["hydra"]["sweeper"]
    lines = ["## The search", "",
             "Calibration drives: 2 highway and 2 bend recordings simulated with seed 1 "
             "(`multirun/tune/best_drives`), pooled into one objective per trial. "
             f"Optuna's TPE sampler (seed {sweeper['sampler']['seed']}), "
             f"{sweeper['n_trials']} trials, through Hydra's Optuna sweeper "
             "(`conf/tune/best.yaml`). Objective, minimised: `(1 - IDF1)` over every scored "
             "object plus the mean over x, y, vx, vy of fused MSE / the better raw sensor's "
             "MSE (docs/tuning.md). Searched:", ""]
    lines += [f"- `{k}`: `{v}`" for k, v in sweeper["params"].items()]
    lines += ["", "(The sweep ran with tracker=best_white's earlier motion, an IMM of CV and CT; "
              "its values are kept with the stationary mode below, but for max_coast_s.)"]
    lines.append("")
    if trials is None or not len(trials):
        lines += ["No sweep has run (`trials.csv` missing): the shipped values are not "
                  "the result of this search.", ""]
        return lines
    trials = trials.assign(pick=trials["objective"] + IDSW_WEIGHT * trials["idsw_per_min"])
    best = trials.sort_values("pick").iloc[0]
    top = trials.sort_values("objective").iloc[0]
    shipped = yaml.safe_load((ROOT / "conf" / "tracker" / "best_white.yaml").read_text())
    ship = {"tracker.sensors.radar.azimuth_noise_var":
            shipped["sensors"]["radar"]["azimuth_noise_var"],
            "tracker.sensors.radar.azimuth_rate_noise_var":
            shipped["sensors"]["radar"]["azimuth_rate_noise_var"],
            "tracker.manager.max_misses": shipped["manager"]["max_misses"],
            "tracker.manager.max_coast_s": shipped["manager"]["max_coast_s"],
            "tracker.manager.report_coast_s": shipped["manager"]["report_coast_s"]}
    same = all(k in best and abs(float(best[k]) - float(v)) <= 0.02 * abs(float(v))
               for k, v in ship.items())
    lines += [f"{len(trials)} trials finished; the sweep's best is trial {int(top['trial'])} "
              f"(objective {top['objective']:.4g}). IDF1 hardly separates the trials while "
              "their identity switches per minute differ threefold, so the pick is the trial "
              f"with the least objective + {IDSW_WEIGHT} x identity switches per minute "
              f"(`pick`): trial {int(best['trial'])} (objective {best['objective']:.4g}, "
              f"pick {best['pick']:.4g}). conf/tracker/best_white.yaml ships "
              + ("its values (to 2 %)." if same else
                 "values that are NOT this trial's: " + ", ".join(
                     f"`{k.split('.')[-1]}` {v}" for k, v in ship.items())), "",
              "The ten best trials by `pick`:", "",
              markdown_table(trials.sort_values("pick").head(10)), ""]
    return lines


def reentry_section(trials: pd.DataFrame | None) -> list[str]:
    """The study of what decides a re-entry (``reentry.py``: ``reentry_trials.csv``)."""
    if trials is None or not len(trials):
        return []
    best = trials.loc[trials["objective"].idxmin()]
    return ["## The stationary mode, the coast and the gate's cap", "",
            "tracker=best_white's motion is an IMM of a coordinated turn and a stationary model "
            "(`trackfw.motion.Stationary`: zero velocity, the position a random walk; the "
            "two switch with probability 1e-6 per frame). `reentry.py` chose, on the same "
            "seed-1 drives with the same objective and the rest of tracker=best as shipped, "
            "the stationary model's random walk (`psd`, m^2/s) and probability at birth "
            "(`p0`), the chi-square gate's distance cap (`max_distance_m`) and M-of-N's "
            f"`max_coast_s`: Optuna TPE (seed 0), {len(trials)} trials, the first two at "
            "the values first tried (see `STARTS` in reentry.py). Pick: trial "
            f"{int(best['trial'])} (objective {best['objective']:.4g}: psd "
            f"{best['psd']:.4g}, p0 {best['p0']:.4g}, max_distance_m "
            f"{best['max_distance_m']:.4g}, max_coast_s {best['max_coast_s']:.4g}); "
            "conf/tracker/best_white.yaml ships its psd and cap; its p0 and max_coast_s "
            "were chosen again with the birth gate below (every trial is in "
            "reentry_trials.csv).", "",
            "The eight best trials:", "",
            markdown_table(trials.sort_values("objective").head(8).drop(columns="seconds")),
            ""]


def births_section(births: pd.DataFrame | None) -> list[str]:
    """The birth gate and the stationary mode's probability at birth (``births.py``:
    ``births.csv``)."""
    if births is None or not len(births):
        return []
    wide = births.pivot_table(index="candidate", columns="scenario", sort=False,
                              values=["idsw_per_min", "idsw_in_view_per_min", "idf1",
                                      "hota", "gospa", "mse_ratio"])
    wide.columns = [f"{scen} {metric}" for metric, scen in wide.columns]
    wide = wide[sorted(wide.columns, key=lambda c: (c.split(" ")[0] != "highway", c))]
    return ["## The birth gate", "",
            "With the stationary mode and the cap, most switches left on the seed-1 bend "
            "were duplicates: a track in the wrong mode of its IMM misses its full gate "
            "once and the detection starts a second track, which takes the object "
            "(`switches.py`). M-of-N's `birth_gate_probability` keeps a detection inside a "
            "kept track's position gate (2 dof, capped at `birth_gate_max_m`) from starting "
            "a track. `births.py` scores these candidates on the seed-1 drives (7 highway "
            "and 7 bend runs; `mse_ratio`: fused / the better raw sensor's, the mean over "
            "x, y, vx, vy); the first is tracker=best as reentry.py chose it, the last as "
            "shipped:", "",
            markdown_table(wide.reset_index()), ""]


def radar_errors_section(study: pd.DataFrame | None, fit: pd.DataFrame | None) -> list[str]:
    """The radar's velocity error state and re-identification (``radar_errors.py``:
    ``radar_errors.csv``, ``radar_errors_fit.csv``), the study behind tracker=best (was
    best_reid)."""
    if study is None or not len(study):
        return []
    wide = study.pivot_table(index="candidate", columns="scenario", sort=False,
                             values=["idsw_per_min", "idsw_reentry_per_min", "idf1", "hota",
                                     "gospa", "mse_ratio", "ratio_y"])
    wide.columns = [f"{scen} {metric}" for metric, scen in wide.columns]
    wide = wide[sorted(wide.columns, key=lambda c: (c.split(" ")[0] != "highway", c))]
    lines = ["## The radar's velocity error and re-identification (tracker=best, was "
             "best_reid)", "",
             "What was left on the seed-1 bend after the birth gate: posts 100-150 m ahead "
             "that only the radar sees, whose track the IMM's coordinated turn takes (the "
             "radar's cross-range velocity is a slowly varying azimuth-rate error times the "
             "range, which a white-noise filter counts afresh every frame), and that drift "
             "15-75 m while out of view; and oncoming cars that leave the radar's cone in "
             "a bend and come back, seconds later, 12-150 m from their coasting track's "
             "prediction. `radar_errors.py` fits the radar's velocity error on the seed-1 "
             "drives (its residuals of every object beyond 100 m; along the line of sight "
             "in m/s, across it divided by the range, in rad/s) and scores tracker=best "
             "with it as a Gauss-Markov state in the `angular` frame, with "
             "`MOfNManagement.reidentify_probability` (a track confirmed now takes the "
             "identity of the only lost moving track within a 4-dof gate of it), and "
             "both, on the seed-1 drives (7 highway and 7 bend runs; `ratio_y`: fused / "
             "the better raw sensor's MSE of y). Two picks. `conf/tracker/best.yaml` "
             "(was best_reid.yaml): "
             "the fitted law with re-identification at 0.99999, the fewest switches on the "
             "bend of the rows that keep tracker=best_white's HOTA and GOSPA (1 - 1e-7 "
             "re-identified one wrong pair). `conf/tracker/best_errors.yaml`: the same "
             "with the lidar's reference-point error state of conf/tracker/correlated.yaml "
             "(the last row), the only row below the better sensor on all 8 components "
             "and the fewest switches on the bend, at the cost of the other objects' "
             "localisation (HOTA, GOSPA).", ""]
    if fit is not None:
        lines += ["The fit (`radar_errors_fit.csv`):", "", markdown_table(fit), ""]
    return lines + [markdown_table(wide.reset_index()), ""]


def study_table(study: pd.DataFrame, knob: str) -> pd.DataFrame:
    """A seed-1 study's rows (one per base, ``knob`` value and scenario) as one row per
    base and value: the identity metrics and HOTA, GOSPA of each scenario, highway
    first."""
    wide = study.pivot_table(index=["base", knob], columns="scenario", sort=False,
                             values=["idsw_per_min", "idsw_reentry_per_min", "idf1", "hota",
                                     "gospa"])
    wide.columns = [f"{scen} {metric}" for metric, scen in wide.columns]
    return wide[sorted(wide.columns, key=lambda c: (c.split(" ")[0] != "highway", c))]


def reid_reach_section(study: pd.DataFrame | None) -> list[str]:
    """The re-identification gate's manoeuvre (``reid_reach.py``: ``reid_reach.csv``)."""
    if study is None or not len(study):
        return []
    wide = study_table(study, "accel_mps2")
    from experiments.best.reid_reach import picks
    pick = picks(study)
    chosen = ", ".join(f"{r.base} {r.accel_mps2:g} m/s^2 ({r.idsw_per_min_both:.3g} switches "
                       f"a minute, highway and bend summed, against "
                       f"{r.idsw_per_min_both_at_0:.3g} without)" for r in pick.itertuples())
    return ["## The re-identification gate's manoeuvre (tracker=best)", "",
            "What was left on the seed-1 bend with the re-identification above: oncoming "
            "cars that left every sensor's coverage for 2-8 s and came back 20-150 m from "
            "their coasting track's prediction (the track coasts straight while the car "
            "follows the road's curve). `MOfNManagement.reidentify_accel_mps2` widens the "
            "lost track's covariance in the re-identification gate by that of an unknown "
            "constant acceleration of that standard deviation per axis over its gap. "
            "`reid_reach.py` scores each base with each acceleration on the seed-1 drives "
            "(7 highway and 7 bend runs; `best_reid` is today's tracker=best, `best + re-id` "
            "tracker=best_white with re-identification). Its rule, stated before the run: "
            "per base the fewest switches summed over both scenarios, ties to the smaller "
            "acceleration, among the values that keep HOTA within 0.005 of the base's. "
            f"Picks: {chosen}. conf/tracker/best.yaml and best_errors.yaml ship 1 m/s^2.",
            "", markdown_table(wide.reset_index()), ""]


def reid_choice_section(study: pd.DataFrame | None) -> list[str]:
    """Which lost track the re-identification takes (``reid_choice.py``:
    ``reid_choice.csv``)."""
    if study is None or not len(study):
        return []
    wide = study_table(study, "choice")
    from experiments.best.reid_choice import picks
    pick = picks(study)
    chosen = ", ".join(f"{r.base} {r.choice} ({r.idsw_per_min_both_likeliest:.3g} switches a "
                       f"minute with likeliest, {r.idsw_per_min_both_unique:.3g} with unique, "
                       f"highway and bend summed)" for r in pick.itertuples())
    return ["## Which lost track the re-identification takes (tracker=best_errors)", "",
            "What was left on the seed-1 bend with tracker=best_errors: two objects back in "
            "view with their old track still kept; one an oncoming car whose lost track lay "
            "well inside the re-identification gate (d^2 5.8 of 28.5) beside a second one, "
            "a car lost 17 s earlier 300 m away whose gate the manoeuvre had widened to hold "
            "it, so the rule \"the only lost track in the gate\" took neither. "
            "`MOfNManagement.reidentify_choice=likeliest` takes the lost track of least "
            "`d^2 + ln det S` in the gate when the new track is also the likeliest for it. "
            "`reid_choice.py` scores tracker=best and tracker=best_errors with each choice "
            "on the seed-1 drives (7 highway and 7 bend runs). Its rule, stated before the "
            "run: likeliest when it gives fewer switches summed over both scenarios with "
            "HOTA on neither more than 0.005 below unique's. "
            f"Picks: {chosen}. conf/tracker/best_errors.yaml ships likeliest; "
            "conf/tracker/best.yaml does not yet (the experiments run on it, the ablations, "
            "KITTI and the runtime benchmark, were not re-run for it this time).",
            "", markdown_table(wide.reset_index()), ""]


def per_model_section(study: pd.DataFrame | None) -> list[str]:
    """The IMM's per-model association (``per_model.py``: ``per_model.csv``)."""
    if study is None or not len(study):
        return []
    wide = study_table(study, "variant")
    from experiments.best.per_model import picks
    verdicts = ", ".join(f"{r.variant}: {'picked' if r.pick else 'rejected'} "
                         f"({r.idsw_per_min_both:.3g} switches a minute, highway and bend "
                         f"summed, against {r.idsw_per_min_both_off:.3g} off)"
                         for r in picks(study).itertuples())
    return ["## The IMM's per-model association (tracker=best_errors)", "",
            "What was left on the seed-1 bend over 20 runs (`switches.py --seed 1 --runs 20 "
            "--tracker best_errors`): 10 switches, 8 of them posts and parked cars, 7 of "
            "those back in view after 1-16 s unseen; in one, the post's IMM had gone 59 % "
            "coordinated turn after a lidar hit with a held velocity, and its mixture coasted "
            "10+ m from the post while the stationary model's prediction stayed on it, "
            "beyond the capped gate. `InteractingMultipleModel.per_model_association` scores "
            "each model's prediction as a candidate of its own (the union of the "
            "model-matched gates); `per_model_min_probability` keeps the models less likely "
            "than it out. `per_model.py` scores tracker=best_errors with each variant on "
            "the seed-1 drives (20 highway and 20 bend runs). Its rule, stated before each "
            "run: a variant is picked when it gives fewer switches summed over both "
            f"scenarios than off with HOTA on neither more than 0.005 below. {verdicts}.",
            "", markdown_table(wide.reset_index()), ""]


def reid_static_section(study: pd.DataFrame | None) -> list[str]:
    """The re-identification of roadside objects (``reid_static.py``:
    ``reid_static.csv``)."""
    if study is None or not len(study):
        return []
    study = study.assign(static_max_m=study["static_max_m"].astype(str))
    wide = study_table(study, "static_max_m")
    from experiments.best.reid_static import picks
    pick = picks(study)
    chosen = ", ".join(
        f"{r['base']} {r['static_max_m']}{' m' if r['static_max_m'] != 'none' else ''} "
        f"({r['idsw_per_min_both_' + r['static_max_m']]:.3g} switches a minute, "
        f"highway and bend summed, against {r['idsw_per_min_both_none']:.3g} without)"
        for _, r in pick.iterrows())
    return ["## The re-identification of roadside objects (tracker=best_errors)", "",
            "The per-model association above rejected, the posts and parked cars back in "
            "view were still the bend's main source of switches: of the 6 on the seed-1 "
            "bend (20 runs) whose old track was still kept, 3 had it in its stationary "
            "model only 1.5-2.6 m from the object and 1 had the stationary model 0.96 m "
            "away under a turn-model mixture 16 m off (`switches.py`, which prints each "
            "model's distance). The moving objects' re-identification leaves them out (the "
            "speed floor). `MOfNManagement.reidentify_static_max_m` gives a slow track "
            "confirmed in this frame the identity of the nearest slow lost track within "
            "that distance (with an IMM, the position of a slow model counts), mutually "
            "nearest. `reid_static.py` scores tracker=best and tracker=best_errors without "
            "it and with 2 and 3 m on the seed-1 drives (20 highway and 20 bend runs; on 7 "
            "runs, its first version, nothing changed at any distance). Its rule, stated "
            "before the run: the distance with the fewest switches summed over both "
            "scenarios, ties to the smaller, among those with fewer than without it and HOTA "
            f"on neither more than 0.005 below; else none. Picks: {chosen}. "
            "conf/tracker/best_errors.yaml ships 2 m; conf/tracker/best.yaml does not yet "
            "(the experiments run on it were not re-run for it this time). Three of the "
            "four cases above it does not take: the object had two tracks at once, both "
            "kept, and the match moved from one to the other (a duplicate, not a lost "
            "track: the new track was born while the old one was still hit).",
            "", markdown_table(wide.reset_index()), ""]


def confirm_gate_section(study: pd.DataFrame | None) -> list[str]:
    """The confirmation gate (``confirm_gate.py``: ``confirm_gate.csv``)."""
    if study is None or not len(study):
        return []
    wide = study_table(study, "confirm_gate")
    from experiments.best.confirm_gate import picks
    chosen = ", ".join(
        f"{r['base']} {r['confirm_gate']} ({r['idsw_per_min_both_on, slow']:.3g} switches "
        f"a minute with it for slow tracks, {r['idsw_per_min_both_on']:.3g} for all, "
        f"{r['idsw_per_min_both_off']:.3g} without, highway and bend summed)"
        for _, r in picks(study).iterrows())
    return ["## The confirmation gate (tracker=best_errors)", "",
            "What the roadside re-identification left on the seed-1 bend (20 runs, "
            "tracker=best_errors: 9 switches, `switches.py`): posts and parked cars with two "
            "tracks at once. Traced on one (bend-16): a second track is born at a stray "
            "radar detection ~19 m from the post, outside the birth gate; the post's next "
            "detections update it (its covariance is wide), it converges to within 2-4 m of "
            "the post's track and is confirmed while that one is still hit; the two are then "
            "hit in turn and the match moves between them. `MOfNManagement.confirm_gate` "
            "deletes a tentative track that reaches `confirm_hits` inside the birth gate of "
            "a kept confirmed or coasting track instead of confirming it (it was never "
            "output: no identity is lost), unless both were hit in this frame (two "
            "detections in one scan: two objects); `confirm_gate_max_speed_mps` limits it "
            "to tracks slower than that. `confirm_gate.py` scores tracker=best and "
            "tracker=best_errors without it, with it, and with it for tracks below 3 m/s on "
            "the seed-1 drives (20 highway and 20 bend runs); its docstring says how the "
            "exception came about (a first version without it cost a dense city drive of "
            "neither set MOTA 0.946 -> 0.917). Its rule, stated before the run: of the two "
            "variants, those with fewer switches summed over both scenarios than off and "
            "HOTA on neither more than 0.005 below, the one with the fewest (ties: the slow "
            "one). "
            f"Picks: {chosen}. conf/tracker/best_errors.yaml ships the pick; "
            "conf/tracker/best.yaml does not yet (the experiments run on it were not re-run "
            "for it this time).",
            "", markdown_table(wide.reset_index()), ""]


def write_results(directory: Path) -> Path:
    scores = pd.read_csv(directory / "scores.csv")
    trials_path = directory / "trials.csv"
    trials = pd.read_csv(trials_path) if trials_path.is_file() else None
    reentry_path = directory / "reentry_trials.csv"
    reentry = pd.read_csv(reentry_path) if reentry_path.is_file() else None
    births_path = directory / "births.csv"
    births = pd.read_csv(births_path) if births_path.is_file() else None
    study_path, fit_path = directory / "radar_errors.csv", directory / "radar_errors_fit.csv"
    study = pd.read_csv(study_path) if study_path.is_file() else None
    fit = pd.read_csv(fit_path) if fit_path.is_file() else None
    reach_path = directory / "reid_reach.csv"
    reach = pd.read_csv(reach_path) if reach_path.is_file() else None
    choice_path = directory / "reid_choice.csv"
    choice = pd.read_csv(choice_path) if choice_path.is_file() else None
    per_model_path = directory / "per_model.csv"
    per_model = pd.read_csv(per_model_path) if per_model_path.is_file() else None
    static_path = directory / "reid_static.csv"
    static = pd.read_csv(static_path) if static_path.is_file() else None
    gate_path = directory / "confirm_gate.csv"
    gate = pd.read_csv(gate_path) if gate_path.is_file() else None
    mse, wins, total = mse_table(scores)
    mot = mot_table(scores)
    lines = [
        "# tracker=best: tuned by search for identity and MSE, scored on other drives",
        "",
        "Regenerate (the re-entry study, the birth gate's comparison, the radar's error "
        "state, the re-identification's manoeuvre and choice, the IMM's per-model "
        "association, the re-identification of roadside objects, the confirmation gate, "
        "then the seed-0 scoring "
        "and this file, "
        "which is what wrote it; `run.py` without `--skip-sweep` also runs the sweep below "
        "again):",
        "",
        "    python experiments/best/reentry.py && python experiments/best/births.py && "
        "python experiments/best/radar_errors.py && python experiments/best/reid_reach.py "
        "&& python experiments/best/reid_choice.py && python experiments/best/per_model.py "
        "&& python experiments/best/reid_static.py --jobs 2 "
        "&& python experiments/best/confirm_gate.py --jobs 2 "
        "&& python experiments/best/run.py --skip-sweep",
        "",
        "tracker=best is tracker=best_white (the sections up to the birth gate tuned it; "
        "the base of every study here) with the radar's velocity error state and "
        "M-of-N's re-identification (the last two sections; it was tracker=best_reid).",
        "",
        *search_section(trials),
        *reentry_section(reentry),
        *births_section(births),
        *radar_errors_section(study, fit),
        *reid_reach_section(reach),
        *reid_choice_section(choice),
        *per_model_section(per_model),
        *reid_static_section(static),
        *confirm_gate_section(gate),
        "## Scored on the seed-0 drives (7 runs per scenario)",
        "",
        "Fused MSE of the target (the paper's score) beside the better raw sensor:",
        "",
        markdown_table(mse),
        "",
        "Below the better raw sensor: " + ", ".join(
            f"tracker={k} on {v} of {total} components" for k, v in wins.items()) + ".",
        "",
        "Every scored object (docs/evaluation.md; `idsw_reentry_per_min`: switches after "
        "the object left every sensor's coverage for at least 1 s, `idsw_in_view_per_min`: "
        "the others):",
        "",
        markdown_table(mot),
        "",
        "Against issue 11's targets (IDF1 >= 0.90, at most 1 identity switch per minute, "
        "MSE below the better sensor on at least 7 of 8 components; issue 11 asks them of "
        "tracker=best) and issue 17's (all 8):",
        "",
    ]
    for tracker in ("best_white", "best", "best_errors"):
        sub = mot[mot["tracker"] == tracker].set_index("scenario")
        if not len(sub):
            continue
        for scen, row in sub.iterrows():
            lines.append(f"- tracker={tracker}, {scen}: IDF1 {row['idf1']:.4g} "
                         f"({'met' if row['idf1'] >= 0.90 else 'missed'}); identity switches "
                         f"{row['idsw_per_min']:.4g} per minute "
                         f"({'met' if row['idsw_per_min'] <= 1.0 else 'missed'}), of which "
                         f"{row['idsw_in_view_per_min']:.4g} in view.")
        won = wins.get(tracker, 0)
        lines.append(f"- tracker={tracker}, MSE: {won} of {total} components "
                     f"({'7 of 8 met' if won >= total - 1 else '7 of 8 missed'}; "
                     f"{'all 8 met' if won == total else 'all 8 missed'}).")
    lines.append("")
    return write_keeping_analysis(directory / "RESULTS.md", "\n".join(lines) + "\n")


def main(directory: Path = HERE) -> Path:
    require(directory, ("scores.csv",), "python experiments/best/run.py")
    out = write_results(directory)
    print(f"wrote {out}")
    return out


if __name__ == "__main__":
    from experiments.tables import no_arguments
    no_arguments(__doc__)
    main()
