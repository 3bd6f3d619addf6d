"""`ros2 param list|get|set`, through the node's rcl_interfaces parameter services."""

from __future__ import annotations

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
    """A ParameterValue from command-line text, typed as YAML reads it (as ros2cli does)."""
    from rcl_interfaces.msg import ParameterType, ParameterValue

    try:
        value = yaml.safe_load(text)
    except yaml.YAMLError:
        value = text
    result = ParameterValue()
    if isinstance(value, bool):
        result.type, result.bool_value = ParameterType.PARAMETER_BOOL, value
    elif isinstance(value, int):
        result.type, result.integer_value = ParameterType.PARAMETER_INTEGER, value
    elif isinstance(value, float):
        result.type, result.double_value = ParameterType.PARAMETER_DOUBLE, value
    elif isinstance(value, list) and value and all(isinstance(v, bool) for v in value):
        result.type, result.bool_array_value = ParameterType.PARAMETER_BOOL_ARRAY, value
    elif isinstance(value, list) and value and all(isinstance(v, int) and not isinstance(v, bool) for v in value):
        result.type, result.integer_array_value = ParameterType.PARAMETER_INTEGER_ARRAY, value
    elif isinstance(value, list) and value and all(isinstance(v, (int, float)) and not isinstance(v, bool)
                                                   for v in value):
        result.type, result.double_array_value = ParameterType.PARAMETER_DOUBLE_ARRAY, [float(v) for v in value]
    elif isinstance(value, list) and all(isinstance(v, str) for v in value):
        result.type, result.string_array_value = ParameterType.PARAMETER_STRING_ARRAY, value
    elif isinstance(value, str):
        result.type, result.string_value = ParameterType.PARAMETER_STRING, value
    else:
        result.type, result.string_value = ParameterType.PARAMETER_STRING, text
    return result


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
        return 0
    raise ParamError("Setting parameter failed" + (f": {result.reason}" if result.reason else ""))
