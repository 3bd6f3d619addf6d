"""Interface type names: parse `pkg/msg/Name` or `pkg/Name`, import the generated class, and
render `ros2 interface show` text from the .msg/.srv files found through the ament index.

No process side effects: importing this module neither initialises rclpy nor prints.
"""

from __future__ import annotations

import importlib
import re
from dataclasses import dataclass
from pathlib import Path

INTERFACE_KINDS = ("msg", "srv", "action")

# Field types of the .msg language that are not messages (never expanded by `interface show`).
PRIMITIVE_MSG_TYPES = frozenset({
    "bool", "byte", "char", "float32", "float64", "int8", "uint8", "int16", "uint16",
    "int32", "uint32", "int64", "uint64", "string", "wstring",
})


class InterfaceError(LookupError):
    """An interface type name that cannot be parsed, found or imported."""


@dataclass(frozen=True)
class InterfaceName:
    package: str
    kind: str  # msg, srv or action
    name: str

    def __str__(self) -> str:
        return f"{self.package}/{self.kind}/{self.name}"


_NAME_PART = re.compile(r"^[A-Za-z][A-Za-z0-9_]*$")


def parse_interface_name(text: str, default_kind: str | None) -> InterfaceName:
    """`pkg/kind/Name`, or `pkg/Name` when default_kind is given (as ros2cli accepts for messages
    and services)."""
    parts = text.strip().split("/")
    if len(parts) == 2 and default_kind is not None:
        parts = [parts[0], default_kind, parts[1]]
    if len(parts) != 3 or not all(_NAME_PART.match(p) for p in parts) or parts[1] not in INTERFACE_KINDS:
        expected = "pkg/msg/Name, pkg/srv/Name or pkg/Name" if default_kind else "pkg/msg/Name or pkg/srv/Name"
        raise InterfaceError(f"'{text}' is not a valid interface type name (expected {expected})")
    return InterfaceName(*parts)


def import_interface(name: InterfaceName):
    try:
        module = importlib.import_module(f"{name.package}.{name.kind}")
    except ImportError as exc:
        raise InterfaceError(f"unknown interface package '{name.package}' for type '{name}' ({exc})") from None
    try:
        return getattr(module, name.name)
    except AttributeError:
        raise InterfaceError(f"package '{name.package}' has no {name.kind} named '{name.name}'") from None


_KIND_WORDS = {"msg": "message", "srv": "service", "action": "action"}
_KIND_PARTS = {"msg": ("get_fields_and_field_types",), "srv": ("Request", "Response"), "action": ("Goal",)}


def _interface_class(type_name: str, kind: str):
    """The generated class of a `pkg/<kind>/Name` (or `pkg/Name`) type, checked to be of that kind."""
    name = parse_interface_name(type_name, default_kind=kind)
    cls = import_interface(name) if name.kind == kind else None
    if cls is None or not all(hasattr(cls, part) for part in _KIND_PARTS[kind]):
        raise InterfaceError(f"'{type_name}' is not a {_KIND_WORDS[kind]} type")
    return cls


def get_message_class(type_name: str):
    """The generated class of a message type given as `pkg/msg/Name` or `pkg/Name`."""
    return _interface_class(type_name, "msg")


def get_service_class(type_name: str):
    """The generated class of a service type given as `pkg/srv/Name` or `pkg/Name`."""
    return _interface_class(type_name, "srv")


def message_type_name(msg_or_class) -> str:
    """`pkg/msg/Name` of a message instance or class (from its module path)."""
    cls = msg_or_class if isinstance(msg_or_class, type) else type(msg_or_class)
    package, kind = cls.__module__.split(".")[:2]
    return f"{package}/{kind}/{cls.__name__}"


# --- interface definitions (.msg / .srv text) -------------------------------------------------

def find_definition_file(name: InterfaceName) -> Path:
    from ament_index_python.packages import PackageNotFoundError, get_package_share_directory

    try:
        share = Path(get_package_share_directory(name.package))
    except PackageNotFoundError:
        raise InterfaceError(f"Unknown package '{name.package}'") from None
    path = share / name.kind / f"{name.name}.{name.kind}"
    if not path.is_file():
        raise InterfaceError(f"Could not find the interface '{path}'")
    return path


def _strip_comment(line: str) -> str:
    # '#' inside a quoted string default value is rare in .msg files; constants and defaults
    # of our interfaces do not use it, so a plain split is enough.
    return line.split("#", 1)[0].rstrip()


def _nested_type(field_line: str, package: str) -> InterfaceName | None:
    """The message type of a field line that refers to another message, else None."""
    code = _strip_comment(field_line).strip()
    tokens = code.split(None, 1)
    if len(tokens) < 2 or re.match(r"^\w+\s*=", tokens[1]):
        return None  # blank, or a constant (`int8 FOO=1`): constants are always primitive
    type_token = tokens[0]
    base = re.sub(r"\[.*\]$", "", type_token)
    base = re.sub(r"<=\d+$", "", base)
    if base in PRIMITIVE_MSG_TYPES:
        return None
    if base == "Header":
        return InterfaceName("std_msgs", "msg", "Header")
    parts = base.split("/")
    if len(parts) == 1:
        return InterfaceName(package, "msg", parts[0])
    if len(parts) == 2:
        return InterfaceName(parts[0], "msg", parts[1])
    if len(parts) == 3:
        return InterfaceName(parts[0], parts[1], parts[2])
    return None


def _expand(lines: list[str], package: str, depth: int, keep_comments: bool, out: list[str]) -> None:
    indent = "\t" * depth
    for raw in lines:
        line = raw.rstrip("\n")
        shown = line if keep_comments else _strip_comment(line)
        if not keep_comments and not shown.strip():
            continue
        out.append(indent + shown if shown else shown)
        nested = _nested_type(line, package)
        if nested is not None:
            try:
                text = find_definition_file(nested).read_text()
            except InterfaceError:
                continue
            # --all-comments keeps the comments of every nested level, not only the first
            _expand(text.splitlines(), nested.package, depth + 1, keep_comments=keep_comments, out=out)


def show_interface(type_name: str, all_comments: bool = False, no_comments: bool = False) -> str:
    """The text `ros2 interface show` prints: the definition as written, with every nested message
    type expanded below its field, indented by a tab per level and without comments."""
    if type_name.count("/") == 1:
        # `pkg/Name`: the first of msg, srv, action that exists
        for kind in INTERFACE_KINDS:
            name = parse_interface_name(type_name, default_kind=kind)
            try:
                path = find_definition_file(name)
                break
            except InterfaceError:
                if kind == INTERFACE_KINDS[-1]:
                    raise InterfaceError(f"Could not find the interface '{type_name}' "
                                         "(no msg, srv or action of that name)") from None
    else:
        name = parse_interface_name(type_name, default_kind=None)
        path = find_definition_file(name)
    lines = path.read_text().splitlines()
    out: list[str] = []
    if no_comments:
        lines = [_strip_comment(line) for line in lines if _strip_comment(line).strip() or line.strip() == "---"]
    # Top-level text keeps its comments and blank lines; `---` separates request/response/feedback.
    for line in lines:
        if line.strip() == "---":
            out.append("---")
            continue
        out.append(line)
        nested = _nested_type(line, name.package)
        if nested is not None:
            try:
                text = find_definition_file(nested).read_text()
            except InterfaceError:
                continue
            _expand(text.splitlines(), nested.package, 1, keep_comments=all_comments, out=out)
    # ros2cli prints no trailing blank lines
    while out and not out[-1].strip():
        out.pop()
    return "\n".join(out)


def package_interfaces(package: str) -> list[str]:
    """`pkg/kind/Name` of every interface a package registers in the ament index
    (resource type rosidl_interfaces, as `ros2 interface package` reads it)."""
    from ament_index_python.resources import get_resource
    from ament_index_python.packages import PackageNotFoundError

    try:
        content, _ = get_resource("rosidl_interfaces", package)
    except (LookupError, PackageNotFoundError):
        raise InterfaceError(f"Unknown package '{package}'") from None
    names = set()
    for entry in content.splitlines():
        path = entry.split(";")[0].strip()
        kind, _, filename = path.partition("/")
        stem, dot, extension = filename.rpartition(".")
        if kind in INTERFACE_KINDS and dot and extension in ("idl", kind):
            names.add(f"{package}/{kind}/{stem}")
    return sorted(names)


def all_interfaces() -> dict[str, list[str]]:
    """kind -> sorted `pkg/kind/Name` over every package in the ament index."""
    from ament_index_python.resources import get_resources

    found: dict[str, list[str]] = {kind: [] for kind in INTERFACE_KINDS}
    for package in sorted(get_resources("rosidl_interfaces")):
        for name in package_interfaces(package):
            found[name.split("/")[1]].append(name)
    return found


def interface_packages(kinds: list[str]) -> list[str]:
    """`ros2 interface packages [-m|-s|-a]`: packages that define interfaces of the given kinds."""
    from ament_index_python.resources import get_resources

    found = []
    for package in sorted(get_resources("rosidl_interfaces")):
        if any(name.split("/")[1] in kinds for name in package_interfaces(package)):
            found.append(package)
    return found


def get_action_class(type_name: str):
    """The generated class of an action type given as `pkg/action/Name` or `pkg/Name`."""
    return _interface_class(type_name, "action")
