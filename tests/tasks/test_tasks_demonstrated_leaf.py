"""Naming the demonstrated object: the person's words, then footprint and learner for the rest."""

from hiviscont.language.vocabulary import DomainFacts
from hiviscont.tasks.demonstration import demonstrated_leaf
from hiviscont.tasks.scene_graph import Footprint

FACTS = DomainFacts.load("house")
SHORT_BLOCK = Footprint(length=0.0594, width=0.0292, height=0.03)
SQUARE_TILE = Footprint(length=0.0298, width=0.0287, height=0.01)


def test_a_named_object_is_taken_as_said_even_if_the_learner_disagrees():
    def rank(candidates):  # a learner that would overrule the sentence must not be asked
        raise AssertionError("the learner was asked about a named object")

    assert demonstrated_leaf("First a yellow square block, it is the base.", SHORT_BLOCK, FACTS, rank) == "yellow_square_block"
    assert demonstrated_leaf("This long wooden tile is a wall on the left.", None, FACTS, rank) == "wood_long_rectangular_tile"


def test_colour_role_and_footprint_name_an_object_the_sentence_leaves_unnamed():
    assert demonstrated_leaf("Second blue column.", SHORT_BLOCK, FACTS) == "blue_short_rectangular_block"
    assert demonstrated_leaf("Then a second wooden tile for the floor.", SQUARE_TILE, FACTS) == "wood_square_tile"


def test_the_learner_ranks_what_remains_and_unknown_leaves_are_skipped():
    asked = []

    def rank(candidates):
        asked.append(list(candidates))
        return {"red_square_tile": 0.2, "red_square_block": 0.7}  # red_short_... unknown to the server

    # "the red one" with no footprint: every red leaf remains, the learner picks among known ones
    assert demonstrated_leaf("And the red one.", None, FACTS, rank) == "red_square_block"
    assert all(FACTS.leaf_color[c] == "red" for c in asked[0])
    assert demonstrated_leaf("And the red one.", None, FACTS, lambda c: {}) is None
    assert demonstrated_leaf("And the red one.", None, FACTS) is None
