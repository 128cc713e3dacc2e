"""Generate the hostile-input corpus, ``tests/hostile/cases/`` (issue 16).

    python tests/hostile/make_corpus.py          # rewrites tests/hostile/cases/

Each case is a directory ``NN-name/`` with ``case.yaml`` (what it is, the issue item it
covers, the ``trackfw-run`` overrides, set-up steps done at run time, the expected exit
status and message) and ``input/``, the recording (or directory of recordings) it runs
on. Everything is derived from one small valid recording (0.6 s, a lidar and a radar,
CSV) by a deterministic edit, so the corpus is small (about 1.5 MB) and regenerated
byte for byte by this script. What git cannot hold (FIFOs, symlinks out of the tree,
permissions, a 1.5 MB file) is a set-up step that ``tests/test_hostile.py`` performs on
its copy of the case. docs/reliability.md describes the corpus and how it runs.
"""

from __future__ import annotations

import shutil
import sys
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
import pyarrow as pa
import pyarrow.parquet as pq
import yaml

HERE = Path(__file__).resolve().parent
CASES = HERE / "cases"

Edit = Callable[[Path], None]


# ---------------------------------------------------------------- the base recording

def base_recording(root: Path, name: str = "synthetic") -> Path:
    """The valid recording every case starts from (CSV tables)."""
    from recording_factory import make_recording

    from trackfw.recording import write_recording

    rec = make_recording(duration_s=0.6, rtk_hz=20.0, odometry_hz=20.0, noise_std_m=0.1,
                         seed=3, name=name)
    return write_recording(rec, root, "csv")


def read(root: Path, table: str) -> pd.DataFrame:
    return pd.read_csv(root / f"{table}.csv", dtype=str, keep_default_na=False)


def write(root: Path, table: str, df: pd.DataFrame) -> None:
    df.to_csv(root / f"{table}.csv", index=False)


def meta(root: Path) -> dict[str, Any]:
    return yaml.safe_load((root / "recording.yaml").read_text())


def set_meta(root: Path, data: dict[str, Any]) -> None:
    (root / "recording.yaml").write_text(yaml.safe_dump(data, sort_keys=False))


def cell(table: str, column: str, row: int, value: str) -> Edit:
    def edit(root: Path) -> None:
        df = read(root, table)
        df.loc[row, column] = value
        write(root, table, df)
    return edit


def column(table: str, col: str, fn: Callable[[pd.Series], Any]) -> Edit:
    def edit(root: Path) -> None:
        df = read(root, table)
        df[col] = fn(df[col])
        write(root, table, df)
    return edit


def yaml_text(fn: Callable[[str], str]) -> Edit:
    def edit(root: Path) -> None:
        p = root / "recording.yaml"
        p.write_text(fn(p.read_text()))
    return edit


def to_parquet(table: str, fn: Callable[[pa.Table], pa.Table] | None = None) -> Edit:
    """Store ``table`` as Parquet (typed from the CSV), transformed by ``fn``."""
    def edit(root: Path) -> None:
        df = pd.read_csv(root / f"{table}.csv", dtype={"sensor": str})
        t = pa.Table.from_pandas(df, preserve_index=False)
        if fn is not None:
            t = fn(t)
        (root / f"{table}.csv").unlink()
        pq.write_table(t, root / f"{table}.parquet")
    return edit


def retype(col: str, typ: pa.DataType, convert: Callable[[pa.Array], pa.Array]
           ) -> Callable[[pa.Table], pa.Table]:
    def fn(t: pa.Table) -> pa.Table:
        i = t.schema.get_field_index(col)
        return t.set_column(i, pa.field(col, typ), convert(t.column(col).combine_chunks()))
    return fn


def seconds_to(unit: str, typ: pa.DataType) -> Callable[[pa.Array], pa.Array]:
    scale = {"s": 1, "ms": 1e3, "us": 1e6, "ns": 1e9}[unit]
    return lambda a: pa.array((np.asarray(a) * scale).astype(np.int64), type=typ)


def big_parquet(table: str, rows: int, chunk: int) -> Edit:
    """``table`` as a Parquet file of ``rows`` identical rows, written in row groups of
    ``chunk`` (a small file that decompresses to many rows)."""
    def edit(root: Path) -> None:
        df = pd.read_csv(root / f"{table}.csv", dtype={"sensor": str})
        one = df.iloc[[0]]
        block = pa.Table.from_pandas(one.loc[one.index.repeat(chunk)].reset_index(drop=True),
                                     preserve_index=False)
        (root / f"{table}.csv").unlink()
        with pq.ParquetWriter(root / f"{table}.parquet", block.schema,
                              compression="zstd") as w:
            for _ in range(rows // chunk):
                w.write_table(block)
    return edit


def rename_sensor(old: str, new: str) -> Edit:
    def edit(root: Path) -> None:
        data = meta(root)
        data["sensors"] = {(new if k == old else k): v for k, v in data["sensors"].items()}
        set_meta(root, data)
        for table in ("frames", "detections"):
            df = read(root, table)
            df["sensor"] = df["sensor"].where(df["sensor"] != old, new)
            write(root, table, df)
    return edit


def alias_bomb(key: str, levels: int, width: int = 9) -> Edit:
    """``key`` (``description``, a new key, or the lidar's ``fov_deg``) set to an alias
    that expands to ``width ** levels`` elements."""
    lines = ["x0: &l0 [" + ", ".join(["lol"] * width) + "]"]
    lines += [f"x{i}: &l{i} [" + ", ".join([f"*l{i - 1}"] * width) + "]"
              for i in range(1, levels + 1)]
    anchors = "\n".join(lines) + "\n"

    def fn(text: str) -> str:
        if key == "fov_deg":
            return anchors + text.replace("fov_deg: [-180.0, 180.0]", f"fov_deg: *l{levels}")
        if key == "description":
            return anchors + text.replace("description: synthetic drive for tests",
                                          f"description: *l{levels}")
        return anchors + text + f"{key}: *l{levels}\n"
    return yaml_text(fn)


def nested(depth: int, mapping: bool = False) -> Edit:
    value = ("{a: " * depth + "1" + "}" * depth) if mapping else ("[" * depth + "]" * depth)
    return yaml_text(lambda text: text + f"notes: {value}\n")


def chain(*edits: Edit) -> Edit:
    def edit(root: Path) -> None:
        for e in edits:
            e(root)
    return edit


def drop_rows(table: str, keep: Callable[[pd.DataFrame], Any]) -> Edit:
    def edit(root: Path) -> None:
        df = read(root, table)
        write(root, table, df[keep(df)])
    return edit


def raw(table_file: str, data: bytes) -> Edit:
    def edit(root: Path) -> None:
        (root / table_file).write_bytes(data)
    return edit


def shift_truth(seconds: float) -> Edit:
    return column("target_rtk", "t", lambda s: (s.astype(float) + seconds).map(repr))


def duplicate_column(table: str, col: str, bogus: str) -> Edit:
    """A second ``col`` column; the bogus copy (all ``bogus``) first."""
    def edit(root: Path) -> None:
        df = read(root, table)
        cols = list(df.columns)
        i = cols.index(col)
        out = pd.concat([df.iloc[:, :i], pd.DataFrame({col: [bogus] * len(df)}), df.iloc[:, i:]],
                        axis=1)
        write(root, table, out)
    return edit


def scale_time(factor: float) -> Edit:
    def edit(root: Path) -> None:
        for table in ("ego_rtk", "target_rtk", "odometry", "frames", "detections"):
            df = read(root, table)
            df["t"] = (df["t"].astype(float) * factor).map(repr)
            write(root, table, df)
    return edit


# ---------------------------------------------------------------- the cases

def case(name: str, item: int | str, what: str, edit: Edit | None = None, *,
         exit: int = 2, message: str | None = None, argv: tuple[str, ...] = (),
         setup: tuple[dict[str, Any], ...] = (), layout: str = "recording",
         absent: tuple[str, ...] = (), stdout: str | None = None,
         stdout_absent: str | None = None, interrupt: str | None = None,
         root_skips: bool = False) -> dict[str, Any]:
    return {"name": name, "item": item, "what": what, "edit": edit, "exit": exit,
            "message": message, "argv": list(argv), "setup": list(setup), "layout": layout,
            "absent": list(absent), "stdout": stdout, "stdout_absent": stdout_absent,
            "interrupt": interrupt, "root_skips": root_skips}


SECRET = "TOP-SECRET-FIRST-LINE"

CASES_SPEC: list[dict[str, Any]] = [
    # 1, 7, 12: recording.yaml within bounds
    case("yaml-alias-bomb-fov", 1, "fov_deg: *l8, a 9^8-element alias bomb in a validated field",
         alias_bomb("fov_deg", 8), message="expands to more than 100000 nodes"),
    case("yaml-alias-bomb-description", 1, "description: *l6 (one 35 MB line if shown)",
         alias_bomb("description", 6), message="expands to more than 100000 nodes"),
    case("yaml-alias-bomb-extra-key", 1, "an unknown key holding an alias bomb",
         alias_bomb("calibration_notes", 8), message="expands to more than 100000 nodes"),
    case("yaml-recursive-alias", 1, "a node that contains itself",
         yaml_text(lambda t: t + "loop: &a [1, *a]\n"), message="recursive alias"),
    case("yaml-small-aliases", 1, "aliases used sensibly: valid",
         yaml_text(lambda t: t.replace("ego:\n", "calib: &c {x: 1}\ncalib2: *c\nego:\n")),
         exit=0),
    case("yaml-too-large", 1, "a 1.5 MB recording.yaml (padded with a comment at run time)",
         setup=({"pad": ["input/recording.yaml", 1_500_000]},),
         message="larger than 1000000 bytes"),
    case("yaml-node-limit-configurable", 1, "data.limits.max_yaml_nodes=10 on a valid recording",
         argv=("data.limits.max_yaml_nodes=10",), message="expands to more than 10 nodes"),
    case("yaml-nested-brackets", 7, "500 nested [ (a RecursionError before)", nested(500),
         message="nested deeper than 32 levels"),
    case("yaml-nested-mappings", 7, "200 nested mappings", nested(200, mapping=True),
         message="nested deeper than 32 levels"),
    case("yaml-python-tag", 12, "a Python tag (nothing is run)",
         yaml_text(lambda t: t + "x: !!python/object/apply:os.system [echo pwned]\n"),
         message="could not determine a constructor", absent=("pwned",)),
    case("yaml-not-utf8", 12, "Latin-1 bytes in recording.yaml",
         lambda r: (r / "recording.yaml").write_bytes(
             (r / "recording.yaml").read_bytes() + "description: caf\xe9\n".encode("latin-1")),
         message="not UTF-8"),
    case("yaml-nul-byte", 12, "a NUL byte in recording.yaml (found by tests/test_fuzz_loaders.py)",
         lambda r: (r / "recording.yaml").write_bytes(b"\0" + (r / "recording.yaml").read_bytes()),
         message="not valid YAML"),
    case("yaml-multiline-value", 12, "a format value spanning lines",
         yaml_text(lambda t: t.replace("format: trackfw-recording",
                                       'format: "trackfw\\nrecording\\n\\n\\nv2"')),
         message="format: expected 'trackfw-recording'"),
    case("yaml-huge-value", 12, "a format value of 20,000 list items",
         yaml_text(lambda t: t.replace("format: trackfw-recording",
                                       "format: [" + ", ".join(["x"] * 20_000) + "]")),
         message="format: expected 'trackfw-recording'"),
    # 12: messages and paths
    case("long-sensor-name", 12, "a 50,000-character sensor name in frames.csv",
         cell("frames", "sensor", 1, "s" * 50_000), message="is not declared in recording.yaml"),
    case("long-column-name", 12, "a 20,000-character column name instead of speed",
         lambda r: write(r, "odometry",
                         read(r, "odometry").rename(columns={"speed": "v" * 20_000})),
         message="missing required column"),
    case("long-cell", 12, "100,000 characters of text in a numeric cell",
         cell("odometry", "speed", 2, "z" * 100_000), message="non-numeric value"),
    case("symlink-table-outside", 12, "odometry.csv a symlink to a file outside the recording",
         setup=({"write": ["secret.txt", SECRET + "\n1,2,3\n"]},
                {"symlink": ["input/odometry.csv", "../secret.txt"]}),
         message="outside the recording directory", absent=(SECRET,)),
    case("symlink-yaml-outside", 12, "recording.yaml a symlink out of the directory",
         setup=({"write": ["secret.yaml", SECRET + ": 1\n"]},
                {"symlink": ["input/recording.yaml", "../secret.yaml"]}),
         message="outside the recording directory", absent=(SECRET,)),
    case("symlink-inside", 12, "a table symlinked to a file inside the recording: valid",
         setup=({"move": ["input/odometry.csv", "input/raw/odometry.csv"]},
                {"symlink": ["input/odometry.csv", "raw/odometry.csv"]}), exit=0),
    # 3: stored types
    case("parquet-t-timestamp", 3, "odometry t stored as timestamp[ns]",
         to_parquet("odometry", retype("t", pa.timestamp("ns"),
                                       seconds_to("ns", pa.timestamp("ns")))),
         message="stored as a timestamp"),
    case("parquet-t-timestamp-tz", 3, "detections t stored as timestamp[us, tz=UTC]",
         to_parquet("detections", retype("t", pa.timestamp("us", tz="UTC"),
                                         seconds_to("us", pa.timestamp("us", tz="UTC")))),
         message="stored as a timestamp"),
    case("parquet-t-duration", 3, "frames t stored as duration[us]",
         to_parquet("frames", retype("t", pa.duration("us"), seconds_to("us", pa.duration("us")))),
         message="stored as a duration"),
    case("parquet-t-date", 3, "ego_rtk t stored as date32",
         to_parquet("ego_rtk", retype("t", pa.date32(),
                                      lambda a: pa.array(np.zeros(len(a), dtype=np.int32),
                                                         type=pa.date32()))),
         message="stored as a date"),
    case("parquet-x-list", 3, "detections x stored as lists",
         to_parquet("detections", retype("x", pa.list_(pa.float64()),
                                         lambda a: pa.array([[v] for v in a.to_pylist()]))),
         message="stored as a list"),
    case("parquet-sensor-binary", 3, "frames sensor stored as binary",
         to_parquet("frames", retype("sensor", pa.binary(),
                                     lambda a: pa.array([v.encode() for v in a.to_pylist()],
                                                        type=pa.binary()))),
         message="stored as binary"),
    case("parquet-extra-timestamp", 3, "an extra column of timestamps: kept, valid",
         to_parquet("odometry", lambda t: t.append_column(
             "wall_clock", pa.array(np.zeros(t.num_rows, dtype=np.int64), pa.timestamp("ns")))),
         exit=0),
    case("parquet-all-tables", 3, "every table as Parquet: valid",
         chain(*(to_parquet(t) for t in ("ego_rtk", "target_rtk", "odometry", "frames",
                                          "detections"))), exit=0),
    case("t-in-nanoseconds", 3, "every t in ns since the epoch, as floats (1.7e18)",
         scale_time(1.7e15), message="beyond the physical limit |t| <= 1e+11 s"),
    # 4, 11: directories of recordings
    case("same-name-twice", 4, "two recordings named alike in one directory",
         layout="two-same", message="need distinct names"),
    case("two-recordings", 4, "two recordings with distinct names: valid", layout="two",
         exit=0, stdout="2 run(s)"),
    case("skipped-drive", 11, "a subdirectory without recording.yaml",
         layout="two+empty", exit=0, message="skipped 1 of 3 subdirectories"),
    case("skipped-drive-strict", 11, "the same with data.strict=true", layout="two+empty",
         argv=("data.strict=true",), message="skipped 1 of 3 subdirectories"),
    case("recording-yaml-is-a-directory", 11, "a drive whose recording.yaml is a directory",
         layout="two+yamldir", exit=0, message="without a usable recording.yaml"),
    case("hidden-directory", 11, "a hidden .cache directory beside the drives: silent",
         layout="two+hidden", exit=0),
    case("no-detections", 11, "detections.csv with a header only",
         drop_rows("detections", lambda df: df.index < 0), exit=0,
         message="has no detections"),
    case("no-detections-strict", 11, "the same with data.strict=true",
         drop_rows("detections", lambda df: df.index < 0), argv=("data.strict=true",),
         message="has no detections"),
    case("truth-outside-frames", 11, "ground truth 1000 s after the frames",
         shift_truth(1000.0), exit=0, message="does not overlap the frames"),
    case("truth-outside-frames-strict", 11, "the same with data.strict=true",
         shift_truth(1000.0), argv=("data.strict=true",), message="does not overlap the frames"),
    # 5: numerical guards
    case("detection-speed-1e155", 5, "a detection vx of 1e155",
         cell("detections", "vx", 1, "1e155"), message="beyond the physical limit |vx|"),
    case("odometry-speed-1e155", 5, "an odometry speed of 1e155",
         cell("odometry", "speed", 3, "1e155"), message="beyond the physical limit |speed|"),
    case("odometry-yaw-rate-1e6", 5, "one odometry yaw rate of 1e6 rad/s",
         cell("odometry", "yaw_rate", 3, "1e6"), message="beyond the physical limit |yaw_rate|"),
    case("ego-position-1e300", 5, "an ego east of 1e300 m",
         cell("ego_rtk", "east", 2, "1e300"), message="beyond the physical limit |east|"),
    case("truth-velocity-1e200", 5, "a ground-truth v_north of 1e200",
         cell("target_rtk", "v_north", 2, "1e200"), message="beyond the physical limit |v_north|"),
    case("detection-at-1e7-m", 5, "a detection 10,000 km away",
         cell("detections", "x", 0, "1e7"), message="beyond the physical limit |x|"),
    case("noise-1e300", 5, "a measurement noise variance of 1e300",
         argv=("tracker.sensors.lidar.measurement_noise_var=[1e300,0.5,0.5,0.5]",),
         message="at most 1e+10"),
    case("process-noise-1e300", 5, "a process noise variance of 1e300",
         argv=("tracker.sensors.radar.process_noise_var=[1e300,0.01,0.01,0.01]",),
         message="at most 1e+10"),
    case("drop-absurd-row", 5, "data.on_invalid_rows=drop with one absurd speed: dropped",
         cell("odometry", "speed", 3, "1e155"), argv=("data.on_invalid_rows=drop",), exit=0,
         message="dropped 1 invalid row(s): value beyond the physical limit"),
    case("detection-far-outside-coverage", 5, "a detection at 300 m, behind: odd, valid",
         chain(cell("detections", "x", 0, "-300.0"), cell("detections", "y", 0, "40.0")),
         exit=0),
    # 6: sizes
    case("parquet-31M-rows", 6, "a small Parquet file of 31 M rows (the row limit)",
         big_parquet("odometry", 31_000_000, 1_000_000), message="more than 30000000 rows"),
    case("parquet-decompression-bomb", 6, "3 M rows in a few KB (the expansion limit)",
         big_parquet("odometry", 3_000_000, 1_000_000),
         message="more than data.limits.max_expansion=1000"),
    case("row-limit-configurable", 6, "data.limits.max_table_rows=10",
         argv=("data.limits.max_table_rows=10",), message="more than 10 rows"),
    case("byte-limit-configurable", 6, "data.limits.max_table_bytes=1000",
         argv=("data.limits.max_table_bytes=1000",), message="more than the limit"),
    case("limit-unknown-key", 6, "a misspelt limit",
         argv=("data.limits.max_rows=10",), message="data.limits.max_rows"),
    case("limit-negative", 6, "a negative limit",
         argv=("data.limits.max_table_rows=-5",), message="data.limits.max_table_rows"),
    # 8: duplicate columns
    case("duplicate-column-bogus-first", 8, "detections with a second x, the bogus one first",
         duplicate_column("detections", "x", "nan"), message="appears twice"),
    case("duplicate-t", 8, "odometry with two t columns",
         duplicate_column("odometry", "t", "0"), message="appears twice"),
    case("parquet-duplicate-column", 8, "a Parquet table with two speed columns",
         to_parquet("odometry", lambda t: t.append_column("speed", t.column("speed"))),
         message="appears twice"),
    # 9: sensor names that look missing
    *(case(f"sensor-named-{label}", 9, f"a sensor named {name!r} in CSV: a name, valid",
           rename_sensor("radar", name), exit=0)
      for label, name in (("NA", "NA"), ("None", "None"), ("nan", "nan"), ("null", "null"),
                          ("N-A", "N/A"))),
    # 10: the file system
    case("out-is-a-file", 10, "hydra.run.dir is a file", setup=({"write": ["out", "x"]},),
         message="out"),
    case("out-under-a-file", 10, "hydra.run.dir under a file",
         setup=({"write": ["blocker", "x"]},), argv=("hydra.run.dir={tmp}/blocker/out",),
         message="blocker"),
    case("metrics-is-a-directory", 10, "out/metrics.csv is a directory",
         setup=({"mkdir": "out/metrics.csv"},), message="not a regular file"),
    case("tracks-is-a-directory", 10, "out/tracks.parquet is a directory",
         setup=({"mkdir": "out/tracks.parquet"},), message="not a regular file"),
    case("out-not-writable", 10, "hydra.run.dir without write permission",
         setup=({"mkdir": "out"}, {"chmod": ["out", 0o555]}), message="Permission denied",
         root_skips=True),
    case("recordings-unreadable", 10, "a directory of recordings that cannot be listed",
         layout="two", setup=({"chmod": ["input", 0o311]},), message="Permission denied",
         root_skips=True),
    # 13: Ctrl-C
    case("interrupt-while-loading", 13, "SIGINT while the recording loads",
         interrupt="trackfw.pipeline.load_recordings", exit=130, message="interrupted"),
    case("interrupt-while-tracking", 13, "SIGINT while tracking",
         interrupt="trackfw.pipeline._run_tracker", exit=130, message="interrupted"),
    # 14: the library behind the command line
    case("sensors-as-a-string", 14, "data.sensors=lidar (a string, not a list): valid",
         argv=("data.sensors=lidar",), exit=0),
    case("sensors-unknown", 14, "data.sensors=nope", argv=("data.sensors=nope",),
         message="['nope']"),
    case("figures", 14, "figures=true: the figures are outputs in the manifest",
         argv=("figures=true",), exit=0),
    # 2: outputs that cannot lie
    case("rerun-identical", 2, "the same command twice: the second is skipped",
         setup=({"run": []},), exit=0, stdout="already done"),
    case("rerun-after-recording-edit", 2, "a recording edited in place after a run",
         setup=({"run": []}, {"edit-cell": ["input/detections.csv", 1, "x", "31.5"]}),
         exit=0, stdout_absent="already done"),
    case("rerun-after-config-change", 2, "a complete run of another config in the directory",
         setup=({"run": ["evaluation.gate_m=3"]},), exit=0, stdout_absent="already done"),
    case("rerun-killed-before-manifest", 2, "a run whose manifest is missing (killed)",
         setup=({"run": []}, {"remove": "out/manifest.json"}), exit=0,
         stdout_absent="already done"),
    case("rerun-output-altered", 2, "a run whose tracks.parquet was altered afterwards",
         setup=({"run": []}, {"write": ["out/tracks.parquet", "garbage"]}), exit=0,
         stdout_absent="already done"),
    case("failed-run-over-complete-one", 2, "a refused run in the directory of a complete one",
         setup=({"run": []},), argv=("data.on_invalid_rows=maybe",),
         message="data.on_invalid_rows"),
    case("failed-load-over-complete-one", 2, "a broken recording rerun in a complete directory",
         setup=({"run": []}, {"edit-cell": ["input/odometry.csv", 2, "speed", "abc"]}),
         message="non-numeric value"),
    # what was refused well already (kept so that it stays so)
    case("empty-csv", "ok", "a 0-byte odometry.csv", raw("odometry.csv", b""),
         message="the file is empty"),
    case("binary-garbage", "ok", "random bytes as odometry.csv",
         raw("odometry.csv", np.random.default_rng(16).bytes(4096)), message="odometry.csv"),
    case("nul-bytes", "ok", "NUL bytes in detections.csv",
         lambda r: (r / "detections.csv").write_bytes(
             (r / "detections.csv").read_bytes().replace(b",", b"\0,", 3)),
         message="detections.csv"),
    case("parquet-renamed-csv", "ok", "a Parquet file named odometry.csv",
         chain(to_parquet("odometry"),
               lambda r: (r / "odometry.parquet").rename(r / "odometry.csv")),
         message="odometry.csv"),
    case("csv-renamed-parquet", "ok", "a CSV file named odometry.parquet",
         lambda r: (r / "odometry.csv").rename(r / "odometry.parquet"),
         message="cannot read the Parquet file"),
    case("truncated-parquet", "ok", "a Parquet file cut in half",
         chain(to_parquet("detections"), lambda r: (r / "detections.parquet").write_bytes(
             (r / "detections.parquet").read_bytes()[:600])),
         message="cannot read the Parquet file"),
    case("bom", "ok", "a UTF-8 BOM before the header: read as pandas reads it, valid",
         lambda r: (r / "odometry.csv").write_bytes(b"\xef\xbb\xbf" +
                                                    (r / "odometry.csv").read_bytes()),
         exit=0),
    case("crlf", "ok", "CRLF line ends: valid",
         lambda r: [(r / f).write_bytes((r / f).read_bytes().replace(b"\n", b"\r\n"))
                    for f in ("odometry.csv", "frames.csv", "detections.csv")] and None,
         exit=0),
    case("semicolons", "ok", "odometry.csv separated by ;",
         lambda r: (r / "odometry.csv").write_text((r / "odometry.csv").read_text()
                                                   .replace(",", ";")),
         message="missing required column"),
    case("fifo-table", "ok", "odometry.csv is a FIFO (nothing may block on it)",
         setup=({"remove": "input/odometry.csv"}, {"fifo": "input/odometry.csv"}),
         message="not a regular file"),
    case("unicode-names", "ok", "a sensor named caméra-前 and a unicode recording name: valid",
         chain(rename_sensor("lidar", "caméra-前"),
               yaml_text(lambda t: t.replace("name: synthetic", "name: drive-ü"))), exit=0),
    case("nan-in-truth", "ok", "an empty cell in target_rtk",
         cell("target_rtk", "north", 2, ""), message="empty (NaN) value"),
    case("decreasing-t", "ok", "odometry t going back",
         cell("odometry", "t", 3, "999.0"), message="t decreases"),
    case("many-detections-one-frame", "ok", "2,000 detections in one lidar frame: valid",
         lambda r: write(r, "detections", pd.concat(
             [read(r, "detections").iloc[:1]]
             + [read(r, "detections").iloc[:1].assign(object_id="")] * 2000
             + [read(r, "detections").iloc[1:]], ignore_index=True)), exit=0),
]


def build_layout(kind: str, dest: Path, scratch: Path) -> None:
    if kind == "recording":
        shutil.copytree(scratch / "base", dest)
        return
    dest.mkdir()
    shutil.copytree(scratch / "base", dest / "drive-a")
    if kind == "two-same":
        shutil.copytree(scratch / "base", dest / "drive-b")
        return
    shutil.copytree(scratch / "base-b", dest / "drive-b")
    if kind == "two+empty":
        (dest / "notes").mkdir()
        (dest / "notes" / "README.txt").write_text("not a drive\n")
    elif kind == "two+yamldir":
        shutil.copytree(scratch / "base", dest / "drive-c")
        (dest / "drive-c" / "recording.yaml").unlink()
        (dest / "drive-c" / "recording.yaml").mkdir()
    elif kind == "two+hidden":
        (dest / ".cache").mkdir()


def generate(out: Path = CASES) -> list[Path]:
    import tempfile

    if out.exists():
        shutil.rmtree(out)
    out.mkdir(parents=True)
    made = []
    with tempfile.TemporaryDirectory() as tmp:
        scratch = Path(tmp)
        base_recording(scratch / "base")
        base_recording(scratch / "base-b", name="synthetic-b")
        for k, spec in enumerate(CASES_SPEC, start=1):
            d = out / f"{k:02d}-{spec['name']}"
            d.mkdir()
            build_layout(spec["layout"], d / "input", scratch)
            if spec["edit"] is not None:
                spec["edit"](d / "input")
            doc = {key: spec[key] for key in ("what", "item", "argv", "setup", "exit",
                                              "message", "absent", "stdout", "stdout_absent",
                                              "interrupt", "root_skips")}
            (d / "case.yaml").write_text(yaml.safe_dump(doc, sort_keys=False,
                                                        allow_unicode=True, width=1000))
            made.append(d)
    return made


if __name__ == "__main__":
    sys.path.insert(0, str(HERE.parent))     # tests/: the recording factory
    cases = generate()
    size = sum(f.stat().st_size for c in cases for f in c.rglob("*") if f.is_file())
    print(f"{len(cases)} cases in {CASES} ({size / 1e6:.2f} MB)")
