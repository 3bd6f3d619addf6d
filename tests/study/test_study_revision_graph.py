"""A finished build changed by "... instead" through the running graph: only the node the
sentence changes is taken down and built again; the rest of the structure does not move."""

from __future__ import annotations

import math
import time

import pytest
import yaml

from hiviscont.study.session import load_sessions, plan_session
from hiviscont.workcell import DEFAULT_WORKCELL

pytestmark = [pytest.mark.ros, pytest.mark.slow]

SESSION = {
    "id": "revision-test", "domain": "house", "seed": 11,
    "demonstration": [
        {"object": "blue_square_tile", "place": {"reference": 0, "relation": "top right"},
         "say": "A blue square tile for the floor."},
        {"object": "red_short_rectangular_block", "place": {"reference": 1, "relation": "top", "yaw": 90},
         "say": "A red short rectangular block as a pillar."}],
    "teach": {"object": "green_curve_block", "say": "This is a green curve block, it is a green roof."},
    "request": {"say": "Build the same thing again."},
    "inventory": ["blue_square_tile", "red_short_rectangular_block"],
    "expected": ["blue_square_tile", "red_short_rectangular_block"],
}


def test_a_change_after_the_build_rebuilds_only_the_changed_node(start_node, tmp_path):
    import torch

    from hiviscont.concepts.memories import train_memory
    from hiviscont.concepts.training import load_config
    from hiviscont_tasks.study_client import RosStudyGraph

    torch.set_num_threads(1)
    (tmp_path / "session.yaml").write_text(yaml.safe_dump(SESSION))
    session = load_sessions([tmp_path / "session.yaml"])[0]
    plan = plan_session(session)
    memory = train_memory("house", ("hull",), load_config("tiny"), tmp_path / "mem", [session.teach.object_type],
                          progress=False)["hull"]
    nodes = [start_node("hiviscont_robot", "sim_robot", "--ros-args", "-p", "real_time_factor:=0.0"),
             start_node("hiviscont_perception", "perception", "--ros-args", "-p", "max_stamp_skew_s:=5.0"),
             # a tiny memory ranks objects poorly: any object may do, this is about what moves
             start_node("hiviscont_tasks", "task_node", "--ros-args", "-p", "choice_threshold:=0.0",
                        "-p", "ask_margin:=0.0", "-p", "answer_timeout_s:=5.0", "-p", "correction_window_s:=0.5",
                        "-p", "dialogue:=true",
                        "-p", "node_classifier:=lexical"),
             start_node("hiviscont_concepts", "concept_server", "--ros-args", "-p", f"memory_path:={memory}",
                        "-p", "model:=hull")]
    logs = lambda: "\n".join(n.output()[-3000:] for n in nodes)  # noqa: E731
    driver = RosStudyGraph("revision_test")
    try:
        driver.wait_until_ready(180.0, model="hull")
        driver.reset(session.seed)
        driver.start_demonstration()
        for index, (pose, step) in enumerate(zip(plan.demonstration, session.demonstration), start=1):
            driver.spawn([pose])
            time.sleep(0.3)
            driver.say(step.say)
            driver.wait_scene_graph_nodes(index, 90.0)
        driver.finish_demonstration()
        driver.remove_all()
        driver.spawn(plan.inventory)
        time.sleep(0.3)
        first = driver.request_build(session.request_say, 240.0)
        assert first.state == "succeeded", (first, logs())
        in_task = lambda: {p.name: p for p in driver.ground_truth()  # noqa: E731
                           if DEFAULT_WORKCELL.task_area.contains(p.x, p.y)}
        before = in_task()
        assert len(before) == 2, before
        floor = min(before.values(), key=lambda p: p.z)  # the tile: 1 cm tall against the block's 3 cm
        pillar = next(p for p in before.values() if p.name != floor.name)
        from hiviscont.study.session import InventoryItem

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
