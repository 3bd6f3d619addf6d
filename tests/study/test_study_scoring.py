"""Scoring hand-made ground truths, model comparison statistics, the table and the picture."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from hiviscont.paths import sim_assets_dir
from hiviscont.study.figures import draw_session
from hiviscont.study.scoring import (
    PlacedObject,
    SessionRecord,
    compare_models,
    markdown_table,
    mean_std,
    record_from_score,
    score_build,
    summarise_model,
    to_task_objects,
    wilcoxon_signed_rank,
)
from hiviscont.study.session import demonstration_spawn_poses, inventory_layout, load_sessions, nominal_layout
from hiviscont.workcell import DEFAULT_WORKCELL

PUBLIC = sim_assets_dir() / "study"


@pytest.fixture(scope="module")
def pub01():
    return load_sessions([PUBLIC / "pub-01.yaml"])[0]


def perfect_build(session) -> list[PlacedObject]:
    """The expected structure exactly at the nominal layout, plus leftovers in the pick area."""
    built = [PlacedObject(f"built{p.name}", expected, p.x, p.y, p.yaw)
             for p, expected in zip(demonstration_spawn_poses(session), session.expected)]
    leftovers = [PlacedObject(i.name, i.object_type, i.x, i.y, i.yaw) for i in inventory_layout(session)]
    return built + leftovers[:3]


def moved(item: PlacedObject, dx_task: float = 0.0, dy_task: float = 0.0) -> PlacedObject:
    # Task x is base -y, task y is base +x.
    return dataclasses.replace(item, x=item.x + dy_task, y=item.y - dx_task)


def test_perfect_build_succeeds(pub01):
    score = score_build(pub01, perfect_build(pub01))
    assert score.success and score.node_accuracy == 1.0
    assert score.built == list(pub01.expected)
    assert all(node.position_error_m < 1e-9 for node in score.nodes)
    assert score.overlaps == [] and score.unmatched_placed == []


def test_a_wrong_type_costs_one_node_and_the_success(pub01):
    build = perfect_build(pub01)
    build[4] = dataclasses.replace(build[4], object_type="yellow_curve_block")  # the unchanged roof colour
    score = score_build(pub01, build)
    assert score.node_accuracy == pytest.approx(5 / 6)
    assert not score.success
    assert score.built[4] == "yellow_curve_block"
    assert "node 5: yellow_curve_block instead of green_curve_block" in score.failure_reasons()


def test_a_displaced_node_fails_but_keeps_its_type(pub01):
    build = perfect_build(pub01)
    build[5] = moved(build[5], dx_task=0.04)  # last roof block 4 cm too far right
    score = score_build(pub01, build)
    assert score.node_accuracy == 1.0 and not score.success
    assert score.nodes[5].position_error_m == pytest.approx(0.04)
    assert not score.nodes[5].position_ok and all(n.position_ok for n in score.nodes[:5])


def test_positions_are_relative_to_the_reference_as_built(pub01):
    # The whole house 2 cm to the right: node 1 is 2 cm off the marker, every other node is exact.
    build = [moved(item, dx_task=0.02) if item.name.startswith("built") else item
             for item in perfect_build(pub01)]
    score = score_build(pub01, build)
    assert score.success
    assert score.nodes[0].position_error_m == pytest.approx(0.02)
    assert max(n.position_error_m for n in score.nodes[1:]) < 1e-9


def test_an_overlapping_footprint_fails(pub01):
    build = perfect_build(pub01)
    # A stray tile 5 mm beside node 1 along x would only touch; 0.02 m away it overlaps by 1 cm.
    first = build[0]
    stray = moved(dataclasses.replace(first, name="stray", object_type="green_square_tile"), dx_task=-0.02)
    score = score_build(pub01, build + [stray])
    assert score.node_accuracy == 1.0 and not score.success
    assert len(score.overlaps) == 1 and score.overlaps[0][2] == pytest.approx(0.01)
    assert score.unmatched_placed == ["stray"]
    # Overlapping by 4 mm is within the tolerance.
    grazing = moved(dataclasses.replace(first, name="stray", object_type="green_square_tile"), dx_task=-0.026)
    assert score_build(pub01, build + [grazing]).success


def test_a_missing_node_is_not_stolen_from_its_neighbour(pub01):
    build = perfect_build(pub01)
    del build[0]  # no floor tile at node 1
    score = score_build(pub01, build)
    assert score.built[0] is None and score.built[1:] == list(pub01.expected[1:])
    assert score.node_accuracy == pytest.approx(5 / 6) and not score.success


def test_only_objects_in_the_task_area_count(pub01):
    placed = to_task_objects(pub01, perfect_build(pub01))
    assert len(placed) == 6
    # The yaw of a placed object comes back in the task frame: pillars stand at 90 degrees.
    assert abs(math.cos(placed[2].footprint.yaw)) < 1e-9


def test_wilcoxon_edge_cases():
    ties = wilcoxon_signed_rank([1.0, 0.5, 1.0], [1.0, 0.5, 1.0])
    assert ties["p_value"] is None and ties["statistic"] is None and "zero" in ties["note"]
    assert wilcoxon_signed_rank([], [])["note"].startswith("no paired sessions")
    one = wilcoxon_signed_rank([1.0, 1.0, 1.0], [1.0, 1.0, 0.0])
    assert one["n_nonzero"] == 1 and one["p_value"] == pytest.approx(1.0)
    clear = wilcoxon_signed_rank([1.0] * 8, [0.0] * 7 + [1.0])
    assert clear["statistic"] == 0.0 and clear["p_value"] == pytest.approx(2 / 2 ** 7)
    with pytest.raises(ValueError):
        wilcoxon_signed_rank([1.0], [1.0, 0.0])


def records(successes, accuracies, prefix="s"):
    return [SessionRecord(f"{prefix}{i}", bool(s), a, [], []) for i, (s, a) in enumerate(zip(successes, accuracies))]


def test_summary_table_matches_the_paper_format():
    # 18 sessions with 9 successes: the paper's 50.00 +- 51.45 (sample std).
    hiviscont = records([1] * 9 + [0] * 9, [1.0] * 9 + [0.625] * 9)
    falcon = records([1] * 3 + [0] * 15, [0.5] * 18)
    summaries = {"hiviscont": summarise_model(hiviscont), "falcon": summarise_model(falcon)}
    assert summaries["hiviscont"]["success_rate"] == 0.5
    assert summaries["hiviscont"]["success_rate_std"] == pytest.approx(0.5145, abs=1e-4)
    tests = compare_models({"hiviscont": hiviscont, "falcon": falcon})
    assert [t["metric"] for t in tests] == ["node_accuracy", "success"]
    table = markdown_table(summaries, tests)
    assert "| Metrics | Hi-Viscont | FALCON |" in table
    assert "| Success Rate(%) | $50.00\\pm51.45$ | $16.67\\pm38.35$ |" in table
    assert "Wilcoxon signed-rank, Hi-Viscont vs FALCON, success over 18 sessions" in table
    assert mean_std([0.5]) == (0.5, 0.0)


def test_record_and_picture(pub01, tmp_path):
    build = perfect_build(pub01)
    build[4] = dataclasses.replace(build[4], object_type="yellow_curve_block")
    score = score_build(pub01, build)
    record = record_from_score(score, wall_s=1.5)
    payload = record.to_json()
    assert payload["node_accuracy"] == pytest.approx(5 / 6) and payload["built"][4] == "yellow_curve_block"
    path = draw_session(pub01, nominal_layout(pub01), to_task_objects(pub01, build), score, "hiviscont",
                        tmp_path / "pub-01_hiviscont.png")
    assert path.exists() and path.stat().st_size > 10_000
    assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_picture_with_the_task_camera_frame(pub01, tmp_path):
    """With the camera's frame the figure gets a third panel: wider, and the frame's pixels in it."""
    import cv2

    build = perfect_build(pub01)
    score = score_build(pub01, build)
    photo = np.zeros((480, 640, 3), np.uint8)
    photo[100:380, 200:440] = (255, 0, 255)  # a magenta patch no schematic colour has
    plain = draw_session(pub01, nominal_layout(pub01), to_task_objects(pub01, build), score, "hull",
                         tmp_path / "plain.png")
    framed = draw_session(pub01, nominal_layout(pub01), to_task_objects(pub01, build), score, "hull",
                          tmp_path / "framed.png", photo=photo)
    plain_image, framed_image = cv2.imread(str(plain)), cv2.imread(str(framed))
    assert framed_image.shape[1] > 1.3 * plain_image.shape[1]
    magenta = (framed_image[:, :, 0] > 200) & (framed_image[:, :, 1] < 60) & (framed_image[:, :, 2] > 200)
    assert magenta[:, 2 * framed_image.shape[1] // 3:].sum() > 10_000 and not magenta[:, :framed_image.shape[1] // 2].any()
