"""The piece grouper: the graph of neighbouring pieces and its features, joining and splitting,
training targets, saving and loading, a tiny training from the command line, and the shipped
model keeping touching objects apart and one object's pieces together in noisy views."""

from __future__ import annotations

import json
import math

import cv2
import numpy as np
import pytest

from hiviscont.perception.piece_grouping import (FEATURES, LearnedPieceGrouper, PieceGrouperConfig, PieceView,
                                                 build_network, contract_groups, join_groups, piece_graph,
                                                 shipped_model_dir, split_by_groups)


def _view(cut_col: int = 14) -> PieceView:
    """Pieces 1 and 2 of one block cut apart by a seam column, piece 3 a block further off."""
    h, w = 40, 60
    image = np.zeros((h, w), np.int32)
    image[10:21, 5:cut_col] = 1
    image[10:21, cut_col + 1:26] = 2
    image[10:21, 40:51] = 3
    boundaries = np.zeros((h, w), bool)
    boundaries[10:21, cut_col] = True
    seeds = (image > 0) | boundaries
    seed_index = np.flatnonzero(seeds)
    rows, cols = np.divmod(seed_index, w)
    grid_ij = np.stack([cols // 2 + 3, rows // 2 + 3], axis=1)
    grid_shape = (h // 2 + 6, w // 2 + 6)
    occupancy = np.zeros(grid_shape, np.uint8)
    occupancy[grid_ij[:, 1], grid_ij[:, 0]] = 1
    _, grid_labels = cv2.connectedComponents(cv2.dilate(occupancy, np.ones((3, 3), np.uint8)), connectivity=8)
    rgb = np.full((h, w, 3), 90, np.uint8)
    rgb[image > 0] = (200, 120, 40)
    heights = np.where(seeds.reshape(-1)[seed_index], 0.02, np.nan).astype(np.float32)
    depth = np.full((h, w), 0.6, np.float32)
    return PieceView(image.reshape(-1)[seed_index], seed_index, (h, w), grid_ij, grid_shape, grid_labels,
                     0.002, heights, rgb, depth, boundaries)


def test_graph_pairs_pieces_that_meet_across_a_seam_and_not_pieces_apart():
    view = _view()
    graph = piece_graph(view, contact_px=3)
    assert graph.pairs.tolist() == [[2, 1]]  # the piece with more cells first
    assert graph.features.shape == (1, len(FEATURES)) and np.isfinite(graph.features).all()
    f = dict(zip(FEATURES, graph.features[0]))
    assert f["log_contacts"] == pytest.approx(math.log1p(11))  # one contact per row across the seam
    assert f["seam_contacts"] == pytest.approx(1.0)
    assert f["chroma_step_r"] == pytest.approx(0.0) and f["contact_depth_step_cm"] == pytest.approx(0.0)
    assert f["top_a_cm"] == pytest.approx(2.0)
    assert f["grid_gap_cells"] == 1.0 and f["shared_cells"] == 0.0
    assert f["joined_major_cm"] > f["major_a_cm"]


def test_graph_needs_pieces_to_meet_within_contact_px():
    view = _view()
    image = np.zeros(view.image_shape[0] * view.image_shape[1], np.int32)
    image[view.seed_index] = view.pieces
    # three columns of cut seeds between the pieces, an empty grid column: apart at contact_px 3
    # and reach_cells 1, neighbours at contact_px 4 or reach_cells 2
    image = image.reshape(view.image_shape)
    image[10:21, 15:17] = 0
    view.pieces = image.reshape(-1)[view.seed_index]
    assert len(piece_graph(view, contact_px=3, reach_cells=1).pairs) == 0
    graph = piece_graph(view, contact_px=4, reach_cells=1)
    assert sorted(graph.pairs[0].tolist()) == [1, 2]
    f = dict(zip(FEATURES, graph.features[0]))
    assert f["adjacent_cells"] == 0.0 and f["grid_gap_cells"] == 2.0  # beyond reach: reach + 1
    graph = piece_graph(view, contact_px=3, reach_cells=2)
    f = dict(zip(FEATURES, graph.features[0]))
    assert f["log_contacts"] == 0.0 and f["grid_gap_cells"] == 2.0


def test_joined_pieces_stay_one_object_and_separate_groups_split_the_component():
    view = _view()
    graph = piece_graph(view)
    count = int(view.grid_labels.max()) + 1
    assert count == 3  # background, the cut block, the far block
    groups = join_groups(4, graph.pairs, np.array([True]))
    assert groups[1] == groups[2] != groups[3]
    kept_count, kept = split_by_groups(view.grid_labels, count, graph.cells, graph.cell_piece, groups)
    assert kept_count == count and np.array_equal(kept, view.grid_labels)
    apart = join_groups(4, graph.pairs, np.array([False]))
    split_count, split = split_by_groups(view.grid_labels, count, graph.cells, graph.cell_piece, apart)
    assert split_count == count + 1
    cells = lambda piece: split[view.grid_ij[view.pieces == piece, 1], view.grid_ij[view.pieces == piece, 0]]
    assert len(np.unique(cells(1))) == 1 and len(np.unique(cells(2))) == 1
    assert cells(1)[0] != cells(2)[0]


def test_contraction_weighs_all_pairs_between_groups_not_the_most_confident_one():
    pairs = np.array([[1, 2], [2, 3], [1, 3], [3, 4]])
    # 3-4 and 1-2 join; {1, 2} and {3, 4} then meet with 2.0 - 4.0 < 0 and stay apart
    groups = contract_groups(5, pairs, np.array([3.0, 2.0, -4.0, 5.0]))
    assert groups[1] == groups[2] and groups[3] == groups[4] and groups[1] != groups[3]
    # a threshold on each pair alone chains all four
    chained = join_groups(5, pairs, np.array([3.0, 2.0, -4.0, 5.0]) > 0)
    assert len(set(chained[1:].tolist())) == 1
    # with more evidence for than against, they join
    assert len(set(contract_groups(5, pairs, np.array([3.0, 6.0, -2.0, 5.0]))[1:].tolist())) == 1
    assert contract_groups(3, np.zeros((0, 2), np.int64), np.zeros(0)).tolist() == [0, 1, 2]


def test_pair_targets_count_pure_pieces_only():
    from hiviscont.perception.piece_grouping import PieceGraph
    from hiviscont.perception.piece_grouping_training import pair_targets

    instances = np.zeros((4, 6), np.int32)
    instances[:, :3] = 1
    instances[:, 3:] = 2
    seed_index = np.arange(24)
    pieces = np.zeros(24, np.int64)
    grid = pieces.reshape(4, 6)
    grid[:2, :3], grid[2:, :3], grid[:, 3:] = 1, 2, 3
    grid[0, 3:] = 4                   # piece 4: three pixels of object 2 ...
    grid[0, 2] = 4                    # ... and one of object 1: 0.75 pure
    graph = PieceGraph(np.array([[1, 2], [2, 3], [3, 4]]), np.zeros((3, len(FEATURES)), np.float32),
                       pieces, seed_index, np.zeros(0, np.int64), np.zeros(0, np.int64))
    counted, same = pair_targets(graph, instances, min_purity=0.8)
    assert counted.tolist() == [True, True, False]
    assert same[:2].tolist() == [True, False]


def test_a_saved_model_loads_with_the_same_outputs_and_bad_ones_are_refused(tmp_path):
    import torch

    torch.manual_seed(0)
    config = PieceGrouperConfig(hidden=8, threshold=0.4)
    grouper = LearnedPieceGrouper(network=build_network(config).eval(), config=config)
    features = np.random.default_rng(0).normal(size=(5, len(FEATURES))).astype(np.float32)
    grouper.save(tmp_path / "model", {"note": "test"})
    loaded = LearnedPieceGrouper.load(tmp_path / "model")
    assert loaded.config == config
    np.testing.assert_allclose(loaded.probabilities(features), grouper.probabilities(features), atol=1e-6)
    assert loaded.probabilities(np.zeros((0, len(FEATURES)), np.float32)).shape == (0,)
    with pytest.raises(FileNotFoundError):
        LearnedPieceGrouper.load(tmp_path / "nothing")
    meta = json.loads((tmp_path / "model" / "config.json").read_text())
    meta["features"] = ["log_cells_a"]
    (tmp_path / "model" / "config.json").write_text(json.dumps(meta))
    with pytest.raises(ValueError, match="features"):
        LearnedPieceGrouper.load(tmp_path / "model")


def test_train_grouper_command_trains_and_saves_a_loadable_model(tmp_path):
    from hiviscont.cli import main

    out = tmp_path / "grouper"
    assert main(["train-grouper", "--tiny", "--out", str(out), "--threads", "1"]) == 0
    metrics = json.loads((out / "config.json").read_text())["training"]["metrics"]
    assert metrics["training"]["pairs"] > 0 and metrics["training"]["one_object"] > 0
    assert (out / "training_loss.png").stat().st_size > 0
    LearnedPieceGrouper.load(out)


def test_fitting_the_same_pairs_twice_gives_the_same_model(tmp_path):
    """fit() seeds and threads torch itself: pairs rendered once and fitted later give the model
    that train() would."""
    from dataclasses import replace

    import torch
    from safetensors.numpy import load_file

    from hiviscont.perception.piece_grouping_training import GrouperTrainingConfig, fit

    rng = np.random.default_rng(3)
    features = rng.normal(size=(400, len(FEATURES))).astype(np.float32)
    same = features[:, 0] + 0.3 * rng.normal(size=400) > 0
    config = replace(GrouperTrainingConfig.tiny(), threads=1)
    first = fit(config, (features, same), (features[:50], same[:50]), tmp_path / "a")
    torch.manual_seed(99)  # fit must not depend on the caller's generator
    second = fit(config, (features, same), (features[:50], same[:50]), tmp_path / "b")
    assert first["final_loss"] == second["final_loss"]
    a, b = load_file(str(tmp_path / "a" / "model.safetensors")), load_file(str(tmp_path / "b" / "model.safetensors"))
    assert a.keys() == b.keys() and all(np.array_equal(a[k], b[k]) for k in a)
    assert first["validation"]["pairs"] == 50


def test_shipped_grouper_finds_touching_figurines_in_noisy_views_at_least_as_the_rules_do():
    """Three zoo scenes laid out touching (seed 4242: neither development nor benchmark), both
    cameras, through the sensor model: the shipped segmenter with and without its grouper."""
    from hiviscont.domains.props import prop_types
    from hiviscont.perception.bench import CAMERA_AREAS, _zoo_types, scene_requests
    from hiviscont.perception.evaluation import score_frame
    from hiviscont.perception.shipped import shipped_segmenter
    from hiviscont.robot.sensor_model import SceneAppearance, SensorModel, SimulatedCamera
    from hiviscont.robot.simulation import Simulation, object_size

    grouped = shipped_segmenter()
    assert isinstance(grouped.grouper, LearnedPieceGrouper)
    rules = grouped.with_config()
    rules.grouper = None
    types = _zoo_types()
    sizes = {t: tuple(float(v) for v in object_size(t)) for t in [*types, *prop_types()]}
    found = {"grouped": [0, 0, 0], "rules": [0, 0, 0]}  # true positives, objects, detections
    sim = Simulation()
    try:
        for scene in range(3):
            sim.reset()
            sim.set_appearance(SceneAppearance.draw(np.random.default_rng([4242, scene, 1])))
            sim.spawn(scene_requests(np.random.default_rng([4242, scene]), types, sizes, (6, 8), 0.025,
                                     clutter_key=[4242, scene, 3], close=True))
            for index, camera in enumerate(CAMERA_AREAS):
                rgb, depth = sim.render_rgbd(camera)
                intrinsics, pose = sim.camera_intrinsics(camera), sim.camera_pose(camera)
                truth = sim.render_instance_masks(camera)
                rgb, depth = SimulatedCamera.for_scene(SensorModel(), intrinsics, [4242, scene, 2, index]).measure(rgb, depth)
                for name, segmenter in (("grouped", grouped), ("rules", rules)):
                    score = score_frame([d.mask for d in segmenter.segment(rgb, depth, intrinsics, pose)], truth)
                    found[name][0] += score.true_positives
                    found[name][1] += score.ground_truth
                    found[name][2] += score.detections
    finally:
        sim.set_appearance(None)
        sim.close()
    hits, objects, detections = found["grouped"]
    assert objects >= 40
    assert hits / objects >= 0.92 and hits / detections >= 0.92
    assert hits >= found["rules"][0]
