"""Argument parsing for the project's `ros2` command (same syntax as ros2cli for the verbs the
project uses); the verbs' work lives in run.py, service.py, topic.py, node.py and interfaces.py."""

from __future__ import annotations

import argparse
import signal
import sys

from hiviscont_ros2.convert import DEFAULT_TRUNCATE_LENGTH, MessageValueError
from hiviscont_ros2.interfaces import InterfaceError

# Fast DDS on one machine discovers a running node within 0.1 s, or (measured, 24 tries) only at
# its next periodic announcement, up to 2.5 s later (the period is 3 s). ros2cli hides this with
# its daemon; there is none here, so the list verbs wait long enough to see every node.
DEFAULT_SPIN_TIME = 3.0


def _positive_float(text: str) -> float:
    value = float(text)
    if value <= 0:
        raise argparse.ArgumentTypeError(f"{text} is not a positive number")
    return value


def _non_negative_int(text: str) -> int:
    value = int(text)
    if value < 0:
        raise argparse.ArgumentTypeError(f"{text} is not a non-negative integer")
    return value


def _add_find_verb(verbs, noun: str, handler) -> argparse.ArgumentParser:
    """`ros2 topic find` / `ros2 service find`: names of a given type."""
    find = verbs.add_parser("find", help=f"Output a list of available {noun}s of a given type")
    find.add_argument(f"{noun}_type")
    find.add_argument("-c", f"--count-{noun}s", action="store_true")
    find.add_argument(f"--include-hidden-{noun}s", action="store_true")
    _add_graph_options(find)
    find.set_defaults(handler=handler)
    return find


def _add_graph_options(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--spin-time", type=_positive_float, default=DEFAULT_SPIN_TIME,
                        help="seconds to wait for discovery before reading the graph (default %(default)s)")
    # accepted for compatibility with ros2cli scripts; there is no daemon here
    parser.add_argument("--no-daemon", action="store_true", help=argparse.SUPPRESS)


def _add_sim_time(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("-s", "--use-sim-time", action="store_true",
                        help="Enable ROS simulation time (the command's node reads /clock)")


def _add_values(parser: argparse.ArgumentParser, what: str) -> None:
    parser.add_argument("values", nargs="?", default=None,
                        help=f"Values to fill the {what} with in YAML (default: {{}})")
    parser.add_argument("--stdin", action="store_true", help=f"Read the {what}'s YAML values from standard input")


def _add_qos_options(parser: argparse.ArgumentParser, default_profile: str) -> None:
    from hiviscont_ros2.topic import QOS_PRESETS

    parser.add_argument("--qos-profile", choices=QOS_PRESETS, default=None,
                        help=f"Quality of service preset profile (default: {default_profile})")
    parser.add_argument("--qos-reliability", choices=["reliable", "best_effort"], default=None)
    parser.add_argument("--qos-durability", choices=["transient_local", "volatile"], default=None)
    parser.add_argument("--qos-depth", type=_non_negative_int, default=None)
    parser.add_argument("--qos-history", choices=["keep_last", "keep_all"], default=None)


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="ros2", description="ros2 is an extensible command-line tool "
                                     "for ROS 2 (the Hi-Viscont subset for wheel-based installs).")
    verbs = parser.add_subparsers(dest="verb", metavar="<command>")

    run = verbs.add_parser("run", help="Run a package specific executable")
    run.add_argument("--prefix", help="Prefix command, which should go before the executable")
    run.add_argument("package_name")
    run.add_argument("executable_name")
    run.add_argument("argv", nargs=argparse.REMAINDER, help="Pass arbitrary arguments to the executable")
    run.set_defaults(handler=_run)

    service = verbs.add_parser("service", help="Various service related sub-commands")
    service_verbs = service.add_subparsers(dest="service_verb", metavar="<subcommand>")
    call = service_verbs.add_parser("call", help="Call a service")
    call.add_argument("service_name")
    call.add_argument("service_type", help="Type of the service (e.g. std_srvs/srv/Empty)")
    _add_values(call, "request")
    call.add_argument("-r", "--rate", type=_positive_float, default=None, help="Repeat the call at N Hz")
    call.add_argument("--timeout", type=_positive_float, default=None,
                      help="seconds to wait for the service to appear (default: forever); "
                           "exit 1 when it does not")
    call.add_argument("--response-timeout", type=_positive_float, default=None,
                      help="seconds to wait for the response (default: forever); exit 1 when none comes")
    _add_sim_time(call)
    call.set_defaults(handler=_service_call)
    service_list = service_verbs.add_parser("list", help="Output a list of available services")
    service_list.add_argument("-t", "--show-types", action="store_true")
    service_list.add_argument("-c", "--count-services", action="store_true")
    service_list.add_argument("--include-hidden-services", action="store_true")
    _add_graph_options(service_list)
    service_list.set_defaults(handler=_service_list)
    service_type = service_verbs.add_parser("type", help="Output a service's type")
    service_type.add_argument("service_name")
    _add_graph_options(service_type)
    service_type.set_defaults(handler=_service_type)
    service_find = _add_find_verb(service_verbs, "service", _service_find)
    service_info = service_verbs.add_parser("info", help="Print information about a service")
    service_info.add_argument("service_name")
    _add_graph_options(service_info)
    service_info.set_defaults(handler=_service_info)
    service_echo = service_verbs.add_parser("echo", help="Echo a service's requests and responses "
                                            "(needs service introspection enabled on its server or clients)")
    service_echo.add_argument("service_name")
    service_echo.add_argument("service_type", nargs="?", default=None)
    service_echo.add_argument("--once", action="store_true")
    service_echo.add_argument("--timeout", type=_positive_float, default=None,
                              help="Stop after this many seconds (exit 0)")
    service_echo.add_argument("-f", "--full-length", action="store_true")
    service_echo.add_argument("-l", "--truncate-length", type=_non_negative_int, default=DEFAULT_TRUNCATE_LENGTH)
    service_echo.add_argument("--no-arr", action="store_true")
    service_echo.add_argument("--no-str", action="store_true")
    service_echo.add_argument("--flow-style", action="store_true")
    _add_graph_options(service_echo)
    service_echo.set_defaults(handler=_service_echo)
    service.set_defaults(handler=_missing_subcommand(service))

    topic = verbs.add_parser("topic", help="Various topic related sub-commands")
    topic_verbs = topic.add_subparsers(dest="topic_verb", metavar="<subcommand>")
    pub = topic_verbs.add_parser("pub", help="Publish a message to a topic")
    pub.add_argument("topic_name")
    pub.add_argument("message_type", help="Type of the message (e.g. std_msgs/msg/String)")
    _add_values(pub, "message")
    # ros2cli rejects -r 0 (and negative rates) as the argument's error
    pub.add_argument("-r", "--rate", type=_positive_float, default=1.0, help="Publishing rate in Hz (default 1)")
    pub.add_argument("-p", "--print", dest="print_nth", type=_non_negative_int, default=1,
                     help="Only print every N-th published message (0 prints none)")
    mode = pub.add_mutually_exclusive_group()
    mode.add_argument("-1", "--once", action="store_true", help="Publish one message and exit")
    mode.add_argument("-t", "--times", type=_non_negative_int, default=0, help="Publish N messages and exit")
    pub.add_argument("-w", "--wait-matching-subscriptions", type=_non_negative_int, default=None,
                     help="Wait for N matching subscriptions first (default 1 with --once/--times, else 0)")
    pub.add_argument("--max-wait-time-secs", type=_positive_float, default=None,
                     help="Give up (exit 1) when the subscriptions do not match within this time")
    pub.add_argument("--keep-alive", type=float, default=0.5,
                     help="Seconds to keep the publisher up after the last message (default %(default)s)")
    pub.add_argument("-n", "--node-name", default=None)
    _add_qos_options(pub, "default")
    _add_sim_time(pub)
    pub.set_defaults(handler=_topic_pub)

    echo = topic_verbs.add_parser("echo", help="Output messages from a topic")
    echo.add_argument("topic_name")
    echo.add_argument("message_type", nargs="?", default=None,
                      help="Type of the message (inferred from the graph when not given)")
    echo.add_argument("--once", action="store_true", help="Print the first message received and exit")
    echo.add_argument("--timeout", type=_positive_float, default=None,
                      help="Stop after this many seconds (exit 0, also when no message came)")
    echo.add_argument("-f", "--full-length", action="store_true", help="Output all elements of arrays")
    echo.add_argument("-l", "--truncate-length", type=_non_negative_int, default=DEFAULT_TRUNCATE_LENGTH)
    echo.add_argument("--no-arr", action="store_true", help="Don't print array fields of messages")
    echo.add_argument("--no-str", action="store_true", help="Don't print string fields of messages")
    echo.add_argument("--flow-style", action="store_true", help="Print collections in flow style")
    echo.add_argument("--field", default=None, help="Echo a selected field (e.g. header.stamp)")
    echo.add_argument("--csv", action="store_true", help="Output all recursive fields separated by commas")
    echo.add_argument("--filter", dest="filter_expr", default=None,
                      help="Python expression of m (the message) that selects the messages printed")
    echo.add_argument("-i", "--include-message-info", action="store_true", help="Show the message info too")
    echo.add_argument("--raw", action="store_true", help="Echo the serialized bytes")
    echo.add_argument("--no-lost-messages", action="store_true", help=argparse.SUPPRESS)
    echo.add_argument("--discovery-wait", type=_positive_float, default=5.0,
                      help="Seconds to wait for a publisher to infer the type/QoS (default %(default)s)")
    _add_qos_options(echo, "sensor_data")
    _add_sim_time(echo)
    echo.add_argument("--no-daemon", action="store_true", help=argparse.SUPPRESS)
    echo.set_defaults(handler=_topic_echo)

    topic_list = topic_verbs.add_parser("list", help="Output a list of available topics")
    topic_list.add_argument("-t", "--show-types", action="store_true")
    topic_list.add_argument("-c", "--count-topics", action="store_true")
    topic_list.add_argument("--include-hidden-topics", action="store_true")
    topic_list.add_argument("-v", "--verbose", action="store_true",
                            help="List the published and the subscribed topics with endpoint counts")
    _add_graph_options(topic_list)
    topic_list.set_defaults(handler=_topic_list)
    info = topic_verbs.add_parser("info", help="Print information about a topic")
    info.add_argument("topic_name")
    info.add_argument("-v", "--verbose", action="store_true", help="Print the endpoints and their QoS")
    _add_graph_options(info)
    info.set_defaults(handler=_topic_info)
    hz = topic_verbs.add_parser("hz", help="Print the average receiving rate of a topic")
    hz.add_argument("topic_name")
    hz.add_argument("message_type", nargs="?", default=None)
    hz.add_argument("-w", "--window", type=_non_negative_int, default=10000,
                    help="Window size, in # of messages, for calculating the rate")
    hz.add_argument("--timeout", type=_positive_float, default=None,
                    help="Stop after this many seconds; exit 1 when fewer than two messages came")
    hz.add_argument("--discovery-wait", type=_positive_float, default=5.0)
    _add_qos_options(hz, "sensor_data")
    _add_sim_time(hz)
    hz.set_defaults(handler=_topic_hz)
    for verb, helptext, window in (("bw", "Display bandwidth used by topic", 100),
                                   ("delay", "Display delay of topic from timestamp in header", 10000)):
        sub = topic_verbs.add_parser(verb, help=helptext)
        sub.add_argument("topic_name")
        sub.add_argument("-w", "--window", type=_non_negative_int, default=window,
                         help="Window size, in # of messages (default %(default)s)")
        sub.add_argument("--timeout", type=_positive_float, default=None, help="Stop after this many seconds")
        sub.add_argument("--discovery-wait", type=_positive_float, default=5.0)
        _add_qos_options(sub, "sensor_data")
        _add_sim_time(sub)
        sub.set_defaults(handler=_topic_bw if verb == "bw" else _topic_delay)
    topic_find = _add_find_verb(topic_verbs, "topic", _topic_find)
    topic_type = topic_verbs.add_parser("type", help="Print a topic's type")
    topic_type.add_argument("topic_name")
    _add_graph_options(topic_type)
    topic_type.set_defaults(handler=_topic_type)
    topic.set_defaults(handler=_missing_subcommand(topic))

    node = verbs.add_parser("node", help="Various node related sub-commands")
    node_verbs = node.add_subparsers(dest="node_verb", metavar="<subcommand>")
    node_list = node_verbs.add_parser("list", help="Output a list of available nodes")
    node_list.add_argument("-a", "--all", action="store_true", help="Display all nodes even hidden ones")
    node_list.add_argument("-c", "--count-nodes", action="store_true")
    _add_graph_options(node_list)
    node_list.set_defaults(handler=_node_list)
    node_info = node_verbs.add_parser("info", help="Output information about a node")
    node_info.add_argument("node_name")
    node_info.add_argument("--include-hidden", action="store_true", help="Display hidden topics, services, actions")
    _add_graph_options(node_info)
    node_info.set_defaults(handler=_node_info)
    node.set_defaults(handler=_missing_subcommand(node))

    param = verbs.add_parser("param", help="Various param related sub-commands")
    param_verbs = param.add_subparsers(dest="param_verb", metavar="<subcommand>")
    param_list = param_verbs.add_parser("list", help="Output a list of available parameters")
    param_list.add_argument("node_name")
    param_get = param_verbs.add_parser("get", help="Get parameter")
    param_get.add_argument("node_name")
    param_get.add_argument("parameter_name")
    param_get.add_argument("--hide-type", action="store_true", help="Hide the type information")
    param_set = param_verbs.add_parser("set", help="Set parameter")
    param_set.add_argument("node_name")
    param_set.add_argument("parameter_name")
    param_set.add_argument("value", help="Value of the parameter (YAML)")
    param_describe = param_verbs.add_parser("describe", help="Show descriptive information about declared parameters")
    param_describe.add_argument("node_name")
    param_describe.add_argument("parameter_names", nargs="+")
    param_dump = param_verbs.add_parser("dump", help="Show all of the parameters of a node in a YAML file format")
    param_dump.add_argument("node_name")
    param_load = param_verbs.add_parser("load", help="Load parameter file for a node")
    param_load.add_argument("node_name")
    param_load.add_argument("parameter_file")
    param_load.add_argument("--no-use-wildcard", action="store_true", help="Do not load parameters in the '/**' "
                            "namespace into the node")
    param_delete = param_verbs.add_parser("delete", help="Delete parameter")
    param_delete.add_argument("node_name")
    param_delete.add_argument("parameter_name")
    for sub, handler in ((param_list, _param_list), (param_get, _param_get), (param_set, _param_set),
                         (param_describe, _param_describe), (param_dump, _param_dump), (param_load, _param_load),
                         (param_delete, _param_delete)):
        sub.add_argument("--timeout", type=_positive_float, default=10.0,
                         help="Seconds to wait for the node's parameter services (default %(default)s)")
        sub.add_argument("--no-daemon", action="store_true", help=argparse.SUPPRESS)
        _add_sim_time(sub)
        sub.set_defaults(handler=handler)
    param.set_defaults(handler=_missing_subcommand(param))

    pkg = verbs.add_parser("pkg", help="Various package related sub-commands")
    pkg_verbs = pkg.add_subparsers(dest="pkg_verb", metavar="<subcommand>")
    prefix = pkg_verbs.add_parser("prefix", help="Output the prefix path of a package")
    prefix.add_argument("package_name")
    prefix.set_defaults(handler=_pkg_prefix)
    executables = pkg_verbs.add_parser("executables", help="Output a list of package specific executables")
    executables.add_argument("package_name", nargs="?", default=None)
    executables.add_argument("--full-path", action="store_true", help="Output the full path of executables")
    executables.set_defaults(handler=_pkg_executables)
    pkg_list = pkg_verbs.add_parser("list", help="Output a list of available packages")
    pkg_list.set_defaults(handler=_pkg_list)
    pkg_xml = pkg_verbs.add_parser("xml", help="Output the XML of the package manifest or a specific tag")
    pkg_xml.add_argument("package_name")
    pkg_xml.add_argument("-t", "--tag", default=None, help="The XML tag to output (e.g. 'version')")
    pkg_xml.set_defaults(handler=_pkg_xml)
    pkg.set_defaults(handler=_missing_subcommand(pkg))

    interface = verbs.add_parser("interface", help="Show information about ROS interfaces")
    interface_verbs = interface.add_subparsers(dest="interface_verb", metavar="<subcommand>")
    show = interface_verbs.add_parser("show", help="Output the interface definition")
    show.add_argument("type", help="e.g. hiviscont_msgs/srv/PickPlace or std_msgs/msg/String")
    comments = show.add_mutually_exclusive_group()
    comments.add_argument("--all-comments", action="store_true", help="Show comments of nested types too")
    comments.add_argument("--no-comments", action="store_true", help="Show no comments or blank lines")
    show.set_defaults(handler=_interface_show)
    interface_package = interface_verbs.add_parser("package", help="Output a list of available interface types "
                                                   "within one package")
    interface_package.add_argument("package_name")
    interface_package.set_defaults(handler=_interface_package)
    interface_list = interface_verbs.add_parser("list", help="List all interface types available")
    interface_list.add_argument("-m", "--only-msgs", action="store_true")
    interface_list.add_argument("-s", "--only-srvs", action="store_true")
    interface_list.add_argument("-a", "--only-actions", action="store_true")
    interface_list.set_defaults(handler=_interface_list)
    interface_packages = interface_verbs.add_parser("packages", help="Output a list of packages that provide "
                                                    "interfaces")
    interface_packages.add_argument("-m", "--only-msgs", action="store_true")
    interface_packages.add_argument("-s", "--only-srvs", action="store_true")
    interface_packages.add_argument("-a", "--only-actions", action="store_true")
    interface_packages.set_defaults(handler=_interface_packages)
    interface.set_defaults(handler=_missing_subcommand(interface))

    action = verbs.add_parser("action", help="Various action related sub-commands")
    action_verbs = action.add_subparsers(dest="action_verb", metavar="<subcommand>")
    action_list = action_verbs.add_parser("list", help="Output a list of action names")
    action_list.add_argument("-t", "--show-types", action="store_true")
    action_list.add_argument("-c", "--count-actions", action="store_true")
    _add_graph_options(action_list)
    action_list.set_defaults(handler=_action_list)
    action_info = action_verbs.add_parser("info", help="Print information about an action")
    action_info.add_argument("action_name")
    action_info.add_argument("-t", "--show-types", action="store_true")
    action_info.add_argument("-c", "--count", action="store_true")
    _add_graph_options(action_info)
    action_info.set_defaults(handler=_action_info)
    send_goal = action_verbs.add_parser("send_goal", help="Send an action goal")
    send_goal.add_argument("action_name")
    send_goal.add_argument("action_type", help="e.g. hiviscont_msgs/action/Build")
    send_goal.add_argument("goal", nargs="?", default="{}", help="Goal request values in YAML")
    send_goal.add_argument("-f", "--feedback", action="store_true", help="Echo feedback messages for the goal")
    send_goal.add_argument("--timeout", type=_positive_float, default=None,
                           help="seconds to wait for the action server (default: forever); exit 1 when none")
    _add_sim_time(send_goal)
    send_goal.set_defaults(handler=_action_send_goal)
    action.set_defaults(handler=_missing_subcommand(action))

    for sub in (service_list, service_type, service_find, service_info, service_echo, topic_list, info, topic_type,
                topic_find, node_list, node_info, action_list, action_info):
        _add_sim_time(sub)
    parser.set_defaults(handler=_missing_subcommand(parser))
    return parser


def _missing_subcommand(parser: argparse.ArgumentParser):
    def handler(_args) -> int:
        parser.print_help()  # as ros2cli: help on stdout, exit 0
        return 0
    return handler


def _run(args) -> int:
    from hiviscont_ros2.run import find_executable, run_executable

    path = find_executable(args.package_name, args.executable_name)
    return run_executable(path, list(args.argv), args.prefix)


def _values(args) -> str:
    """The YAML values: the positional argument, or standard input with --stdin (not both)."""
    if args.stdin:
        if args.values is not None:
            raise RuntimeError("Cannot give values both as an argument and with --stdin")
        return sys.stdin.read()
    return "{}" if args.values is None else args.values


def _param_list(args) -> int:
    from hiviscont_ros2.param import list_parameters

    return list_parameters(args.node_name, args.timeout)


def _param_get(args) -> int:
    from hiviscont_ros2.param import get_parameter

    return get_parameter(args.node_name, args.parameter_name, args.timeout, args.hide_type)


def _param_set(args) -> int:
    from hiviscont_ros2.param import set_parameter

    return set_parameter(args.node_name, args.parameter_name, args.value, args.timeout)


def _param_describe(args) -> int:
    from hiviscont_ros2.param import describe_parameters

    return describe_parameters(args.node_name, args.parameter_names, args.timeout)


def _param_dump(args) -> int:
    from hiviscont_ros2.param import dump_parameters

    return dump_parameters(args.node_name, args.timeout)


def _param_load(args) -> int:
    from hiviscont_ros2.param import load_parameters

    return load_parameters(args.node_name, args.parameter_file, not args.no_use_wildcard, args.timeout)


def _param_delete(args) -> int:
    from hiviscont_ros2.param import delete_parameter

    return delete_parameter(args.node_name, args.parameter_name, args.timeout)


def _pkg_list(_args) -> int:
    from hiviscont_ros2.run import package_names

    print(*package_names(), sep="\n")
    return 0


def _pkg_xml(args) -> int:
    from hiviscont_ros2.run import package_xml

    print(package_xml(args.package_name, args.tag))
    return 0


def _service_find(args) -> int:
    from hiviscont_ros2.service import find_services

    return find_services(args.service_type, args.count_services, args.include_hidden_services, args.spin_time)


def _service_info(args) -> int:
    from hiviscont_ros2.service import service_info

    return service_info(args.service_name, args.spin_time)


def _service_echo(args) -> int:
    from hiviscont_ros2.service import service_echo

    return service_echo(args.service_name, args.service_type, once=args.once, timeout=args.timeout,
                        truncate_length=None if args.full_length else args.truncate_length, no_arr=args.no_arr,
                        no_str=args.no_str, flow_style=args.flow_style, spin_time=args.spin_time)


def _topic_find(args) -> int:
    from hiviscont_ros2.topic import find_topics

    return find_topics(args.topic_type, args.count_topics, args.include_hidden_topics, args.spin_time)


def _topic_bw(args) -> int:
    from hiviscont_ros2.topic import topic_bw

    return topic_bw(args.topic_name, window=args.window, timeout=args.timeout, discovery_wait=args.discovery_wait,
                    qos=_qos(args))


def _topic_delay(args) -> int:
    from hiviscont_ros2.topic import topic_delay

    return topic_delay(args.topic_name, window=args.window, timeout=args.timeout,
                       discovery_wait=args.discovery_wait, qos=_qos(args))


def _node_info(args) -> int:
    from hiviscont_ros2.node import node_info

    return node_info(args.node_name, args.include_hidden, args.spin_time)


def _interface_packages(args) -> int:
    from hiviscont_ros2.interfaces import interface_packages

    kinds = [kind for kind, flag in (("msg", args.only_msgs), ("srv", args.only_srvs),
                                     ("action", args.only_actions)) if flag] or ["msg", "srv", "action"]
    names = interface_packages(kinds)
    if names:
        print(*names, sep="\n")
    return 0


def _action_list(args) -> int:
    from hiviscont_ros2.action import list_actions

    return list_actions(args.show_types, args.count_actions, args.spin_time)


def _action_info(args) -> int:
    from hiviscont_ros2.action import action_info

    return action_info(args.action_name, args.show_types, args.count, args.spin_time)


def _action_send_goal(args) -> int:
    from hiviscont_ros2.action import send_goal

    return send_goal(args.action_name, args.action_type, args.goal, args.feedback, args.timeout)


def _pkg_prefix(args) -> int:
    from hiviscont_ros2.run import package_prefix

    print(package_prefix(args.package_name))
    return 0


def _pkg_executables(args) -> int:
    from hiviscont_ros2.run import package_executables, package_prefix

    for package, executable in package_executables(args.package_name):
        if args.full_path:
            print(package_prefix(package) / "lib" / package / executable)
        else:
            print(package, executable)
    return 0


def _service_call(args) -> int:
    from hiviscont_ros2.service import call

    return call(args.service_name, args.service_type, _values(args), args.rate, args.timeout,
                args.response_timeout)


def _service_list(args) -> int:
    from hiviscont_ros2.service import list_services

    return list_services(args.show_types, args.count_services, args.include_hidden_services, args.spin_time)


def _qos(args):
    from hiviscont_ros2.topic import QosChoice

    return QosChoice(args.qos_reliability, args.qos_durability, args.qos_depth, args.qos_history, args.qos_profile)


def _topic_pub(args) -> int:
    from hiviscont_ros2.topic import publish

    return publish(args.topic_name, args.message_type, _values(args), rate=args.rate, once=args.once,
                   times=args.times, wait_matching=args.wait_matching_subscriptions,
                   max_wait=args.max_wait_time_secs, keep_alive=args.keep_alive, print_nth=args.print_nth,
                   node_name=args.node_name, qos=_qos(args))


def _topic_echo(args) -> int:
    from hiviscont_ros2.topic import echo

    return echo(args.topic_name, args.message_type, once=args.once, timeout=args.timeout,
                full_length=args.full_length, truncate_length=args.truncate_length, no_arr=args.no_arr,
                no_str=args.no_str, flow_style=args.flow_style, field=args.field,
                discovery_wait=args.discovery_wait, qos=_qos(args), csv=args.csv, filter_expr=args.filter_expr,
                message_info=args.include_message_info, raw=args.raw)


def _topic_list(args) -> int:
    from hiviscont_ros2.topic import list_topics

    return list_topics(args.show_types, args.count_topics, args.include_hidden_topics, args.spin_time, args.verbose)


def _topic_info(args) -> int:
    from hiviscont_ros2.topic import topic_info

    return topic_info(args.topic_name, args.verbose, args.spin_time)


def _topic_hz(args) -> int:
    from hiviscont_ros2.topic import topic_hz

    return topic_hz(args.topic_name, args.message_type, window=args.window, timeout=args.timeout,
                    discovery_wait=args.discovery_wait, qos=_qos(args))


def _topic_type(args) -> int:
    from hiviscont_ros2.topic import topic_type

    return topic_type(args.topic_name, args.spin_time)


def _service_type(args) -> int:
    from hiviscont_ros2.service import service_type

    return service_type(args.service_name, args.spin_time)


def _node_list(args) -> int:
    from hiviscont_ros2.node import cli_node, node_full_names, settle_graph

    with cli_node() as node:
        settle_graph(node, args.spin_time)
        names = node_full_names(node, include_hidden=args.all)
    if args.count_nodes:
        print(len(names))
    elif names:
        print(*names, sep="\n")
    return 0


def _interface_show(args) -> int:
    from hiviscont_ros2.interfaces import show_interface

    print(show_interface(args.type, all_comments=args.all_comments, no_comments=args.no_comments))
    return 0


def _interface_package(args) -> int:
    from hiviscont_ros2.interfaces import package_interfaces

    names = package_interfaces(args.package_name)
    if names:
        print(*names, sep="\n")
    return 0


def _interface_list(args) -> int:
    from hiviscont_ros2.interfaces import all_interfaces

    found = all_interfaces()
    wanted = [kind for kind, flag in (("msg", args.only_msgs), ("srv", args.only_srvs), ("action", args.only_actions))
              if flag] or ["msg", "srv", "action"]
    titles = {"msg": "Messages:", "srv": "Services:", "action": "Actions:"}
    for kind in wanted:
        print(titles[kind])
        for name in found[kind]:
            print(f"    {name}")
    return 0


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    if getattr(args, "use_sim_time", False):
        from hiviscont_ros2 import node

        node.USE_SIM_TIME = True
    try:
        return args.handler(args)
    except MessageValueError as exc:
        # a value that is not a mapping at all is not a field's error
        print(f"Failed to populate field: {exc}" if exc.path else exc.reason, file=sys.stderr)
    except InterfaceError as exc:
        print(str(exc), file=sys.stderr)
    except KeyboardInterrupt:
        return int(signal.SIGINT)
    except BrokenPipeError:
        # output piped into e.g. `head`, which stopped reading: not an error of ours
        import os

        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 0
    except RuntimeError as exc:  # RunError, ServiceCallError, TopicError: ros2cli prints the text
        print(str(exc), file=sys.stderr)
    except Exception as exc:
        # rclpy's SIGINT handler shuts the context down; spinning then raises this
        if type(exc).__name__ == "ExternalShutdownException":
            return int(signal.SIGINT)
        raise
    return 1
