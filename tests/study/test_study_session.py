"""Study sessions: loading, validation, nominal layout, inventory grid."""

from __future__ import annotations

import copy
import itertools
import math
from pathlib import Path

import pytest
import yaml

from hiviscont.paths import sim_assets_dir
from hiviscont.study.geometry import Footprint2D, overlap_depth, rotated_extent
from hiviscont.study.session import (
    INVENTORY_MIN_GAP_M,
    check_entry,
    check_session,
    demonstration_spawn_poses,
    duplicate_ids,
    inventory_layout,
    load_session_entries,
    load_sessions,
    nominal_layout,
    parse_session,
    request_ambiguities,
)
from hiviscont.workcell import DEFAULT_WORKCELL

PUBLIC = sim_assets_dir() / "study"


def public_raw(name: str = "pub-01") -> dict:
    return yaml.safe_load((PUBLIC / f"{name}.yaml").read_text())


def test_every_public_session_loads_and_is_valid():
    entries = load_session_entries([PUBLIC])
    assert [entry.session_id for entry in entries] == [f"pub-0{i}" for i in range(1, 9)]
    for entry in entries:
        check = check_entry(entry)
        assert check.valid, (entry.session_id, check.problems)
        assert check.warnings == ()
    assert duplicate_ids(entries) == []


def test_a_yaml_list_of_sessions_loads_in_order(tmp_path: Path):
    second = public_raw("pub-02")
    (tmp_path / "many.yaml").write_text(yaml.safe_dump([public_raw("pub-01"), second]))
    sessions = load_sessions([tmp_path / "many.yaml"])
    assert [s.id for s in sessions] == ["pub-01", "pub-02"]
    assert sessions[1].demonstration[2].place.yaw_deg == 90.0
    assert sessions[0].demonstration[0].place.relation == "top right"


def test_pub01_nominal_layout_by_hand():
    session = load_sessions([PUBLIC / "pub-01.yaml"])[0]
    nodes = nominal_layout(session)
    at = {node.index: (round(node.x, 6), round(node.y, 6)) for node in nodes}
    # Tile 0.03 x 0.03 top-right of the zero-extent marker: 0.015 + 0.025 on both axes.
    assert at[1] == (0.04, 0.04)
    # Right of node 1: 0.015 + 0.015 + 0.025.
    assert at[2] == (0.095, 0.04)
    # Pillar turned 90 degrees (extent 0.03 x 0.06) on top of node 1: 0.015 + 0.03 + 0.025.
    assert at[3] == (0.04, 0.11)
    assert nodes[3].extent == (0.03, 0.06)
    # Curve block (0.06 x 0.03) on top of the pillar: 0.03 + 0.015 + 0.025 = 0.07.
    assert at[5] == (0.04, 0.18)
    # Right of node 5, both 0.06 long: 0.03 + 0.03 + 0.025.
    assert at[6] == (0.125, 0.18)


def test_spawn_poses_map_the_task_frame_to_the_base_frame():
    session = load_sessions([PUBLIC / "pub-01.yaml"])[0]
    poses = demonstration_spawn_poses(session)
    ox, oy = DEFAULT_WORKCELL.origin_marker_xy
    # Task x (right) is base -y, task y (top) is base +x.
    assert poses[0].x == pytest.approx(ox + 0.04) and poses[0].y == pytest.approx(oy - 0.04)
    assert poses[5].x == pytest.approx(ox + 0.18) and poses[5].y == pytest.approx(oy - 0.125)
    assert poses[0].z == pytest.approx(0.005) and poses[2].z == pytest.approx(0.015)
    # A yaw-90 pillar in the task frame lies along base x (yaw 0 there).
    assert poses[2].yaw == pytest.approx(0.0, abs=1e-9)
    assert poses[0].yaw == pytest.approx(-math.pi / 2)
    for pose in poses:
        assert DEFAULT_WORKCELL.task_area.contains(pose.x, pose.y)
    assert len({pose.name for pose in poses}) == len(poses)


@pytest.mark.parametrize("name", [f"pub-0{i}" for i in range(1, 9)])
def test_inventory_grid_is_seeded_inside_the_pick_area_and_spaced(name: str):
    session = load_sessions([PUBLIC / f"{name}.yaml"])[0]
    items = inventory_layout(session)
    assert [item.object_type for item in items] == list(session.inventory)
    assert items == inventory_layout(session)  # same seed, same layout
    area = DEFAULT_WORKCELL.pick_area
    prints = []
    for item in items:
        from hiviscont.study.geometry import leaf_size
        length, width, _ = leaf_size("house", item.object_type)
        print_ = Footprint2D(item.x, item.y, length, width, item.yaw)
        for cx, cy in print_.corners():
            assert area.contains(cx, cy), (item, cx, cy)
        prints.append(print_)
    for first, second in itertools.combinations(prints, 2):
        ex1, ey1 = first.extent()
        ex2, ey2 = second.extent()
        gap_x = abs(first.x - second.x) - (ex1 + ex2) / 2
        gap_y = abs(first.y - second.y) - (ey1 + ey2) / 2
        assert max(gap_x, gap_y) >= INVENTORY_MIN_GAP_M - 1e-9


def test_inventory_lies_lengthwise_where_it_fits_and_crosswise_only_when_it_must():
    """Lengthwise (yaw 0) shows each object's long side to the pick camera; crosswise is used only
    when no lengthwise grid leaves the minimum gap, or when asked for."""
    raw = public_raw()
    session = parse_session(raw)
    assert {item.yaw for item in inventory_layout(session)} == {0.0}
    assert {round(item.yaw, 6) for item in inventory_layout(session, crosswise=True)} == {round(math.pi / 2, 6)}
    # a pick area 12 cm across holds 9 cm tiles with 2.5 cm gaps only crosswise
    from dataclasses import replace

    from hiviscont.workcell import Area

    narrow = replace(DEFAULT_WORKCELL, pick_area=Area(DEFAULT_WORKCELL.pick_area.centre_xy, (0.12, 0.50)))
    long_tiles = parse_session({**raw, "inventory": ["blue_long_rectangular_tile"] * 3})
    items = inventory_layout(long_tiles, narrow)
    assert {round(item.yaw, 6) for item in items} == {round(math.pi / 2, 6)}
    with pytest.raises(ValueError, match="do not fit"):
        inventory_layout(long_tiles, narrow, crosswise=False)


def test_another_seed_moves_the_inventory():
    raw = public_raw()
    first = inventory_layout(parse_session(raw))
    raw["seed"] = 99
    second = inventory_layout(parse_session(raw))
    assert [(i.x, i.y) for i in first] != [(i.x, i.y) for i in second]


def test_overlapping_layout_is_invalid():
    raw = public_raw()
    # Node 2 placed on top of node 1 lands where node 3 (also on top of node 1) goes.
    raw["demonstration"][1]["place"] = {"reference": 1, "relation": "top"}
    check = check_session(parse_session(raw))
    assert not check.valid
    assert any("overlap" in problem for problem in check.problems), check.problems


def test_unknown_leaf_bad_reference_and_relation_are_reported():
    raw = public_raw()
    raw["demonstration"][0]["object"] = "purple_square_tile"
    raw["demonstration"][2]["place"]["reference"] = 3
    raw["demonstration"][3]["place"]["relation"] = "above"
    problems = check_session(parse_session(raw)).problems
    assert any("unknown house leaf 'purple_square_tile'" in p for p in problems)
    assert any("node 3: reference 3 is not an earlier node" in p for p in problems)
    assert any("node 4: unknown relation 'above'" in p for p in problems)


def test_teach_must_be_novel_and_inventory_must_cover_expected():
    raw = public_raw()
    raw["teach"]["object"] = "blue_square_tile"
    raw["inventory"] = [leaf for leaf in raw["inventory"] if leaf != "green_curve_block"]
    problems = check_session(parse_session(raw)).problems
    assert any("not a study_novel concept" in p for p in problems)
    assert any("missing 2 x green_curve_block" in p for p in problems)


def test_expected_length_must_match_the_demonstration():
    raw = public_raw()
    raw["expected"] = raw["expected"][:-1]
    problems = check_session(parse_session(raw)).problems
    assert any("expected lists 5 types for 6 nodes" in p for p in problems)


def test_request_with_two_indistinguishable_candidates_is_ambiguous():
    raw = public_raw("pub-04")  # "Replace the blue square tiles with the red square block."
    assert request_ambiguities(parse_session(raw)) == []
    raw["inventory"].append("red_square_tile")  # red + flooring too, but the request names "square block"
    assert request_ambiguities(parse_session(raw)) == []
    raw["request"]["say"] = "Build it with red blocks for the floor."  # "block" sets it apart from tiles
    assert request_ambiguities(parse_session(raw)) == []
    raw["request"]["say"] = "Build it with a red floor."
    problems = request_ambiguities(parse_session(raw))
    assert len(problems) == 1 and "red_square_tile" in problems[0]
    assert not check_session(parse_session(raw)).valid


def test_malformed_entries_are_reported_not_raised(tmp_path: Path):
    broken = copy.deepcopy(public_raw())
    del broken["demonstration"][0]["say"]
    (tmp_path / "broken.yaml").write_text(yaml.safe_dump([broken, public_raw("pub-02")]))
    entries = load_session_entries([tmp_path / "broken.yaml"])
    assert [entry.session is None for entry in entries] == [True, False]
    check = check_entry(entries[0])
    assert not check.valid and "missing `say`" in check.problems[0]


def test_overlap_depth_of_oriented_rectangles():
    a = Footprint2D(0.0, 0.0, 0.06, 0.03, 0.0)
    assert overlap_depth(a, Footprint2D(0.055, 0.0, 0.06, 0.03)) == pytest.approx(0.005)
    assert overlap_depth(a, Footprint2D(0.07, 0.0, 0.06, 0.03)) == 0.0
    # A pillar turned 90 degrees, its centre 0.03 right of a's centre: overlaps by 0.015 along x.
    assert overlap_depth(a, Footprint2D(0.03, 0.0, 0.06, 0.03, math.pi / 2)) == pytest.approx(0.015)
    assert rotated_extent(0.06, 0.03, math.pi / 2) == (0.03, 0.06)


@pytest.mark.parametrize("name", [f"pub-0{i}" for i in range(1, 9)])
def test_close_inventory_touches_along_rows_and_leaves_finger_room_between_them(name: str):
    from hiviscont.study.geometry import leaf_size
    from hiviscont.study.session import CLOSE_GAP_RANGE_M, layout_inventory

    session = load_sessions([PUBLIC / f"{name}.yaml"])[0]
    items = layout_inventory(session, inventory="close")
    assert [item.object_type for item in items] == list(session.inventory)
    assert items == layout_inventory(session, inventory="close")
    area = DEFAULT_WORKCELL.pick_area
    prints = [Footprint2D(i.x, i.y, *leaf_size("house", i.object_type)[:2], i.yaw) for i in items]
    assert all(area.contains(x, y) for p in prints for x, y in p.corners())
    touching = 0
    for first, second in itertools.combinations(prints, 2):
        (ex1, ey1), (ex2, ey2) = first.extent(), second.extent()
        gap_x = abs(first.x - second.x) - (ex1 + ex2) / 2
        gap_y = abs(first.y - second.y) - (ey1 + ey2) / 2
        if abs(first.y - second.y) < 1e-9:  # the same row: end to end
            assert gap_x >= CLOSE_GAP_RANGE_M[0] - 1e-9
            touching += gap_x <= CLOSE_GAP_RANGE_M[1] + 1e-9
        else:
            assert gap_y >= INVENTORY_MIN_GAP_M - 1e-9
    assert touching >= len(items) // 2  # most objects have a neighbour within 5 mm
