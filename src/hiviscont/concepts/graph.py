"""The concept graph a learner sees: concepts, typed relations, leaves and concept types.

Built from hiviscont.domains.hierarchy.load_domain when that module is present; until then (and as a
check) from sim_assets/domains/domains.yaml directly. Relations point from a concept to a related
known concept: has_color / has_affordance (house leaves), is_a to every ancestor (zoo).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import yaml

from hiviscont.paths import sim_assets_dir

RELATION_TYPES = ("has_color", "has_affordance", "is_a")


@dataclass
class ConceptGraph:
    name: str
    concepts: list[str]
    relations: dict[str, list[tuple[str, str]]]  # concept -> [(relation_type, related concept)]
    leaves: list[str]
    concept_types: dict[str, str]  # concept -> object/color/affordance (house), leaf/non_leaf (zoo)
    depth: dict[str, int] = field(default_factory=dict)

    def is_leaf(self, concept: str) -> bool:
        return concept in self._leaf_set

    def __post_init__(self) -> None:
        self._leaf_set = set(self.leaves)

    def ancestors(self, concept: str) -> set[str]:
        """Every concept reachable along relations (the concepts an instance of `concept` also is)."""
        seen: set[str] = set()
        stack = [concept]
        while stack:
            for _, other in self.relations.get(stack.pop(), []):
                if other not in seen:
                    seen.add(other)
                    stack.append(other)
        return seen

    def positives(self, leaf: str) -> set[str]:
        return {leaf} | self.ancestors(leaf)

    def insertion_order(self, concepts: list[str]) -> list[str]:
        """Ancestors first (fewest ancestors first), stable by name for determinism."""
        return sorted(concepts, key=lambda c: (len(self.ancestors(c)), c))

    def kind(self, concept: str) -> str:
        return "leaf" if self.is_leaf(concept) else "non_leaf"

    def type_groups(self) -> list[str]:
        return sorted(set(self.concept_types.values()))

    def label_matrix(self, leaves: list[str], concepts: list[str]) -> list[list[float]]:
        return [[1.0 if c in self.positives(leaf) else 0.0 for c in concepts] for leaf in leaves]


def _from_yaml(name: str, path: Path) -> ConceptGraph:
    spec = yaml.safe_load(path.read_text())[name]
    relations: dict[str, list[tuple[str, str]]] = {}
    types: dict[str, str] = {}
    depth: dict[str, int] = {}
    if name == "house":
        for color in spec["colors"]:
            relations[color] = []
            types[color] = "color"
            depth[color] = 0
        for affordance in spec["affordances"]:
            relations[affordance] = []
            types[affordance] = "affordance"
            depth[affordance] = 0
        leaves = []
        for shape, info in spec["shapes"].items():
            for color in info["colors"]:
                leaf = f"{color}_{shape}"
                leaves.append(leaf)
                relations[leaf] = [("has_color", color), ("has_affordance", info["affordance"])]
                types[leaf] = "object"
                depth[leaf] = 1
    elif name == "zoo":
        leaves = []

        def walk(node, parents: list[str]) -> None:
            items = node.items() if isinstance(node, dict) else [(leaf, None) for leaf in node]
            for concept, children in items:
                relations[concept] = [("is_a", p) for p in reversed(parents)]
                depth[concept] = len(parents)
                if children is None:
                    leaves.append(concept)
                    types[concept] = "leaf"
                else:
                    types[concept] = "non_leaf"
                    walk(children, parents + [concept])

        walk(spec["hierarchy"], [])
    else:
        raise ValueError(f"unknown domain {name!r}; expected house or zoo")
    return ConceptGraph(name, list(relations), relations, leaves, types, depth)


def _from_domain(name: str) -> ConceptGraph | None:
    """Adapter over the domains engineer's hierarchy module, when it exists."""
    try:
        from hiviscont.domains.hierarchy import load_domain  # type: ignore
    except ImportError:
        return None
    domain = load_domain(name)
    try:
        concepts = [getattr(c, "name", c) for c in domain.concepts]
        leaves = [getattr(c, "name", c) for c in domain.leaves]
        relations: dict[str, list[tuple[str, str]]] = {c: [] for c in concepts}
        for rel in domain.relations:
            relations[str(rel.subject)].append((str(rel.relation), str(rel.target)))
        if name == "zoo":
            types = {c: ("leaf" if c in set(leaves) else "non_leaf") for c in concepts}
        else:
            types = {c: str(domain.concept_type(c)) for c in concepts}
        return ConceptGraph(name, concepts, relations, leaves, types)
    except (AttributeError, TypeError, KeyError, IndexError):
        return None  # an API shape we do not know yet: the YAML gives the same facts


def load_graph(name: str) -> ConceptGraph:
    graph = _from_domain(name)
    reference = _from_yaml(name, sim_assets_dir() / "domains" / "domains.yaml")
    if graph is None or set(graph.concepts) != set(reference.concepts):
        return reference
    graph.depth = reference.depth
    return graph
