"""Concept learning from the robot's own camera: `hiviscont capture` on a running graph (sim_robot and
perception in their own processes), `hiviscont train --images` on the captured views, and the trained
memory classifying views it was not trained on."""

from __future__ import annotations

import json
import os
import subprocess
import sys

import numpy as np
import pytest

pytestmark = [pytest.mark.ros, pytest.mark.slow]

# Three objects a person shows one by one; six turned and moved views each to train on, one to test.
OBJECTS = ("red_short_rectangular_block", "green_curve_block", "blue_square_tile")
TRAIN_POSES = ((0.44, -0.27, 0.3), (0.52, -0.20, 1.4), (0.47, -0.22, 2.2), (0.50, -0.29, -0.8),
               (0.45, -0.21, -2.0), (0.51, -0.25, 0.7))
TEST_POSE = (0.46, -0.24, 0.9)
# The tiny test configuration with a longer stage 1: 40 iterations do not tell the views apart, and
# with 600 one run in three ranked the unseen red block 0.14 below the blue tile (captures differ by run).
CAPTURE_CONFIG = """name: capture-test
seed: 0
data_source: synthetic
encoder: {backbone: resnet10_tiny, image_size: 32}
learner: {hidden: 64, particles: 16, gnn_mid: 8, gnn_out: 4}
pretrain: {iterations: 1000, batch_size: 12, lr: 0.003}
rounds: {count: 3, lr: 0.001, decay_every: 25, decay: 0.1, questions: 8}
"""


def _hiviscont(*args: str, timeout: float = 240.0) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "hiviscont.cli", *args], capture_output=True, text=True,
                          timeout=timeout, env={**os.environ, "PYTHONUNBUFFERED": "1"})


def _show(graph, object_type: str, pose: tuple[float, float, float]) -> None:
    from hiviscont.study.session import SpawnPose

    graph.remove_all()
    graph.spawn([SpawnPose("", object_type, pose[0], pose[1], 0.0, pose[2])])
    assert graph.wait_fresh_frames(), "the cameras published no frame of the shown object"


def test_capture_train_on_captured_views_and_classify_a_new_view(tmp_path, start_node):
    from hiviscont.study.session import SpawnPose
    from hiviscont_tasks.study_client import RosStudyGraph

    start_node("hiviscont_robot", "sim_robot", "--ros-args", "-p", "real_time_factor:=0.0")
    start_node("hiviscont_perception", "perception", "--ros-args", "-p", "max_stamp_skew_s:=5.0")
    graph = RosStudyGraph("capture_test_person")
    captures, unseen = tmp_path / "captures", tmp_path / "unseen"
    try:
        graph.wait_for_services(["/sim/reset", "/sim/spawn_objects"], 90.0)
        graph.reset(5)
        for object_type in OBJECTS:
            for pose in TRAIN_POSES:
                _show(graph, object_type, pose)
                result = _hiviscont("capture", "--name", object_type, "--out", str(captures), timeout=90.0)
                assert result.returncode == 0, result.stdout + result.stderr
            _show(graph, object_type, TEST_POSE)
            result = _hiviscont("capture", "--name", object_type, "--out", str(unseen), timeout=90.0)
            assert result.returncode == 0, result.stdout + result.stderr
        # Two objects in view: capture waits for one, then says why it gave up.
        graph.spawn([SpawnPose("", OBJECTS[0], 0.40, -0.30, 0.0, 0.0)])
        assert graph.wait_fresh_frames()
        refused = _hiviscont("capture", "--name", OBJECTS[0], "--out", str(unseen), "--timeout", "1", timeout=90.0)
        assert refused.returncode == 1 and "2 objects in view" in refused.stderr + refused.stdout, refused.stderr
    finally:
        graph.close()

    for object_type in OBJECTS:
        views = sorted((captures / object_type).glob("*_object.png"))
        assert len(views) == len(TRAIN_POSES)
        info = json.loads((captures / object_type / "0000.json").read_text())
        assert info["camera"] == "pick_camera" and len(info["footprint_m"]) == 4
    assert len(list((unseen / OBJECTS[0]).glob("*_object.png"))) == 1  # the refused capture stored nothing

    memories = tmp_path / "memories"
    (tmp_path / "capture.yaml").write_text(CAPTURE_CONFIG)
    trained = _hiviscont("train", "--images", str(captures), "--config", str(tmp_path / "capture.yaml"),
                         "--models", "hull",
                         "--split", "all", "--out", str(memories), "--threads", "1")
    assert trained.returncode == 0, trained.stdout + trained.stderr
    manifest = json.loads((memories / "manifest.json").read_text())
    assert manifest["data_source"] == "captured"
    assert manifest["views_per_name"] == {o: len(TRAIN_POSES) for o in OBJECTS}
    assert "wood_square_block" in manifest["left_out"] and "red" not in manifest["left_out"]

    from hiviscont.concepts.captured import list_views, view_input
    from hiviscont.concepts.service import ConceptService

    service = ConceptService(memories / "hull")
    try:
        known = {r.name for r in service.list_concepts()}
        assert set(OBJECTS) <= known and "wood_square_block" not in known
        size = service.config.encoder.image_size
        for view in list_views(unseen):
            names, log_p = service.classify_log(view_input(view, size)[None], list(OBJECTS))
            best = names[int(np.argmax(log_p[0]))]
            print("capture-test log-membership", view.name, dict(zip(names, log_p[0].round(2))))
            assert best == view.name, (view.name, dict(zip(names, log_p[0].round(2))))
    finally:
        service.writer_lock.release()
