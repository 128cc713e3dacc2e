"""experiments/search.py: the experiments' seeded Optuna studies start where they are told
and repeat themselves trial for trial."""

from __future__ import annotations

import pytest

pytest.importorskip("optuna")

from experiments.search import seeded_study  # noqa: E402


def _trials(**options: object) -> list[dict[str, float]]:
    study = seeded_study("minimize", 0, [{"a": 2.0, "b": 0.5}], **options)  # type: ignore[arg-type]
    study.optimize(lambda t: (t.suggest_float("a", 0.1, 10.0, log=True) - 1.0) ** 2
                   + t.suggest_float("b", 0.0, 1.0), n_trials=12)
    return [t.params for t in study.trials]


@pytest.mark.parametrize("options", [{}, {"multivariate": True, "startup_trials": 4}])
def test_a_seeded_study_starts_at_the_start_and_repeats(options: dict[str, object]) -> None:
    first, again = _trials(**options), _trials(**options)
    assert first[0] == {"a": 2.0, "b": 0.5}
    assert first == again
    assert len({round(p["a"], 12) for p in first}) > 6      # it searched, not repeated


def test_the_direction_is_kept() -> None:
    assert seeded_study("maximize", 1).direction.name == "MAXIMIZE"
