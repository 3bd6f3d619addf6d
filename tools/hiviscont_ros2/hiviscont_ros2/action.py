"""`ros2 action list|info|send_goal`, through rclpy's action graph queries and ActionClient."""

from __future__ import annotations

import time

from hiviscont_ros2.node import cli_node, is_hidden_name, print_names_and_types, settle_graph

# action_msgs/msg/GoalStatus constants -> the names ros2cli prints
_STATUS_NAMES = {0: "UNKNOWN", 1: "ACCEPTED", 2: "EXECUTING", 3: "CANCELING", 4: "SUCCEEDED", 5: "CANCELED",
                 6: "ABORTED"}


class ActionError(RuntimeError):
    pass


def list_actions(show_types: bool, count: bool, spin_time: float) -> int:
    from rclpy.action import get_action_names_and_types

    with cli_node() as node:
        settle_graph(node, spin_time)
        actions = [(n, t) for n, t in get_action_names_and_types(node) if not is_hidden_name(n)]
    return print_names_and_types(sorted(actions), show_types, count)


def action_info(action_name: str, show_types: bool, count: bool, spin_time: float) -> int:
    """`ros2 action info`: the nodes that serve and use the action."""
    from rclpy.action import get_action_client_names_and_types_by_node, get_action_server_names_and_types_by_node

    clients: list[tuple[str, list[str]]] = []
    servers: list[tuple[str, list[str]]] = []
    with cli_node() as node:
        settle_graph(node, spin_time)
        for name, namespace in node.get_node_names_and_namespaces():
            full = namespace.rstrip("/") + "/" + name
            for found, query in ((servers, get_action_server_names_and_types_by_node),
                                 (clients, get_action_client_names_and_types_by_node)):
                for action, types in query(node, name, namespace):
                    if action == action_name:
                        found.append((full, types))
    print(f"Action: {action_name}")
    for title, entries in (("Action clients", clients), ("Action servers", servers)):
        print(f"{title}: {len(entries)}")
        if count:
            continue
        for full, types in entries:
            print(f"    {full} [{', '.join(types)}]" if show_types else f"    {full}")
    return 0


def send_goal(action_name: str, type_name: str, values: str, feedback: bool, timeout: float | None) -> int:
    """Send one goal and print what ros2cli prints: the goal, its id, feedback (-f), the result and
    the final status. Ctrl-C cancels the goal before exiting."""
    import rclpy
    from rclpy.action import ActionClient

    from hiviscont_ros2.convert import fill_message, message_to_yaml, parse_values
    from hiviscont_ros2.interfaces import get_action_class

    action_class = get_action_class(type_name)
    goal = fill_message(action_class.Goal(), parse_values(values, allow_empty=False))
    with cli_node() as node:
        client = ActionClient(node, action_class, action_name)
        goal_handle = None
        try:
            print("Waiting for an action server to become available...", flush=True)
            if not client.wait_for_server(timeout_sec=timeout):
                raise ActionError(f"action server '{action_name}' did not become available within {timeout:g} s")
            print(f"Sending goal:\n     {message_to_yaml(goal)}", flush=True)

            def on_feedback(message) -> None:
                print(f"Feedback:\n    {message_to_yaml(message.feedback)}", flush=True)

            future = client.send_goal_async(goal, feedback_callback=on_feedback if feedback else None)
            rclpy.spin_until_future_complete(node, future)
            goal_handle = future.result()
            if goal_handle is None:
                raise ActionError(f"Exception while sending goal: {future.exception()!r}")
            if not goal_handle.accepted:
                print("Goal was rejected.")
                goal_handle = None
                return 0
            print(f"Goal accepted with ID: {bytes(goal_handle.goal_id.uuid).hex()}\n", flush=True)
            result_future = goal_handle.get_result_async()
            rclpy.spin_until_future_complete(node, result_future)
            result = result_future.result()
            goal_handle = None
            if result is None:
                raise ActionError(f"Exception while getting result: {result_future.exception()!r}")
            print(f"Result:\n    {message_to_yaml(result.result)}")
            print(f"Goal finished with status: {_STATUS_NAMES.get(result.status, result.status)}", flush=True)
            return 0
        finally:
            if goal_handle is not None and rclpy.ok():
                # interrupted while the goal runs: cancel it, as ros2cli does
                cancel = goal_handle.cancel_goal_async()
                deadline = time.monotonic() + 5.0
                while not cancel.done() and time.monotonic() < deadline:
                    rclpy.spin_once(node, timeout_sec=0.1)
            client.destroy()
