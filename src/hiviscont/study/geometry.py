"""Footprints on the table for the study: sizes of domain leaves, extents after yaw, overlap depth.

Everything here is in the task area's 2-D frame (x right, y top in the task camera, metres) unless
a name says otherwise. A footprint is an oriented rectangle (centre, length along its own x,
width, yaw); the study format measures placements with its axis-aligned *extent* after yaw.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import yaml

from hiviscont.paths import sim_assets_dir

# The one-inch gap asked of study participants between an object and its reference.
PLACEMENT_GAP_M = 0.025


@dataclass(frozen=True)
class Footprint2D:
    """An oriented rectangle on the table: centre (x, y), length along its own x, width, yaw (rad)."""

    x: float
    y: float
    length: float
    width: float
    yaw: float = 0.0

    def extent(self) -> tuple[float, float]:
        return rotated_extent(self.length, self.width, self.yaw)

    def corners(self) -> list[tuple[float, float]]:
        c, s = math.cos(self.yaw), math.sin(self.yaw)
        hl, hw = self.length / 2, self.width / 2
        return [(self.x + c * dx - s * dy, self.y + s * dx + c * dy)
                for dx, dy in ((hl, hw), (-hl, hw), (-hl, -hw), (hl, -hw))]


def rotated_extent(length: float, width: float, yaw: float) -> tuple[float, float]:
    """Axis-aligned extent (x, y) of a length x width rectangle turned by yaw."""
    c, s = abs(math.cos(yaw)), abs(math.sin(yaw))
    # Round away float noise so that yaw = 90 degrees gives exactly (width, length).
    return (round(length * c + width * s, 9), round(length * s + width * c, 9))


def overlap_depth(a: Footprint2D, b: Footprint2D) -> float:
    """How far two oriented rectangles interpenetrate (metres; 0 when they are apart or touch).

    Separating-axis test over the four edge normals: the depth is the smallest overlap of the
    two projections, i.e. how far one would have to move to stop overlapping.
    """
    axes = []
    for yaw in (a.yaw, b.yaw):
        axes.append((math.cos(yaw), math.sin(yaw)))
        axes.append((-math.sin(yaw), math.cos(yaw)))
    corners_a, corners_b = a.corners(), b.corners()
    depth = math.inf
    for ax, ay in axes:
        pa = [ax * x + ay * y for x, y in corners_a]
        pb = [ax * x + ay * y for x, y in corners_b]
        overlap = min(max(pa), max(pb)) - max(min(pa), min(pb))
        if overlap <= 0.0:
            return 0.0
        depth = min(depth, overlap)
    return float(depth)


@lru_cache(maxsize=1)
def domain_spec() -> dict:
    """The project's copy of the domain spec (sim_assets/domains/domains.yaml)."""
    with open(sim_assets_dir() / "domains" / "domains.yaml") as handle:
        return yaml.safe_load(handle)


def _zoo_leaves(tree) -> list[str]:
    if isinstance(tree, list):
        return list(tree)
    leaves: list[str] = []
    for child in tree.values():
        leaves.extend(_zoo_leaves(child))
    return leaves


@lru_cache(maxsize=4)
def domain_leaves(domain: str) -> tuple[str, ...]:
    spec = domain_spec()
    if domain not in spec:
        raise KeyError(f"unknown domain {domain!r} (known: {', '.join(spec)})")
    if domain == "house":
        return tuple(f"{colour}_{shape}" for shape, info in spec["house"]["shapes"].items()
                     for colour in info["colors"])
    return tuple(_zoo_leaves(spec[domain]["hierarchy"]))


def house_leaf_parts(leaf: str) -> tuple[str, str]:
    """(colour, shape) of a house leaf, e.g. green_curve_block -> (green, curve_block)."""
    colour, _, shape = leaf.partition("_")
    return colour, shape


def house_leaf_affordance(leaf: str) -> str:
    return domain_spec()["house"]["shapes"][house_leaf_parts(leaf)[1]]["affordance"]


@lru_cache(maxsize=128)
def leaf_size(domain: str, leaf: str) -> tuple[float, float, float]:
    """(length, width, height) of a leaf's object in metres.

    House blocks come from the spec's sizes (the same numbers the simulator's blocks are built
    from); other domains ask the domains area's object catalogue; clutter props (of no domain,
    inventory distractors only) their own.
    """
    from hiviscont.domains.props import is_prop, prop

    if is_prop(leaf):
        return tuple(float(v) for v in prop(leaf).size_xyz)
    if domain == "house":
        if leaf not in domain_leaves("house"):
            raise KeyError(f"unknown house leaf {leaf!r}")
        size = domain_spec()["house"]["sizes"][house_leaf_parts(leaf)[1]]
        return (float(size[0]), float(size[1]), float(size[2]))
    try:
        from hiviscont.domains.objects import object_footprint
    except ImportError as error:  # the object catalogue of other domains lives with the domains area
        raise KeyError(f"no footprint for {domain}/{leaf}: hiviscont.domains.objects is missing "
                       f"({error})") from error
    length, width, height = object_footprint(domain, leaf)
    return (float(length), float(width), float(height))
