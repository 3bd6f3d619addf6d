"""`ros2 topic pub` to `ros2 topic echo` over DDS, two command-line processes and no node:
every field kind of sensor_msgs/CameraInfo and a sequence of our own messages arrive and print
as ros2cli prints them."""

from __future__ import annotations

import os
import subprocess

import pytest
import yaml
from ros_helpers import ros2_command, run_ros2

pytestmark = pytest.mark.ros


def start_echo(*args: str) -> subprocess.Popen:
    return subprocess.Popen([*ros2_command(), "topic", "echo", *args], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, env={**os.environ, "PYTHONUNBUFFERED": "1"})


def finish(process: subprocess.Popen, timeout: float = 60.0) -> str:
    try:
        out, err = process.communicate(timeout=timeout)
    finally:
        if process.poll() is None:
            process.kill()
            process.wait()
    assert process.returncode == 0, err
    return out


def test_camera_info_round_trip_with_header_auto():
    topic = f"/foundation_camera_info_{os.getpid()}"
    echo = start_echo(topic, "sensor_msgs/msg/CameraInfo", "--once", "--timeout", "60")
    values = ("{header: auto, height: 480, width: 640, distortion_model: plumb_bob, d: [0, 0, 0, 0, 0], "
              "k: [600, 0, 320, 0, 600, 240, 0, 0, 1], p: [600, 0, 320, 0, 0, 600, 240, 0, 0, 0, 1, 0], "
              "roi: {width: 10, do_rectify: true}}")
    pub = run_ros2("topic", "pub", "-t", "3", "-r", "5", topic, "sensor_msgs/msg/CameraInfo", values)
    assert pub.returncode == 0, pub.stderr
    assert pub.stdout.count("publishing #") == 3 and "publishing #3: sensor_msgs.msg.CameraInfo(" in pub.stdout
    out = finish(echo)
    assert out.endswith("\n---\n") and out.count("---\n") == 1
    info = yaml.safe_load(out.split("---\n")[0])
    assert list(info) == ["header", "height", "width", "distortion_model", "d", "k", "r", "p", "binning_x",
                          "binning_y", "roi"]
    assert info["header"]["stamp"]["sec"] > 0  # header: auto was stamped now
    assert info["k"] == [600.0, 0.0, 320.0, 0.0, 600.0, 240.0, 0.0, 0.0, 1.0] and info["d"] == [0.0] * 5
    assert info["roi"] == {"x_offset": 0, "y_offset": 0, "height": 0, "width": 10, "do_rectify": True}
    assert "k:\n- 600.0\n- 0.0\n" in out  # block lists, as ros2cli prints them


def test_scene_graph_nodes_and_long_arrays():
    topic = f"/foundation_scene_graph_{os.getpid()}"
    echo = start_echo(topic, "hiviscont_msgs/msg/SceneGraph", "--once", "--timeout", "60")
    nodes = ", ".join(f"{{index: {i}, concepts: [c{i}], position: {{x: {i / 10}}}}}" for i in range(3))
    pub = run_ros2("topic", "pub", "--once", topic, "hiviscont_msgs/SceneGraph", f"{{kind: goal, nodes: [{nodes}]}}")
    assert pub.returncode == 0, pub.stderr
    graph = yaml.safe_load(finish(echo).split("---\n")[0])
    assert graph["kind"] == "goal" and [n["index"] for n in graph["nodes"]] == [0, 1, 2]
    assert graph["nodes"][2]["concepts"] == ["c2"] and graph["nodes"][2]["position"]["x"] == 0.2

    image_topic = f"/foundation_image_{os.getpid()}"
    cut = start_echo(image_topic, "sensor_msgs/msg/Image", "--once", "--timeout", "60")
    full = start_echo(image_topic, "sensor_msgs/msg/Image", "--once", "--timeout", "60", "--full-length")
    pub = run_ros2("topic", "pub", "--once", "-w", "2", "-p", "0", image_topic, "sensor_msgs/msg/Image",
                   f"{{height: 1, width: 300, encoding: mono8, step: 300, data: {[i % 256 for i in range(300)]}}}")
    assert pub.returncode == 0, pub.stderr
    assert "publishing #" not in pub.stdout  # -p 0 prints none
    cut_data = yaml.safe_load(finish(cut).split("---\n")[0])["data"]
    full_data = yaml.safe_load(finish(full).split("---\n")[0])["data"]
    assert len(cut_data) == 129 and cut_data[-1] == "..." and cut_data[:128] == list(range(128))
    assert full_data == [i % 256 for i in range(300)]


def test_topic_hz_measures_a_publisher_rate_and_pub_stops_on_sigint():
    import re
    import signal

    topic = f"/foundation_hz_{os.getpid()}"
    pub = subprocess.Popen([*ros2_command(), "topic", "pub", "-r", "10", "-p", "0", topic, "std_msgs/msg/String",
                            "{data: tick}"], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        hz = run_ros2("topic", "hz", topic, "--timeout", "6")
        assert hz.returncode == 0, hz.stderr
        rates = [float(r) for r in re.findall(r"^average rate: ([0-9.]+)$", hz.stdout, flags=re.M)]
        assert rates and 5.0 < rates[-1] < 15.0, hz.stdout
        assert re.search(r"\tmin: [0-9.]+s max: [0-9.]+s std dev: [0-9.]+s window: \d+", hz.stdout)
        pub.send_signal(signal.SIGINT)
        out, err = pub.communicate(timeout=20)
        assert pub.returncode == signal.SIGINT and "Traceback" not in err  # ros2cli exits 2 on Ctrl-C
        assert out.startswith("publisher: beginning loop\n")
    finally:
        if pub.poll() is None:
            pub.kill()
            pub.wait()
