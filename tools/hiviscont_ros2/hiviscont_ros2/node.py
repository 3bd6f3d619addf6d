"""The short-lived node each `ros2` verb uses, and graph queries on it."""

from __future__ import annotations

import os
import sys
import threading
import time
from collections.abc import Iterator
from contextlib import contextmanager

# ros2cli names its own nodes with this prefix; a leading underscore hides them from `node list`.
NODE_NAME_PREFIX = "_ros2cli"


def default_node_name() -> str:
    return f"{NODE_NAME_PREFIX}_{os.getpid()}"


# -s/--use-sim-time of the verb being run (cli.main sets it): the command's node reads /clock
USE_SIM_TIME = False
SHUTDOWN_WAIT_S = 5.0  # the most a verb waits for its node's teardown once its work is done


@contextmanager
def cli_node(name: str | None = None, use_sim_time: bool | None = None) -> Iterator:
    import rclpy
    from rclpy.parameter import Parameter

    rclpy.init()
    sim = USE_SIM_TIME if use_sim_time is None else use_sim_time
    overrides = [Parameter("use_sim_time", Parameter.Type.BOOL, True)] if sim else []
    node = rclpy.create_node(name or default_node_name(), start_parameter_services=False,
                             parameter_overrides=overrides)
    try:
        yield node
    finally:
        # a middleware teardown that stalls (seen on a busy 2-core machine: a verb whose work was
        # done still running after 60 s) must not hold the command: it gets SHUTDOWN_WAIT_S
        def teardown() -> None:
            node.destroy_node()
            rclpy.try_shutdown()

        worker = threading.Thread(target=teardown, name="ros2-cli-teardown", daemon=True)
        worker.start()
        worker.join(SHUTDOWN_WAIT_S)
        if worker.is_alive():
            print(f"warning: the ROS 2 teardown did not finish within {SHUTDOWN_WAIT_S:g} s; exiting without it",
                  file=sys.stderr, flush=True)


def is_hidden_name(name: str) -> bool:
    """ros2cli's rule: a topic/service/node is hidden when a token of its name starts with '_'."""
    return any(token.startswith("_") for token in name.split("/") if token)


def settle(node, seconds: float) -> None:
    """Let discovery run for a while (graph state is filled by the middleware's own threads)."""
    import rclpy

    deadline = time.monotonic() + seconds
    while time.monotonic() < deadline:
        rclpy.spin_once(node, timeout_sec=min(0.05, max(0.0, deadline - time.monotonic())))


def _graph_snapshot(node) -> tuple:
    return (tuple(sorted(node.get_node_names_and_namespaces())),
            tuple(sorted((n, tuple(t)) for n, t in node.get_topic_names_and_types())),
            tuple(sorted((n, tuple(t)) for n, t in node.get_service_names_and_types())))


def settle_graph(node, spin_time: float, quiet_time: float = 0.3, max_time: float = 5.0) -> None:
    """Wait spin_time for discovery, then on (up to max_time in all) while the graph still changes
    (see cli.DEFAULT_SPIN_TIME for why the wait is seconds long)."""
    started = time.monotonic()
    settle(node, spin_time)
    last = _graph_snapshot(node)
    last_change = time.monotonic()
    while time.monotonic() - started < max_time and time.monotonic() - last_change < quiet_time:
        settle(node, 0.05)
        snapshot = _graph_snapshot(node)
        if snapshot != last:
            last, last_change = snapshot, time.monotonic()


def topic_names_and_types(node, include_hidden: bool = False) -> list[tuple[str, list[str]]]:
    return [(name, types) for name, types in node.get_topic_names_and_types()
            if include_hidden or not is_hidden_name(name)]


def service_names_and_types(node, include_hidden: bool = False) -> list[tuple[str, list[str]]]:
    return [(name, types) for name, types in node.get_service_names_and_types()
            if include_hidden or not is_hidden_name(name)]


def node_full_names(node, include_hidden: bool = False) -> list[str]:
    names = []
    for name, namespace in node.get_node_names_and_namespaces():
        if not include_hidden and name.startswith("_"):
            continue
        names.append(namespace.rstrip("/") + "/" + name)
    return sorted(names)


def print_names_and_types(entries: list[tuple[str, list[str]]], show_types: bool, count: bool) -> int:
    """What `service list` and `topic list` print: a count, or one name a line (with its types)."""
    if count:
        print(len(entries))
        return 0
    for name, types in entries:
        print(f"{name} [{', '.join(types)}]" if show_types else name)
    sys.stdout.flush()
    return 0


def absolute_name(name: str) -> str:
    return name if name.startswith("/") else "/" + name


def node_info(node_name: str, include_hidden: bool, spin_time: float) -> int:
    """`ros2 node info`: the endpoints of one node, in ros2cli's layout (an empty section prints an
    empty line)."""
    from rclpy.action import get_action_client_names_and_types_by_node, get_action_server_names_and_types_by_node

    full = absolute_name(node_name)
    with cli_node() as node:
        settle_graph(node, spin_time)
        matches = [(n, ns) for n, ns in node.get_node_names_and_namespaces()
                   if ns.rstrip("/") + "/" + n == full]
        if not matches:
            raise RuntimeError(f"Unable to find node '{node_name}'")
        if len(matches) > 1:
            print(f'There are {len(matches)} nodes in the graph with the exact name "{full}". '
                  "You are seeing information about only one of them.", file=sys.stderr)
        name, namespace = matches[0]
        sections = [
            ("Subscribers", node.get_subscriber_names_and_types_by_node(name, namespace)),
            ("Publishers", node.get_publisher_names_and_types_by_node(name, namespace)),
            ("Service Servers", node.get_service_names_and_types_by_node(name, namespace)),
            ("Service Clients", node.get_client_names_and_types_by_node(name, namespace)),
            ("Action Servers", get_action_server_names_and_types_by_node(node, name, namespace)),
            ("Action Clients", get_action_client_names_and_types_by_node(node, name, namespace)),
        ]
    print(full)
    for title, entries in sections:
        print(f"  {title}:")
        shown = [f"    {n}: {', '.join(t)}" for n, t in entries if include_hidden or not is_hidden_name(n)]
        print(*shown, sep="\n")
    return 0


def find_by_type(names_and_types, type_name: str, kind: str, count: bool, include_hidden: bool,
                 spin_time: float) -> int:
    """`ros2 topic find` / `ros2 service find`: the names `names_and_types(node, include_hidden)`
    lists with the type (`pkg/Name` read as `pkg/<kind>/Name`), or their count."""
    parts = type_name.split("/")
    wanted = f"{parts[0]}/{kind}/{parts[1]}" if len(parts) == 2 else type_name
    with cli_node() as graph_node:
        settle_graph(graph_node, spin_time)
        names = [name for name, types in names_and_types(graph_node, include_hidden) if wanted in types]
    if count:
        print(len(names))
    elif names:
        print(*names, sep="\n")
    return 0
