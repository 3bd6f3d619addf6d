"""The live view's content without ROS: graph nodes as boxes and labels, bad input left out with a
reason, camera frames checked, statuses and questions as JSON, frames decimated per camera."""

from __future__ import annotations

import json
import math

import pytest

from hiviscont.tasks.live_view import (CHANGED_RGBA, GOAL_RGBA, SCENE_RGBA, InvalidInput, RateLimiter,
                                       build_status_dict, graph_boxes, image_problem, node_box, question_dict,
                                       raw_image, scene_update, stamp_ns, yaw_quaternion)


def block(index: int, **extra) -> dict:
    node = {"index": index, "object_type": "red_square_block", "concepts": [], "changed": False,
            "position": (0.40, 0.25, 0.015), "footprint": (0.04, 0.03, 0.03, 0.5)}
    node.update(extra)
    return node


def test_a_node_is_a_box_at_its_pose_and_footprint_with_its_type_and_concepts():
    box = node_box(block(2, concepts=["red", "flooring"]), kind="scene")
    assert box.entity_id == "node 2"
    assert box.centre == (0.40, 0.25, 0.015)
    assert box.size == (0.04, 0.03, 0.03) and box.yaw == 0.5
    assert box.rgba == SCENE_RGBA
    assert box.label == "2: red_square_block\nred, flooring"


def test_goal_nodes_and_changed_nodes_are_coloured_apart():
    assert node_box(block(1), kind="goal").rgba == GOAL_RGBA
    changed = node_box(block(1, changed=True), kind="goal")
    assert changed.rgba == CHANGED_RGBA and "changed" in changed.label


def test_the_origin_marker_is_drawn_without_a_footprint():
    box = node_box({"index": 0, "object_type": "origin_marker", "position": (0.36, 0.30, 0.0),
                    "footprint": (0.0, 0.0, 0.0, 0.0)}, kind="scene")
    assert box.label == "0: origin" and box.size[0] > 0 and box.centre[:2] == (0.36, 0.30)


@pytest.mark.parametrize("bad", [{"position": (math.nan, 0.2, 0.0)}, {"position": (0.4, math.inf, 0.0)},
                                 {"footprint": (0.0, 0.03, 0.03, 0.0)}, {"footprint": (0.04, 0.03, -0.01, 0.0)},
                                 {"footprint": (0.04, 0.03, 0.03, math.nan)}, {"position": (0.4, 0.2)},
                                 {"position": ("x", 0.2, 0.0)}])
def test_a_node_that_cannot_be_drawn_is_left_out_with_the_reason(bad):
    with pytest.raises(InvalidInput):
        node_box(block(3, **bad), kind="scene")
    boxes, skipped = graph_boxes({"kind": "scene", "nodes": [block(1), block(3, **bad)]})
    assert [b.entity_id for b in boxes] == ["node 1"]
    assert len(skipped) == 1 and skipped[0].startswith("node 3")


def test_yaw_quaternion_turns_about_the_vertical():
    x, y, z, w = yaw_quaternion(math.pi / 2)
    assert (x, y) == (0.0, 0.0) and z == pytest.approx(math.sqrt(0.5)) and w == pytest.approx(math.sqrt(0.5))


def test_scene_update_encodes_every_box():
    boxes, _ = graph_boxes({"kind": "goal", "nodes": [block(1), block(2, changed=True)]})
    one = scene_update(boxes[:1], ns=1_500_000_000).encode()
    two = scene_update(boxes, ns=1_500_000_000).encode()
    assert len(two) > len(one) > 0
    assert b"red_square_block" in two and b"base" in two


def test_image_checks():
    assert image_problem(4, 2, "rgb8", 12, 24) is None
    assert "encoding" in image_problem(4, 2, "jpeg", 12, 24)
    assert "pixels" in image_problem(0, 2, "rgb8", 12, 0)
    assert "step" in image_problem(4, 2, "rgb8", 8, 16)
    assert "bytes" in image_problem(4, 2, "rgb8", 12, 23)
    assert len(raw_image(4, 2, "rgb8", 12, bytes(24), "task_camera_optical", 10).encode()) > 24
    with pytest.raises(InvalidInput):
        raw_image(4, 2, "rgb8", 12, bytes(20), "task_camera_optical", 10)


def test_status_and_question_are_json_with_the_message_fields():
    status = build_status_dict({"state": "building", "node_index": 2, "node_count": 5, "concepts": ["green"],
                                "chosen_object": "pick_camera/3", "attempts": 1, "message": "placing"}, 2_000_000_000)
    assert json.loads(json.dumps(status)) == {"stamp": 2.0, "state": "building", "node_index": 2, "node_count": 5,
                                              "concepts": ["green"], "chosen_object": "pick_camera/3",
                                              "attempts": 1, "message": "placing"}
    question = question_dict({"id": 4, "attempt": 1, "kind": "which", "text": "Which one?",
                              "node_index": 1, "choices": ["the left one"], "answers": ["skip it"]}, 0)
    assert question["choices"] == ["the left one"] and question["kind"] == "which"


def test_unset_stamps_become_the_wall_clock():
    assert stamp_ns(3, 5) == 3_000_000_005
    assert stamp_ns(0, 0) > 1_600_000_000 * 10**9


def test_rate_limiter_decimates_each_camera_on_its_own():
    limiter = RateLimiter(5.0)
    assert limiter.allow("pick", now=0.0) and limiter.allow("task", now=0.01)
    assert not limiter.allow("pick", now=0.1)
    assert limiter.allow("pick", now=0.21)
    every = RateLimiter(0.0)
    assert all(every.allow("pick", now=0.0) for _ in range(3))
