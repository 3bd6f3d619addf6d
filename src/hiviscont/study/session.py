"""Study sessions (shared/study/FORMAT.md): loading, validation, the nominal layout and the inventory.

A session replays one participant: a demonstration (node 0 is the origin marker, nodes 1..N are
placed relative to earlier nodes), one taught concept, one request and the objects the robot may
build it from. This module turns a session file into checked dataclasses and computes where the
simulated participant puts every object:

    p = p_ref + d * (extent_ref / 2 + extent_obj / 2 + 0.025 m)   per axis,

with d the relation's unit direction per axis and extents the footprints after yaw (the origin
marker has zero extent), in the task area's 2-D frame (x right, y top). hiviscont.workcell maps
that frame to the robot base frame.

A session is *invalid* (reported, never run) when its file is malformed, when its nominal
footprints overlap, or when its request is ambiguous given the inventory; see
``request_ambiguities`` for the conservative rule used for the latter.
"""

from __future__ import annotations

import math
import re
from collections import Counter
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import yaml

from hiviscont.study.geometry import (
    PLACEMENT_GAP_M,
    Footprint2D,
    domain_leaves,
    domain_spec,
    house_leaf_affordance,
    house_leaf_parts,
    leaf_size,
    overlap_depth,
    rotated_extent,
)
from hiviscont.domains.props import prop_types
from hiviscont.workcell import DEFAULT_WORKCELL, Workcell

# Unit direction (x, y) of each relation in the task frame (x right, y top).
RELATION_DIRECTIONS: dict[str, tuple[int, int]] = {
    "top": (0, 1),
    "bottom": (0, -1),
    "left": (-1, 0),
    "right": (1, 0),
    "top right": (1, 1),
    "top left": (-1, 1),
    "bottom right": (1, -1),
    "bottom left": (-1, -1),
}
# Footprints touching within this much are not an overlap (float noise of the layout sums).
LAYOUT_OVERLAP_TOLERANCE_M = 1e-6
# The inventory grid keeps objects this far inside the pick area's border.
INVENTORY_BORDER_MARGIN_M = 0.01
INVENTORY_MIN_GAP_M = 0.025
# Seeded jitter of inventory objects inside their grid cell (never eating into the minimum gap).
INVENTORY_MAX_JITTER_M = 0.005
# The close inventory: objects end to end in rows, this far apart along a row (touching, as far as
# a camera can tell, up to 5 mm); rows stay INVENTORY_MIN_GAP_M apart, where the fingers go.
CLOSE_GAP_RANGE_M = (0.0002, 0.005)
INVENTORY_LAYOUTS = ("spaced", "close")


class SessionFormatError(ValueError):
    """A session file that does not follow FORMAT.md (the message says what to fix)."""


@dataclass(frozen=True)
class Placement:
    reference: int
    relation: str
    yaw_deg: float = 0.0


@dataclass(frozen=True)
class DemonstrationStep:
    object_type: str
    place: Placement
    say: str


@dataclass(frozen=True)
class TeachSpec:
    object_type: str
    say: str


# What the scripted participant of a dialogue session says (sim_assets/study_repairs/FORMAT.md);
# {colour}, {object} and {place} are filled in.
DEFAULT_PHRASINGS: dict[str, str] = {
    "colour": "the {colour} one",
    "object": "the {object}",
    "place": "the {object} {place}",
    "any": "any of them",
    "skip": "skip it",
    "yes": "yes",
    "no": "no",
    "reject": "no, not that one",
}
PHRASING_FIELDS: dict[str, set[str]] = {"colour": {"colour"}, "object": {"object"}, "place": {"object", "place"}}


@dataclass(frozen=True)
class ParticipantSpec:
    """The scripted participant: how many sentences it may say beyond the request, its phrasings,
    and how it describes a demonstrated object the robot asks to be taught (node -> description)."""

    max_turns: int = 4
    say: dict[str, str] = field(default_factory=lambda: dict(DEFAULT_PHRASINGS))
    describe: dict[int, str] = field(default_factory=dict)


@dataclass(frozen=True)
class Session:
    id: str
    domain: str
    seed: int
    demonstration: tuple[DemonstrationStep, ...]
    teach: TeachSpec
    request_say: str
    inventory: tuple[str, ...]
    expected: tuple[str, ...]
    source: str = ""
    participant: ParticipantSpec | None = None  # dialogue sessions only

    @property
    def repair(self) -> bool:
        """A session written for the dialogue: its request may be ambiguous on purpose."""
        return self.participant is not None

    @property
    def node_count(self) -> int:
        return len(self.demonstration)


@dataclass(frozen=True)
class NominalNode:
    """Where the simulated participant puts one node (task frame; node 0 is the origin marker)."""

    index: int
    object_type: str  # "" for the origin marker
    reference: int
    relation: str
    x: float
    y: float
    yaw: float  # radians in the task frame; 0: length along x
    length: float
    width: float
    height: float

    @property
    def extent(self) -> tuple[float, float]:
        return rotated_extent(self.length, self.width, self.yaw)

    @property
    def footprint(self) -> Footprint2D:
        return Footprint2D(self.x, self.y, self.length, self.width, self.yaw)


@dataclass(frozen=True)
class SessionCheck:
    """The outcome of validating one session: valid when it has no problems."""

    session_id: str
    source: str
    problems: tuple[str, ...]
    warnings: tuple[str, ...] = ()

    @property
    def valid(self) -> bool:
        return not self.problems


@dataclass(frozen=True)
class LoadedSession:
    """One entry of a session file: the parsed session, or why it could not be parsed."""

    session_id: str
    source: str
    session: Session | None
    format_problems: tuple[str, ...] = ()


@dataclass(frozen=True)
class InventoryItem:
    """An object of the inventory on its grid cell in the pick area (robot base frame)."""

    name: str
    object_type: str
    x: float
    y: float
    z: float
    yaw: float  # radians about the vertical, base frame


@dataclass(frozen=True)
class SpawnPose:
    """A demonstration object's pose in the robot base frame."""

    name: str
    object_type: str
    x: float
    y: float
    z: float
    yaw: float


# ----------------------------------------------------------------------------------------- parsing

def _require(mapping: dict, key: str, where: str):
    if not isinstance(mapping, dict) or key not in mapping:
        raise SessionFormatError(f"{where}: missing `{key}`")
    return mapping[key]


def _text(value, where: str) -> str:
    if not isinstance(value, str) or not value.strip():
        raise SessionFormatError(f"{where}: expected non-empty text, got {value!r}")
    return value.strip()


def _leaf_list(value, where: str) -> tuple[str, ...]:
    if not isinstance(value, list) or not all(isinstance(item, str) for item in value):
        raise SessionFormatError(f"{where}: expected a list of object types")
    return tuple(item.strip() for item in value)


def parse_session(entry: dict, source: str = "") -> Session:
    """One session mapping (as loaded from YAML) -> Session; SessionFormatError if malformed."""
    if not isinstance(entry, dict):
        raise SessionFormatError(f"{source}: a session must be a mapping, got {type(entry).__name__}")
    session_id = str(_require(entry, "id", source or "session")).strip()
    where = f"{session_id}"
    domain = _text(_require(entry, "domain", where), f"{where}.domain")
    seed = entry.get("seed", 0)
    if isinstance(seed, bool) or not isinstance(seed, int):
        raise SessionFormatError(f"{where}.seed: expected an integer, got {seed!r}")
    raw_steps = _require(entry, "demonstration", where)
    if not isinstance(raw_steps, list) or not raw_steps:
        raise SessionFormatError(f"{where}.demonstration: expected a non-empty list of placements")
    steps = []
    for number, raw in enumerate(raw_steps, start=1):
        at = f"{where}.demonstration[node {number}]"
        place = _require(raw, "place", at)
        reference = _require(place, "reference", f"{at}.place")
        if isinstance(reference, bool) or not isinstance(reference, int):
            raise SessionFormatError(f"{at}.place.reference: expected a node index, got {reference!r}")
        relation = _require(place, "relation", f"{at}.place")
        if not isinstance(relation, str):
            raise SessionFormatError(f"{at}.place.relation: expected text, got {relation!r}")
        yaw = place.get("yaw", 0)
        if isinstance(yaw, bool) or not isinstance(yaw, (int, float)) or not math.isfinite(yaw):
            raise SessionFormatError(f"{at}.place.yaw: expected degrees, got {yaw!r}")
        steps.append(DemonstrationStep(
            object_type=_text(_require(raw, "object", at), f"{at}.object"),
            place=Placement(reference=reference, relation=" ".join(relation.split()).lower(),
                            yaw_deg=float(yaw)),
            say=_text(_require(raw, "say", at), f"{at}.say")))
    teach = _require(entry, "teach", where)
    request = _require(entry, "request", where)
    return Session(
        id=session_id,
        domain=domain,
        seed=int(seed),
        demonstration=tuple(steps),
        teach=TeachSpec(object_type=_text(_require(teach, "object", f"{where}.teach"), f"{where}.teach.object"),
                        say=_text(_require(teach, "say", f"{where}.teach"), f"{where}.teach.say")),
        request_say=_text(_require(request, "say", f"{where}.request"), f"{where}.request.say"),
        inventory=_leaf_list(_require(entry, "inventory", where), f"{where}.inventory"),
        expected=_leaf_list(_require(entry, "expected", where), f"{where}.expected"),
        source=source,
        participant=_participant(entry.get("participant"), f"{where}.participant"),
    )


def _participant(raw, where: str) -> ParticipantSpec | None:
    if raw is None:
        return None
    if not isinstance(raw, dict):
        raise SessionFormatError(f"{where}: expected a mapping (max_turns, say, describe)")
    unknown = sorted(set(raw) - {"max_turns", "say", "describe"})
    if unknown:
        raise SessionFormatError(f"{where}: unknown keys {unknown} (max_turns, say, describe)")
    turns = raw.get("max_turns", 4)
    if isinstance(turns, bool) or not isinstance(turns, int) or not 0 <= turns <= 20:
        raise SessionFormatError(f"{where}.max_turns: expected an integer 0..20, got {turns!r}")
    say = dict(DEFAULT_PHRASINGS)
    for key, text in (raw.get("say") or {}).items():
        if key not in DEFAULT_PHRASINGS:
            raise SessionFormatError(f"{where}.say: unknown phrasing {key!r} (one of {', '.join(DEFAULT_PHRASINGS)})")
        text = _text(text, f"{where}.say.{key}")
        needed = PHRASING_FIELDS.get(key, set())
        for name in needed:
            if "{" + name + "}" not in text:
                raise SessionFormatError(f"{where}.say.{key}: must contain {{{name}}}")
        try:
            text.format(**{name: "x" for name in needed})
        except (KeyError, IndexError, ValueError) as error:
            raise SessionFormatError(f"{where}.say.{key}: only {sorted(needed) or 'no'} fields may be used "
                                     f"({error})") from None
        say[key] = text
    describe = {}
    for node, text in (raw.get("describe") or {}).items():
        if isinstance(node, bool) or not isinstance(node, int):
            raise SessionFormatError(f"{where}.describe: keys are demonstration node numbers, got {node!r}")
        describe[node] = _text(text, f"{where}.describe.{node}")
    return ParticipantSpec(max_turns=turns, say=say, describe=describe)


def load_session_entries(paths: list[Path | str]) -> list[LoadedSession]:
    """Every session in the given files (one per file or a YAML list), malformed ones included."""
    loaded: list[LoadedSession] = []
    for path in paths:
        path = Path(path)
        files = sorted(path.glob("*.yaml")) + sorted(path.glob("*.yml")) if path.is_dir() else [path]
        for file in files:
            try:
                document = yaml.safe_load(file.read_text())
            except (OSError, yaml.YAMLError) as error:
                loaded.append(LoadedSession(file.stem, str(file), None, (f"cannot read: {error}",)))
                continue
            entries = document if isinstance(document, list) else [document]
            for position, entry in enumerate(entries):
                source = str(file) if len(entries) == 1 else f"{file}[{position}]"
                fallback_id = (str(entry.get("id")) if isinstance(entry, dict) and "id" in entry
                               else f"{file.stem}#{position}")
                try:
                    loaded.append(LoadedSession(fallback_id, source, parse_session(entry, source)))
                except SessionFormatError as error:
                    loaded.append(LoadedSession(fallback_id, source, None, (str(error),)))
    return loaded


def load_sessions(paths: list[Path | str]) -> list[Session]:
    """The sessions of the given files; raises SessionFormatError on the first malformed one."""
    sessions = []
    for entry in load_session_entries(paths):
        if entry.session is None:
            raise SessionFormatError("; ".join(entry.format_problems))
        sessions.append(entry.session)
    return sessions


# ----------------------------------------------------------------------------------------- layout

def place_relative(ref_xy: tuple[float, float], ref_extent: tuple[float, float],
                   obj_extent: tuple[float, float], relation: str,
                   gap: float = PLACEMENT_GAP_M) -> tuple[float, float]:
    """FORMAT.md's placement rule: p_ref + d * (extent_ref/2 + extent_obj/2 + gap) per axis."""
    dx, dy = RELATION_DIRECTIONS[relation]
    return (ref_xy[0] + dx * (ref_extent[0] / 2 + obj_extent[0] / 2 + gap),
            ref_xy[1] + dy * (ref_extent[1] / 2 + obj_extent[1] / 2 + gap))


def origin_node() -> NominalNode:
    return NominalNode(0, "", 0, "", 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)


def nominal_layout(session: Session) -> list[NominalNode]:
    """Nodes 0..N where the participant places them (task frame). Assumes a checked session."""
    nodes = [origin_node()]
    for index, step in enumerate(session.demonstration, start=1):
        length, width, height = leaf_size(session.domain, step.object_type)
        yaw = math.radians(step.place.yaw_deg)
        reference = nodes[step.place.reference]
        x, y = place_relative((reference.x, reference.y), reference.extent,
                              rotated_extent(length, width, yaw), step.place.relation)
        nodes.append(NominalNode(index, step.object_type, step.place.reference, step.place.relation,
                                 x, y, yaw, length, width, height))
    return nodes


def layout_overlaps(nodes: list[NominalNode],
                    tolerance: float = LAYOUT_OVERLAP_TOLERANCE_M) -> list[tuple[int, int, float]]:
    """Pairs of nodes (1..N) whose footprints overlap: (i, j, depth in metres)."""
    found = []
    objects = [node for node in nodes if node.index > 0]
    for position, first in enumerate(objects):
        for second in objects[position + 1:]:
            depth = overlap_depth(first.footprint, second.footprint)
            if depth > tolerance:
                found.append((first.index, second.index, depth))
    return found


def instance_name(text: str) -> str:
    """A simulator instance name: letters, digits and underscores only (safe in MJCF and ROS)."""
    return re.sub(r"[^A-Za-z0-9_]", "_", text)


def demonstration_spawn_poses(session: Session, workcell: Workcell = DEFAULT_WORKCELL) -> list[SpawnPose]:
    """Nodes 1..N in the robot base frame, resting on the table (z = half the height)."""
    poses = []
    for node in nominal_layout(session)[1:]:
        x, y = workcell.task_to_base(node.x, node.y)
        poses.append(SpawnPose(name=instance_name(f"node{node.index:02d}_{node.object_type}"),
                               object_type=node.object_type, x=x, y=y, z=node.height / 2,
                               yaw=workcell.yaw_task_to_base(node.yaw)))
    return poses


# -------------------------------------------------------------------------------------- inventory

def inventory_layout(session: Session, workcell: Workcell = DEFAULT_WORKCELL,
                     crosswise: bool | None = None) -> list[InventoryItem]:
    """The inventory on a seeded grid in the pick area, at least 0.025 m apart, all inside the area.

    Every object is turned the same way: lengthwise (yaw 0, its long side to the pick camera, as a
    person lays blocks out before a viewer) whenever some grid leaves the minimum gap that way,
    else crosswise (`crosswise` forces one or the other). Seen end-on, a curve block's arch is
    hidden and its stepped top is all that tells it from a block or a tile of its colour. Of the
    grids (columns x rows) that hold the inventory, the one with the widest smallest gap is used,
    so that the fingers have room; the session's seed chooses which cell each object gets and a
    small jitter inside its cell.
    """
    sizes = [leaf_size(session.domain, leaf) for leaf in session.inventory]
    count = len(sizes)
    if count == 0:
        return []
    (cx, cy), (sx, sy) = workcell.pick_area.centre_xy, workcell.pick_area.size_xy
    usable_x, usable_y = sx - 2 * INVENTORY_BORDER_MARGIN_M, sy - 2 * INVENTORY_BORDER_MARGIN_M
    grids = {}
    for yaw in (0.0, math.pi / 2):
        extents = [rotated_extent(length, width, yaw) for length, width, _ in sizes]
        max_ex, max_ey = max(e[0] for e in extents), max(e[1] for e in extents)
        for columns in range(1, count + 1):
            rows = math.ceil(count / columns)
            pitch_x, pitch_y = usable_x / columns, usable_y / rows
            gap = min(pitch_x - max_ex, pitch_y - max_ey)
            if yaw not in grids or gap > grids[yaw][0] + 1e-12:
                grids[yaw] = (gap, yaw, columns, rows, pitch_x, pitch_y, max_ex, max_ey)
    lengthwise, turned = grids[0.0], grids[math.pi / 2]
    if crosswise is None:
        best = lengthwise if lengthwise[0] >= INVENTORY_MIN_GAP_M else turned
    else:
        best = turned if crosswise else lengthwise
    gap, yaw, columns, rows, pitch_x, pitch_y, max_ex, max_ey = best
    if gap < INVENTORY_MIN_GAP_M:
        raise ValueError(f"{session.id}: {count} inventory objects do not fit in the pick area "
                         f"{sx:.2f} x {sy:.2f} m with {INVENTORY_MIN_GAP_M} m between them")
    rng = np.random.default_rng(session.seed)
    cells = rng.permutation(columns * rows)[:count]
    jitter_x = min(INVENTORY_MAX_JITTER_M, (pitch_x - max_ex - INVENTORY_MIN_GAP_M) / 2)
    jitter_y = min(INVENTORY_MAX_JITTER_M, (pitch_y - max_ey - INVENTORY_MIN_GAP_M) / 2)
    items = []
    for number, (leaf, (_, _, height), cell) in enumerate(zip(session.inventory, sizes, cells)):
        column, row = int(cell) % columns, int(cell) // columns
        x = cx - sx / 2 + INVENTORY_BORDER_MARGIN_M + (column + 0.5) * pitch_x
        y = cy - sy / 2 + INVENTORY_BORDER_MARGIN_M + (row + 0.5) * pitch_y
        x += float(rng.uniform(-jitter_x, jitter_x))
        y += float(rng.uniform(-jitter_y, jitter_y))
        items.append(InventoryItem(name=instance_name(f"inv{number:02d}_{leaf}"), object_type=leaf,
                                   x=x, y=y, z=height / 2, yaw=yaw))
    return items


def close_inventory_layout(session: Session, workcell: Workcell = DEFAULT_WORKCELL) -> list[InventoryItem]:
    """The inventory end to end in rows across the pick area, touching or up to 5 mm apart along
    a row (a person sliding blocks together on a table), the rows one finger gap apart: every
    object lengthwise (yaw 0), so the fingers close across the row, not between neighbours. The
    session's seed chooses the order and the gaps."""
    sizes = [leaf_size(session.domain, leaf) for leaf in session.inventory]
    if not sizes:
        return []
    (cx, cy), (sx, sy) = workcell.pick_area.centre_xy, workcell.pick_area.size_xy
    usable_x, usable_y = sx - 2 * INVENTORY_BORDER_MARGIN_M, sy - 2 * INVENTORY_BORDER_MARGIN_M
    rng = np.random.default_rng([session.seed, 5])
    rows: list[list[tuple[int, float]]] = [[]]  # (inventory index, gap before it)
    row_length = 0.0
    for index in (int(i) for i in rng.permutation(len(sizes))):
        gap = float(rng.uniform(*CLOSE_GAP_RANGE_M))
        length = sizes[index][0]
        if rows[-1] and row_length + gap + length > usable_x:
            rows.append([])
            row_length = 0.0
        if not rows[-1]:
            gap = 0.0
        rows[-1].append((index, gap))
        row_length += gap + length
    widths = [max(sizes[i][1] for i, _ in row) for row in rows]
    depth = sum(widths) + INVENTORY_MIN_GAP_M * (len(rows) - 1)
    if depth > usable_y:
        raise ValueError(f"{session.id}: {len(sizes)} inventory objects do not fit in the pick area "
                         f"{sx:.2f} x {sy:.2f} m in touching rows {INVENTORY_MIN_GAP_M} m apart")
    items: dict[int, InventoryItem] = {}  # by inventory index
    y = cy - depth / 2
    for row, width in zip(rows, widths):
        y += width / 2
        x = cx - (sum(gap + sizes[i][0] for i, gap in row)) / 2
        for index, gap in row:
            length, _, height = sizes[index]
            x += gap + length / 2
            leaf = session.inventory[index]
            items[index] = InventoryItem(name=instance_name(f"inv{index:02d}_{leaf}"), object_type=leaf,
                                         x=x, y=y, z=height / 2, yaw=0.0)
            x += length / 2
        y += width / 2 + INVENTORY_MIN_GAP_M
    return [items[index] for index in range(len(sizes))]


def teach_spawn_pose(session: Session, workcell: Workcell = DEFAULT_WORKCELL) -> SpawnPose:
    """The taught object alone in the middle of the pick area (the pick camera's view)."""
    _, _, height = leaf_size(session.domain, session.teach.object_type)
    x, y = workcell.pick_area.centre_xy
    return SpawnPose(name=instance_name(f"teach_{session.teach.object_type}"), object_type=session.teach.object_type,
                     x=x, y=y, z=height / 2, yaw=0.0)


# ------------------------------------------------------------------------------------- validation

def _phrase(identifier: str) -> str:
    return identifier.replace("_", " ")


def _words(text: str) -> str:
    return " " + " ".join(re.findall(r"[a-z]+", text.lower())) + " "


def _shape_words(shape: str) -> set[str]:
    return set(shape.split("_"))


def request_ambiguities(session: Session) -> list[str]:
    """Why the request is ambiguous given the inventory (empty: not ambiguous). House domain only.

    Conservative rule (it only flags what no reading of the request could settle): for each node
    the request changes (expected type != demonstrated type), the inventory must not hold another
    type, other than the demonstrated one, with the *same* colour and affordance as the expected
    type (e.g. green_square_tile beside green_square_block for "a green floor"), unless the
    request says a word of the expected shape that the rival's shape lacks ("tile", "block",
    "square", "curve", ..., plurals included). Colour and affordance are everything else a request
    can speak of, so two such types cannot be told apart by it.
    """
    if session.domain != "house":
        return []
    said = set(_words(session.request_say).split())
    said |= {word[:-1] for word in said if word.endswith("s")}
    problems = []
    seen: set[tuple[str, str]] = set()
    for index, (shown, wanted) in enumerate(zip((s.object_type for s in session.demonstration),
                                                session.expected), start=1):
        if shown == wanted:
            continue
        colour, shape = house_leaf_parts(wanted)
        affordance = house_leaf_affordance(wanted)
        rivals = sorted({leaf for leaf in session.inventory
                         if leaf not in (wanted, shown) and house_leaf_parts(leaf)[0] == colour
                         and house_leaf_affordance(leaf) == affordance})
        for rival in rivals:
            if (_shape_words(shape) - _shape_words(house_leaf_parts(rival)[1])) & said:
                continue  # the request names what sets the wanted shape apart
            if (wanted, rival) not in seen:
                seen.add((wanted, rival))
                problems.append(f"ambiguous request: node {index} should become {wanted}, but the "
                                f"inventory also holds {rival} ({colour}, {affordance}) and the "
                                f"request does not say which")
    return problems


def check_session(session: Session, workcell: Workcell = DEFAULT_WORKCELL, inventory: str = "spaced") -> SessionCheck:
    """Validate a parsed session: vocabulary, references, relations, teaching, inventory, layout."""
    problems: list[str] = []
    warnings: list[str] = []
    try:
        leaves = set(domain_leaves(session.domain))
    except KeyError as error:
        return SessionCheck(session.id, session.source, (str(error.args[0]),))
    spec = domain_spec()[session.domain]
    for index, step in enumerate(session.demonstration, start=1):
        if step.object_type not in leaves:
            problems.append(f"node {index}: unknown {session.domain} leaf {step.object_type!r}")
        if not 0 <= step.place.reference < index:
            problems.append(f"node {index}: reference {step.place.reference} is not an earlier node "
                            f"(0..{index - 1})")
        if step.place.relation not in RELATION_DIRECTIONS:
            problems.append(f"node {index}: unknown relation {step.place.relation!r} "
                            f"(one of: {', '.join(RELATION_DIRECTIONS)})")
    teach = session.teach.object_type
    if teach not in leaves:
        problems.append(f"teach: unknown {session.domain} leaf {teach!r}")
    elif "study_novel" in spec and teach not in spec["study_novel"]:
        problems.append(f"teach: {teach} is not a study_novel concept of {session.domain} "
                        f"({', '.join(spec['study_novel'])})")
    for leaf in sorted(set(session.inventory) - leaves - set(prop_types())):
        problems.append(f"inventory: unknown {session.domain} leaf {leaf!r} (nor a clutter prop)")
    for leaf in sorted(set(session.expected) - leaves):
        problems.append(f"expected: unknown {session.domain} leaf {leaf!r}")
    if len(session.expected) != session.node_count:
        problems.append(f"expected lists {len(session.expected)} types for {session.node_count} nodes")
    missing = Counter(session.expected) - Counter(session.inventory)
    if missing:
        problems.append("inventory does not cover expected: missing "
                        + ", ".join(f"{count} x {leaf}" for leaf, count in sorted(missing.items())))
    if problems:
        return SessionCheck(session.id, session.source, tuple(problems), tuple(warnings))

    nodes = nominal_layout(session)
    for first, second, depth in layout_overlaps(nodes):
        problems.append(f"nominal layout: nodes {first} and {second} overlap by {depth * 1000:.1f} mm")
    for node in nodes[1:]:
        bx, by = workcell.task_to_base(node.x, node.y)
        if not workcell.task_area.contains(bx, by):
            warnings.append(f"node {node.index} lies outside the task area (task frame "
                            f"{node.x:.3f}, {node.y:.3f} m)")
    # a dialogue session is ambiguous on purpose: the participant settles it when asked
    (warnings if session.repair else problems).extend(request_ambiguities(session))
    try:
        layout_inventory(session, workcell, inventory)
    except ValueError as error:
        problems.append(str(error))
    return SessionCheck(session.id, session.source, tuple(problems), tuple(warnings))


def check_entry(entry: LoadedSession, workcell: Workcell = DEFAULT_WORKCELL, inventory: str = "spaced") -> SessionCheck:
    if entry.session is None:
        return SessionCheck(entry.session_id, entry.source, entry.format_problems)
    return check_session(entry.session, workcell, inventory)


def duplicate_ids(entries: list[LoadedSession]) -> list[str]:
    counts = Counter(entry.session_id for entry in entries)
    return sorted(session_id for session_id, count in counts.items() if count > 1)


@dataclass
class SessionPlan:
    """Everything the runner needs for one checked session, in the robot base frame."""

    session: Session
    nodes: list[NominalNode]
    demonstration: list[SpawnPose]
    teach: SpawnPose
    inventory: list[InventoryItem] = field(default_factory=list)


def layout_inventory(session: Session, workcell: Workcell = DEFAULT_WORKCELL,
                     inventory: str = "spaced") -> list[InventoryItem]:
    """The inventory as FORMAT.md lays it out ("spaced": a grid at least 0.025 m apart) or
    touching in rows ("close")."""
    if inventory == "spaced":
        return inventory_layout(session, workcell)
    if inventory == "close":
        return close_inventory_layout(session, workcell)
    raise ValueError(f"inventory layout must be one of {', '.join(INVENTORY_LAYOUTS)}, not {inventory!r}")


def plan_session(session: Session, workcell: Workcell = DEFAULT_WORKCELL, inventory: str = "spaced") -> SessionPlan:
    return SessionPlan(session=session, nodes=nominal_layout(session),
                       demonstration=demonstration_spawn_poses(session, workcell),
                       teach=teach_spawn_pose(session, workcell),
                       inventory=layout_inventory(session, workcell, inventory))
