"""The suite's order by compiled-driver family (tests/conftest.py, tests/driver_use.py)."""

from __future__ import annotations

from pathlib import Path
from types import SimpleNamespace

import conftest
from driver_use import families, function_id


def test_the_driver_log_gives_each_test_function_its_family() -> None:
    lines = [
        "tests/test_a.py::test_x[paper] (call)\trun_reference_cycle",
        "tests/test_a.py::test_x[best] (call)\trun_cycle",      # one function: general
        "tests/test_a.py::test_y (setup)\trun_reference_frames",
        "-\trun_cycle",                                         # a compiling subprocess
        "tests/test_b.py::test_z (call)\tsomething_else",
    ]
    assert function_id("tests/test_a.py::test_x[paper] (call)") == "tests/test_a.py::test_x"
    assert families(lines) == {"tests/test_a.py::test_x": "general",
                               "tests/test_a.py::test_y": "reference"}


def _item(nodeid: str, fixtures: dict[str, str]) -> SimpleNamespace:
    """A stand-in for a pytest item: its id, file and fixtures' scopes."""
    defs = {name: [SimpleNamespace(scope=scope)] for name, scope in fixtures.items()}
    return SimpleNamespace(nodeid=nodeid, path=Path(nodeid.split("::")[0]),
                           _fixtureinfo=SimpleNamespace(name2fixturedefs=defs))


def test_the_suite_runs_each_family_after_the_ones_that_compile_sooner() -> None:
    items = [
        _item("tests/test_a.py::test_general[1]", {"tmp_path": "function"}),
        _item("tests/test_a.py::test_free", {}),
        _item("tests/test_a.py::test_reference", {}),
        _item("tests/test_b.py::test_shares_a_module_fixture", {"drive": "module"}),
        _item("tests/test_b.py::test_general_with_it", {"drive": "module"}),
        _item("tests/test_b.py::test_free", {}),
        # a chain: c1 shares `a` with c2, c2 shares `b` with the general c3
        _item("tests/test_c.py::test_c1", {"a": "module"}),
        _item("tests/test_c.py::test_c2", {"a": "module", "b": "module"}),
        _item("tests/test_c.py::test_c3", {"b": "module"}),
    ]
    ranks = {"tests/test_a.py::test_general": 2, "tests/test_a.py::test_reference": 1,
             "tests/test_b.py::test_general_with_it": 2, "tests/test_c.py::test_c3": 2}
    rank = conftest._suite_order(items, ranks)   # type: ignore[arg-type]
    order = sorted(items, key=lambda item: rank[id(item)])
    assert [item.nodeid for item in order] == [
        "tests/test_a.py::test_free", "tests/test_b.py::test_free",
        "tests/test_a.py::test_reference",
        "tests/test_a.py::test_general[1]",
        # kept with the general test whose module-scoped fixture it shares
        "tests/test_b.py::test_shares_a_module_fixture", "tests/test_b.py::test_general_with_it",
        "tests/test_c.py::test_c1", "tests/test_c.py::test_c2", "tests/test_c.py::test_c3",
    ]


def test_the_committed_driver_use_file_names_tests_that_exist() -> None:
    """tests/driver_use.txt is what conftest reads: every line a family and the id of a
    test function of the suite (a stale line only costs time; many would mean the file
    is out of date: rerun python tests/driver_use.py)."""
    here = Path(__file__).resolve().parent
    ranks = conftest._driver_ranks()
    assert ranks, "tests/driver_use.txt is missing or empty"
    assert set(ranks.values()) <= {1, 2}
    missing = []
    for test in ranks:
        path, _, name = test.partition("::")
        source = here.parent / path
        if not source.exists() or f"def {name.split('::')[-1]}(" not in source.read_text():
            missing.append(test)
    assert not missing, f"tests/driver_use.txt names tests that are not in the suite: {missing}"
