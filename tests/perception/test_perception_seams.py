"""The seam network: its targets and regions, saving and loading, a tiny training from the
command line, and the shipped model parting touching blocks of one colour in a noisy view."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from hiviscont.perception.seams import (FEATURES, LearnedSeams, SeamNetConfig, boundary_targets, build_network,
                                        seam_features, seed_regions, shipped_model_dir)


def test_boundary_targets_mark_where_objects_meet_not_where_they_meet_the_table():
    instances = np.zeros((20, 30), dtype=np.int32)
    instances[5:15, 3:12] = 1
    instances[5:15, 12:20] = 2   # touching object 1 along column 11/12
    instances[5:15, 24:28] = 3   # alone
    target = boundary_targets(instances)
    assert target[5:15, 11].all() and target[5:15, 12].all()
    assert not target[:, :10].any() and not target[:, 14:].any()
    assert not target[instances == 0].any()


def test_seed_regions_are_even_sized_boxes_around_big_regions():
    seeds = np.zeros((60, 80), dtype=bool)
    seeds[10:31, 5:26] = True    # 441 px
    seeds[40:44, 60:64] = True   # 16 px: too small
    boxes = seed_regions(seeds, min_pixels=100, margin=3)
    assert len(boxes) == 1
    x0, y0, x1, y1 = boxes[0]
    assert (x1 - x0) % 2 == 0 and (y1 - y0) % 2 == 0
    assert x0 <= 2 and y0 <= 7 and x1 >= 28 and y1 >= 33



def test_seed_regions_covering_less_than_the_area_are_left_out():
    """Two regions of 441 px each: the far one (bigger pixels) covers 441 * 4e-6 m^2, the near
    one 441 * 1e-6; with min_area_m2 between them only the far one is looked at."""
    seeds = np.zeros((60, 80), dtype=bool)
    seeds[10:31, 5:26] = True
    seeds[10:31, 50:71] = True
    pixel_area = np.full(seeds.shape, 1e-6)
    pixel_area[:, 40:] = 4e-6
    assert len(seed_regions(seeds, min_pixels=100, margin=3)) == 2
    boxes = seed_regions(seeds, min_pixels=100, margin=3, pixel_area_m2=pixel_area, min_area_m2=1e-3)
    assert len(boxes) == 1 and boxes[0][0] >= 40

def test_features_carry_colour_height_seeds_and_missing_depth():
    rgb = np.full((4, 6, 3), 255, dtype=np.uint8)
    height = np.full((4, 6), 0.02, dtype=np.float32)
    height[0, 0] = np.nan
    seeds = height > 0.01
    features = seam_features(rgb, height, seeds)
    assert features.shape == (len(FEATURES), 4, 6)
    assert features[0].max() == pytest.approx(1.0)
    assert features[3, 1, 1] == pytest.approx(2.0)          # centimetres
    assert features[3, 0, 0] == 0.0 and features[5, 0, 0] == 1.0 and features[5, 1, 1] == 0.0


def test_a_saved_model_loads_with_the_same_outputs_and_bad_ones_are_refused(tmp_path):
    import torch

    torch.manual_seed(0)
    config = SeamNetConfig(channels=4, dilations=(1, 2))
    seams = LearnedSeams(network=build_network(config).eval(), config=config)
    rng = np.random.default_rng(0)
    rgb = rng.integers(0, 255, size=(40, 50, 3), dtype=np.uint8)
    height = rng.uniform(0, 0.03, size=(40, 50)).astype(np.float32)
    seeds = np.zeros((40, 50), dtype=bool)
    seeds[5:35, 5:45] = True
    seams.save(tmp_path / "model", {"note": "test"})
    loaded = LearnedSeams.load(tmp_path / "model")
    assert loaded.config == config
    np.testing.assert_allclose(loaded.probabilities(rgb, height, seeds), seams.probabilities(rgb, height, seeds),
                               atol=1e-6)
    with pytest.raises(FileNotFoundError):
        LearnedSeams.load(tmp_path / "nothing")
    meta = json.loads((tmp_path / "model" / "config.json").read_text())
    meta["features"] = ["red"]
    (tmp_path / "model" / "config.json").write_text(json.dumps(meta))
    with pytest.raises(ValueError, match="features"):
        LearnedSeams.load(tmp_path / "model")


def test_train_seams_command_trains_and_saves_a_loadable_model(tmp_path):
    from hiviscont.cli import main

    out = tmp_path / "seams"
    assert main(["train-seams", "--tiny", "--out", str(out), "--threads", "1"]) == 0
    meta = json.loads((out / "config.json").read_text())
    metrics = meta["training"]["metrics"]
    assert metrics["training_regions"] > 0 and metrics["validation"]["boundary_pixels"] > 0
    assert (out / "training_loss.png").stat().st_size > 0
    LearnedSeams.load(out)


def test_shipped_model_parts_touching_tiles_of_one_colour_in_a_noisy_view():
    """Three orange square tiles in a row, 1 mm apart, seen by the pick camera through the sensor
    model: without seams they read as one object."""
    from hiviscont.perception.segmenter import TableSegmenter
    from hiviscont.robot.sensor_model import SensorModel, SimulatedCamera
    from hiviscont.robot.simulation import Simulation, SpawnRequest, object_size

    length = float(object_size("orange_square_tile")[0])
    centres = [(0.46 + k * (length + 0.001), -0.24) for k in range(3)]
    sim = Simulation()
    try:
        sim.spawn([SpawnRequest("", "orange_square_tile", (x, y, 0.0), 0.0) for x, y in centres])
        rgb, depth = sim.render_rgbd("pick_camera")
        intrinsics, pose = sim.camera_intrinsics("pick_camera"), sim.camera_pose("pick_camera")
    finally:
        sim.close()
    rgb, depth = SimulatedCamera.for_scene(SensorModel(), intrinsics, [5, 1]).measure(rgb, depth)
    plain = TableSegmenter().segment(rgb, depth, intrinsics, pose)
    parted = TableSegmenter(seams=LearnedSeams.load(shipped_model_dir())).segment(rgb, depth, intrinsics, pose)
    assert len(plain) < 3
    assert len(parted) == 3
    for x, y in centres:
        nearest = min(parted, key=lambda d: math.dist(d.centroid_base[:2], (x, y)))
        assert math.dist(nearest.centroid_base[:2], (x, y)) < 0.005
