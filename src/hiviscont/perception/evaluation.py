"""Scoring perception against the simulator's ground truth, and seeded scene layouts to score on.

Matching: detections and ground-truth instance masks are paired one to one by maximum total mask
IoU (Hungarian); a pair counts when its IoU is at least `min_iou`. Ground-truth objects cut by
the image border are "ignored": they count neither as found nor as missed, and a detection paired
with one is neither a true nor a false positive (their centres cannot be seen, so no segmenter
can localise them).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from scipy.optimize import linear_sum_assignment

from hiviscont.workcell import Area


@dataclass(frozen=True)
class PlacedObject:
    object_type: str
    x: float
    y: float
    yaw: float
    size_xyz: tuple[float, float, float]


def footprint_corners(x: float, y: float, yaw: float, length: float, width: float) -> np.ndarray:
    """(4, 2) corners of a yawed rectangle centred at (x, y)."""
    c, s = math.cos(yaw), math.sin(yaw)
    local = np.array([[1, 1], [-1, 1], [-1, -1], [1, -1]], dtype=float) * [length / 2, width / 2]
    return local @ np.array([[c, s], [-s, c]]) + [x, y]


def rectangles_gap_at_least(a: np.ndarray, b: np.ndarray, gap: float) -> bool:
    """True when some separating axis of two convex quadrilaterals shows a gap of at least gap.

    A gap along any axis bounds the Euclidean distance from below, so this is conservative.
    """
    for polygon in (a, b):
        for i in range(4):
            edge = polygon[(i + 1) % 4] - polygon[i]
            axis = np.array([-edge[1], edge[0]]) / (np.linalg.norm(edge) + 1e-12)
            pa, pb = a @ axis, b @ axis
            if pa.max() + gap <= pb.min() or pb.max() + gap <= pa.min():
                return True
    return False


def sample_layout(rng: np.random.Generator, object_types: list[str], sizes: dict[str, tuple[float, float, float]],
                  area: Area, gap: float = 0.025, margin: float = 0.01, tries_per_object: int = 400
                  ) -> list[PlacedObject]:
    """Objects at random poses inside area, every pair at least gap apart (footprint rectangles).

    Objects that find no free spot within tries_per_object are left out (dense draws)."""
    placed: list[PlacedObject] = []
    corners: list[np.ndarray] = []
    cx, cy = area.centre_xy
    hx, hy = area.size_xy[0] / 2 - margin, area.size_xy[1] / 2 - margin
    for object_type in object_types:
        length, width, height = sizes[object_type]
        for _ in range(tries_per_object):
            yaw = float(rng.uniform(-math.pi, math.pi))
            x, y = float(rng.uniform(cx - hx, cx + hx)), float(rng.uniform(cy - hy, cy + hy))
            box = footprint_corners(x, y, yaw, length, width)
            if (np.abs(box[:, 0] - cx) > hx).any() or (np.abs(box[:, 1] - cy) > hy).any():
                continue
            if all(rectangles_gap_at_least(box, other, gap) for other in corners):
                placed.append(PlacedObject(object_type, x, y, yaw, (length, width, height)))
                corners.append(box)
                break
    return placed


def sample_touching_layout(rng: np.random.Generator, object_types: list[str],
                           sizes: dict[str, tuple[float, float, float]], area: Area, min_gap: float = 0.0,
                           max_gap: float = 0.005, margin: float = 0.01, tries_per_object: int = 400
                           ) -> list[PlacedObject]:
    """Objects laid out as people leave them: each after the first, when it can, beside an earlier
    one (same heading, sides min_gap to max_gap apart); otherwise anywhere free. No two
    footprints come closer than min_gap."""
    placed: list[PlacedObject] = []
    corners: list[np.ndarray] = []
    cx, cy = area.centre_xy
    hx, hy = area.size_xy[0] / 2 - margin, area.size_xy[1] / 2 - margin

    def fits(box: np.ndarray) -> bool:
        inside = (np.abs(box[:, 0] - cx) <= hx).all() and (np.abs(box[:, 1] - cy) <= hy).all()
        return bool(inside) and all(rectangles_gap_at_least(box, other, min_gap) for other in corners)

    for object_type in object_types:
        length, width, height = sizes[object_type]
        for attempt in range(tries_per_object):
            if placed and attempt < tries_per_object // 2:
                anchor = placed[int(rng.integers(len(placed)))]
                yaw = anchor.yaw
                side = int(rng.integers(4))  # +x, -x, +y, -y of the anchor's own frame
                gap = float(rng.uniform(min_gap, max_gap))
                along = (anchor.size_xyz[0] / 2 + length / 2 + gap) if side < 2 else (anchor.size_xyz[1] / 2 + width / 2 + gap)
                sign = 1.0 if side % 2 == 0 else -1.0
                slide = float(rng.uniform(-0.01, 0.01))
                local = (sign * along, slide) if side < 2 else (slide, sign * along)
                c, s_ = math.cos(yaw), math.sin(yaw)
                x, y = anchor.x + local[0] * c - local[1] * s_, anchor.y + local[0] * s_ + local[1] * c
            else:
                yaw = float(rng.uniform(-math.pi, math.pi))
                x, y = float(rng.uniform(cx - hx, cx + hx)), float(rng.uniform(cy - hy, cy + hy))
            box = footprint_corners(x, y, yaw, length, width)
            if fits(box):
                placed.append(PlacedObject(object_type, x, y, yaw, (length, width, height)))
                corners.append(box)
                break
    return placed


@dataclass
class Match:
    detection: int
    name: str
    iou: float


@dataclass
class FrameScore:
    matches: list[Match]
    ground_truth: int          # objects that count (not cut by the border)
    detections: int            # detections that count (not paired with an ignored object)
    true_positives: int
    ignored: list[str] = field(default_factory=list)


def mask_iou_matrix(detection_masks: list[np.ndarray], truth_masks: list[np.ndarray]) -> np.ndarray:
    if not detection_masks or not truth_masks:
        return np.zeros((len(detection_masks), len(truth_masks)))
    d = np.stack([m.reshape(-1) for m in detection_masks]).astype(np.float32)
    t = np.stack([m.reshape(-1) for m in truth_masks]).astype(np.float32)
    intersection = d @ t.T
    union = d.sum(axis=1)[:, None] + t.sum(axis=1)[None, :] - intersection
    return intersection / np.maximum(union, 1.0)


def touches_border(mask: np.ndarray) -> bool:
    return bool(mask[0].any() or mask[-1].any() or mask[:, 0].any() or mask[:, -1].any())


def score_frame(detection_masks: list[np.ndarray], truth: dict[str, np.ndarray], min_iou: float = 0.5,
                min_truth_pixels: int = 30) -> FrameScore:
    names = [n for n, m in truth.items() if int(m.sum()) >= min_truth_pixels]
    ignored = {n for n in names if touches_border(truth[n])}
    ious = mask_iou_matrix(detection_masks, [truth[n] for n in names])
    matches: list[Match] = []
    if ious.size:
        rows, cols = linear_sum_assignment(-ious)
        matches = [Match(int(r), names[c], float(ious[r, c])) for r, c in zip(rows, cols) if ious[r, c] >= min_iou]
    counted_matches = [m for m in matches if m.name not in ignored]
    ignored_detections = {m.detection for m in matches if m.name in ignored}
    return FrameScore(matches=counted_matches, ground_truth=len(names) - len(ignored),
                      detections=len(detection_masks) - len(ignored_detections),
                      true_positives=len(counted_matches), ignored=sorted(ignored))


def yaw_error_deg(estimate: float, truth: float) -> float:
    """Angle between two yaws modulo a half turn (a rectangle looks the same turned by 180)."""
    difference = (estimate - truth + math.pi / 2) % math.pi - math.pi / 2
    return abs(math.degrees(difference))


def summary(values: list[float], quantiles: dict[str, float]) -> dict[str, float | None]:
    if not values:
        return {name: None for name in quantiles}
    array = np.asarray(values, dtype=np.float64)
    out: dict[str, float | None] = {}
    for name, q in quantiles.items():
        out[name] = float(array.mean()) if q < 0 else float(np.quantile(array, q))
    return out
