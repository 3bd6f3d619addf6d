"""Concept memory with history through the running concept server (its own process): teach,
forget and revert, each compared byte for byte with the stored versions and by classification."""

from __future__ import annotations

import hashlib

import numpy as np
import pytest
from concept_server_client import image_msg, start_concept_server

pytestmark = pytest.mark.ros


def _boxes_digest(directory, manifest_bytes: bytes) -> str:
    import json

    boxes = json.loads(manifest_bytes)["boxes"]
    return hashlib.sha256((directory / boxes).read_bytes()).hexdigest()


def test_teach_forget_and_revert_are_exact(ros_context, ros_executor, start_node, tmp_path):
    from hiviscont_msgs.msg import Detection
    from hiviscont_msgs.srv import (ClassifyDetections, ConceptHistory, ForgetConcept, RevertMemory,
                                    TeachConcept)

    from hiviscont.concepts.synthetic import draw_object
    from hiviscont.perception.crops import crop_pair

    server = start_concept_server(start_node, ros_context, ros_executor, tmp_path, "hull", {
        "teach": (TeachConcept, "/concepts/teach"), "classify": (ClassifyDetections, "/concepts/classify"),
        "forget": (ForgetConcept, "/concepts/forget"), "history": (ConceptHistory, "/concepts/history"),
        "revert": (RevertMemory, "/concepts/revert")})
    call, process, memory = server.call, server.process, server.memory

    detections = []
    for k, leaf in enumerate(("green_curve_block", "red_square_block", "yellow_curve_block")):
        rgb, mask = draw_object(leaf, np.random.default_rng(k))
        pair = crop_pair(rgb, mask, size=32)
        detections.append(Detection(id=f"pick_camera/{k}", crop_object=image_msg(pair.object_rgb),
                                    crop_context=image_msg(pair.context_rgb)))
    asked = ["green", "sheltering", "red", "supporting"]

    def scores():
        answer = call("classify", ClassifyDetections.Request(detections=detections, concepts=asked))
        assert answer.success, answer.message
        return [list(s.probabilities) for s in answer.scores]

    manifest = memory / "memory.json"
    before_bytes, before_scores = manifest.read_bytes(), scores()
    before_boxes = _boxes_digest(memory, before_bytes)
    history = call("history", ConceptHistory.Request())
    assert history.success and [v.version for v in history.versions] == [1] and history.versions[0].current
    start_version = history.current_version

    taught = call("teach", TeachConcept.Request(name="green curve block", use_detection=True, detection=detections[0],
                                                description="It is green and it can be used as a roof."))
    assert taught.success and taught.memory_version == start_version + 1, taught.message
    assert scores() != before_scores  # the ancestors moved

    # refusals answer clearly and change nothing
    for request, words in [(ForgetConcept.Request(name="green"), "not taught"),
                           (ForgetConcept.Request(name="purple_dragon"), "not a known concept"),
                           (ForgetConcept.Request(name="grün"), "is not one")]:
        answer = call("forget", request)
        assert not answer.success and words in answer.message, answer.message
    for version, words in [(99, "no stored version 99"), (0, "no stored version 0")]:
        answer = call("revert", RevertMemory.Request(version=version))
        assert not answer.success and words in answer.message, answer.message

    forgotten = call("forget", ForgetConcept.Request(name="green_curve_block"))
    assert forgotten.success and sorted(forgotten.restored_concepts) == ["green", "sheltering"], forgotten.message
    assert forgotten.memory_version == start_version + 2
    # the concept is gone and every box is byte for byte the one before it was taught
    assert _boxes_digest(memory, manifest.read_bytes()) == before_boxes
    assert scores() == before_scores

    call("teach", TeachConcept.Request(name="green curve block", use_detection=True, detection=detections[0],
                                       description="It is green and it can be used as a roof."))
    reverted = call("revert", RevertMemory.Request(version=start_version))
    assert reverted.success and reverted.memory_version == start_version, reverted.message
    assert manifest.read_bytes() == before_bytes
    assert scores() == before_scores
    history = call("history", ConceptHistory.Request())
    assert [v.change for v in history.versions] == ["trained", "learned green_curve_block",
                                                    "forgot green_curve_block", "learned green_curve_block"]
    assert [v.current for v in history.versions] == [True, False, False, False]

    # the same services from the command line, as a person types them
    import subprocess

    from ros_helpers import ros2_command

    def ros2(*args):
        return subprocess.run([*ros2_command(), *args], capture_output=True, text=True, timeout=60)

    listed = ros2("service", "call", "/concepts/history", "hiviscont_msgs/srv/ConceptHistory")
    assert listed.returncode == 0 and "current_version=1" in listed.stdout, listed.stdout + listed.stderr
    refused = ros2("service", "call", "/concepts/forget", "hiviscont_msgs/srv/ForgetConcept", "{name: ''}")
    assert refused.returncode == 0 and "success=False" in refused.stdout and "needs a name" in refused.stdout
    wrong = ros2("service", "call", "/concepts/revert", "hiviscont_msgs/srv/RevertMemory", "{version: -1}")
    assert wrong.returncode == 1  # an out-of-range uint32 is refused before anything is sent
    assert manifest.read_bytes() == before_bytes
    assert process.alive(), process.output()
