"""The house and zoo hierarchies match the spec (and the paper's concept counts)."""

from __future__ import annotations

import pytest

from hiviscont.domains.hierarchy import HAS_AFFORDANCE, HAS_COLOR, IS_A, load_domain


def test_house_counts_and_relations() -> None:
    house = load_domain("house")
    assert len(house.concepts) == 40
    assert len(house.leaves) == 31
    assert len(set(house.concepts)) == 40
    assert house.summary()["concept_types"] == {"object": 31, "color": 6, "affordance": 3}
    rels = {(r.relation, r.target) for r in house.relations_of("green_curve_block")}
    assert rels == {(HAS_COLOR, "green"), (HAS_AFFORDANCE, "sheltering")}
    assert set(house.parents("red_square_tile")) == {"red", "flooring"}
    assert house.depth("green") == 0 and house.depth("green_curve_block") == 1
    assert house.is_leaf("wood_square_block") and not house.is_leaf("wood")
    assert house.concept_type("supporting") == "affordance"
    assert house.natural_name("green_curve_block") == "green curve block"
    assert house.concept_for_name("Green curve block") == "green_curve_block"
    assert len(house.leaves_of("blue")) == 6
    assert len(house.leaves_of("sheltering")) == 4
    assert sum(len(house.leaves_of(c)) for c in ("flooring", "sheltering", "supporting")) == 31
    assert house.applies("wood", "wood_long_rectangular_tile")
    assert not house.applies("red", "wood_long_rectangular_tile")
    # every leaf has exactly one colour and one affordance
    for leaf in house.leaves:
        kinds = sorted(r.relation for r in house.relations_of(leaf))
        assert kinds == [HAS_AFFORDANCE, HAS_COLOR]


def test_zoo_counts_and_is_a_to_every_ancestor() -> None:
    zoo = load_domain("zoo")
    assert len(zoo.concepts) == 34
    assert len(zoo.leaves) == 28
    assert set(zoo.non_leaves) == {"living_thing", "animal", "land_animal", "ocean_animal",
                                   "plant", "block"}
    assert [r.target for r in zoo.relations_of("seal")] == ["ocean_animal", "animal", "living_thing"]
    assert all(r.relation == IS_A for r in zoo.relations)
    assert zoo.depth("tiger") == 3 and zoo.depth("blue_flora") == 2
    assert zoo.depth("red_short_rectangular_block") == 1 and zoo.depth("block") == 0
    assert zoo.concept_type("tiger") == "leaf" and zoo.concept_type("animal") == "non_leaf"
    assert zoo.depth_level("tiger") == "depth_3"
    assert len(zoo.leaves_of("land_animal")) == 14
    assert len(zoo.leaves_of("living_thing")) == 22
    assert set(zoo.descendants("animal")) >= {"land_animal", "ocean_animal", "seal"}
    assert zoo.natural_name("hammerhead") == "hammerhead shark"


def test_unknown_names_raise() -> None:
    with pytest.raises(KeyError):
        load_domain("garden")
    with pytest.raises(KeyError):
        load_domain("house").parents("purple_block")
