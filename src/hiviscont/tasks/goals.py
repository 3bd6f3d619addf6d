"""Goal-graph inference and object choice.

A request ("a house with a green roof") keeps the demonstration's structure: the goal graph has
the same nodes, references and relations. For every node the node classifier decides whether the
request changes it and, if so, which concepts the new object must satisfy. Unchanged nodes keep
the demonstrated object's concept. Objects are then chosen among the pick area's detections by
the joint probability of a node's concepts under the concept learner, each object used once.
"""

from __future__ import annotations

import copy
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Protocol

import numpy as np

from hiviscont.language.vocabulary import DomainFacts, words
from hiviscont.tasks.scene_graph import SceneGraph, SceneNode


@dataclass(frozen=True)
class NodePrediction:
    changed: bool
    p_changed: float
    concepts: dict[str, str | None] = field(default_factory=dict)  # concept type -> value or None


class NodeClassifierLike(Protocol):
    def predict(self, contexts: Sequence[str], request: str) -> list[NodePrediction]: ...


def node_context(node: SceneNode) -> str:
    """What the classifier reads about a node: the demonstrated object's name and the sentence."""
    name = words(node.object_type) if node.object_type else "an object"
    return f"{name}. {node.description}".strip()


def concepts_of_prediction(prediction: NodePrediction, facts: DomainFacts) -> list[str]:
    """Concept-server concepts a changed node must satisfy (shape + colour name one leaf)."""
    color = prediction.concepts.get("color")
    affordance = prediction.concepts.get("affordance")
    shape = prediction.concepts.get("shape")
    out: list[str] = []
    leaf = facts.leaf_of(color, shape) if color and shape else None
    if leaf:
        out.append(leaf)
    if color and color in facts.colors:
        out.append(color)
    if affordance and affordance in facts.affordances and not (leaf and facts.leaf_affordance(leaf) != affordance):
        out.append(affordance)
    return out


def concepts_for_shape_only(prediction: NodePrediction, node: SceneNode, facts: DomainFacts) -> list[str]:
    """A request naming only a shape ("make the pillars long tiles") keeps the node's colour."""
    shape = prediction.concepts.get("shape")
    if not shape or prediction.concepts.get("color"):
        return []
    color = facts.leaf_color.get(node.object_type)
    leaf = facts.leaf_of(color, shape) if color else None
    return [leaf] if leaf else []


def infer_goal_graph(graph: SceneGraph, request: str, classifier: NodeClassifierLike,
                     facts: DomainFacts) -> SceneGraph:
    """Goal graph: the demonstration's structure with each node's concepts for the request."""
    goal = copy.deepcopy(graph)
    goal.kind, goal.request = "goal", request
    objects = goal.objects
    predictions = classifier.predict([node_context(n) for n in objects], request) if objects else []
    for node, prediction in zip(objects, predictions):
        concepts = concepts_of_prediction(prediction, facts) if prediction.changed else []
        concepts = concepts_for_shape_only(prediction, node, facts) or concepts
        # A "change" the demonstrated object already satisfies is no change (a green roof asked of
        # a green roof): keep the demonstrated object's concept.
        satisfied = bool(node.object_type) and set(concepts) <= _concepts_of(facts, node.object_type)
        if prediction.changed and concepts and not satisfied:
            node.changed, node.concepts = True, concepts
        else:
            node.changed, node.concepts = False, [node.object_type] if node.object_type else []
    return goal


def _concepts_of(facts: DomainFacts, object_type: str) -> set[str]:
    return facts.leaf_concepts(object_type) if object_type in facts.leaves else {object_type}


# --- object choice ------------------------------------------------------------------------------
ScoreFn = Callable[[Sequence[str], Sequence[str]], np.ndarray]
"""(detection ids, concepts) -> probabilities, shape (detections, concepts)."""


@dataclass(frozen=True)
class ObjectChoice:
    detection_id: str | None
    probability: float
    message: str


def choose_object(detection_ids: Sequence[str], concepts: Sequence[str], score: ScoreFn,
                  used: set[str] | frozenset[str] = frozenset(), threshold: float = 0.3) -> ObjectChoice:
    """The unused detection with the highest joint probability of all concepts, or none."""
    if not concepts:
        return ObjectChoice(None, 0.0, "the node has no concepts to look for")
    candidates = [d for d in detection_ids if d not in used]
    if not candidates:
        return ObjectChoice(None, 0.0, "no unused object is left in the pick area")
    probabilities = np.asarray(score(candidates, list(concepts)), dtype=float).reshape(len(candidates), len(concepts))
    joint = np.prod(np.clip(probabilities, 0.0, 1.0), axis=1)
    best = int(np.argmax(joint))
    wanted = " and ".join(words(c) for c in concepts)
    if joint[best] < threshold:
        return ObjectChoice(None, float(joint[best]),
                            f"no object in the pick area looks {wanted} (best {joint[best]:.2f} < {threshold:.2f})")
    return ObjectChoice(candidates[best], float(joint[best]), f"chose {candidates[best]} as {wanted} (p={joint[best]:.2f})")


def oracle_score(detection_types: dict[str, str], facts: DomainFacts) -> ScoreFn:
    """Scores from known object types (study ground truth): 1 where the concept holds, else 0."""

    def score(ids: Sequence[str], concepts: Sequence[str]) -> np.ndarray:
        return np.array([[1.0 if c in facts.leaf_concepts(detection_types[i]) else 0.0 for c in concepts]
                         for i in ids])

    return score
