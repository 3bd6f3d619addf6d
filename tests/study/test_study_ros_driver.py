"""The study's rclpy driver against the real simulator node (sim_robot started with `ros2 run`)."""

from __future__ import annotations

import importlib.util

import pytest

from hiviscont.paths import sim_assets_dir
from hiviscont.study.scoring import score_build
from hiviscont.study.session import load_sessions, plan_session

pytestmark = pytest.mark.ros

SIM_SERVICES = ["/sim/reset", "/sim/spawn_objects", "/sim/remove_objects", "/sim/ground_truth"]


def sim_robot_available() -> bool:
    return importlib.util.find_spec("hiviscont_robot.sim_robot_node") is not None


@pytest.mark.skipif(not sim_robot_available(), reason="hiviscont_robot.sim_robot_node has not landed")
def test_driver_spawns_the_demonstration_and_reads_ground_truth(start_node):
    from hiviscont_tasks.study_client import RosStudyGraph

    sim = start_node("hiviscont_robot", "sim_robot", "--ros-args", "-p", "real_time_factor:=0.0")
    session = load_sessions([sim_assets_dir() / "study" / "pub-01.yaml"])[0]
    plan = plan_session(session)
    graph = RosStudyGraph("study_driver_test")
    try:
        graph.wait_for_services(SIM_SERVICES, timeout_s=90.0)
        graph.reset(session.seed)
        for pose in plan.demonstration:
            graph.spawn([pose])
        assert graph.wait_fresh_frames(frames=1, timeout_s=10.0), "no camera_info from sim_robot"
        graph.spawn(plan.inventory)
        truth = graph.ground_truth()
        assert sorted(o.name for o in truth) == sorted([p.name for p in plan.demonstration]
                                                       + [i.name for i in plan.inventory])
        score = score_build(session, truth)
        assert all(node.position_error_m < 0.003 for node in score.nodes)
        # the figures' picture of the task area, taken again and again without disturbing the graph
        for _ in range(3):
            photo = graph.camera_image("task_camera")
            assert photo is not None and photo.shape == (480, 640, 3) and photo.std() > 5
        assert graph.camera_image("pick_camera") is None  # only the task camera is kept for pictures
        assert graph.wait_fresh_frames(frames=1, timeout_s=10.0)
        assert score.node_accuracy == pytest.approx(4 / 6)  # the demonstration, not yet the green roof
        graph.remove_all()
        assert graph.ground_truth() == []
    finally:
        graph.close()
        assert sim.alive(), sim.output()[-2000:]
