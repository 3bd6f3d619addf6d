"""Procedural stand-in images for the house and zoo leaves (drawn with OpenCV, not rendered).

Used by the tests, and by training/evaluation only when the rendered datasets of
hiviscont.domains.dataset are not available. Each leaf has a deterministic look (colour, outline,
height cue, pattern); every image varies pose, scale, position, lighting and background. The crops
are cut with hiviscont.perception.crops.crop_pair, exactly like the rendered datasets.
"""

from __future__ import annotations

import numpy as np
import cv2

from hiviscont.perception.crops import crop_pair

CANVAS = 96
COLORS = {"blue": (40, 80, 205), "green": (40, 160, 60), "orange": (240, 140, 30), "red": (200, 35, 40),
          "wood": (190, 145, 95), "yellow": (235, 210, 40)}
# shape -> (length, width, height) in canvas pixels at scale 1; arch marks the curve block
HOUSE_SHAPES = {"curve_block": (40, 18, 16), "square_block": (20, 20, 16), "square_tile": (20, 20, 5),
                "short_rectangular_block": (40, 18, 16), "short_rectangular_tile": (40, 18, 5),
                "long_rectangular_tile": (58, 18, 5)}
# zoo leaf -> (body colour, second colour, body aspect, pattern, feature)
ZOO_LOOKS = {
    "bear": ((100, 60, 30), (70, 40, 20), 1.4, "none", "ears"),
    "cow": ((235, 235, 230), (20, 20, 20), 1.6, "spots", "legs"),
    "elephant": ((130, 130, 135), (90, 90, 95), 1.5, "none", "trunk"),
    "giraffe": ((225, 185, 70), (120, 70, 20), 1.1, "spots", "neck"),
    "gorilla": ((35, 35, 35), (70, 70, 70), 1.1, "none", "ears"),
    "hippo": ((140, 110, 140), (100, 80, 100), 1.9, "none", "legs"),
    "horse": ((150, 80, 40), (40, 25, 15), 1.6, "none", "neck"),
    "leopard": ((230, 170, 60), (30, 20, 10), 1.7, "spots", "tail"),
    "lion": ((215, 165, 70), (150, 90, 30), 1.5, "none", "mane"),
    "pig": ((240, 160, 170), (200, 120, 130), 1.5, "none", "ears"),
    "rhino": ((115, 115, 110), (200, 200, 190), 1.7, "none", "horn"),
    "sheep": ((245, 245, 240), (40, 40, 40), 1.3, "curls", "legs"),
    "tiger": ((240, 130, 30), (20, 15, 10), 1.7, "stripes", "tail"),
    "zebra": ((245, 245, 245), (15, 15, 15), 1.6, "stripes", "legs"),
    "dolphin": ((130, 160, 190), (220, 230, 240), 2.4, "none", "fin"),
    "hammerhead": ((110, 120, 130), (200, 205, 210), 2.4, "none", "hammer"),
    "seahorse": ((240, 190, 40), (200, 120, 20), 0.5, "stripes", "curl"),
    "seal": ((70, 70, 75), (110, 110, 115), 2.0, "none", "flipper"),
    "shark": ((90, 110, 140), (230, 230, 235), 2.6, "none", "bigfin"),
    "whale": ((30, 50, 100), (180, 190, 210), 2.8, "none", "tail"),
    "blue_flora": ((40, 90, 230), (40, 150, 50), 1.0, "petals", "stem"),
    "green_flora": ((50, 170, 60), (20, 100, 30), 1.0, "leaves", "stem"),
}


def _split_block_leaf(leaf: str) -> tuple[str, str] | None:
    for shape in HOUSE_SHAPES:
        if leaf.endswith("_" + shape):
            color = leaf[: -len(shape) - 1]
            if color in COLORS:
                return color, shape
    return None


def _draw_block(img: np.ndarray, mask: np.ndarray, color: str, shape: str, rng: np.random.Generator) -> None:
    length, width, height = HOUSE_SHAPES[shape]
    c = np.array(COLORS[color], dtype=np.float64)
    cx, cy = CANVAS // 2, CANVAS // 2 - height // 2
    x0, x1 = cx - length // 2, cx + length // 2
    # oblique view: the top face is a parallelogram, the front face shows the height
    top = np.array([[x0, cy - width // 2], [x1, cy - width // 2], [x1 - 6, cy + width // 2],
                    [x0 - 6, cy + width // 2]], np.int32)
    front = np.array([[x0 - 6, cy + width // 2], [x1 - 6, cy + width // 2],
                      [x1 - 6, cy + width // 2 + height], [x0 - 6, cy + width // 2 + height]], np.int32)
    for poly, shade in ((top, 1.0), (front, 0.7)):
        cv2.fillPoly(img, [poly], tuple(float(v) for v in np.clip(c * shade, 0, 255)))
        cv2.fillPoly(mask, [poly], 255)
    if shape == "curve_block":  # the arch: a concave cut in the front face, a curved top line
        centre = (cx - 6, cy + width // 2 + height)
        cv2.ellipse(img, centre, (length // 4, int(height * 0.7)), 0, 180, 360, (0, 0, 0), -1)
        cv2.ellipse(mask, centre, (length // 4, int(height * 0.7)), 0, 180, 360, 0, -1)
        cv2.ellipse(img, (cx - 3, cy), (length // 2 - 2, width // 3), 0, 180, 360,
                    tuple(float(v) for v in np.clip(c * 1.25, 0, 255)), 2)
    if color == "wood":  # grain lines
        for k in range(3):
            y = cy - width // 2 + 4 + k * (width // 3)
            cv2.line(img, (x0 + 2, y), (x1 - 8, y + 1), tuple(float(v) for v in c * 0.8), 1)


def _draw_zoo(img: np.ndarray, mask: np.ndarray, leaf: str, rng: np.random.Generator) -> None:
    body, second, aspect, pattern, feature = ZOO_LOOKS[leaf]
    cx, cy = CANVAS // 2, CANVAS // 2
    ry = 11
    rx = int(ry * aspect)
    if pattern in ("petals", "leaves"):  # plants: a stem and a crown
        cv2.line(img, (cx, cy + 20), (cx, cy - 4), second, 3)
        cv2.line(mask, (cx, cy + 20), (cx, cy - 4), 255, 3)
        for k in range(6 if pattern == "petals" else 4):
            ang = k * (2 * np.pi / (6 if pattern == "petals" else 4))
            p = (int(cx + 9 * np.cos(ang)), int(cy - 10 + 9 * np.sin(ang)))
            axes = (6, 4) if pattern == "petals" else (9, 3)
            cv2.ellipse(img, p, axes, float(np.degrees(ang)), 0, 360, body, -1)
            cv2.ellipse(mask, p, axes, float(np.degrees(ang)), 0, 360, 255, -1)
        return
    cv2.ellipse(img, (cx, cy), (rx, ry), 0, 0, 360, body, -1)
    cv2.ellipse(mask, (cx, cy), (rx, ry), 0, 0, 360, 255, -1)
    head = (cx + rx, cy - ry // 2)
    features = {
        "neck": lambda: (cv2.line(img, (cx + rx // 2, cy), (cx + rx, cy - 26), body, 6),
                         cv2.line(mask, (cx + rx // 2, cy), (cx + rx, cy - 26), 255, 6)),
        "trunk": lambda: (cv2.line(img, head, (head[0] + 6, head[1] + 16), second, 4),
                          cv2.line(mask, head, (head[0] + 6, head[1] + 16), 255, 4)),
        "mane": lambda: (cv2.circle(img, head, 9, second, -1), cv2.circle(mask, head, 9, 255, -1)),
        "horn": lambda: (cv2.fillPoly(img, [np.array([head, (head[0] + 10, head[1] - 10), (head[0] + 3, head[1] + 2)], np.int32)], second),
                         cv2.fillPoly(mask, [np.array([head, (head[0] + 10, head[1] - 10), (head[0] + 3, head[1] + 2)], np.int32)], 255)),
        "fin": lambda: (cv2.fillPoly(img, [np.array([(cx - 4, cy - ry + 1), (cx + 2, cy - ry - 9), (cx + 8, cy - ry + 1)], np.int32)], body),
                        cv2.fillPoly(mask, [np.array([(cx - 4, cy - ry + 1), (cx + 2, cy - ry - 9), (cx + 8, cy - ry + 1)], np.int32)], 255)),
        "bigfin": lambda: (cv2.fillPoly(img, [np.array([(cx - 8, cy - ry + 1), (cx, cy - ry - 16), (cx + 8, cy - ry + 1)], np.int32)], body),
                           cv2.fillPoly(mask, [np.array([(cx - 8, cy - ry + 1), (cx, cy - ry - 16), (cx + 8, cy - ry + 1)], np.int32)], 255)),
        "hammer": lambda: (cv2.rectangle(img, (cx + rx - 2, cy - 12), (cx + rx + 4, cy + 12), body, -1),
                           cv2.rectangle(mask, (cx + rx - 2, cy - 12), (cx + rx + 4, cy + 12), 255, -1)),
        "curl": lambda: (cv2.ellipse(img, (cx, cy + ry + 6), (6, 6), 0, 0, 270, body, 3),
                         cv2.ellipse(mask, (cx, cy + ry + 6), (6, 6), 0, 0, 270, 255, 3)),
        "tail": lambda: (cv2.line(img, (cx - rx, cy), (cx - rx - 12, cy - 8), second, 3),
                         cv2.line(mask, (cx - rx, cy), (cx - rx - 12, cy - 8), 255, 3)),
        "flipper": lambda: (cv2.ellipse(img, (cx - rx, cy), (7, 4), 30, 0, 360, second, -1),
                            cv2.ellipse(mask, (cx - rx, cy), (7, 4), 30, 0, 360, 255, -1)),
        "ears": lambda: (cv2.circle(img, (cx + rx - 4, cy - ry), 4, second, -1),
                         cv2.circle(mask, (cx + rx - 4, cy - ry), 4, 255, -1)),
        "legs": lambda: [(cv2.line(img, (cx + dx, cy + 5), (cx + dx, cy + ry + 9), second, 3),
                          cv2.line(mask, (cx + dx, cy + 5), (cx + dx, cy + ry + 9), 255, 3))
                         for dx in (-rx // 2, rx // 2)],
    }
    features[feature]()
    inside = mask > 0
    if pattern == "stripes":
        for k in range(-4, 5):
            x = cx + k * 6
            cv2.line(img, (x, cy - ry - 4), (x - 3, cy + ry + 4), second, 2)
    elif pattern == "spots":
        for _ in range(9):
            p = (int(cx + rng.uniform(-rx, rx) * 0.8), int(cy + rng.uniform(-ry, ry) * 0.7))
            cv2.circle(img, p, 2, second, -1)
    elif pattern == "curls":
        for _ in range(10):
            p = (int(cx + rng.uniform(-rx, rx) * 0.8), int(cy + rng.uniform(-ry, ry) * 0.7))
            cv2.circle(img, p, 3, (215, 215, 210), 1)
    img[~inside] = 0


def draw_object(leaf: str, rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
    """One scene image (CANVAS x CANVAS rgb uint8) with the object, and its mask."""
    img = np.zeros((CANVAS, CANVAS, 3), np.uint8)
    mask = np.zeros((CANVAS, CANVAS), np.uint8)
    block = _split_block_leaf(leaf)
    if block is not None:
        _draw_block(img, mask, block[0], block[1], rng)
    elif leaf in ZOO_LOOKS:
        _draw_zoo(img, mask, leaf, rng)
    else:
        raise ValueError(f"no procedural look for leaf {leaf!r}")
    angle = float(rng.uniform(-35, 35))
    scale = float(rng.uniform(0.8, 1.15))
    shift = rng.uniform(-10, 10, size=2)
    matrix = cv2.getRotationMatrix2D((CANVAS / 2, CANVAS / 2), angle, scale)
    matrix[:, 2] += shift
    img = cv2.warpAffine(img, matrix, (CANVAS, CANVAS), flags=cv2.INTER_LINEAR)
    mask = cv2.warpAffine(mask, matrix, (CANVAS, CANVAS), flags=cv2.INTER_NEAREST) > 127
    table = np.array([200, 200, 195], np.float64) * rng.uniform(0.85, 1.1)
    background = np.clip(table + rng.normal(0, 6, size=(CANVAS, CANVAS, 3)), 0, 255)
    light = rng.uniform(0.85, 1.15)
    out = np.where(mask[..., None], np.clip(img.astype(np.float64) * light, 0, 255), background)
    return out.astype(np.uint8), mask


def render_leaf_images(leaves: list[str], per_leaf: int, size: int, seed: int
                       ) -> tuple[np.ndarray, list[str]]:
    """(N, 6, size, size) float32 crop pairs and their leaf labels, deterministic by seed."""
    images, labels = [], []
    for index, leaf in enumerate(leaves):
        rng = np.random.default_rng([seed, index])
        for _ in range(per_leaf):
            rgb, mask = draw_object(leaf, rng)
            images.append(crop_pair(rgb, mask, size=size).six_channel())
            labels.append(leaf)
    return np.stack(images), labels
