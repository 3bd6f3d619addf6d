"""`ros2 topic pub`, `ros2 topic echo` and `ros2 topic list`."""

from __future__ import annotations

import sys
import time
from dataclasses import dataclass

import yaml

from hiviscont_ros2.convert import fill_message, message_to_csv, message_to_yaml, parse_values
from hiviscont_ros2.interfaces import get_message_class
from hiviscont_ros2.node import (cli_node, default_node_name, find_by_type, print_names_and_types, settle, settle_graph,
                                 topic_names_and_types)


class TopicError(RuntimeError):
    pass


@dataclass
class QosChoice:
    """QoS options from the command line; None means 'not given'."""

    reliability: str | None = None   # reliable | best_effort
    durability: str | None = None    # transient_local | volatile
    depth: int | None = None
    history: str | None = None       # keep_last | keep_all
    profile: str | None = None       # a QoSPresetProfiles short key (--qos-profile)


QOS_PRESETS = ("unknown", "default", "system_default", "sensor_data", "services_default", "parameters",
               "parameter_events", "action_status_default", "best_available")


def _qos_profile(preset: str, reliable: bool | None, transient_local: bool | None, choice: QosChoice,
                 profile: str | None = None):
    """The preset (--qos-profile, else the verb's default), adapted to the publishers where
    reliable/transient_local are given, then the explicit --qos-* options on top."""
    import copy

    from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSPresetProfiles, ReliabilityPolicy

    result = copy.copy(QoSPresetProfiles.get_from_short_key(profile or preset))
    if reliable is not None:
        result.reliability = ReliabilityPolicy.RELIABLE if reliable else ReliabilityPolicy.BEST_EFFORT
    if transient_local is not None:
        result.durability = DurabilityPolicy.TRANSIENT_LOCAL if transient_local else DurabilityPolicy.VOLATILE
    if choice.reliability is not None:
        result.reliability = ReliabilityPolicy.get_from_short_key(choice.reliability)
    if choice.durability is not None:
        result.durability = DurabilityPolicy.get_from_short_key(choice.durability)
    if choice.history is not None:
        result.history = HistoryPolicy.get_from_short_key(choice.history)
    if choice.depth is not None:
        result.depth = choice.depth
    return result


# --- pub ----------------------------------------------------------------------------------------

def publish(topic: str, type_name: str, values: str, *, rate: float, once: bool, times: int,
            wait_matching: int | None, max_wait: float | None, keep_alive: float, print_nth: int,
            node_name: str | None, qos: QosChoice) -> int:
    import rclpy
    from rclpy.duration import Duration

    msg_class = get_message_class(type_name)
    values_dict = parse_values(values, allow_empty=False)
    if once:
        times = 1
    if wait_matching is None:
        wait_matching = 1 if times else 0
    # Validate the values before touching the graph (errors exit before anything is published).
    fill_message(msg_class(), values_dict, stamp=_zero_time())
    with cli_node(node_name or default_node_name()) as node:
        profile = _qos_profile("default", None, None, qos, qos.profile)
        publisher = node.create_publisher(msg_class, topic, profile)
        started = time.monotonic()
        ticks = 0
        while publisher.get_subscription_count() < wait_matching:
            if ticks % 10 == 0:
                print(f"Waiting for at least {wait_matching} matching subscription(s)...", flush=True)
            if max_wait is not None and time.monotonic() - started > max_wait:
                raise TopicError(f"no {wait_matching} matching subscription(s) on '{topic}' within {max_wait:g} s")
            ticks += 1
            time.sleep(0.1)
        msg = fill_message(msg_class(), values_dict, stamp=node.get_clock().now().to_msg())
        restamp = _mentions_stamps(values_dict)
        print("publisher: beginning loop", flush=True)
        period = 1.0 / rate if rate > 0 else 0.0
        count = 0
        next_time = time.monotonic()
        while rclpy.ok():
            if restamp and count:
                # `header: auto` / `stamp: now` mean the time of each publication, as in ros2cli
                msg = fill_message(msg_class(), values_dict, stamp=node.get_clock().now().to_msg())
            publisher.publish(msg)
            count += 1
            if print_nth and count % print_nth == 0:
                print(f"publishing #{count}: {msg!r}\n", flush=True)
            if times and count >= times:
                break
            next_time += period
            delay = next_time - time.monotonic()
            rclpy.spin_once(node, timeout_sec=max(0.0, delay))
            while time.monotonic() < next_time:
                time.sleep(min(0.01, max(0.0, next_time - time.monotonic())))
        # Stay up until reliable subscribers acknowledged the last message, so it is delivered.
        if keep_alive > 0:
            publisher.wait_for_all_acked(Duration(seconds=keep_alive))
            time.sleep(min(keep_alive, 0.1))
        node.destroy_publisher(publisher)
    return 0


def _mentions_stamps(values) -> bool:
    if isinstance(values, dict):
        return any(_mentions_stamps(v) for v in values.values())
    if isinstance(values, list):
        return any(_mentions_stamps(v) for v in values)
    return values in ("auto", "now")


def _zero_time():
    from builtin_interfaces.msg import Time

    return Time()


# --- echo ---------------------------------------------------------------------------------------

def _wait_for_type(node, topic: str, wait: float) -> str:
    deadline = time.monotonic() + wait
    while True:
        types = dict(node.get_topic_names_and_types()).get(topic)
        if types:
            if len(types) > 1:
                raise TopicError(f"Cannot echo topic '{topic}', as it contains more than one type: "
                                 f"[{', '.join(types)}]")
            return types[0]
        if time.monotonic() >= deadline:
            raise TopicError(f"Could not determine the type for the passed topic '{topic}' "
                             f"(no publisher seen within {wait:g} s; give the type explicitly)")
        settle(node, 0.1)


def _subscription_type(node, topic: str, type_name: str | None, discovery_wait: float,
                       timeout: float | None) -> tuple[type, float]:
    """The message class to subscribe with (the graph's, when no type was given) and how long
    discovery may still wait: echo and hz both wait at most their own timeout."""
    wait = discovery_wait if timeout is None else min(discovery_wait, timeout)
    if type_name is None:
        type_name = _wait_for_type(node, topic, wait)
    return get_message_class(type_name), wait


def _publisher_qos(node, topic: str, choice: QosChoice, wait: float):
    """Subscribe with QoS that matches the publishers (as ros2cli): reliable when all publishers are
    reliable, transient local when all are transient local, so latched topics are received."""
    from rclpy.qos import DurabilityPolicy, ReliabilityPolicy

    deadline = time.monotonic() + wait
    infos = node.get_publishers_info_by_topic(topic)
    while not infos and time.monotonic() < deadline:
        settle(node, 0.1)
        infos = node.get_publishers_info_by_topic(topic)
    if not infos:
        return _qos_profile("sensor_data", None, None, choice, choice.profile)
    reliable = all(i.qos_profile.reliability == ReliabilityPolicy.RELIABLE for i in infos)
    latched = all(i.qos_profile.durability == DurabilityPolicy.TRANSIENT_LOCAL for i in infos)
    if not reliable and any(i.qos_profile.reliability == ReliabilityPolicy.RELIABLE for i in infos):
        print("Some, but not all, publishers are offering RELIABLE reliability. Falling back to "
              "BEST_EFFORT as it will connect to all publishers.", file=sys.stderr)
    if not latched and any(i.qos_profile.durability == DurabilityPolicy.TRANSIENT_LOCAL for i in infos):
        print("Some, but not all, publishers are offering TRANSIENT_LOCAL durability. Falling back to "
              "VOLATILE as it will connect to all publishers.", file=sys.stderr)
    return _qos_profile("sensor_data", reliable, latched, choice, choice.profile)


def _select_field(msg, field: str):
    """The sub-field `a.b.c` of a message; ros2cli's error text when one part does not exist."""
    parts = [p for p in field.split(".") if p]
    value = msg
    for part in parts:
        if not hasattr(value, "get_fields_and_field_types") or part not in value.get_fields_and_field_types():
            raise TopicError(f"Invalid field '{'.'.join(parts)}': '{type(value).__name__}' object has no "
                             f"attribute '{part}'")
        value = getattr(value, part)
    return value


def _filter_function(expression: str):
    """`--filter EXPR`: a Python expression of `m` (the message, or the selected field)."""
    try:
        code = compile(expression, "<filter>", "eval")
    except SyntaxError as exc:
        raise TopicError(f"Invalid filter expression '{expression}': {exc.msg}") from None

    def accept(m) -> bool:
        try:
            return bool(eval(code, {}, {"m": m}))  # noqa: S307 - the user's own expression, as ros2cli
        except Exception as exc:  # a wrong expression is the user's error, not ours
            raise TopicError(f"Filter expression '{expression}' failed: {exc!r}") from None

    return accept


def echo(topic: str, type_name: str | None, *, once: bool, timeout: float | None, full_length: bool,
         truncate_length: int, no_arr: bool, no_str: bool, flow_style: bool, field: str | None,
         discovery_wait: float, qos: QosChoice, csv: bool = False, filter_expr: str | None = None,
         message_info: bool = False, raw: bool = False) -> int:
    import rclpy

    if field is not None and not [p for p in field.split(".") if p]:
        raise TopicError(f"Invalid field value '{field}'")
    accept = _filter_function(filter_expr) if filter_expr else None
    with cli_node() as node:
        started = time.monotonic()
        msg_class, wait = _subscription_type(node, topic, type_name, discovery_wait, timeout)
        if qos.durability is None or qos.reliability is None:
            profile = _publisher_qos(node, topic, qos, wait=min(wait, 3.5))
        else:
            profile = _qos_profile("sensor_data", None, None, qos, qos.profile)
        truncate = None if full_length else truncate_length
        received = 0

        def on_message(msg, info) -> None:
            nonlocal received
            if once and received:
                return
            value = msg if raw or field is None else _select_field(msg, field)
            if accept is not None and not accept(value):
                return
            received += 1
            out = []
            if not hasattr(value, "get_fields_and_field_types"):
                # a plain field (or --raw bytes): the Python value, untruncated, as ros2cli prints it
                if message_info:
                    out.append(f"---Got new message, message info:---\n{info}\n---Message data:---\n")
                out.append(f"{value}\n---\n")
            elif csv:
                line = message_to_csv(value, truncate, no_arr, no_str)
                if message_info:
                    line = ",".join(str(v) for v in info.values()) + "," + line
                out.append(line + "\n")
            else:
                if message_info:
                    out.append(yaml.safe_dump(dict(info)) + "---\n")
                out.append(message_to_yaml(value, truncate, no_arr, no_str, flow_style) + "---\n")
            sys.stdout.write("".join(out))
            sys.stdout.flush()

        node.create_subscription(msg_class, topic, on_message, profile, raw=raw)
        while rclpy.ok() and not (once and received):
            if timeout is not None:
                left = timeout - (time.monotonic() - started)
                if left <= 0:
                    break  # ros2cli: the timeout ends the echo, exit 0 whether or not a message came
                rclpy.spin_once(node, timeout_sec=min(0.1, left))
            else:
                rclpy.spin_once(node, timeout_sec=0.1)
    return 0


# --- list ---------------------------------------------------------------------------------------

def list_topics(show_types: bool, count: bool, include_hidden: bool, spin_time: float,
                verbose: bool = False) -> int:
    with cli_node() as node:
        settle_graph(node, spin_time)
        topics = topic_names_and_types(node, include_hidden)
        counts = {name: (node.count_publishers(name), node.count_subscribers(name)) for name, _ in topics}
    if not verbose or count:
        return print_names_and_types(topics, show_types, count)
    # -v: the topics with publishers, then those with subscribers, each with its endpoint count
    for title, index, noun in (("Published topics:", 0, "publisher"), ("Subscribed topics:", 1, "subscriber")):
        print(title)
        for name, types in topics:
            n = counts[name][index]
            if n:
                print(f" * {name} [{', '.join(types)}] {n} {noun if n == 1 else noun + 's'}")
        print()
    return 0


def find_topics(type_name: str, count: bool, include_hidden: bool, spin_time: float) -> int:
    """`ros2 topic find <type>`: the topics of that type."""
    return find_by_type(topic_names_and_types, type_name, "msg", count, include_hidden, spin_time)




def topic_info(topic: str, verbose: bool, spin_time: float) -> int:
    with cli_node() as node:
        settle_graph(node, spin_time)
        types = dict(node.get_topic_names_and_types()).get(topic)
        if not types:
            raise TopicError(f"Unknown topic '{topic}'")
        publishers = node.get_publishers_info_by_topic(topic)
        subscriptions = node.get_subscriptions_info_by_topic(topic)
    print(f"Type: {'; '.join(types)}")
    if verbose:
        print()
    print(f"Publisher count: {len(publishers)}")
    if verbose:
        print()
        for info in publishers:
            print(info, end="\n\n")
    print(f"Subscription count: {len(subscriptions)}")
    if verbose:
        print()
        for info in subscriptions:
            print(info, end="\n\n")
    return 0


def topic_type(topic: str, spin_time: float) -> int:
    with cli_node() as node:
        settle_graph(node, spin_time)
        types = dict(node.get_topic_names_and_types()).get(topic)
    if not types:
        raise TopicError(f"Unknown topic '{topic}'")
    print(*types, sep="\n")
    return 0


def topic_hz(topic: str, type_name: str | None, *, window: int, timeout: float | None,
             discovery_wait: float, qos: QosChoice) -> int:
    """Print the receive rate once a second, in ros2cli's format. Messages are taken serialized
    (raw), so the rate of camera images is measured without converting them."""
    import statistics

    import rclpy

    with cli_node() as node:
        started = time.monotonic()
        msg_class, wait = _subscription_type(node, topic, type_name, discovery_wait, timeout)
        profile = _publisher_qos(node, topic, qos, wait=min(wait, 3.5))
        stamps: list[float] = []
        received = 0

        def on_message(_raw) -> None:
            nonlocal received
            received += 1
            stamps.append(time.monotonic())
            del stamps[:-(window + 1)]

        node.create_subscription(msg_class, topic, on_message, profile, raw=True)
        next_print = time.monotonic() + 1.0
        while rclpy.ok():
            if timeout is not None and time.monotonic() - started >= timeout:
                break
            rclpy.spin_once(node, timeout_sec=0.05)
            if time.monotonic() >= next_print:
                next_print += 1.0
                if len(stamps) >= 2:
                    gaps = [b - a for a, b in zip(stamps, stamps[1:])]
                    mean = sum(gaps) / len(gaps)
                    deviation = statistics.pstdev(gaps) if len(gaps) > 1 else 0.0
                    print(f"average rate: {1.0 / mean:.3f}\n\tmin: {min(gaps):.3f}s max: {max(gaps):.3f}s "
                          f"std dev: {deviation:.5f}s window: {len(gaps) + 1}", flush=True)
    if timeout is not None and received < 2:
        raise TopicError(f"fewer than two messages received on '{topic}' within {timeout:g} s")
    return 0


def _human_size(value: float, unit: str) -> str:
    scale = {"B": 1.0, "KB": 1e3, "MB": 1e6}[unit]
    return f"{value / scale:.2f} {unit}"


def topic_bw(topic: str, *, window: int, timeout: float | None, discovery_wait: float, qos: QosChoice) -> int:
    """`ros2 topic bw`: bytes per second of the serialized messages over the last `window`
    messages, printed once a second in ros2cli's layout (one unit, chosen by the rate)."""
    import rclpy

    with cli_node() as node:
        started = time.monotonic()
        msg_class, wait = _subscription_type(node, topic, None, discovery_wait, timeout)
        profile = _publisher_qos(node, topic, qos, wait=min(wait, 3.5))
        samples: list[tuple[float, int]] = []

        def on_message(raw) -> None:
            samples.append((time.monotonic(), len(raw)))
            del samples[:-window]

        node.create_subscription(msg_class, topic, on_message, profile, raw=True)
        print(f"Subscribed to [{topic}]", flush=True)
        next_print = time.monotonic() + 1.0
        while rclpy.ok() and (timeout is None or time.monotonic() - started < timeout):
            rclpy.spin_once(node, timeout_sec=0.05)
            if time.monotonic() < next_print:
                continue
            next_print += 1.0
            if len(samples) < 2:
                continue
            sizes = [size for _, size in samples]
            span = time.monotonic() - samples[0][0]
            rate = sum(sizes) / span if span > 0 else 0.0
            unit = "B" if rate < 1e3 else "KB" if rate < 1e6 else "MB"
            mean = sum(sizes) / len(sizes)
            print(f"{_human_size(rate, unit)}/s from {len(sizes)} messages\n\tMessage size mean: "
                  f"{_human_size(mean, unit)} min: {_human_size(min(sizes), unit)} "
                  f"max: {_human_size(max(sizes), unit)}", flush=True)
    return 0


def topic_delay(topic: str, *, window: int, timeout: float | None, discovery_wait: float,
                qos: QosChoice) -> int:
    """`ros2 topic delay`: now minus header.stamp of each message, printed once a second."""
    import statistics

    import rclpy
    from rclpy.time import Time

    with cli_node() as node:
        started = time.monotonic()
        msg_class, wait = _subscription_type(node, topic, None, discovery_wait, timeout)
        fields = msg_class.get_fields_and_field_types()
        if fields.get("header") != "std_msgs/Header":
            raise TopicError(f"msg does not have header: {topic} is {msg_class.__module__.split('.')[0]}/msg/"
                             f"{msg_class.__name__}")
        profile = _publisher_qos(node, topic, qos, wait=min(wait, 3.5))
        delays: list[float] = []

        def on_message(msg) -> None:
            now = node.get_clock().now()
            delays.append((now - Time.from_msg(msg.header.stamp, clock_type=now.clock_type)).nanoseconds * 1e-9)
            del delays[:-window]

        node.create_subscription(msg_class, topic, on_message, profile)
        next_print = time.monotonic() + 1.0
        while rclpy.ok() and (timeout is None or time.monotonic() - started < timeout):
            rclpy.spin_once(node, timeout_sec=0.05)
            if time.monotonic() >= next_print:
                next_print += 1.0
                if delays:
                    print(f"average delay: {sum(delays) / len(delays):.3f}\n\tmin: {min(delays):.3f}s "
                          f"max: {max(delays):.3f}s std dev: {statistics.pstdev(delays):.5f}s "
                          f"window: {len(delays)}", flush=True)
    return 0
