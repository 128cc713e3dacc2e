"""What a component declares for the compiled path, and the tracker's assembly of it.

A component that has a compiled kernel returns a :class:`KernelSpec` from its
``kernel`` method: the id of the kernel (:mod:`trackfw.fast.layout`) and the parameters
it reads, taken from the component's validated fields. The base classes return None,
so a user's own component has none and the tracker runs the numpy path for it.
:func:`assemble` writes the specs of one tracker's components into the ``ci`` and
``cf`` vectors of :func:`trackfw.fast.cycle.run_cycle`, or says why it cannot.

Parameters per family (``ints``, ``floats``):

=================  ====================================  ==================================
family             ints                                  floats
=================  ====================================  ==================================
motion (single)    noise kind, then its state indices    accel_noise_psd, turn_rate_noise_psd
motion (IMM)       (its models in ``parts``)             unmodelled_var, Pi (r r), mu0 (r)
ego                --                                    --
sensor (linear)    s index of each measured column       R diagonal (m), unmeasured_var,
                                                         azimuth_noise_var,
                                                         azimuth_rate_noise_var
sensor (polar)     polar index of each measured column   R diagonal (m), unmeasured_var,
                   (range 0, azimuth 1, range_rate 2)    0, 0, min_range_m, the UKF's
                                                         Wm[0], Wc[0], 1/(2c), c
cost               covariance (0 predicted, 1 innov.)    --
gate               covariance                            threshold (gamma, or metres)
associator         gate order (GNN: 0 after, 1 before)   PDA: clutter_density,
                                                         detection_probability,
                                                         gate_probability
manager            confirm_hits, window, max_misses,     max_coast_s, birth gate gamma and
                   re-identification (0/1)               cap, re-identification gamma,
                                                         min speed, report_coast_s, ...,
                                                         min_hit_probability (10th)
=================  ====================================  ==================================

The sensors' error states (:class:`ErrorStates`, from the tracker's error layout: they are
the state's, not one component's) fill the ``CI_ERR_*`` / ``CF_ERR_*`` entries, the
reporting sensor's own the ``*_LERR_*`` ones.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from trackfw.fast import layout as L


@dataclass(frozen=True)
class KernelSpec:
    """A component's compiled kernel: its id and parameters (see the module table)."""

    kernel: int
    ints: tuple[int, ...] = ()
    floats: tuple[float, ...] = ()
    parts: tuple[KernelSpec, ...] = ()


def unchanged_verbs(component: object, defined_by: type, verbs: tuple[str, ...]) -> bool:
    """Whether ``component`` runs ``defined_by``'s own methods ``verbs``: a subclass that
    overrides one of them does something the kernel does not, so it gets none."""
    cls = type(component)
    return all(getattr(cls, v) is getattr(defined_by, v) for v in verbs)


@dataclass(frozen=True)
class ErrorStates:
    """The error states of a tracker's state for the compiled cycle: per error state
    (all sensors', in state order of ``idx``) its state index, law
    (``ERR_GAUSS_MARKOV``: ``tau`` and the stationary variance ``q``; ``ERR_RANDOM_WALK``:
    ``tau`` 0 and the walk's variance per second ``q``), prior mean and birth variance;
    and the reporting sensor's: which of them (``lane``), their measured columns, the
    frame (``ERR_FRAME_*``), the (along, across, x-like row, y-like row) pairs and the
    association margin."""

    idx: tuple[int, ...]
    kind: tuple[int, ...]
    tau: tuple[float, ...]
    q: tuple[float, ...]
    mean: tuple[float, ...]
    birth_var: tuple[float, ...]
    lane: tuple[int, ...] = ()
    columns: tuple[int, ...] = ()
    frame: int = 0
    pairs: tuple[tuple[int, int, int, int], ...] = ()
    margin: float = 0.0


@dataclass(frozen=True)
class Assembly:
    """The vectors of one compiled configuration (``r`` models), or why there is none;
    ``reference_pairs``: the largest ``N M`` of a frame that the reference combination's
    own driver runs (:mod:`trackfw.fast.reference`; -1: not that combination)."""

    ci: np.ndarray | None
    cf: np.ndarray | None
    reason: str = ""
    r: int = 0
    reference_pairs: int = -1


_PAIRS = (("x", "y"), ("vx", "vy"), ("ax", "ay"))


def assemble(*, motion: KernelSpec | None, ego: KernelSpec | None,
             sensor: KernelSpec | None, cost: KernelSpec | None, gate: KernelSpec | None,
             associator: KernelSpec | None, manager: KernelSpec | None,
             state_names: tuple[str, ...], measures: tuple[str, ...],
             process_noise_var: tuple[float, ...] | None, birth_var: dict[str, float],
             over_ground: bool, dense_pair_limit: int,
             errors: ErrorStates | None = None) -> Assembly:
    """``ci, cf`` for these components (and the sensors' error states), or an
    :class:`Assembly` with a reason."""
    specs = {"motion": motion, "ego": ego, "sensor": sensor, "cost": cost, "gate": gate,
             "associator": associator, "manager": manager}
    missing = [k for k, v in specs.items() if v is None]
    if missing:
        return Assembly(None, None, f"no compiled kernel for the {', '.join(missing)}")
    assert motion and ego and sensor and cost and gate and associator and manager
    n, m = len(state_names), len(measures)
    if n > L.MAX_N or m > L.MAX_M or m != len(sensor.ints):
        return Assembly(None, None, f"state of {n} or {m} measured columns out of range")
    ci = np.zeros(L.CI_LEN, np.int64)
    cf = np.zeros(L.CF_LEN)
    ci[L.CI_N], ci[L.CI_M] = n, m
    models = motion.parts if motion.kernel == L.MOTION_IMM else (motion,)
    if len(models) > L.MAX_MODELS:
        return Assembly(None, None, f"{len(models)} models (at most {L.MAX_MODELS})")
    ci[L.CI_MOTION] = motion.kernel
    ci[L.CI_R] = len(models) if motion.kernel == L.MOTION_IMM else 0
    for j, model in enumerate(models):
        base = L.CI_MODELS + j * L.MODEL_INTS
        if model.kernel not in (L.MOTION_CV, L.MOTION_CA, L.MOTION_CT, L.MOTION_STATIONARY):
            return Assembly(None, None, f"motion kernel {model.kernel} is not compiled")
        ci[base], ci[base + 1] = model.kernel, model.ints[0]
        idx = model.ints[1:]
        ci[base + 2] = len(idx)
        ci[base + 3:base + 3 + len(idx)] = idx
        cf[L.CF_MODELS + j * L.MODEL_FLOATS:L.CF_MODELS + (j + 1) * L.MODEL_FLOATS] = \
            model.floats[:2]
    if motion.kernel == L.MOTION_IMM:
        r = len(models)
        cf[L.CF_UNMODELLED_VAR] = motion.floats[0]
        cf[L.CF_PI:L.CF_PI + r * r] = motion.floats[1:1 + r * r]
        cf[L.CF_MU0:L.CF_MU0 + r] = motion.floats[1 + r * r:1 + r * r + r]
    if any(model.ints[0] == L.NOISE_SENSOR for model in models):
        if process_noise_var is None or len(process_noise_var) < n:
            return Assembly(None, None, "the sensor's process_noise_var does not cover the state")
        cf[L.CF_PS:L.CF_PS + n] = process_noise_var[:n]
    ci[L.CI_EGO] = ego.kernel
    for k, name in enumerate(("x", "y", "vx", "vy")):
        ci[L.CI_E + k] = state_names.index(name)
    for p, (a, b) in enumerate(_PAIRS):
        ia = state_names.index(a) if a in state_names and b in state_names else -1
        ib = state_names.index(b) if a in state_names and b in state_names else -1
        ci[L.CI_PAIRS + 2 * p], ci[L.CI_PAIRS + 2 * p + 1] = ia, ib
    ci[L.CI_SENSOR] = sensor.kernel
    ci[L.CI_MEAS:L.CI_MEAS + m] = sensor.ints
    ci[L.CI_ANGULAR] = -1
    if sensor.kernel in (L.SENSOR_POLAR, L.SENSOR_POLAR_UKF):
        if errors is not None and errors.lane:
            return Assembly(None, None, "a polar sensor's own error states are not compiled")
        if L.POLAR_AZIMUTH in sensor.ints:
            ci[L.CI_ANGULAR] = sensor.ints.index(L.POLAR_AZIMUTH)
        cf[L.CF_MIN_RANGE] = sensor.floats[m + 3]
        cf[L.CF_UKF:L.CF_UKF + 4] = sensor.floats[m + 4:m + 8]
    cf[L.CF_R:L.CF_R + m] = sensor.floats[:m]
    cf[L.CF_UNMEASURED_VAR] = sensor.floats[m]
    cf[L.CF_AZIMUTH_VAR], cf[L.CF_AZIMUTH_RATE_VAR] = sensor.floats[m + 1:m + 3]
    ci[L.CI_POS_X] = measures.index("x") if "x" in measures else -1
    ci[L.CI_POS_Y] = measures.index("y") if "y" in measures else -1
    if (cf[L.CF_AZIMUTH_VAR] > 0 or cf[L.CF_AZIMUTH_RATE_VAR] > 0) and min(
            ci[L.CI_POS_X], ci[L.CI_POS_Y]) < 0:
        return Assembly(None, None, "a range-dependent sensor noise needs the x and y columns")
    cf[L.CF_BIRTH_VAR:L.CF_BIRTH_VAR + L.MAX_N] = math.nan
    for name, var in birth_var.items():
        cf[L.CF_BIRTH_VAR + state_names.index(name)] = var
    ci[L.CI_COST], ci[L.CI_COST_COV] = cost.kernel, cost.ints[0]
    ci[L.CI_GATE], ci[L.CI_GATE_COV] = gate.kernel, gate.ints[0] if gate.ints else 0
    cf[L.CF_GATE] = gate.floats[0]
    ci[L.CI_ASSOC] = associator.kernel
    ci[L.CI_ORDER] = associator.ints[0] if associator.ints else 0
    if associator.kernel == L.ASSOC_PDA:
        cf[L.CF_PDA_CLUTTER], cf[L.CF_PDA_PD], cf[L.CF_PDA_PG] = associator.floats[:3]
        if gate.kernel != L.GATE_CHI2 or ci[L.CI_GATE_COV] != L.COV_INNOVATION:
            return Assembly(None, None, "PDA without its chi-square gate on the innovation "
                                        "covariance")
    cf[L.CF_GATE_CAP] = gate.floats[1] if len(gate.floats) > 1 else 0.0
    if (cf[L.CF_GATE_CAP] > 0 and associator.kernel == L.ASSOC_GNN
            and ci[L.CI_ORDER] == L.ORDER_AFTER):
        return Assembly(None, None, "a chi-square gate with max_distance_m after the "
                                    "assignment (GNN gate='after')")
    ci[L.CI_MANAGER] = manager.kernel
    if manager.kernel == L.MANAGER_M_OF_N:
        ci[L.CI_CONFIRM_HITS], ci[L.CI_CONFIRM_WINDOW], ci[L.CI_MAX_MISSES] = manager.ints[:3]
        cf[L.CF_MAX_COAST_S], cf[L.CF_BIRTH_GATE], cf[L.CF_BIRTH_GATE_MAX] = \
            manager.floats[:3]
        ci[L.CI_BIRTH_STATUS] = 1 if manager.ints[0] == 1 else 0
        ci[L.CI_CONFIRM_GATE] = manager.ints[4] if len(manager.ints) > 4 else 0
        cf[L.CF_CONFIRM_MAX_SPEED] = manager.floats[8] if len(manager.floats) > 8 else 0.0
        cf[L.CF_MIN_HIT_PROBABILITY] = manager.floats[9] if len(manager.floats) > 9 else 0.0
        if cf[L.CF_CONFIRM_MAX_SPEED] > 0 and state_names[2:4] != ("vx", "vy"):
            return Assembly(None, None, "the confirmation gate's speed needs vx, vy third "
                                        "and fourth in the state")
    else:
        ci[L.CI_BIRTH_STATUS] = 1
    if manager.kernel == L.MANAGER_M_OF_N and len(manager.ints) > 3 and manager.ints[3]:
        ci[L.CI_REID] = manager.ints[3]     # REID_UNIQUE or REID_LIKELIEST
        cf[L.CF_REID_GAMMA], cf[L.CF_REID_MIN_SPEED], cf[L.CF_REPORT_COAST], \
            cf[L.CF_REID_ACCEL], cf[L.CF_REID_STATIC_M] = manager.floats[3:8]
        if not all(state_names.index(c) == k for k, c in enumerate(("x", "y", "vx", "vy"))):
            return Assembly(None, None, "re-identification needs x, y, vx, vy first in the "
                                        "state")
    ci[L.CI_VELOCITY] = L.VELOCITY_OVER_GROUND if over_ground else L.VELOCITY_RELATIVE_RATE
    ci[L.CI_DENSE_LIMIT] = dense_pair_limit
    if errors is not None:
        why = _errors_into(errors, ci, cf, m)
        if why:
            return Assembly(None, None, why)
    ci.flags.writeable = cf.flags.writeable = False
    return Assembly(ci, cf, r=int(ci[L.CI_R]), reference_pairs=reference_pair_limit(ci, cf))


def reference_pair_limit(ci: np.ndarray, cf: np.ndarray) -> int:
    """The largest ``N M`` (tracks times detections) for which
    :func:`~trackfw.fast.reference.run_reference_cycle` computes what
    :func:`~trackfw.fast.cycle.run_cycle` does with ``ci, cf`` (its dense pairs), or -1
    when ``ci, cf`` is not the reference combination (that module's docstring)."""
    reference = (
        ci[L.CI_SENSOR] == L.SENSOR_LINEAR
        and ci[L.CI_MOTION] != L.MOTION_IMM and ci[L.CI_MODELS] == L.MOTION_CV and ci[L.CI_N] == 4
        and ci[L.CI_M] == 4 and list(ci[L.CI_MODELS + 3:L.CI_MODELS + 7]) == [0, 1, 2, 3]
        and list(ci[L.CI_E:L.CI_E + 4]) == [0, 1, 2, 3]
        and ci[L.CI_ERR_D] == 0 and ci[L.CI_LERR_D] == 0
        and cf[L.CF_AZIMUTH_VAR] == 0.0 and cf[L.CF_AZIMUTH_RATE_VAR] == 0.0
        and ci[L.CI_COST] == L.COST_MAHALANOBIS and ci[L.CI_COST_COV] == L.COV_PREDICTED
        and ci[L.CI_GATE] == L.GATE_CHI2 and ci[L.CI_GATE_COV] == L.COV_PREDICTED
        and cf[L.CF_GATE_CAP] == 0.0
        and ci[L.CI_ASSOC] == L.ASSOC_GNN and ci[L.CI_MANAGER] == L.MANAGER_PAPER)
    return int(ci[L.CI_DENSE_LIMIT]) if reference else -1


def _errors_into(errors: ErrorStates, ci: np.ndarray, cf: np.ndarray, m: int) -> str:
    """Write ``errors`` into ``ci, cf``; the reason when the kernels cannot run them."""
    D, d = len(errors.idx), len(errors.lane)
    if D > L.MAX_ERR:
        return f"{D} error states (at most {L.MAX_ERR})"
    if errors.frame != L.ERR_FRAME_SENSOR and (ci[L.CI_POS_X] < 0 or ci[L.CI_POS_Y] < 0):
        return "line-of-sight error states need the x and y columns"
    ci[L.CI_ERR_D] = D
    for k in range(D):
        ci[L.CI_ERR_IDX + k] = errors.idx[k]
        ci[L.CI_ERR_KIND + k] = errors.kind[k]
        cf[L.CF_ERR_TAU + k] = errors.tau[k]
        cf[L.CF_ERR_Q + k] = errors.q[k]
        cf[L.CF_ERR_MU + k] = errors.mean[k]
        cf[L.CF_ERR_BIRTH + k] = errors.birth_var[k]
    ci[L.CI_LERR_D] = d
    for k in range(d):
        ci[L.CI_LERR_J + k] = errors.lane[k]
        ci[L.CI_LERR_COL + k] = errors.columns[k]
        if not 0 <= errors.columns[k] < m:
            return f"error column {errors.columns[k]} not measured"
    ci[L.CI_LERR_FRAME] = errors.frame
    ci[L.CI_LERR_PAIRS:L.CI_LERR_PAIRS + 8] = -1
    for p, pair in enumerate(errors.pairs[:2]):
        ci[L.CI_LERR_PAIRS + 4 * p:L.CI_LERR_PAIRS + 4 * p + 4] = pair
    cf[L.CF_LERR_MARGIN] = errors.margin
    return ""
