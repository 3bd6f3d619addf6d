"""Object crops for the concept learner: the object masked, and its unmasked surroundings.

FALCON's visual input has six channels: the object alone (everything else black) and the same
image region unmasked. Perception, dataset rendering and the concept server all cut crops with
this one function so that training and deployment see identical inputs.
"""

from __future__ import annotations

from dataclasses import dataclass

import cv2
import numpy as np


@dataclass(frozen=True)
class CropPair:
    object_rgb: np.ndarray   # (S, S, 3) uint8, pixels outside the mask are zero
    context_rgb: np.ndarray  # (S, S, 3) uint8, the same square region unmasked
    box_xyxy: tuple[int, int, int, int]  # the square region in the source image (clipped)

    def six_channel(self) -> np.ndarray:
        """(6, S, S) float32 in [0, 1]: object channels first, then context."""
        stacked = np.concatenate([self.object_rgb, self.context_rgb], axis=2)
        return np.ascontiguousarray(stacked.transpose(2, 0, 1), dtype=np.float32) / 255.0


def square_region(bbox_xyxy: tuple[int, int, int, int], image_hw: tuple[int, int],
                  padding: float = 0.15) -> tuple[int, int, int, int]:
    """A square box around bbox (x0, y0, x1, y1 exclusive), padded, clipped to the image."""
    x0, y0, x1, y1 = bbox_xyxy
    side = max(x1 - x0, y1 - y0) * (1.0 + 2.0 * padding)
    side = max(side, 4.0)
    cx, cy = (x0 + x1) / 2.0, (y0 + y1) / 2.0
    h, w = image_hw
    sx0 = int(round(max(0.0, cx - side / 2)))
    sy0 = int(round(max(0.0, cy - side / 2)))
    sx1 = int(round(min(float(w), cx + side / 2)))
    sy1 = int(round(min(float(h), cy + side / 2)))
    return sx0, sy0, max(sx1, sx0 + 1), max(sy1, sy0 + 1)


def bbox_of_mask(mask: np.ndarray) -> tuple[int, int, int, int]:
    ys, xs = np.nonzero(mask)
    if xs.size == 0:
        raise ValueError("empty mask has no bounding box")
    return int(xs.min()), int(ys.min()), int(xs.max()) + 1, int(ys.max()) + 1


# other objects' masks grow by this many pixels before they are painted over: their anti-aliased
# rims are not in the masks but are not table either
OTHERS_DILATION_PX = 2


def crop_pair(rgb: np.ndarray, mask: np.ndarray, size: int = 64, padding: float = 0.15,
              others: np.ndarray | None = None) -> CropPair:
    """Cut the object crop and context crop of one object, resized to size x size.

    `others` (a mask of every other object in the image) paints those objects out of the context
    with the colour of the surface around them: the encoder learns concepts from single objects
    on the table, and a neighbour at the edge of a crowded inventory's context crop moved its
    embedding far enough to lose the object's concepts (the same yellow curve block scored
    "sheltering" 1.00 or 0.05 depending on which blocks lay next to it)."""
    if rgb.ndim != 3 or rgb.shape[2] != 3 or rgb.dtype != np.uint8:
        raise ValueError(f"rgb must be (H, W, 3) uint8, got {rgb.shape} {rgb.dtype}")
    if mask.shape != rgb.shape[:2]:
        raise ValueError(f"mask shape {mask.shape} differs from image {rgb.shape[:2]}")
    if others is not None and others.shape != mask.shape:
        raise ValueError(f"others mask shape {others.shape} differs from image {rgb.shape[:2]}")
    region = square_region(bbox_of_mask(mask), rgb.shape[:2], padding)
    x0, y0, x1, y1 = region
    context = rgb[y0:y1, x0:x1]
    inside = mask[y0:y1, x0:x1].astype(bool)
    if others is not None:
        context = _paint_out(context, inside, others[y0:y1, x0:x1].astype(bool))
    masked = np.where(inside[..., None], context, 0).astype(np.uint8)
    interpolation = cv2.INTER_AREA
    return CropPair(
        object_rgb=cv2.resize(masked, (size, size), interpolation=interpolation),
        context_rgb=cv2.resize(np.ascontiguousarray(context), (size, size), interpolation=interpolation),
        box_xyxy=region,
    )


def _paint_out(context: np.ndarray, inside: np.ndarray, others: np.ndarray) -> np.ndarray:
    """The context with other objects' pixels (grown, never over the object) set to the median
    colour of the remaining background; unchanged when no background pixel is left."""
    if not others.any():
        return context
    kernel = np.ones((2 * OTHERS_DILATION_PX + 1,) * 2, np.uint8)
    grown = cv2.dilate(others.astype(np.uint8), kernel).astype(bool) & ~inside
    background = ~inside & ~grown
    if not background.any():
        return context
    painted = context.copy()
    painted[grown] = median_colour(context, background)
    return painted


def median_colour(image: np.ndarray, where: np.ndarray) -> np.ndarray:
    """(3,) uint8: np.median(image[where], axis=0) truncated to uint8, from per-channel histograms
    (one pass over the window each, instead of gathering and partitioning the pixels)."""
    selected = where.view(np.uint8) if where.dtype == bool else where.astype(np.uint8)
    count = int(np.count_nonzero(selected))
    ranks = np.array([(count - 1) // 2, count // 2])  # the middle one, or the two middle ones
    colour = np.empty(3, dtype=np.uint8)
    for channel in range(3):
        cumulative = np.cumsum(cv2.calcHist([image], [channel], selected, [256], [0, 256]).ravel())
        low, high = np.searchsorted(cumulative, ranks + 1)
        colour[channel] = (int(low) + int(high)) // 2
    return colour
