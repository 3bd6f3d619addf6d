"""The lexical node classifier on study sessions, and grounding of extracted concepts."""

from __future__ import annotations

from pathlib import Path

import pytest

from hiviscont.language.grounding import ground_predictions, request_mentions
from hiviscont.language.lexical_classifier import LexicalNodeClassifier
from hiviscont.language.vocabulary import DomainFacts
from hiviscont.paths import sim_assets_dir
from hiviscont.tasks.goals import NodePrediction
from hiviscont.tasks.session_goals import evaluate_sessions, load_session_dicts

HERE = Path(__file__).resolve().parent.parent / "tasks" / "data"


@pytest.fixture(scope="module")
def facts():
    return DomainFacts.load("house")


def test_lexical_classifier_on_public_and_paraphrased_sessions(facts):
    public = sim_assets_dir() / "study"  # the public sessions ship with the repository
    classifier = LexicalNodeClassifier(facts)
    assert evaluate_sessions(load_session_dicts([public]), classifier)["node_accuracy"] == 1.0
    paraphrased = evaluate_sessions(load_session_dicts([HERE / "paraphrase_sessions.yaml"]), classifier)
    assert paraphrased["node_accuracy"] >= 0.95


def test_lexical_constraints(facts):
    classifier = LexicalNodeClassifier(facts)
    contexts = ["blue square tile. the floor", "red short rectangular block. the left pillar",
                "red short rectangular block. the right pillar", "yellow curve block. the roof"]
    changed = [p.changed for p in classifier.predict(contexts, "make the left pillar green")]
    assert changed == [False, True, False, False]
    changed = [p.changed for p in classifier.predict(contexts, "use red square blocks instead of the blue tiles")]
    assert changed == [True, False, False, False]
    assert not any(p.changed for p in classifier.predict(contexts, "a yellow roof please"))  # already yellow


def test_grounding_drops_concepts_nobody_said(facts):
    assert request_mentions("wooden pillars and a red square block", facts) == {
        "color": {"wood", "red"}, "shape": {"square_block"}}
    said_green = ground_predictions([NodePrediction(True, 0.9, {"color": "blue", "affordance": "sheltering", "shape": None})],
                                    "a green roof", facts)
    assert said_green[0].concepts["color"] == "green"  # the only colour said
    nothing = ground_predictions([NodePrediction(True, 0.9, {"color": "blue", "affordance": "flooring", "shape": None})],
                                 "build it one more time", facts)
    assert nothing[0].changed is False


def test_canonical_tags(facts):
    from hiviscont.language.annotate import annotate

    assert annotate("Please build a house with blue walls and a yellow roof.", facts).endswith("| blue pillar yellow roof")
    assert annotate("can you build it with a green top", facts).endswith("| green roof")
    assert annotate("wooden columns this time", facts).endswith("| wood pillar")
    assert annotate("nothing here", facts).endswith("|")


def test_named_leaf_reads_demonstration_sentences_with_colour_and_shape_apart():
    from hiviscont.language.grounding import named_leaf

    facts = DomainFacts.load("house")
    assert named_leaf("The floor starts with a red square tile.", facts) == "red_square_tile"
    assert named_leaf("This long wooden tile is a wall on the left.", facts) == "wood_long_rectangular_tile"
    assert named_leaf("Here goes a green pillar, a short rectangular block that holds things up.",
                      facts) == "green_short_rectangular_block"
    assert named_leaf("Second blue column.", facts) is None  # a colour, no shape: unclear
    assert named_leaf("a red square tile next to a blue curve block", facts) is None  # two objects
