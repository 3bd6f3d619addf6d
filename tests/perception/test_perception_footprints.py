"""The footprint network: its raster in the camera's view frame, the heading encoding, saving and
loading, a tiny training from the command line, and the segmenter asking it about irregular
footprints only."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from hiviscont.perception.footprint_net import (FEATURES, FootprintContext, FootprintNetConfig, FootprintQuery,
                                                LearnedFootprints, build_network, context_reach_m, decode,
                                                footprint_features, view_frame)


def _query(angle: float, yaw: float = 0.3) -> FootprintQuery:
    # an L of points 2 m from a camera seen along `angle`, the points turned with it
    rng = np.random.default_rng(0)
    local = np.concatenate([rng.uniform([-0.03, -0.005], [0.03, 0.005], (400, 2)),
                            rng.uniform([0.02, 0.005], [0.03, 0.02], (100, 2))])
    c, s = math.cos(angle), math.sin(angle)
    rotation = np.array([[c, -s], [s, c]])
    centre = np.array([0.5, 0.1])
    heights = np.where(local[:, 1] > 0.005, 0.02, 0.01)
    return FootprintQuery(local @ rotation.T + centre, heights, centre, yaw, centre - 2.0 * rotation[:, 0], 0.5)


def test_the_raster_is_the_same_whichever_way_the_camera_looks():
    config = FootprintNetConfig()
    first, scalars = footprint_features(_query(0.0), config)
    turned, turned_scalars = footprint_features(_query(1.1), config)
    assert first.shape == (len(config.features), config.cells, config.cells)
    # the same cells within rounding at cell edges
    assert np.abs(first[0] - turned[0]).sum() <= 0.05 * first[0].sum()
    assert first[1].max() == pytest.approx(2.0, abs=1e-5)  # 20 mm in centimetres
    np.testing.assert_allclose(scalars, turned_scalars, atol=1e-6)
    assert scalars[0] == pytest.approx(math.sin(math.atan2(0.5, 2.0)), abs=1e-6)


def test_the_context_channels_show_the_table_and_raised_points_in_the_view_frame():
    from dataclasses import replace

    config = FootprintNetConfig(context=True)
    assert config.features == FEATURES and FootprintNetConfig().features == FEATURES[:3]
    for angle in (0.0, 1.1, -2.5):
        query = _query(angle)
        rotation = view_frame(query)
        # table seen 3 cm towards the camera, a neighbour 20 mm high 3 cm beyond the object
        table_ab = query.centre_ab + rotation @ np.array([-0.03, 0.0]) + np.random.default_rng(1).uniform(-0.004, 0.004, (50, 2))
        raised_ab = query.centre_ab + rotation @ np.array([0.03, 0.0]) + np.random.default_rng(2).uniform(-0.004, 0.004, (50, 2))
        context = FootprintContext.from_points(table_ab, raised_ab, np.full(50, 0.02), query.centre_ab - 0.1,
                                               query.centre_ab + 0.1, config.cell_m)
        raster, _ = footprint_features(replace(query, context=context), config)
        rows, cols = np.nonzero(raster[FEATURES.index("table_seen")])
        # columns run along the view: the table is on the camera's side, the neighbour beyond
        assert cols.mean() == pytest.approx(config.cells / 2 - 10, abs=1.0) and rows.mean() == pytest.approx(config.cells / 2, abs=1.0)
        rows, cols = np.nonzero(raster[FEATURES.index("raised_top")])
        assert cols.mean() == pytest.approx(config.cells / 2 + 10, abs=1.0)
        assert raster[FEATURES.index("raised_top")].max() == pytest.approx(2.0)
    # no context: nothing seen around the object
    bare, _ = footprint_features(_query(0.0), config)
    assert not bare[3:].any()
    # points outside the grid and cells outside it read 0
    context = FootprintContext.from_points(np.array([[5.0, 5.0]]), np.zeros((0, 2)), np.zeros(0), np.zeros(2),
                                           np.full(2, 0.01), 0.003)
    assert context.table_seen.sum() == 0
    assert context.sample(np.array([[-1.0, 0.0], [0.001, 0.001]]))[0].tolist() == [0.0, 0.0]
    assert context_reach_m(config) > 0.5 * config.cells * config.cell_m


def test_decoding_turns_view_frame_outputs_into_a_centre_a_heading_and_a_top():
    from dataclasses import replace

    config = FootprintNetConfig()
    for angle in (0.0, 0.7, -2.0):
        query = replace(_query(angle), top_m=0.03)
        rotation = view_frame(query)
        truth_yaw = 0.4
        relative = 2.0 * (truth_yaw - angle)
        (centre, yaw, top), = decode(np.array([[1.0, -0.5, math.cos(relative), math.sin(relative), 0.4]]), [query], config)
        np.testing.assert_allclose(centre, query.centre_ab + rotation @ [0.01, -0.005], atol=1e-9)
        assert abs((yaw - truth_yaw + math.pi / 2) % math.pi - math.pi / 2) < 1e-9
        assert top == pytest.approx(0.034)
    # offsets and top corrections are clipped, and a top stays on the table
    (centre, _, top), = decode(np.array([[100.0, 0.0, 1.0, 0.0, -100.0]]), [_query(0.0)], config)
    assert np.linalg.norm(centre - _query(0.0).centre_ab) == pytest.approx(config.max_offset_m)
    assert top == 0.0
    (_, _, top), = decode(np.array([[0.0, 0.0, 1.0, 0.0, 100.0]]), [replace(_query(0.0), top_m=0.01)], config)
    assert top == pytest.approx(0.01 + config.max_top_offset_m)


@pytest.mark.parametrize("context", [False, True])
def test_a_saved_model_loads_with_the_same_outputs_and_bad_ones_are_refused(tmp_path, context):
    import torch

    torch.manual_seed(0)
    config = FootprintNetConfig(channels=4, hidden=8, context=context)
    footprints = LearnedFootprints(network=build_network(config).eval(), config=config)
    assert (footprints.context_cell_m is not None) == context
    queries = [_query(0.2), _query(-1.0)]
    footprints.save(tmp_path / "model", {"note": "test"})
    loaded = LearnedFootprints.load(tmp_path / "model")
    assert loaded.config == config
    for (a, ya, ta), (b, yb, tb) in zip(loaded.refine(queries), footprints.refine(queries)):
        np.testing.assert_allclose(a, b, atol=1e-7)
        assert ya == pytest.approx(yb, abs=1e-6) and ta == pytest.approx(tb, abs=1e-7)
    assert footprints.refine([]) == []
    with pytest.raises(FileNotFoundError):
        LearnedFootprints.load(tmp_path / "nothing")
    meta = json.loads((tmp_path / "model" / "config.json").read_text())
    meta["features"] = ["occupied"]
    (tmp_path / "model" / "config.json").write_text(json.dumps(meta))
    with pytest.raises(ValueError, match="features"):
        LearnedFootprints.load(tmp_path / "model")


class _Shift:
    """A refiner that moves every footprint 1 cm along the table's first axis and turns it."""

    def __init__(self) -> None:
        self.asked = 0

    def refine(self, queries):
        self.asked += len(queries)
        return [(np.asarray(q.centre_ab) + [0.01, 0.0], 0.5) for q in queries]


def test_the_segmenter_asks_the_refiner_about_irregular_footprints_only():
    from perception_synthetic import Box, intrinsics, render, task_camera_pose

    from hiviscont.perception.segmenter import TableSegmenter

    cam, pose = intrinsics(), task_camera_pose()
    block = Box((0.42, 0.16), (0.06, 0.03, 0.03), 0.2, (200, 30, 30))
    # an L of two boxes of one colour touching: no rectangle fits it
    bar = Box((0.47, 0.26), (0.06, 0.012, 0.02), 0.0, (30, 40, 200))
    foot = Box((0.494, 0.28), (0.012, 0.03, 0.02), 0.0, (30, 40, 200))
    rgb, depth, _ = render([block, bar, foot], pose, cam)
    plain = TableSegmenter().segment(rgb, depth, cam, pose)
    shift = _Shift()
    refined = TableSegmenter(footprints=shift).segment(rgb, depth, cam, pose)
    assert len(plain) == len(refined) == 2 and shift.asked == 1
    by_x = sorted(zip(plain, refined), key=lambda pair: pair[0].centroid_base[0])
    (block_plain, block_refined), (l_plain, l_refined) = by_x
    np.testing.assert_allclose(block_refined.centroid_base, block_plain.centroid_base)
    assert block_refined.footprint == block_plain.footprint
    assert np.linalg.norm(l_refined.centroid_base[:2] - l_plain.centroid_base[:2]) == pytest.approx(0.01, abs=1e-4)
    assert l_refined.footprint.yaw == pytest.approx(0.5)
    assert l_refined.footprint.length == l_plain.footprint.length


class _ContextRecorder(_Shift):
    """A refiner that asks for the view around each object and keeps the queries."""

    context_cell_m = 0.003
    context_reach_m = 0.07

    def __init__(self) -> None:
        super().__init__()
        self.queries = []

    def refine(self, queries):
        self.queries.extend(queries)
        return super().refine(queries)


def test_the_segmenter_gives_a_refiner_that_asks_for_it_the_table_and_raised_points_around():
    from perception_synthetic import Box, intrinsics, render, task_camera_pose

    from hiviscont.perception.segmenter import TableSegmenter

    cam, pose = intrinsics(), task_camera_pose()
    block = Box((0.47, 0.20), (0.04, 0.03, 0.03), 0.0, (200, 30, 30))
    bar = Box((0.47, 0.26), (0.06, 0.012, 0.02), 0.0, (30, 40, 200))
    foot = Box((0.494, 0.28), (0.012, 0.03, 0.02), 0.0, (30, 40, 200))
    rgb, depth, _ = render([block, bar, foot], pose, cam)
    recorder = _ContextRecorder()
    segmenter = TableSegmenter(footprints=recorder)
    detections = segmenter.segment(rgb, depth, cam, pose)
    assert len(detections) == 2 and len(recorder.queries) == 1
    context = recorder.queries[0].context
    assert context is not None and context.cell_m == 0.003
    origin, e1, e2 = segmenter.last_table.in_plane_axes()

    def at(x, y):
        p = np.array([x, y, 0.0]) - origin
        return context.sample(np.array([p @ e1, p @ e2]))

    table_seen, raised = at(0.52, 0.32)      # bare table beside the L
    assert table_seen == 1.0 and raised == 0.0
    table_seen, raised = at(0.47, 0.20)      # the block's top, 30 mm high
    assert table_seen == 0.0 and raised == pytest.approx(0.03, abs=0.003)
    # a refiner without the attributes gets no context
    plain = _Shift()
    TableSegmenter(footprints=plain).segment(rgb, depth, cam, pose)
    assert plain.asked == 1


def test_train_footprints_command_trains_and_saves_a_loadable_model(tmp_path):
    from hiviscont.cli import main

    out = tmp_path / "footprints"
    assert main(["train-footprints", "--tiny", "--out", str(out), "--threads", "1"]) == 0
    meta = json.loads((out / "config.json").read_text())
    metrics = meta["training"]["metrics"]
    assert metrics["validation"]["objects"] > 0
    assert set(metrics["validation"]["centre_error_mm"]) == {"visible", "refined"}
    assert (out / "training_loss.png").stat().st_size > 0
    LearnedFootprints.load(out)


def test_rendering_in_two_processes_gives_the_examples_of_one():
    from dataclasses import replace

    from hiviscont.perception.footprint_training import FootprintTrainingConfig, render_examples

    config = replace(FootprintTrainingConfig.tiny(), seed=5, scenes_per_process=1)
    alone = render_examples(config, 2, 0)
    shared = render_examples(replace(config, workers=2), 2, 0)
    assert len(alone) == len(shared) > 0
    for a, b in zip(alone, shared):
        np.testing.assert_allclose(a.raster, b.raster, atol=1e-6)
        np.testing.assert_allclose(a.target, b.target, atol=1e-6)


def test_shipped_model_places_figurines_seen_by_the_oblique_camera_closer_to_their_centre():
    """Four figurines with tails, horns or fins, apart, seen by the oblique pick camera through
    the sensor model: the refined centres are nearer the simulator's box centres than the visible
    rectangles' centres, and the refined headings stay within 5 degrees (lone figurines' visible
    headings are good already; the network mends the bad ones, seen at the p95)."""
    from hiviscont.perception.bench import yaw_error_deg
    from hiviscont.perception.footprint_net import shipped_model_dir
    from hiviscont.perception.seams import LearnedSeams
    from hiviscont.perception.seams import shipped_model_dir as seam_model_dir
    from hiviscont.perception.segmenter import TableSegmenter
    from hiviscont.robot.sensor_model import SensorModel, SimulatedCamera
    from hiviscont.robot.simulation import Simulation, SpawnRequest

    placed = [("leopard", (0.40, -0.30), 0.4), ("rhino", (0.52, -0.30), 1.3),
              ("shark", (0.40, -0.18), -0.6), ("lion", (0.52, -0.18), 2.2)]
    sim = Simulation()
    try:
        sim.spawn([SpawnRequest("", kind, (x, y, 0.0), yaw) for kind, (x, y), yaw in placed])
        truth = {p.name: (np.asarray(sim.object_box_centre(p.name))[:2], p.yaw) for p in sim.ground_truth()}
        rgb, depth = sim.render_rgbd("pick_camera")
        intrinsics, pose = sim.camera_intrinsics("pick_camera"), sim.camera_pose("pick_camera")
    finally:
        sim.close()
    rgb, depth = SimulatedCamera.for_scene(SensorModel(), intrinsics, [6, 1]).measure(rgb, depth)
    seams = LearnedSeams.load(seam_model_dir())
    visible = TableSegmenter(seams=seams).segment(rgb, depth, intrinsics, pose)
    refined = TableSegmenter(seams=seams, footprints=LearnedFootprints.load(shipped_model_dir())).segment(
        rgb, depth, intrinsics, pose)
    assert len(visible) == len(refined) == 4
    centre_errors, heading_errors = {"visible": [], "refined": []}, {"visible": [], "refined": []}
    for centre, yaw in truth.values():
        for key, detections in (("visible", visible), ("refined", refined)):
            found = min(detections, key=lambda d: math.dist(d.centroid_base[:2], centre))
            centre_errors[key].append(math.dist(found.centroid_base[:2], centre))
            heading_errors[key].append(yaw_error_deg(found.footprint.yaw, yaw))
    assert np.mean(centre_errors["refined"]) < np.mean(centre_errors["visible"]), centre_errors
    assert max(heading_errors["refined"]) < 5.0, heading_errors
