"""The examples in docs/ run as written."""

from __future__ import annotations

import re
import textwrap
from pathlib import Path

DOCS = Path(__file__).resolve().parents[1] / "docs"


def test_library_example_runs() -> None:
    text = (DOCS / "library.md").read_text()
    block = re.search(r"<!-- example: library -->\s*```python\n(.*?)```", text, re.S)
    assert block is not None
    namespace: dict = {}
    exec(compile(block.group(1), "docs/library.md", "exec"), namespace)
    state = namespace["state"]
    assert state.tracks.N == 1
    x_rr = namespace["x_rr"]
    assert abs(x_rr[0, 2] - (-1.0)) < 0.05      # the relative velocity it was fed


def test_package_docstring_example_runs(tmp_path, monkeypatch) -> None:
    """``help(trackfw)``'s example, on a short simulated drive written as ``my_drive``."""
    import trackfw
    from trackfw.recording import write_recording
    from trackfw.simulate import load_scenario, simulate

    rec = simulate(load_scenario("highway", {"repetitions": 1, "duration_s": 3.0}), 0)[0]
    write_recording(rec, tmp_path / "my_drive")
    monkeypatch.chdir(tmp_path)
    block = re.search(r"Library use.*?::\n\n(.*?)\n\n?$", trackfw.__doc__ or "", re.S)
    assert block is not None
    namespace: dict = {}
    exec(compile(textwrap.dedent(block.group(1)), "trackfw/__init__.py", "exec"), namespace)
    assert namespace["state"].tracks.N >= 1


def test_snippets_on_recordings_run(tmp_path, monkeypatch) -> None:
    """The snippets of evaluation.md, calibration.md and recording.md that read
    ``drives/highway-03`` or ``drives/calibration-00`` (what ``trackfw-simulate`` writes)
    run as written."""
    from trackfw.recording import write_recording
    from trackfw.simulate import load_scenario, simulate

    drives = tmp_path / "drives"
    for rec in simulate(load_scenario("highway", {"repetitions": 4, "duration_s": 12.0}), 0):
        write_recording(rec, drives / rec.name, "parquet")
    for rec in simulate(load_scenario("calibration", {"repetitions": 1, "duration_s": 20.0}), 0):
        write_recording(rec, drives / rec.name, "parquet")
    (tmp_path / "out").mkdir()
    monkeypatch.chdir(tmp_path)
    ran = []
    for doc in ("evaluation.md", "calibration.md", "recording.md"):
        text = (DOCS / doc).read_text()
        for block in re.findall(r"```python\n(.*?)```", text, re.S):
            if "drives/" not in block:
                continue
            code = block.replace("\n    ...", "\n    pass")
            exec(compile(code, f"docs/{doc}", "exec"), {})
            ran.append(doc)
    assert sorted(set(ran)) == ["calibration.md", "evaluation.md", "recording.md"]
    assert (tmp_path / "out" / "components.png").is_file()
    assert (tmp_path / "mycar" / "tracker" / "mycar.yaml").is_file()
