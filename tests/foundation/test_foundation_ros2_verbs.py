"""The `ros2` verbs as jazzy's ros2cli prints them (issue #26 item 6), against a small graph in the
test's own rclpy context: a node with a stamped publisher, a SetBool service with introspection,
declared parameters and a hiviscont_msgs/action/Build action server. The command-line processes of
one test run at once (each graph verb waits seconds for discovery)."""

from __future__ import annotations

import os
import subprocess

import pytest
import yaml
from ros_helpers import ros2_command, run_ros2

pytestmark = pytest.mark.ros

NS = f"/verbs_{os.getpid()}"
NODE = f"verbs_node_{os.getpid()}"


def run_parallel(*commands: tuple[str, ...], stdin: dict | None = None, timeout: float = 60.0):
    """Run `ros2` commands at once: [(returncode, stdout, stderr)] in the order given; stdin maps a
    command's index to the text written to its standard input."""
    env = {**os.environ, "PYTHONUNBUFFERED": "1"}
    processes = [subprocess.Popen([*ros2_command(), *args], stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                                  stderr=subprocess.PIPE, text=True, env=env) for args in commands]
    results = []
    for i, process in enumerate(processes):
        try:
            out, err = process.communicate((stdin or {}).get(i, ""), timeout=timeout)
        finally:
            if process.poll() is None:
                process.kill()
                process.wait()
        results.append((process.returncode, out, err))
    return results


@pytest.fixture
def graph(ros_context, ros_executor):
    """The test graph; yields the node. Publishes a PointStamped at 10 Hz (stamped now) and a String."""
    from geometry_msgs.msg import PointStamped
    from hiviscont_msgs.action import Build
    from rcl_interfaces.msg import FloatingPointRange, ParameterDescriptor
    from rclpy.action import ActionServer
    from rclpy.node import Node
    from rclpy.qos import qos_profile_system_default
    from rclpy.service_introspection import ServiceIntrospectionState
    from std_msgs.msg import String
    from std_srvs.srv import SetBool

    node = Node(NODE, context=ros_context)
    node.declare_parameter("speed", 0.5, ParameterDescriptor(
        description="how fast", floating_point_range=[FloatingPointRange(from_value=0.0, to_value=2.0)]))
    node.declare_parameter("mode", "house")
    node.declare_parameter("limits.low", 1)
    point_pub = node.create_publisher(PointStamped, f"{NS}/point", 10)
    text_pub = node.create_publisher(String, f"{NS}/text", 10)
    count = [0]

    def tick() -> None:
        count[0] += 1
        msg = PointStamped()
        msg.header.stamp = node.get_clock().now().to_msg()
        msg.header.frame_id = "table"
        msg.point.x = float(count[0])
        point_pub.publish(msg)
        text_pub.publish(String(data=f"tick {count[0]}"))

    node.create_timer(0.1, tick)
    service = node.create_service(SetBool, f"{NS}/set", lambda req, res: SetBool.Response(
        success=req.data, message="set"))
    service.configure_introspection(node.get_clock(), qos_profile_system_default, ServiceIntrospectionState.CONTENTS)

    def execute(goal_handle):
        goal_handle.publish_feedback(Build.Feedback(state="building", node_count=2))
        goal_handle.succeed()
        return Build.Result(success=True, state="succeeded", message=goal_handle.request.request, nodes_built=2)

    server = ActionServer(node, Build, f"{NS}/build", execute)
    ros_executor.add_node(node)
    yield node
    server.destroy()
    ros_executor.remove_node(node)
    node.destroy_node()


# --- without a graph ---------------------------------------------------------------------------------------

def test_flow_style_keeps_mappings_in_block_style():
    from hiviscont_ros2.convert import message_from_yaml, message_to_yaml
    from hiviscont_msgs.msg import SceneGraph
    from sensor_msgs.msg import CameraInfo

    text = message_to_yaml(message_from_yaml(CameraInfo, "{d: [1, 2]}"), flow_style=True)
    assert "header:\n  stamp:\n    sec: 0\n" in text and "d: [1.0, 2.0]\n" in text and "roi:\n  x_offset: 0\n" in text
    graph = message_to_yaml(message_from_yaml(SceneGraph, "{nodes: [{index: 1}]}"), flow_style=True)
    assert "\nnodes: [{index: 1, description: ''," in graph  # inside a flow list everything is flow


def test_no_arr_labels_use_idl_names():
    from hiviscont_ros2.convert import message_from_yaml, message_to_yaml
    from sensor_msgs.msg import CameraInfo, Image

    info = yaml.safe_load(message_to_yaml(message_from_yaml(CameraInfo, "{d: [1, 2]}"), no_arr=True))
    assert info["d"] == "<sequence type: double, length: 2>" and info["k"] == "<array type: double[9]>"
    image = yaml.safe_load(message_to_yaml(Image(data=[1, 2]), no_arr=True))
    assert image["data"] == "<sequence type: uint8, length: 2>"


def test_csv_line():
    from hiviscont_ros2.convert import message_to_csv
    from geometry_msgs.msg import PointStamped

    msg = PointStamped()
    msg.header.frame_id = "table"
    msg.point.x = 1.5
    assert message_to_csv(msg) == "0,0,table,1.5,0.0,0.0"
    assert message_to_csv(msg, no_str=True) == "0,0,<string length: <5>>,1.5,0.0,0.0"


def test_all_comments_reach_every_nested_level():
    from hiviscont_ros2.interfaces import show_interface

    lines = show_interface("sensor_msgs/msg/Image", all_comments=True).splitlines()
    # builtin_interfaces/Time's own comments, two levels down (Image > Header > Time)
    assert any(line.startswith("\t\t#") for line in lines)
    assert not any(line.startswith("\t\t#") for line in show_interface("sensor_msgs/msg/Image").splitlines())


def test_pkg_list_xml_and_interface_packages():
    (rc_list, packages, _), (rc_xml, xml, _), (rc_tag, version, _), (rc_missing, _, missing), \
        (rc_ifaces, ifaces, _), (rc_actions, actions, _) = run_parallel(
            ("pkg", "list"), ("pkg", "xml", "hiviscont_msgs"), ("pkg", "xml", "hiviscont_msgs", "-t", "name"),
            ("pkg", "xml", "no_such_package_xyz"), ("interface", "packages"), ("interface", "packages", "-a"))
    assert rc_list == 0 and {"hiviscont_msgs", "std_msgs", "hiviscont_tasks"} <= set(packages.split())
    assert packages.splitlines() == sorted(packages.splitlines())
    assert rc_xml == 0 and xml.startswith("<?xml") and "<name>hiviscont_msgs</name>" in xml
    assert rc_tag == 0 and version.strip() == "hiviscont_msgs"
    assert rc_missing == 1 and missing.strip() == "Package not found"
    assert rc_ifaces == 0 and {"hiviscont_msgs", "std_srvs", "sensor_msgs"} <= set(ifaces.split())
    assert rc_actions == 0 and "hiviscont_msgs" in actions.split() and "std_msgs" not in actions.split()


def test_exit_codes_of_pub_and_echo():
    (rc_empty, _, empty), (rc_rate, _, rate), (rc_call, _, call) = run_parallel(
        ("topic", "pub", "-w", "0", "--once", "/x", "std_msgs/msg/String", ""),
        ("topic", "pub", "-r", "0", "/x", "std_msgs/msg/String"),
        ("service", "call", "/x", "std_srvs/srv/Trigger", ""))
    assert rc_empty == 1 and empty.strip() == "The passed value needs to be a dictionary in YAML format"
    assert rc_rate == 2 and "argument -r/--rate" in rate  # an argument error, as ros2cli
    assert rc_call == 1 and "needs to be a dictionary" in call


def test_pub_reads_values_from_stdin():
    (rc, out, err), (rc_both, _, both) = run_parallel(
        ("topic", "pub", "-w", "0", "--once", "--keep-alive", "0", "--stdin", "/x_stdin", "std_msgs/msg/String"),
        ("topic", "pub", "-w", "0", "--once", "--stdin", "/x_stdin", "std_msgs/msg/String", "{data: a}"),
        stdin={0: "data: from stdin\n", 1: "data: b\n"})
    assert rc == 0, err
    assert "publishing #1: std_msgs.msg.String(data='from stdin')" in out
    assert rc_both == 1 and "both" in both


# --- against the test graph ------------------------------------------------------------------------------

def test_node_info_topic_list_verbose_and_find(graph):
    (rc_info, info, info_err), (rc_list, listed, _), (rc_find, found, _), (rc_count, count, _), \
        (rc_missing, _, missing) = run_parallel(
            ("node", "info", f"/{NODE}"), ("topic", "list", "-v"), ("topic", "find", "geometry_msgs/msg/PointStamped"),
            ("topic", "find", "std_msgs/String", "-c"), ("node", "info", "/no_such_node_xyz", "--spin-time", "0.5"))
    assert rc_info == 0, info_err
    lines = info.splitlines()
    assert lines[0] == f"/{NODE}"
    sections = [line for line in lines if line.startswith("  ") and not line.startswith("    ")]
    assert sections == ["  Subscribers:", "  Publishers:", "  Service Servers:", "  Service Clients:",
                        "  Action Servers:", "  Action Clients:"]
    assert f"    {NS}/point: geometry_msgs/msg/PointStamped" in lines
    assert f"    {NS}/set: std_srvs/srv/SetBool" in lines
    assert f"    {NS}/build: hiviscont_msgs/action/Build" in lines
    assert lines[lines.index("  Subscribers:") + 1] == ""  # an empty section is an empty line
    assert not any("/_action/" in line for line in lines)  # hidden without --include-hidden
    assert rc_list == 0
    published = listed.split("Subscribed topics:")[0]
    assert listed.startswith("Published topics:\n")
    assert f" * {NS}/point [geometry_msgs/msg/PointStamped] 1 publisher" in published.splitlines()
    assert rc_find == 0 and found.splitlines() == [f"{NS}/point"]
    assert rc_count == 0 and int(count) >= 1
    assert rc_missing == 1 and missing.strip() == "Unable to find node '/no_such_node_xyz'"


def test_echo_field_csv_filter_info_and_timeout(graph):
    point = f"{NS}/point"
    (rc_field, field, field_err), (rc_x, x, _), (rc_csv, csv, _), (rc_filter, filtered, _), (rc_info, info, _), \
        (rc_bad, _, bad), (rc_flow, flow, _) = run_parallel(
            ("topic", "echo", point, "--once", "--field", "header.frame_id"),
            ("topic", "echo", point, "--once", "--field", "point.x"),
            ("topic", "echo", point, "--once", "--csv"),
            ("topic", "echo", point, "--once", "--filter", "m.x > 3", "--field", "point"),  # m: the field
            ("topic", "echo", point, "--once", "-i"),
            ("topic", "echo", point, "--once", "--field", "point.w"),
            ("topic", "echo", point, "--once", "--flow-style", "--no-arr"))
    assert rc_field == 0, field_err
    assert field == "table\n---\n"  # the Python value itself, not YAML
    assert rc_x == 0 and float(x.split("\n")[0]) >= 1.0 and x.endswith("\n---\n")
    assert rc_csv == 0 and csv.count("\n") == 1 and ",table," in csv
    assert rc_filter == 0 and yaml.safe_load(filtered.split("---")[0])["x"] > 3
    assert rc_info == 0
    message_info, message = [yaml.safe_load(doc) for doc in info.split("---\n")[:2]]
    assert {"source_timestamp", "received_timestamp"} <= set(message_info) and message["header"]["frame_id"] == "table"
    assert rc_bad == 1 and "Invalid field 'point.w'" in bad
    assert rc_flow == 0 and flow.startswith("header:\n  stamp:\n")


def test_bw_and_delay(graph):
    (rc_bw, bw, bw_err), (rc_delay, delay, delay_err), (rc_no_header, _, no_header) = run_parallel(
        ("topic", "bw", f"{NS}/point", "--timeout", "4"), ("topic", "delay", f"{NS}/point", "--timeout", "4"),
        ("topic", "delay", f"{NS}/text", "--timeout", "4"))
    assert rc_bw == 0, bw_err
    assert bw.startswith(f"Subscribed to [{NS}/point]\n")
    assert "B/s from " in bw and "\tMessage size mean: " in bw
    assert rc_delay == 0, delay_err
    assert "average delay: " in delay and "std dev: " in delay
    assert rc_no_header == 1 and "does not have header" in no_header


def test_services_find_info_and_echo(graph):
    import threading
    import time

    from std_srvs.srv import SetBool

    client = graph.create_client(SetBool, f"{NS}/set")

    def call_later() -> None:
        # the echo process needs a moment to subscribe to the event topic
        time.sleep(4.0)
        for _ in range(20):
            client.call_async(SetBool.Request(data=True))
            time.sleep(0.5)

    caller = threading.Thread(target=call_later, daemon=True)
    caller.start()
    (rc_find, found, _), (rc_info, info, info_err), (rc_echo, echoed, echo_err) = run_parallel(
        ("service", "find", "std_srvs/srv/SetBool"), ("service", "info", f"{NS}/set"),
        ("service", "echo", f"{NS}/set", "--once", "--timeout", "20"))
    caller.join(timeout=20)
    graph.destroy_client(client)
    assert rc_find == 0 and f"{NS}/set" in found.splitlines()
    assert rc_info == 0, info_err
    assert info.splitlines() == ["Type: std_srvs/srv/SetBool", "Clients count: 0", "Services count: 1"] or \
        info.splitlines()[:1] == ["Type: std_srvs/srv/SetBool"]
    assert rc_echo == 0, echo_err
    event = yaml.safe_load(echoed.split("---\n")[0])
    assert set(event) == {"info", "request", "response"}
    assert event["request"] == [{"data": True}] or event["response"] == [{"success": True, "message": "set"}]


def test_params_describe_dump_load_delete(graph, tmp_path):
    path = tmp_path / "params.yaml"
    path.write_text(f"/{NODE}:\n  ros__parameters:\n    mode: tower\n    speed: 1.5\n")
    (rc_describe, described, describe_err), (rc_dump, dumped, _), (rc_load, loaded, load_err), \
        (rc_delete, _, deleted), (rc_set, _, set_err) = run_parallel(
            ("param", "describe", f"/{NODE}", "speed"), ("param", "dump", f"/{NODE}"),
            ("param", "load", f"/{NODE}", str(path)), ("param", "delete", f"/{NODE}", "limits.low"),
            ("param", "set", f"/{NODE}", "speed", "5.0"))
    assert rc_describe == 0, describe_err
    assert described.splitlines()[:3] == ["Parameter name: speed", "  Type: double", "  Description: how fast"]
    assert "  Constraints:" in described and "    Max value: 2.0" in described
    assert rc_dump == 0
    params = yaml.safe_load(dumped)[f"/{NODE}"]["ros__parameters"]
    assert params["limits"] == {"low": 1} and params["use_sim_time"] is False
    assert rc_load == 0, load_err
    assert sorted(loaded.splitlines()) == ["Set parameter mode successful", "Set parameter speed successful"]
    assert graph.get_parameter("mode").value == "tower"
    # undeclaring a statically typed parameter is refused: on stderr, exit 0 as ros2cli
    assert rc_delete == 0 and "Deleting parameter failed" in deleted
    assert rc_set == 0 and "Setting parameter failed" in set_err  # out of the declared range


def test_actions_list_info_and_send_goal(graph):
    (rc_list, listed, _), (rc_info, info, _), (rc_goal, goal, goal_err) = run_parallel(
        ("action", "list", "-t"), ("action", "info", f"{NS}/build", "-t"),
        ("action", "send_goal", "-f", f"{NS}/build", "hiviscont_msgs/action/Build", "{request: a tower}"))
    assert rc_list == 0 and f"{NS}/build [hiviscont_msgs/action/Build]" in listed.splitlines()
    assert rc_info == 0
    assert info.splitlines() == [f"Action: {NS}/build", "Action clients: 0", "Action servers: 1",
                                 f"    /{NODE} [hiviscont_msgs/action/Build]"] or "Action servers: 1" in info
    assert rc_goal == 0, goal_err
    assert goal.startswith("Waiting for an action server to become available...\nSending goal:\n     request: a tower\n")
    assert "Goal accepted with ID: " in goal and "Feedback:\n    state: building\n" in goal
    assert "Result:\n    success: true\n" in goal and "message: a tower" in goal
    assert goal.rstrip().endswith("Goal finished with status: SUCCEEDED")
    unknown = run_ros2("action", "send_goal", "/x", "hiviscont_msgs/action/NoSuch", "{}")
    assert unknown.returncode == 1 and "has no action named 'NoSuch'" in unknown.stderr
