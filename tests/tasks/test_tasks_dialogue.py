"""Reading answers and corrections, and resolving "which one" against the objects in view."""

from __future__ import annotations

import pytest

from hiviscont.language.vocabulary import DomainFacts
from hiviscont.tasks.dialogue import (Candidate, close_call, correction_kind, describe, parse_answer,
                                      resolve_selection, unsure_change)
from hiviscont.tasks.scene_graph import Footprint
from hiviscont.workcell import DEFAULT_WORKCELL

FACTS = DomainFacts.load("house")
TILE = Footprint(0.03, 0.03, 0.01)
CUBE = Footprint(0.03, 0.03, 0.03)
ARCH = Footprint(0.06, 0.03, 0.03)


def scene() -> list[Candidate]:
    # task frame: x right, y top
    return [Candidate("a", (0.10, 0.50), TILE, {"green": 0.95, "yellow": 0.02, "flooring": 0.9}),
            Candidate("b", (0.20, 0.50), CUBE, {"green": 0.90, "yellow": 0.05, "flooring": 0.9}),
            Candidate("c", (0.30, 0.60), ARCH, {"green": 0.03, "yellow": 0.97, "flooring": 0.1})]


@pytest.mark.parametrize("text, field, value", [
    ("yes please", "yes", True), ("nope, keep it", "no", True), ("any of them is fine", "any", True),
    ("just skip it", "skip", True), ("STOP!", "stop", True), ("the second one", "ordinal", 1),
    ("the one nearest me", "position", "nearest_person"), ("the top left one", "position", "top_left"),
    ("the green one", "concepts", ("green",)), ("the yellow curve block", "concepts", ("yellow", "yellow_curve_block")),
    ("the flat square", "shape", "square_tile"), ("the red square tiles, not the cubes", "shape", "square_tile"),
    ("no, the green one", "concepts", ("green",)),
])
def test_answers_are_read(text, field, value):
    assert getattr(parse_answer(text, FACTS), field) == value


def test_nonsense_selects_nothing_and_says_nothing():
    answer = parse_answer("purple monkey dishwasher", FACTS)
    assert not (answer.selects or answer.yes or answer.no or answer.any or answer.skip or answer.stop)


@pytest.mark.parametrize("text, kind", [("no, not that one", "reject"), ("wrong one!", "reject"), ("no no, put that back", "reject"),
                                        ("stop", "stop"), ("make the roof blue instead", "revise"),
                                        ("build a house", None)])
def test_corrections_are_recognised(text, kind):
    assert correction_kind(text) == kind


def test_when_to_ask():
    assert close_call(0.9, 0.8, 0.2) and not close_call(0.9, 0.5, 0.2)
    assert unsure_change(0.55, 0.15) and not unsure_change(0.9, 0.15)


def test_colour_then_shape_then_position_narrow_the_choice():
    objects = scene()
    assert resolve_selection(parse_answer("the yellow one", FACTS), objects, FACTS).ids == ("c",)
    green = resolve_selection(parse_answer("the green one", FACTS), objects, FACTS)
    assert set(green.ids) == {"a", "b"}  # still ambiguous: the robot asks again
    assert resolve_selection(parse_answer("the green square tile", FACTS),
                             [Candidate(c.id, c.task_xy, c.footprint, {**c.scores, "green_square_tile": 0.0})
                              for c in objects], FACTS).ids == ("a",)  # shape from the footprint
    assert resolve_selection(parse_answer("the green one on the right", FACTS), objects, FACTS).ids == ("b",)
    assert resolve_selection(parse_answer("the second one", FACTS), objects, FACTS, listed=("b", "a")).ids == ("a",)
    assert resolve_selection(parse_answer("the blue one", FACTS), objects, FACTS).ids  # no blue score: not filtered
    assert not resolve_selection(parse_answer("the curve block", FACTS), objects[:2], FACTS).ids


def test_nearest_me_is_measured_from_the_person():
    near, far = DEFAULT_WORKCELL.base_to_task(0.35, 0.3), DEFAULT_WORKCELL.base_to_task(0.60, -0.35)
    objects = [Candidate("far", far, CUBE), Candidate("near", near, CUBE)]
    assert resolve_selection(parse_answer("the one closest to me", FACTS), objects, FACTS).ids == ("near",)
    assert resolve_selection(parse_answer("the one farthest from me", FACTS), objects, FACTS).ids == ("far",)


def test_descriptions_name_colour_shape_and_place():
    objects = scene()
    assert describe(objects[0], objects[:2], FACTS) == "the green square tile on the left"
    assert describe(objects[1], objects[:2], FACTS) == "the green square block on the right"
    assert describe(objects[2], (), FACTS) == "the yellow one"  # 6 x 3 x 3 cm fits two shapes
