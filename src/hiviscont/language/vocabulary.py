"""Domain facts the language side needs, and the words people use for them.

The facts (colours, affordances, shapes, leaves, the zoo hierarchy) come from the domain spec.
`DomainFacts.load` reads sim_assets/domains/domains.yaml directly: a small adapter that stays
correct while hiviscont.domains.hierarchy is written, because both read the same file.

The word lists are the language side's own knowledge: synonyms and informal names for each
concept, used by the teaching parser and by the synthetic data of the node classifier.
"""

from __future__ import annotations

import functools
import re
from dataclasses import dataclass, field
from pathlib import Path

import yaml

from hiviscont.paths import sim_assets_dir

CONCEPT_TYPES = ("color", "affordance", "shape")

# Informal names of colours (speech-to-text may also write "would" for "wood" before a shape).
COLOR_WORDS: dict[str, tuple[str, ...]] = {
    "blue": ("blue", "navy", "sky blue", "bluish"),
    "green": ("green", "lime", "greenish"),
    "orange": ("orange", "tangerine", "orangey"),
    "red": ("red", "crimson", "scarlet", "reddish"),
    "wood": ("wood", "wooden", "timber", "natural wood", "brown", "unpainted"),
    "yellow": ("yellow", "golden", "gold", "yellowish"),
}
# Only inside an object phrase ("a would tile"): homophones a speech recogniser produces.
COLOR_HOMOPHONES: dict[str, tuple[str, ...]] = {"wood": ("would",), "red": ("read",), "blue": ("blew",)}

# Roles a piece plays in a structure, and the affordance each names.
AFFORDANCE_WORDS: dict[str, tuple[str, ...]] = {
    "sheltering": (
        "roof", "rooftop", "roofing", "cover", "covering", "shelter", "sheltering", "shelters",
        "canopy", "top", "top of the house", "top part", "top piece", "the top", "protect from rain",
        "keeps the rain out", "keep the rain out", "shield",
    ),
    "supporting": (
        "pillar", "column", "wall", "support", "supporting", "supports", "hold up", "holds up",
        "holding up", "hold things up", "holds things up", "hold the roof", "holds the roof",
        "post", "upright", "leg", "prop", "load bearing", "side wall", "standing piece",
        # What a support holds is not the piece's own role: "it holds up the roof".
        "hold up the roof", "holds up the roof", "holding up the roof", "support the roof",
        "supports the roof", "supporting the roof", "hold the roof", "holds the roof",
        "under the roof", "below the roof", "holds up the top", "hold up the top",
        "carry the roof", "carries the roof", "support the top", "supports the top", "supporting the top",
        "holding up the top", "hold the top", "holds the top",
    ),
    "flooring": (
        "floor", "flooring", "base", "foundation", "ground floor", "bottom row", "bottom layer",
        "platform", "floor tile", "the bottom", "bottom", "footing",
    ),
}

# Where a piece sits, not what it is: matched so that their role words are not read as roles.
POSITION_PHRASES: tuple[str, ...] = (
    "on the floor", "on top of the floor", "on the base", "on top of the base", "on the ground",
    "above the floor", "on the foundation", "on the tile", "on top of the tile",
)

# House shapes (hidden structure: shapes are not concepts, but leaves are colour + shape).
SHAPE_WORDS: dict[str, tuple[str, ...]] = {
    "curve_block": ("curve block", "curved block", "curve", "curved piece", "arch", "arch block",
                    "curved one", "curvy block", "half moon block", "curve piece"),
    "square_block": ("square block", "cube", "cube block", "square cube", "block cube"),
    "square_tile": ("square tile", "flat square", "square plate", "flat square tile"),
    "short_rectangular_block": ("short rectangular block", "rectangular block", "short block",
                                "short rectangle block", "rectangle block", "short brick", "brick"),
    "short_rectangular_tile": ("short rectangular tile", "short tile", "short rectangle tile",
                               "short flat tile", "rectangular tile"),
    "long_rectangular_tile": ("long rectangular tile", "long tile", "long rectangle tile",
                              "long flat tile", "long plank", "plank"),
}

# Zoo general concepts and leaves (names with spaces plus common alternatives).
ZOO_WORDS: dict[str, tuple[str, ...]] = {
    "living_thing": ("living thing", "living being", "living creature", "organism", "alive"),
    "animal": ("animal", "creature", "beast"),
    "land_animal": ("land animal", "land creature", "animal that lives on land", "lives on land",
                    "terrestrial animal", "land mammal"),
    "ocean_animal": ("ocean animal", "sea animal", "sea creature", "marine animal", "water animal",
                     "lives in the ocean", "lives in the sea", "lives in water", "ocean creature"),
    "plant": ("plant", "flora", "vegetation", "greenery"),
    "block": ("block", "building block", "toy block"),
    "hammerhead": ("hammerhead", "hammerhead shark"),
    "seahorse": ("seahorse", "sea horse"),
    "hippo": ("hippo", "hippopotamus"),
    "rhino": ("rhino", "rhinoceros"),
    "blue_flora": ("blue flora", "blue plant", "blue flower"),
    "green_flora": ("green flora", "green plant", "green bush"),
}


@dataclass(frozen=True, eq=False)  # hashed by identity: one instance per loaded domain
class DomainFacts:
    """What the language side knows of one domain: concepts by type and their relations."""

    name: str
    colors: tuple[str, ...] = ()
    affordances: tuple[str, ...] = ()
    shapes: dict[str, str] = field(default_factory=dict)  # shape -> affordance
    leaves: tuple[str, ...] = ()
    leaf_color: dict[str, str] = field(default_factory=dict)
    leaf_shape: dict[str, str] = field(default_factory=dict)
    parents: dict[str, str] = field(default_factory=dict)  # zoo: concept -> parent concept
    general: tuple[str, ...] = ()  # zoo: non-leaf concepts
    shape_sizes: dict[str, tuple[float, float, float]] = field(default_factory=dict)  # house: x, y, z (m)

    @staticmethod
    def load(name: str, spec_path: Path | None = None) -> DomainFacts:
        return _load_domain_facts(name, str(spec_path or sim_assets_dir() / "domains" / "domains.yaml"))

    @property
    def concepts(self) -> tuple[str, ...]:
        return self.leaves + self.colors + self.affordances + self.general

    def leaf_affordance(self, leaf: str) -> str | None:
        shape = self.leaf_shape.get(leaf)
        return self.shapes.get(shape) if shape else None

    def ancestors(self, concept: str) -> list[str]:
        """Parent, grandparent, ... of a concept (zoo), nearest first."""
        chain = []
        while concept in self.parents:
            concept = self.parents[concept]
            chain.append(concept)
        return chain

    def leaf_concepts(self, leaf: str) -> set[str]:
        """Every concept a leaf satisfies: itself, its colour and affordance, its ancestors."""
        out = {leaf, *self.ancestors(leaf)}
        if leaf in self.leaf_color:
            out.add(self.leaf_color[leaf])
        affordance = self.leaf_affordance(leaf)
        if affordance:
            out.add(affordance)
        return out

    def concept_type(self, concept: str) -> str:
        if concept in self.colors:
            return "color"
        if concept in self.affordances:
            return "affordance"
        if concept in self.shapes:
            return "shape"
        if concept in self.leaves:
            return "object"
        if concept in self.general:
            return "category"
        raise KeyError(f"{concept!r} is not a concept of domain {self.name!r}")

    def leaf_of(self, color: str, shape: str) -> str | None:
        leaf = f"{color}_{shape}"
        return leaf if leaf in self.leaf_color else None


@functools.lru_cache(maxsize=8)
def _load_domain_facts(name: str, spec_path: str) -> DomainFacts:
    spec = yaml.safe_load(Path(spec_path).read_text())
    if name not in spec:
        raise KeyError(f"unknown domain {name!r}; known: {sorted(spec)}")
    domain = spec[name]
    if "shapes" in domain:
        shapes = {shape: info["affordance"] for shape, info in domain["shapes"].items()}
        leaves, leaf_color, leaf_shape = [], {}, {}
        for shape, info in domain["shapes"].items():
            for color in info["colors"]:
                leaf = f"{color}_{shape}"
                leaves.append(leaf)
                leaf_color[leaf] = color
                leaf_shape[leaf] = shape
        return DomainFacts(
            name=name, colors=tuple(domain["colors"]), affordances=tuple(domain["affordances"]),
            shapes=shapes, leaves=tuple(leaves), leaf_color=leaf_color, leaf_shape=leaf_shape,
            shape_sizes={shape: tuple(float(v) for v in size) for shape, size in domain.get("sizes", {}).items()},
        )
    parents: dict[str, str] = {}
    leaves, general = [], []

    def walk(node, parent: str | None) -> None:
        if isinstance(node, dict):
            for key, child in node.items():
                general.append(key)
                if parent:
                    parents[key] = parent
                walk(child, key)
        else:
            for leaf in node:
                leaves.append(leaf)
                parents[leaf] = parent

    walk(domain["hierarchy"], None)
    return DomainFacts(name=name, leaves=tuple(leaves), parents=parents, general=tuple(general))


def words(concept: str) -> str:
    """Identifier -> natural language ("green_curve_block" -> "green curve block")."""
    return concept.replace("_", " ")


_SPLIT = re.compile(r"[^a-z0-9']+")


def tokenize(text: str) -> list[str]:
    """Lower-case word tokens; punctuation and speech-to-text noise become separators."""
    text = text.lower().replace("colour", "color").replace("-", " ")
    # a possessive names its owner: "the roof's colour" -> roof
    tokens = [t.removesuffix("'s").strip("'") for t in _SPLIT.split(text)]
    return [t for t in tokens if t]


def singular(word: str) -> str:
    if len(word) > 4 and word.endswith("ies"):
        return word[:-3] + "y"
    if len(word) > 4 and word.endswith(("ches", "shes", "xes")):
        return word[:-2]
    if len(word) > 3 and word.endswith("s") and not word.endswith(("ss", "us", "is")):
        return word[:-1]
    return word
