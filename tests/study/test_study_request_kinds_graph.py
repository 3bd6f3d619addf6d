"""Requests of the four kinds (and their variants: a colour by possessive, parts kept while the rest
changes, a part named only to compare with) through the running task node: a house is
demonstrated through sim_robot and perception, each request is said on /utterance, and the goal
graph the task node publishes on /task/goal_graph is checked node by node.

The sentences are this test's own (neither the generator's templates nor the evaluation set's)."""

from __future__ import annotations

import pytest

from graph_session import demonstrate, load, start_graph
from hiviscont.paths import sim_assets_dir

pytestmark = [pytest.mark.ros, pytest.mark.slow]

FLOOR, PILLAR, ROOF = "blue_square_tile", "red_short_rectangular_block", "yellow_curve_block"
SESSION = {
    "id": "request-kinds-test", "domain": "house", "seed": 31,
    "demonstration": [
        {"object": FLOOR, "place": {"reference": 0, "relation": "top right"}, "say": "A blue square tile as the floor."},
        {"object": FLOOR, "place": {"reference": 1, "relation": "right"}, "say": "and another blue square tile"},
        {"object": PILLAR, "place": {"reference": 1, "relation": "top", "yaw": 90},
         "say": "This red short rectangular block holds the roof up."},
        {"object": PILLAR, "place": {"reference": 2, "relation": "top", "yaw": 90},
         "say": "The same red short rectangular block again, on the right."},
        {"object": ROOF, "place": {"reference": 3, "relation": "top"}, "say": "A yellow curve block covers it all."},
    ],
    "teach": {"object": "green_curve_block", "say": "This is a green curve block, a green roof."},
    "request": {"say": "Build the same thing again."},
    "inventory": [FLOOR, FLOOR, PILLAR, PILLAR, ROOF],
    "expected": [FLOOR, FLOOR, PILLAR, PILLAR, ROOF],
}

# request -> {node index: concepts the changed node must ask for}; every other node is unchanged
CASES = {
    "negation": ("Make the pillars green, not yellow.", {3: {"green", "supporting"}, 4: {"green", "supporting"}}),
    "attribute reference": ("Everything that is blue now should turn orange.",
                            {1: {"orange", "flooring"}, 2: {"orange", "flooring"}}),
    "position (row)": ("Paint the top row green.", {5: {"green", "sheltering"}}),
    "position (side)": ("The right pillar in wood, please.", {4: {"wood", "supporting"}}),
    "relative attribute": ("Give the roof the colour of the pillars.", {5: {"red", "sheltering"}}),
    "relative (possessive)": ("I'd like the floor in the roof's colour.",
                              {1: {"yellow", "flooring"}, 2: {"yellow", "flooring"}}),
    "negation (keep the rest)": ("Don't touch the floor, and paint all the other pieces blue.",
                                 {3: {"blue", "supporting"}, 4: {"blue", "supporting"}, 5: {"blue", "sheltering"}}),
    "negation (compared)": ("The roof should be green, not red like the pillars.", {5: {"green", "sheltering"}}),
}


def test_each_request_kind_gives_its_goal_graph_through_the_running_task_node(start_node, tmp_path):
    from hiviscont_tasks.study_client import RosStudyGraph

    session, plan = load(SESSION, tmp_path)
    classifier = sim_assets_dir() / "models" / "node_classifier"
    nodes = start_graph(start_node, tmp_path, [session.teach.object_type],
                        # the objects' names come from the sentences: this is about the requests
                        [f"classifier_path:={classifier}", "node_classifier:=learned",
                         "classify_demonstrated_objects:=false"])
    logs = lambda: "\n".join(n.output()[-3000:] for n in nodes)  # noqa: E731
    driver = RosStudyGraph("request_kinds_test")
    try:
        driver.wait_until_ready(180.0, model="hull")
        demonstrate(driver, session, plan)
        driver.remove_all()  # nothing to pick: each build stops after its goal graph is published
        wrong = {}
        for kind, (request, changes) in CASES.items():
            outcome = driver.request_build(request, 120.0)
            goal = driver.goal_graph()
            assert goal is not None and goal["request"] == request, (kind, outcome, logs())
            for node in goal["nodes"][1:]:
                want = changes.get(node["index"])
                got = set(node["concepts"]) if node["changed"] else None
                if (want is None and got is not None) or (want is not None and (got is None or not want <= got)):
                    wrong.setdefault(kind, []).append((node["index"], got, want))
            kept = [n for n in goal["nodes"][1:] if not n["changed"]]
            assert all(n["concepts"] == [n["object_type"]] for n in kept), (kind, kept)
        assert not wrong, wrong
    finally:
        driver.close()
