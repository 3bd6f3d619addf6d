"""Clutter props: tabletop things that belong to no domain (a can, a ball, an eraser, a marker, a
mug-sized box), in shapes and colours the house blocks and zoo figurines do not have.

A lab table is never clear of them. They are spawned like domain objects (``prop_<kind>``) so
that perception meets objects it must segment but the concept learner was never taught, and a
build must leave them where they are.
"""

from __future__ import annotations

from dataclasses import dataclass

from hiviscont.domains.blocks import BLOCK_CONDIM, BLOCK_DENSITY, BLOCK_FRICTION, _fmt

PREFIX = "prop_"


@dataclass(frozen=True)
class Prop:
    kind: str
    geom: str  # MuJoCo geom type: cylinder, sphere, box or capsule
    size: tuple[float, ...]  # the geom's size attribute (half sizes / radius, half length)
    size_xyz: tuple[float, float, float]  # bounding box (length x, width y, height z), metres
    rgba: tuple[float, float, float, float]
    euler: tuple[float, float, float] = (0.0, 0.0, 0.0)  # the geom's orientation in the body


PROPS = {p.kind: p for p in (
    Prop("can", "cylinder", (0.02, 0.03), (0.04, 0.04, 0.06), (0.78, 0.80, 0.82, 1.0)),
    Prop("ball", "sphere", (0.018,), (0.036, 0.036, 0.036), (0.85, 0.20, 0.60, 1.0)),
    Prop("eraser", "box", (0.025, 0.011, 0.007), (0.05, 0.022, 0.014), (0.96, 0.96, 0.94, 1.0)),
    # a marker pen lying down: a capsule along the body x axis
    Prop("marker", "capsule", (0.007, 0.045), (0.104, 0.014, 0.014), (0.08, 0.08, 0.09, 1.0), (0.0, 1.5707963, 0.0)),
    Prop("box", "box", (0.02, 0.02, 0.025), (0.04, 0.04, 0.05), (0.45, 0.20, 0.62, 1.0)),
)}


def prop_types() -> list[str]:
    return [PREFIX + kind for kind in PROPS]


def is_prop(object_type: str) -> bool:
    return object_type.startswith(PREFIX) and object_type[len(PREFIX):] in PROPS


def prop(object_type: str) -> Prop:
    if not is_prop(object_type):
        raise KeyError(f"{object_type!r} is not a prop; props: {', '.join(prop_types())}")
    return PROPS[object_type[len(PREFIX):]]


def prop_body_xml(object_type: str, instance_name: str, pos, quat=(1.0, 0.0, 0.0, 0.0)) -> str:
    """A free-joint <body> with one geom named "<instance_name>/body", centred on the bounding box."""
    item = prop(object_type)
    # a ball rolls away on a plain contact: torsional and rolling friction keep it where it was put
    friction = _fmt((BLOCK_FRICTION[0], 0.02, 0.02) if item.geom == "sphere" else BLOCK_FRICTION)
    return "\n".join([
        f'<body name="{instance_name}" pos="{_fmt(pos)}" quat="{_fmt(quat)}">',
        f'  <freejoint name="{instance_name}/free"/>',
        f'  <geom name="{instance_name}/body" type="{item.geom}" size="{_fmt(item.size)}" '
        f'euler="{_fmt(item.euler)}" rgba="{_fmt(item.rgba)}" density="{BLOCK_DENSITY:g}" '
        f'friction="{friction}" condim="{6 if item.geom == "sphere" else BLOCK_CONDIM}" '
        f'solref="0.004 1" solimp="0.95 0.99 0.001"/>',
        "</body>"])
