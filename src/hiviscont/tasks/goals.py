"""Goal-graph inference and object choice.

A request ("a house with a green roof") keeps the demonstration's structure: the goal graph has
the same nodes, references and relations. For every node the node classifier decides whether the
request changes it and, if so, which concepts the new object must satisfy. Unchanged nodes keep
the demonstrated object's concept. Objects are then chosen among the pick area's detections by
the joint probability of a node's concepts under the concept learner, each object used once.
"""

from __future__ import annotations

import copy
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Protocol

import numpy as np

from hiviscont.language.node_context import NodePlace, compose, places_from_positions, structure_summary
from hiviscont.language.vocabulary import DomainFacts, words
from hiviscont.tasks.scene_graph import Footprint, SceneGraph, SceneNode, footprint_fits_shape


@dataclass(frozen=True)
class NodePrediction:
    changed: bool
    p_changed: float
    concepts: dict[str, str | None] = field(default_factory=dict)  # concept type -> value or None


class NodeClassifierLike(Protocol):
    def predict(self, contexts: Sequence[str], request: str) -> list[NodePrediction]: ...


def node_context(node: SceneNode, place: NodePlace | None = None, summary: str = "") -> str:
    """What the classifier reads about a node: the demonstrated object's name, the sentence and,
    given, its place in the structure and the structure's colours (language/node_context.py)."""
    name = words(node.object_type) if node.object_type else "an object"
    return compose(name, node.description, place, summary)


def node_contexts(nodes: Sequence[SceneNode], facts: DomainFacts) -> list[str]:
    """Every node's context, places and colours read from the demonstrated layout."""
    places = places_from_positions([tuple(n.position_task) for n in nodes], [n.extents() for n in nodes])
    summary = structure_summary([n.object_type for n in nodes], facts)
    return [node_context(n, place, summary) for n, place in zip(nodes, places)]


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


def known_substitutes(leaf: str, known: Sequence[str], facts: DomainFacts) -> list[str]:
    """The known concepts a leaf the memory does not hold satisfies (orange_square_tile: orange,
    flooring), so a node demonstrated with it can still be built; [] when the leaf is known."""
    if leaf in known or leaf not in facts.leaves:
        return []
    return sorted(c for c in facts.leaf_concepts(leaf) if c != leaf and c in set(known))


def unknown_leaf_message(node_index: int, leaf: str, known: Sequence[str], facts: DomainFacts) -> str:
    """What the robot says when a demonstrated object is one it was never taught ("" if it was)."""
    substitutes = known_substitutes(leaf, known, facts)
    if leaf in known or leaf not in facts.leaves:
        return ""
    if not substitutes:
        return (f"I do not know {leaf} and none of its concepts: teach it (/concepts/teach) before asking me "
                f"to build node {node_index}")
    return (f"I do not know {leaf} yet: I will build node {node_index} from what I know of it, "
            f"{' and '.join(substitutes)}; teach {leaf} (/concepts/teach) to have it by name")


ChangeConfirmer = Callable[[SceneNode, NodePrediction, list[str]], "bool | None"]
"""(node, prediction, the concepts a change would ask for) -> changed, or None to keep the classifier's word."""


def infer_goal_graph(graph: SceneGraph, request: str, classifier: NodeClassifierLike,
                     facts: DomainFacts, known: Sequence[str] | None = None,
                     confirm: ChangeConfirmer | None = None) -> SceneGraph:
    """Goal graph: the demonstration's structure with each node's concepts for the request.

    known: the concepts the memory holds; a kept node whose demonstrated leaf is not among them
    asks for the known concepts that leaf satisfies (known_substitutes) instead.
    confirm: asked for every node whose change would ask for new concepts (the dialogue asks the
    person when the classifier is unsure); its answer overrides the classifier's."""
    goal = copy.deepcopy(graph)
    goal.kind, goal.request = "goal", request
    objects = goal.objects
    predictions = classifier.predict(node_contexts(objects, facts), request) if objects else []
    for node, prediction in zip(objects, predictions):
        concepts = concepts_for_shape_only(prediction, node, facts) or concepts_of_prediction(prediction, facts)
        # A "change" the demonstrated object already satisfies is no change (a green roof asked of
        # a green roof): keep the demonstrated object's concept.
        satisfied = bool(node.object_type) and set(concepts) <= _concepts_of(facts, node.object_type)
        changed = prediction.changed
        if confirm is not None and concepts and not satisfied:
            answer = confirm(node, prediction, concepts)
            changed = changed if answer is None else answer
        if changed and concepts and not satisfied:
            node.changed, node.concepts = True, concepts
        else:
            substitutes = known_substitutes(node.object_type, known, facts) if known is not None else []
            node.changed, node.concepts = False, substitutes or ([node.object_type] if node.object_type else [])
    return goal


def revise_goal(built: SceneGraph, revision: SceneGraph) -> tuple[SceneGraph, list[int]]:
    """A finished build's goal with a later change to it ("make the roof blue instead"): the
    nodes `revision` (the demonstration's goal graph for the new sentence) changes take its
    concepts, every other node keeps what was built. Returns the revised goal and the indices of
    the nodes whose concepts differ from what was built (those to take down and build again)."""
    revised = copy.deepcopy(built)
    revised.request = f"{built.request}; then: {revision.request}"
    by_index = {node.index: node for node in revision.objects}
    redo = []
    for node in revised.objects:
        new = by_index.get(node.index)
        if new is None or not new.changed or list(new.concepts) == list(node.concepts):
            continue
        node.changed, node.concepts = True, list(new.concepts)
        redo.append(node.index)
    return revised, redo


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
    # qualified candidates best first with joint x agreement (when none qualifies: every candidate by joint)
    ranking: tuple[tuple[str, float], ...] = ()


@dataclass(frozen=True)
class LeafEvidence:
    """Known leaves that satisfy a node's concepts and known leaves that contradict them."""
    supporters: tuple[str, ...] = ()
    rivals: tuple[str, ...] = ()

    def concepts_to_ask(self, concepts: Sequence[str]) -> list[str]:
        """What to ask the concept learner about: the node's concepts first, then the leaves."""
        return list(dict.fromkeys([*concepts, *self.supporters, *self.rivals]))


# An object whose measured footprint fits none of the shapes a node allows is ranked as if its
# concepts were this much less likely: chosen only when no object that fits qualifies.
FOOTPRINT_MISFIT_WEIGHT = 0.05


@dataclass(frozen=True)
class NodeNeed:
    """What one node of a build asks of an object: its concepts, the leaf evidence for them, and the
    nominal sizes (x, y, z) of the shapes an object satisfying them can have (empty: unknown)."""
    concepts: tuple[str, ...]
    evidence: LeafEvidence = field(default_factory=LeafEvidence)
    sizes: tuple[tuple[float, float, float], ...] = ()

    def concepts_to_ask(self) -> list[str]:
        return self.evidence.concepts_to_ask(self.concepts)

    def footprint_fits(self, footprint: Footprint | None) -> bool:
        return footprint is None or not self.sizes or any(footprint_fits_shape(footprint, s) for s in self.sizes)


def node_need(concepts: Sequence[str], known: Sequence[str], facts: DomainFacts) -> NodeNeed:
    """A node's need: its concepts, the leaf evidence among the known concepts, and the sizes of
    every leaf of the domain (known or not) that satisfies all the concepts."""
    wanted = set(concepts)
    shapes = {facts.leaf_shape[leaf] for leaf in facts.leaves
              if leaf in facts.leaf_shape and wanted <= facts.leaf_concepts(leaf)}
    sizes = tuple(facts.shape_sizes[shape] for shape in sorted(shapes) if shape in facts.shape_sizes)
    if concepts and len(sizes) < len(shapes):
        sizes = ()  # a shape of unknown size may fit anything
    return NodeNeed(tuple(concepts), leaf_evidence(concepts, known, facts), sizes)


def _suitability(candidates: Sequence[str], need: NodeNeed, score: ScoreFn,
                 footprints: Mapping[str, Footprint] | None = None) -> tuple[np.ndarray, np.ndarray]:
    """(joint probability of the node's concepts, leaf agreement x footprint fit) per candidate."""
    asked = need.concepts_to_ask()
    probabilities = np.asarray(score(candidates, asked), dtype=float).reshape(len(candidates), len(asked))
    probabilities = np.clip(probabilities, 0.0, 1.0)
    column = {c: j for j, c in enumerate(asked)}
    joint = np.prod(probabilities[:, : len(need.concepts)], axis=1)
    support = probabilities[:, [column[c] for c in need.evidence.supporters]].sum(axis=1)
    rival = probabilities[:, [column[c] for c in need.evidence.rivals]].sum(axis=1)
    total = support + rival
    agreement = np.where(total > 0, support / np.where(total > 0, total, 1.0), 1.0)
    if footprints:
        agreement = agreement * np.array([1.0 if need.footprint_fits(footprints.get(c)) else FOOTPRINT_MISFIT_WEIGHT
                                          for c in candidates])
    return joint, agreement


# a pair that does not qualify still enters the assignment, far below any that does
UNQUALIFIED_LOG_SCORE = -50.0


def _plan_choice(candidates: Sequence[str], needs: Sequence[NodeNeed], score: ScoreFn,
                 threshold: float, footprints: Mapping[str, Footprint] | None = None) -> int | None:
    """The candidate the current node (needs[0]) gets in the assignment of candidates to all the
    remaining nodes that maximises the summed log of joint x agreement; None if it gets none."""
    from scipy.optimize import linear_sum_assignment

    table = np.full((len(needs), len(candidates)), UNQUALIFIED_LOG_SCORE)
    for row, need in enumerate(needs):
        joint, agreement = _suitability(candidates, need, score, footprints)
        fit = np.log(np.clip(joint * agreement, 1e-12, None)) + 1e-3 * np.log(np.clip(joint, 1e-12, None))
        table[row] = np.where(joint >= threshold, fit, UNQUALIFIED_LOG_SCORE)
    rows, cols = linear_sum_assignment(-table)
    assigned = {int(r): int(c) for r, c in zip(rows, cols)}
    if 0 not in assigned or table[0, assigned[0]] <= UNQUALIFIED_LOG_SCORE:
        return None
    return assigned[0]


def choose_object(detection_ids: Sequence[str], concepts: Sequence[str], score: ScoreFn,
                  used: set[str] | frozenset[str] = frozenset(), threshold: float = 0.3,
                  evidence: LeafEvidence | None = None, later: Sequence[NodeNeed] = (),
                  footprints: Mapping[str, Footprint] | None = None,
                  sizes: tuple[tuple[float, float, float], ...] = ()) -> ObjectChoice:
    """The unused detection with the highest joint probability of all concepts, or none.

    With `evidence` (known leaves that satisfy the concepts and known leaves that contradict them),
    qualified objects are ordered by joint x S / (S + R), S and R the object's summed probabilities
    of being a supporting and a rival leaf: which known kinds of object it resembles. A parent box
    grown by the ancestor update can cover a neighbour of the taught object (the hull of a wood
    pillar's example and the other pillars also holds a wood square tile), and then both objects
    score 1.0 on the parent concepts; the leaves tell them apart. Evidence never disqualifies.

    With `later` (the nodes still to be built after this one), the choice is this node's share of
    the best joint assignment of objects to all of them: an object that suits this node a little
    better than the runner-up but is the only good one for a later node goes to that later node
    (a roof node would otherwise take the one object that could also be a pillar, leaving a later
    pillar node nothing that qualifies).

    With `footprints` (measured, per detection) and `sizes` (the nominal sizes of the shapes the
    node allows, see node_need), an object that fits none of them has its agreement scaled by
    FOOTPRINT_MISFIT_WEIGHT: perception measures footprints to a millimetre, and a curve block seen
    end-on resembles a tile of its colour to the encoder but stands 3 cm tall, not 1 cm.
    """
    if not concepts:
        return ObjectChoice(None, 0.0, "the node has no concepts to look for")
    candidates = [d for d in detection_ids if d not in used]
    if not candidates:
        return ObjectChoice(None, 0.0, "no unused object is left in the pick area")
    need = NodeNeed(tuple(concepts), evidence or LeafEvidence(), sizes)
    extra = len(need.concepts_to_ask()) > len(concepts) or bool(footprints and sizes)
    joint, agreement = _suitability(candidates, need, score, footprints)
    wanted = " and ".join(words(c) for c in concepts)
    qualified = [k for k in range(len(candidates)) if joint[k] >= threshold]
    if not qualified:
        best = int(np.argmax(joint))
        ranking = tuple((candidates[k], float(joint[k])) for k in np.argsort(-joint, kind="stable"))
        return ObjectChoice(None, float(joint[best]),
                            f"no object in the pick area looks {wanted} (best {joint[best]:.2f} < {threshold:.2f})",
                            ranking)
    order = sorted(qualified, key=lambda k: (joint[k] * agreement[k], joint[k]), reverse=True)
    planned = _plan_choice(candidates, [need, *later], score, threshold, footprints) if later else None
    note = ""
    if planned is not None and planned != order[0]:
        note = f"; {candidates[order[0]]} suits a later node better"
        order.remove(planned)
        order.insert(0, planned)
    best = order[0]
    described = [f"{candidates[k]} p={joint[k]:.2f}" + (f" agreement {agreement[k]:.2f}" if extra else "")
                 for k in order[:2]]
    message = f"chose {candidates[best]} as {wanted} ({described[0]}" + (f"; next {described[1]}" if len(order) > 1 else "")
    ranking = tuple((candidates[k], float(joint[k] * agreement[k])) for k in order)
    return ObjectChoice(candidates[best], float(joint[best]), message + note + ")", ranking)


def leaf_evidence(concepts: Sequence[str], known: Sequence[str], facts: DomainFacts) -> LeafEvidence:
    """For concepts that name no leaf (a colour, an affordance): the known leaves satisfying all of
    them and those that do not. A node that names a leaf needs no evidence."""
    if not concepts or any(c in facts.leaves for c in concepts):
        return LeafEvidence()
    wanted = set(concepts)
    leaves = [leaf for leaf in known if leaf in facts.leaves]
    return LeafEvidence(supporters=tuple(leaf for leaf in leaves if wanted <= facts.leaf_concepts(leaf)),
                        rivals=tuple(leaf for leaf in leaves if not wanted <= facts.leaf_concepts(leaf)))


def oracle_score(detection_types: dict[str, str], facts: DomainFacts) -> ScoreFn:
    """Scores from known object types (study ground truth): 1 where the concept holds, else 0."""

    def score(ids: Sequence[str], concepts: Sequence[str]) -> np.ndarray:
        return np.array([[1.0 if c in facts.leaf_concepts(detection_types[i]) else 0.0 for c in concepts]
                         for i in ids])

    return score
