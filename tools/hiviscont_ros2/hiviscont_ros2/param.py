"""`ros2 param list|get|set`, through the node's rcl_interfaces parameter services."""

from __future__ import annotations

import sys

import yaml

from hiviscont_ros2.node import cli_node


class ParamError(RuntimeError):
    pass


# ParameterType constant -> (attribute of ParameterValue, ros2cli's label)
_VALUE_FIELDS = {
    1: ("bool_value", "Boolean value is:"),
    2: ("integer_value", "Integer value is:"),
    3: ("double_value", "Double value is:"),
    4: ("string_value", "String value is:"),
    5: ("byte_array_value", "Byte values are:"),
    6: ("bool_array_value", "Boolean values are:"),
    7: ("integer_array_value", "Integer values are:"),
    8: ("double_array_value", "Double values are:"),
    9: ("string_array_value", "String values are:"),
}


def parameter_value_from_text(text: str):
    """A ParameterValue from command-line text, typed as jazzy's `ros2 param set` types it
    (rclpy.parameter.get_parameter_value: YAML's type; a mixed list or a mapping stays text)."""
    from rcl_interfaces.msg import ParameterType, ParameterValue
    from rclpy.parameter import get_parameter_value

    as_text = ParameterValue(type=ParameterType.PARAMETER_STRING, string_value=text)
    try:
        loaded = yaml.safe_load(text)
    except yaml.YAMLError:
        # rclpy catches only ParserError; other malformed YAML (`a: b: c`) is text too
        return as_text
    if isinstance(loaded, (dict, bytes)) or hasattr(loaded, "isoformat"):
        # rclpy would put the mapping (or date) itself into string_value and fail: keep the text
        return as_text
    return get_parameter_value(text)


def _call(node, srv_type, service: str, request, timeout: float):
    import rclpy

    client = node.create_client(srv_type, service)
    if not client.wait_for_service(timeout_sec=timeout):
        raise ParamError("Node not found")
    future = client.call_async(request)
    rclpy.spin_until_future_complete(node, future, timeout_sec=timeout)
    if not future.done() or future.result() is None:
        raise ParamError(f"no response from {service} within {timeout:g} s")
    return future.result()


def _node_name(name: str) -> str:
    return name if name.startswith("/") else "/" + name


def list_parameters(node_name: str, timeout: float) -> int:
    from rcl_interfaces.srv import ListParameters

    with cli_node() as node:
        response = _call(node, ListParameters, f"{_node_name(node_name)}/list_parameters",
                         ListParameters.Request(), timeout)
    for name in sorted(response.result.names):
        print(f"  {name}")
    return 0


def get_parameter(node_name: str, name: str, timeout: float, hide_type: bool = False) -> int:
    from rcl_interfaces.srv import GetParameters

    with cli_node() as node:
        response = _call(node, GetParameters, f"{_node_name(node_name)}/get_parameters",
                         GetParameters.Request(names=[name]), timeout)
    if not response.values or response.values[0].type == 0:
        raise ParamError("Parameter not set.")
    value = response.values[0]
    field, label = _VALUE_FIELDS[value.type]
    shown = getattr(value, field)
    if not isinstance(shown, (bool, int, float, str)):
        shown = list(shown)
    print(shown if hide_type else f"{label} {shown}")
    return 0


def set_parameter(node_name: str, name: str, text: str, timeout: float) -> int:
    from rcl_interfaces.msg import Parameter
    from rcl_interfaces.srv import SetParameters

    request = SetParameters.Request(parameters=[Parameter(name=name, value=parameter_value_from_text(text))])
    with cli_node() as node:
        response = _call(node, SetParameters, f"{_node_name(node_name)}/set_parameters", request, timeout)
    result = response.results[0]
    if result.successful:
        print("Set parameter successful" + (f": {result.reason}" if result.reason else ""))
    else:
        # ros2cli prints the failure on stderr and still exits 0
        print("Setting parameter failed" + (f": {result.reason}" if result.reason else ""), file=sys.stderr)
    return 0


# ParameterType constant -> the name `ros2 param describe` prints
_TYPE_NAMES = {0: "not set", 1: "boolean", 2: "integer", 3: "double", 4: "string", 5: "byte array",
               6: "boolean array", 7: "integer array", 8: "double array", 9: "string array"}


def _plain_value(value):
    from rclpy.parameter import parameter_value_to_python

    result = parameter_value_to_python(value)
    return list(result) if isinstance(result, (list, tuple)) or hasattr(result, "tolist") else result


def describe_parameters(node_name: str, names: list[str], timeout: float) -> int:
    from rcl_interfaces.srv import DescribeParameters

    with cli_node() as node:
        response = _call(node, DescribeParameters, f"{_node_name(node_name)}/describe_parameters",
                         DescribeParameters.Request(names=names), timeout)
    for descriptor in response.descriptors:
        if descriptor.type == 0:
            # an undeclared name comes back as a blank descriptor
            print(f"Parameter not set: {descriptor.name}", file=sys.stderr)
            continue
        print(f"Parameter name: {descriptor.name}")
        print(f"  Type: {_TYPE_NAMES.get(descriptor.type, 'unknown')}")
        if descriptor.description:
            print(f"  Description: {descriptor.description}")
        lines = []
        if descriptor.read_only:
            lines.append("    Read only: true")
        if descriptor.dynamic_typing:
            lines.append("    Dynamic typing: true")
        if descriptor.additional_constraints:
            lines.append(f"    Additional constraints: {descriptor.additional_constraints}")
        for ranges in (descriptor.floating_point_range, descriptor.integer_range):
            for r in ranges:
                lines += [f"    Min value: {r.from_value}", f"    Max value: {r.to_value}"]
                if r.step:
                    lines.append(f"    Step: {r.step}")
        if lines:
            print("  Constraints:")
            print(*lines, sep="\n")
    return 0


def _all_values(node, node_name: str, timeout: float) -> dict:
    from rcl_interfaces.srv import GetParameters, ListParameters

    names = sorted(_call(node, ListParameters, f"{node_name}/list_parameters", ListParameters.Request(),
                         timeout).result.names)
    values = _call(node, GetParameters, f"{node_name}/get_parameters", GetParameters.Request(names=names),
                   timeout).values
    return dict(zip(names, values))


def dump_parameters(node_name: str, timeout: float) -> int:
    """`ros2 param dump <node>`: every parameter as a parameter file (`/node: ros__parameters:`),
    dotted names nested, keys sorted, on stdout."""
    full = _node_name(node_name)
    with cli_node() as node:
        values = _all_values(node, full, timeout)
    tree: dict = {}
    for name, value in values.items():
        *groups, leaf = name.split(".")
        branch = tree
        for group in groups:
            branch = branch.setdefault(group, {})
        branch[leaf] = _plain_value(value)
    print(yaml.safe_dump({full: {"ros__parameters": tree}}, default_flow_style=False), end="")
    return 0


def _flatten(tree: dict, prefix: str = "") -> dict:
    flat = {}
    for key, value in tree.items():
        name = f"{prefix}{key}"
        if isinstance(value, dict):
            flat.update(_flatten(value, name + "."))
        else:
            flat[name] = value
    return flat


def load_parameters(node_name: str, path: str, use_wildcard: bool, timeout: float) -> int:
    """`ros2 param load <node> <file>`: set the file's parameters for the node (and those under
    `/**` unless --no-use-wildcard), one line per parameter."""
    from rcl_interfaces.msg import Parameter
    from rcl_interfaces.srv import SetParameters

    full = _node_name(node_name)
    try:
        with open(path) as stream:
            document = yaml.safe_load(stream)
    except OSError as exc:
        raise ParamError(f"Cannot read parameter file '{path}': {exc.strerror}") from None
    except yaml.YAMLError as exc:
        raise ParamError(f"Malformed parameter file '{path}': {' '.join(str(exc).split())}") from None
    if not isinstance(document, dict):
        raise ParamError(f"Parameter file '{path}' is not a mapping of node names")
    keys = (["/**"] if use_wildcard else []) + [full, full.lstrip("/")]
    found = [k for k in keys if k in document]
    if not found:
        raise ParamError(f"Param file does not contain parameters for {full}, only for nodes: "
                         f"{', '.join(str(k) for k in document)}")
    flat: dict = {}
    for key in found:
        section = document[key]
        if not isinstance(section, dict) or not isinstance(section.get("ros__parameters"), dict):
            raise ParamError(f"Missing 'ros__parameters' mapping under '{key}' in '{path}'")
        flat.update(_flatten(section["ros__parameters"]))
    parameters = [Parameter(name=name, value=parameter_value_from_text(yaml.safe_dump(value)))
                  for name, value in flat.items()]
    with cli_node() as node:
        response = _call(node, SetParameters, f"{full}/set_parameters",
                         SetParameters.Request(parameters=parameters), timeout)
    for parameter, result in zip(parameters, response.results):
        reason = f": {result.reason}" if result.reason else ""
        if result.successful:
            print(f"Set parameter {parameter.name} successful{reason}")
        else:
            print(f"Set parameter {parameter.name} failed{reason}", file=sys.stderr)
    return 0


def delete_parameter(node_name: str, name: str, timeout: float) -> int:
    """`ros2 param delete`: set the parameter to NOT_SET (undeclare it); failure is reported on
    stderr with exit 0, as `param set`."""
    from rcl_interfaces.msg import Parameter, ParameterValue
    from rcl_interfaces.srv import SetParameters

    request = SetParameters.Request(parameters=[Parameter(name=name, value=ParameterValue(type=0))])
    with cli_node() as node:
        result = _call(node, SetParameters, f"{_node_name(node_name)}/set_parameters", request, timeout).results[0]
    reason = f": {result.reason}" if result.reason else ""
    if result.successful:
        print(f"Deleted parameter successfully{reason}")
    else:
        print(f"Deleting parameter failed{reason}", file=sys.stderr)
    return 0
