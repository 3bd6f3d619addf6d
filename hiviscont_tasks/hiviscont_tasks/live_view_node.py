"""Live view: serves the graph to the Foxglove app over its WebSocket protocol (foxglove-sdk).

`ros2 run hiviscont_tasks live_view` serves on ws://127.0.0.1:8765; `--ros-args -p host:=0.0.0.0`
serves every network interface, so the Foxglove app on another machine can connect. Channels:
`/live/<camera>/image` (foxglove.RawImage, at most `max_image_hz` per camera),
`/live/scene_graph` and `/live/goal_graph` (foxglove.SceneUpdate in frame `base`: one box per node
at its pose and footprint, labelled with its object type and concepts; nodes the request changes
in orange), `/live/build_status` and `/live/question` (JSON). What to draw is built by
hiviscont.tasks.live_view; this node only converts messages and logs them to the server.
"""

from __future__ import annotations

import threading

import foxglove
import rclpy
from foxglove.channels import RawImageChannel, SceneUpdateChannel
from hiviscont_msgs.msg import BuildStatus, Question, SceneGraph
from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
from sensor_msgs.msg import Image

from hiviscont.tasks.live_view import (BASE_FRAME, BUILD_STATUS_SCHEMA, QUESTION_SCHEMA, InvalidInput, RateLimiter,
                                       build_status_dict, graph_boxes, question_dict, raw_image, scene_update,
                                       stamp_ns)
from hiviscont.process_exit import exit_within_after_stop

WARN_THROTTLE_S = 5.0
# how often subscriptions that arrived since the last tick get the latest graphs and status
RESEND_PERIOD_S = 0.2


class ServeError(RuntimeError):
    """The WebSocket server could not start (port taken, address not on this machine)."""


def graph_dict(msg: SceneGraph) -> dict:
    return {"kind": msg.kind, "request": msg.request, "nodes": [
        {"index": int(n.index), "description": n.description, "object_type": n.object_type,
         "concepts": list(n.concepts), "changed": bool(n.changed), "reference": int(n.reference),
         "relation": n.relation, "position": (n.position.x, n.position.y, n.position.z),
         "footprint": (n.footprint.length, n.footprint.width, n.footprint.height, n.footprint.yaw)}
        for n in msg.nodes]}


class _Subscriptions:
    """foxglove ServerListener: notes which channels a client just subscribed to, because the graphs
    and the status are published only on change and a client that connects later must still see them."""

    def __init__(self):
        self.lock = threading.Lock()
        self.pending: set[str] = set()

    def on_subscribe(self, client, channel) -> None:
        with self.lock:
            self.pending.add(channel.topic)

    def take(self) -> set[str]:
        with self.lock:
            topics, self.pending = self.pending, set()
        return topics


class LiveViewNode(Node):
    def __init__(self):
        super().__init__("live_view")
        # loopback by default: the view shows the workcell's cameras, serve the LAN only on request
        self.declare_parameter("host", "127.0.0.1")
        self.declare_parameter("port", 8765)
        self.declare_parameter("cameras", ["pick_camera", "task_camera"])
        self.declare_parameter("max_image_hz", 5.0)
        self.declare_parameter("best_effort_images", False)
        host = self.get_parameter("host").value
        port = int(self.get_parameter("port").value)
        cameras = list(self.get_parameter("cameras").value)
        self.image_rate = RateLimiter(float(self.get_parameter("max_image_hz").value))

        self.image_channels = {camera: RawImageChannel(f"/live/{camera}/image") for camera in cameras}
        self.graph_channels = {"scene": SceneUpdateChannel("/live/scene_graph"),
                               "goal": SceneUpdateChannel("/live/goal_graph")}
        self.status_channel = foxglove.Channel("/live/build_status", schema=BUILD_STATUS_SCHEMA)
        self.question_channel = foxglove.Channel("/live/question", schema=QUESTION_SCHEMA)
        self.latest: dict[str, tuple] = {}  # channel topic -> (channel, message) last logged there
        self.latest_lock = threading.Lock()
        self.listener = _Subscriptions()
        try:
            self.server = foxglove.start_server(name="hiviscont", host=host, port=port, server_listener=self.listener)
        except RuntimeError as error:
            raise ServeError(f"cannot serve on {host}:{port}: {error}; is another live view or foxglove_bridge "
                             f"running? choose another with -p port:=N") from None
        self.get_logger().info(f"live view on ws://{host}:{self.server.port} (cameras {', '.join(cameras)})")

        reliability = ReliabilityPolicy.BEST_EFFORT if self.get_parameter("best_effort_images").value \
            else ReliabilityPolicy.RELIABLE
        image_qos = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=1, reliability=reliability)
        # the task node publishes graphs and questions transient local: ask for the same to get the last one
        latched = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=1, reliability=ReliabilityPolicy.RELIABLE,
                             durability=DurabilityPolicy.TRANSIENT_LOCAL)
        for camera in cameras:
            self.create_subscription(Image, f"/{camera}/image_raw",
                                     lambda msg, camera=camera: self.on_image(camera, msg), image_qos)
        self.create_subscription(SceneGraph, "/task/scene_graph", lambda msg: self.on_graph("scene", msg), latched)
        self.create_subscription(SceneGraph, "/task/goal_graph", lambda msg: self.on_graph("goal", msg), latched)
        self.create_subscription(BuildStatus, "/task/build_status", self.on_build_status, 10)
        self.create_subscription(Question, "/task/question", self.on_question, latched)
        self.create_timer(RESEND_PERIOD_S, self.resend_to_new_subscribers)

    def on_image(self, camera: str, msg: Image) -> None:
        channel = self.image_channels[camera]
        # converting a frame nobody watches would cost a copy of every image for nothing
        if not channel.has_sinks() or not self.image_rate.allow(camera):
            return
        try:
            image = raw_image(int(msg.width), int(msg.height), msg.encoding, int(msg.step), bytes(msg.data),
                              msg.header.frame_id, stamp_ns(msg.header.stamp.sec, msg.header.stamp.nanosec))
        except InvalidInput as error:
            self.get_logger().warning(f"/{camera}/image_raw frame not shown: {error}",
                                      throttle_duration_sec=WARN_THROTTLE_S)
            return
        channel.log(image)

    def on_graph(self, which: str, msg: SceneGraph) -> None:
        boxes, skipped = graph_boxes(graph_dict(msg))
        if skipped:
            self.get_logger().warning(f"/task/{which}_graph: {len(skipped)} node(s) not drawn: {'; '.join(skipped)}",
                                      throttle_duration_sec=WARN_THROTTLE_S)
        update = scene_update(boxes, msg.header.frame_id or BASE_FRAME,
                              stamp_ns(msg.header.stamp.sec, msg.header.stamp.nanosec))
        self._log_latest(self.graph_channels[which], update)

    def on_build_status(self, msg: BuildStatus) -> None:
        status = build_status_dict({"state": msg.state, "node_index": msg.node_index, "node_count": msg.node_count,
                                    "concepts": list(msg.concepts), "chosen_object": msg.chosen_object,
                                    "attempts": msg.attempts, "message": msg.message},
                                   stamp_ns(msg.header.stamp.sec, msg.header.stamp.nanosec))
        self._log_latest(self.status_channel, status)

    def on_question(self, msg: Question) -> None:
        question = question_dict({"id": msg.id, "attempt": msg.attempt, "kind": msg.kind, "text": msg.text,
                                  "node_index": msg.node_index, "choices": list(msg.choices),
                                  "answers": list(msg.answers)},
                                 stamp_ns(msg.header.stamp.sec, msg.header.stamp.nanosec))
        self._log_latest(self.question_channel, question)

    def _log_latest(self, channel, message) -> None:
        with self.latest_lock:
            self.latest[channel.topic()] = (channel, message)
        channel.log(message)

    def resend_to_new_subscribers(self) -> None:
        topics = self.listener.take()
        if not topics:
            return
        with self.latest_lock:
            again = [self.latest[topic] for topic in topics if topic in self.latest]
        # sent to every client: a repeated graph or status replaces the same entities, so others see no change
        for channel, message in again:
            channel.log(message)

    def destroy_node(self) -> None:
        self.server.stop()
        super().destroy_node()


def main(args=None) -> None:
    rclpy.init(args=args)
    node = None
    try:
        node = LiveViewNode()
        executor = SingleThreadedExecutor()
        executor.add_node(node)
        # rclpy can miss waking the executor on SIGTERM: the watchdog wakes it, and ends a stalled exit
        exit_within_after_stop("live_view", stopped=lambda: not rclpy.ok(), wake=executor.wake)
        executor.spin()
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except ServeError as error:
        print(f"live_view: {error}", flush=True)
        raise SystemExit(2) from None
    finally:
        if node is not None:
            node.destroy_node()
        rclpy.try_shutdown()


if __name__ == "__main__":
    main()
