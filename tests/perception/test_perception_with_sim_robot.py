"""End to end through the graph: sim_robot renders seeded scenes, perception segments them over
/perception/segment, and the detections are compared with /sim/ground_truth."""

from __future__ import annotations

import numpy as np
import pytest
from ros_helpers import wait_until

pytestmark = pytest.mark.ros


def _seconds(stamp) -> float:
    return stamp.sec + stamp.nanosec * 1e-9


def test_seeded_scenes_from_sim_robot_match_ground_truth(ros_context, ros_executor, start_node):
    from geometry_msgs.msg import Pose
    from hiviscont_msgs.msg import ObjectState
    from hiviscont_msgs.srv import GetGroundTruth, ResetSimulation, SegmentView, SpawnObjects
    from rclpy.node import Node

    from hiviscont.domains import blocks
    from hiviscont.perception.evaluation import sample_layout, yaw_error_deg
    from hiviscont.robot.simulation import object_size
    from hiviscont.workcell import DEFAULT_WORKCELL

    robot = start_node("hiviscont_robot", "sim_robot")
    perception = start_node("hiviscont_perception", "perception")
    node = Node("perception_graph_probe", context=ros_context)
    ros_executor.add_node(node)
    clients = {"segment": node.create_client(SegmentView, "/perception/segment"),
               "reset": node.create_client(ResetSimulation, "/sim/reset"),
               "spawn": node.create_client(SpawnObjects, "/sim/spawn_objects"),
               "truth": node.create_client(GetGroundTruth, "/sim/ground_truth")}
    for name, client in clients.items():
        assert client.wait_for_service(timeout_sec=90.0), \
            f"{name} missing\n{robot.output()}\n{perception.output()}"

    def call(name, request, timeout=60.0):
        future = clients[name].call_async(request)
        wait_until(future.done, timeout, what=f"{name}\n{robot.output()[-3000:]}\n{perception.output()[-3000:]}")
        return future.result()

    types = list(blocks.house_leaves())
    sizes = {t: object_size(t) for t in types}
    areas = {"pick_camera": DEFAULT_WORKCELL.pick_area, "task_camera": DEFAULT_WORKCELL.task_area}
    for seed in (21, 22):
        rng = np.random.default_rng(seed)
        assert call("reset", ResetSimulation.Request(seed=seed)).success
        spawned = {}
        for camera, area in areas.items():
            chosen = [types[i] for i in rng.integers(0, len(types), size=6)]
            layout = sample_layout(rng, chosen, sizes, area)
            objects = []
            for placed in layout:
                pose = Pose()
                pose.position.x, pose.position.y = placed.x, placed.y
                pose.orientation.w, pose.orientation.z = float(np.cos(placed.yaw / 2)), float(np.sin(placed.yaw / 2))
                objects.append(ObjectState(name="", object_type=placed.object_type, pose=pose))
            answer = call("spawn", SpawnObjects.Request(objects=objects))
            assert answer.success, answer.message
            spawned[camera] = list(answer.names)
        after_spawn = _seconds(node.get_clock().now().to_msg())
        for camera, names in spawned.items():
            answers = []

            def fresh():
                answers.append(call("segment", SegmentView.Request(camera=camera)))
                return answers[-1].success and _seconds(answers[-1].header.stamp) > after_spawn + 0.3
            wait_until(fresh, 60.0, period=0.3, what=f"a view of {camera} after the spawn; last: "
                       f"{answers[-1].message if answers else None}")
            detections = answers[-1].detections
            truth = {o.name: o for o in call("truth", GetGroundTruth.Request()).objects}
            centroids = np.array([[d.centroid.x, d.centroid.y, d.centroid.z] for d in detections])
            assert len(detections) >= len(names), answers[-1].message
            for name in names:  # every object of this camera's area is found, where it is
                p = truth[name].pose
                position = np.array([p.position.x, p.position.y, p.position.z])
                errors = np.linalg.norm(centroids - position, axis=1)
                best = int(np.argmin(errors))
                assert errors[best] < 0.003, (name, errors[best])
                length, width, height = sizes[truth[name].object_type]
                footprint = detections[best].footprint
                assert footprint.height == pytest.approx(height, abs=0.002)
                assert footprint.length == pytest.approx(length, abs=0.003)
                if length > 1.25 * width:
                    q = p.orientation
                    yaw = float(np.arctan2(2 * (q.w * q.z + q.x * q.y), 1 - 2 * (q.y * q.y + q.z * q.z)))
                    assert yaw_error_deg(footprint.yaw, yaw) < 2.0
    assert robot.alive(), robot.output()
    assert perception.alive(), perception.output()
