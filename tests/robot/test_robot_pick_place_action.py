"""/robot/pick_place as a ROS 2 action on the running sim_robot: feedback per phase, a result, and
a cancel that stops before the grasp and sends the arm home."""

from __future__ import annotations

import math
import time

import pytest
from ros_helpers import wait_until

pytestmark = pytest.mark.ros


def test_pick_place_action_feedback_result_and_cancel(start_node, ros_context, ros_executor):
    from geometry_msgs.msg import Point
    from hiviscont_msgs.action import PickPlace
    from hiviscont_msgs.msg import Footprint
    from rclpy.action import ActionClient
    from ros_helpers import start_real_time_robot

    robot, node = start_real_time_robot(start_node, ros_context, ros_executor, "pick_place_action_probe",
                                        [("first", 0.46, -0.22), ("second", 0.46, -0.30)])
    client = ActionClient(node, PickPlace, "/robot/pick_place")
    assert client.wait_for_server(timeout_sec=30.0), robot.output()

    def goal(y: float, place_y: float) -> PickPlace.Goal:
        request = PickPlace.Goal(pick_footprint=Footprint(length=0.03, width=0.03, height=0.03), max_attempts=1)
        request.pick_pose.position = Point(x=0.46, y=y, z=0.015)
        request.place_position = Point(x=0.44, y=place_y, z=0.015)
        return request

    phases: list[str] = []
    sent = client.send_goal_async(goal(-0.22, 0.20), feedback_callback=lambda m: phases.append(m.feedback.phase))
    wait_until(sent.done, 30.0, what="goal accepted")
    handle = sent.result()
    assert handle.accepted
    result_future = handle.get_result_async()
    wait_until(result_future.done, 120.0, what=f"pick-and-place result\n{robot.output()[-2000:]}")
    result = result_future.result().result
    assert result.success and result.attempts == 1, result.message
    assert math.dist((result.placed_pose.position.x, result.placed_pose.position.y), (0.44, 0.20)) < 0.005
    for phase in ("checking_place", "approaching", "grasping", "lifting", "transporting", "placing", "releasing",
                  "homing"):
        assert phase in phases, phases
    assert phases.index("approaching") < phases.index("placing") < phases.index("homing")

    # cancel right away: the arm never grasps, the goal ends cancelled with the reason
    phases.clear()
    sent = client.send_goal_async(goal(-0.30, 0.27), feedback_callback=lambda m: phases.append(m.feedback.phase))
    wait_until(sent.done, 30.0, what="second goal accepted")
    handle = sent.result()
    cancel = handle.cancel_goal_async()
    wait_until(cancel.done, 30.0, what="cancel answered")
    result_future = handle.get_result_async()
    wait_until(result_future.done, 60.0, what="cancelled result")
    outcome = result_future.result()
    assert outcome.result.failure_reason == "cancelled", outcome.result.message
    assert "grasping" not in phases
    time.sleep(0.2)
    assert robot.alive(), robot.output()
