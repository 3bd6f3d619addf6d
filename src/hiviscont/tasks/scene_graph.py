"""The task scene graph: one node per demonstrated object, placed relative to an earlier node.

Node 0 is the origin marker. Every later node keeps the sentence said with it, the object's
footprint and position, and its relation (one of eight directions in the task area's 2-D frame:
x right, y top in the task camera) to a reference node. Reconstruction places a node at
`p_ref + d * (extent_ref/2 + extent_obj/2 + spacing)` per axis (shared/study/FORMAT.md, the paper's
"half the referenced bounding box plus a margin"), with extents of the footprints after yaw.
"""

from __future__ import annotations

import json
import math
import os
import tempfile
from dataclasses import asdict, dataclass, field, replace
from pathlib import Path

from hiviscont.workcell import DEFAULT_WORKCELL, Workcell

SPACING_M = 0.025  # the one-inch gap study participants were asked to keep
RELATIONS: dict[str, tuple[int, int]] = {
    "top": (0, 1), "bottom": (0, -1), "left": (-1, 0), "right": (1, 0),
    "top right": (1, 1), "top left": (-1, 1), "bottom right": (1, -1), "bottom left": (-1, -1),
}
# References whose spacing rule fits within this much of the best are equally good. On a regular
# grid several fit exactly (top of the floor tile, right of the other pillar, top right of the
# first tile): a straight relation beats a diagonal one, then the earliest node wins (structures
# are described bottom-up: a pillar stands on its floor tile).
REFERENCE_TIE_M = 0.012


@dataclass(frozen=True)
class Footprint:
    """Table footprint in the base frame: length along the object's x, turned by yaw (rad)."""

    length: float = 0.0
    width: float = 0.0
    height: float = 0.0
    yaw: float = 0.0

    def task_extents(self, workcell: Workcell = DEFAULT_WORKCELL) -> tuple[float, float]:
        """Axis-aligned extent (x, y) in the task frame after yaw."""
        yaw = workcell.yaw_base_to_task(self.yaw)
        c, s = abs(math.cos(yaw)), abs(math.sin(yaw))
        return self.length * c + self.width * s, self.length * s + self.width * c

    def with_size_of(self, other: Footprint) -> Footprint:
        """This footprint's yaw with another object's size (a replacement object placed here)."""
        return replace(self, length=other.length, width=other.width, height=other.height)


@dataclass
class SceneNode:
    index: int
    description: str = ""
    object_type: str = ""  # concept of the demonstrated (or chosen) object
    position_task: tuple[float, float] = (0.0, 0.0)
    footprint: Footprint = field(default_factory=Footprint)
    reference: int = 0
    relation: str = ""
    height_base: float = 0.0  # z of the object's centre in the base frame
    concepts: list[str] = field(default_factory=list)  # goal graphs: concepts to satisfy
    changed: bool = False  # goal graphs: the request changes this node
    detection_id: str = ""

    def extents(self, workcell: Workcell = DEFAULT_WORKCELL) -> tuple[float, float]:
        return (0.0, 0.0) if self.index == 0 else self.footprint.task_extents(workcell)


# A measured footprint matches a shape when its long side and height are this close to the shape's
# nominal size (house shapes differ by 3 cm in length and 2 cm in height; perception errs < 1 mm).
SHAPE_SIZE_TOLERANCE_M = 0.01


def footprint_fits_shape(footprint: Footprint, size: tuple[float, float, float],
                         tolerance: float = SHAPE_SIZE_TOLERANCE_M) -> bool:
    long_side = max(footprint.length, footprint.width)
    return abs(long_side - max(size[0], size[1])) <= tolerance and abs(footprint.height - size[2]) <= tolerance


def offset(relation: str, extents_ref: tuple[float, float], extents_obj: tuple[float, float],
           spacing: float = SPACING_M) -> tuple[float, float]:
    """Displacement of an object from its reference under the spacing rule."""
    dx, dy = RELATIONS[relation]
    return (dx * (extents_ref[0] / 2 + extents_obj[0] / 2 + spacing),
            dy * (extents_ref[1] / 2 + extents_obj[1] / 2 + spacing))


def best_relation(p_ref: tuple[float, float], extents_ref: tuple[float, float],
                  p_obj: tuple[float, float], extents_obj: tuple[float, float],
                  spacing: float = SPACING_M) -> tuple[str, float]:
    """The direction whose spacing rule best explains p_obj, and how far off it is (m)."""
    best, best_error = "top", math.inf
    for relation in RELATIONS:
        ox, oy = offset(relation, extents_ref, extents_obj, spacing)
        error = math.hypot(p_ref[0] + ox - p_obj[0], p_ref[1] + oy - p_obj[1])
        if error < best_error:
            best, best_error = relation, error
    return best, best_error


@dataclass
class SceneGraph:
    nodes: list[SceneNode] = field(default_factory=list)
    kind: str = "demonstration"  # or "goal"
    request: str = ""

    @staticmethod
    def with_origin(workcell: Workcell = DEFAULT_WORKCELL) -> SceneGraph:
        return SceneGraph(nodes=[SceneNode(index=0, object_type="origin_marker")])

    @property
    def objects(self) -> list[SceneNode]:
        return self.nodes[1:]

    def choose_reference(self, position: tuple[float, float], extents: tuple[float, float],
                         spacing: float = SPACING_M) -> tuple[int, str, float]:
        """(reference index, relation, fit error) for an object at `position` among the nodes."""
        fits = []
        for node in self.nodes:
            relation, error = best_relation(node.position_task, node.extents(), position, extents, spacing)
            fits.append((error, node.index, relation))
        best_error = min(f[0] for f in fits)
        error, index, relation = min((f for f in fits if f[0] <= best_error + REFERENCE_TIE_M),
                                     key=lambda f: (" " in f[2], f[1]))
        return index, relation, error

    def add_object(self, description: str, position_task: tuple[float, float], footprint: Footprint,
                   object_type: str = "", height_base: float = 0.0, detection_id: str = "",
                   workcell: Workcell = DEFAULT_WORKCELL) -> SceneNode:
        """Record a newly demonstrated object as the next node, related to its best reference."""
        reference, relation, _ = self.choose_reference(position_task, footprint.task_extents(workcell))
        node = SceneNode(index=len(self.nodes), description=description, object_type=object_type,
                         position_task=(float(position_task[0]), float(position_task[1])),
                         footprint=footprint, reference=reference, relation=relation,
                         height_base=height_base, detection_id=detection_id)
        self.nodes.append(node)
        return node

    def reconstruct(self, footprints: dict[int, Footprint] | None = None,
                    spacing: float = SPACING_M,
                    workcell: Workcell = DEFAULT_WORKCELL) -> dict[int, tuple[float, float]]:
        """Task-frame place of every node from its reference and relation (node 0 at the origin).

        `footprints` overrides nodes' footprints (the objects actually chosen for a goal graph).
        """
        footprints = footprints or {}
        places: dict[int, tuple[float, float]] = {0: (0.0, 0.0)}
        extents: dict[int, tuple[float, float]] = {0: (0.0, 0.0)}
        for node in self.objects:
            footprint = footprints.get(node.index, node.footprint)
            extents[node.index] = footprint.task_extents(workcell)
            ref = places[node.reference]
            ox, oy = offset(node.relation, extents[node.reference], extents[node.index], spacing)
            places[node.index] = (ref[0] + ox, ref[1] + oy)
        return places

    # --- persistence ------------------------------------------------------------------------
    def to_dict(self) -> dict:
        return {"kind": self.kind, "request": self.request, "nodes": [asdict(n) for n in self.nodes]}

    @staticmethod
    def from_dict(data: dict) -> SceneGraph:
        nodes = []
        for raw in data["nodes"]:
            raw = dict(raw)
            raw["footprint"] = Footprint(**raw.get("footprint", {}))
            raw["position_task"] = tuple(raw.get("position_task", (0.0, 0.0)))
            nodes.append(SceneNode(**raw))
        return SceneGraph(nodes=nodes, kind=data.get("kind", "demonstration"), request=data.get("request", ""))

    def save_json(self, path: Path) -> None:
        write_text_atomic(Path(path), json.dumps(self.to_dict(), indent=2) + "\n")

    @staticmethod
    def load_json(path: Path) -> SceneGraph:
        return SceneGraph.from_dict(json.loads(Path(path).read_text()))


def write_text_atomic(path: Path, text: str) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    handle, tmp = tempfile.mkstemp(dir=path.parent, prefix=path.name, suffix=".tmp")
    with os.fdopen(handle, "w") as stream:
        stream.write(text)
    os.replace(tmp, path)
