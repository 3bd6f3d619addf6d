"""Integration of the `ros2` command with a real node: the task node started with `ros2 run` in its
own process, driven with `ros2 service call` and `ros2 topic pub`, read with `ros2 topic echo`, and
seen by `ros2 node list`, `ros2 topic list` and `ros2 service list`."""

from __future__ import annotations

import os
import subprocess

import pytest
import yaml
from ros_helpers import ros2_command, run_ros2, wait_until

pytestmark = pytest.mark.ros

NODE = ("hiviscont_tasks", "task_node")


def wait_for_node(process, probe, name: str = "task_node", timeout: float = 60.0) -> None:
    """Wait (in-process, cheaper than `ros2 node list` in a loop) until the node is in the graph."""
    def listed() -> bool:
        assert process.alive(), f"{name} exited:\n{process.output()}"
        return name in probe.get_node_names()

    wait_until(listed, timeout=timeout, period=0.1, what=f"{name} in the ROS graph")


def echo_documents(text: str) -> list[dict]:
    return [doc for doc in yaml.safe_load_all(text) if doc is not None]


def test_task_node_through_the_ros2_command(start_node, ros_context):
    from rclpy.node import Node

    process = start_node(*NODE)
    probe = Node("foundation_graph_probe", context=ros_context)
    wait_for_node(process, probe)

    # topic echo in the background first, so it hears the status the request causes
    echo = subprocess.Popen([*ros2_command(), "topic", "echo", "/task/build_status",
                             "hiviscont_msgs/msg/BuildStatus", "--once", "--timeout", "60"],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            env={**os.environ, "PYTHONUNBUFFERED": "1"})
    try:
        wait_until(lambda: probe.count_subscribers("/task/build_status") >= 1, timeout=30,
                   what="`ros2 topic echo` to subscribe to /task/build_status")

        # no demonstration recorded: a build request is refused, with a message for the person
        pub = run_ros2("topic", "pub", "--once", "/utterance", "std_msgs/msg/String",
                       "{data: 'build the same house but taller'}")
        assert pub.returncode == 0, pub.stderr
        assert "publisher: beginning loop\n" in pub.stdout
        assert "publishing #1: std_msgs.msg.String(data='build the same house but taller')\n" in pub.stdout

        out, err = echo.communicate(timeout=60)
        assert echo.returncode == 0, err
        assert out.endswith("---\n")
        (status,) = echo_documents(out)
        assert list(status) == ["header", "state", "node_index", "node_count", "concepts", "chosen_object",
                                "attempts", "message"]
        assert status["state"] == "refused"
        assert len(status["message"]) > 10 and "demonstrat" in status["message"]
    finally:
        if echo.poll() is None:
            echo.kill()
            echo.wait()
        probe.destroy_node()

    info = run_ros2("topic", "info", "/utterance")
    assert info.returncode == 0, info.stderr
    assert info.stdout.splitlines()[0] == "Type: std_msgs/msg/String"
    assert "Subscription count: 1" in info.stdout.splitlines()

    # a service call: the demonstration starts
    call = run_ros2("service", "call", "/task/start_demonstration", "std_srvs/srv/Trigger", "--timeout", "30",
                    "--response-timeout", "30")
    assert call.returncode == 0, call.stderr
    request_line = "requester: making request: std_srvs.srv.Trigger_Request()\n\nresponse:\n"
    assert request_line in call.stdout
    response = call.stdout.split(request_line, 1)[1].strip()
    assert response.startswith("std_srvs.srv.Trigger_Response(success=True, message='")

    # the transient-local scene graph is received by a late `topic echo` with the type inferred
    graph = run_ros2("topic", "echo", "/task/scene_graph", "--once", "--timeout", "30")
    assert graph.returncode == 0, graph.stderr
    (scene,) = echo_documents(graph.stdout)
    assert scene["kind"] == "demonstration"
    assert [node["index"] for node in scene["nodes"]] == [0]  # a fresh demonstration: origin only
    assert process.alive(), process.output()
    assert "Traceback" not in process.output()


def run_ros2_parallel(*commands: tuple[str, ...], timeout: float = 30.0) -> list[tuple[int, str]]:
    """Run several `ros2` commands at once (each list verb waits seconds for discovery)."""
    env = {**os.environ, "PYTHONUNBUFFERED": "1"}
    processes = [subprocess.Popen([*ros2_command(), *args], stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                                  text=True, env=env) for args in commands]
    return [(p.wait(timeout=timeout), p.communicate()[0]) for p in processes]


def test_graph_lists_see_the_running_node(start_node, ros_context):
    from rclpy.node import Node

    process = start_node(*NODE)
    probe = Node("foundation_list_probe", context=ros_context)
    wait_for_node(process, probe)
    probe.destroy_node()
    expected_services = {"/task/start_demonstration [std_srvs/srv/Trigger]",
                         "/task/finish_demonstration [std_srvs/srv/Trigger]",
                         "/task/cancel_build [std_srvs/srv/Trigger]"}
    expected_topics = {"/utterance [std_msgs/msg/String]",
                       "/task/build_status [hiviscont_msgs/msg/BuildStatus]",
                       "/task/scene_graph [hiviscont_msgs/msg/SceneGraph]",
                       "/task/goal_graph [hiviscont_msgs/msg/SceneGraph]"}
    outputs: list[tuple[int, str]] = []

    def all_listed() -> bool:
        outputs[:] = run_ros2_parallel(("service", "list", "-t"), ("topic", "list", "-t"),
                                       ("service", "list"), ("node", "list"), ("node", "list", "--count-nodes"))
        (rc1, services), (rc2, topics), (rc3, plain), (rc4, nodes), (rc5, count) = outputs
        return (rc1 == rc2 == rc3 == rc4 == rc5 == 0 and expected_services <= set(services.splitlines())
                and expected_topics <= set(topics.splitlines()) and "/task/start_demonstration" in plain.split()
                and "/task_node" in nodes.splitlines() and int(count.strip() or 0) >= 1)

    wait_until(all_listed, timeout=60, period=0.1, what="the task node's services and topics in the lists")
    plain = outputs[2][1].splitlines()
    assert not any("[" in line for line in plain)  # types only with -t
    assert "/rosout [rcl_interfaces/msg/Log]" in outputs[1][1].splitlines()
    # the command-line tools' own nodes are hidden, as in ros2cli; -a shows them
    assert not any(n.startswith("/_ros2cli") for n in outputs[3][1].splitlines())
    hidden = run_ros2("node", "list", "-a").stdout.splitlines()
    assert "/task_node" in hidden and any(n.startswith("/_ros2cli_") for n in hidden)

    # parameters through the node's parameter services (independent calls run at once)
    (rc_list, params), (rc_get, domain), (rc_set, set_out), (rc_wrong, wrong) = run_ros2_parallel(
        ("param", "list", "/task_node"), ("param", "get", "/task_node", "domain"),
        ("param", "set", "/task_node", "choice_threshold", "0.5"),
        ("param", "set", "/task_node", "max_attempts", "many"))
    assert rc_list == 0 and "  domain" in params.splitlines()
    assert rc_get == 0 and domain.strip() == "String value is: house"
    assert rc_set == 0 and set_out.strip() == "Set parameter successful"
    assert rc_wrong == 0 and "Setting parameter failed" in wrong  # ros2cli: on stderr, exit 0
    assert run_ros2("param", "get", "/task_node", "choice_threshold").stdout.strip() == "Double value is: 0.5"
