"""The live view's content, without ROS: task graphs as 3-D boxes with labels, the build status and
questions as JSON, camera frames as Foxglove raw images.

The `live_view` node (hiviscont_tasks) turns its messages into the plain dicts read here and
serves what this module builds over the Foxglove WebSocket protocol (foxglove-sdk). A graph node
is a dict with `index`, `object_type`, `concepts`, `description`, `changed`, `reference`,
`relation`, `position` (x, y, z of the object's centre in the robot base frame, metres) and
`footprint` (length, width, height, yaw about the vertical; metres, radians), as in
hiviscont_msgs/SceneGraphNode. A node whose numbers cannot be drawn is left out with the reason,
so one bad message never stops the view.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

from hiviscont.workcell import DEFAULT_WORKCELL

BASE_FRAME = "base"
ORIGIN_MARKER_HEIGHT_M = 0.002
LABEL_CLEARANCE_M = 0.02
# translucent, so the goal graph can be seen through the scene graph where they overlap
SCENE_RGBA = (0.30, 0.60, 0.95, 0.6)
GOAL_RGBA = (0.35, 0.80, 0.45, 0.6)
CHANGED_RGBA = (1.00, 0.55, 0.10, 0.85)
ORIGIN_RGBA = (0.05, 0.05, 0.05, 1.0)
LABEL_RGBA = (1.0, 1.0, 1.0, 1.0)

# bytes per pixel of the ROS image encodings the Foxglove Image panel draws from a RawImage
IMAGE_ENCODINGS = {"rgb8": 3, "bgr8": 3, "rgba8": 4, "bgra8": 4, "mono8": 1, "8UC1": 1,
                   "mono16": 2, "16UC1": 2, "32FC1": 4}

BUILD_STATUS_SCHEMA = {
    "title": "hiviscont.BuildStatus",
    "type": "object",
    "properties": {
        "stamp": {"type": "number", "description": "seconds, from the message header"},
        "state": {"type": "string"},
        "node_index": {"type": "integer"},
        "node_count": {"type": "integer"},
        "concepts": {"type": "array", "items": {"type": "string"}},
        "chosen_object": {"type": "string"},
        "attempts": {"type": "integer"},
        "message": {"type": "string"},
    },
}

QUESTION_SCHEMA = {
    "title": "hiviscont.Question",
    "type": "object",
    "properties": {
        "stamp": {"type": "number"},
        "id": {"type": "integer"},
        "attempt": {"type": "integer"},
        "kind": {"type": "string"},
        "text": {"type": "string"},
        "node_index": {"type": "integer"},
        "choices": {"type": "array", "items": {"type": "string"}},
        "answers": {"type": "array", "items": {"type": "string"}},
    },
}


class InvalidInput(ValueError):
    """A message the view cannot draw; the text says why."""


@dataclass(frozen=True)
class NodeBox:
    """One graph node as drawn: a box at the object's pose and a label above it."""

    entity_id: str
    centre: tuple[float, float, float]
    size: tuple[float, float, float]
    yaw: float
    rgba: tuple[float, float, float, float]
    label: str


def _finite(values, what: str) -> tuple[float, ...]:
    try:
        numbers = tuple(float(v) for v in values)
    except (TypeError, ValueError):
        raise InvalidInput(f"{what} is not a list of numbers: {values!r}") from None
    if not all(math.isfinite(v) for v in numbers):
        raise InvalidInput(f"{what} is not finite: {numbers}")
    return numbers


def node_label(node: dict) -> str:
    index = int(node.get("index", 0))
    if index == 0:
        return "0: origin"
    label = f"{index}: {node.get('object_type') or '?'}"
    concepts = [c for c in node.get("concepts", []) if c]
    if concepts:
        label += "\n" + ", ".join(concepts)
    if node.get("changed"):
        label += "\n(changed by the request)"
    return label


def node_box(node: dict, kind: str) -> NodeBox:
    """The box of one graph node; InvalidInput when its pose or footprint cannot be drawn."""
    index = int(node.get("index", 0))
    position = node.get("position")
    footprint = node.get("footprint")
    if position is None or len(position) != 3:
        raise InvalidInput(f"node {index}: position must be x, y, z")
    if footprint is None or len(footprint) != 4:
        raise InvalidInput(f"node {index}: footprint must be length, width, height, yaw")
    x, y, z = _finite(position, f"node {index} position")
    length, width, height, yaw = _finite(footprint, f"node {index} footprint")
    entity_id = f"node {index}"
    if index == 0:
        # the origin marker carries no footprint: draw the tape square the workcell defines
        mx, my = DEFAULT_WORKCELL.origin_marker_size_xy
        return NodeBox(entity_id, (x, y, ORIGIN_MARKER_HEIGHT_M / 2), (mx, my, ORIGIN_MARKER_HEIGHT_M), 0.0,
                       ORIGIN_RGBA, node_label(node))
    if min(length, width, height) <= 0.0:
        raise InvalidInput(f"node {index}: footprint {length:.3f} x {width:.3f} x {height:.3f} m is empty")
    if node.get("changed"):
        rgba = CHANGED_RGBA
    else:
        rgba = GOAL_RGBA if kind == "goal" else SCENE_RGBA
    return NodeBox(entity_id, (x, y, z), (length, width, height), yaw, rgba, node_label(node))


def graph_boxes(graph: dict) -> tuple[list[NodeBox], list[str]]:
    """Boxes of every drawable node of a graph dict (`kind`, `nodes`), and why the others were left out."""
    boxes, skipped = [], []
    kind = graph.get("kind", "")
    for node in graph.get("nodes", []):
        try:
            boxes.append(node_box(node, kind))
        except InvalidInput as error:
            skipped.append(str(error))
    return boxes, skipped


def yaw_quaternion(yaw: float) -> tuple[float, float, float, float]:
    """(x, y, z, w) of a turn by `yaw` about +z."""
    return 0.0, 0.0, math.sin(yaw / 2), math.cos(yaw / 2)


def stamp_ns(sec: int, nanosec: int) -> int:
    """A header stamp in nanoseconds; an unset (zero) stamp becomes the wall clock now."""
    ns = int(sec) * 1_000_000_000 + int(nanosec)
    return ns if ns > 0 else time.time_ns()


def _timestamp(ns: int):
    from foxglove.messages import Timestamp

    return Timestamp(ns // 1_000_000_000, ns % 1_000_000_000)


def scene_update(boxes: list[NodeBox], frame_id: str = BASE_FRAME, ns: int | None = None):
    """A foxglove SceneUpdate that replaces everything drawn before with `boxes` (a graph that
    shrank, e.g. a restarted demonstration, leaves no stale boxes)."""
    from foxglove.messages import (Color, CubePrimitive, Pose, Quaternion, SceneEntity, SceneEntityDeletion,
                                   SceneEntityDeletionType, SceneUpdate, TextPrimitive, Vector3)

    stamp = _timestamp(ns if ns is not None else time.time_ns())
    entities = []
    for box in boxes:
        x, y, z = box.centre
        qx, qy, qz, qw = yaw_quaternion(box.yaw)
        cube = CubePrimitive(pose=Pose(position=Vector3(x=x, y=y, z=z), orientation=Quaternion(x=qx, y=qy, z=qz, w=qw)),
                             size=Vector3(x=box.size[0], y=box.size[1], z=box.size[2]), color=Color(**_rgba(box.rgba)))
        label_z = z + box.size[2] / 2 + LABEL_CLEARANCE_M
        text = TextPrimitive(pose=Pose(position=Vector3(x=x, y=y, z=label_z), orientation=Quaternion(w=1.0)),
                             billboard=True, font_size=14.0, scale_invariant=True, color=Color(**_rgba(LABEL_RGBA)),
                             text=box.label)
        entities.append(SceneEntity(timestamp=stamp, frame_id=frame_id, id=box.entity_id, cubes=[cube], texts=[text]))
    return SceneUpdate(deletions=[SceneEntityDeletion(timestamp=stamp, type=SceneEntityDeletionType.All)],
                       entities=entities)


def _rgba(rgba) -> dict:
    r, g, b, a = rgba
    return {"r": r, "g": g, "b": b, "a": a}


def image_problem(width: int, height: int, encoding: str, step: int, data_len: int) -> str | None:
    """Why a camera frame cannot be shown, or None when it can."""
    if encoding not in IMAGE_ENCODINGS:
        return f"encoding {encoding!r} is not one of {', '.join(IMAGE_ENCODINGS)}"
    if width <= 0 or height <= 0:
        return f"image is {width} x {height} pixels"
    if step < width * IMAGE_ENCODINGS[encoding]:
        return f"row step {step} is shorter than {width} pixels of {encoding}"
    if data_len != step * height:
        return f"{data_len} bytes of data for {height} rows of {step}"
    return None


def raw_image(width: int, height: int, encoding: str, step: int, data: bytes, frame_id: str, ns: int):
    """A foxglove RawImage of a camera frame; InvalidInput when the frame is inconsistent."""
    from foxglove.messages import RawImage

    problem = image_problem(width, height, encoding, step, len(data))
    if problem:
        raise InvalidInput(problem)
    return RawImage(timestamp=_timestamp(ns), frame_id=frame_id, width=width, height=height, encoding=encoding,
                    step=step, data=data)


def build_status_dict(status: dict, ns: int) -> dict:
    """The build status as the JSON the view publishes (keys as in BUILD_STATUS_SCHEMA)."""
    return {"stamp": ns / 1e9, "state": str(status.get("state", "")), "node_index": int(status.get("node_index", 0)),
            "node_count": int(status.get("node_count", 0)), "concepts": [str(c) for c in status.get("concepts", [])],
            "chosen_object": str(status.get("chosen_object", "")), "attempts": int(status.get("attempts", 0)),
            "message": str(status.get("message", ""))}


def question_dict(question: dict, ns: int) -> dict:
    """A question to the person as JSON (keys as in QUESTION_SCHEMA); candidates' detections are left out."""
    return {"stamp": ns / 1e9, "id": int(question.get("id", 0)), "attempt": int(question.get("attempt", 0)),
            "kind": str(question.get("kind", "")), "text": str(question.get("text", "")),
            "node_index": int(question.get("node_index", 0)),
            "choices": [str(c) for c in question.get("choices", [])],
            "answers": [str(a) for a in question.get("answers", [])]}


class RateLimiter:
    """Lets through at most `max_hz` events per key (0: all), so camera frames are decimated per camera."""

    def __init__(self, max_hz: float):
        self.period = 1.0 / max_hz if max_hz > 0 else 0.0
        self.last: dict[str, float] = {}

    def allow(self, key: str, now: float | None = None) -> bool:
        now = time.monotonic() if now is None else now
        last = self.last.get(key)
        if last is not None and now - last < self.period:
            return False
        self.last[key] = now
        return True
