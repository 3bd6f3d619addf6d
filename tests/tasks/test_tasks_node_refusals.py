"""The running task node refuses what it cannot do, with a message, and never crashes."""

from __future__ import annotations

import threading

import pytest
from ros_helpers import wait_until

pytestmark = pytest.mark.ros


def test_task_node_refusals_and_demonstration_services(ros_context, ros_executor, start_node):
    from hiviscont_msgs.msg import BuildStatus, SceneGraph
    from rclpy.node import Node
    from rclpy.qos import DurabilityPolicy, QoSProfile
    from std_msgs.msg import String
    from std_srvs.srv import Trigger

    process = start_node("hiviscont_tasks", "task_node")
    node = Node("task_refusal_probe", context=ros_context)
    ros_executor.add_node(node)
    statuses: list[BuildStatus] = []
    graphs: list[SceneGraph] = []
    lock = threading.Lock()

    def keep(store):
        def callback(msg):
            with lock:
                store.append(msg)
        return callback

    node.create_subscription(BuildStatus, "/task/build_status", keep(statuses), 10)
    latched = QoSProfile(depth=1, durability=DurabilityPolicy.TRANSIENT_LOCAL)
    node.create_subscription(SceneGraph, "/task/scene_graph", keep(graphs), latched)
    utterance = node.create_publisher(String, "/utterance", 10)

    clients = {name: node.create_client(Trigger, name) for name in
               ("/task/start_demonstration", "/task/finish_demonstration", "/task/cancel_build")}
    for name, client in clients.items():
        assert client.wait_for_service(timeout_sec=30.0), f"{name} missing\n{process.output()}"

    def trigger(name: str) -> Trigger.Response:
        client = clients[name]
        future = client.call_async(Trigger.Request())
        wait_until(future.done, 15.0, what=f"{name}\n{process.output()}")
        return future.result()

    wait_until(lambda: bool(graphs), 30.0, what="latched scene graph")
    assert graphs[-1].nodes[0].index == 0 and len(graphs[-1].nodes) == 1
    wait_until(lambda: utterance.get_subscription_count() > 0, 15.0, what="utterance subscriber")

    def say_and_expect(text: str, state: str, contains: str) -> BuildStatus:
        with lock:
            seen = len(statuses)
        utterance.publish(String(data=text))
        wait_until(lambda: len(statuses) > seen, 15.0, what=f"status after {text!r}")
        with lock:
            status = statuses[-1]
        assert status.state == state, status
        assert contains in status.message.lower(), status.message
        return status

    # No demonstration recorded yet: a request is refused with a reason a person can act on.
    say_and_expect("Build me a house with a green roof.", "refused", "demonstration")
    say_and_expect("", "refused", "empty")
    assert trigger("/task/cancel_build").success  # nothing to cancel is not an error
    assert not trigger("/task/finish_demonstration").success  # none running
    assert trigger("/task/start_demonstration").success
    finished = trigger("/task/finish_demonstration")
    assert finished.success and "without any object" in finished.message
    say_and_expect("a house with a red floor please", "refused", "demonstration")
    assert process.alive(), process.output()
