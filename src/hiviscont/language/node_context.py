"""What the node classifier reads about one demonstrated node: its object, its sentence, where it
sits in the structure and what the other parts look like.

`name. sentence | <row> row <side> | floor <colours>; pillar <colours>; roof <colours>`

The part after the first " | " is the node's place and the structure's colours by role, written in
fixed words, so that requests that name parts by position ("the bottom row", "the left pillar") or
by another part ("make the roof match the floor") can be read against the node. Rows are the
structure's rows on the table (the task frame's y: a house is laid out flat, floor at the bottom),
sides the order within a row (the task frame's x).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

from hiviscont.language.vocabulary import DomainFacts

STRUCTURE_SEPARATOR = " | "
# The fixed word for each role in the structure summary (the skeleton's tags for the same roles).
ROLE_WORD = {"flooring": "floor", "supporting": "pillar", "sheltering": "roof"}
# Two nodes whose y differ by less than this lie in one row (rows are >= 2.5 cm + extents apart).
ROW_GAP_M = 0.015
# Footprints that overlap in y by more than this share a row (perceived extents err by millimetres).
OVERLAP_M = 0.004


@dataclass(frozen=True)
class NodePlace:
    row: str  # bottom | middle | top | only
    side: str  # left | centre | right | alone


def row_names(count: int) -> list[str]:
    """Names of `count` rows from the lowest up."""
    if count <= 1:
        return ["only"][:count]
    return ["bottom", *(["middle"] * (count - 2)), "top"]


def side_names(count: int) -> list[str]:
    """Names of `count` places in a row from left to right."""
    if count <= 1:
        return ["alone"][:count]
    return ["left", *(["centre"] * (count - 2)), "right"]


def places_from_positions(positions: Sequence[tuple[float, float]],
                          extents: Sequence[tuple[float, float]] | None = None,
                          row_gap: float = ROW_GAP_M) -> list[NodePlace]:
    """Row and side of each node from its (x, y) in the task frame. With extents (x, y), a node
    belongs to a row its footprint overlaps in y (a cube beside a standing block is in the block's
    row though their centres differ); without, to a row whose last centre is within `row_gap`."""
    if not positions:
        return []
    order = sorted(range(len(positions)), key=lambda i: positions[i][1])
    rows: list[list[int]] = [[order[0]]]
    top = _top(positions, extents, order[0])
    for i in order[1:]:
        if extents is not None:
            joins = positions[i][1] - extents[i][1] / 2 < top - OVERLAP_M
        else:
            joins = positions[i][1] - positions[rows[-1][-1]][1] < row_gap
        if joins:
            rows[-1].append(i)
            top = max(top, _top(positions, extents, i))
        else:
            rows.append([i])
            top = _top(positions, extents, i)
    places: dict[int, NodePlace] = {}
    for row, members in zip(row_names(len(rows)), rows):
        members = sorted(members, key=lambda i: positions[i][0])
        for side, i in zip(side_names(len(members)), members):
            places[i] = NodePlace(row, side)
    return [places[i] for i in range(len(positions))]


def _top(positions, extents, i: int) -> float:
    return positions[i][1] + (extents[i][1] / 2 if extents is not None else 0.0)


def places_from_layout(rows: Sequence[int]) -> list[NodePlace]:
    """Places of nodes given as row indices (0 = bottom) in left-to-right order within each row."""
    row_count = len(set(rows))
    ranks = {r: k for k, r in enumerate(sorted(set(rows)))}
    names = row_names(row_count)
    members: dict[int, list[int]] = {}
    for i, r in enumerate(rows):
        members.setdefault(r, []).append(i)
    out: dict[int, NodePlace] = {}
    for r, indices in members.items():
        for side, i in zip(side_names(len(indices)), indices):
            out[i] = NodePlace(names[ranks[r]], side)
    return [out[i] for i in range(len(rows))]


def structure_summary(leaves: Sequence[str | None], facts: DomainFacts) -> str:
    """The structure's colours by role: "floor blue; pillar red and wood; roof yellow"."""
    colours: dict[str, list[str]] = {}
    for leaf in leaves:
        role = facts.leaf_affordance(leaf) if leaf else None
        colour = facts.leaf_color.get(leaf) if leaf else None
        if role in ROLE_WORD and colour:
            seen = colours.setdefault(role, [])
            if colour not in seen:
                seen.append(colour)
    return "; ".join(f"{ROLE_WORD[role]} {' and '.join(colours[role])}" for role in ROLE_WORD if role in colours)


def compose(name: str, description: str, place: NodePlace | None = None, summary: str = "") -> str:
    head = f"{name}. {description}".strip()
    if place is None:
        return head
    return f"{head}{STRUCTURE_SEPARATOR}{place.row} row {place.side}{STRUCTURE_SEPARATOR}{summary}"


def split(context: str) -> tuple[str, str]:
    """(name and sentence, structure part) of a context; the structure part is "" when absent."""
    head, _, structure = context.partition(STRUCTURE_SEPARATOR)
    return head, structure


def read_leaf_and_sentence(context: str) -> tuple[str, str]:
    """"blue curve block. this is the roof | ..." -> ("blue_curve_block", "this is the roof")."""
    name, _, sentence = split(context)[0].partition(".")
    return name.strip().replace(" ", "_"), sentence.strip()


def read_place(context: str) -> NodePlace | None:
    """The node's place written in a context, None when the context has no structure part."""
    _, structure = split(context)
    words = structure.split(STRUCTURE_SEPARATOR)[0].split()  # "<row> row <side>"
    return NodePlace(words[0], words[-1]) if len(words) == 3 else None


def summary_by_role(context: str) -> dict[str, list[str]]:
    """Role -> colours of a context's structure summary ("floor blue and wood; pillar red")."""
    role_of = {word: role for role, word in ROLE_WORD.items()}
    _, structure = split(context)
    _, _, summary = structure.partition(STRUCTURE_SEPARATOR)
    out: dict[str, list[str]] = {}
    for part in summary.split(";"):
        tokens = part.split()
        if tokens and tokens[0] in role_of:
            out[role_of[tokens[0]]] = [t for t in tokens[1:] if t != "and"]
    return out


def summary_colours(context: str) -> set[str]:
    """The colours a context's structure summary names."""
    return {colour for colours in summary_by_role(context).values() for colour in colours}
