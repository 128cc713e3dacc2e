"""The report step of the paper reproduction: the tables of run.py -> RESULTS.md.

    python experiments/paper/report.py      # or: python -m experiments.paper.report

Reads ``metrics.csv`` (the MSE of every source and component: the tracked seed and the
raw-sensor check seeds), ``availability.csv``, ``diagnostics.csv`` (per scenario and
tracker variant: the pooled fused MSE, availability and the numbers behind the Fusion
behaviour), ``calibration.csv`` (the re-estimated noise matrices) and ``run.json`` (the
command, the run time, the figures), all written beside this file by ``run.py`` (the
compute step), which ends by calling this.
"""

from __future__ import annotations

import sys as _sys
from pathlib import Path as _Path

if __package__ in (None, ""):     # run as a file: the repository's experiments package
    _sys.path.insert(0, str(_Path(__file__).resolve().parents[2]))

import json
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from experiments.tables import require

HERE = Path(__file__).resolve().parent
COMPONENTS = ("x", "y", "vx", "vy")
SCENARIOS = ("highway", "bend")
#: Tables I (highway) and II (bend) of the paper.
PAPER = {
    "highway": {"radar": (0.33, 0.43, 0.15, 0.25), "lidar": (0.55, 0.16, 0.28, 0.31),
                "fusion": (0.39, 0.21, 0.19, 0.27)},
    "bend": {"radar": (0.8, 0.5, 0.16, 0.33), "lidar": (0.61, 0.15, 0.45, 0.38),
             "fusion": (0.65, 0.19, 0.29, 0.36)},
}
TOLERANCE = 0.35


@dataclass
class Tables:
    """What run.py wrote, by scenario."""

    run: dict[str, Any]                        # run.json
    metrics: dict[str, pd.DataFrame]           # the tracked seed: source, component, mse
    checks: dict[str, dict[int, pd.DataFrame]]  # raw sensors of the check seeds
    availability: dict[str, pd.DataFrame]
    diagnostics: dict[str, dict[str, Any]]     # the reference tracker's row
    variants: dict[str, dict[str, dict[str, Any]]]  # label -> row (empty: not run)
    calibration: pd.DataFrame

    @classmethod
    def load(cls, directory: Path) -> Tables:
        run = json.loads((directory / "run.json").read_text())
        m = pd.read_csv(directory / "metrics.csv")
        a = pd.read_csv(directory / "availability.csv")
        d = pd.read_csv(directory / "diagnostics.csv")
        rows = {name: {r["variant"]: r.to_dict() for _, r in d[d["scenario"] == name].iterrows()}
                for name in SCENARIOS}
        return cls(
            run=run,
            metrics={n: m[(m["scenario"] == n) & m["tracked"]] for n in SCENARIOS},
            checks={n: {s: m[(m["scenario"] == n) & ~m["tracked"] & (m["seed"] == s)]
                        for s in run["check_seeds"]} for n in SCENARIOS},
            availability={n: a[a["scenario"] == n].drop(columns="scenario") for n in SCENARIOS},
            diagnostics={n: rows[n]["reference (paper)"] for n in SCENARIOS},
            variants={n: rows[n] if run["variants"] else {} for n in SCENARIOS},
            calibration=pd.read_csv(directory / "calibration.csv"),
        )


def mse_of(metrics: pd.DataFrame, source: str) -> np.ndarray:
    m = metrics[metrics["source"] == source].set_index("component")["mse"]
    return np.array([float(m[c]) for c in COMPONENTS])


def _f(v: float, digits: int = 2) -> str:
    return "n/a" if not np.isfinite(v) else f"{v:.{digits}f}"


def raw_table(name: str, metrics: pd.DataFrame, checks: dict[int, pd.DataFrame]) -> list[str]:
    head = ("| MSE | Radar | paper | ratio | Lidar | paper | ratio |"
            + "".join(f" ratios seed {s} (R / L) |" for s in checks))
    lines = [head, "|---" * (7 + len(checks)) + "|"]
    ok = True
    radar, lidar = mse_of(metrics, "radar"), mse_of(metrics, "lidar")
    p_r, p_l = np.array(PAPER[name]["radar"]), np.array(PAPER[name]["lidar"])
    for k, c in enumerate(COMPONENTS):
        rr, rl = radar[k] / p_r[k], lidar[k] / p_l[k]
        ok &= abs(rr - 1) <= TOLERANCE and abs(rl - 1) <= TOLERANCE
        row = (f"| {c} | {_f(radar[k])} | {p_r[k]:g} | {_f(rr)} | {_f(lidar[k])} | "
               f"{p_l[k]:g} | {_f(rl)} |")
        for m in checks.values():
            cr, cl = mse_of(m, "radar")[k] / p_r[k], mse_of(m, "lidar")[k] / p_l[k]
            row += f" {_f(cr)} / {_f(cl)} |"
        lines.append(row)
    lines.append("")
    lines.append(f"Seed 0: every ratio within 1 +- {TOLERANCE:.2f}: **{'yes' if ok else 'NO'}**.")
    for s, m in checks.items():
        worst = max(abs(mse_of(m, src)[k] / PAPER[name][src][k] - 1)
                    for src in ("radar", "lidar") for k in range(4))
        lines.append(f"Seed {s}: largest deviation from the paper {worst * 100:.0f} %.")
    return lines


def tables_section(t: Tables) -> list[str]:
    lines: list[str] = []
    for label, name in (("Table I", "highway"), ("Table II", "bend")):
        m = t.metrics[name]
        lines += [f"### {label}: car following on a {'highway' if name == 'highway' else 'bend'}"
                  " (7 runs, seed 0)", "",
                  "| MSE | Radar | Lidar | Fusion | paper Radar | paper Lidar | paper Fusion |",
                  "|---|---|---|---|---|---|---|"]
        vals = {s: mse_of(m, s) for s in ("radar", "lidar", "fusion")}
        for k, c in enumerate(COMPONENTS):
            lines.append(f"| {c} | " + " | ".join(_f(vals[s][k]) for s in vals) + " | "
                         + " | ".join(f"{PAPER[name][s][k]:g}" for s in vals) + " |")
        lines.append("")
    return lines


def availability_section(t: Tables) -> list[str]:
    lines = ["| scenario | source | availability | longest outage (s) | frames with ground "
             "truth | found |", "|---|---|---|---|---|---|"]
    for name in SCENARIOS:
        a = t.availability[name]
        for _, r in a.iterrows():
            lines.append(f"| {name} | {str(r['source']).capitalize()} | "
                         f"{_f(float(r['availability']), 3)} | "
                         f"{_f(float(r['longest_outage_s']))} | {int(r['n_frames'])} | "
                         f"{int(r['n_found'])} |")
    return lines


def between(name: str, metrics: pd.DataFrame) -> tuple[list[bool], np.ndarray, np.ndarray,
                                                       np.ndarray]:
    r, li, f = (mse_of(metrics, s) for s in ("radar", "lidar", "fusion"))
    return ([bool(min(a, b) <= c <= max(a, b)) for a, b, c in zip(r, li, f, strict=True)],
            r, li, f)


def calibration_section(t: Tables) -> list[str]:
    lines = ["`trackfw-calibrate scenario=calibration seed=0 inflation=1.5` (the 10-minute "
             "calibration drive, independent of the evaluation drives), re-run here:", "",
             "| sensor | | x | y | vx | vy |", "|---|---|---|---|---|---|"]
    for _, r in t.calibration.iterrows():
        fmt = ".3g" if r["quantity"] in ("bias", "P_S raw") else ".4g"
        lines.append(f"| {r['sensor']} | {r['quantity']} | " + " | ".join(
            f"{float(r[c]):{fmt}}" for c in COMPONENTS) + " |")
    same = t.run["calibration_matches_paper_yaml"]
    lines += ["", f"conf/tracker/paper.yaml holds these values: **{'yes' if same else 'NO'}**."]
    return lines


def write_results(t: Tables, out: Path) -> Path:
    lines = ["# Reproduction of Hajri & Rahal, section IV (Tables I and II)", "",
             "Written by:", "", "```bash", t.run["command"], "```", "",
             "Every number below is what `trackfw-run scenario=highway` and `trackfw-run "
             "scenario=bend` print (seed 0, 7 repetitions of 55 s each, the reference "
             "tracker `tracker=paper` with the noise matrices of the calibration drive); "
             "the raw Radar and Lidar rows are the simulated sensors' object lists scored by "
             "the paper's nearest-non-static rule (docs/evaluation.md). "
             "Runtime of this script: "
             f"{t.run['tracking_s']:.0f} s for the tracking (reference and "
             "variants).", ""]
    lines += ["## 1. Raw sensors against the paper (the simulator's calibration)", "",
              "The sensor error models (docs/simulator.md) are calibrated so that the raw "
              f"MSEs land within +-{TOLERANCE * 100:.0f} % of the paper's Radar and Lidar "
              "columns; ratio = measured / paper.", ""]
    for name in SCENARIOS:
        lines += [f"### {name}", ""] + raw_table(name, t.metrics[name],
                                                  t.checks[name]) + [""]
    lines += ["## 2. Tables I and II", ""] + tables_section(t)
    lines += ["## 3. Availability and longest outage", "",
              "Availability = frames where the source reports the target / frames with "
              "ground truth; the longest outage is measured from found frame to found frame "
              "(a source that never loses the target reports its frame period). Fusion has "
              "one output frame per input frame of either sensor.", ""]
    lines += availability_section(t) + [""]
    lines += ["## 4. Does the reproduction show the paper's conclusions?", ""]
    diag, vdiag = t.diagnostics, t.variants
    for name in SCENARIOS:
        flags, r, li, f = between(name, t.metrics[name])
        d = diag[name]
        av = t.availability[name].set_index("source")
        comp = ", ".join(f"{c} {'yes' if ok else 'no'}" for c, ok in
                         zip(COMPONENTS, flags, strict=True))
        lines += [f"### {name}", "",
                  f"- Fusion between Radar and Lidar on each component: {comp}.",
                  f"- Longest outage: Fusion {_f(float(av.loc['fusion', 'longest_outage_s']))}"
                  f" s, Radar {_f(float(av.loc['radar', 'longest_outage_s']))} s, Lidar "
                  f"{_f(float(av.loc['lidar', 'longest_outage_s']))} s.",
                  f"- Fusion availability at lidar frames {_f(d['avail_at_lidar_frames'], 3)} "
                  f"(Lidar's own: {_f(float(av.loc['lidar', 'availability']), 3)}), at radar "
                  f"frames {_f(d['avail_at_radar_frames'], 3)} (Radar's own: "
                  f"{_f(float(av.loc['radar', 'availability']), 3)}).",
                  f"- While the radar has lost the target (its last frame did not report it) "
                  f"Fusion reports it in {_f(d['avail_radar out'], 3)} of "
                  f"{int(d['frames_radar out'])} fused frames; while the lidar has: "
                  f"{_f(d['avail_lidar out'], 3)} of {int(d['frames_lidar out'])}; while both "
                  f"see it: {_f(d['avail_both in'], 3)}.",
                  f"- The fused target track is newborn (hits = 1: its state is that frame's "
                  f"raw detection) in {d['birth_fraction'] * 100:.0f} % of the frames where "
                  f"Fusion reports the target, and in {d['lost_while_seen'] * 100:.0f} % a "
                  f"target track that Fusion reported in the previous frame was lost although "
                  f"the sensor reported the target; median track age "
                  f"{d['median_hits']:.0f} hits, mean {d['mean_hits']:.1f}.", ""]
        if vdiag[name]:
            lines += ["Fusion of the reference and of variants built from the framework's "
                      "components (the reference is unchanged):", "",
                      "| variant | x | y | vx | vy | availability | newborn | lost while seen "
                      "| track changes |",
                      "|---|---|---|---|---|---|---|---|---|"]
            for label, vd in vdiag[name].items():
                m = np.array([vd[c] for c in COMPONENTS])
                avail = vd["availability"]
                newborn = (f"{vd['birth_fraction'] * 100:.0f} %",
                           f"{vd['lost_while_seen'] * 100:.0f} %")
                if label.startswith("M-of-N"):
                    newborn = ("n/a", "n/a")
                lines.append(f"| {label} | " + " | ".join(_f(v) for v in m)
                             + f" | {_f(avail, 3)} | {newborn[0]} | {newborn[1]} | "
                             f"{vd['switch_fraction'] * 100:.0f} % |")
            lines += ["", "newborn: share of the reported target frames whose fused track "
                      "has 1 hit (n/a with M-of-N: tracks are reported from their 3rd hit); "
                      "lost while seen: of those, the frames where the previous fused frame "
                      "had the target; track changes: share of successive reported frames "
                      "where the target's fused track changes.", ""]
    lines += explanation(t)
    lines += ["## 5. Noise matrices", ""] + calibration_section(t) + [""]
    lines += ["## 6. Figures", "",
              "One repetition per scenario (the first), as in the paper: Radar (green) at its "
              "true value, Lidar (red) + offset, Fusion (blue) + 2 offset, RTK ground truth "
              "in black; and the ego trajectory (the paper's Figure 9).", ""]
    for p in t.run["figures"]:
        lines.append(f"- [`{p}`]({p})")
    lines.append("")
    out.write_text("\n".join(lines), encoding="utf-8")
    return out


def explanation(t: Tables) -> list[str]:
    """The reading of section 4 (generated from the numbers, so it stays true)."""
    diag, vdiag = t.diagnostics, t.variants
    dh, db = diag["highway"], diag["bend"]
    fl_h, *_ = between("highway", t.metrics["highway"])
    fl_b, *_ = between("bend", t.metrics["bend"])
    share_l = 25.0 / 40.0
    mix = {name: share_l * mse_of(t.metrics[name], "lidar")
           + (1 - share_l) * mse_of(t.metrics[name], "radar") for name in SCENARIOS}
    fus = {name: mse_of(t.metrics[name], "fusion") for name in SCENARIOS}
    av = {name: t.availability[name].set_index("source") for name in SCENARIOS}
    lines = [
        "### Reading", "",
        f"**Between Radar and Lidar.** Fusion lands between the two sensors on {sum(fl_h)} of "
        f"4 components on the highway and {sum(fl_b)} of 4 in the bends, as the paper "
        "finds, but not because it filters: the fused target track is newborn in "
        f"{dh['birth_fraction'] * 100:.0f} % (highway) and {db['birth_fraction'] * 100:.0f} % "
        "(bend) of the frames, so the Fusion output is mostly the raw measurement of "
        "whichever sensor sent the frame. A frame-weighted mix of the raw sensors (25 lidar "
        f"frames for 15 radar frames per second: {share_l:.3f} Lidar + {1 - share_l:.3f} "
        "Radar) predicts the Fusion MSE: highway "
        + ", ".join(f"{c} {mix['highway'][k]:.2f} (Fusion {fus['highway'][k]:.2f})"
                    for k, c in enumerate(COMPONENTS))
        + "; bend " + ", ".join(f"{c} {mix['bend'][k]:.2f} (Fusion {fus['bend'][k]:.2f})"
                                for k, c in enumerate(COMPONENTS)) + ".", "",
        "**Available when a sensor drops out.** Partly. Fusion never loses the target for "
        f"long (longest outage {_f(float(av['highway'].loc['fusion', 'longest_outage_s']))} s "
        f"on the highway, {_f(float(av['bend'].loc['fusion', 'longest_outage_s']))} s in the "
        f"bends, against the radar's {_f(float(av['highway'].loc['radar', 'longest_outage_s']))}"
        f" s and {_f(float(av['bend'].loc['radar', 'longest_outage_s']))} s), but at every "
        "frame it reports the target exactly when the sensor of that frame does: its "
        f"availability at radar frames is the radar's ({dh['avail_at_radar_frames']:.3f} / "
        f"{db['avail_at_radar_frames']:.3f}), at lidar frames the lidar's "
        f"({dh['avail_at_lidar_frames']:.3f} / {db['avail_at_lidar_frames']:.3f}). While the "
        "radar has lost the target (the bends' field-of-view exits, its bursts of misses), "
        f"Fusion reports it in {dh['avail_radar out'] * 100:.0f} % / "
        f"{db['avail_radar out'] * 100:.0f} % of the fused frames -- the lidar frames -- "
        "as a newborn lidar track; nothing is carried through the radar frames.", "",
        "**Why the tracks do not live** (both steps are the paper's, literally; "
        "docs/algorithm.md):", "",
        "- *List update.* An unassociated track is deleted at once. A radar frame deletes "
        "every track the radar does not see in it -- everything outside its -28..+28 degree "
        "field of view, and the target whenever the radar misses it -- and the next lidar "
        "frame gives them birth again from one raw detection (and conversely for a lidar "
        "miss). This is what makes the availability frame-by-frame that of the sending "
        "sensor.",
    ]
    vh, vb = vdiag["highway"], vdiag["bend"]
    ref, gate_first = "reference (paper)", "gate before assignment"
    inno, mofn = "innovation covariance S in cost and gate", "M-of-N management (tracks coast 1 s)"
    big_q = "larger P_S (the former hand-set values)"
    if all(k in vh and k in vb for k in (ref, gate_first, inno, mofn, big_q)):
        def pct(d: dict[str, dict[str, float]], k: str, key: str = "birth_fraction") -> str:
            return f"{d[k][key] * 100:.0f} %"

        def cause(d: dict[str, dict[str, float]]) -> str:
            by_assign = d[ref]["birth_fraction"] - d[gate_first]["birth_fraction"]
            by_gate = d[ref]["birth_fraction"] - d[inno]["birth_fraction"]
            if by_assign > 2 * max(by_gate, 0.0):
                return "in the assignment, not at the gate"
            if by_gate > 2 * max(by_assign, 0.0):
                return "at the gate more than in the assignment"
            return "in the assignment and at the gate alike"

        lines.append(
            "- *Assignment over all pairs, then the gate.* In "
            f"{dh['lost_while_seen'] * 100:.0f} % (highway) / {db['lost_while_seen'] * 100:.0f} % "
            "(bend) of the frames where Fusion reports the target, the target had a live "
            "fused track in the previous frame, the sensor reported the target, and the "
            "track was lost all the same. The Hungarian algorithm minimises the sum of "
            "`d^2` over one-to-one pairs of *all* tracks and detections, and the gate "
            "`d^2 < 7.78` is applied only afterwards; far pairs have enormous costs, so the "
            "optimum is decided by which far pairs are forced, not by the target's small "
            "cost: the target's detection can go to another track, both pairs fail the "
            "gate, the target track is deleted and reborn. Assigning over gated pairs only "
            f"(`association=gnn_gate_first`) cuts the newborn share from {pct(vh, ref)} to "
            f"{pct(vh, gate_first)} on the highway ({pct(vb, ref)} to {pct(vb, gate_first)} "
            "in the bends); costing and gating with the innovation covariance `S = H P H^T "
            f"+ N_S` instead gives {pct(vh, inno)} / {pct(vb, inno)}; larger process noise "
            f"(the former hand-set `P_S`, 30-50 times the calibrated one) {pct(vh, big_q)} / "
            f"{pct(vb, big_q)}. On the highway the target's pair is lost {cause(vh)}; in the "
            f"bends {cause(vb)}. Letting unassociated tracks coast (M-of-N management: the "
            f"target's fused track changes in {pct(vh, mofn, 'switch_fraction')} / "
            f"{pct(vb, mofn, 'switch_fraction')} of successive frames, against "
            f"{pct(vh, ref, 'switch_fraction')} / {pct(vb, ref, 'switch_fraction')}) is what "
            "keeps Fusion available through a sensor's outage (availability in the variant "
            "tables), at the price, in the bends, of the constant-velocity prediction's "
            "error on vx, vy while coasting.")
    lines += [
        "",
        "So the reproduction shows the paper's *ordering* of the MSEs (Fusion between the "
        "two sensors) as a by-product of interleaving raw measurements, and its robustness "
        "to a sensor's drop-out only frame by frame through the other sensor. The tracker "
        "is left as the paper states it; the variants are configuration switches of the "
        "framework, reported to locate the cause.", "",
    ]
    return lines


def main(directory: Path = HERE) -> Path:
    """RESULTS.md of ``directory`` from the tables beside it."""
    require(directory, ("run.json", "metrics.csv", "availability.csv", "diagnostics.csv",
                        "calibration.csv"), "python experiments/paper/run.py")
    out = write_results(Tables.load(directory), directory / "RESULTS.md")
    print(f"wrote {out}")
    return out


if __name__ == "__main__":
    from experiments.tables import no_arguments
    no_arguments(__doc__)
    main()
