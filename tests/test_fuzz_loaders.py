"""Fuzzing the loaders (issue 16): one target per table and one for recording.yaml.

Each target takes the bytes of one file of a small valid recording (CSV, and Parquet for
the tables), mutates them with hypothesis (byte ranges replaced, deleted or repeated,
lines duplicated or swapped, hostile tokens inserted: ``nan``, ``1e155``, ``NA``, quotes,
NUL, a BOM, YAML anchors and tags, ...) and loads the recording: the loader must return
a recording whose frames iterate, or raise :class:`~trackfw.errors.RecordingError` with
a one-line message; nothing else, and within the loader's bounds. Bounded for CI:
derandomized (the same examples every run), no example database, ``EXAMPLES`` examples
per target. A crash found here is kept as a case of tests/hostile/ (make_corpus.py)
and as an ``@example`` of its target. docs/reliability.md, "Fuzzing".
"""

from __future__ import annotations

import io
import shutil
from pathlib import Path

import pandas as pd
import pytest
from hypothesis import HealthCheck, example, given, settings
from hypothesis import strategies as st
from recording_factory import make_recording

from trackfw.errors import MESSAGE_LIMIT, RecordingError
from trackfw.recording import iter_frames, load_recording, write_recording

EXAMPLES = 40
TABLES = ("ego_rtk", "target_rtk", "odometry", "frames", "detections")
TOKENS = [b"nan", b"inf", b"-inf", b"1e155", b"-1e309", b"NA", b"None", b"null", b"", b",",
          b",,", b"\n", b"\r\n", b'"', b"'", b"\x00", b"\xef\xbb\xbf", b"\xff\xfe", b";",
          b"9" * 400, b"0x1F", b"1_000", b"t", b"x", b"sensor", b"frame", b"lidar", b"radar",
          b"&a ", b"*a", b"!!python/object:os.system", b"[", b"]", b"{", b"}", b": ", b"- ",
          b"? ", b"%YAML 1.1\n", b"---\n", b"\t"]

mutation = st.one_of(
    st.tuples(st.just("replace"), st.integers(0, 10**6), st.integers(0, 64),
              st.binary(max_size=32)),
    st.tuples(st.just("token"), st.integers(0, 10**6), st.integers(0, 4),
              st.sampled_from(TOKENS)),
    st.tuples(st.just("delete"), st.integers(0, 10**6), st.integers(1, 400), st.just(b"")),
    st.tuples(st.just("repeat"), st.integers(0, 10**6), st.integers(1, 200), st.just(b"")),
    st.tuples(st.just("lines"), st.integers(0, 10**6), st.integers(0, 10**6), st.just(b"")),
)


def mutate(data: bytes, ops: list[tuple[str, int, int, bytes]]) -> bytes:
    for op, a, b, payload in ops:
        n = len(data)
        i = a % (n + 1)
        if op == "replace":
            data = data[:i] + payload + data[i + b:]
        elif op == "token":
            data = data[:i] + payload + data[i + b:]
        elif op == "delete":
            data = data[:i] + data[i + b:]
        elif op == "repeat":
            data = data[:i] + data[i:i + b] * 3 + data[i + b:]
        else:                       # duplicate one line, swap two
            lines = data.split(b"\n")
            j, k = a % len(lines), b % len(lines)
            lines.insert(j, lines[j])
            lines[j], lines[k] = lines[k], lines[j]
            data = b"\n".join(lines)
    return data


@pytest.fixture(scope="module")
def base(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    root = tmp_path_factory.mktemp("fuzz")
    rec = make_recording(duration_s=0.5, rtk_hz=20.0, odometry_hz=20.0, noise_std_m=0.1,
                         seed=5)
    return {fmt: write_recording(rec, root / fmt, fmt) for fmt in ("csv", "parquet")}


def _load_or_refuse(root: Path) -> None:
    try:
        rec = load_recording(root)
    except RecordingError as err:
        text = str(err)
        assert "\n" not in text and len(text) <= len(str(root)) + MESSAGE_LIMIT + 120, text
        return
    for _ in iter_frames(rec):
        pass


def _fuzz(base: Path, name: str, ops: list[tuple[str, int, int, bytes]], tmp: Path) -> None:
    root = tmp / "rec"
    if root.exists():
        shutil.rmtree(root)
    shutil.copytree(base, root)
    path = root / name
    path.write_bytes(mutate(path.read_bytes(), ops))
    _load_or_refuse(root)


FUZZ = settings(max_examples=EXAMPLES, derandomize=True, database=None, deadline=None,
                suppress_health_check=[HealthCheck.function_scoped_fixture,
                                       HealthCheck.too_slow])


@pytest.mark.parametrize("table", TABLES)
@FUZZ
@given(ops=st.lists(mutation, min_size=1, max_size=4))
def test_fuzz_csv_table(base: dict[str, Path], table: str,
                        ops: list[tuple[str, int, int, bytes]],
                        tmp_path_factory: pytest.TempPathFactory) -> None:
    _fuzz(base["csv"], f"{table}.csv", ops, tmp_path_factory.getbasetemp())


@pytest.mark.parametrize("table", TABLES)
@FUZZ
@given(ops=st.lists(mutation, min_size=1, max_size=3))
def test_fuzz_parquet_table(base: dict[str, Path], table: str,
                            ops: list[tuple[str, int, int, bytes]],
                            tmp_path_factory: pytest.TempPathFactory) -> None:
    _fuzz(base["parquet"], f"{table}.parquet", ops, tmp_path_factory.getbasetemp())


@FUZZ
@given(ops=st.lists(mutation, min_size=1, max_size=5))
@example(ops=[("replace", 0, 0, b"\x00")])   # found here: a ReaderError traceback (corpus case)
def test_fuzz_recording_yaml(base: dict[str, Path], ops: list[tuple[str, int, int, bytes]],
                             tmp_path_factory: pytest.TempPathFactory) -> None:
    _fuzz(base["csv"], "recording.yaml", ops, tmp_path_factory.getbasetemp())


@FUZZ
@given(cells=st.lists(st.one_of(st.sampled_from([t.decode("latin-1") for t in TOKENS]),
                                st.text(max_size=12), st.floats().map(repr)),
                      min_size=1, max_size=30))
def test_fuzz_csv_cells(base: dict[str, Path], cells: list[str],
                        tmp_path_factory: pytest.TempPathFactory) -> None:
    """Cells of detections.csv replaced by drawn text, as a CSV writer would quote it."""
    root = tmp_path_factory.getbasetemp() / "cells"
    if root.exists():
        shutil.rmtree(root)
    shutil.copytree(base["csv"], root)
    df = pd.read_csv(root / "detections.csv", dtype=str, keep_default_na=False)
    flat = df.to_numpy()
    for k, value in enumerate(cells):
        flat[(7 * k) % flat.shape[0], (3 * k) % flat.shape[1]] = value
    buf = io.StringIO()
    pd.DataFrame(flat, columns=df.columns).to_csv(buf, index=False)
    (root / "detections.csv").write_text(buf.getvalue())
    _load_or_refuse(root)
