"""One demonstration step: the object that appeared since the last step becomes the next node."""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

from hiviscont.language.description import parse_concept_name
from hiviscont.language.grounding import named_leaf
from hiviscont.language.mentions import lexicon
from hiviscont.language.vocabulary import DomainFacts
from hiviscont.tasks.scene_graph import Footprint, SceneGraph, SceneNode, footprint_fits_shape
from hiviscont.workcell import DEFAULT_WORKCELL, Workcell

# A detection this close (task frame, m) to a recorded node is that node's object seen again.
SAME_OBJECT_M = 0.02


def demonstrated_leaf(sentence: str, footprint: Footprint | None, facts: DomainFacts,
                      rank: Callable[[list[str]], dict[str, float]] | None = None) -> str | None:
    """The leaf concept of a demonstrated object.

    The person's words come first: the task camera looks straight down, where a tile and a block
    of one footprint look the same, so the concept learner is not asked to overrule a named object.
    Where the sentence names no object ("Second blue column."), the leaves consistent with what it
    does say (colour, shape, role) and with the measured footprint remain, and `rank` (the concept
    learner's probabilities over those it knows) picks among them. None when nothing fits.
    """
    said = parse_concept_name(sentence, facts) or named_leaf(sentence, facts)
    if said:
        return said
    _, mentions = lexicon(facts).find(sentence)
    colors = {m.concept for m in mentions if m.kind == "color"}
    shapes = {m.concept for m in mentions if m.kind == "shape"}
    roles = {m.concept for m in mentions if m.kind == "affordance"}
    candidates = [leaf for leaf in facts.leaves
                  if (not colors or facts.leaf_color.get(leaf) in colors)
                  and (not shapes or facts.leaf_shape.get(leaf) in shapes)
                  and (not roles or facts.leaf_affordance(leaf) in roles)
                  and (footprint is None or facts.leaf_shape.get(leaf) not in facts.shape_sizes
                       or footprint_fits_shape(footprint, facts.shape_sizes[facts.leaf_shape[leaf]]))]
    if len(candidates) == 1:
        return candidates[0]
    if not candidates or rank is None:
        return None
    scores = rank(candidates)
    known = [c for c in candidates if c in scores]
    return max(known, key=scores.get) if known else None


@dataclass(frozen=True)
class TaskDetection:
    """A detection reduced to what the task side needs (base frame, metres)."""

    id: str
    position_base: tuple[float, float, float]
    footprint: Footprint
    confidence: float = 1.0

    def position_task(self, workcell: Workcell = DEFAULT_WORKCELL) -> tuple[float, float]:
        return workcell.base_to_task(self.position_base[0], self.position_base[1])


@dataclass(frozen=True)
class NewObject:
    detection: TaskDetection | None
    message: str


def find_new_detection(detections: list[TaskDetection], graph: SceneGraph,
                       workcell: Workcell = DEFAULT_WORKCELL) -> NewObject:
    """The detection not explained by any recorded node (the origin marker included)."""
    fresh = []
    for detection in detections:
        if not workcell.task_area.contains(detection.position_base[0], detection.position_base[1]):
            continue
        p = detection.position_task(workcell)
        nearest = min(math.dist(p, n.position_task) for n in graph.nodes)
        tolerance = max(SAME_OBJECT_M, 0.5 * min(detection.footprint.length or 1, detection.footprint.width or 1))
        if nearest > tolerance and not _is_origin_marker(detection, workcell):
            fresh.append((nearest, detection))
    if not fresh:
        return NewObject(None, "I do not see a new object in the task area since the last step")
    if len(fresh) > 1:
        # Several objects appeared at once: take the one closest to the structure so far.
        fresh.sort(key=lambda item: item[0])
        return NewObject(fresh[0][1], f"{len(fresh)} new objects appeared; recorded the one nearest the structure")
    return NewObject(fresh[0][1], "recorded the new object")


def _is_origin_marker(detection: TaskDetection, workcell: Workcell) -> bool:
    ox, oy = workcell.origin_marker_xy
    size = max(workcell.origin_marker_size_xy)
    near = math.hypot(detection.position_base[0] - ox, detection.position_base[1] - oy) < size
    return near and detection.footprint.height < 0.005


def record_step(graph: SceneGraph, sentence: str, detections: list[TaskDetection], facts: DomainFacts,
                object_type: str | None = None, workcell: Workcell = DEFAULT_WORKCELL) -> tuple[SceneNode | None, str]:
    """Add the new object with the sentence said about it; object type from the classifier when
    given, else from the sentence's object name."""
    found = find_new_detection(detections, graph, workcell)
    if found.detection is None:
        return None, found.message
    detection = found.detection
    kind = object_type or parse_concept_name(sentence, facts) or _like_earlier(graph, sentence, detection, facts)
    node = graph.add_object(sentence, detection.position_task(workcell), detection.footprint, object_type=kind,
                            height_base=detection.position_base[2], detection_id=detection.id, workcell=workcell)
    return node, f"node {node.index}: {found.message}, {node.relation} of node {node.reference}"


def _like_earlier(graph: SceneGraph, sentence: str, detection: TaskDetection, facts: DomainFacts) -> str:
    """"And the same red block": an earlier node of the same size whose colour the sentence does
    not contradict (the latest such node)."""
    from hiviscont.language.mentions import lexicon

    _, mentions = lexicon(facts).find(sentence)
    colors = {m.concept for m in mentions if m.kind == "color"}
    size = sorted((detection.footprint.length, detection.footprint.width))
    for node in reversed(graph.objects):
        if not node.object_type:
            continue
        other = sorted((node.footprint.length, node.footprint.width))
        same_size = all(abs(a - b) < 0.008 for a, b in zip(size, other)) and \
            abs(node.footprint.height - detection.footprint.height) < 0.006
        color = facts.leaf_color.get(node.object_type)
        if same_size and (not colors or color in colors):
            return node.object_type
    return ""
