"""YAML <-> ROS message conversion, the behaviour of rosidl_runtime_py's set_message_fields and
message_to_yaml (not installable from wheels), written against the generated classes'
introspection (SLOT_TYPES from rosidl_parser.definition).

Pure functions: no rclpy initialisation, no printing. Errors are `MessageValueError`, whose text
names the field path (e.g. `detections[0].box.x_offset`) and what was expected.
"""

from __future__ import annotations

import array
import base64
import binascii
import math
import sys
from collections.abc import Mapping, Sequence
from typing import Any

import numpy
import yaml
from rosidl_parser.definition import (
    AbstractNestedType,
    AbstractString,
    AbstractWString,
    Array,
    BasicType,
    BoundedSequence,
    BoundedString,
    BoundedWString,
    NamespacedType,
)

DEFAULT_TRUNCATE_LENGTH = 128

_INT_RANGES = {
    "int8": (-(2 ** 7), 2 ** 7 - 1), "uint8": (0, 2 ** 8 - 1),
    "int16": (-(2 ** 15), 2 ** 15 - 1), "uint16": (0, 2 ** 16 - 1),
    "int32": (-(2 ** 31), 2 ** 31 - 1), "uint32": (0, 2 ** 32 - 1),
    "int64": (-(2 ** 63), 2 ** 63 - 1), "uint64": (0, 2 ** 64 - 1),
    "short": (-(2 ** 15), 2 ** 15 - 1), "unsigned short": (0, 2 ** 16 - 1),
    "long": (-(2 ** 31), 2 ** 31 - 1), "unsigned long": (0, 2 ** 32 - 1),
    "long long": (-(2 ** 63), 2 ** 63 - 1), "unsigned long long": (0, 2 ** 64 - 1),
}
_FLOAT_TYPES = {"float", "double", "long double"}
_FLOAT32_MAX = 3.4028234663852886e38
_STRING_TYPES = (AbstractString, AbstractWString)
# IDL names as the .msg language writes them, for error messages.
_MSG_NAMES = {"float": "float32", "double": "float64", "long double": "float64",
              "boolean": "bool", "octet": "byte"}


class MessageValueError(ValueError):
    """A value that cannot be put into a message field."""

    def __init__(self, path: str, reason: str):
        self.path = path
        self.reason = reason
        super().__init__(f"{path}: {reason}" if path else reason)


def type_label(rosidl_type) -> str:
    """A .msg-style name of a rosidl_parser type, e.g. `uint8[]`, `float64[9]`, `string<=10`."""
    if isinstance(rosidl_type, BasicType):
        return _MSG_NAMES.get(rosidl_type.typename, rosidl_type.typename)
    if isinstance(rosidl_type, NamespacedType):
        return "/".join(rosidl_type.namespaced_name())
    if isinstance(rosidl_type, AbstractWString):
        limit = f"<={rosidl_type.maximum_size}" if isinstance(rosidl_type, BoundedWString) else ""
        return "wstring" + limit
    if isinstance(rosidl_type, AbstractString):
        limit = f"<={rosidl_type.maximum_size}" if isinstance(rosidl_type, BoundedString) else ""
        return "string" + limit
    if isinstance(rosidl_type, Array):
        return f"{type_label(rosidl_type.value_type)}[{rosidl_type.size}]"
    if isinstance(rosidl_type, BoundedSequence):
        return f"{type_label(rosidl_type.value_type)}[<={rosidl_type.maximum_size}]"
    if isinstance(rosidl_type, AbstractNestedType):
        return f"{type_label(rosidl_type.value_type)}[]"
    return str(rosidl_type)


def _describe(value: Any) -> str:
    text = repr(value)
    if len(text) > 60:
        text = text[:57] + "..."
    return f"{type(value).__name__} {text}"


def _join(path: str, name: str) -> str:
    return f"{path}.{name}" if path else name


def _message_class(namespaced: NamespacedType):
    import importlib

    *modules, name = namespaced.namespaced_name()
    return getattr(importlib.import_module(".".join(modules)), name)


# --- YAML text -> values ----------------------------------------------------------------------

NOT_A_DICTIONARY = "The passed value needs to be a dictionary in YAML format"


def parse_values(text: str | None, allow_empty: bool = True) -> dict:
    """The YAML mapping given on a command line (`'{data: hello}'`); empty text is `{}` unless
    allow_empty is False (`ros2 topic pub /t T ''` is an error in ros2cli: '' is no mapping)."""
    if text is None or not text.strip():
        if allow_empty:
            return {}
        raise MessageValueError("", NOT_A_DICTIONARY)
    try:
        values = yaml.safe_load(text)
    except yaml.YAMLError as exc:
        detail = " ".join(str(exc).split())
        raise MessageValueError("", f"malformed YAML: {detail}") from None
    if values is None:
        if allow_empty:
            return {}
        raise MessageValueError("", NOT_A_DICTIONARY)
    if not isinstance(values, dict):
        raise MessageValueError("", f"{NOT_A_DICTIONARY} (got {_describe(values)})")
    return values


# --- values -> message ------------------------------------------------------------------------

def _to_int(value: Any, typename: str, path: str) -> int:
    if isinstance(value, bool):
        raise MessageValueError(path, f"expected an integer ({_MSG_NAMES.get(typename, typename)}), got bool {value}")
    if isinstance(value, (int, numpy.integer)):
        result = int(value)
    elif isinstance(value, (float, numpy.floating)) and float(value).is_integer():
        result = int(value)
    elif isinstance(value, str):
        try:
            result = int(value.strip(), 0)
        except ValueError:
            raise MessageValueError(path, f"expected an integer ({_MSG_NAMES.get(typename, typename)}), "
                                          f"got {_describe(value)}") from None
    else:
        raise MessageValueError(path, f"expected an integer ({_MSG_NAMES.get(typename, typename)}), "
                                      f"got {_describe(value)}")
    low, high = _INT_RANGES[typename]
    if not low <= result <= high:
        raise MessageValueError(path, f"{result} is out of range for {_MSG_NAMES.get(typename, typename)} "
                                      f"[{low}, {high}]")
    return result


def _to_float(value: Any, typename: str, path: str) -> float:
    label = _MSG_NAMES.get(typename, typename)
    if isinstance(value, bool):
        raise MessageValueError(path, f"expected a number ({label}), got bool {value}")
    if isinstance(value, (int, float, numpy.integer, numpy.floating)):
        result = float(value)
    elif isinstance(value, str):
        # YAML 1.1 reads `1e-3` (no dot) as a string; accept any text Python reads as a float.
        try:
            result = float(value.strip())
        except ValueError:
            raise MessageValueError(path, f"expected a number ({label}), got {_describe(value)}") from None
    else:
        raise MessageValueError(path, f"expected a number ({label}), got {_describe(value)}")
    if typename == "float" and math.isfinite(result) and abs(result) > _FLOAT32_MAX:
        raise MessageValueError(path, f"{result} is out of range for float32")
    return result


def _to_bool(value: Any, path: str) -> bool:
    # YAML already reads true/false/yes/no; also accept the integers 0 and 1.
    if isinstance(value, (bool, numpy.bool_)):
        return bool(value)
    if isinstance(value, (int, numpy.integer)) and int(value) in (0, 1):
        return bool(value)
    if isinstance(value, str) and value.strip().lower() in ("true", "false"):
        return value.strip().lower() == "true"
    raise MessageValueError(path, f"expected a bool (true or false), got {_describe(value)}")


def _to_octet(value: Any, path: str) -> bytes:
    if isinstance(value, (bytes, bytearray)) and len(value) == 1:
        return bytes(value)
    if isinstance(value, str) and len(value) == 1 and ord(value) < 256:
        return bytes([ord(value)])
    if isinstance(value, (int, numpy.integer)) and not isinstance(value, bool) and 0 <= int(value) < 256:
        return bytes([int(value)])
    raise MessageValueError(path, f"expected a byte (an integer 0..255 or one character), got {_describe(value)}")


def _to_char(value: Any, path: str) -> str:
    if isinstance(value, str) and len(value) == 1:
        return value
    if isinstance(value, (int, numpy.integer)) and not isinstance(value, bool) and 0 <= int(value) < 256:
        return chr(int(value))
    raise MessageValueError(path, f"expected a single character, got {_describe(value)}")


def _to_string(value: Any, rosidl_type, path: str) -> str:
    if isinstance(value, str):
        result = value
    elif isinstance(value, (int, float)) and not isinstance(value, bool):
        # `{data: 5}` means the text "5", as ros2cli's str() coercion does.
        result = str(value)
    else:
        hint = " (quote it to pass it as text)" if isinstance(value, bool) or value is None else ""
        raise MessageValueError(path, f"expected a string, got {_describe(value)}{hint}")
    if isinstance(rosidl_type, (BoundedString, BoundedWString)) and len(result) > rosidl_type.maximum_size:
        raise MessageValueError(path, f"string of length {len(result)} exceeds the bound "
                                      f"{type_label(rosidl_type)}")
    return result


def _to_basic(value: Any, basic: BasicType, path: str):
    name = basic.typename
    if name in _INT_RANGES:
        return _to_int(value, name, path)
    if name in _FLOAT_TYPES:
        return _to_float(value, name, path)
    if name == "boolean":
        return _to_bool(value, path)
    if name == "octet":
        return _to_octet(value, path)
    if name in ("char", "wchar"):
        return _to_char(value, path)
    raise MessageValueError(path, f"unsupported field type {name}")


def _to_scalar(value: Any, rosidl_type, path: str, stamp: Any):
    """One value of a non-sequence type (basic, string or nested message)."""
    if isinstance(rosidl_type, BasicType):
        return _to_basic(value, rosidl_type, path)
    if isinstance(rosidl_type, _STRING_TYPES):
        return _to_string(value, rosidl_type, path)
    if isinstance(rosidl_type, NamespacedType):
        cls = _message_class(rosidl_type)
        if stamp is not None and isinstance(value, str):
            full = "/".join(rosidl_type.namespaced_name())
            if full == "std_msgs/msg/Header" and value == "auto":
                return cls(stamp=stamp)
            if full == "builtin_interfaces/msg/Time" and value == "now":
                return stamp
        if isinstance(value, cls):
            return value
        if value is None:
            return cls()
        if not isinstance(value, Mapping):
            raise MessageValueError(path, f"expected a mapping for a {type_label(rosidl_type)} message, "
                                          f"got {_describe(value)}")
        return fill_message(cls(), value, stamp=stamp, path=path)
    raise MessageValueError(path, f"unsupported field type {type_label(rosidl_type)}")


def _bytes_from(value: Any, path: str) -> bytes | None:
    """uint8/byte sequences also take raw bytes (YAML !!binary) or base64 text."""
    if isinstance(value, (bytes, bytearray, memoryview)):
        return bytes(value)
    if isinstance(value, str):
        try:
            return base64.b64decode(value, validate=True)
        except (binascii.Error, ValueError):
            raise MessageValueError(path, "expected a list of integers 0..255, bytes or base64 text, "
                                          f"got {_describe(value)} (not valid base64)") from None
    return None


def _to_sequence(value: Any, rosidl_type: AbstractNestedType, default: Any, path: str, stamp: Any):
    element = rosidl_type.value_type
    is_bytes = isinstance(element, BasicType) and element.typename in ("uint8", "octet")
    raw = _bytes_from(value, path) if is_bytes else None
    if raw is None:
        if isinstance(value, (numpy.ndarray, array.array)):
            value = value.tolist()
        if isinstance(value, (str, bytes, Mapping)) or not isinstance(value, Sequence):
            raise MessageValueError(path, f"expected a list for {type_label(rosidl_type)}, got {_describe(value)}")
        length = len(value)
    else:
        length = len(raw)
    if isinstance(rosidl_type, Array) and length != rosidl_type.size:
        raise MessageValueError(path, f"expected exactly {rosidl_type.size} items for "
                                      f"{type_label(rosidl_type)}, got {length}")
    if isinstance(rosidl_type, BoundedSequence) and length > rosidl_type.maximum_size:
        raise MessageValueError(path, f"{length} items exceed the bound of {type_label(rosidl_type)}")

    if raw is not None:
        if element.typename == "octet":
            return [raw[i:i + 1] for i in range(len(raw))]
        if isinstance(default, numpy.ndarray):
            return numpy.frombuffer(raw, dtype=numpy.uint8).copy()
        return array.array("B", raw)

    items = [_to_scalar(v, element, f"{path}[{i}]", stamp) for i, v in enumerate(value)]
    # Keep the container type the generated class uses: numpy for fixed-size numeric arrays,
    # array.array for numeric sequences, lists otherwise.
    if isinstance(default, numpy.ndarray):
        return numpy.array(items, dtype=default.dtype)
    if isinstance(default, array.array):
        return array.array(default.typecode, items)
    return items


def fill_message(msg: Any, values: Mapping, *, stamp: Any = None, path: str = "") -> Any:
    """Set the fields of `msg` from a mapping (rosidl_runtime_py.set_message_fields semantics).

    stamp: a builtin_interfaces/Time; when given, a Header field may be `auto` and a Time field
    `now` (as `ros2 topic pub` allows). Returns msg. Raises MessageValueError.
    """
    if not isinstance(values, Mapping):
        raise MessageValueError(path, f"expected a mapping of field names to values, got {_describe(values)}")
    fields = msg.get_fields_and_field_types()
    slot_types = dict(zip(fields, msg.SLOT_TYPES))
    for key, value in values.items():
        if not isinstance(key, str) or key not in fields:
            valid = ", ".join(fields) or "none"
            raise MessageValueError(_join(path, str(key)),
                                    f"{type(msg).__name__} has no field '{key}' (fields: {valid})")
        field_path = _join(path, key)
        rosidl_type = slot_types[key]
        if isinstance(rosidl_type, AbstractNestedType):
            converted = _to_sequence(value, rosidl_type, getattr(msg, key), field_path, stamp)
        else:
            converted = _to_scalar(value, rosidl_type, field_path, stamp)
        try:
            setattr(msg, key, converted)
        except (AssertionError, TypeError, ValueError) as exc:
            # the generated setter's own check (ROS_PYTHON_CHECK_FIELDS) as a last line
            raise MessageValueError(field_path, f"rejected by {type(msg).__name__}: {exc}") from None
    return msg


def message_from_yaml(msg_class: type, text: str | None, *, stamp: Any = None) -> Any:
    """A new message of msg_class filled from YAML text."""
    return fill_message(msg_class(), parse_values(text), stamp=stamp)


# --- message -> YAML --------------------------------------------------------------------------

def _idl_name(rosidl_type) -> str:
    """The element name rosidl_runtime_py puts in --no-arr labels: IDL names (`double`, `octet`),
    `string` for any string, `pkg/msg/Name` for messages."""
    if isinstance(rosidl_type, BasicType):
        return rosidl_type.typename
    if isinstance(rosidl_type, AbstractWString):
        return "wstring"
    if isinstance(rosidl_type, AbstractString):
        return "string"
    if isinstance(rosidl_type, NamespacedType):
        return "/".join(rosidl_type.namespaced_name())
    return "unknown"


def _abbreviate(value: Any, rosidl_type: AbstractNestedType) -> str:
    element = _idl_name(rosidl_type.value_type)
    if isinstance(rosidl_type, Array):
        return f"<array type: {element}[{rosidl_type.size}]>"
    if isinstance(rosidl_type, BoundedSequence):
        return f"<sequence type: {element}[{rosidl_type.maximum_size}], length: {len(value)}>"
    return f"<sequence type: {element}, length: {len(value)}>"


def _string_field(value: str, truncate_length: int | None, no_str: bool) -> str:
    """A string field as echo prints it: its length only (--no-str), or cut at truncate_length."""
    if no_str:
        return f"<string length: <{len(value)}>>"
    if truncate_length is not None and len(value) > truncate_length:
        return value[:truncate_length] + "..."
    return value


def _plain(value: Any, rosidl_type, truncate_length: int | None, no_arr: bool, no_str: bool) -> Any:
    if isinstance(value, bytes):
        text = "".join(chr(c) for c in value)
        if truncate_length is not None and len(text) > truncate_length:
            text = text[:truncate_length] + "..."
        return text
    if isinstance(value, str):
        return _string_field(value, truncate_length, no_str)
    if isinstance(value, (array.array, list, tuple, numpy.ndarray)):
        if no_arr and isinstance(rosidl_type, AbstractNestedType):
            return _abbreviate(value, rosidl_type)
        element_type = rosidl_type.value_type if isinstance(rosidl_type, AbstractNestedType) else None
        cut = truncate_length is not None and len(value) > truncate_length
        shown = value[:truncate_length] if cut else value
        if isinstance(shown, numpy.ndarray):
            items = shown.tolist()
        elif isinstance(shown, array.array):
            items = shown.tolist()
        else:
            items = [_plain(v, element_type, truncate_length, no_arr, no_str) for v in shown]
        return items + ["..."] if cut else items
    if isinstance(value, numpy.generic):
        return value.item()
    if isinstance(value, (bool, int, float)):
        return value
    if hasattr(value, "get_fields_and_field_types"):
        return message_to_ordered(value, truncate_length, no_arr, no_str)
    return value


class MessageFields(dict):
    """A message's fields in definition order; dumped as a block mapping even with --flow-style
    (rosidl_runtime_py's mapping representer sets no flow style, so only lists follow the flag)."""


def message_to_ordered(msg: Any, truncate_length: int | None = None, no_arr: bool = False,
                       no_str: bool = False) -> dict:
    """A dict of the message's fields in definition order, with plain Python values."""
    result = MessageFields()
    for name, rosidl_type in zip(msg.get_fields_and_field_types(), msg.SLOT_TYPES):
        result[name] = _plain(getattr(msg, name), rosidl_type, truncate_length, no_arr, no_str)
    return result


def value_to_plain(value: Any, truncate_length: int | None = None) -> Any:
    """Any field value (message, sequence, primitive) as plain Python data."""
    return _plain(value, None, truncate_length, False, False)


class _EchoDumper(yaml.SafeDumper):
    pass


def _represent_fields(dumper, data):
    # a mapping node with no flow style of its own: block at top level, flow inside a flow list
    items = [(dumper.represent_data(k), dumper.represent_data(v)) for k, v in data.items()]
    return yaml.nodes.MappingNode("tag:yaml.org,2002:map", items)


_EchoDumper.add_representer(MessageFields, _represent_fields)


def dump_yaml(data: Any, flow_style: bool = False) -> str:
    return yaml.dump(data, Dumper=_EchoDumper, allow_unicode=True, width=sys.maxsize,
                     default_flow_style=flow_style, sort_keys=False)


def message_to_yaml(msg: Any, truncate_length: int | None = None, no_arr: bool = False,
                    no_str: bool = False, flow_style: bool = False) -> str:
    """The YAML `ros2 topic echo` prints for one message (without the `---` line)."""
    return dump_yaml(message_to_ordered(msg, truncate_length, no_arr, no_str), flow_style)


def message_to_csv(msg: Any, truncate_length: int | None = None, no_arr: bool = False,
                   no_str: bool = False) -> str:
    """One line of comma-separated values, every field recursively in definition order
    (`ros2 topic echo --csv`, rosidl_runtime_py's message_to_csv rules)."""
    def text(value: Any, rosidl_type=None) -> str:
        if isinstance(value, (list, tuple, array.array, numpy.ndarray)):
            if no_arr and rosidl_type is not None:
                return _abbreviate(value, rosidl_type)
            parts = []
            for i, item in enumerate(value):
                if truncate_length is not None and i >= truncate_length:
                    parts.append("...")
                    break
                parts.append(text(item))
            return ",".join(parts)
        if isinstance(value, str):
            return _string_field(value, truncate_length, no_str)
        if isinstance(value, bytes):
            if truncate_length is not None and len(value) > truncate_length:
                value = value[:truncate_length] + b"..."
            return str(value)
        if isinstance(value, (bool, int, float, numpy.number, numpy.bool_)):
            return str(value)
        return message_to_csv(value, truncate_length, no_arr, no_str)

    return ",".join(text(getattr(msg, name), rosidl_type)
                    for name, rosidl_type in zip(msg.get_fields_and_field_types(), msg.SLOT_TYPES))


__all__ = [
    "DEFAULT_TRUNCATE_LENGTH", "MessageValueError", "dump_yaml", "fill_message", "message_from_yaml",
    "message_to_csv", "message_to_ordered", "message_to_yaml", "parse_values", "type_label", "value_to_plain",
]

