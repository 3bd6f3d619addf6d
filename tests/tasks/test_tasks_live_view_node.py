"""The live_view node serves the graph over the Foxglove WebSocket protocol: a client is told of
every channel, and after subscribing receives camera frames, the scene graph as a scene update
(with a malformed node left out, not a crash) and the build status."""

from __future__ import annotations

import base64
import json
import socket
import struct
import threading
import time

import pytest
from ros_helpers import wait_until

pytestmark = pytest.mark.ros

# foxglove-sdk servers speak the Foxglove WebSocket protocol under this name (formerly foxglove.websocket.v1)
SUBPROTOCOL = "foxglove.sdk.v1"
MESSAGE_DATA_OPCODE = 1  # server -> client binary frame: opcode, subscription id u32, log time u64, payload


def free_port() -> int:
    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        return probe.getsockname()[1]


def protobuf_class(channel: dict):
    """The message class of a protobuf channel, from the FileDescriptorSet the server advertises."""
    from google.protobuf import descriptor_pb2, descriptor_pool, message_factory

    files = descriptor_pb2.FileDescriptorSet.FromString(base64.b64decode(channel["schema"]))
    pool = descriptor_pool.DescriptorPool()
    for file in files.file:  # dependencies come first in the set
        pool.AddSerializedFile(file.SerializeToString())
    return message_factory.GetMessageClass(pool.FindMessageTypeByName(channel["schemaName"]))


def connect(port: int, timeout: float):
    from websockets.sync.client import connect as ws_connect

    deadline = time.monotonic() + timeout
    while True:
        try:
            return ws_connect(f"ws://127.0.0.1:{port}", subprotocols=[SUBPROTOCOL], proxy=None, max_size=None,
                              open_timeout=5)
        except OSError:
            if time.monotonic() > deadline:
                raise
            time.sleep(0.2)


def test_live_view_serves_images_scene_graph_and_status(ros_context, ros_executor, start_node):
    from geometry_msgs.msg import Point
    from hiviscont_msgs.msg import BuildStatus, Footprint, SceneGraph, SceneGraphNode
    from rclpy.node import Node
    from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
    from sensor_msgs.msg import Image

    port = free_port()
    process = start_node("hiviscont_tasks", "live_view", "--ros-args", "-p", f"port:={port}",
                         "-p", "max_image_hz:=0.0")
    node = Node("live_view_probe", context=ros_context)
    ros_executor.add_node(node)
    camera_qos = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=1, reliability=ReliabilityPolicy.RELIABLE)
    latched = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=1, reliability=ReliabilityPolicy.RELIABLE,
                         durability=DurabilityPolicy.TRANSIENT_LOCAL)
    image_pub = node.create_publisher(Image, "/pick_camera/image_raw", camera_qos)
    graph_pub = node.create_publisher(SceneGraph, "/task/scene_graph", latched)
    status_pub = node.create_publisher(BuildStatus, "/task/build_status", 10)

    graph = SceneGraph(kind="demonstration")
    graph.header.frame_id = "base"
    graph.nodes = [
        SceneGraphNode(index=0, object_type="origin_marker", position=Point(x=0.36, y=0.30, z=0.0)),
        SceneGraphNode(index=1, object_type="red_square_block", concepts=["red", "flooring"], relation="top",
                       position=Point(x=0.40, y=0.30, z=0.015),
                       footprint=Footprint(length=0.03, width=0.03, height=0.03, yaw=0.2)),
        SceneGraphNode(index=2, object_type="broken", position=Point(x=float("nan"), y=0.3, z=0.0),
                       footprint=Footprint(length=0.03, width=0.03, height=0.03)),
    ]
    graph_pub.publish(graph)  # latched: the view gets it whenever it subscribes

    stop = threading.Event()

    def publish_frames():
        image = Image(height=6, width=8, encoding="rgb8", step=24, data=bytes(range(144)))
        image.header.frame_id = "pick_camera_optical_frame"
        while not stop.is_set():
            image_pub.publish(image)
            stop.wait(0.1)

    frames = threading.Thread(target=publish_frames, daemon=True)
    frames.start()
    try:
        wait_until(lambda: status_pub.get_subscription_count() > 0, 30.0,
                   what=f"live_view subscribing to the build status\n{process.output()}")
        status_pub.publish(BuildStatus(state="building", node_index=1, node_count=2, concepts=["red"],
                                       chosen_object="pick_camera/0", attempts=1, message="placing node 1"))

        with connect(port, 20.0) as ws:
            assert ws.subprotocol == SUBPROTOCOL
            channels: dict[str, dict] = {}
            wanted = {"/live/pick_camera/image", "/live/task_camera/image", "/live/scene_graph",
                      "/live/goal_graph", "/live/build_status", "/live/question"}
            deadline = time.monotonic() + 10.0
            while not wanted <= set(channels) and time.monotonic() < deadline:
                frame = ws.recv(timeout=10.0)
                if isinstance(frame, str) and json.loads(frame).get("op") == "advertise":
                    channels.update({c["topic"]: c for c in json.loads(frame)["channels"]})
            assert wanted <= set(channels), sorted(channels)
            assert channels["/live/pick_camera/image"]["schemaName"] == "foxglove.RawImage"
            assert channels["/live/scene_graph"]["schemaName"] == "foxglove.SceneUpdate"
            assert channels["/live/build_status"]["encoding"] == "json"

            topics = ["/live/pick_camera/image", "/live/scene_graph", "/live/build_status"]
            ws.send(json.dumps({"op": "subscribe", "subscriptions": [
                {"id": sub_id, "channelId": channels[topic]["id"]} for sub_id, topic in enumerate(topics)]}))
            received: dict[str, bytes] = {}
            deadline = time.monotonic() + 15.0
            while len(received) < len(topics) and time.monotonic() < deadline:
                frame = ws.recv(timeout=15.0)
                if isinstance(frame, bytes) and frame[0] == MESSAGE_DATA_OPCODE:
                    sub_id, _log_time = struct.unpack_from("<IQ", frame, 1)
                    received.setdefault(topics[sub_id], frame[13:])
            assert set(received) == set(topics), f"got {sorted(received)}\n{process.output()}"
    finally:
        stop.set()
        frames.join(timeout=2.0)

    image = protobuf_class(channels["/live/pick_camera/image"]).FromString(received["/live/pick_camera/image"])
    assert (image.width, image.height, image.encoding, image.step) == (8, 6, "rgb8", 24)
    assert image.data == bytes(range(144)) and image.frame_id == "pick_camera_optical_frame"

    update = protobuf_class(channels["/live/scene_graph"]).FromString(received["/live/scene_graph"])
    assert [e.id for e in update.entities] == ["node 0", "node 1"]  # node 2's NaN pose is left out
    block = update.entities[1]
    assert block.frame_id == "base" and block.cubes[0].size.x == pytest.approx(0.03)
    assert block.cubes[0].pose.position.x == pytest.approx(0.40)
    assert block.texts[0].text == "1: red_square_block\nred, flooring"
    assert len(update.deletions) == 1  # replaces what was drawn before

    status = json.loads(received["/live/build_status"])
    assert status["state"] == "building" and status["message"] == "placing node 1" and status["node_count"] == 2

    assert process.alive(), process.output()
    assert "node(s) not drawn" in process.output()
    assert process.stop() == 0, process.output()[-2000:]
