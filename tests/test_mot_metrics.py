"""Multi-object metrics (trackfw.evaluation.mot) against the field's libraries and
brute-force references, on generated scenes with births, deaths, swaps and false tracks."""

from __future__ import annotations

import itertools

import numpy as np
import pandas as pd
import pytest

from trackfw.evaluation.mot import (
    OVERALL,
    MotConfig,
    MotScene,
    clear_mot,
    format_mot_table,
    gospa_frame,
    gospa_frames,
    hota,
    in_coverage,
    mot_metrics,
    rtk_gap_ok,
    scored_scene,
)
from trackfw.recording import SensorInfo

D = 2.0  # matching distance used throughout


def make_scene(seed: int, F: int = 60, n_obj: int = 6, swap: bool = True,
               n_false: int = 2) -> MotScene:
    """Objects born and dying at random frames, tracked with noise and gaps, one track
    swapping identity between two objects, tracks fragmenting, and false tracks."""
    rng = np.random.default_rng(seed)
    gf, gi, gx, hf, hi, hx = [], [], [], [], [], []
    next_track = 100
    for o in range(n_obj):
        start = int(rng.integers(0, F // 2))
        stop = int(rng.integers(start + 5, F + 1))
        p0 = rng.uniform(-20, 20, 2)
        v = rng.uniform(-0.5, 0.5, 2)
        track = next_track
        next_track += 1
        for k in range(start, stop):
            p = p0 + v * (k - start)
            gf.append(k)
            gi.append(o)
            gx.append(p)
            if rng.uniform() < 0.15:          # missed
                continue
            if rng.uniform() < 0.03:          # fragmentation: a new track takes over
                track = next_track
                next_track += 1
            hf.append(k)
            hi.append(track)
            hx.append(p + rng.normal(0, 0.6, 2))
    if swap:  # two objects side by side whose tracks exchange identities half-way
        for k in range(10, 40):
            a, b = np.array([30.0, 1.0 + 0.05 * k]), np.array([30.0, 4.0 + 0.05 * k])
            ta, tb = (200, 201) if k < 25 else (201, 200)
            gf += [k, k]
            gi += [50, 51]
            gx += [a, b]
            hf += [k, k]
            hi += [ta, tb]
            hx += [a + rng.normal(0, 0.3, 2), b + rng.normal(0, 0.3, 2)]
    for j in range(n_false):  # false tracks
        start = int(rng.integers(0, F - 5))
        for k in range(start, min(F, start + int(rng.integers(3, 15)))):
            hf.append(k)
            hi.append(300 + j)
            hx.append(rng.uniform(-40, 40, 2))
    return MotScene.from_arrays(0.1 * np.arange(F), gf, gi, np.array(gx).reshape(-1, 2),
                                hf, hi, np.array(hx).reshape(-1, 2))


SEEDS = [0, 1, 2, 3]

# --------------------------------------------------------------------------------------
# CLEAR MOT and IDF1: equal to motmetrics fed directly


def _motmetrics_direct(scene: MotScene) -> dict[str, float]:
    import motmetrics as mm

    acc = mm.MOTAccumulator(auto_id=True)
    for k in range(scene.n_frames):
        g, h = scene.gt_frame == k, scene.hyp_frame == k
        d = np.sqrt(((scene.gt_xy[g][:, None, :] - scene.hyp_xy[h][None, :, :]) ** 2).sum(-1))
        acc.update(list(scene.gt_id[g]), list(scene.hyp_id[h]),
                   np.where(d <= D, d, np.nan))
    names = ["mota", "motp", "num_false_positives", "num_misses", "num_switches",
             "num_fragmentations", "mostly_tracked", "mostly_lost", "idf1", "idp", "idr"]
    row = mm.metrics.create().compute(acc, metrics=names, name="x").loc["x"]
    return dict(zip(["mota", "motp_m", "fp", "fn", "idsw", "frag", "mt", "ml", "idf1", "idp",
                     "idr"], (float(row[n]) for n in names), strict=True))


@pytest.mark.parametrize("seed", SEEDS)
def test_clear_mot_equals_motmetrics(seed: int) -> None:
    pytest.importorskip("motmetrics")
    scene = make_scene(seed)
    ours = clear_mot({"r": scene}, D)["r"]
    ref = _motmetrics_direct(scene)
    for k, v in ref.items():
        assert ours[k] == pytest.approx(v, abs=1e-9), k
    assert ours["idsw"] >= 1 and ours["fp"] > 0 and ours["fn"] > 0  # the scene exercises them


def test_clear_mot_pooled_over_runs() -> None:
    pytest.importorskip("motmetrics")
    a, b = make_scene(10), make_scene(11)
    res = clear_mot({"a": a, "b": b}, D)
    for k in ("fp", "fn", "idsw", "n_gt", "n_matches"):
        assert res[OVERALL][k] == res["a"][k] + res["b"][k]
    mota = 1 - (res[OVERALL]["fp"] + res[OVERALL]["fn"] + res[OVERALL]["idsw"]) / \
        res[OVERALL]["n_gt"]
    assert res[OVERALL]["mota"] == pytest.approx(mota, abs=1e-12)
    # motmetrics' own pooling (OVERALL of compute_many) gives the same values
    import motmetrics as mm

    from trackfw.evaluation.mot.clear import _accumulator

    names = ["mota", "motp", "idf1", "idp", "idr", "num_switches", "mostly_tracked",
             "num_fragmentations", "recall", "precision"]
    ref = mm.metrics.create().compute_many([_accumulator(a, D), _accumulator(b, D)],
                                           names=["a", "b"], metrics=names,
                                           generate_overall=True).loc["OVERALL"]
    for ours, theirs in zip(["mota", "motp_m", "idf1", "idp", "idr", "idsw", "mt", "frag",
                             "recall", "precision"], names, strict=True):
        assert res[OVERALL][ours] == pytest.approx(float(ref[theirs]), abs=1e-9), ours


def test_clear_mot_hand_case() -> None:
    """One object, two tracks taking turns, one false track: counted by hand."""
    pytest.importorskip("motmetrics")
    F = 10
    gf, gi, gx = list(range(F)), [0] * F, [[10.0, 0.0]] * F
    hf = list(range(F)) + [3]
    hi = [1] * 5 + [2] * 5 + [9]
    hx = [[10.5, 0.0]] * F + [[-10.0, 0.0]]
    s = MotScene.from_arrays(np.arange(F, dtype=float), gf, gi, gx, hf, hi, hx)
    r = clear_mot({"r": s}, D)["r"]
    assert (r["fp"], r["fn"], r["idsw"], r["n_gt"]) == (1, 0, 1, 10)
    assert r["mota"] == pytest.approx(1 - 2 / 10)
    assert r["motp_m"] == pytest.approx(0.5)        # mean distance in m, not squared
    assert r["idf1"] == pytest.approx(2 * 5 / (10 + 11))


# --------------------------------------------------------------------------------------
# HOTA: equal to TrackEval fed directly; hand cases


def _trackeval_direct(scene: MotScene) -> dict[str, float]:
    from trackeval.metrics import HOTA

    gmap = {v: i for i, v in enumerate(sorted(set(scene.gt_id.tolist())))}
    hmap = {v: i for i, v in enumerate(sorted(set(scene.hyp_id.tolist())))}
    data: dict[str, object] = {"num_tracker_dets": scene.hyp_id.size,
                               "num_gt_dets": scene.gt_id.size, "num_gt_ids": len(gmap),
                               "num_tracker_ids": len(hmap), "gt_ids": [], "tracker_ids": [],
                               "similarity_scores": []}
    for k in range(scene.n_frames):
        g, h = scene.gt_frame == k, scene.hyp_frame == k
        d = np.linalg.norm(scene.gt_xy[g][:, None] - scene.hyp_xy[h][None], axis=-1)
        data["gt_ids"].append(np.array([gmap[v] for v in scene.gt_id[g]], dtype=int))
        data["tracker_ids"].append(np.array([hmap[v] for v in scene.hyp_id[h]], dtype=int))
        data["similarity_scores"].append(np.clip(1 - d / D, 0, None))
    return HOTA().eval_sequence(data)


FIELDS = ("HOTA", "DetA", "AssA", "DetRe", "DetPr", "AssRe", "AssPr", "LocA", "HOTA_TP",
          "HOTA_FN", "HOTA_FP")


@pytest.mark.parametrize("seed", SEEDS)
def test_hota_equals_trackeval(seed: int) -> None:
    """Every HOTA array (19 alphas) of trackfw's sparse computation equals TrackEval's,
    per sequence and pooled with TrackEval's combine_sequences."""
    pytest.importorskip("trackeval")
    from trackeval.metrics import HOTA

    from trackfw.evaluation.mot import hota_sequence

    scenes = [make_scene(seed), make_scene(seed + 100, n_obj=3, n_false=6)]
    ref = [_trackeval_direct(s) for s in scenes]
    for scene, r in zip(scenes, ref, strict=True):
        ours = hota_sequence(scene, D)
        for k in FIELDS:
            np.testing.assert_allclose(ours[k], r[k], atol=1e-9, err_msg=k)
    pooled_ref = HOTA().combine_sequences({"a": ref[0], "b": ref[1]})
    pooled = hota({"a": scenes[0], "b": scenes[1]}, D)[OVERALL]
    assert pooled["hota"] == pytest.approx(float(np.mean(pooled_ref["HOTA"])), abs=1e-9)
    assert pooled["assa"] == pytest.approx(float(np.mean(pooled_ref["AssA"])), abs=1e-9)
    assert pooled["loca"] == pytest.approx(float(np.mean(pooled_ref["LocA"])), abs=1e-9)
    assert 0 < pooled["hota"] < 1


def test_hota_many_short_tracks_equals_trackeval() -> None:
    """A tracker restarting its track every frame or two (the paper's list update on a
    busy road): the sparse accumulators give TrackEval's values."""
    pytest.importorskip("trackeval")
    from trackfw.evaluation.mot import hota_sequence

    s = make_scene(9, F=80, n_obj=8, n_false=5)
    new_ids = s.hyp_id * 1000 + s.hyp_frame // 2       # every track restarts every 2 frames
    short = MotScene.from_arrays(s.frame_t, s.gt_frame, s.gt_id, s.gt_xy, s.hyp_frame,
                                 new_ids, s.hyp_xy)
    ours, ref = hota_sequence(short, D), _trackeval_direct(short)
    for k in FIELDS:
        np.testing.assert_allclose(ours[k], ref[k], atol=1e-9, err_msg=k)


def test_hota_hand_cases() -> None:
    pytest.importorskip("trackeval")
    F = 20
    perfect = MotScene.from_arrays(np.arange(F, dtype=float), range(F), [0] * F,
                                   [[5.0, 1.0]] * F, range(F), [7] * F, [[5.0, 1.0]] * F)
    r = hota({"r": perfect}, D)["r"]
    assert (r["hota"], r["deta"], r["assa"], r["loca"]) == pytest.approx((1, 1, 1, 1))
    # two tracks, each on the object half of the time: DetA 1, AssA 1/2
    halves = MotScene.from_arrays(np.arange(F, dtype=float), range(F), [0] * F,
                                  [[5.0, 1.0]] * F, range(F), [1] * 10 + [2] * 10,
                                  [[5.0, 1.0]] * F)
    r = hota({"r": halves}, D)["r"]
    assert r["deta"] == pytest.approx(1.0)
    assert r["assa"] == pytest.approx(0.5)
    assert r["hota"] == pytest.approx(np.sqrt(0.5))
    # a constant offset of 1 m = half the matching distance: matched for alpha <= 0.5
    off = MotScene.from_arrays(np.arange(F, dtype=float), range(F), [0] * F,
                               [[5.0, 1.0]] * F, range(F), [7] * F, [[6.0, 1.0]] * F)
    r = hota({"r": off}, D)["r"]
    assert r["deta"] == pytest.approx(10 / 19)        # alphas 0.05 .. 0.50 of 19


# --------------------------------------------------------------------------------------
# GOSPA: brute force (always) and Stone Soup (with the bench extra)


def _gospa_brute(X: np.ndarray, Y: np.ndarray, c: float, p: float) -> tuple[float, ...]:
    """Minimum over every partial assignment, by enumeration."""
    best = (np.inf, 0.0, 0, 0)
    G, H = len(X), len(Y)
    for k in range(min(G, H) + 1):
        for rows in itertools.combinations(range(G), k):
            for cols in itertools.permutations(range(H), k):
                d = np.array([np.linalg.norm(X[i] - Y[j]) for i, j in zip(rows, cols,
                                                                          strict=True)])
                if np.any(d >= c):
                    continue
                loc = float(np.sum(d ** p))
                total = loc + c ** p / 2 * (G + H - 2 * k)
                if total < best[0] - 1e-12:
                    best = (total, loc, G - k, H - k)
    total, loc, nm, nf = best
    return total ** (1 / p), loc, c ** p / 2 * nm, c ** p / 2 * nf


def _random_sets(rng: np.random.Generator, max_n: int = 5) -> tuple[np.ndarray, np.ndarray]:
    G, H = (int(v) for v in rng.integers(0, max_n + 1, 2))
    X = rng.uniform(0, 6, (G, 2))
    Y = np.concatenate([X[: min(G, H)] + rng.normal(0, 1.0, (min(G, H), 2)),
                        rng.uniform(0, 6, (H - min(G, H), 2))])
    return X, rng.permutation(Y)


@pytest.mark.parametrize("p", [1.0, 2.0])
def test_gospa_equals_brute_force(p: float) -> None:
    rng = np.random.default_rng(5)
    for _ in range(150):
        X, Y = _random_sets(rng)
        c = float(rng.uniform(0.5, 3.0))
        ours = gospa_frame(X, Y, c, p)[:4]
        assert ours == pytest.approx(_gospa_brute(X, Y, c, p), abs=1e-9)


def test_gospa_equals_stone_soup() -> None:
    pytest.importorskip("stonesoup")
    from datetime import datetime

    from stonesoup.measures import Euclidean
    from stonesoup.metricgenerator.ospametric import GOSPAMetric
    from stonesoup.types.state import State

    now = datetime(2026, 1, 1)
    rng = np.random.default_rng(6)
    for _ in range(150):
        X, Y = _random_sets(rng, 8)
        c = float(rng.uniform(0.5, 3.0))
        metric = GOSPAMetric(p=2, c=c, measure=Euclidean(mapping=(0, 1)))
        truth = [State(x.reshape(2, 1), timestamp=now) for x in X]
        est = [State(y.reshape(2, 1), timestamp=now) for y in Y]
        if not truth and not est:
            continue
        ref = metric.compute_gospa_metric(est, truth)[0].value
        ours = gospa_frame(X, Y, c, 2.0)
        for k, v in zip(("distance", "localisation", "missed", "false"), ours[:4],
                        strict=True):
            assert v == pytest.approx(float(ref[k]), abs=1e-9), k


def test_gospa_frames_of_a_scene() -> None:
    scene = make_scene(3)
    f = gospa_frames(scene, 2.0)
    assert f.distance.shape == (scene.n_frames,)
    k = 12
    g, h = scene.gt_frame == k, scene.hyp_frame == k
    assert f.distance[k] == pytest.approx(gospa_frame(scene.gt_xy[g], scene.hyp_xy[h], 2.0)[0])
    np.testing.assert_allclose(f.distance ** 2, f.loc + f.missed + f.false, atol=1e-9)


# --------------------------------------------------------------------------------------
# counting rules


def test_scored_scene_drops_tracks_on_ignored_objects() -> None:
    # frame 0: scored object 0 at (0, 0), ignored object 1 at (10, 0);
    # tracks: 5 on object 0, 6 on object 1 (dropped), 7 far from both (kept: false)
    s = MotScene.from_arrays([0.0], [0, 0], [0, 1], [[0, 0], [10, 0]], [0, 0, 0], [5, 6, 7],
                             [[0.2, 0], [10.3, 0], [30, 0]], gt_scored=[True, False])
    r = scored_scene(s, D)
    assert r.gt_id.tolist() == [0]
    assert r.hyp_id.tolist() == [5, 7]


def test_coverage_and_gaps() -> None:
    front = SensorInfo(kind="radar", rate_hz=10, fov_deg=(-30, 30), max_range_m=50)
    rear = SensorInfo(kind="lidar", rate_hz=10, fov_deg=(150, 210), max_range_m=20)
    xy = np.array([[10, 0], [10, 10], [60, 0], [-10, 1], [-10, -1], [-30, 0]], dtype=float)
    assert in_coverage(xy, [front]).tolist() == [True, False, False, False, False, False]
    assert in_coverage(xy, [front, rear]).tolist() == [True, False, False, True, True, False]
    rtk_t = np.array([0.0, 0.1, 0.2, 2.0, 2.1])
    t = np.array([-0.1, 0.0, 0.15, 1.0, 2.0, 2.05, 2.2])
    assert rtk_gap_ok(rtk_t, t, 0.5).tolist() == [False, True, True, False, True, True, False]


def test_mot_metrics_table_and_format() -> None:
    pytest.importorskip("motmetrics")
    pytest.importorskip("trackeval")
    table, frames = mot_metrics({"a": make_scene(1), "b": make_scene(2)}, MotConfig())
    assert list(table.columns) == ["run", "metric", "value"]
    assert set(table["run"]) == {"a", "b", OVERALL}
    wide = table.pivot(index="run", columns="metric", values="value")
    for m in ("mota", "idf1", "hota", "deta", "assa", "gospa", "gospa_loc", "idsw_per_min"):
        assert np.isfinite(wide.loc[OVERALL, m]), m
    assert wide.loc[OVERALL, "n_frames"] == 120
    assert wide.loc["a", "idsw_per_min"] == pytest.approx(
        wide.loc["a", "idsw"] / (frames["a"].t[-1] - frames["a"].t[0]) * 60)
    text = format_mot_table(table.assign(source="fusion"))
    assert "idf1" in text and "fusion" in text
    with pytest.raises(ValueError, match="all"):
        mot_metrics({OVERALL: make_scene(1)})


def test_empty_source_scores_zero() -> None:
    pytest.importorskip("motmetrics")
    pytest.importorskip("trackeval")
    s = make_scene(4)
    none = MotScene.from_arrays(s.frame_t, s.gt_frame, s.gt_id, s.gt_xy, [], [],
                                np.zeros((0, 2)))
    table, _ = mot_metrics({"r": none})
    v = table[table["run"] == OVERALL].set_index("metric")["value"]
    assert v["fn"] == s.gt_id.size and v["fp"] == 0 and v["hota"] == 0
    assert v["gospa"] == pytest.approx(np.mean(np.sqrt(2.0 * np.bincount(
        s.gt_frame, minlength=s.n_frames))))
    assert isinstance(table, pd.DataFrame)


def test_scene_validation() -> None:
    with pytest.raises(ValueError, match="frame index"):
        MotScene.from_arrays([0.0], [1], [0], [[0, 0]], [], [], np.zeros((0, 2)))
    with pytest.raises(ValueError, match="repeats an id"):
        MotScene.from_arrays([0.0], [0, 0], [3, 3], [[0, 0], [1, 1]], [], [], np.zeros((0, 2)))


@pytest.mark.parametrize("seed", SEEDS)
def test_clear_mot_agrees_with_trackeval(seed: int) -> None:
    """An independent implementation: TrackEval's CLEAR and Identity on the same pairs
    (similarity 1 - d / D, matched at similarity >= 0 i.e. d <= D) give the same MOTA,
    switches, false positives, misses and IDF1 (MT/ML and fragmentations are defined
    slightly differently by the two libraries; trackfw reports motmetrics')."""
    pytest.importorskip("motmetrics")
    pytest.importorskip("trackeval")
    from trackeval.metrics import CLEAR, Identity

    from trackfw.evaluation.mot import trackeval_data

    scene = make_scene(seed)
    ours = clear_mot({"r": scene}, D)["r"]
    data = trackeval_data(scene, D)
    conf = {"THRESHOLD": 1e-12, "PRINT_CONFIG": False}
    c = CLEAR(conf).eval_sequence(data)
    i = Identity(conf).eval_sequence(data)
    assert ours["mota"] == pytest.approx(c["MOTA"], abs=1e-9)
    assert (ours["idsw"], ours["fp"], ours["fn"]) == (c["IDSW"], c["CLR_FP"], c["CLR_FN"])
    assert ours["idf1"] == pytest.approx(i["IDF1"], abs=1e-9)
    assert ours["idp"] == pytest.approx(i["IDP"], abs=1e-9)
    assert ours["idr"] == pytest.approx(i["IDR"], abs=1e-9)


def test_scene_from_recording_counting_rules() -> None:
    """A second, static object (id 1) beside the road with a 0.5 s hole in its RTK
    track: scored only inside the chosen sensors' coverage, outside the hole, and never
    with moving_only."""
    import dataclasses

    from recording_factory import make_recording

    from trackfw.evaluation.mot import scene_from_recording

    rec = make_recording(duration_s=2.0)
    t_rtk = rec.ego_rtk["t"].to_numpy()
    t0 = t_rtk[0]
    keep = (t_rtk < t0 + 1.0) | (t_rtk > t0 + 1.5)
    static = pd.DataFrame({"t": t_rtk[keep], "target_id": 1, "east": 15.0, "north": 4.0,
                           "v_east": 0.0, "v_north": 0.0, "heading": 0.0})
    rec = dataclasses.replace(rec, target_rtk=pd.concat([rec.target_rtk, static],
                                                        ignore_index=True))
    t = t0 + np.arange(0, 2.0, 0.05)
    empty = (np.zeros(0, np.int64), np.zeros(0, np.int64), np.zeros((0, 2)))
    cfg = MotConfig(max_gt_gap_s=0.3)
    radar = scene_from_recording(rec, t, *empty, sensors=["radar"], config=cfg)
    lidar = scene_from_recording(rec, t, *empty, sensors=["lidar"], config=cfg)
    moving = scene_from_recording(rec, t, *empty, sensors=["lidar"],
                                  config=cfg.model_copy(update={"moving_only": True}))
    for s in (radar, lidar, moving):
        assert s.gt_scored[s.gt_id == 0].all()           # the target: always scored
    x_static = 15.0 - 20.0 * (t - t0)                    # ego at 20 m/s from the origin
    in_fov = np.degrees(np.arctan2(4.0, x_static)) <= 28.0
    in_rtk = (t - t0 < 0.995) | (t - t0 > 1.505)      # kept samples: <= 0.99 s, >= 1.51 s
    assert radar.gt_scored[radar.gt_id == 1].tolist() == (in_fov & in_rtk).tolist()
    assert lidar.gt_scored[lidar.gt_id == 1].tolist() == in_rtk.tolist()
    assert not moving.gt_scored[moving.gt_id == 1].any()
    # the hole is interpolated for the ignore rule: a row at every frame
    assert (lidar.gt_id == 1).sum() == t.size


def test_reentry_switches_are_those_after_the_object_left_coverage() -> None:
    """One object, three tracks: track 1 until t = 1 s; the object is then unscored
    (outside coverage) for 2 s and comes back on track 2 (a re-entry); at t = 4 s track 3
    takes over while the object stays in view (an in-view switch)."""
    pytest.importorskip("motmetrics")
    t = np.arange(0, 6.0, 0.1)
    F = len(t)
    frames = np.arange(F)
    scored = (t < 1.0) | (t >= 3.0)
    hyp_id = np.where(t < 1.0, 1, np.where(t < 4.0, 2, 3))
    keep = scored
    scene = MotScene.from_arrays(t, frames, np.zeros(F, np.int64), np.zeros((F, 2)), frames[keep],
                                 hyp_id[keep], np.full((keep.sum(), 2), 0.1), gt_scored=scored)
    for reentry_s, expected in ((1.0, 1), (2.5, 0)):
        table, _ = mot_metrics({"a": scene}, MotConfig(reentry_s=reentry_s))
        v = table.set_index("metric")["value"][table.set_index("metric")["run"] == "a"]
        assert v["idsw"] == 2
        assert v["idsw_reentry"] == expected and v["idsw_in_view"] == 2 - expected
        assert v["idsw_in_view_per_min"] == pytest.approx((2 - expected) / (t[-1] / 60))
