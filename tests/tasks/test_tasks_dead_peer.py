"""A caller learns within seconds (1.7 s in the reliability benchmark) that the server it waits on died (kill -9 mid-call), not at its
timeout: Fast DDS's short lease (scripts/fastdds.xml) and call_service watching the graph."""

from __future__ import annotations

import os
import signal
import threading
import time

import pytest

pytestmark = pytest.mark.ros


def test_pick_place_caller_learns_of_a_killed_robot_within_seconds(ros_context, ros_executor, start_node):
    from geometry_msgs.msg import Point
    from hiviscont_msgs.msg import Footprint
    from hiviscont_msgs.srv import PickPlace
    from ros_helpers import start_real_time_robot

    from hiviscont_tasks.service_calls import ServiceCallError, call_service

    robot, node = start_real_time_robot(start_node, ros_context, ros_executor, "dead_peer_probe", [("b", 0.45, -0.25)])
    pick_place = node.create_client(PickPlace, "/robot/pick_place")
    request = PickPlace.Request(pick_footprint=Footprint(length=0.03, width=0.03, height=0.03), max_attempts=1)
    request.pick_pose.position = Point(x=0.45, y=-0.25, z=0.015)
    request.place_position = Point(x=0.45, y=0.2, z=0.015)
    outcome = {}

    def caller():
        try:
            call_service(pick_place, request, 120.0)
            outcome["error"] = None
        except ServiceCallError as error:
            outcome["error"] = str(error)
        outcome["at"] = time.monotonic()

    thread = threading.Thread(target=caller, daemon=True)
    thread.start()
    time.sleep(1.5)  # the arm is moving (a cycle takes about 5 s at real time)
    killed_at = time.monotonic()
    os.killpg(robot.process.pid, signal.SIGKILL)
    thread.join(timeout=30.0)
    assert "at" in outcome, "the caller was still waiting 30 s after the robot died"
    assert outcome["error"] and "left the graph" in outcome["error"], outcome
    assert outcome["at"] - killed_at < 5.0, outcome["at"] - killed_at  # the call timeout is 120 s
