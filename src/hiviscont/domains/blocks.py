"""The 31 house-construction blocks as MuJoCo bodies (sizes and colours from domains.yaml).

A block's body frame sits at the centre of its bounding box, with x along its length, y across
its width and z up, so a block resting on the table at yaw psi has position (x, y, h/2) and
quaternion (cos psi/2, 0, 0, sin psi/2). Every geom of instance N is named "N/<part>" and the body
is named N, so segmentation ids map back to instances through the body name.

Contact settings: condim 4 (torsional friction, so a block held at two pads does not twist) and a
high sliding friction; the option-level parts (elliptic cones, impratio, noslip) live in the world
XML (hiviscont.robot.world), which is where MuJoCo reads them.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np
import yaml

from hiviscont.paths import sim_assets_dir

# Clearly distinct colours; "wood" is a light, warm wood tone. Linear RGBA for MuJoCo.
COLOR_RGBA: dict[str, tuple[float, float, float, float]] = {
    "blue": (0.10, 0.30, 0.90, 1.0),
    "green": (0.10, 0.62, 0.22, 1.0),
    "orange": (1.00, 0.50, 0.05, 1.0),
    "red": (0.85, 0.08, 0.10, 1.0),
    "wood": (0.85, 0.68, 0.45, 1.0),
    "yellow": (0.98, 0.90, 0.12, 1.0),
}

# Wooden toy blocks: light pine is about 500-600 kg/m^3.
BLOCK_DENSITY = 600.0
# sliding, torsional, rolling friction: high sliding friction so a modest grip holds the block.
BLOCK_FRICTION = (1.0, 0.02, 0.0001)
BLOCK_CONDIM = 4

# Arch profile of the curve block, as fractions of its size: the underside is a circular
# cut-out and the top is gently curved; the block is built from vertical slices across x.
CURVE_SLICES = 12
CURVE_INNER_RADIUS_FRACTION = 0.30  # of the length (0.018 m for a 6 cm block)
CURVE_TOP_DROP_FRACTION = 0.25  # the top falls by this fraction of the height at the ends


@dataclass(frozen=True)
class BlockGeometry:
    shape: str
    color: str
    size_xyz: tuple[float, float, float]
    rgba: tuple[float, float, float, float]

    @property
    def leaf(self) -> str:
        return f"{self.color}_{self.shape}"


@dataclass(frozen=True)
class BoxPart:
    """One box of a block, in the block's body frame (centre and half sizes, metres)."""

    name: str
    centre: tuple[float, float, float]
    half_size: tuple[float, float, float]


@functools.lru_cache(maxsize=1)
def _house_spec() -> dict:
    with open(sim_assets_dir() / "domains" / "domains.yaml") as handle:
        return yaml.safe_load(handle)["house"]


def house_leaves() -> list[str]:
    """All 31 leaf names, <color>_<shape>, in the order of domains.yaml."""
    spec = _house_spec()
    return [f"{color}_{shape}" for shape, entry in spec["shapes"].items() for color in entry["colors"]]


def house_shapes() -> list[str]:
    return list(_house_spec()["shapes"].keys())


def is_block(leaf: str) -> bool:
    return leaf in set(house_leaves())


def block_geometry(leaf: str) -> BlockGeometry:
    spec = _house_spec()
    for shape, entry in spec["shapes"].items():
        if leaf.endswith("_" + shape):
            color = leaf[: -len(shape) - 1]
            if color not in entry["colors"]:
                break
            size = tuple(float(v) for v in spec["sizes"][shape])
            return BlockGeometry(shape=shape, color=color, size_xyz=size, rgba=COLOR_RGBA[color])
    raise KeyError(f"unknown house block {leaf!r}; known: {', '.join(house_leaves())}")


def block_parts(geometry: BlockGeometry) -> list[BoxPart]:
    """The boxes a block is made of (one for cuboids, vertical slices for the arch)."""
    lx, ly, lz = geometry.size_xyz
    if geometry.shape != "curve_block":
        return [BoxPart("body", (0.0, 0.0, 0.0), (lx / 2, ly / 2, lz / 2))]
    parts = []
    radius = CURVE_INNER_RADIUS_FRACTION * lx
    slice_width = lx / CURVE_SLICES
    for index in range(CURVE_SLICES):
        x = -lx / 2 + (index + 0.5) * slice_width
        # Underside: a circular cut-out of `radius` centred on the bottom middle (concave).
        bottom = float(np.sqrt(radius**2 - x**2)) if abs(x) < radius else 0.0
        # Top: curved, highest in the middle.
        top = lz * (1.0 - CURVE_TOP_DROP_FRACTION * (2 * x / lx) ** 2)
        centre_z = (bottom + top) / 2 - lz / 2
        parts.append(BoxPart(f"s{index:02d}", (x, 0.0, centre_z), (slice_width / 2, ly / 2, (top - bottom) / 2)))
    return parts


def _fmt(values) -> str:
    return " ".join(f"{float(v):.6g}" for v in values)


def block_body_xml(leaf: str, instance_name: str, pos, quat=(1.0, 0.0, 0.0, 0.0)) -> str:
    """A free-joint <body> named instance_name whose geoms are named "<instance_name>/<part>"."""
    geometry = block_geometry(leaf)
    friction = _fmt(BLOCK_FRICTION)
    rgba = _fmt(geometry.rgba)
    lines = [f'<body name="{instance_name}" pos="{_fmt(pos)}" quat="{_fmt(quat)}">',
             f'  <freejoint name="{instance_name}/free"/>']
    for part in block_parts(geometry):
        lines.append(
            f'  <geom name="{instance_name}/{part.name}" type="box" pos="{_fmt(part.centre)}" '
            f'size="{_fmt(part.half_size)}" rgba="{rgba}" density="{BLOCK_DENSITY:g}" '
            f'friction="{friction}" condim="{BLOCK_CONDIM}" solref="0.004 1" solimp="0.95 0.99 0.001"/>'
        )
    lines.append("</body>")
    return "\n".join(lines)
