"""Any domain leaf as a MuJoCo body: house blocks (blocks.py) and zoo figurines (figurines.py).

The robot's Simulation and the dataset renderer both build objects through this module. Bodies
follow one convention: a free-joint <body> named after the instance, geoms named
"<instance>/<part>", the body frame at the centre of the object's bounding box with z up, so an
object resting on the table at yaw psi sits at (x, y, height / 2).
"""

from __future__ import annotations

from hiviscont.domains import blocks, figurines
from hiviscont.domains.hierarchy import load_domain


def _check_leaf(domain: str, leaf: str) -> None:
    if leaf not in load_domain(domain).leaves:
        raise KeyError(f"{leaf!r} is not an object type of the {domain} domain")


def object_body_xml(domain: str, leaf: str, instance_name: str, pos, quat=(1.0, 0.0, 0.0, 0.0)) -> str:
    """MJCF <body> for one object instance of a domain leaf."""
    _check_leaf(domain, leaf)
    if blocks.is_block(leaf):
        return blocks.block_body_xml(leaf, instance_name, pos, quat)
    return figurines.figurine_body_xml(leaf, instance_name, pos, quat)


def object_footprint(domain: str, leaf: str) -> tuple[float, float, float]:
    """Bounding box (length along body x, width along y, height) in metres."""
    _check_leaf(domain, leaf)
    if blocks.is_block(leaf):
        return tuple(float(v) for v in blocks.block_geometry(leaf).size_xyz)
    return figurines.figurine_model(leaf).size_xyz


def object_rgba(domain: str, leaf: str) -> tuple[float, float, float, float]:
    """The dominant colour of an object (for plots and legends)."""
    _check_leaf(domain, leaf)
    if blocks.is_block(leaf):
        return blocks.block_geometry(leaf).rgba
    return figurines.figurine_model(leaf).parts[0].rgba
