"""A finished build changed by "... instead" through the running graph: only the node the
sentence changes is taken down and built again; the rest of the structure does not move."""

from __future__ import annotations

import math
import time

import pytest

from graph_session import demonstrate, floor_and_pillar, lay_out_inventory, load, start_graph
from hiviscont.study.session import InventoryItem
from hiviscont.workcell import DEFAULT_WORKCELL

pytestmark = [pytest.mark.ros, pytest.mark.slow]

SESSION = floor_and_pillar("revision-test", 11, "blue_square_tile", ["blue_square_tile", "red_short_rectangular_block"])


def test_a_change_after_the_build_rebuilds_only_the_changed_node(start_node, tmp_path):
    from hiviscont_tasks.study_client import RosStudyGraph

    session, plan = load(SESSION, tmp_path)
    # a tiny memory ranks objects poorly: any object may do, this is about what moves
    nodes = start_graph(start_node, tmp_path, [session.teach.object_type],
                        ["choice_threshold:=0.0", "ask_margin:=0.0", "answer_timeout_s:=5.0",
                         "correction_window_s:=0.5", "dialogue:=true", "node_classifier:=lexical"])
    logs = lambda: "\n".join(n.output()[-3000:] for n in nodes)  # noqa: E731
    driver = RosStudyGraph("revision_test")
    try:
        driver.wait_until_ready(180.0, model="hull")
        demonstrate(driver, session, plan)
        lay_out_inventory(driver, plan)
        first = driver.request_build(session.request_say, 240.0)
        assert first.state == "succeeded", (first, logs())
        in_task = lambda: {p.name: p for p in driver.ground_truth()  # noqa: E731
                           if DEFAULT_WORKCELL.task_area.contains(p.x, p.y)}
        before = in_task()
        assert len(before) == 2, before
        floor = min(before.values(), key=lambda p: p.z)  # the tile: 1 cm tall against the block's 3 cm
        pillar = next(p for p in before.values() if p.name != floor.name)
        # a free spot of the pick area, away from where the removed tile will be put back
        cx, cy = DEFAULT_WORKCELL.pick_area.centre_xy
        spots = [(cx + dx, cy + dy) for dx in (-0.09, 0.09) for dy in (-0.1, 0.1)]
        x, y = max(spots, key=lambda s: min(math.dist(s, (i.x, i.y)) for i in plan.inventory))

        driver.spawn([InventoryItem(name="yellow_tile", object_type="yellow_square_tile", x=x, y=y, z=0.005, yaw=0.0)])
        time.sleep(0.3)
        again = driver.request_build("Make the floor yellow instead.", 240.0)
        assert again.state == "succeeded", (again, logs())
        assert "changed node(s) 1" in again.message, again.message
        after = in_task()
        assert set(after) == {pillar.name, "yellow_tile"}, (before, after)  # the floor replaced
        moved = after[pillar.name]
        assert math.dist((moved.x, moved.y), (pillar.x, pillar.y)) < 0.002  # the pillar stayed
        back = next(p for p in driver.ground_truth() if p.name == floor.name)
        assert DEFAULT_WORKCELL.pick_area.contains(back.x, back.y)  # taken back to where it came from
    finally:
        driver.close()
