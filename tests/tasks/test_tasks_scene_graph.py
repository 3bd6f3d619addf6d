"""Scene graph relations, reconstruction and persistence on the pub-01 layout."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from hiviscont.paths import shared_dir, sim_assets_dir
from hiviscont.tasks.demonstration import TaskDetection, find_new_detection, record_step
from hiviscont.tasks.drawing import draw_scene_graph
from hiviscont.tasks.scene_graph import RELATIONS, Footprint, SceneGraph, offset
from hiviscont.tasks.session_goals import demonstration_graph, load_session_dicts
from hiviscont.language.vocabulary import DomainFacts
from hiviscont.workcell import DEFAULT_WORKCELL


def pub01() -> dict:
    for root in (sim_assets_dir() / "study", shared_dir() / "study" / "public"):
        if (root / "pub-01.yaml").exists():
            return load_session_dicts([root / "pub-01.yaml"])[0]
    raise FileNotFoundError("pub-01.yaml ships in sim_assets/study; it is missing")


def detections_of(graph: SceneGraph, upto: int, jitter: float = 0.0) -> list[TaskDetection]:
    """What the task camera would report with nodes 1..upto on the table (base frame)."""
    out = []
    for node in graph.nodes[1 : upto + 1]:
        x, y = DEFAULT_WORKCELL.task_to_base(node.position_task[0] + jitter * (-1) ** node.index,
                                             node.position_task[1] - jitter)
        out.append(TaskDetection(id=f"task_camera/{node.index}", position_base=(x, y, node.footprint.height / 2),
                                 footprint=node.footprint))
    return out


def test_offset_follows_the_spacing_rule():
    dx, dy = offset("top right", (0.0, 0.0), (0.03, 0.03))
    assert (dx, dy) == pytest.approx((0.04, 0.04))
    dx, dy = offset("left", (0.06, 0.03), (0.03, 0.06))
    assert (dx, dy) == pytest.approx((-(0.03 + 0.015 + 0.025), 0.0))
    assert len(RELATIONS) == 8


def test_yawed_footprint_extents():
    yaw_base = DEFAULT_WORKCELL.yaw_task_to_base(math.pi / 2)
    assert Footprint(0.06, 0.03, 0.03, yaw_base).task_extents() == pytest.approx((0.03, 0.06))
    assert Footprint(0.06, 0.03, 0.03, DEFAULT_WORKCELL.yaw_task_to_base(0.0)).task_extents() == pytest.approx((0.06, 0.03))


def test_pub01_recorded_one_by_one_gives_relations_and_reconstruction():
    session = pub01()
    nominal = demonstration_graph(session)
    facts = DomainFacts.load("house")
    recorded = SceneGraph.with_origin()
    for step in range(1, len(nominal.nodes)):
        sentence = session["demonstration"][step - 1]["say"]
        node, message = record_step(recorded, sentence, detections_of(nominal, step, jitter=0.002), facts)
        assert node is not None, message
        assert node.description == sentence
    # Every node relates to the reference and direction of the session (ties go to the earliest node).
    got = [(n.reference, n.relation) for n in recorded.objects]
    want = [(s["place"]["reference"], s["place"]["relation"]) for s in session["demonstration"]]
    assert got == want
    # The object name said with the object when no classifier is asked.
    assert [n.object_type for n in recorded.objects][:3] == ["blue_square_tile", "blue_square_tile",
                                                             "red_short_rectangular_block"]
    places = recorded.reconstruct()
    for node in nominal.objects:
        assert math.dist(places[node.index], node.position_task) < 0.006


def test_no_new_object_is_reported():
    session = pub01()
    nominal = demonstration_graph(session)
    recorded = SceneGraph.with_origin()
    record_step(recorded, "first", detections_of(nominal, 1), DomainFacts.load("house"))
    found = find_new_detection(detections_of(nominal, 1), recorded)
    assert found.detection is None and "new object" in found.message


def test_json_roundtrip_and_png(tmp_path: Path):
    graph = demonstration_graph(pub01())
    path = tmp_path / "graph.json"
    graph.save_json(path)
    again = SceneGraph.load_json(path)
    assert again.to_dict() == graph.to_dict()
    png = draw_scene_graph(graph, tmp_path / "graph.png")
    assert png.stat().st_size > 1000 and png.read_bytes()[:4] == b"\x89PNG"
