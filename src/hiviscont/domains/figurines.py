"""Procedural MuJoCo figurines for the 22 animals and plants of the zoo domain.

Each figurine is built from primitive geoms (ellipsoids, capsules, cylinders, boxes, spheres) in
a design frame measured in centimetres: x forward (the head), y left, z up, the ground at z = 0.
The builder then scales it uniformly so the design's nominal extent (each part's bounding box
turned with it, which over-reaches for a turned ellipsoid or cylinder) is the figurine's target
size (4-8 cm), and moves the body frame to the centre of the exact bounding box of its geoms, the
convention of hiviscont.domains.blocks: a figurine resting on the table at yaw psi has position
(x, y, h/2), and size_xyz is that exact box.

What makes each one recognisable at camera resolution is its body plan and colours, plus a few
marks: stacked thin rings for the zebra's and tiger's stripes, embedded spheres for leopard,
giraffe and cow spots, the giraffe's neck, the elephant's trunk and ears, horns, manes, fins,
flukes and tails. Decorative geoms (spots, stripes, eyes) do not collide, so the contact model
only sees the coarse shape.

Geoms of instance N are named "N/<part>" and the body is named N, as for blocks.
"""

from __future__ import annotations

import functools
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

FIGURINE_DENSITY = 500.0  # painted plastic / wood toys, light enough for the gripper
FIGURINE_FRICTION = (1.0, 0.02, 0.0001)
FIGURINE_CONDIM = 4
CM = 0.01

Vec = tuple[float, float, float]
RGBA = tuple[float, float, float, float]


def rgb(r: float, g: float, b: float) -> RGBA:
    return (r, g, b, 1.0)


BLACK = rgb(0.05, 0.05, 0.05)
WHITE = rgb(0.95, 0.95, 0.93)
IVORY = rgb(0.92, 0.88, 0.76)
PINK = rgb(0.95, 0.62, 0.65)


@dataclass(frozen=True)
class Part:
    """One geom in the design frame (cm). size follows MuJoCo's per-type meaning."""

    name: str
    kind: str  # box | sphere | ellipsoid | capsule | cylinder
    size: tuple[float, ...]
    pos: Vec
    quat: tuple[float, float, float, float]
    rgba: RGBA
    collides: bool

    def local_half_extent(self) -> np.ndarray:
        s = self.size
        if self.kind == "sphere":
            return np.array([s[0]] * 3)
        if self.kind in ("box", "ellipsoid"):
            return np.array(s[:3])
        if self.kind == "capsule":
            return np.array([s[0], s[0], s[1] + s[0]])
        if self.kind == "cylinder":
            return np.array([s[0], s[0], s[1]])
        raise ValueError(self.kind)

    def aabb(self) -> tuple[np.ndarray, np.ndarray]:
        """The box of the part's local box turned with it (an upper bound on its extent)."""
        rot = _quat_to_mat(self.quat)
        half = np.abs(rot) @ self.local_half_extent()
        centre = np.array(self.pos)
        return centre - half, centre + half

    def exact_aabb(self) -> tuple[np.ndarray, np.ndarray]:
        """The tight axis-aligned box of the geom itself."""
        rot, s, centre = _quat_to_mat(self.quat), self.size, np.array(self.pos)
        half = geom_half_extents(self.kind, s, rot)
        return centre - half, centre + half


def geom_half_extents(kind: str, size, rot: np.ndarray) -> np.ndarray:
    """Half extents along the frame's axes of a MuJoCo primitive turned by rot (size as in MJCF)."""
    axis = rot[:, 2]
    if kind == "sphere":
        return np.full(3, float(size[0]))
    if kind == "box":
        return np.abs(rot) @ np.asarray(size[:3], float)
    if kind == "ellipsoid":
        return np.sqrt((rot * np.asarray(size[:3], float)) ** 2 @ np.ones(3))
    if kind == "capsule":
        return np.abs(axis) * size[1] + size[0]
    if kind == "cylinder":
        return np.abs(axis) * size[1] + size[0] * np.sqrt(np.clip(1.0 - axis ** 2, 0.0, 1.0))
    raise ValueError(kind)


def _quat_to_mat(q: tuple[float, float, float, float]) -> np.ndarray:
    w, x, y, z = q
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
        [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
        [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
    ])


def _quat_from_z(direction: np.ndarray) -> tuple[float, float, float, float]:
    """Rotation taking +z onto `direction`."""
    d = direction / np.linalg.norm(direction)
    z = np.array([0.0, 0.0, 1.0])
    axis = np.cross(z, d)
    s = np.linalg.norm(axis)
    c = float(np.dot(z, d))
    if s < 1e-9:
        return (1.0, 0.0, 0.0, 0.0) if c > 0 else (0.0, 1.0, 0.0, 0.0)
    axis = axis / s
    angle = np.arctan2(s, c)
    return (float(np.cos(angle / 2)), *(float(v) for v in axis * np.sin(angle / 2)))


def _quat_euler(roll: float = 0.0, pitch: float = 0.0, yaw: float = 0.0) -> tuple[float, float, float, float]:
    """Degrees, applied as yaw(z) * pitch(y) * roll(x)."""
    r, p, y = np.radians([roll, pitch, yaw]) / 2
    cr, sr, cp, sp, cy, sy = np.cos(r), np.sin(r), np.cos(p), np.sin(p), np.cos(y), np.sin(y)
    return (float(cr * cp * cy + sr * sp * sy), float(sr * cp * cy - cr * sp * sy),
            float(cr * sp * cy + sr * cp * sy), float(cr * cp * sy - sr * sp * cy))


@dataclass
class Figure:
    """Accumulates parts of one figurine in the design frame."""

    parts: list[Part] = field(default_factory=list)

    def _add(self, kind: str, size, pos, quat, rgba, collides: bool, name: str | None) -> None:
        label = name or f"{kind[:2]}{len(self.parts):03d}"
        self.parts.append(Part(label, kind, tuple(float(v) for v in size),
                               tuple(float(v) for v in pos), quat, rgba, collides))

    def ellipsoid(self, pos, radii, rgba, euler=(0, 0, 0), collides=True, name=None) -> None:
        self._add("ellipsoid", radii, pos, _quat_euler(*euler), rgba, collides, name)

    def sphere(self, pos, radius, rgba, collides=True, name=None) -> None:
        self._add("sphere", (radius,), pos, (1.0, 0.0, 0.0, 0.0), rgba, collides, name)

    def box(self, pos, half, rgba, euler=(0, 0, 0), collides=True, name=None) -> None:
        self._add("box", half, pos, _quat_euler(*euler), rgba, collides, name)

    def _segment(self, kind, p0, p1, radius, rgba, collides, name) -> None:
        a, b = np.array(p0, float), np.array(p1, float)
        half_len = np.linalg.norm(b - a) / 2
        self._add(kind, (radius, max(half_len, 1e-4)), (a + b) / 2, _quat_from_z(b - a), rgba, collides, name)

    def capsule(self, p0, p1, radius, rgba, collides=True, name=None) -> None:
        self._segment("capsule", p0, p1, radius, rgba, collides, name)

    def cylinder(self, p0, p1, radius, rgba, collides=True, name=None) -> None:
        self._segment("cylinder", p0, p1, radius, rgba, collides, name)

    def chain(self, points, radii, rgba, collides=True) -> None:
        """Capsules through a polyline, radius per segment (tails, trunks, necks)."""
        for (p0, p1), r in zip(zip(points, points[1:]), radii):
            self.capsule(p0, p1, r, rgba, collides)

    # ---- marks on an axis-aligned ellipsoid (body centre c, radii r)
    def spots(self, centre, radii, rgba, count, radius, seed, inset=0.55,
              theta_range=(-0.35, 1.0), x_range=(-0.85, 0.85)) -> None:
        """Spheres sunk into the ellipsoid's surface: round patches (leopard, giraffe, cow)."""
        rng = np.random.default_rng(seed)
        c, r = np.array(centre, float), np.array(radii, float)
        for _ in range(count):
            u = rng.uniform(*x_range)
            # angle around the x axis: 0 = +y side, pi/2 = top; sample both flanks and the back
            theta = rng.uniform(theta_range[0], theta_range[1]) * np.pi / 2
            side = rng.choice([-1.0, 1.0])
            ring = np.sqrt(max(1e-6, 1 - u * u))
            local = np.array([u, side * ring * np.cos(theta), ring * np.sin(theta)])
            point = c + local * r
            normal = local / r
            normal /= np.linalg.norm(normal)
            self.sphere(point - normal * radius * inset, radius * rng.uniform(0.75, 1.2), rgba,
                        collides=False)

    def stripes(self, centre, radii, rgba, xs, thickness, grow=1.04, tilt=0.0) -> None:
        """Thin ellipsoid slices across the body at positions xs (fractions of the x radius)."""
        c, r = np.array(centre, float), np.array(radii, float)
        for u in xs:
            ring = np.sqrt(max(1e-6, 1 - u * u))
            self.ellipsoid((c[0] + u * r[0], c[1], c[2]),
                           (thickness, r[1] * ring * grow, r[2] * ring * grow), rgba,
                           euler=(0, tilt, 0), collides=False)

    def leg_rings(self, p0, p1, radius, rgba, fractions, thickness) -> None:
        """Stripes around a vertical leg: short cylinders slightly wider than the leg."""
        a, b = np.array(p0, float), np.array(p1, float)
        for f in fractions:
            m = a + (b - a) * f
            d = (b - a) / np.linalg.norm(b - a) * thickness
            self.cylinder(m - d, m + d, radius * 1.12, rgba, collides=False)

    def eyes(self, x, y, z, radius=0.14) -> None:
        self.sphere((x, y, z), radius, BLACK, collides=False)
        self.sphere((x, -y, z), radius, BLACK, collides=False)


@dataclass(frozen=True)
class FigurineModel:
    """A scaled figurine: geoms in the body frame (metres) centred on the bounding box."""

    leaf: str
    parts: tuple[Part, ...]
    size_xyz: tuple[float, float, float]  # bounding box (length x, width y, height z), metres


def _quadruped_legs(f: Figure, xs, ys, top, radius, rgba, hoof=None, hoof_h=0.0, cyl=False) -> list:
    legs = []
    for x in xs:
        for y in ys:
            p0, p1 = (x, y, top), (x, y, radius if not cyl else 0.0)
            (f.cylinder if cyl else f.capsule)(p0, p1, radius, rgba)
            legs.append((p0, p1))
            if hoof is not None:
                f.cylinder((x, y, 0.0), (x, y, hoof_h), radius * 1.05, hoof, collides=False)
    return legs


# ------------------------------------------------------------------ land animals
def _bear(f: Figure) -> None:
    fur, muzzle = rgb(0.36, 0.21, 0.10), rgb(0.62, 0.45, 0.30)
    f.ellipsoid((0, 0, 2.5), (2.6, 1.5, 1.5), fur)
    f.sphere((0.9, 0, 3.4), 1.25, fur)  # shoulder hump
    _quadruped_legs(f, (1.5, -1.6), (0.85, -0.85), 1.8, 0.6, fur)
    f.sphere((2.9, 0, 3.4), 1.1, fur)
    f.ellipsoid((3.9, 0, 3.15), (0.75, 0.55, 0.48), muzzle)
    f.sphere((4.6, 0, 3.3), 0.22, BLACK, collides=False)
    f.sphere((2.55, 0.75, 4.35), 0.38, fur)
    f.sphere((2.55, -0.75, 4.35), 0.38, fur)
    f.eyes(3.75, 0.45, 3.75)
    f.sphere((-2.6, 0, 2.8), 0.35, fur)


def _cow(f: Figure) -> None:
    body_c, body_r = (0, 0, 3.4), (2.7, 1.3, 1.3)
    f.ellipsoid(body_c, body_r, WHITE)
    f.spots(body_c, body_r, BLACK, count=9, radius=0.75, seed=11, inset=0.62)
    _quadruped_legs(f, (1.8, -1.8), (0.7, -0.7), 2.7, 0.38, WHITE, hoof=BLACK, hoof_h=0.35)
    f.ellipsoid((3.2, 0, 4.3), (1.0, 0.62, 0.66), WHITE, euler=(0, 25, 0))
    f.sphere((3.1, 0.3, 4.75), 0.35, BLACK, collides=False)
    f.ellipsoid((4.05, 0, 3.95), (0.5, 0.55, 0.45), PINK)
    f.capsule((3.0, 0.5, 4.95), (2.9, 1.05, 5.45), 0.12, IVORY)
    f.capsule((3.0, -0.5, 4.95), (2.9, -1.05, 5.45), 0.12, IVORY)
    f.ellipsoid((2.8, 0.8, 4.6), (0.2, 0.45, 0.18), WHITE, collides=False)
    f.ellipsoid((2.8, -0.8, 4.6), (0.2, 0.45, 0.18), WHITE, collides=False)
    f.eyes(3.75, 0.5, 4.55)
    f.sphere((-1.0, 0, 2.2), 0.5, PINK, collides=False)
    f.capsule((-2.6, 0, 4.0), (-2.9, 0, 2.2), 0.1, WHITE)
    f.sphere((-2.9, 0, 2.0), 0.25, BLACK, collides=False)


def _elephant(f: Figure) -> None:
    grey, ear = rgb(0.58, 0.58, 0.61), rgb(0.70, 0.58, 0.60)
    f.ellipsoid((0, 0, 3.6), (2.6, 1.6, 1.7), grey)
    _quadruped_legs(f, (1.5, -1.5), (0.85, -0.85), 3.0, 0.62, grey, cyl=True)
    f.sphere((2.6, 0, 4.6), 1.3, grey)
    for side in (1, -1):
        f.ellipsoid((2.1, side * 1.3, 4.5), (1.05, 0.16, 1.3), grey, euler=(0, 0, side * 20))
        f.ellipsoid((2.12, side * 1.42, 4.5), (0.85, 0.05, 1.05), ear, euler=(0, 0, side * 20),
                    collides=False)
        f.capsule((3.5, side * 0.55, 3.9), (4.3, side * 0.6, 3.3), 0.16, IVORY)
    f.chain([(3.6, 0, 4.4), (4.1, 0, 3.3), (4.25, 0, 2.2), (4.6, 0, 1.3)], (0.5, 0.4, 0.3), grey)
    f.eyes(3.45, 0.75, 5.0, 0.15)
    f.capsule((-2.5, 0, 4.0), (-2.9, 0, 2.4), 0.12, grey)


def _giraffe(f: Figure) -> None:
    coat, spot = rgb(0.95, 0.78, 0.38), rgb(0.50, 0.26, 0.08)
    body_c, body_r = (0, 0, 4.0), (1.8, 0.8, 0.9)
    f.ellipsoid(body_c, body_r, coat)
    f.spots(body_c, body_r, spot, count=16, radius=0.36, seed=5, inset=0.55)
    legs = _quadruped_legs(f, (1.2, -1.2), (0.45, -0.45), 3.6, 0.24, coat, hoof=spot, hoof_h=0.3)
    for p0, p1 in legs:
        f.leg_rings(p0, p1, 0.24, spot, (0.15, 0.38), 0.12)
    neck0, neck1 = np.array((1.3, 0, 4.4)), np.array((2.3, 0, 7.6))
    f.capsule(neck0, neck1, 0.42, coat)
    for t in (0.15, 0.4, 0.65, 0.88):  # patches along the neck
        p = neck0 + (neck1 - neck0) * t
        for side in (1, -1):
            f.sphere((p[0] - 0.1, side * 0.3, p[2]), 0.22, spot, collides=False)
    f.box((1.85, 0, 6.0), (0.08, 0.06, 1.7), spot, euler=(0, 17, 0), collides=False)  # mane
    f.ellipsoid((2.85, 0, 7.75), (0.78, 0.36, 0.38), coat, euler=(0, 25, 0))
    f.sphere((3.5, 0, 7.45), 0.26, rgb(0.55, 0.38, 0.2), collides=False)
    for side in (1, -1):
        f.capsule((2.45, side * 0.2, 8.05), (2.4, side * 0.25, 8.55), 0.08, spot)
        f.sphere((2.4, side * 0.25, 8.6), 0.13, spot, collides=False)
        f.ellipsoid((2.3, side * 0.45, 8.0), (0.12, 0.3, 0.1), coat, collides=False)
    f.eyes(2.95, 0.33, 7.95, 0.1)
    f.capsule((-1.7, 0, 4.3), (-2.0, 0, 2.8), 0.08, coat)
    f.sphere((-2.02, 0, 2.7), 0.16, spot, collides=False)


def _gorilla(f: Figure) -> None:
    fur, face, silver = rgb(0.11, 0.11, 0.12), rgb(0.45, 0.38, 0.34), rgb(0.66, 0.66, 0.68)
    f.ellipsoid((0.2, 0, 3.3), (1.9, 1.45, 1.5), fur, euler=(0, -28, 0))
    f.ellipsoid((-0.5, 0, 3.85), (1.2, 1.0, 0.6), silver, euler=(0, -20, 0), collides=False)
    for side in (1, -1):
        f.capsule((1.3, side * 1.25, 4.2), (1.7, side * 1.35, 0.55), 0.55, fur)  # long arms
        f.sphere((1.8, side * 1.35, 0.5), 0.5, face)
        f.capsule((-1.3, side * 0.95, 2.6), (-1.0, side * 1.05, 0.45), 0.55, fur)
        f.ellipsoid((-0.85, side * 1.05, 0.25), (0.6, 0.35, 0.25), face)
    f.sphere((1.9, 0, 5.1), 0.95, fur)
    f.ellipsoid((2.55, 0, 4.9), (0.5, 0.62, 0.55), face)
    f.box((2.55, 0, 5.5), (0.3, 0.55, 0.14), fur, collides=False)  # brow ridge
    f.sphere((1.75, 0, 6.0), 0.5, fur, collides=False)  # crest
    f.eyes(2.95, 0.28, 5.25, 0.11)
    f.ellipsoid((1.45, 0, 3.6), (0.35, 0.8, 0.8), face, collides=False)  # chest


def _hippo(f: Figure) -> None:
    skin, belly = rgb(0.55, 0.42, 0.52), rgb(0.86, 0.62, 0.66)
    f.ellipsoid((0, 0, 2.3), (2.8, 1.65, 1.5), skin)
    f.ellipsoid((0, 0, 1.55), (2.3, 1.3, 0.8), belly, collides=False)
    _quadruped_legs(f, (1.7, -1.7), (0.95, -0.95), 1.4, 0.58, skin, cyl=True)
    f.ellipsoid((3.0, 0, 2.6), (1.3, 1.15, 0.95), skin)
    f.ellipsoid((3.95, 0, 2.3), (0.85, 1.3, 0.8), skin)
    f.ellipsoid((4.25, 0, 1.9), (0.6, 1.15, 0.22), belly, collides=False)  # mouth
    for side in (1, -1):
        f.sphere((4.35, side * 0.45, 2.95), 0.25, skin)
        f.sphere((4.52, side * 0.45, 3.1), 0.1, BLACK, collides=False)
        f.sphere((2.85, side * 0.6, 3.45), 0.32, skin)
        f.sphere((3.02, side * 0.68, 3.6), 0.14, BLACK, collides=False)
        f.sphere((2.35, side * 0.7, 3.55), 0.22, skin)
    f.capsule((-2.8, 0, 2.6), (-3.15, 0, 2.1), 0.12, skin)


def _horse_like(f: Figure, coat: RGBA, mane: RGBA, muzzle: RGBA, stripes: RGBA | None) -> None:
    body_c, body_r = (0, 0, 4.2), (2.3, 0.85, 1.0)
    f.ellipsoid(body_c, body_r, coat)
    legs = _quadruped_legs(f, (1.5, -1.5), (0.45, -0.45), 3.7, 0.28, coat, hoof=BLACK, hoof_h=0.35)
    neck0, neck1 = (1.6, 0, 4.6), (2.6, 0, 6.3)
    f.capsule(neck0, neck1, 0.55, coat)
    f.ellipsoid((3.25, 0, 6.1), (1.15, 0.4, 0.46), coat, euler=(0, 40, 0))
    f.ellipsoid((3.9, 0, 5.45), (0.42, 0.4, 0.4), muzzle, euler=(0, 40, 0))
    f.box((2.05, 0, 5.75), (0.16, 0.1, 1.05), mane, euler=(0, 31, 0))
    for side in (1, -1):
        f.capsule((2.6, side * 0.22, 6.75), (2.5, side * 0.28, 7.25), 0.1, coat)
    f.eyes(3.15, 0.38, 6.4, 0.11)
    f.chain([(-2.2, 0, 4.7), (-2.6, 0, 3.8), (-2.75, 0, 2.6)], (0.22, 0.18), mane)
    if stripes is not None:
        xs = np.linspace(-0.85, 0.8, 13)
        f.stripes(body_c, body_r, stripes, xs, thickness=0.09, grow=1.03, tilt=-12)
        for p0, p1 in legs:
            f.leg_rings(p0, p1, 0.28, stripes, (0.3, 0.45, 0.6, 0.75), 0.09)
        a, b = np.array(neck0), np.array(neck1)
        for t in (0.2, 0.4, 0.6, 0.8):
            m = a + (b - a) * t
            f.ellipsoid(m, (0.08, 0.58, 0.58), stripes, euler=(0, 30, 0), collides=False)


def _horse(f: Figure) -> None:
    _horse_like(f, rgb(0.55, 0.29, 0.12), rgb(0.13, 0.07, 0.04), rgb(0.40, 0.22, 0.10), None)


def _zebra(f: Figure) -> None:
    _horse_like(f, WHITE, BLACK, BLACK, BLACK)


def _cat(f: Figure, coat: RGBA, body_r: Vec, tail_pts, head_r: float) -> Vec:
    """Big-cat body: slim ellipsoid, four legs, round head, long tail. Returns the body centre."""
    body_c = (0.0, 0.0, 3.1)
    f.ellipsoid(body_c, body_r, coat)
    _quadruped_legs(f, (body_r[0] * 0.62, -body_r[0] * 0.62), (0.45, -0.45), 2.6, 0.3, coat)
    head = (body_r[0] + 0.4, 0.0, 3.85)
    f.sphere(head, head_r, coat)
    f.ellipsoid((head[0] + head_r * 0.75, 0, 3.6), (0.45, 0.42, 0.35), rgb(0.95, 0.88, 0.75))
    f.sphere((head[0] + head_r * 0.75 + 0.42, 0, 3.75), 0.13, BLACK, collides=False)
    for side in (1, -1):
        f.sphere((head[0] - 0.15, side * 0.5, 3.85 + head_r * 0.85), 0.22, coat)
    f.eyes(head[0] + head_r * 0.7, 0.32, 4.05, 0.1)
    f.chain(tail_pts, (0.17,) * (len(tail_pts) - 1), coat)
    return body_c


def _lion(f: Figure) -> None:
    coat, mane = rgb(0.86, 0.64, 0.32), rgb(0.52, 0.26, 0.07)
    _cat(f, coat, (2.4, 0.95, 1.0), [(-2.3, 0, 3.6), (-3.2, 0, 2.8), (-3.6, 0, 2.2)], 0.85)
    # the mane: a thick ruff around the face (wider than deep), so the face shows from the side
    f.ellipsoid((2.2, 0, 4.0), (0.85, 1.35, 1.4), mane)
    f.ellipsoid((1.7, 0, 3.9), (0.6, 1.0, 1.1), mane, collides=False)  # down onto the chest
    f.sphere((-3.65, 0, 2.05), 0.3, mane, collides=False)


def _leopard(f: Figure) -> None:
    coat, spot = rgb(0.93, 0.74, 0.38), rgb(0.08, 0.06, 0.04)
    body_r = (2.4, 0.75, 0.8)
    tail = [(-2.3, 0, 3.3), (-3.4, 0, 2.5), (-4.2, 0, 2.2), (-4.7, 0, 2.8)]
    body_c = _cat(f, coat, body_r, tail, 0.72)
    f.spots(body_c, body_r, spot, count=34, radius=0.2, seed=3, inset=0.5, theta_range=(-0.4, 1.0))
    for (x0, _, z0), (x1, _, z1) in zip(tail, tail[1:]):
        for t in (0.3, 0.75):
            f.sphere((x0 + (x1 - x0) * t, 0.0, z0 + (z1 - z0) * t + 0.12), 0.1, spot, collides=False)
    f.spots((3.2, 0, 3.85), (0.72, 0.72, 0.72), spot, count=6, radius=0.1, seed=4, inset=0.4,
            x_range=(-0.6, 0.3))


def _tiger(f: Figure) -> None:
    coat, stripe = rgb(0.96, 0.48, 0.08), BLACK
    body_r = (2.6, 0.95, 0.98)
    tail = [(-2.5, 0, 3.5), (-3.5, 0, 2.6), (-4.1, 0, 2.3)]
    body_c = _cat(f, coat, body_r, tail, 0.85)
    f.ellipsoid((0.3, 0, 2.4), (1.9, 0.6, 0.35), WHITE, collides=False)  # pale belly
    f.stripes(body_c, body_r, stripe, np.linspace(-0.85, 0.7, 10), thickness=0.07, grow=1.03, tilt=18)
    for (x0, _, z0), (x1, _, z1) in zip(tail, tail[1:]):
        a, b = np.array((x0, 0, z0)), np.array((x1, 0, z1))
        for t in (0.25, 0.6, 0.95):
            m = a + (b - a) * t
            d = (b - a) / np.linalg.norm(b - a) * 0.06
            f.cylinder(m - d, m + d, 0.2, stripe, collides=False)
    head = np.array((3.0, 0, 3.85))
    for dz in (0.45, 0.65):
        f.ellipsoid((head[0] - 0.1, 0, head[2] + dz), (0.06, 0.45, 0.12), stripe, collides=False)


def _pig(f: Figure) -> None:
    skin, snout = rgb(0.98, 0.70, 0.73), rgb(0.90, 0.50, 0.58)
    f.ellipsoid((0, 0, 2.3), (2.2, 1.35, 1.25), skin)
    _quadruped_legs(f, (1.3, -1.3), (0.7, -0.7), 1.4, 0.36, skin, cyl=True, hoof=rgb(0.35, 0.2, 0.2),
                    hoof_h=0.3)
    f.sphere((2.2, 0, 2.75), 0.95, skin)
    f.cylinder((2.95, 0, 2.6), (3.5, 0, 2.6), 0.45, snout)
    for side in (1, -1):
        f.sphere((3.5, side * 0.18, 2.62), 0.1, BLACK, collides=False)
        f.ellipsoid((2.2, side * 0.55, 3.65), (0.4, 0.3, 0.08), skin, euler=(side * 20, -35, 0))
    f.eyes(2.85, 0.42, 3.1, 0.11)
    for k in range(7):  # curly tail
        a = k / 7 * 2 * np.pi
        f.sphere((-2.35 - 0.25 * np.cos(a), 0.0, 3.0 + 0.25 * np.sin(a)), 0.1, snout, collides=False)


def _rhino(f: Figure) -> None:
    skin, horn = rgb(0.46, 0.43, 0.39), rgb(0.88, 0.82, 0.68)
    f.ellipsoid((0, 0, 2.9), (2.7, 1.4, 1.4), skin)
    f.ellipsoid((0.8, 0, 3.8), (1.0, 1.0, 0.6), skin)  # shoulder
    _quadruped_legs(f, (1.7, -1.7), (0.8, -0.8), 2.0, 0.55, skin, cyl=True)
    f.ellipsoid((3.2, 0, 2.55), (1.35, 0.75, 0.75), skin, euler=(0, 20, 0))
    f.chain([(4.1, 0, 2.85), (4.45, 0, 3.75), (4.5, 0, 4.5)], (0.4, 0.24), horn)
    f.sphere((4.5, 0, 4.55), 0.1, horn, collides=False)
    f.chain([(3.55, 0, 3.2), (3.65, 0, 3.75)], (0.24,), horn)
    for side in (1, -1):
        f.ellipsoid((2.45, side * 0.45, 3.5), (0.14, 0.16, 0.42), skin, euler=(side * 15, -10, 0))
    f.eyes(3.4, 0.6, 2.95, 0.12)
    f.capsule((-2.7, 0, 3.1), (-2.95, 0, 2.2), 0.1, skin)


def _sheep(f: Figure) -> None:
    wool, dark = rgb(0.96, 0.95, 0.88), rgb(0.12, 0.11, 0.11)
    body_c, body_r = (0, 0, 3.0), (2.0, 1.3, 1.2)
    f.ellipsoid(body_c, body_r, wool)
    rng = np.random.default_rng(7)
    for _ in range(22):  # wool tufts
        u, th = rng.uniform(-0.9, 0.9), rng.uniform(-0.2, 1.0) * np.pi / 2
        side = rng.choice([-1.0, 1.0])
        ring = np.sqrt(1 - u * u)
        local = np.array([u, side * ring * np.cos(th), ring * np.sin(th)])
        f.sphere(np.array(body_c) + local * np.array(body_r) * 0.92, 0.6, wool, collides=False)
    _quadruped_legs(f, (1.2, -1.2), (0.6, -0.6), 2.2, 0.22, dark)
    f.ellipsoid((2.35, 0, 3.55), (0.75, 0.48, 0.55), dark, euler=(0, 30, 0))
    f.sphere((2.0, 0, 4.1), 0.55, wool)
    for side in (1, -1):
        f.ellipsoid((2.0, side * 0.65, 3.75), (0.18, 0.45, 0.12), dark, euler=(side * 25, 0, 0),
                    collides=False)
    f.eyes(2.6, 0.4, 3.8, 0.1)
    f.sphere((2.78, 0.41, 3.8), 0.05, WHITE, collides=False)
    f.sphere((2.78, -0.41, 3.8), 0.05, WHITE, collides=False)


# ------------------------------------------------------------------ ocean animals
def _dolphin(f: Figure) -> None:
    skin, belly = rgb(0.55, 0.66, 0.80), rgb(0.90, 0.92, 0.95)
    f.ellipsoid((0, 0, 0.9), (3.0, 0.85, 0.9), skin)
    f.ellipsoid((0.3, 0, 0.55), (2.6, 0.7, 0.5), belly, collides=False)
    f.sphere((2.3, 0, 1.15), 0.75, skin)  # melon
    f.capsule((2.8, 0, 0.85), (3.9, 0, 0.7), 0.25, skin)  # beak
    f.box((-0.1, 0, 1.95), (0.55, 0.07, 0.65), skin, euler=(0, -35, 0))  # dorsal fin
    for side in (1, -1):
        # pectoral fins on the ground beside the belly: the figurine stands on all three
        f.ellipsoid((1.3, side * 0.95, 0.07), (0.55, 0.55, 0.07), skin, euler=(0, 0, side * 35))
        f.ellipsoid((-4.0, side * 0.55, 1.05), (0.38, 0.75, 0.07), skin, euler=(0, 0, side * 30))
    f.chain([(-2.6, 0, 0.95), (-3.9, 0, 1.05)], (0.35,), skin)
    f.eyes(2.5, 0.62, 1.0, 0.11)


def _shark_body(f: Figure, skin: RGBA, belly: RGBA) -> None:
    f.ellipsoid((0, 0, 1.1), (3.0, 0.85, 0.85), skin)
    f.ellipsoid((0.3, 0, 0.75), (2.6, 0.7, 0.42), belly, collides=False)
    f.box((0.2, 0, 2.2), (0.6, 0.07, 0.85), skin, euler=(0, -38, 0))  # tall dorsal fin
    f.box((-1.9, 0, 1.75), (0.18, 0.05, 0.25), skin, euler=(0, -30, 0), collides=False)
    for side in (1, -1):
        f.box((0.9, side * 1.2, 0.45), (0.55, 0.75, 0.05), skin, euler=(side * 18, 0, side * -35))
        for k in range(3):  # gill slits
            f.box((1.6 - 0.2 * k, side * 0.78, 1.1), (0.03, 0.03, 0.3), BLACK, collides=False)
    f.capsule((-2.7, 0, 1.15), (-3.8, 0, 1.25), 0.3, skin)
    f.box((-4.3, 0, 2.0), (0.15, 0.06, 0.95), skin, euler=(0, -35, 0))  # upper caudal lobe
    f.box((-4.1, 0, 0.75), (0.12, 0.06, 0.5), skin, euler=(0, 35, 0))  # lower caudal lobe


def _shark(f: Figure) -> None:
    skin, belly = rgb(0.24, 0.27, 0.32), WHITE
    _shark_body(f, skin, belly)
    f.ellipsoid((2.9, 0, 1.05), (0.9, 0.6, 0.55), skin)  # pointed snout
    f.ellipsoid((2.9, 0, 0.75), (0.75, 0.5, 0.25), belly, collides=False)
    f.eyes(2.9, 0.55, 1.3, 0.11)


def _hammerhead(f: Figure) -> None:
    skin, belly = rgb(0.58, 0.55, 0.42), rgb(0.90, 0.88, 0.80)
    _shark_body(f, skin, belly)
    f.ellipsoid((2.9, 0, 1.1), (0.6, 0.5, 0.45), skin)
    f.ellipsoid((3.45, 0, 1.15), (0.45, 1.75, 0.28), skin)  # the hammer
    for side in (1, -1):
        f.sphere((3.45, side * 1.72, 1.2), 0.17, BLACK, collides=False)


def _whale(f: Figure) -> None:
    skin, belly = rgb(0.12, 0.20, 0.42), rgb(0.82, 0.84, 0.88)
    f.ellipsoid((0, 0, 1.25), (3.4, 1.45, 1.25), skin)
    f.ellipsoid((1.9, 0, 1.25), (1.7, 1.35, 1.15), skin)  # broad head
    f.ellipsoid((0.6, 0, 0.55), (2.9, 1.05, 0.55), belly, collides=False)
    for k in range(5):  # throat grooves
        f.box((1.2 + 0.02 * k, (k - 2) * 0.28, 0.2), (1.4, 0.04, 0.06), skin, collides=False)
    f.box((-1.6, 0, 2.35), (0.35, 0.06, 0.3), skin, euler=(0, -35, 0))
    for side in (1, -1):
        f.ellipsoid((0.9, side * 2.0, 0.45), (0.6, 1.3, 0.08), belly, euler=(0, 0, side * -40))
        f.ellipsoid((-4.6, side * 0.9, 1.25), (0.5, 1.05, 0.08), skin, euler=(0, 0, side * 25))
    f.chain([(-3.0, 0, 1.25), (-4.4, 0, 1.25)], (0.45,), skin)
    f.sphere((2.5, 0, 2.35), 0.12, BLACK, collides=False)  # blowhole
    f.eyes(2.8, 1.08, 1.2, 0.13)


def _seahorse(f: Figure) -> None:
    skin, ridge = rgb(0.98, 0.62, 0.12), rgb(0.80, 0.35, 0.05)
    for k in range(10):  # coiled tail on the ground
        a = k / 10 * 2 * np.pi
        f.sphere((-0.1 + 0.75 * np.cos(a), 0.75 * np.sin(a), 0.32), 0.32, skin)
    f.chain([(0.65, 0, 0.4), (0.35, 0, 1.4), (-0.05, 0, 2.2)], (0.32, 0.42), skin)
    f.ellipsoid((0.05, 0, 3.0), (0.75, 0.55, 1.05), skin, euler=(0, 15, 0))  # belly
    for z in (2.3, 2.65, 3.0, 3.35, 3.7):
        f.ellipsoid((0.05 + (z - 3.0) * 0.25, 0, z), (0.64, 0.5, 0.05), ridge, euler=(0, 15, 0),
                    collides=False)
    f.capsule((-0.15, 0, 3.8), (0.05, 0, 4.4), 0.42, skin)  # neck
    f.ellipsoid((0.35, 0, 4.6), (0.55, 0.38, 0.42), skin)
    f.cylinder((0.75, 0, 4.5), (1.55, 0, 4.35), 0.14, skin)  # tubular snout
    for k, dz in enumerate((0.3, 0.5, 0.65)):
        f.capsule((0.15 - 0.15 * k, 0, 4.8 + dz * 0.4), (0.1 - 0.15 * k, 0, 5.1 + dz * 0.4), 0.08, ridge)
    f.box((-0.75, 0, 2.9), (0.2, 0.05, 0.45), ridge, collides=False)  # dorsal fin
    f.eyes(0.5, 0.33, 4.7, 0.1)


def _seal(f: Figure) -> None:
    skin, dark, muzzle = rgb(0.50, 0.47, 0.45), rgb(0.28, 0.25, 0.24), rgb(0.72, 0.68, 0.64)
    body_c, body_r = (0, 0, 0.95), (2.5, 1.05, 0.95)
    f.ellipsoid(body_c, body_r, skin)
    f.spots(body_c, body_r, dark, count=14, radius=0.2, seed=9, inset=0.45)
    f.ellipsoid((1.75, 0, 1.8), (0.95, 0.85, 1.05), skin, euler=(0, -35, 0))  # raised chest
    f.sphere((2.35, 0, 2.85), 0.78, skin)
    f.ellipsoid((3.0, 0, 2.7), (0.4, 0.42, 0.32), muzzle)
    f.sphere((3.38, 0, 2.78), 0.12, BLACK, collides=False)
    f.eyes(2.85, 0.42, 3.1, 0.16)
    for side in (1, -1):
        f.ellipsoid((1.8, side * 1.0, 0.15), (0.6, 0.32, 0.12), dark, euler=(0, 0, side * 30))
        f.ellipsoid((-2.7, side * 0.45, 0.35), (0.65, 0.4, 0.08), dark, euler=(0, 0, side * 25))
        for k in (-1, 0, 1):  # whiskers
            f.capsule((3.15, side * 0.3, 2.65 + 0.07 * k), (3.3, side * 0.8, 2.6 + 0.15 * k), 0.025,
                      rgb(0.9, 0.9, 0.9), collides=False)


# ------------------------------------------------------------------ flora
def _base(f: Figure, radius: float) -> None:
    f.cylinder((0, 0, 0), (0, 0, 0.35), radius, rgb(0.36, 0.24, 0.14))


def _green_flora(f: Figure) -> None:
    """A leafy bush-tree: trunk and a crown of green balls in several shades."""
    _base(f, 1.6)
    f.cylinder((0, 0, 0.3), (0, 0, 2.3), 0.32, rgb(0.42, 0.27, 0.12))
    shades = [rgb(0.12, 0.55, 0.16), rgb(0.20, 0.68, 0.22), rgb(0.08, 0.42, 0.12)]
    rng = np.random.default_rng(21)
    f.sphere((0, 0, 3.6), 1.35, shades[0])
    for k in range(12):
        a = rng.uniform(0, 2 * np.pi)
        el = rng.uniform(-0.3, 1.1)
        r = 1.2
        f.sphere((r * np.cos(a) * np.cos(el), r * np.sin(a) * np.cos(el), 3.6 + r * np.sin(el)),
                 rng.uniform(0.55, 0.8), shades[k % 3], collides=k < 4)
    for k in range(5):  # leaves low on the trunk
        a = k / 5 * 2 * np.pi
        f.ellipsoid((0.7 * np.cos(a), 0.7 * np.sin(a), 0.9), (0.7, 0.28, 0.06), shades[1],
                    euler=(0, -25, np.degrees(a)), collides=False)


def _blue_flora(f: Figure) -> None:
    """Blue flowers: green stems from a soil base, each with six blue petals and a yellow heart."""
    _base(f, 1.5)
    stem, leaf = rgb(0.18, 0.55, 0.18), rgb(0.15, 0.62, 0.2)
    petal, heart = rgb(0.15, 0.32, 0.95), rgb(0.98, 0.85, 0.15)
    heads = [(0.0, 0.0, 4.6), (1.1, 0.5, 3.7), (-1.0, 0.7, 3.9), (0.3, -1.1, 3.5), (-0.7, -0.6, 4.2)]
    for hx, hy, hz in heads:
        f.capsule((hx * 0.2, hy * 0.2, 0.35), (hx, hy, hz - 0.2), 0.1, stem)
        f.sphere((hx, hy, hz), 0.25, heart, collides=False)
        for k in range(6):
            a = k / 6 * 2 * np.pi
            f.sphere((hx + 0.45 * np.cos(a), hy + 0.45 * np.sin(a), hz - 0.05), 0.3, petal,
                     collides=k % 2 == 0)
    for k in range(6):
        a = k / 6 * 2 * np.pi + 0.3
        f.ellipsoid((0.8 * np.cos(a), 0.8 * np.sin(a), 1.0), (0.75, 0.3, 0.06), leaf,
                    euler=(0, -30, np.degrees(a)), collides=False)


@dataclass(frozen=True)
class FigurineSpec:
    build: Callable[[Figure], None]
    target_size_cm: float  # the nominal (part-box) largest extent after scaling


FIGURINES: dict[str, FigurineSpec] = {
    "bear": FigurineSpec(_bear, 6.0),
    "cow": FigurineSpec(_cow, 6.5),
    "elephant": FigurineSpec(_elephant, 7.5),
    "giraffe": FigurineSpec(_giraffe, 8.0),
    "gorilla": FigurineSpec(_gorilla, 6.0),
    "hippo": FigurineSpec(_hippo, 6.8),
    "horse": FigurineSpec(_horse, 6.8),
    "leopard": FigurineSpec(_leopard, 6.5),
    "lion": FigurineSpec(_lion, 6.5),
    "pig": FigurineSpec(_pig, 5.0),
    "rhino": FigurineSpec(_rhino, 7.0),
    "sheep": FigurineSpec(_sheep, 5.0),
    "tiger": FigurineSpec(_tiger, 7.0),
    "zebra": FigurineSpec(_zebra, 6.8),
    "dolphin": FigurineSpec(_dolphin, 7.0),
    "hammerhead": FigurineSpec(_hammerhead, 7.0),
    "seahorse": FigurineSpec(_seahorse, 5.5),
    "seal": FigurineSpec(_seal, 6.0),
    "shark": FigurineSpec(_shark, 7.5),
    "whale": FigurineSpec(_whale, 8.0),
    "blue_flora": FigurineSpec(_blue_flora, 5.0),
    "green_flora": FigurineSpec(_green_flora, 5.5),
}


def figurine_leaves() -> tuple[str, ...]:
    return tuple(FIGURINES)


def is_figurine(leaf: str) -> bool:
    return leaf in FIGURINES


def _above_ground_bounds(boxes) -> tuple[np.ndarray, np.ndarray]:
    """The union of (low, high) boxes; parts sunk below the ground plane do not count (none should)."""
    lows, highs = zip(*boxes)
    low, high = np.min(lows, axis=0), np.max(highs, axis=0)
    low[2] = max(low[2], 0.0)
    return low, high


@functools.lru_cache(maxsize=None)
def figurine_model(leaf: str) -> FigurineModel:
    """The figurine scaled to its target size, body frame at the bounding-box centre (metres)."""
    if leaf not in FIGURINES:
        raise KeyError(f"no figurine for {leaf!r}; known: {', '.join(FIGURINES)}")
    spec = FIGURINES[leaf]
    figure = Figure()
    spec.build(figure)
    low, high = _above_ground_bounds([p.aabb() for p in figure.parts])
    scale = spec.target_size_cm / float(np.max(high - low)) * CM
    low, high = _above_ground_bounds([p.exact_aabb() for p in figure.parts])
    centre = (low + high) / 2
    parts = []
    for p in figure.parts:
        pos = tuple(float(v) for v in (np.array(p.pos) - centre) * scale)
        parts.append(Part(p.name, p.kind, tuple(v * scale for v in p.size), pos, p.quat, p.rgba,
                          p.collides))
    size = tuple(float(v) for v in (high - low) * scale)
    return FigurineModel(leaf=leaf, parts=tuple(parts), size_xyz=size)


def _fmt(values) -> str:
    return " ".join(f"{float(v):.6g}" for v in values)


def figurine_body_xml(leaf: str, instance_name: str, pos, quat=(1.0, 0.0, 0.0, 0.0)) -> str:
    """A free-joint <body> named instance_name whose geoms are named "<instance_name>/<part>"."""
    model = figurine_model(leaf)
    friction = _fmt(FIGURINE_FRICTION)
    lines = [f'<body name="{instance_name}" pos="{_fmt(pos)}" quat="{_fmt(quat)}">',
             f'  <freejoint name="{instance_name}/free"/>']
    for index, part in enumerate(model.parts):
        contact = (f'friction="{friction}" condim="{FIGURINE_CONDIM}" solref="0.004 1" '
                   'solimp="0.95 0.99 0.001"' if part.collides else 'contype="0" conaffinity="0"')
        size = part.size[:1] if part.kind == "sphere" else part.size
        lines.append(
            f'  <geom name="{instance_name}/{part.name}_{index}" type="{part.kind}" '
            f'size="{_fmt(size)}" pos="{_fmt(part.pos)}" quat="{_fmt(part.quat)}" '
            f'rgba="{_fmt(part.rgba)}" density="{FIGURINE_DENSITY:g}" {contact}/>'
        )
    lines.append("</body>")
    return "\n".join(lines)
