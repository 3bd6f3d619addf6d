"""Goal inference and object choice with a given node classifier (predictions fixed per node)."""

from __future__ import annotations

import numpy as np

from hiviscont.language.node_context import split
from hiviscont.language.vocabulary import DomainFacts
from hiviscont.tasks.goals import (NodeNeed, NodePrediction, choose_object, infer_goal_graph, node_need, oracle_score,
                                   revise_goal)
from hiviscont.tasks.scene_graph import Footprint, SceneGraph, SceneNode
from hiviscont.tasks.session_goals import evaluate_session


class FixedClassifier:
    """Changes the nodes whose context mentions `role_word`, to `concepts`."""

    def __init__(self, role_word: str, concepts: dict):
        self.role_word, self.concepts = role_word, concepts

    def predict(self, contexts, request):
        return [NodePrediction(True, 0.9, self.concepts) if self.role_word in split(c)[0] else NodePrediction(False, 0.1, {})
                for c in contexts]


def house_graph() -> SceneGraph:
    graph = SceneGraph.with_origin()
    for i, (leaf, say) in enumerate([("blue_square_tile", "the floor"), ("red_short_rectangular_block", "a pillar"),
                                     ("yellow_curve_block", "the roof")], start=1):
        graph.nodes.append(SceneNode(index=i, description=say, object_type=leaf, reference=i - 1, relation="top"))
    return graph


def test_unchanged_nodes_keep_their_concept_and_changed_nodes_get_extracted_ones():
    facts = DomainFacts.load("house")
    goal = infer_goal_graph(house_graph(), "a green roof", FixedClassifier("roof", {"color": "green", "affordance": "sheltering", "shape": None}), facts)
    assert goal.kind == "goal" and goal.request == "a green roof"
    assert [n.changed for n in goal.objects] == [False, False, True]
    assert [n.concepts for n in goal.objects] == [["blue_square_tile"], ["red_short_rectangular_block"],
                                                  ["green", "sheltering"]]
    # colour + shape name one leaf
    goal = infer_goal_graph(house_graph(), "replace the floor", FixedClassifier("floor", {"color": "red", "affordance": "flooring", "shape": "square_block"}), facts)
    assert goal.objects[0].concepts == ["red_square_block", "red", "flooring"]
    # a shape alone keeps the demonstrated colour
    goal = infer_goal_graph(house_graph(), "cubes for the floor", FixedClassifier("floor", {"color": None, "affordance": "flooring", "shape": "square_block"}), facts)
    assert goal.objects[0].concepts == ["blue_square_block"]
    # a "change" to exactly what was demonstrated is no change
    goal = infer_goal_graph(house_graph(), "a yellow roof", FixedClassifier("roof", {"color": "yellow", "affordance": "sheltering", "shape": "curve_block"}), facts)
    assert goal.objects[2].changed is False


def test_choice_uses_joint_probability_each_object_once_and_refuses_when_nothing_fits():
    facts = DomainFacts.load("house")
    inventory = {"a": "green_curve_block", "b": "green_square_tile", "c": "yellow_curve_block", "d": "green_curve_block"}
    score = oracle_score(inventory, facts)
    first = choose_object(list(inventory), ["green", "sheltering"], score)
    assert first.detection_id in ("a", "d")
    second = choose_object(list(inventory), ["green", "sheltering"], score, used={first.detection_id})
    assert second.detection_id in ("a", "d") and second.detection_id != first.detection_id
    none = choose_object(list(inventory), ["green", "sheltering"], score, used={"a", "d"})
    assert none.detection_id is None and "green and sheltering" in none.message

    def soft(ids, concepts):  # a concept learner's probabilities: joint = product
        table = {"x": [0.9, 0.5], "y": [0.6, 0.95]}
        return np.array([table[i] for i in ids])

    assert choose_object(["x", "y"], ["green", "sheltering"], soft).detection_id == "y"


def test_leaf_evidence_orders_objects_that_tie_on_parent_concepts_but_never_disqualifies():
    from hiviscont.tasks.goals import leaf_evidence

    facts = DomainFacts.load("house")
    known = ["wood_square_tile", "wood_short_rectangular_tile", "blue_curve_block"]
    evidence = leaf_evidence(["wood", "supporting"], known, facts)
    assert evidence.supporters == ("wood_short_rectangular_tile",)
    assert evidence.rivals == ("wood_square_tile", "blue_curve_block")  # the wood tile is flooring
    assert leaf_evidence(["wood_square_tile", "wood"], known, facts).rivals == ()  # a named leaf

    # both objects pass as wood and supporting (a parent box grown over the wood tile); the tile
    # looks more like the known wood square tile than like any supporting leaf, the pillar not
    table = {"tile": {"wood": 1.0, "supporting": 1.0, "wood_square_tile": 0.9, "wood_short_rectangular_tile": 0.5},
             "pillar": {"wood": 1.0, "supporting": 0.98, "wood_square_tile": 0.6, "wood_short_rectangular_tile": 0.9}}

    def score(ids, concepts):
        return np.array([[table[i].get(c, 0.0) for c in concepts] for i in ids])

    assert choose_object(["tile", "pillar"], ["wood", "supporting"], score).detection_id == "tile"
    choice = choose_object(["tile", "pillar"], ["wood", "supporting"], score, evidence=evidence)
    assert choice.detection_id == "pillar" and "agreement" in choice.message
    # evidence alone does not make an object unqualified: the tile is still chosen when alone
    assert choose_object(["tile"], ["wood", "supporting"], score, evidence=evidence).detection_id == "tile"


def test_session_scoring_with_a_given_classifier():
    session = {
        "id": "t", "domain": "house",
        "demonstration": [
            {"object": "blue_square_tile", "place": {"reference": 0, "relation": "top right"}, "say": "floor"},
            {"object": "yellow_curve_block", "place": {"reference": 1, "relation": "top"}, "say": "the roof"},
        ],
        "request": {"say": "a green roof"},
        "inventory": ["blue_square_tile", "green_square_tile", "green_curve_block", "yellow_curve_block"],
        "expected": ["blue_square_tile", "green_curve_block"],
    }
    good = evaluate_session(session, FixedClassifier("roof", {"color": "green", "affordance": "sheltering", "shape": None}))
    assert good["node_accuracy"] == 1.0
    bad = evaluate_session(session, FixedClassifier("roof", {"color": "green", "affordance": None, "shape": None}))
    assert bad["node_accuracy"] == 0.5  # "green" alone is ambiguous: the first green object is a tile


def test_a_choice_leaves_a_later_node_the_only_object_that_suits_it():
    # "a" suits the roof a little better than "b", but "a" is the only object that can be a pillar
    table = {"a": {"sheltering": 0.9, "supporting": 0.8}, "b": {"sheltering": 0.7, "supporting": 0.05}}

    def score(ids, concepts):
        return np.array([[table[i].get(c, 0.0) for c in concepts] for i in ids])

    alone = choose_object(["a", "b"], ["sheltering"], score, threshold=0.1)
    assert alone.detection_id == "a"
    planned = choose_object(["a", "b"], ["sheltering"], score, threshold=0.1, later=[NodeNeed(("supporting",))])
    assert planned.detection_id == "b" and "suits a later node better" in planned.message
    # a later node nothing qualifies for does not change the choice
    unmet = choose_object(["a", "b"], ["sheltering"], score, threshold=0.1, later=[NodeNeed(("flooring",))])
    assert unmet.detection_id == "a"


def test_an_object_whose_footprint_fits_no_allowed_shape_is_ranked_last():
    facts = DomainFacts.load("house")
    need = node_need(["yellow_short_rectangular_tile"], list(facts.leaves), facts)
    assert need.sizes == (facts.shape_sizes["short_rectangular_tile"],)
    # a curve block seen end-on can look more like the taught tile than the tile itself does
    table = {"curve": {"yellow_short_rectangular_tile": 0.9}, "tile": {"yellow_short_rectangular_tile": 0.6}}

    def score(ids, concepts):
        return np.array([[table[i].get(c, 0.0) for c in concepts] for i in ids])

    footprints = {"curve": Footprint(0.060, 0.030, 0.030), "tile": Footprint(0.061, 0.030, 0.011)}
    assert choose_object(["curve", "tile"], need.concepts, score, threshold=0.1).detection_id == "curve"
    fitted = choose_object(["curve", "tile"], need.concepts, score, threshold=0.1, footprints=footprints, sizes=need.sizes)
    assert fitted.detection_id == "tile"
    # never disqualifying: with only the misfit left, it is still chosen
    alone = choose_object(["curve", "tile"], need.concepts, score, used={"tile"}, threshold=0.1,
                          footprints=footprints, sizes=need.sizes)
    assert alone.detection_id == "curve"
    # a colour and a use allow every shape that has them: blocks and tiles
    pillars = node_need(["yellow", "supporting"], list(facts.leaves), facts)
    assert facts.shape_sizes["short_rectangular_block"] in pillars.sizes
    assert facts.shape_sizes["short_rectangular_tile"] in pillars.sizes


def test_a_demonstrated_object_the_memory_does_not_hold_is_built_from_its_known_concepts():
    """Reproduction: a floor demonstrated with a blue square tile the robot was never taught made the
    build fail at node 1 with "unknown concept(s)"; now the kept node asks for blue and flooring, and
    the demonstration says so."""
    from hiviscont.tasks.goals import unknown_leaf_message

    facts = DomainFacts.load("house")
    known = [c for c in facts.leaves if c != "blue_square_tile"] + list(facts.colors) + list(facts.affordances)
    goal = infer_goal_graph(house_graph(), "a green roof",
                            FixedClassifier("roof", {"color": "green", "affordance": "sheltering", "shape": None}),
                            facts, known)
    floor, pillar, roof = goal.objects
    assert floor.concepts == ["blue", "flooring"] and not floor.changed
    assert pillar.concepts == ["red_short_rectangular_block"]
    assert roof.changed and set(roof.concepts) == {"green", "sheltering"}
    message = unknown_leaf_message(1, "blue_square_tile", known, facts)
    assert "I do not know blue_square_tile yet" in message and "blue and flooring" in message
    assert unknown_leaf_message(2, "red_short_rectangular_block", known, facts) == ""
    assert "none of its concepts" in unknown_leaf_message(1, "blue_square_tile", ["red"], facts)


def test_a_revision_changes_only_the_nodes_it_names_and_keeps_earlier_changes():
    facts = DomainFacts.load("house")
    built = infer_goal_graph(house_graph(), "a green roof", FixedClassifier(
        "roof", {"color": "green", "affordance": "sheltering", "shape": None}), facts)
    floor = infer_goal_graph(house_graph(), "make the floor red instead", FixedClassifier(
        "floor", {"color": "red", "affordance": "flooring", "shape": None}), facts)
    revised, redo = revise_goal(built, floor)
    assert redo == [1]
    assert [n.concepts for n in revised.objects] == [["red", "flooring"], ["red_short_rectangular_block"],
                                                     ["green", "sheltering"]]
    same = infer_goal_graph(house_graph(), "a green roof instead", FixedClassifier(
        "roof", {"color": "green", "affordance": "sheltering", "shape": None}), facts)
    assert revise_goal(revised, same)[1] == []  # already so: nothing to take down


def test_an_unsure_classifier_defers_to_the_person():
    facts = DomainFacts.load("house")
    asked = []

    def confirm(node, prediction, concepts):
        asked.append((node.index, concepts))
        return True

    unsure = FixedClassifier("roof", {"color": "green", "affordance": "sheltering", "shape": None})
    unsure.predict = lambda contexts, request: [NodePrediction(False, 0.45, {"color": "green", "affordance": "sheltering"})
                                                if "roof" in split(c)[0] else NodePrediction(False, 0.1, {})
                                                for c in contexts]
    goal = infer_goal_graph(house_graph(), "a green roof", unsure, facts, confirm=confirm)
    assert asked == [(3, ["green", "sheltering"])]
    assert goal.objects[2].changed and goal.objects[2].concepts == ["green", "sheltering"]
