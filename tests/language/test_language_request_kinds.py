"""The shipped node classifier on the four request kinds a word lexicon cannot parse (negation,
parts named by their current colour, position words, colours taken from another part), and on
combinations of them: goal graphs inferred for a demonstrated house, checked node by node.

The sentences are this test's own: neither the generator's templates nor the evaluation set's."""

from __future__ import annotations

import pytest
import torch

from hiviscont.language.node_classifier import NodeClassifier
from hiviscont.language.vocabulary import DomainFacts
from hiviscont.paths import sim_assets_dir
from hiviscont.tasks.goals import infer_goal_graph
from hiviscont.tasks.session_goals import demonstration_graph

# floor: two wood square tiles; pillars: two green short rectangular blocks; roof: two blue curve blocks
# (object, reference, relation, yaw, sentence)
STEPS = [("wood_square_tile", 0, "top right", 0, "a wooden tile for the floor"),
         ("wood_square_tile", 1, "right", 0, "another one"),
         ("green_short_rectangular_block", 1, "top", 90, "this one holds up the roof"),
         ("green_short_rectangular_block", 2, "top", 90, "same again on the right"),
         ("blue_curve_block", 3, "top", 0, "the roof starts here"),
         ("blue_curve_block", 5, "right", 0, "and one more to close it")]
HOUSE = {"domain": "house", "demonstration": [
    {"object": leaf, "place": {"reference": reference, "relation": relation, "yaw": yaw}, "say": say}
    for leaf, reference, relation, yaw, say in STEPS]}
FLOOR, PILLARS, ROOF = (1, 2), (3, 4), (5, 6)

# request -> {node: (colour, role) it must ask for}; every other node keeps its object
CASES = {
    "negation": [
        ("I'd like red pillars, no blue ones.", {n: ("red", "supporting") for n in PILLARS}),
        ("Not orange, I want the floor to be yellow.", {n: ("yellow", "flooring") for n in FLOOR}),
    ],
    "attribute reference": [
        ("Whatever is green should become red.", {n: ("red", "supporting") for n in PILLARS}),
        ("Take out the blue pieces and put orange ones in.", {n: ("orange", "sheltering") for n in ROOF}),
    ],
    "position": [
        ("Do the lowest row in red.", {n: ("red", "flooring") for n in FLOOR}),
        ("The pillar on the left should be yellow.", {3: ("yellow", "supporting")}),
        ("Make the upper row orange.", {n: ("orange", "sheltering") for n in ROOF}),
    ],
    "relative attribute": [
        ("Colour the floor like the pillars.", {n: ("green", "flooring") for n in FLOOR}),
        ("The roof should match the floor.", {n: ("wood", "sheltering") for n in ROOF}),
    ],
    "combination": [
        ("Make the roof match the pillars, and the bottom row red, not blue.",
         {**{n: ("green", "sheltering") for n in ROOF}, **{n: ("red", "flooring") for n in FLOOR}}),
    ],
}


@pytest.fixture(scope="module")
def classifier() -> NodeClassifier:
    torch.set_num_threads(1)
    return NodeClassifier.load(sim_assets_dir() / "models" / "node_classifier")


@pytest.mark.parametrize("kind", list(CASES))
def test_request_kind(kind, classifier):
    facts = DomainFacts.load("house")
    graph = demonstration_graph(HOUSE)
    wrong = []
    for request, changes in CASES[kind]:
        goal = infer_goal_graph(graph, request, classifier, facts)
        for node in goal.objects:
            want = changes.get(node.index)
            got = set(node.concepts) if node.changed else None
            if (want is None) != (got is None) or (want is not None and not set(want) <= got):
                wrong.append((request, node.index, got, want))
    assert not wrong, wrong
