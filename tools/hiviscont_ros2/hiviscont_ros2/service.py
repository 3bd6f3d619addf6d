"""`ros2 service call` and `ros2 service list`."""

from __future__ import annotations

import time

from hiviscont_ros2.convert import message_from_yaml
from hiviscont_ros2.interfaces import parse_interface_name
from hiviscont_ros2.node import (NODE_NAME_PREFIX, cli_node, print_names_and_types, service_names_and_types, settle,
                                 settle_graph)


SERVICE_MATCH_SETTLE_S = 0.5


class ServiceCallError(RuntimeError):
    pass


def call(service_name: str, service_type: str, values: str, rate: float | None,
         timeout: float | None, response_timeout: float | None) -> int:
    import rclpy

    from hiviscont_ros2.interfaces import get_service_class

    srv_class = get_service_class(service_type)
    request = message_from_yaml(srv_class.Request, values)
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
