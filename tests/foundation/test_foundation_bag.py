"""ROS 2 bags (MCAP): complete definitions, writing, summaries and bad input without ROS; then the
recorder node (its own process) on publishers of this test, `hiviscont bag info` and `hiviscont bag
play` (their own processes) back onto the graph, the sequence and its timing kept."""

from __future__ import annotations

import os
import re
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest
from ros_helpers import wait_until

from hiviscont.cli import main
from hiviscont.recording.bag import (BagError, BagWriter, Qos, check_topics, message_definition, read_messages,
                                     summarise)


def fake_interfaces(root: Path) -> Path:
    """A prefix with share/demo_msgs/msg/{Outer,Inner}.msg and builtin_interfaces/msg/Time.msg."""
    files = {"demo_msgs/msg/Outer.msg": "# outer\nInner[] inners  # a list\nbuiltin_interfaces/Time stamp\n"
                                        "string<=8 name\nint32 LIMIT=3\n",
             "demo_msgs/msg/Inner.msg": "float64 x\nbuiltin_interfaces/Time[2] times\n",
             "builtin_interfaces/msg/Time.msg": "int32 sec\nuint32 nanosec\n"}
    for relative, text in files.items():
        path = root / "share" / relative
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text)
    return root


def test_a_definition_holds_every_dependency_once_in_rosbag2_layout(tmp_path):
    text = message_definition("demo_msgs/msg/Outer", [fake_interfaces(tmp_path)])
    sections = text.split("=" * 80 + "\n")
    assert sections[0].startswith("# outer\nInner[] inners")
    assert [s.splitlines()[0] for s in sections[1:]] == ["MSG: demo_msgs/msg/Inner", "MSG: builtin_interfaces/msg/Time"]
    with pytest.raises(BagError, match="no definition of demo_msgs/msg/Missing"):
        message_definition("demo_msgs/msg/Missing", [tmp_path])


def encode(definition: str, type_name: str, message: dict) -> bytes:
    from mcap_ros2._dynamic import serialize_dynamic

    return serialize_dynamic(type_name, definition)[type_name](message)


def test_written_bag_decodes_with_mcap_ros2_and_summarises(tmp_path):
    from mcap.reader import make_reader
    from mcap_ros2.decoder import DecoderFactory

    prefix = fake_interfaces(tmp_path / "prefix")
    definition = message_definition("demo_msgs/msg/Outer", [prefix])
    path = tmp_path / "run.mcap"
    with BagWriter(path, prefixes=[prefix]) as writer:
        outer = writer.channel("/outer", "demo_msgs/msg/Outer", Qos("reliable", "transient_local", 1))
        for i in range(11):
            data = encode(definition, "demo_msgs/msg/Outer",
                          {"inners": [{"x": i, "times": [{"sec": 1, "nanosec": 2}] * 2}],
                           "stamp": {"sec": i, "nanosec": 0}, "name": f"n{i}"})
            writer.write(outer, data, log_time_ns=1_000_000_000 + i * 100_000_000)
        writer.channel("/unknown", "demo_msgs/msg/Nowhere")
    assert writer.missing_definitions == ["demo_msgs/msg/Nowhere"]

    with open(path, "rb") as stream:
        reader = make_reader(stream, decoder_factories=[DecoderFactory()])
        assert reader.get_header().profile == "ros2"
        decoded = [(channel.topic, message.name, message.inners[0].x)
                   for _schema, channel, _record, message in reader.iter_decoded_messages()]
    assert decoded == [("/outer", f"n{i}", float(i)) for i in range(11)]

    summary = summarise(path)
    outer_summary = summary.topic("/outer")
    assert summary.complete and summary.message_count == 11 and summary.duration_s == pytest.approx(1.0)
    assert outer_summary.count == 11 and outer_summary.rate_hz == pytest.approx(10.0)
    assert outer_summary.qos == Qos("reliable", "transient_local", 1)
    assert [m.log_time_ns for m in read_messages(path, ["/outer"])][:2] == [1_000_000_000, 1_100_000_000]
    with pytest.raises(BagError, match="has no topic /nope"):
        check_topics(summary, ["/nope"])

    # a recorder killed before it finished leaves no summary section: the file is still read
    (tmp_path / "cut.mcap").write_bytes(path.read_bytes()[: path.stat().st_size - 200])
    cut = summarise(tmp_path / "cut.mcap")
    assert not cut.complete and cut.topic("/outer").count == 11


def test_bad_input_is_an_error_message_not_a_traceback(tmp_path, capsys):
    (tmp_path / "notes.txt").write_text("not a bag")
    (tmp_path / "empty.mcap").write_bytes(b"")
    (tmp_path / "bag_folder").mkdir()
    for target, reason in ((tmp_path / "missing.mcap", "no such file"), (tmp_path / "notes.txt", "not an MCAP file"),
                           (tmp_path / "empty.mcap", "empty"), (tmp_path / "bag_folder", "without an .mcap file")):
        assert main(["bag", "info", str(target)]) == 2
        assert reason in capsys.readouterr().err


# ------------------------------------------------------------------------------- through ROS

def hiviscont(*args: str, timeout: float = 60.0) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "hiviscont.cli", *args], capture_output=True, text=True,
                          timeout=timeout, env={**os.environ, "PYTHONUNBUFFERED": "1"})


@pytest.mark.ros
def test_record_info_and_play_round_trip(ros_context, ros_executor, start_node, tmp_path):
    import rclpy
    from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
    from std_msgs.msg import String

    from hiviscont_msgs.msg import BuildStatus

    suffix = os.getpid()
    chatter, status_topic, latched_topic = f"/bag_chatter_{suffix}", f"/bag_status_{suffix}", f"/bag_latched_{suffix}"
    latched = QoSProfile(depth=1, durability=DurabilityPolicy.TRANSIENT_LOCAL, reliability=ReliabilityPolicy.RELIABLE)
    node = rclpy.create_node("bag_test_publisher", context=ros_context)
    ros_executor.add_node(node)
    chatter_pub = node.create_publisher(String, chatter, 10)
    status_pub = node.create_publisher(BuildStatus, status_topic, 10)
    latched_pub = node.create_publisher(String, latched_topic, latched)
    latched_pub.publish(String(data="latched before the recorder started"))

    path = tmp_path / "round_trip.mcap"
    recorder = start_node("hiviscont_tasks", "bag_record", "--ros-args", "-p", f"output:={path}",
                          "-p", f"topics:=['{chatter}', '{status_topic}', '{latched_topic}']")
    wait_until(lambda: chatter_pub.get_subscription_count() and status_pub.get_subscription_count(), 30.0,
               what=f"the recorder's subscriptions ({recorder.output()[-2000:]})")
    sent = []
    for i in range(10):
        chatter_pub.publish(String(data=f"chatter {i}"))
        if i % 3 == 0:
            status = BuildStatus(state="building", node_index=i, node_count=10, concepts=["red", "pillar"],
                                 chosen_object=f"object_{i}", attempts=1, message=f"node {i}")
            status_pub.publish(status)
            sent.append((status.state, status.node_index, status.chosen_object, status.message))
        time.sleep(0.1)
    time.sleep(1.0)
    assert recorder.stop() == 0, recorder.output()[-2000:]

    info = hiviscont("bag", "info", str(path))
    assert info.returncode == 0, info.stderr
    assert "complete" in info.stdout and "hiviscont_msgs/msg/BuildStatus" in info.stdout
    summary = summarise(path)
    assert summary.topic(chatter).count == 10 and summary.topic(status_topic).count == 4
    assert summary.topic(latched_topic).count == 1 and summary.topic(latched_topic).qos.durability == "transient_local"
    assert summary.topic(chatter).rate_hz == pytest.approx(10.0, rel=0.3)

    unknown = hiviscont("bag", "play", str(path), "--topics", "/not_recorded")
    assert unknown.returncode == 2 and "has no topic /not_recorded" in unknown.stderr and "Traceback" not in unknown.stderr

    # play onto the graph with this test's publishers gone: a fresh subscriber gets what was recorded
    node.destroy_publisher(chatter_pub)
    node.destroy_publisher(status_pub)
    node.destroy_publisher(latched_pub)
    # else the latched original, not yet gone from the graph, reaches the new subscription as well
    wait_until(lambda: not any(node.count_publishers(t) for t in (chatter, status_topic, latched_topic)), 10.0,
               what="this test's publishers leaving the graph")
    received: list[tuple[float, str, tuple]] = []
    lock = threading.Lock()

    def keep(kind):
        def callback(message):
            with lock:
                received.append((time.monotonic(), kind, (message.state, message.node_index, message.chosen_object,
                                                          message.message) if kind == "status" else message.data))
        return callback

    node.create_subscription(String, chatter, keep("chatter"), 10)
    node.create_subscription(BuildStatus, status_topic, keep("status"), 10)
    node.create_subscription(String, latched_topic, keep("latched"), latched)
    player = hiviscont("bag", "play", str(path), "--delay", "2.0")
    assert player.returncode == 0, player.stderr + player.stdout
    wait_until(lambda: len(received) >= 15, 10.0, what="the replayed messages")
    with lock:
        statuses = [payload for _t, kind, payload in received if kind == "status"]
        chatters = [(t, payload) for t, kind, payload in received if kind == "chatter"]
        latched_seen = [payload for _t, kind, payload in received if kind == "latched"]
    assert statuses == sent
    assert [payload for _t, payload in chatters] == [f"chatter {i}" for i in range(10)]
    assert latched_seen == ["latched before the recorder started"]
    # recorded timing kept: the player keeps to its schedule, and what arrives is not a burst
    # (arrival times also carry this test's executor, which a busy 2-core machine delays by seconds)
    recorded_s = (max(t.last_ns for t in summary.topics) - min(t.first_ns for t in summary.topics)) / 1e9
    report = re.search(r"published 15 messages over ([0-9.]+) s \(scheduled ([0-9.]+) s\)", player.stdout)
    assert report, player.stdout
    published_s, scheduled_s = float(report[1]), float(report[2])
    assert scheduled_s == pytest.approx(recorded_s, abs=1e-3)
    assert scheduled_s <= published_s <= scheduled_s + 0.5, (scheduled_s, published_s)
    replayed_s = chatters[-1][0] - chatters[0][0]
    chatter_recorded_s = (summary.topic(chatter).last_ns - summary.topic(chatter).first_ns) / 1e9
    assert replayed_s >= 0.6 * chatter_recorded_s, (chatter_recorded_s, replayed_s)
