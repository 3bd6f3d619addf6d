"""The teaching-description parser on study-style and informal speech."""

from __future__ import annotations

import pytest

from hiviscont.language.description import parse_concept_name, parse_description, parse_teaching


def relations(text: str, domain: str = "house") -> set[tuple[str, str]]:
    return set(parse_description(text, domain))


@pytest.mark.parametrize(
    ("text", "name", "expected"),
    [
        ("This is a green curve block. It is green and it has the property of sheltering, so it can be a roof.",
         "green_curve_block", {("has_color", "green"), ("has_affordance", "sheltering")}),
        ("this is a green curve block it is green and it shelters like a roof",
         "green_curve_block", {("has_color", "green"), ("has_affordance", "sheltering")}),
        ("This is a wood short rectangular block. It is made of wood and it is used for supporting, like a pillar.",
         "wood_short_rectangular_block", {("has_color", "wood"), ("has_affordance", "supporting")}),
        ("This is a red square block. Its color is red and it has the property of flooring.",
         "red_square_block", {("has_color", "red"), ("has_affordance", "flooring")}),
        ("Here is a yellow short rectangular tile. It is yellow and can support things.",
         "yellow_short_rectangular_tile", {("has_color", "yellow"), ("has_affordance", "supporting")}),
        ("This one is an orange square tile. It is orange and you can use it for flooring.",
         "orange_square_tile", {("has_color", "orange"), ("has_affordance", "flooring")}),
    ],
)
def test_study_teaching_sentences(text, name, expected):
    parsed = parse_teaching(text, "house")
    assert parsed.name == name
    assert set(parsed.relations) == expected


def test_informal_speech_fillers_and_synonyms():
    text = "um so this is uh a wooden short rectangular block its like made of wood and you know it holds up the roof"
    assert relations(text) == {("has_color", "wood"), ("has_affordance", "supporting")}
    assert parse_concept_name(text, "house") == "wood_short_rectangular_block"
    assert relations("ok this one goes on top its a cover for the house") == {("has_affordance", "sheltering")}
    assert relations("COLUMN. Blue!!") == {("has_color", "blue"), ("has_affordance", "supporting")}
    assert relations("it's the foundation, the base") == {("has_affordance", "flooring")}
    # a speech recogniser's homophone inside an object name
    assert parse_concept_name("this is a would square tile", "house") == "wood_square_tile"


def test_several_relations_negation_and_plurals():
    assert relations("it is not red but green and it can be a wall") == {
        ("has_color", "green"), ("has_affordance", "supporting")}
    assert relations("these are pillars, columns really, and they are yellow") == {
        ("has_color", "yellow"), ("has_affordance", "supporting")}
    assert relations("it can't be used as a roof, it is a floor") == {("has_affordance", "flooring")}


def test_same_as_forms():
    assert relations("this one is the same color as the yellow curve block and it can be used as a pillar") == {
        ("has_color", "yellow"), ("has_affordance", "supporting")}
    assert relations("it is the same as the yellow curve block but green") == {
        ("has_color", "green"), ("has_affordance", "sheltering")}
    assert relations("it does the same job as the blue square tile") == {("has_affordance", "flooring")}


def test_zoo_is_a_with_ancestors():
    assert parse_description("This is a tiger, a kind of land animal", "zoo") == [
        ("is_a", "land_animal"), ("is_a", "animal"), ("is_a", "living_thing")]
    assert relations("this is a seal it lives in the ocean", "zoo") == {
        ("is_a", "ocean_animal"), ("is_a", "animal"), ("is_a", "living_thing")}
    assert relations("this is a whale its the same kind of animal as a dolphin", "zoo") >= {
        ("is_a", "ocean_animal"), ("is_a", "animal"), ("is_a", "living_thing")}
    assert parse_concept_name("this is a hammerhead shark", "zoo") == "hammerhead"
    assert parse_description("", "zoo") == []
