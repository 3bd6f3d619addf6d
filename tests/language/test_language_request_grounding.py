"""The lexicon's aids to the node classifier: colours said as not wanted, colours taken from another
part, colours said with one part, sides, and parts a request excepts."""

from __future__ import annotations

from hiviscont.language.grounding import (colour_the_rest, compared_roles, excepted_roles, kept_roles, ground_predictions, request_mentions, resolve_relative,
                                          role_colours, role_sides)
from hiviscont.language.node_context import NodePlace, compose
from hiviscont.language.vocabulary import DomainFacts
from hiviscont.tasks.goals import NodePrediction

FACTS = DomainFacts.load("house")
SUMMARY = "floor wood; pillar green; roof blue and yellow"


def context(name: str, row: str, side: str) -> str:
    return compose(name, "", NodePlace(row, side), SUMMARY)


def changed(colour: str, role: str) -> NodePrediction:
    return NodePrediction(True, 0.9, {"color": colour, "affordance": role, "shape": None})


def test_a_colour_said_as_not_wanted_is_not_asked_for():
    assert request_mentions("a green roof this time, not a red one", FACTS)["color"] == {"green"}
    assert request_mentions("don't make the pillars red, make them blue", FACTS)["color"] == {"blue"}
    assert request_mentions("replace the red blocks with blue ones", FACTS)["color"] == {"red", "blue"}
    roof = context("blue curve block", "top", "left")
    (prediction,) = ground_predictions([changed("red", "sheltering")], "a green roof, not red", FACTS, [roof])
    assert prediction.changed and prediction.concepts["color"] == "green"


def test_a_colour_taken_from_another_part_is_written_in():
    roof = context("blue curve block", "top", "left")
    assert resolve_relative("make the roof match the floor", roof, FACTS) == "make the roof wood"
    assert resolve_relative("Give the roof the colour of the pillars.", roof, FACTS) == "Give the roof green."
    assert resolve_relative("same colour for the floor as for the pillars", roof, FACTS) == "for the floor green"
    # a part of two colours, or no part named: left as said
    assert resolve_relative("make the floor match the roof", roof, FACTS) == "make the floor match the roof"
    assert resolve_relative("build it like the last one", roof, FACTS) == "build it like the last one"


def test_colours_sides_and_exceptions_by_part():
    assert role_colours("a wooden floor and a yellow roof", FACTS) == {"flooring": {"wood"}, "sheltering": {"yellow"}}
    assert role_sides("make the left pillar red and the roof blue", FACTS) == {"supporting": {"left"},
                                                                              "sheltering": {None}}
    assert role_sides("the right one in the top row", FACTS)["row:top"] == {"right"}
    assert excepted_roles("make everything red except the roof", FACTS) == {"sheltering"}
    contexts = [context("green short rectangular block", "middle", "left"),
                context("green short rectangular block", "middle", "right"),
                context("blue curve block", "top", "alone")]
    predictions = [changed("red", "supporting"), changed("red", "supporting"), changed("yellow", "sheltering")]
    out = ground_predictions(predictions, "make the left pillar red and the roof yellow", FACTS, contexts)
    assert [p.changed for p in out] == [True, False, True]
    out = ground_predictions(predictions, "make everything red except the roof", FACTS, contexts)
    assert [p.changed for p in out] == [True, True, False]
    # a colour said with another part is not this part's: the roof's colour was said with the roof
    out = ground_predictions([changed("wood", "sheltering")], "a wooden floor and a yellow roof", FACTS, contexts[2:])
    assert out[0].concepts["color"] == "yellow"


def test_a_part_named_only_to_compare_with_stays():
    assert compared_roles("give the roof a yellow colour, not orange as the pillars", FACTS) == {"supporting"}
    assert compared_roles("I want the floor to match the roof", FACTS) == {"sheltering"}
    # joined, not compared; and with no other part named there is nothing to keep
    assert compared_roles("make the floor red as well as the roof", FACTS) == set()
    assert compared_roles("like the floor", FACTS) == set()
    pillar = context("green short rectangular block", "middle", "left")
    floor = context("wood square tile", "bottom", "left")
    predictions = [changed("red", "supporting"), changed("red", "flooring")]
    kept = ground_predictions(predictions, "red pillars please, not wooden like the floor", FACTS, [pillar, floor])
    assert [p.changed for p in kept] == [True, False]


def test_a_colour_by_possessive_is_the_owners():
    floor = context("wood square tile", "bottom", "left")
    # the roof has two colours here: nothing to take
    assert resolve_relative("I'd like the roof's colour on the floor", floor, FACTS) == "I'd like the roof's colour on the floor"
    assert resolve_relative("the pillars' colour for the floor as well", floor, FACTS) == "green for the floor as well"
    # the owner's own colour, with no other part to give it to, stays as said
    assert resolve_relative("the floor's colour is fine", floor, FACTS) == "the floor's colour is fine"


def test_the_rest_takes_the_colour_and_kept_parts_stay():
    contexts = [context("wood square tile", "bottom", "left"), context("green short rectangular block", "middle", "left"),
                context("blue curve block", "top", "alone")]
    unchanged = [NodePrediction(False, 0.2, {"color": None, "affordance": None, "shape": None})] * 3
    out = colour_the_rest(unchanged, "don't touch the floor; all the other parts in red", FACTS, contexts)
    assert [p.changed for p in out] == [False, True, True]
    assert [p.concepts["color"] for p in out[1:]] == ["red", "red"]
    # a part given its own colour keeps it; a part already of the colour does not change
    out = colour_the_rest(unchanged, "a yellow roof, and everything else green", FACTS, contexts)
    assert [p.changed for p in out] == [True, False, False]
    # "the rest stays" gives no colour
    assert colour_the_rest(unchanged, "the rest stays, the roof goes red", FACTS, contexts) == unchanged


def test_a_part_said_with_a_colour_and_side_changes_and_a_named_row_limits_the_change():
    contexts = [context("wood square tile", "bottom", "left"), context("green short rectangular block", "middle", "left"),
                context("green short rectangular block", "middle", "right"), context("blue curve block", "top", "alone")]
    unchanged = [NodePrediction(False, 0.3, {"color": None, "affordance": None, "shape": None})] * 4
    out = ground_predictions(unchanged, "the right pillar in orange, please", FACTS, contexts)
    assert [p.changed for p in out] == [False, False, True, False] and out[2].concepts["color"] == "orange"
    # a part named only to compare with, or already of the colour, is not changed
    out = ground_predictions(unchanged, "a wooden roof like the floor", FACTS, contexts)
    assert [p.changed for p in out] == [False, False, False, True]
    # a row named without a part: nodes of other rows stay, whatever the classifier said
    guesses = [changed("red", "flooring"), changed("red", "supporting"), changed("red", "supporting"),
               changed("red", "sheltering")]
    out = ground_predictions(guesses, "make the highest layer red", FACTS, contexts)
    assert [p.changed for p in out] == [False, False, False, True]


def test_parts_said_to_be_kept_stay_and_match_takes_its_object_first():
    assert kept_roles("don't touch the pillars or the roof, the floor goes yellow", FACTS) == {"supporting",
                                                                                                "sheltering"}
    assert kept_roles("keep the roof but make it red", FACTS) == set()
    assert kept_roles("keep the floor red", FACTS) == set()
    roof = context("blue curve block", "top", "left")
    assert resolve_relative("match the pillars with the floor", roof, FACTS) == "make the pillars wood"
    assert compared_roles("match the pillars with the floor", FACTS) == {"flooring"}
    rows = [context("wood square tile", "bottom", "left"), context("blue curve block", "top", "left")]
    unchanged = [NodePrediction(False, 0.3, {"color": None, "affordance": None, "shape": None})] * 2
    out = ground_predictions(unchanged, "the lowest level in orange", FACTS, rows)
    assert [p.changed for p in out] == [True, False]


def test_what_is_excepted_from_keeping_changes():
    assert excepted_roles("keep all of it apart from the roof, which goes blue", FACTS) == set()
    assert excepted_roles("paint it all orange but not the pillars", FACTS) == {"supporting"}
    assert kept_roles("keep all of it apart from the roof, which goes blue", FACTS) == {"flooring", "supporting"}


def test_but_after_everything_excepts():
    assert excepted_roles("all but the floor in green", FACTS) == {"flooring"}
    contexts = [context("wood square tile", "bottom", "left"), context("blue curve block", "top", "alone")]
    unchanged = [NodePrediction(False, 0.2, {"color": None, "affordance": None, "shape": None})] * 2
    out = ground_predictions(unchanged, "everything but the floor has to be orange", FACTS, contexts)
    assert [p.changed for p in out] == [False, True]
