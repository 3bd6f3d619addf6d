"""The running task node refuses what it cannot do, with a message, and never crashes."""

from __future__ import annotations

import threading
import time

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


def test_task_services_answer_promptly_during_a_burst(ros_context, ros_executor, start_node):
    """200 sentences in about 2 s during a demonstration (each waits on a perception node that is
    not there): the sentences queue or are refused as busy, and every /task/* service still answers
    promptly (under 0.2 s in the reliability benchmark; 3 s allowed on a loaded machine). A second start does not discard the demonstration; a restart does, explicitly."""
    from hiviscont_msgs.msg import BuildStatus
    from rclpy.node import Node
    from std_msgs.msg import String
    from std_srvs.srv import Trigger

    process = start_node("hiviscont_tasks", "task_node", "--ros-args", "-p", "utterance_queue_size:=8")
    node = Node("task_burst_probe", context=ros_context)
    ros_executor.add_node(node)
    statuses: list[BuildStatus] = []
    node.create_subscription(BuildStatus, "/task/build_status", statuses.append, 300)
    utterance = node.create_publisher(String, "/utterance", 300)
    names = ("/task/start_demonstration", "/task/restart_demonstration", "/task/finish_demonstration",
             "/task/cancel_build")
    clients = {name: node.create_client(Trigger, name) for name in names}
    for name, client in clients.items():
        assert client.wait_for_service(timeout_sec=30.0), f"{name} missing\n{process.output()}"
    wait_until(lambda: utterance.get_subscription_count() > 0, 15.0, what="utterance subscriber")

    def timed(name: str) -> tuple[Trigger.Response, float]:
        started = time.monotonic()
        future = clients[name].call_async(Trigger.Request())
        wait_until(future.done, 10.0, what=f"{name}\n{process.output()[-2000:]}")
        return future.result(), time.monotonic() - started

    assert timed("/task/start_demonstration")[0].success
    for k in range(200):
        utterance.publish(String(data=f"I put a blue tile here ({k})"))
        time.sleep(0.01)
    latencies = []
    for name in ("/task/cancel_build", "/task/start_demonstration", "/task/cancel_build"):
        answer, latency = timed(name)
        latencies.append(latency)
        if name == "/task/start_demonstration":
            assert not answer.success and "restart_demonstration" in answer.message, answer.message
    answer, latency = timed("/task/restart_demonstration")
    latencies.append(latency)
    assert answer.success, answer.message
    answer, latency = timed("/task/finish_demonstration")
    latencies.append(latency)
    assert answer.success, answer.message
    assert max(latencies) < 3.0, latencies
    wait_until(lambda: any("busy" in s.message for s in statuses), 10.0, what="a busy refusal")
    assert process.alive(), process.output()


def test_build_action_refuses_without_a_demonstration(ros_context, ros_executor, start_node):
    from hiviscont_msgs.action import Build
    from rclpy.action import ActionClient
    from rclpy.node import Node

    process = start_node("hiviscont_tasks", "task_node")
    node = Node("build_action_probe", context=ros_context)
    ros_executor.add_node(node)
    client = ActionClient(node, Build, "/task/build")
    assert client.wait_for_server(timeout_sec=30.0), process.output()
    sent = client.send_goal_async(Build.Goal(request="Build me a house with a green roof."))
    wait_until(sent.done, 15.0, what="goal accepted")
    result_future = sent.result().get_result_async()
    wait_until(result_future.done, 15.0, what="build result")
    result = result_future.result().result
    assert not result.success and result.state == "refused" and "demonstration" in result.message, result
    too_long = client.send_goal_async(Build.Goal(request="x" * 10_000))
    wait_until(too_long.done, 15.0, what="second goal")
    outcome = too_long.result().get_result_async()
    wait_until(outcome.done, 15.0, what="second result")
    assert outcome.result().result.state == "refused" and "at most" in outcome.result().result.message
    assert process.alive(), process.output()
