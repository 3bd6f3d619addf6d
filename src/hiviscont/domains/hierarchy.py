"""Concept hierarchies of the domains: concepts, typed relations, leaves, depth and concept types.

The house and zoo domains are read from sim_assets/domains/domains.yaml (a copy of the project
spec); CUB-200-2011's hierarchy is built from a taxonomy (species -> genus, family, order, class,
see hiviscont.domains.cub). All three become the same `Domain`: a directed acyclic graph whose
edges point from a concept to its parent concepts, each edge carrying a relation type:

- house: a leaf (block type) has_color(<colour>) and has_affordance(<affordance>); colours and
  affordances are roots, so every leaf has two parents and depth 1.
- zoo and CUB: is_a. Following dense graph propagation (and the paper), a concept's relations
  are is_a to *every* ancestor, not only its parent.

Names are identifiers ("green_curve_block"); `natural_name` gives the words ("green curve block").
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from functools import lru_cache
from pathlib import Path

import yaml

from hiviscont.paths import sim_assets_dir

HAS_COLOR = "has_color"
HAS_AFFORDANCE = "has_affordance"
IS_A = "is_a"
RELATION_TYPES = (HAS_COLOR, HAS_AFFORDANCE, IS_A)

DOMAIN_NAMES = ("house", "zoo")


@dataclass(frozen=True)
class Relation:
    """`subject` --relation--> `target`, e.g. (green_curve_block, has_color, green)."""

    subject: str
    relation: str
    target: str

    def to_json(self) -> dict:
        return {"subject": self.subject, "relation": self.relation, "target": self.target}


@dataclass(frozen=True, eq=False)  # identity equality and hash: usable as a cache key
class Domain:
    """A concept hierarchy. Build with `load_domain` or `Domain.build`; treat as immutable."""

    name: str
    concepts: tuple[str, ...]                    # every concept, leaves and non-leaves, stable order
    leaves: tuple[str, ...]                      # the object types (concepts without children)
    relations: tuple[Relation, ...]              # typed relations, subject -> related concept
    parent_map: Mapping[str, tuple[str, ...]]    # direct parents of each concept (graph edges)
    type_map: Mapping[str, str]                  # concept -> domain-specific type (see concept_type)
    descriptions: Mapping[str, str] = field(default_factory=dict)  # glosses (house affordances)
    natural_names: Mapping[str, str] = field(default_factory=dict)  # overrides of natural_name
    ancestor_map: Mapping[str, tuple[str, ...]] = field(default_factory=dict)  # derived, see build

    # ------------------------------------------------------------------ construction
    @staticmethod
    def build(name: str, parent_edges: Iterable[tuple[str, str, str]], type_map: Mapping[str, str],
              *, all_ancestor_relations: bool, order: Iterable[str] | None = None,
              descriptions: Mapping[str, str] | None = None,
              natural_names: Mapping[str, str] | None = None) -> "Domain":
        """From (child, relation, parent) edges. `all_ancestor_relations` adds is_a to every ancestor."""
        parents: dict[str, list[str]] = {}
        edge_type: dict[tuple[str, str], str] = {}
        concept_order: list[str] = list(order) if order is not None else []
        seen = set(concept_order)

        def note(concept: str) -> None:
            if concept not in seen:
                seen.add(concept)
                concept_order.append(concept)

        for child, relation, parent in parent_edges:
            if relation not in RELATION_TYPES:
                raise ValueError(f"unknown relation type {relation!r} on {child} -> {parent}")
            if child == parent:
                raise ValueError(f"concept {child!r} cannot be its own parent")
            note(child)
            note(parent)
            parents.setdefault(child, [])
            if parent not in parents[child]:
                parents[child].append(parent)
            edge_type[(child, parent)] = relation
        for concept in concept_order:
            parents.setdefault(concept, [])
        missing = [c for c in concept_order if c not in type_map]
        if missing:
            raise ValueError(f"domain {name}: concepts without a type: {missing[:5]}")
        has_child = {p for ps in parents.values() for p in ps}
        leaves = tuple(c for c in concept_order if c not in has_child)
        parent_map = {c: tuple(parents[c]) for c in concept_order}
        _check_acyclic(parent_map)

        relations: list[Relation] = []
        for concept in concept_order:
            if all_ancestor_relations:
                for ancestor in _ancestors(parent_map, concept):
                    relations.append(Relation(concept, IS_A, ancestor))
            else:
                for parent in parent_map[concept]:
                    relations.append(Relation(concept, edge_type[(concept, parent)], parent))
        ancestor_map = {c: _ancestors(parent_map, c) for c in concept_order}
        return Domain(name=name, concepts=tuple(concept_order), leaves=leaves,
                      relations=tuple(relations), parent_map=parent_map, type_map=dict(type_map),
                      descriptions=dict(descriptions or {}), natural_names=dict(natural_names or {}),
                      ancestor_map=ancestor_map)

    # ------------------------------------------------------------------ graph queries
    def __contains__(self, concept: object) -> bool:
        return concept in self.parent_map

    def _require(self, concept: str) -> None:
        if concept not in self.parent_map:
            raise KeyError(f"{concept!r} is not a concept of the {self.name} domain")

    @property
    def non_leaves(self) -> tuple[str, ...]:
        leaf_set = set(self.leaves)
        return tuple(c for c in self.concepts if c not in leaf_set)

    def is_leaf(self, concept: str) -> bool:
        self._require(concept)
        return concept in self._leaf_set

    @property
    def _leaf_set(self) -> frozenset[str]:
        return frozenset(self.leaves)

    def parents(self, concept: str) -> tuple[str, ...]:
        self._require(concept)
        return self.parent_map[concept]

    def children(self, concept: str) -> tuple[str, ...]:
        self._require(concept)
        return tuple(c for c in self.concepts if concept in self.parent_map[c])

    def ancestors(self, concept: str) -> tuple[str, ...]:
        """Every concept above, nearest first (breadth-first), without duplicates."""
        self._require(concept)
        return self.ancestor_map[concept]

    def descendants(self, concept: str) -> tuple[str, ...]:
        self._require(concept)
        return tuple(c for c in self.concepts if concept in self.ancestor_map[c])

    def leaves_of(self, concept: str) -> tuple[str, ...]:
        """The leaves that are instances of a concept (a leaf is its own only leaf)."""
        if self.is_leaf(concept):
            return (concept,)
        return tuple(c for c in self.descendants(concept) if c in self._leaf_set)

    def applies(self, concept: str, leaf: str) -> bool:
        """Does `concept` hold of an object whose type is `leaf`? (the ground truth of questions)"""
        self._require(concept)
        self._require(leaf)
        return concept == leaf or concept in self.ancestor_map[leaf]

    def depth(self, concept: str) -> int:
        """Length of the longest parent chain above (roots 0; house leaves 1; zoo animals 3)."""
        self._require(concept)
        parents = self.parent_map[concept]
        return 0 if not parents else 1 + max(self.depth(p) for p in parents)

    def concept_type(self, concept: str) -> str:
        """house: object | color | affordance; zoo: leaf | non_leaf; CUB: species .. class."""
        self._require(concept)
        return self.type_map[concept]

    def depth_level(self, concept: str) -> str:
        """A type every domain shares, for results by depth: 'depth_<n>'."""
        return f"depth_{self.depth(concept)}"

    def concept_types(self) -> tuple[str, ...]:
        return tuple(dict.fromkeys(self.type_map[c] for c in self.concepts))

    def relations_of(self, concept: str) -> tuple[Relation, ...]:
        """Relations whose subject is `concept` (what a teacher says when inserting it)."""
        self._require(concept)
        return tuple(r for r in self.relations if r.subject == concept)

    def related_concepts(self, concept: str) -> tuple[str, ...]:
        return tuple(r.target for r in self.relations_of(concept))

    def natural_name(self, concept: str) -> str:
        """Words for a concept: 'green_curve_block' -> 'green curve block'."""
        self._require(concept)
        return self.natural_names.get(concept, concept.replace("_", " "))

    def concept_for_name(self, words: str) -> str | None:
        """Inverse of natural_name (case and spacing insensitive); None when unknown."""
        key = " ".join(words.lower().replace("_", " ").split())
        for concept in self.concepts:
            if self.natural_name(concept).lower() == key or concept.replace("_", " ") == key:
                return concept
        return None

    def summary(self) -> dict:
        types: dict[str, int] = {}
        for concept in self.concepts:
            types[self.type_map[concept]] = types.get(self.type_map[concept], 0) + 1
        return {"name": self.name, "concepts": len(self.concepts), "leaves": len(self.leaves),
                "relations": len(self.relations), "concept_types": types,
                "max_depth": max(self.depth(c) for c in self.concepts)}

    def to_json(self) -> dict:
        return {
            "name": self.name,
            "concepts": [
                {"name": c, "natural_name": self.natural_name(c), "type": self.type_map[c],
                 "depth": self.depth(c), "is_leaf": c in self._leaf_set,
                 "parents": list(self.parent_map[c])}
                for c in self.concepts
            ],
            "leaves": list(self.leaves),
            "relations": [r.to_json() for r in self.relations],
        }


def _ancestors(parent_map: Mapping[str, tuple[str, ...]], concept: str) -> tuple[str, ...]:
    found: list[str] = []
    frontier = list(parent_map.get(concept, ()))
    while frontier:
        nxt: list[str] = []
        for parent in frontier:
            if parent not in found:
                found.append(parent)
                nxt.extend(parent_map.get(parent, ()))
        frontier = nxt
    return tuple(found)


def _check_acyclic(parent_map: Mapping[str, tuple[str, ...]]) -> None:
    state: dict[str, int] = {}

    def visit(node: str) -> None:
        mark = state.get(node, 0)
        if mark == 1:
            raise ValueError(f"concept hierarchy has a cycle through {node!r}")
        if mark == 2:
            return
        state[node] = 1
        for parent in parent_map.get(node, ()):
            visit(parent)
        state[node] = 2

    for node in parent_map:
        visit(node)


# ---------------------------------------------------------------------- house and zoo
def domains_yaml_path() -> Path:
    return sim_assets_dir() / "domains" / "domains.yaml"


def load_spec(path: Path | None = None) -> dict:
    """The raw domain spec (colours, shapes, sizes, study_novel, zoo hierarchy)."""
    return _load_spec_cached(str(path or domains_yaml_path()))


@lru_cache(maxsize=4)
def _load_spec_cached(path: str) -> dict:
    with open(path, encoding="utf-8") as handle:
        return yaml.safe_load(handle)


def house_leaf_name(color: str, shape: str) -> str:
    return f"{color}_{shape}"


def house_leaf_parts(leaf: str, spec: dict | None = None) -> tuple[str, str]:
    """'green_curve_block' -> ('green', 'curve_block'); raises for names that are not house leaves."""
    spec = spec or load_spec()
    for color in spec["house"]["colors"]:
        prefix = color + "_"
        if leaf.startswith(prefix) and leaf[len(prefix):] in spec["house"]["shapes"]:
            shape = leaf[len(prefix):]
            if color in spec["house"]["shapes"][shape]["colors"]:
                return color, shape
    raise KeyError(f"{leaf!r} is not a house block type")


def _house(spec: dict) -> Domain:
    house = spec["house"]
    colors = list(house["colors"])
    affordances = list(house["affordances"])
    edges: list[tuple[str, str, str]] = []
    types: dict[str, str] = {c: "color" for c in colors}
    types.update({a: "affordance" for a in affordances})
    leaves: list[str] = []
    for shape, info in house["shapes"].items():
        for color in info["colors"]:
            leaf = house_leaf_name(color, shape)
            leaves.append(leaf)
            types[leaf] = "object"
            edges.append((leaf, HAS_COLOR, color))
            edges.append((leaf, HAS_AFFORDANCE, info["affordance"]))
    order = leaves + colors + affordances
    return Domain.build("house", edges, types, all_ancestor_relations=False, order=order,
                        descriptions=dict(house["affordances"]))


def _zoo(spec: dict) -> Domain:
    edges: list[tuple[str, str, str]] = []
    order: list[str] = []

    def walk(node: object, parent: str | None) -> None:
        if isinstance(node, dict):
            for name, sub in node.items():
                order.append(name)
                if parent is not None:
                    edges.append((name, IS_A, parent))
                walk(sub, name)
        elif isinstance(node, list):
            for name in node:
                order.append(name)
                edges.append((name, IS_A, parent))
        elif node is not None:
            raise ValueError(f"unexpected zoo hierarchy node {node!r}")

    walk(spec["zoo"]["hierarchy"], None)
    children = {p for _, _, p in edges}
    types = {c: ("non_leaf" if c in children else "leaf") for c in order}
    leaves = [c for c in order if c not in children]
    order = leaves + [c for c in order if c in children]
    return Domain.build("zoo", edges, types, all_ancestor_relations=True, order=order,
                        natural_names={"hammerhead": "hammerhead shark"})


def load_domain(name: str, spec_path: Path | None = None) -> Domain:
    """'house' (40 concepts, 31 leaves) or 'zoo' (34 concepts, 28 leaves). Cached: treat as read-only."""
    return _load_domain_cached(name, str(spec_path or domains_yaml_path()))


@lru_cache(maxsize=8)
def _load_domain_cached(name: str, spec_path: str) -> Domain:
    spec = load_spec(Path(spec_path))
    if name == "house":
        return _house(spec)
    if name == "zoo":
        return _zoo(spec)
    raise KeyError(f"unknown domain {name!r}; expected one of {DOMAIN_NAMES} "
                   "(CUB: hiviscont.domains.cub.cub_domain(taxonomy))")


def domain_from_taxonomy(name: str, lineages: Mapping[str, Mapping[str, str]],
                         ranks: tuple[str, ...]) -> Domain:
    """A tree from each leaf's lineage, e.g. ranks ('species', 'genus', 'family', 'order', 'class').

    lineages: leaf -> {rank: name} for every rank after the first. Concept types are the ranks.
    A name must not appear at two ranks (taxonomies give genus/family/order distinct names).
    """
    edges: list[tuple[str, str, str]] = []
    types: dict[str, str] = {}
    order: list[str] = []
    for leaf, lineage in lineages.items():
        chain = [leaf] + [lineage[rank] for rank in ranks[1:]]
        for rank, concept in zip(ranks, chain):
            if types.setdefault(concept, rank) != rank:
                raise ValueError(f"taxonomy: {concept!r} appears as {types[concept]} and as {rank}")
            if concept not in order:
                order.append(concept)
        for child, parent in zip(chain, chain[1:]):
            edges.append((child, IS_A, parent))
    leaves = list(lineages)
    order = leaves + [c for c in order if c not in lineages]
    return Domain.build(name, edges, types, all_ancestor_relations=True, order=order)
