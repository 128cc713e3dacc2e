"""Bad input, end to end: every broken recording or config makes ``trackfw-run`` stop
with one line ``trackfw-run: error: ...`` naming the file/column/row or field/value,
a non-zero exit, no traceback, and no output that looks like a finished run.

The cases of the bad-input issue run the installed console script in a subprocess
(``E2E``, about 2 s each, most of it imports). The other cases call the same entry
point, ``trackfw.cli.run.main(argv)``, in this process, and check the same things
(captured at the file-descriptor level; an exception escaping would fail the test):
only the process boundary differs. docs/reliability.md lists the cases and messages.
"""

from __future__ import annotations

import logging
import os
import shutil
import subprocess
import sys
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml
from recording_factory import make_recording

from trackfw.recording import write_recording

TRACKFW_RUN = str(Path(sys.executable).with_name("trackfw-run"))
#: What a finished run writes; none of it may exist after a refused one.
OUTPUTS = ("metrics.csv", "availability.csv", "tracks.parquet", "ground_truth.parquet",
           "runtime.csv")


@pytest.fixture(scope="module")
def base(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A small valid recording, CSV tables (1 s, noisy, two sensors)."""
    root = tmp_path_factory.mktemp("base") / "drive"
    write_recording(make_recording(duration_s=1.0, noise_std_m=0.1, seed=3), root, "csv")
    return root


@pytest.fixture
def rec(base: Path, tmp_path: Path) -> Path:
    """A fresh copy of the base recording, to break."""
    return Path(shutil.copytree(base, tmp_path / "drive"))


def run_cli(tmp_path: Path, *overrides: str,
            capfd: pytest.CaptureFixture[str] | None = None, figures: bool = False,
            ) -> tuple[subprocess.CompletedProcess[str], Path]:
    """``trackfw-run OVERRIDES hydra.run.dir=OUT figures=false`` (or true): in a
    subprocess, or, given ``capfd``, in this process through ``trackfw.cli.run.main``."""
    out = tmp_path / "out"
    argv = [*overrides, f"hydra.run.dir={out}", f"figures={str(figures).lower()}"]
    if capfd is None:
        env = {k: v for k, v in os.environ.items() if k != "HYDRA_FULL_ERROR"}
        proc = subprocess.run([TRACKFW_RUN, *argv], capture_output=True, text=True,
                              timeout=300, cwd=tmp_path, env=env)
        return proc, out
    from trackfw.cli.run import main

    root = logging.getLogger()
    saved = (root.level, list(root.handlers))
    capfd.readouterr()
    code: int | str | None = 0
    try:
        main(argv)
    except SystemExit as exc:
        code = exc.code
    finally:
        for handler in root.handlers:
            if handler not in saved[1]:
                handler.close()
        root.setLevel(saved[0])
        root.handlers[:] = saved[1]
    captured = capfd.readouterr()
    return subprocess.CompletedProcess(["trackfw-run", *argv], int(code or 0) if not
                                       isinstance(code, str) else 1, captured.out,
                                       captured.err), out


def assert_refused(proc: subprocess.CompletedProcess[str], out: Path, *parts: str) -> str:
    """Non-zero exit, stderr is exactly one ``trackfw-run: error:`` line holding every
    string of ``parts``, no traceback anywhere, no outputs written."""
    both = proc.stdout + proc.stderr
    assert proc.returncode != 0, both
    assert "Traceback" not in both, both
    lines = [line for line in proc.stderr.splitlines() if line.strip()]
    assert len(lines) == 1 and lines[0].startswith("trackfw-run: error: "), proc.stderr
    for part in parts:
        assert part in lines[0], f"{part!r} not in {lines[0]!r}"
    for name in OUTPUTS:
        assert not (out / name).exists(), f"{name} written by a failed run"
    return lines[0]


def edit_csv(root: Path, table: str, edit: Callable[[pd.DataFrame], pd.DataFrame | None]) -> None:
    """Rewrite ``table.csv`` with ``edit`` applied to its cells as text."""
    path = root / f"{table}.csv"
    df = pd.read_csv(path, dtype=str, keep_default_na=False)
    new = edit(df)
    (df if new is None else new).to_csv(path, index=False)


def edit_yaml(root: Path, edit: Callable[[dict], object]) -> None:
    path = root / "recording.yaml"
    data = yaml.safe_load(path.read_text())
    edit(data)
    path.write_text(yaml.safe_dump(data, sort_keys=False))


def set_cell(table: str, column: str, row: int, value: str) -> Callable[[Path], None]:
    def apply(root: Path) -> None:
        def edit(df: pd.DataFrame) -> None:
            df.loc[row, column] = value
        edit_csv(root, table, edit)
    return apply


def swap_rows(table: str, i: int, j: int) -> Callable[[Path], None]:
    def apply(root: Path) -> None:
        edit_csv(root, table, lambda df: df.iloc[[*range(i), j, *range(i + 1, j), i,
                                                  *range(j + 1, len(df))]])
    return apply


def drop_column(table: str, column: str) -> Callable[[Path], None]:
    def apply(root: Path) -> None:
        edit_csv(root, table, lambda df: df.drop(columns=[column]))
    return apply


def first_row(root: Path, table: str, query: Callable[[pd.DataFrame], pd.Series]) -> int:
    df = pd.read_csv(root / f"{table}.csv")
    return int(np.flatnonzero(query(df).to_numpy())[0])


# --------------------------------------------------------------------------- recordings


def _missing_frame(root: Path) -> None:
    edit_csv(root, "frames", lambda df: df[~((df.sensor == "lidar") & (df.frame == "2"))])


def _undeclared_sensor(root: Path) -> None:
    edit_yaml(root, lambda d: d["sensors"].pop("radar"))


def _no_frames(root: Path) -> None:
    edit_csv(root, "frames", lambda df: df[df.sensor != "radar"])
    edit_csv(root, "detections", lambda df: df[df.sensor != "radar"])


def test_repeated_t_with_different_values_is_accepted(rec: Path) -> None:
    """The format asks only for non-decreasing t: two samples at one instant (a step) are
    valid, and the loader accepts them (interpolation then jumps at that instant)."""
    from trackfw.recording import load_recording
    _duplicated_t(rec)
    assert len(load_recording(rec).ego_rtk) > 0


def _duplicated_t(root: Path) -> None:
    def edit(df: pd.DataFrame) -> pd.DataFrame:
        copy = df.iloc[[5]].copy()
        copy["east"] = "123.0"
        return pd.concat([df.iloc[:6], copy, df.iloc[6:]], ignore_index=True)
    edit_csv(root, "ego_rtk", edit)


def _duplicated_frame(root: Path) -> None:
    edit_csv(root, "frames", lambda df: pd.concat([df.iloc[:4], df.iloc[[3]], df.iloc[4:]],
                                                  ignore_index=True))


def _empty_tables(root: Path) -> None:
    for table in ("ego_rtk", "target_rtk", "odometry", "detections", "frames"):
        edit_csv(root, table, lambda df: df.iloc[:0])


def _python_tag(root: Path) -> None:
    path = root / "recording.yaml"
    path.write_text(path.read_text() + "hook: !!python/object/apply:os.system ['touch pwned']\n")


CASES: dict[str, tuple[Callable[[Path], object], tuple[str, ...]]] = {
    # name: (how to break the recording, what the one error line must say)
    "missing file": (lambda r: (r / "odometry.csv").unlink(),
                     ("odometry.parquet", "missing required file", "odometry.csv")),
    "missing recording.yaml": (lambda r: (r / "recording.yaml").unlink(),
                               ("drive", "no recording.yaml")),
    "missing column": (drop_column("ego_rtk", "heading"),
                       ("ego_rtk.csv, column 'heading'", "missing required column")),
    "missing measured column": (drop_column("detections", "vy"),
                                ("detections.csv, column 'vy'", "sensor 'lidar' measures")),
    "unit-less garbage": (set_cell("ego_rtk", "east", 4, "12.5 m"),
                          ("ego_rtk.csv, column 'east', row 4", "non-numeric value '12.5 m'")),
    "decimal comma": (set_cell("odometry", "speed", 2, "20,5"),
                      ("odometry.csv, column 'speed', row 2", "non-numeric value '20,5'")),
    "NaN measurement": (set_cell("detections", "x", 3, ""),
                        ("detections.csv, column 'x', row 3", "empty (NaN) value")),
    "infinite measurement": (set_cell("detections", "vx", 5, "inf"),
                             ("detections.csv, column 'vx', row 5", "infinite (inf)")),
    "NaN in ground truth": (set_cell("target_rtk", "north", 7, "nan"),
                            ("target_rtk.csv, column 'north', row 7", "empty (NaN)")),
    "decreasing t": (swap_rows("odometry", 8, 9),
                     ("odometry.csv, column 't', row 9", "t decreases")),
    "duplicated frame": (_duplicated_frame,
                         ("frames.csv, column 'frame', row 4", "appears twice")),
    "non-integer frame": (set_cell("frames", "frame", 1, "1.5"),
                          ("frames.csv, column 'frame', row 1", "non-integer value")),
    "undeclared sensor": (_undeclared_sensor,
                          ("frames.csv, column 'sensor', row ",
                           "sensor 'radar' is not declared in recording.yaml")),
    "sensor with no frames": (_no_frames,
                              ("frames.csv, column 'sensor'", "sensor 'radar' is declared",
                               "has no frame")),
    "empty recording (header-only tables)": (_empty_tables,
                                             ("ego_rtk.csv", "the table has no rows")),
    "empty CSV file": (lambda r: (r / "odometry.csv").write_text(""),
                       ("odometry.csv", "the file is empty")),
    "no ground truth": (lambda r: (r / "target_rtk.csv").unlink(),
                        ("has no target_rtk table",)),
    "recording.yaml: bad field": (lambda r: edit_yaml(r, lambda d: d["sensors"]["radar"]
                                                      .__setitem__("rate_hz", -15)),
                                  ("recording.yaml", "sensors.radar.rate_hz", "-15")),
    "recording.yaml: python tag": (_python_tag, ("recording.yaml", "not valid YAML")),
}


#: The cases of the bad-input issue, run through the console script in a subprocess.
E2E = {"missing file", "missing column", "NaN measurement", "decreasing t",
       "undeclared sensor"}


@pytest.mark.parametrize("case", list(CASES))
def test_broken_recording_is_refused(rec: Path, tmp_path: Path, case: str,
                                     capfd: pytest.CaptureFixture[str]) -> None:
    breaks, parts = CASES[case]
    breaks(rec)
    proc, out = run_cli(tmp_path, f"data.path={rec}", capfd=None if case in E2E else capfd)
    line = assert_refused(proc, out, *parts)
    assert str(rec) in line or "recording.yaml" in line
    assert not (tmp_path / "pwned").exists()


def test_detection_of_a_frame_missing_from_frames(rec: Path, tmp_path: Path) -> None:
    row = first_row(rec, "detections", lambda d: (d.sensor == "lidar") & (d.frame == 2))
    _missing_frame(rec)
    proc, out = run_cli(tmp_path, f"data.path={rec}")
    assert_refused(proc, out, f"detections.csv, column 'frame', row {row}",
                   "frame 2 of sensor 'lidar' is missing from frames.csv")


def test_truncated_parquet(base: Path, tmp_path: Path,
                           capfd: pytest.CaptureFixture[str]) -> None:
    from trackfw.recording import load_recording

    root = write_recording(load_recording(base), tmp_path / "pq", "parquet")
    data = (root / "detections.parquet").read_bytes()
    (root / "detections.parquet").write_bytes(data[: len(data) // 2])
    proc, out = run_cli(tmp_path, f"data.path={root}", capfd=capfd)
    assert_refused(proc, out, "detections.parquet", "cannot read the Parquet file")


def test_empty_directory(tmp_path: Path, capfd: pytest.CaptureFixture[str]) -> None:
    (tmp_path / "empty").mkdir()
    proc, out = run_cli(tmp_path, f"data.path={tmp_path / 'empty'}", capfd=capfd)
    assert_refused(proc, out, "empty", "neither a recording")


def test_nonexistent_path(tmp_path: Path) -> None:
    proc, out = run_cli(tmp_path, "data.path=/nonexistent")
    assert_refused(proc, out, "/nonexistent", "no such recording directory")


def test_one_bad_recording_in_a_directory_stops_all(base: Path, tmp_path: Path,
                                                    capfd: pytest.CaptureFixture[str]) -> None:
    drives = tmp_path / "drives"
    for name in ("a", "b", "c"):
        shutil.copytree(base, drives / name)
    set_cell("detections", "y", 2, "abc")(drives / "b")
    proc, out = run_cli(tmp_path, f"data.path={drives}", capfd=capfd)
    assert_refused(proc, out, str(drives / "b" / "detections.csv"), "column 'y', row 2",
                   "'abc'")


# --------------------------------------------------------------------------- configs


@pytest.mark.parametrize(("overrides", "parts", "e2e"), [
    (["tracker.gate.probability=1.5"], ("tracker.gate.probability", "1.5"), True),
    (["tracker.sensors.radar.measurement_noise_var=[-1,0.5,0.2,0.3]"],
     ("tracker.sensors.radar.measurement_noise_var", "-1"), True),
    (["tracker.sensors.lidar.process_noise_var=[0.1,0.1]"], ("tracker", "process_noise_var"),
     False),
    (["tracker.sensors.lidar.measurement_noise_var=[0.1,0.1]"],
     ("sensor 'lidar'", "['x', 'y', 'vx', 'vy']", "measurement_noise_var"), False),
    (["evaluation.gate_m=-1"], ("evaluation.gate_m", "-1"), False),
    (["data.on_invalid_rows=maybe"], ("data.on_invalid_rows", "'maybe'"), False),
], ids=["gate probability 1.5", "negative noise", "process noise of the wrong size",
        "measurement noise of the wrong size", "negative evaluation gate", "unknown policy"])
def test_bad_config_value_is_refused(base: Path, tmp_path: Path, overrides: list[str],
                                     parts: tuple[str, ...], e2e: bool,
                                     capfd: pytest.CaptureFixture[str]) -> None:
    proc, out = run_cli(tmp_path, f"data.path={base}", *overrides,
                        capfd=None if e2e else capfd)
    assert_refused(proc, out, *parts)


def test_bad_seed_is_refused(tmp_path: Path, capfd: pytest.CaptureFixture[str]) -> None:
    proc, out = run_cli(tmp_path, "seed=abc", capfd=capfd)
    assert_refused(proc, out, "seed", "'abc'")


@pytest.mark.parametrize(("override", "options", "e2e"), [
    ("association=foo", ("association/foo", "gnn", "nn", "pda"), True),
    ("scenario=nope", ("scenario/nope", "highway", "bend"), True),
    ("tracker.gate.probabilty=0.5", ("probabilty",), False),
])
def test_unknown_option_lists_the_choices(base: Path, tmp_path: Path, override: str,
                                          options: tuple[str, ...], e2e: bool,
                                          capfd: pytest.CaptureFixture[str]) -> None:
    """Hydra's own message (an unknown option lists the available ones), one line."""
    proc, out = run_cli(tmp_path, f"data.path={base}", override, capfd=None if e2e else capfd)
    line = assert_refused(proc, out, *options)
    assert "Config search path" not in line


# --------------------------------------------------------------------------- drop policy


def test_drop_policy_runs_with_a_count(rec: Path, tmp_path: Path) -> None:
    set_cell("detections", "x", 3, "")(rec)
    swap_rows("odometry", 8, 9)(rec)
    proc, out = run_cli(tmp_path, f"data.path={rec}", "data.on_invalid_rows=drop")
    both = proc.stdout + proc.stderr
    assert proc.returncode == 0, both
    assert "Traceback" not in both
    assert "detections.csv: dropped 1 invalid row(s)" in both
    assert "column 'x', row 3" in both
    assert "odometry.csv: dropped 1 invalid row(s)" in both
    metrics = pd.read_csv(out / "metrics.csv")
    assert set(metrics["source"]) == {"radar", "lidar", "fusion"}
    assert (out / "availability.csv").is_file()


def test_drop_policy_cannot_drop_a_missing_column(rec: Path, tmp_path: Path,
                                                  capfd: pytest.CaptureFixture[str]) -> None:
    drop_column("odometry", "speed")(rec)
    proc, out = run_cli(tmp_path, f"data.path={rec}", "data.on_invalid_rows=drop", capfd=capfd)
    assert_refused(proc, out, "odometry.csv, column 'speed'", "missing required column")


# --------------------------------------------------------------------------- +faults=


@pytest.mark.parametrize(("overrides", "parts"), [
    (["+faults=radar_blackout", "faults.radar_blackout.sensor=radr"],
     ("faults.radar_blackout", "'radr'", "sensors: ['lidar', 'radar']")),
    (["+faults=radar_blackout", "faults.radar_blackout.duration_s=-1"],
     ("faults.radar_blackout.duration_s", "-1")),
    (["+faults=duplicates", "faults.duplicates.fraction=2"],
     ("faults.duplicates.fraction", "2")),
    (["+faults=duplicates", "faults.duplicates.sensor=foo"], ("faults.duplicates", "'foo'")),
    (["+faults.x=3"], ("faults.x", "_target_", "3")),
    (["+faults=odometry_gap", "faults.odometry_gap._target_=trackfw.gating.EuclideanGate"],
     ("faults.odometry_gap",)),
    (["+faults=odometry_gap", "faults.odometry_gap.start_s=0",
      "faults.odometry_gap.duration_s=1000"],
     ("faults.odometry_gap", "removes every odometry sample")),
    (["+faults=radar_blackout"], ("faults.radar_blackout", "start_s", "20.0",
                                  "after the end of recording")),
], ids=["unknown sensor", "negative duration", "fraction above 1", "unknown transport sensor",
        "no _target_", "not a fault class", "gap removes all odometry",
        "starts after the recording ends"])
def test_bad_fault_is_refused(base: Path, tmp_path: Path, overrides: list[str],
                              parts: tuple[str, ...], capfd: pytest.CaptureFixture[str]) -> None:
    proc, out = run_cli(tmp_path, f"data.path={base}", *overrides, capfd=capfd)
    assert_refused(proc, out, *parts)


def test_unknown_fault_lists_the_choices(base: Path, tmp_path: Path) -> None:
    proc, out = run_cli(tmp_path, f"data.path={base}", "+faults=nope")
    assert_refused(proc, out, "faults/nope", "radar_blackout", "out_of_sequence")


def test_bad_policy_is_refused_on_a_simulated_run(tmp_path: Path,
                                                  capfd: pytest.CaptureFixture[str]) -> None:
    """``data.on_invalid_rows`` is checked even when no recording is loaded."""
    proc, out = run_cli(tmp_path, "data.on_invalid_rows=maybe", capfd=capfd)
    assert_refused(proc, out, "data.on_invalid_rows", "'maybe'")
