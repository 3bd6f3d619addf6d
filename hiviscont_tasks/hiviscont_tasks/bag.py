"""Recording the graph's topics to a ROS 2 bag (MCAP) and playing one back: the ROS glue.

The recorder (``ros2 run hiviscont_tasks bag_record --ros-args -p output:=FILE``) subscribes to
every topic of the graph as it is discovered (or to the ones named in ``topics``), with the QoS
its publishers offer (transient local topics such as the scene graphs arrive latched), and writes
each message exactly as received, serialized, with ``hiviscont.recording.bag.BagWriter``. Nothing
is decimated: images arrive at the camera rate. SIGINT or SIGTERM finishes the file.

The player republishes a bag's messages at their recorded timing (scaled by a rate), each topic
with the QoS it was recorded with.
"""

from __future__ import annotations

import importlib
import time
from collections.abc import Callable, Iterable
from pathlib import Path

import rclpy
from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

from hiviscont.recording.bag import (BagError, BagWriter, Qos, check_topics, playback_offsets, read_messages,
                                     summarise)

RECORDER_NODE_NAME = "bag_recorder"
# /parameter_events says nothing about a run and every node publishes it
DEFAULT_EXCLUDE = ("/parameter_events",)
# deep enough that a slow disk write does not drop frames at 10 Hz, shallow enough for 1 MB images
RECORD_DEPTH = 20


def message_class(type_name: str):
    """The Python class of "pkg/msg/Type"; BagError when its package is not installed."""
    package, _, name = type_name.rpartition("/")
    package = package.replace("/", ".")
    try:
        return getattr(importlib.import_module(package), name)
    except (ImportError, AttributeError, ValueError):
        raise BagError(f"message type {type_name} is not installed here (source scripts/env.sh)") from None


def free_path(path: Path) -> Path:
    """`path`, or when it exists the first free <stem>.<n><suffix> beside it: a restarted recorder
    (run_nodes.sh --respawn) must not overwrite what it recorded before."""
    candidate, n = path, 1
    while candidate.exists():
        candidate = path.with_name(f"{path.stem}.{n}{path.suffix}")
        n += 1
    return candidate


def _hidden(topic: str) -> bool:
    return any(part.startswith("_") for part in topic.split("/"))


def offered_qos(endpoints) -> Qos | None:
    """What every publisher of a topic offers (None when it has none yet): a subscription asking for
    more than one of them offers (reliable of a best-effort one, latched of a volatile one) gets nothing."""
    if not endpoints:
        return None
    reliable = all(e.qos_profile.reliability == ReliabilityPolicy.RELIABLE for e in endpoints)
    latched = all(e.qos_profile.durability == DurabilityPolicy.TRANSIENT_LOCAL for e in endpoints)
    # discovery does not carry a publisher's depth; our latched topics keep one message
    return Qos("reliable" if reliable else "best_effort", "transient_local" if latched else "volatile",
               1 if latched else 10)


def qos_profile(qos: Qos, depth: int | None = None) -> QoSProfile:
    return QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=depth or qos.depth,
                      reliability=(ReliabilityPolicy.RELIABLE if qos.reliability == "reliable"
                                   else ReliabilityPolicy.BEST_EFFORT),
                      durability=(DurabilityPolicy.TRANSIENT_LOCAL if qos.durability == "transient_local"
                                  else DurabilityPolicy.VOLATILE))


class BagRecorder(Node):
    """Subscribes to the graph's topics as they appear and writes what arrives to an MCAP bag."""

    def __init__(self, output: str = "", topics: Iterable[str] = (), exclude: Iterable[str] = DEFAULT_EXCLUDE,
                 include_hidden: bool = False, compression: str = "zstd", discovery_period_s: float = 0.5,
                 overwrite: bool = False, node_name: str = RECORDER_NODE_NAME, **kwargs) -> None:
        super().__init__(node_name, **kwargs)
        # ROS parameters override the constructor's values (ros2 run ... --ros-args -p output:=FILE)
        output = self.declare_parameter("output", output).value
        topics = list(self.declare_parameter("topics", list(topics) or [""]).value)
        exclude = list(self.declare_parameter("exclude", list(exclude) or [""]).value)
        include_hidden = bool(self.declare_parameter("include_hidden", include_hidden).value)
        compression = self.declare_parameter("compression", compression).value
        period = float(self.declare_parameter("discovery_period_s", discovery_period_s).value)
        overwrite = bool(self.declare_parameter("overwrite", overwrite).value)
        if not output:
            raise BagError("the recorder needs an output file (parameter output)")
        if not overwrite:
            output = str(free_path(Path(output)))
        self._topics = {t for t in topics if t} or None
        self._exclude = {t for t in exclude if t}
        self._include_hidden = include_hidden
        self.writer = BagWriter(Path(output), compression=compression)
        self._recording: dict[str, object] = {}
        self._reported_types: set[str] = set()
        self.create_timer(period, self.discover)
        self.discover()
        self.get_logger().info(f"recording to {output}")

    def _wanted(self, topic: str) -> bool:
        if self._topics is not None:
            return topic in self._topics
        return topic not in self._exclude and (self._include_hidden or not _hidden(topic))

    def discover(self) -> None:
        for topic, types in self.get_topic_names_and_types():
            if topic in self._recording or not self._wanted(topic):
                continue
            if len(types) != 1:
                if topic not in self._reported_types:
                    self._reported_types.add(topic)
                    self.get_logger().warning(f"not recording {topic}: published with several types {types}")
                continue
            qos = offered_qos(self.get_publishers_info_by_topic(topic))
            if qos is None:
                continue  # subscribers only: wait for a publisher to learn what it offers
            try:
                kind = message_class(types[0])
            except BagError as error:
                if topic not in self._reported_types:
                    self._reported_types.add(topic)
                    self.get_logger().warning(f"not recording {topic}: {error}")
                continue
            channel = self.writer.channel(topic, types[0], qos)
            self._recording[topic] = self.create_subscription(
                kind, topic, self._writer_for(channel), qos_profile(qos, max(qos.depth, RECORD_DEPTH)), raw=True)
            self.get_logger().info(f"recording {topic} ({types[0]}, {qos.reliability}, {qos.durability})")

    def _writer_for(self, channel: int) -> Callable:
        def write(data: bytes, info) -> None:
            received = int(info.get("received_timestamp") or 0) or time.time_ns()
            published = int(info.get("source_timestamp") or 0) or received
            self.writer.write(channel, data, received, published)
        return write

    @property
    def recorded_topics(self) -> list[str]:
        return sorted(self._recording)

    def close(self) -> None:
        self.writer.close()


def record(output: str, topics: Iterable[str] = (), exclude: Iterable[str] = DEFAULT_EXCLUDE,
           include_hidden: bool = False, duration_s: float | None = None, overwrite: bool = False,
           log: Callable[[str], None] = print) -> int:
    """Record until Ctrl-C (or for `duration_s`); the file is finished either way."""
    context = rclpy.Context()
    rclpy.init(context=context)
    recorder = None
    try:
        recorder = BagRecorder(output, topics, exclude, include_hidden, overwrite=overwrite, context=context)
        executor = SingleThreadedExecutor(context=context)
        executor.add_node(recorder)
        deadline = None if duration_s is None else time.monotonic() + duration_s
        while context.ok() and (deadline is None or time.monotonic() < deadline):
            executor.spin_once(timeout_sec=0.1)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        if recorder is not None:
            recorder.close()
            log(f"bag record: {recorder.writer.message_count} messages on {len(recorder.recorded_topics)} "
                f"topics in {recorder.writer.path}")
            recorder.destroy_node()
        rclpy.try_shutdown(context=context)
    return 0


def play(path: str, rate: float = 1.0, topics: Iterable[str] | None = None, delay_s: float = 1.0,
         linger_s: float = 1.0, log: Callable[[str], None] = print) -> int:
    """Republish a bag's messages at their recorded timing; BagError for a bag that cannot be played."""
    if not rate > 0:
        raise BagError(f"--rate must be > 0, got {rate}")
    summary = summarise(path)
    selected = check_topics(summary, topics)
    chosen = [t for t in summary.topics if selected is None or t.topic in selected]
    if not any(t.count for t in chosen):
        raise BagError(f"{summary.path} holds no messages{' on ' + ', '.join(selected) if selected else ''}")
    kinds = {}
    for topic in chosen:
        try:
            kinds[topic.topic] = message_class(topic.type)
        except BagError as error:
            log(f"bag play: skipping {topic.topic}: {error}")
    if not kinds:
        raise BagError("none of the bag's message types is installed here (source scripts/env.sh)")
    context = rclpy.Context()
    rclpy.init(context=context)
    node = rclpy.create_node("bag_player", context=context)
    try:
        publishers = {t.topic: node.create_publisher(kinds[t.topic], t.topic, qos_profile(t.qos))
                      for t in chosen if t.topic in kinds}
        log(f"bag play: {summary.path}, {sum(t.count for t in chosen if t.topic in kinds)} messages on "
            f"{len(publishers)} topics over {summary.duration_s / rate:.1f} s (rate {rate:g})")
        time.sleep(delay_s)  # discovery: a volatile topic's first messages would reach nobody
        started = time.monotonic()
        published, scheduled_s, published_s = 0, 0.0, 0.0
        for offset, message in playback_offsets(read_messages(summary.path, list(publishers)), rate):
            wait = started + offset - time.monotonic()
            if wait > 0:
                time.sleep(wait)
            publishers[message.topic].publish(message.data)
            published += 1
            scheduled_s, published_s = offset, time.monotonic() - started
        time.sleep(linger_s)  # reliable delivery of the last messages, latched ones to late joiners
        log(f"bag play: published {published} messages over {published_s:.3f} s "
            f"(scheduled {scheduled_s:.3f} s)")
    except KeyboardInterrupt:
        log("bag play: interrupted")
        return 130
    finally:
        node.destroy_node()
        rclpy.try_shutdown(context=context)
    return 0


def main(args=None) -> None:
    """`ros2 run hiviscont_tasks bag_record --ros-args -p output:=FILE [-p topics:="[...]"]`."""
    rclpy.init(args=args)
    recorder = None
    try:
        recorder = BagRecorder()
        executor = SingleThreadedExecutor()
        executor.add_node(recorder)
        executor.spin()
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except BagError as error:
        print(f"bag_record: {error}", flush=True)
        raise SystemExit(2) from None
    finally:
        if recorder is not None:
            recorder.close()
            # printed, not logged: after a signal the context that /rosout needs is already gone
            print(f"bag_record: wrote {recorder.writer.message_count} messages on "
                  f"{len(recorder.recorded_topics)} topics to {recorder.writer.path}", flush=True)
            recorder.destroy_node()
        rclpy.try_shutdown()


if __name__ == "__main__":
    main()
