"""Learned seams: where objects that touch meet, in one RGB-D view.

Depth separates objects that stand apart; two blocks of one colour set side by side show one
surface to a noisy depth camera, and only a thin line of shading (the far block's side face in
the gap, a change of height) tells them apart. SeamNet is a small fully convolutional network
that reads colour, height above the table and the object seeds around each region of touching
seeds and marks the pixels on a boundary between two objects; TableSegmenter cuts the seeds
there before it splits close objects (`TableSegmenter(seams=LearnedSeams.load(DIR))`).

It is trained from scratch on the project's own renders (`hiviscont train-seams`,
hiviscont.perception.seam_training); weights are safetensors with a JSON configuration.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, field
from pathlib import Path

import cv2
import numpy as np

from hiviscont.perception.model_files import load_network, save_network

FEATURES = ("red", "green", "blue", "height", "seed", "no_depth")
HEIGHT_SCALE_M = 0.01   # heights enter the network in centimetres
HEIGHT_CLIP_M = (-0.01, 0.08)


@dataclass(frozen=True)
class SeamNetConfig:
    channels: int = 16
    dilations: tuple[int, ...] = (1, 2, 4, 1)  # of the 3x3 layers at half resolution
    threshold: float = 0.8                     # boundary probability that cuts
    grow_px: int = 0                           # cut pixels grown by this much (closes gaps in a seam line)
    margin_px: int = 8                         # context around each region of seeds
    min_region_px: int = 400                   # seed regions smaller than this hold one object
    # ... and, when the caller gives each pixel's area, those that cover less than this (12 cm^2,
    # less than two of the smallest blocks' tops): on development scenes skipping them kept recall
    # and halved the network's work
    min_region_m2: float = 12e-4

    @classmethod
    def from_dict(cls, values: dict) -> "SeamNetConfig":
        values = dict(values)
        values["dilations"] = tuple(int(d) for d in values.get("dilations", cls.dilations))
        return cls(**{k: v for k, v in values.items() if k in cls.__dataclass_fields__})


def shipped_model_dir() -> Path:
    """The model trained by the project and shipped with it (sim_assets/models/seams)."""
    from hiviscont.paths import sim_assets_dir
    return sim_assets_dir() / "models" / "seams"


def seam_features(rgb: np.ndarray, height: np.ndarray, seeds: np.ndarray) -> np.ndarray:
    """(6, H, W) float32 network input: colour 0..1, height in cm (0 without depth), seeds, no-depth."""
    no_depth = ~np.isfinite(height)
    clipped = np.clip(np.where(no_depth, 0.0, height), *HEIGHT_CLIP_M) / HEIGHT_SCALE_M
    features = np.empty((len(FEATURES), *height.shape), dtype=np.float32)
    features[:3] = np.moveaxis(rgb, 2, 0).astype(np.float32) / 255.0
    features[3] = clipped
    features[4] = seeds
    features[5] = no_depth
    return features


def boundary_targets(instances: np.ndarray) -> np.ndarray:
    """(H, W) bool: object pixels with a pixel of another object in their 3x3 neighbourhood."""
    labels = instances.astype(np.float32)
    kernel = np.ones((3, 3), np.uint8)
    highest = cv2.dilate(labels, kernel)
    lowest = cv2.erode(np.where(instances > 0, labels, np.float32(np.inf)).astype(np.float32), kernel)
    return (instances > 0) & (highest != lowest) & np.isfinite(lowest)


def seed_regions(seeds: np.ndarray, min_pixels: int, margin: int, pixel_area_m2: np.ndarray | None = None,
                 min_area_m2: float = 0.0) -> list[tuple[int, int, int, int]]:
    """Boxes (x0, y0, x1, y1), even-sized, around each 8-connected region of seeds of at least
    min_pixels, with margin pixels of context; with pixel_area_m2 ((H, W), the area each pixel
    covers), of at least min_area_m2 too."""
    rows, cols = np.flatnonzero(seeds.any(axis=1)), np.flatnonzero(seeds.any(axis=0))
    if rows.size == 0:
        return []
    r0, c0 = int(rows[0]), int(cols[0])  # only the seeds' bounding box is labelled
    window = seeds[r0:int(rows[-1]) + 1, c0:int(cols[-1]) + 1]
    count, labels, stats, _ = cv2.connectedComponentsWithStats(np.ascontiguousarray(window).view(np.uint8),
                                                               connectivity=8)
    regions_area = None
    if pixel_area_m2 is not None and min_area_m2 > 0:
        area_window = pixel_area_m2[r0:r0 + window.shape[0], c0:c0 + window.shape[1]]
        regions_area = np.bincount(labels[window], weights=area_window[window], minlength=count)
    height, width = seeds.shape
    boxes = []
    for label in range(1, count):
        x, y, w, h, pixels = (int(v) for v in stats[label])
        x, y = x + c0, y + r0
        if pixels < min_pixels or (regions_area is not None and regions_area[label] < min_area_m2):
            continue
        x0, y0 = max(0, x - margin), max(0, y - margin)
        x1, y1 = min(width, x + w + margin), min(height, y + h + margin)
        # even sizes: the network halves and doubles the resolution
        x1 = x1 - (x1 - x0) % 2
        y1 = y1 - (y1 - y0) % 2
        if x1 - x0 >= 8 and y1 - y0 >= 8:
            boxes.append((x0, y0, x1, y1))
    return boxes


def build_network(config: SeamNetConfig):
    """Stride-2 stem, dilated 3x3 layers at half resolution, pixel-shuffle back to full size."""
    import torch.nn as nn

    c = config.channels
    layers: list = [nn.Conv2d(len(FEATURES), c, 4, stride=2, padding=1), nn.ReLU()]
    for dilation in config.dilations:
        layers += [nn.Conv2d(c, c, 3, padding=dilation, dilation=dilation), nn.ReLU()]
    layers += [nn.Conv2d(c, 4, 1), nn.PixelShuffle(2)]
    return nn.Sequential(*layers)


@dataclass
class LearnedSeams:
    """A trained SeamNet as the segmenter's SeamDetector."""

    network: object
    config: SeamNetConfig = field(default_factory=SeamNetConfig)

    def probabilities(self, rgb: np.ndarray, height: np.ndarray, seeds: np.ndarray,
                      pixel_area_m2: np.ndarray | None = None) -> np.ndarray:
        """(H, W) float32 boundary probability inside the seed regions, 0 elsewhere.
        pixel_area_m2: (H, W) area each pixel covers (regions under min_region_m2 are skipped)."""
        import torch

        out = np.zeros(seeds.shape, dtype=np.float32)
        boxes = seed_regions(seeds, self.config.min_region_px, self.config.margin_px, pixel_area_m2,
                             self.config.min_region_m2)
        if not boxes:
            return out
        with torch.inference_mode():
            for x0, y0, x1, y1 in boxes:
                features = seam_features(rgb[y0:y1, x0:x1], height[y0:y1, x0:x1], seeds[y0:y1, x0:x1])
                # channels-last runs the convolutions about twice as fast on a CPU
                batch = torch.from_numpy(features)[None].contiguous(memory_format=torch.channels_last)
                logits = self.network(batch)[0, 0]
                window = torch.sigmoid(logits).numpy()
                out[y0:y1, x0:x1] = np.maximum(out[y0:y1, x0:x1], window)
        return out

    def boundaries(self, rgb: np.ndarray, height: np.ndarray, seeds: np.ndarray,
                   pixel_area_m2: np.ndarray | None = None) -> np.ndarray:
        cut = self.probabilities(rgb, height, seeds, pixel_area_m2) > self.config.threshold
        if self.config.grow_px > 0:
            size = 2 * self.config.grow_px + 1
            cut = cv2.dilate(cut.view(np.uint8), np.ones((size, size), np.uint8)).view(bool)
        return cut

    def save(self, directory: Path, metadata: dict | None = None) -> None:
        """config.json and model.safetensors in directory, written atomically file by file."""
        save_network(directory, self.network, {"seam_net": asdict(self.config), "features": list(FEATURES),
                                                **(metadata or {})})

    @classmethod
    def load(cls, directory: Path) -> "LearnedSeams":
        """Raises FileNotFoundError without a model, ValueError when it does not fit this code."""
        import torch

        network, config = load_network(directory, "seam", FEATURES, "seam_net", SeamNetConfig.from_dict, build_network)
        network.to(memory_format=torch.channels_last)
        return cls(network=network, config=config)
