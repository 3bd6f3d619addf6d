"""The running concept server: list, teach from a detection, and each bad input refused with the
memory unchanged (no object in view: no perception running; wrong encoding; unknown description;
existing name)."""

from __future__ import annotations

import numpy as np
import pytest
from concept_server_client import image_msg, start_concept_server

pytestmark = pytest.mark.ros


def test_concept_server_teach_and_refusals(ros_context, ros_executor, start_node, tmp_path):
    from hiviscont_msgs.msg import Detection, Footprint
    from hiviscont_msgs.srv import ClassifyDetections, ListConcepts, TeachConcept

    from hiviscont.concepts.synthetic import draw_object
    from hiviscont.perception.crops import crop_pair

    server = start_concept_server(start_node, ros_context, ros_executor, tmp_path, "hiviscont", {
        "teach": (TeachConcept, "/concepts/teach"), "list": (ListConcepts, "/concepts/list"),
        "classify": (ClassifyDetections, "/concepts/classify")}, "segment_timeout_s:=2.0")
    call, process = server.call, server.process

    listed = call("list", ListConcepts.Request())
    assert listed.success and listed.model == "hiviscont" and len(listed.concepts) == 39
    version = listed.memory_version
    rgb, mask = draw_object("green_curve_block", np.random.default_rng(3))
    pair = crop_pair(rgb, mask, size=32)
    detection = Detection(id="pick_camera/0", camera="pick_camera",
                          crop_object=image_msg(pair.object_rgb), crop_context=image_msg(pair.context_rgb))

    refusals = [
        TeachConcept.Request(name="green curve block", description="It is green.", use_detection=False),
        TeachConcept.Request(name="green curve block", description="It is green.", use_detection=True,
                             detection=Detection(id="x", crop_object=image_msg(pair.object_rgb, "bgr8"),
                                                 crop_context=image_msg(pair.context_rgb, "bgr8"))),
        TeachConcept.Request(name="green curve block", description="It is lovely.", use_detection=True,
                             detection=detection),
        TeachConcept.Request(name="green", description="It is green.", use_detection=True, detection=detection),
        TeachConcept.Request(name="grün block", description="It is green.", use_detection=True, detection=detection),
        TeachConcept.Request(name="g" * 100_000, description="It is green.", use_detection=True, detection=detection),
        TeachConcept.Request(name="green curve block", description="It is green.", use_detection=True,
                             detection=Detection(id="y", crop_object=detection.crop_object,
                                                 crop_context=detection.crop_context,
                                                 footprint=Footprint(length=5.0, width=0.03, height=0.03))),
    ]
    expected_words = ["perception", "rgb8", "no known concept", "already", "is not one", "at most 64",
                      "not that of a tabletop object"]
    for request, words in zip(refusals, expected_words):
        response = call("teach", request)
        assert not response.success and words in response.message, response.message
        assert response.memory_version == version
    taught = call("teach", TeachConcept.Request(name="green curve block", use_detection=True, detection=detection,
                                                description="It is green and it can be used as a roof."))
    assert taught.success, taught.message
    assert taught.memory_version == version + 1
    assert sorted(taught.related_concepts) == ["green", "sheltering"]
    scores = call("classify", ClassifyDetections.Request(detections=[detection], concepts=["green", "green_curve_block"]))
    assert scores.success and len(scores.scores) == 1 and len(scores.scores[0].probabilities) == 2
    listed = call("list", ListConcepts.Request())
    assert any(c.name == "green_curve_block" and c.taught_in_session for c in listed.concepts)
    assert process.alive(), process.output()
