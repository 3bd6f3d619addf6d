"""`ros2 service call` and `ros2 service list`."""

from __future__ import annotations

import time

from hiviscont_ros2.convert import fill_message, parse_values
from hiviscont_ros2.interfaces import parse_interface_name
from hiviscont_ros2.node import (NODE_NAME_PREFIX, cli_node, find_by_type, print_names_and_types,
                                 service_names_and_types, settle, settle_graph)


SERVICE_MATCH_SETTLE_S = 0.5


class ServiceCallError(RuntimeError):
    pass


def call(service_name: str, service_type: str, values: str, rate: float | None,
         timeout: float | None, response_timeout: float | None) -> int:
    import rclpy

    from hiviscont_ros2.interfaces import get_service_class

    srv_class = get_service_class(service_type)
    request = fill_message(srv_class.Request(), parse_values(values, allow_empty=False))
    name = parse_interface_name(service_type, default_kind="srv")
    with cli_node(f"{NODE_NAME_PREFIX}_requester_{name.package}_{name.name}") as node:
        client = node.create_client(srv_class, service_name)
        if not client.service_is_ready():
            print("waiting for service to become available...", flush=True)
            if not client.wait_for_service(timeout_sec=timeout):
                raise ServiceCallError(f"service '{service_name}' did not become available "
                                       f"within {timeout:g} s")
            # The server was only just discovered: give its side of the match (its reply writer to
            # our reply reader) a moment, or the first response can be lost on a loaded machine.
            settle(node, SERVICE_MATCH_SETTLE_S)
        while True:
            print(f"requester: making request: {request!r}\n", flush=True)
            started = time.monotonic()
            future = client.call_async(request)
            rclpy.spin_until_future_complete(node, future, timeout_sec=response_timeout)
            if not future.done():
                client.remove_pending_request(future)
                raise ServiceCallError(f"no response from '{service_name}' within {response_timeout:g} s")
            if future.exception() is not None:
                raise ServiceCallError(f"Exception while calling service: {future.exception()!r}")
            print(f"response:\n{future.result()!r}\n", flush=True)
            if rate is None or not rclpy.ok():
                return 0
            time.sleep(max(0.0, 1.0 / rate - (time.monotonic() - started)))


def list_services(show_types: bool, count: bool, include_hidden: bool, spin_time: float) -> int:
    with cli_node() as node:
        settle_graph(node, spin_time)
        services = service_names_and_types(node, include_hidden)
    return print_names_and_types(services, show_types, count)


def service_type(service_name: str, spin_time: float) -> int:
    with cli_node() as node:
        settle_graph(node, spin_time)
        types = dict(node.get_service_names_and_types()).get(service_name)
    if not types:
        raise ServiceCallError(f"Unknown service '{service_name}'")
    print(*types, sep="\n")
    return 0


def find_services(type_name: str, count: bool, include_hidden: bool, spin_time: float) -> int:
    """`ros2 service find <type>`: the services of that type."""
    return find_by_type(service_names_and_types, type_name, "srv", count, include_hidden, spin_time)


def service_info(service_name: str, spin_time: float) -> int:
    """`ros2 service info`: the type and how many clients and servers the service has, counted over
    the nodes' own endpoint lists (rclpy 7 has no per-service endpoint query)."""
    with cli_node() as node:
        settle_graph(node, spin_time)
        types = dict(node.get_service_names_and_types()).get(service_name)
        if not types:
            raise ServiceCallError(f"Unknown service '{service_name}'")
        clients = servers = 0
        for name, namespace in node.get_node_names_and_namespaces():
            servers += any(s == service_name for s, _ in node.get_service_names_and_types_by_node(name, namespace))
            clients += any(c == service_name for c, _ in node.get_client_names_and_types_by_node(name, namespace))
    print(f"Type: {'; '.join(types)}")
    print(f"Clients count: {clients}")
    print(f"Services count: {servers}")
    return 0


def service_echo(service_name: str, type_name: str | None, *, once: bool, timeout: float | None,
                 truncate_length: int | None, no_arr: bool, no_str: bool, flow_style: bool,
                 spin_time: float) -> int:
    """`ros2 service echo`: the service's introspection events (`<name>/_service_event`), which the
    server and clients publish only when introspection is enabled on them."""
    import rclpy
    from rclpy.qos import qos_profile_system_default

    from hiviscont_ros2.convert import message_to_yaml
    from hiviscont_ros2.interfaces import get_service_class

    event_topic = service_name.rstrip("/") + "/_service_event"
    with cli_node() as node:
        started = time.monotonic()
        if type_name is None:
            deadline = started + (spin_time if timeout is None else min(spin_time, timeout))
            while True:
                types = dict(node.get_service_names_and_types()).get(service_name)
                if types or time.monotonic() >= deadline:
                    break
                settle(node, 0.1)
            if not types:
                raise ServiceCallError(f"Could not determine the type for the passed service '{service_name}'")
            type_name = types[0]
        event_class = get_service_class(type_name).Event
        received = 0

        def on_event(msg) -> None:
            nonlocal received
            if once and received:
                return
            received += 1
            print(message_to_yaml(msg, truncate_length, no_arr, no_str, flow_style), end="---\n", flush=True)

        node.create_subscription(event_class, event_topic, on_event, qos_profile_system_default)
        while rclpy.ok() and not (once and received):
            if timeout is not None and time.monotonic() - started >= timeout:
                break
            rclpy.spin_once(node, timeout_sec=0.1)
    return 0
