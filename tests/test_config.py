"""Building trackers from dicts, YAML and Hydra configs; user plug-ins; config errors."""

from __future__ import annotations

import copy
from pathlib import Path

import numpy as np
import pytest
import yaml

import trackfw
from trackfw import ConfigError, SensorFrame, build_tracker

ROOT = Path(__file__).resolve().parents[1]
PAPER = ROOT / "conf" / "tracker" / "paper.yaml"


def paper_dict() -> dict:
    return yaml.safe_load(PAPER.read_text())


def composed(overrides: list[str] | None = None):
    from trackfw.cli.compose import compose

    return compose(overrides or [])


def composed_tracker_dict(overrides: list[str] | None = None) -> dict:
    from omegaconf import OmegaConf
    return OmegaConf.to_container(composed(overrides).tracker, resolve=True)  # type: ignore


def test_build_from_yaml_dict_and_objects_agree() -> None:
    from_yaml = build_tracker(PAPER)
    from_dict = build_tracker(paper_dict())
    assert from_yaml == from_dict
    from trackfw.sensors import LinearSensor
    cfg = paper_dict()["sensors"]
    by_hand = trackfw.Tracker(sensors={
        k: LinearSensor(process_noise_var=v["process_noise_var"],
                        measurement_noise_var=v["measurement_noise_var"])
        for k, v in cfg.items()})
    assert by_hand == from_yaml


def test_build_from_composed_hydra_config() -> None:
    """The composed default config and the tracker file alone give the same tracker."""
    tracker = build_tracker(composed().tracker)
    assert tracker == build_tracker(PAPER)


def test_user_associator_from_outside_trackfw_plugs_in() -> None:
    cfg = paper_dict()
    cfg["associator"] = {"_target_": "plugins.my_association.GreedyByCost", "max_pairs": 50}
    tracker = build_tracker(cfg)
    assert type(tracker.associator).__name__ == "GreedyByCost"
    z = np.array([[10.0, 0.0, 0.0, 0.0], [30.0, 3.0, 0.0, 0.0]])
    state = tracker.initial_state()
    for k in range(5):
        frame = SensorFrame(t=0.04 * k, sensor="lidar", frame=k, z=z,
                            measures=("x", "y", "vx", "vy"), object_id=np.array([-1, -1]),
                            speed_mps=0.0, yaw_rate_rps=0.0)
        state = tracker.update(state, frame)
    assert list(state.tracks.track_id) == [0, 1]
    assert np.all(state.tracks.hits == 5)


@pytest.mark.parametrize(
    ("path", "value", "expected"),
    [
        (("gate", "probability"), 1.5, "tracker.gate.probability"),
        (("sensors", "radar", "measurement_noise_var"), [-0.1, 0.5, 0.2, 0.3],
         "tracker.sensors.radar.measurement_noise_var"),
        (("cost", "covariance"), "posterior", "tracker.cost.covariance"),
        (("associator", "gate"), "sideways", "tracker.associator.gate"),
        (("motion", "bogus_field"), 3, "tracker.motion.bogus_field"),
        (("associator", "_target_"), "trackfw.association.NoSuchThing", "NoSuchThing"),
    ],
)
def test_bad_values_name_the_field(path: tuple[str, ...], value: object, expected: str) -> None:
    cfg = copy.deepcopy(composed_tracker_dict())
    node = cfg
    for p in path[:-1]:
        node = node[p]
    node[path[-1]] = value
    with pytest.raises(ConfigError) as err:
        build_tracker(cfg)
    assert expected in str(err.value)
    assert "Traceback" not in str(err.value)


def test_unknown_sensor_is_a_clear_error() -> None:
    tracker = build_tracker(PAPER)
    frame = SensorFrame(t=0.0, sensor="sonar", frame=0, z=np.zeros((1, 4)),
                        measures=("x", "y", "vx", "vy"), object_id=np.array([-1]),
                        speed_mps=0.0, yaw_rate_rps=0.0, kind="other")
    with pytest.raises(ConfigError, match="sonar"):
        tracker.update(tracker.initial_state(), frame)


def test_sensor_found_by_kind() -> None:
    tracker = build_tracker(PAPER)
    frame = SensorFrame(t=0.0, sensor="front_radar", frame=0, z=np.zeros((1, 4)) + 10,
                        measures=("x", "y", "vx", "vy"), object_id=np.array([-1]),
                        speed_mps=0.0, yaw_rate_rps=0.0, kind="radar")
    assert tracker.update(tracker.initial_state(), frame).tracks.N == 1


COMPONENT_GROUPS = ("tracker", "motion", "ego", "velocity", "association", "gating", "management")
NEEDS: dict[str, list[str]] = {}


@pytest.mark.parametrize(
    "override",
    [f"{g}={p.stem}" for g in COMPONENT_GROUPS for p in sorted((ROOT / "conf" / g).glob("*.yaml"))])
def test_every_component_option_composes_and_instantiates(override: str) -> None:
    tracker = build_tracker(composed([override, *NEEDS.get(override, [])]).tracker)
    assert isinstance(tracker, trackfw.Tracker)


@pytest.mark.parametrize("option", sorted(p.stem for p in (ROOT / "conf" / "association")
                                           .glob("*.yaml")))
def test_the_association_group_sets_the_cost_and_tracker_paper_keeps_it(option: str) -> None:
    """Each association option brings its cost (gnn_nll the likelihood's, the others the
    paper's Mahalanobis on H P H^T), and tracker=paper, composed after the association
    group, no longer overrides it (it did: association=gnn_nll ran the Mahalanobis cost);
    tracker.cost.covariance stays an override for every option."""
    from trackfw.association import MahalanobisCost, NegLogLikelihoodCost

    for overrides in ([f"association={option}"], [f"association={option}", "tracker=paper"]):
        tracker = build_tracker(composed(overrides).tracker)
        expected = (NegLogLikelihoodCost(covariance="innovation") if option == "gnn_nll"
                    else MahalanobisCost(covariance="predicted"))
        assert tracker.cost == expected, overrides
    other = build_tracker(composed([f"association={option}",
                                    "tracker.cost.covariance=innovation"]).tracker)
    assert other.cost.covariance == "innovation"


@pytest.mark.parametrize("option", ["pda", "jpda"])
def test_soft_association_brings_its_own_gate(option: str) -> None:
    """association=pda/jpda writes no gate: the tracker uses the associator's (chi-square
    on S at its gate_probability), not the gating group's, and follows gate_probability."""
    from trackfw.gating import ChiSquareGate

    assert "gate:" not in (ROOT / "conf" / "association" / f"{option}.yaml").read_text()
    tracker = build_tracker(composed([f"association={option}"]).tracker)
    assert tracker.gate == ChiSquareGate()                 # gating=chi2 (the paper's), unused
    assert tracker.active_gate == ChiSquareGate(probability=0.99, covariance="innovation")
    other = build_tracker(composed([f"association={option}", "gating=euclidean",
                                    "tracker.associator.gate_probability=0.95"]).tracker)
    assert other.active_gate == ChiSquareGate(probability=0.95, covariance="innovation")


def test_ca_with_cv_sensor_noise_names_both_parts() -> None:
    with pytest.raises(ConfigError) as err:
        build_tracker(composed(["motion=ca", "tracker.motion.process_noise=sensor"]).tracker)
    assert "ConstantAcceleration" in str(err.value) and "process_noise_var" in str(err.value)


def test_pda_without_clutter_density_fails_at_build() -> None:
    cfg = composed_tracker_dict(["association=pda"])
    del cfg["associator"]["clutter_density"]
    with pytest.raises(ConfigError, match="tracker.associator.clutter_density"):
        build_tracker(cfg)


def test_relative_rate_frame_needs_no_ego_compensation() -> None:
    assert build_tracker(composed(["velocity=relative_rate"]).tracker).velocity == "relative_rate"
    with pytest.raises(ConfigError, match="NoEgoCompensation"):
        build_tracker(composed(["velocity=relative_rate",
                                "tracker.ego._target_=trackfw.ego.ExactEgoCompensation"]).tracker)
