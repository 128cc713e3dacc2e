"""Exports: Stone Soup objects (its GOSPA/OSPA metric generators run on a converted run;
bench extra, skipped without Stone Soup) and the MATLAB .mat file."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd
import pytest

import trackfw
from trackfw.interop import read_mat, write_mat


@pytest.fixture(scope="module")
def result():  # type: ignore[no-untyped-def]
    from trackfw.cli.compose import compose
    from trackfw.pipeline import track_and_score
    from trackfw.simulate import load_scenario, simulate

    recs = simulate(load_scenario("highway", {"repetitions": 1, "duration_s": 3.0}), 0)
    tracker = trackfw.build_tracker(compose(["tracker=best_white"]).tracker)
    return recs[0].name, track_and_score(tracker, recs, "highway")


def metric_values(tracks: set, truths: set, generator) -> dict[float, float]:  # type: ignore[no-untyped-def]
    from stonesoup.metricgenerator.manager import MultiManager

    from trackfw.interop.stonesoup import EPOCH

    manager = MultiManager([generator])
    manager.add_data({"tracks": tracks, "groundtruth_paths": truths})
    (metric,) = manager.generate_metrics()[generator.generator_name].values()
    return {round((s.timestamp - EPOCH).total_seconds(), 6): float(s.value["distance"])
            if isinstance(s.value, dict) else float(s.value) for s in metric.value}


def test_stonesoup_gospa_on_the_scored_scene_is_trackfw_s(result) -> None:  # type: ignore[no-untyped-def]
    pytest.importorskip("stonesoup")
    from stonesoup.measures import Euclidean
    from stonesoup.metricgenerator.ospametric import GOSPAMetric

    from trackfw.evaluation.mot import scored_scene
    from trackfw.interop.stonesoup import scene_to_stonesoup
    from trackfw.pipeline import FUSION

    name, res = result
    tracks, truths = scene_to_stonesoup(scored_scene(res.scenes[FUSION][name], 2.0))
    ss = metric_values(tracks, truths, GOSPAMetric(c=2.0, p=2.0,
                                                   measure=Euclidean(mapping=(0, 1))))
    ours = res.gospa[(res.gospa["source"] == "fusion") & (res.gospa["run"] == name)]
    assert len(ss) == len(ours) > 50
    for t, v in zip(ours["t"], ours["gospa"], strict=True):
        assert ss[round(float(t), 6)] == pytest.approx(v, abs=1e-9)


def test_tracks_and_truth_as_stonesoup_objects(result) -> None:  # type: ignore[no-untyped-def]
    pytest.importorskip("stonesoup")
    from stonesoup.measures import Euclidean
    from stonesoup.metricgenerator.ospametric import OSPAMetric
    from stonesoup.types.groundtruth import GroundTruthPath
    from stonesoup.types.track import Track

    from trackfw.errors import TrackfwError
    from trackfw.interop.stonesoup import POSITION, to_stonesoup

    name, res = result
    tr = res.tracks[res.tracks["run"] == name]
    gt = res.ground_truth[res.ground_truth["run"] == name]
    tracks, truths = to_stonesoup(tr, gt)
    assert all(isinstance(t, Track) for t in tracks)
    assert all(isinstance(p, GroundTruthPath) for p in truths)
    assert {t.id for t in tracks} == {str(i) for i in tr["track_id"].unique()}
    assert sum(len(t) for t in tracks) == len(tr)
    assert {p.id for p in truths} == {str(i) for i in gt["target_id"].unique()}
    # one state, component by component: [x, vx, y, vy] and its covariance
    row = tr.sort_values(["track_id", "t"]).iloc[0]
    track = next(t for t in tracks if t.id == str(row["track_id"]))
    np.testing.assert_array_equal(np.ravel(track.states[0].state_vector),
                                  [row["x"], row["vx"], row["y"], row["vy"]])
    P = np.asarray(track.states[0].covar)
    assert P[0, 0] == row["var_x"] and P[1, 1] == row["var_vx"] and P[2, 2] == row["var_y"]
    assert P[0, 2] == P[2, 0] == row["cov_x_y"] and P[1, 3] == row["cov_vx_vy"]
    ospa = metric_values(tracks, truths, OSPAMetric(c=10.0, p=1.0,
                                                    measure=Euclidean(mapping=POSITION)))
    assert len(ospa) == len(set(tr["t"]) | set(gt["t"]))
    assert all(0.0 <= v <= 10.0 for v in ospa.values())
    with pytest.raises(TrackfwError, match="one run at a time"):
        to_stonesoup(pd.concat([tr, tr.assign(run="other")]), gt)


def test_mat_export_round_trips(result, tmp_path: Path) -> None:  # type: ignore[no-untyped-def]
    name, res = result
    path = write_mat(tmp_path / "run.mat", res.tracks, res.ground_truth)
    back = read_mat(path)
    tr, gt = res.tracks, res.ground_truth
    for c in ("t", "track_id", "x", "y", "vx", "vy", "hits"):
        np.testing.assert_array_equal(back["tracks"][c], tr[c].to_numpy())
    assert back["tracks"]["P"].shape == (len(tr), 4, 4)
    np.testing.assert_array_equal(back["tracks"]["P"][:, 1, 3], tr["cov_y_vy"].to_numpy())
    np.testing.assert_array_equal(back["tracks"]["P"][:, 3, 1], tr["cov_y_vy"].to_numpy())
    assert set(back["tracks"]["run"]) == {name}
    for c in ("t", "target_id", "x", "y", "vx", "vy"):
        np.testing.assert_array_equal(back["truth"][c], gt[c].to_numpy())
    assert not list(tmp_path.glob("*.mat.mat"))
