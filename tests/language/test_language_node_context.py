"""Node contexts: a node's row and side read from the layout, and the structure's colours by role."""

from __future__ import annotations

from hiviscont.language.node_context import (NodePlace, compose, places_from_layout, places_from_positions, split,
                                             structure_summary, summary_colours)
from hiviscont.language.vocabulary import DomainFacts


def test_rows_and_sides_from_a_flat_house_layout():
    # two floor tiles, a standing block beside a cube (centres 1.5 cm apart in y), one roof block
    positions = [(0.0, 0.0), (0.055, 0.0), (0.0, 0.07), (0.055, 0.055), (0.0, 0.14)]
    extents = [(0.03, 0.03), (0.03, 0.03), (0.03, 0.06), (0.03, 0.03), (0.06, 0.03)]
    places = places_from_positions(positions, extents)
    assert places == [NodePlace("bottom", "left"), NodePlace("bottom", "right"), NodePlace("middle", "left"),
                      NodePlace("middle", "right"), NodePlace("top", "alone")]
    # without extents the centres alone decide: 1.5 cm apart is another row
    assert [p.side for p in places_from_positions(positions)[2:4]] == ["alone", "alone"]
    assert places_from_layout([0, 0, 0, 1]) == [NodePlace("bottom", "left"), NodePlace("bottom", "centre"),
                                                NodePlace("bottom", "right"), NodePlace("top", "alone")]
    assert places_from_positions([(0.0, 0.0)]) == [NodePlace("only", "alone")]


def test_structure_summary_and_context_round_trip():
    facts = DomainFacts.load("house")
    summary = structure_summary(["blue_square_tile", "wood_square_tile", "red_short_rectangular_block", None], facts)
    assert summary == "floor blue and wood; pillar red"
    context = compose("blue square tile", "the floor", NodePlace("bottom", "left"), summary)
    head, structure = split(context)
    assert head == "blue square tile. the floor" and structure.startswith("bottom row left")
    assert summary_colours(context) == {"blue", "wood", "red"}
    assert compose("an object", "the roof") == "an object. the roof"  # no place: the sentence alone
