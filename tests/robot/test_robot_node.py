"""The sim_robot node: bad inputs are answered with errors and the node keeps serving."""

from __future__ import annotations

import math
import time

import pytest

from ros_helpers import wait_until

pytestmark = pytest.mark.ros


def call(node, client, request, timeout=60.0):
    assert client.wait_for_service(timeout_sec=30.0), f"{client.srv_name} not available"
    future = client.call_async(request)
    deadline = time.monotonic() + timeout
    while not future.done() and time.monotonic() < deadline:
        time.sleep(0.02)
    assert future.done(), f"{client.srv_name} did not answer within {timeout}s"
    return future.result()


def test_node_answers_bad_inputs_and_keeps_serving(start_node, ros_context, ros_executor):
    from geometry_msgs.msg import Point, Pose, PoseStamped
    from hiviscont_msgs.msg import Footprint, ObjectState
    from hiviscont_msgs.srv import GetCameraPose, GetGroundTruth, PickPlace, RemoveObjects, SpawnObjects
    from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
    from sensor_msgs.msg import CameraInfo, JointState

    # Paced at real time so that the pick-place below lasts seconds of wall clock on any machine: the busy
    # refusals and the ground-truth answer during motion are then checked while the arm really moves (unpaced,
    # a fast CI machine finished the whole motion before the ground-truth call).
    process = start_node("hiviscont_robot", "sim_robot", "--ros-args", "-p", "real_time_factor:=1.0",
                         "-p", "image_width:=320", "-p", "image_height:=240")
    import rclpy

    node = rclpy.create_node("robot_node_test", context=ros_context)
    ros_executor.add_node(node)
    spawn = node.create_client(SpawnObjects, "/sim/spawn_objects")
    remove = node.create_client(RemoveObjects, "/sim/remove_objects")
    truth = node.create_client(GetGroundTruth, "/sim/ground_truth")
    camera_pose = node.create_client(GetCameraPose, "/sim/camera_pose")
    pick_place = node.create_client(PickPlace, "/robot/pick_place")

    received = {}
    latched = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.TRANSIENT_LOCAL)
    node.create_subscription(PoseStamped, "/task_camera/pose", lambda m: received.setdefault("pose", m), latched)
    node.create_subscription(CameraInfo, "/task_camera/camera_info", lambda m: received.setdefault("info", m), 1)
    node.create_subscription(JointState, "/joint_states", lambda m: received.setdefault("joints", m), 10)
    from sensor_msgs.msg import Image

    node.create_subscription(Image, "/pick_camera/image_raw", lambda m: received.setdefault("image", m), 1)
    node.create_subscription(Image, "/pick_camera/depth", lambda m: received.setdefault("depth", m), 1)

    def state(name, object_type, x, y, z=0.0, yaw=0.0):
        pose = Pose(position=Point(x=x, y=y, z=z))
        pose.orientation.w, pose.orientation.z = math.cos(yaw / 2), math.sin(yaw / 2)
        return ObjectState(name=name, object_type=object_type, pose=pose)

    def spawn_request(*states):
        return SpawnObjects.Request(objects=list(states))

    ok = call(node, spawn, spawn_request(state("cube", "red_square_block", 0.46, -0.22, yaw=0.3)))
    assert ok.success and ok.names == ["cube"], ok.message
    for bad, words in [
        (state("n", "red_square_block", math.nan, 0.0), "finite"),
        (state("i", "red_square_block", math.inf, 0.0), "finite"),
        (state("u", "purple_dragon", 0.45, 0.2), "unknown object type"),
        (state("o", "blue_square_block", 0.465, -0.22), "overlaps"),
        (state("f", "blue_square_block", 3.0, 0.0), "off the table"),
        (state("cube", "blue_square_block", 0.40, 0.20), "already exists"),
    ]:
        answer = call(node, spawn, spawn_request(bad))
        assert not answer.success and words in answer.message, answer.message
    answer = call(node, remove, RemoveObjects.Request(names=["ghost"]))
    assert not answer.success and "ghost" in answer.message
    answer = call(node, camera_pose, GetCameraPose.Request(camera="nope"))
    assert not answer.success and "unknown camera" in answer.message
    answer = call(node, camera_pose, GetCameraPose.Request(camera="task_camera"))
    assert answer.success and answer.camera_info.width == 320 and answer.camera_info.k[0] > 0
    # camera_info intrinsics come from the MuJoCo fovy (45 degrees by default).
    assert abs(answer.camera_info.k[4] - 120 / math.tan(math.radians(22.5))) < 1e-6

    bad_pick = PickPlace.Request()
    bad_pick.pick_pose.position = Point(x=math.nan, y=0.0, z=0.015)
    answer = call(node, pick_place, bad_pick)
    assert not answer.success and answer.failure_reason == "invalid"
    sizeless = PickPlace.Request()
    sizeless.pick_pose.position = Point(x=0.46, y=-0.22, z=0.015)
    sizeless.place_position = Point(x=0.42, y=0.20, z=0.015)
    answer = call(node, pick_place, sizeless)
    assert not answer.success and answer.failure_reason == "invalid" and "pick_footprint" in answer.message
    far = PickPlace.Request()
    far.pick_pose.position = Point(x=0.46, y=-0.22, z=0.015)
    far.pick_footprint = Footprint(length=0.03, width=0.03, height=0.03, yaw=0.3)
    far.place_position = Point(x=5.0, y=0.0, z=0.015)
    answer = call(node, pick_place, far)
    assert not answer.success and answer.failure_reason == "unreachable" and "workspace" in answer.message

    good = PickPlace.Request()
    good.pick_pose.position = Point(x=0.46, y=-0.22, z=0.015)
    good.pick_yaw = 0.3
    good.pick_footprint = Footprint(length=0.03, width=0.03, height=0.03, yaw=0.3)  # as perception reports it
    good.place_position = Point(x=0.42, y=0.20, z=0.015)
    good.place_yaw = math.pi / 2
    first = pick_place.call_async(good)
    time.sleep(0.5)
    busy = call(node, pick_place, good)
    assert not busy.success and busy.failure_reason == "busy"
    busy_spawn = call(node, spawn, spawn_request(state("late", "green_square_tile", 0.40, -0.30)))
    assert not busy_spawn.success and "busy" in busy_spawn.message
    during = call(node, truth, GetGroundTruth.Request(), timeout=10.0)  # answered while the arm moves
    assert during.success and not first.done()
    wait_until(first.done, timeout=120.0, what="pick_place to finish")
    result = first.result()
    assert result.success and result.attempts == 1, result.message
    assert math.dist((result.placed_pose.position.x, result.placed_pose.position.y), (0.42, 0.20)) < 0.005

    wait_until(lambda: {"pose", "info", "joints", "image", "depth"} <= set(received), timeout=30.0, what="topics")
    assert received["pose"].header.frame_id == "base"
    image, depth = received["image"], received["depth"]
    assert (image.encoding, image.width, image.height, len(image.data)) == ("rgb8", 320, 240, 320 * 240 * 3)
    assert (depth.encoding, depth.step, len(depth.data)) == ("32FC1", 320 * 4, 320 * 240 * 4)
    assert len(received["joints"].position) == 9
    final = call(node, truth, GetGroundTruth.Request())
    assert final.success and [o.name for o in final.objects] == ["cube"]
    assert process.alive(), process.output()
