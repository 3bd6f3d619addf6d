"""pub-01 demonstrated through the running graph: sim_robot, perception and task_node.

Objects are spawned into the task area one by one (nominal layout), the participant's sentence is
published on /utterance after each, and the task node records the scene graph from perception
alone. Checks the recorded relations, references and descriptions.
"""

from __future__ import annotations

import math
import threading
import time

import pytest
from ros_helpers import wait_until

from hiviscont.paths import shared_dir, sim_assets_dir

pytestmark = [pytest.mark.ros, pytest.mark.slow]


def _session():
    from hiviscont.study.session import load_sessions

    for root in (sim_assets_dir() / "study", shared_dir() / "study" / "public"):
        if (root / "pub-01.yaml").exists():
            return load_sessions([root / "pub-01.yaml"])[0]
    raise FileNotFoundError("pub-01.yaml ships in sim_assets/study; it is missing")


def test_pub01_demonstration_through_running_nodes(ros_context, ros_executor, start_node):
    from hiviscont_msgs.msg import ObjectState, SceneGraph
    from hiviscont_msgs.srv import ResetSimulation, SpawnObjects
    from rclpy.node import Node
    from rclpy.qos import DurabilityPolicy, QoSProfile
    from std_msgs.msg import String
    from std_srvs.srv import Trigger

    from hiviscont.study.session import demonstration_spawn_poses

    session = _session()
    robot = start_node("hiviscont_robot", "sim_robot", "--ros-args", "-p", "real_time_factor:=0.0")
    perception = start_node("hiviscont_perception", "perception")
    tasks = start_node("hiviscont_tasks", "task_node", "--ros-args", "-p", "classify_demonstrated_objects:=false")
    logs = lambda: "\n".join(p.output()[-4000:] for p in (robot, perception, tasks))  # noqa: E731

    node = Node("pub01_demonstrator", context=ros_context)
    ros_executor.add_node(node)
    graphs: list[SceneGraph] = []
    lock = threading.Lock()

    def on_graph(msg):
        with lock:
            graphs.append(msg)

    node.create_subscription(SceneGraph, "/task/scene_graph", on_graph,
                             QoSProfile(depth=1, durability=DurabilityPolicy.TRANSIENT_LOCAL))
    utterance = node.create_publisher(String, "/utterance", 10)
    clients = {"reset": node.create_client(ResetSimulation, "/sim/reset"),
               "spawn": node.create_client(SpawnObjects, "/sim/spawn_objects"),
               "start": node.create_client(Trigger, "/task/start_demonstration"),
               "finish": node.create_client(Trigger, "/task/finish_demonstration")}
    for name, client in clients.items():
        assert client.wait_for_service(timeout_sec=120.0), f"{name} not available\n{logs()}"
    wait_until(lambda: utterance.get_subscription_count() > 0, 30.0, what="task node on /utterance")

    def call(name, request, timeout=120.0):
        future = clients[name].call_async(request)
        wait_until(future.done, timeout, what=f"{name} response\n{logs()}")
        response = future.result()
        assert response.success, f"{name}: {response.message}"
        return response

    call("reset", ResetSimulation.Request(seed=session.seed))
    assert call("start", Trigger.Request()).success
    poses = demonstration_spawn_poses(session)
    for count, (pose, step) in enumerate(zip(poses, session.demonstration), start=1):
        state = ObjectState(name=pose.name, object_type=pose.object_type)
        state.pose.position.x, state.pose.position.y, state.pose.position.z = pose.x, pose.y, pose.z
        state.pose.orientation.w, state.pose.orientation.z = math.cos(pose.yaw / 2), math.sin(pose.yaw / 2)
        call("spawn", SpawnObjects.Request(objects=[state]))
        time.sleep(1.0)  # a camera frame after the spawn reaches perception (10 Hz cameras)

        def recorded(count=count):
            with lock:
                return bool(graphs) and len(graphs[-1].nodes) == count + 1

        # Said again when nothing happened: a repeated sentence with no new object records nothing,
        # so repeating is safe (utterances were seen lost under heavy load).
        for attempt in range(4):
            utterance.publish(String(data=step.say))
            try:
                wait_until(recorded, 25.0, what=f"node {count} recorded")
                break
            except AssertionError:
                if attempt == 3:
                    raise AssertionError(f"node {count} not recorded after 4 utterances\n{logs()}") from None
    call("finish", Trigger.Request())
    with lock:
        graph = graphs[-1]
    got = [(n.reference, n.relation) for n in graph.nodes[1:]]
    want = [(s.place.reference, s.place.relation) for s in session.demonstration]
    assert got == want, f"{got} != {want}"
    assert [n.description for n in graph.nodes[1:]] == [s.say for s in session.demonstration]
    assert [n.object_type for n in graph.nodes[1:]] == [s.object_type for s in session.demonstration]
    for node_msg, pose in zip(graph.nodes[1:], poses):
        assert math.hypot(node_msg.position.x - pose.x, node_msg.position.y - pose.y) < 0.01
