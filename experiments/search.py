"""The experiments' searches: one seeded Optuna study, made the same way everywhere.

Every tuning search in ``experiments/`` is a study of :func:`seeded_study` (docs/tuning.md,
"The searches in the experiments"): Optuna's TPE sampler with a fixed seed, its first
trials the given starting points (the previous choice, so that a search cannot end worse
than what was shipped), Optuna's per-trial log lines and its optuna-2 "experimental"
warnings (multivariate TPE, ``enqueue_trial``) silenced. Needs the tune extra.
"""

from __future__ import annotations

import warnings
from collections.abc import Sequence
from typing import Any


def seeded_study(direction: str, seed: int, starts: Sequence[dict[str, Any]] = (),
                 multivariate: bool = False, startup_trials: int | None = None) -> Any:
    """A new in-memory ``optuna.Study`` minimising or maximising (``direction``) with
    ``TPESampler(seed=seed, multivariate=multivariate)`` (``n_startup_trials``:
    ``startup_trials``, else Optuna's default), the points ``starts`` enqueued first."""
    import optuna

    optuna.logging.set_verbosity(optuna.logging.WARNING)
    warnings.filterwarnings("ignore", category=optuna.exceptions.ExperimentalWarning)
    options: dict[str, Any] = {"seed": seed, "multivariate": multivariate}
    if startup_trials is not None:
        options["n_startup_trials"] = startup_trials
    study = optuna.create_study(direction=direction,
                                sampler=optuna.samplers.TPESampler(**options))
    for start in starts:
        study.enqueue_trial(dict(start))
    return study
