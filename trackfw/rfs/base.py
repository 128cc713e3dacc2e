"""The base of the random-finite-set trackers: what they share with :class:`Tracker`.

A random-finite-set tracker (GM-PHD, PMBM) is a tracker family of its own, not an
association strategy: it does not decide which detection updates which track and then
hand a track table to a track manager. Its state is a density over sets of objects
(an intensity, or a Poisson multi-Bernoulli mixture), every detection updates it, and
birth, confirmation and deletion are part of the filter (birth intensity, weights or
existence probabilities, pruning, extraction). So the hard/soft split of
:class:`~trackfw.association.Associator` does not fit, and neither do the cost, gate and
manager stages.

What it does share with :class:`~trackfw.tracker.Tracker` is everything around the
update: the motion model's prediction with the ego compensation bound to the frame, the
sensor model's prediction (any sensor: linear, polar EKF/UKF), the velocity frame, the
births from detections and the report in the recording's convention. A
:class:`RandomFiniteSetTracker` is therefore a ``Tracker`` that overrides
:meth:`~Tracker.initial_state` and :meth:`~Tracker.update` (the pipeline and the
command line use it as any tracker) and refuses a cost, gate, associator or manager
other than the defaults, which it would not use.
"""

from __future__ import annotations

from typing import Annotated, ClassVar

import numpy as np
from pydantic import Field, model_validator

from trackfw.association import GlobalNearestNeighbour, MahalanobisCost
from trackfw.errors import ConfigError
from trackfw.frames import SensorFrame
from trackfw.gating import ChiSquareGate
from trackfw.geometry import in_coverage
from trackfw.kalman import Array
from trackfw.management import PaperManagement
from trackfw.sensors import SensorModel
from trackfw.tracker import Tracker, TrackerState

#: the stages a random-finite-set tracker has no use for, and the command-line group
#: that sets each
_UNUSED_STAGES = {"cost": (MahalanobisCost(), "tracker.cost"),
                  "gate": (ChiSquareGate(), "gating="),
                  "associator": (GlobalNearestNeighbour(), "association="),
                  "manager": (PaperManagement(), "management=")}


class DeferredDecisionTracker(Tracker):
    """A :class:`~trackfw.tracker.Tracker` that owns association and track management and
    keeps several association hypotheses over frames (the random-finite-set trackers and
    the track-oriented MHT, :mod:`trackfw.rfs.mht`).

    ``detection_probability`` (``p_D``) applies inside the reporting sensor's coverage
    (``fov_deg``, ``max_range_m`` of the frame), 0 outside it; ``clutter_density``
    (``kappa``, ``lambda_c``, ``beta_FA``) is the density of false detections per unit
    volume of the measurement space, uniform. ``sensor_detection_probability`` and
    ``sensor_clutter_density`` set either for one sensor (by its key in ``sensors``), for
    sensors that differ: a lidar that reports no clutter and a radar that does.
    """

    #: whether the tracker takes an interacting multiple model (the track-oriented MHT:
    #: a track hypothesis is one track, which may carry modes; the RFS filters' Gaussian
    #: components may not)
    multiple_models: ClassVar[bool] = False
    #: whether the tracker takes sensor error states (``sensors.<key>.error``: the
    #: track-oriented MHT's hypotheses carry them as the Tracker's tracks do)
    error_states: ClassVar[bool] = False

    detection_probability: float = Field(default=0.9, gt=0.0, lt=1.0)
    clutter_density: float = Field(default=1.0e-4, gt=0.0, description="false detections "
                                   "per unit volume of measurement space")
    sensor_detection_probability: dict[str, Annotated[float, Field(gt=0.0, lt=1.0)]] = Field(
        default_factory=dict, description="p_D of a sensor (its key in sensors) instead of "
                                          "detection_probability")
    sensor_clutter_density: dict[str, Annotated[float, Field(gt=0.0)]] = Field(
        default_factory=dict, description="false detections per unit volume of a sensor's "
                                          "measurement space instead of clutter_density")

    @model_validator(mode="after")
    def _check_rfs(self) -> DeferredDecisionTracker:
        me = type(self).__name__
        for name, (default, option) in _UNUSED_STAGES.items():
            got = getattr(self, name)
            if got != default:
                raise ValueError(
                    f"{name}: {me} has no {name} stage (it associates and manages its "
                    f"tracks itself), got {type(got).__name__}; drop {option} (or "
                    f"tracker.{name}) from the command line")
        for field in ("sensor_detection_probability", "sensor_clutter_density"):
            unknown = sorted(set(getattr(self, field)) - set(self.sensors))
            if unknown:
                raise ValueError(f"{field}: no sensor {unknown[0]!r} in sensors (keys: "
                                 f"{sorted(self.sensors)})")
        with_error = sorted(k for k, m in self.sensors.items() if m.error is not None)
        if with_error and not self.error_states:
            raise ValueError(f"sensors.{with_error[0]}.error: {me} has no error states "
                             f"(correlated sensor errors need the Tracker's cycle); drop "
                             f"the error of sensors {with_error}")
        if not self.multiple_models and self.motion.initial_tracks().mode_prob is not None:
            raise ValueError(f"motion: {me} needs a single motion model (its "
                             f"hypotheses are single Gaussians), got "
                             f"{type(self.motion).__name__}")
        return self

    def path_for(self, sensor: str, kind: str, measures: tuple[str, ...]) -> str:
        return f"numpy ({type(self).__name__} has no compiled cycle)"

    def _frame_dt(self, state: TrackerState, frame: SensorFrame) -> tuple[SensorModel, float]:
        """The frame's sensor model and the time since the last frame."""
        dt = 0.0 if state.t is None else frame.t - state.t
        if dt < 0:
            raise ConfigError(f"frames must be in time order: frame at t={frame.t} after "
                              f"t={state.t}")
        return self.sensor_model(frame.sensor, frame.kind), dt

    def frame_detection_probability(self, frame: SensorFrame) -> float:
        """``p_D`` inside the frame's coverage: its sensor's entry of
        ``sensor_detection_probability``, else ``detection_probability``."""
        key = self.sensor_key(frame.sensor, frame.kind)
        return self.sensor_detection_probability.get(key, self.detection_probability)

    def frame_clutter_density(self, frame: SensorFrame) -> float:
        """The clutter density of the frame's sensor: its entry of
        ``sensor_clutter_density``, else ``clutter_density``."""
        key = self.sensor_key(frame.sensor, frame.kind)
        return self.sensor_clutter_density.get(key, self.clutter_density)

    def p_D(self, x: Array, frame: SensorFrame) -> Array:
        """(J,) detection probability of states ``x`` (J, n): the frame's
        (:meth:`frame_detection_probability`) inside its coverage, 0 outside."""
        idx = self._sensor_rows[1][:2]
        inside = in_coverage(x[:, idx], frame.fov_deg, frame.max_range_m)
        return np.where(inside, self.frame_detection_probability(frame), 0.0)


class RandomFiniteSetTracker(DeferredDecisionTracker):
    """A tracker whose state is a multi-object density (GM-PHD, PMBM).

    Besides ``p_D`` and the clutter density: ``survival_probability`` (``p_S``) per
    prediction, and ``birth_weight``: the birth intensity is adaptive
    (measurement-driven, Ristic, Clark & Vo 2012): each detection spawns a Gaussian at
    the sensor model's ``initiate`` state with this weight, times the share of the
    detection that the existing objects do not explain; it joins the density after the
    update, so it is first corrected by the next frame.
    """

    survival_probability: float = Field(default=0.99, gt=0.0, le=1.0)
    birth_weight: float = Field(default=0.01, gt=0.0, le=1.0, description="weight of the "
                                "birth component each unexplained detection spawns")
