"""Learned footprints: where an irregular object stands, from the part of it a camera sees.

An oblique camera sees a figurine's near side and top, not its far side; a noisy sensor loses
thin tails, horns and fins at their edges. The rectangle around the visible points is then off
the object's centre and turned away from its axis. FootprintNet reads a top-down raster of the
object's visible points (occupancy and height per cell, in a frame whose x axis is the camera's
horizontal viewing direction) and the camera's elevation, and predicts the offset of the
object's box centre from the visible rectangle's centre and the object's heading. Box-like
footprints (blocks) keep their exact minimum-area rectangle; TableSegmenter asks a
FootprintRefiner only for irregular ones (`TableSegmenter(footprints=LearnedFootprints.load(DIR))`).

It is trained from scratch on the project's own renders (`hiviscont train-footprints`,
hiviscont.perception.footprint_training); weights are safetensors with a JSON configuration.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, field
from pathlib import Path

import numpy as np

from hiviscont.perception.model_files import load_network, save_network

FEATURES = ("occupied", "top_height", "point_density")
HEIGHT_SCALE_M = 0.01    # heights and offsets enter and leave the network in centimetres
DENSITY_SCALE = 20.0     # points per cell at which the density channel reads 1


@dataclass(frozen=True)
class FootprintNetConfig:
    cells: int = 32               # raster side
    cell_m: float = 0.003         # raster cell (the raster spans cells * cell_m)
    channels: int = 24
    hidden: int = 64
    max_offset_m: float = 0.03    # predicted centre offsets are clipped to this

    @classmethod
    def from_dict(cls, values: dict) -> "FootprintNetConfig":
        return cls(**{k: v for k, v in dict(values).items() if k in cls.__dataclass_fields__})


@dataclass(frozen=True)
class FootprintQuery:
    """One irregular object as a refiner sees it (table-plane coordinates, metres)."""

    points_ab: np.ndarray    # (N, 2) visible points projected onto the table plane
    heights: np.ndarray      # (N,) their heights above it
    centre_ab: np.ndarray    # (2,) centre of the visible footprint rectangle
    yaw: float               # its heading, radians
    camera_ab: np.ndarray    # (2,) the camera's position projected onto the table plane
    camera_height_m: float   # the camera's height above the table


def shipped_model_dir() -> Path:
    """The model trained by the project and shipped with it (sim_assets/models/footprints)."""
    from hiviscont.paths import sim_assets_dir
    return sim_assets_dir() / "models" / "footprints"


def view_frame(query: FootprintQuery) -> np.ndarray:
    """(2, 2) rotation whose columns are the horizontal viewing direction and its left normal."""
    direction = np.asarray(query.centre_ab, np.float64) - np.asarray(query.camera_ab, np.float64)
    norm = float(np.hypot(direction[0], direction[1]))
    u = direction / norm if norm > 1e-6 else np.array([1.0, 0.0])
    return np.array([[u[0], -u[1]], [u[1], u[0]]])


def elevation(query: FootprintQuery) -> float:
    distance = float(np.hypot(*(np.asarray(query.centre_ab, np.float64) - np.asarray(query.camera_ab, np.float64))))
    return math.atan2(float(query.camera_height_m), distance)


def footprint_features(query: FootprintQuery, config: FootprintNetConfig) -> tuple[np.ndarray, np.ndarray]:
    """(3, cells, cells) raster in the view frame around the visible centre and (2,) scalars
    (sine and cosine of the camera's elevation)."""
    rasters, scalars = batch_features([query], config)
    return rasters[0], scalars[0]


def batch_features(queries: list[FootprintQuery], config: FootprintNetConfig) -> tuple[np.ndarray, np.ndarray]:
    """footprint_features of many queries at once: (n, 3, cells, cells) and (n, 2)."""
    cells, size = config.cells, config.cells * config.cells
    local, owner, heights = [], [], []
    for number, query in enumerate(queries):
        points = np.asarray(query.points_ab, np.float64) - np.asarray(query.centre_ab, np.float64)
        local.append(points @ view_frame(query))
        owner.append(np.full(len(points), number, dtype=np.int64))
        heights.append(np.asarray(query.heights, np.float64))
    local, owner, heights = np.concatenate(local), np.concatenate(owner), np.concatenate(heights)
    ij = np.floor(local / config.cell_m).astype(np.int64) + cells // 2
    inside = (ij >= 0).all(axis=1) & (ij < cells).all(axis=1)
    # rows across the view, columns along it
    flat = owner[inside] * size + ij[inside, 1] * cells + ij[inside, 0]
    count = np.bincount(flat, minlength=len(queries) * size).astype(np.float32)
    top = np.zeros(len(queries) * size, dtype=np.float64)
    np.maximum.at(top, flat, np.clip(np.nan_to_num(heights[inside], nan=0.0), 0.0, None))
    rasters = np.stack([(count > 0).astype(np.float32), (top / HEIGHT_SCALE_M).astype(np.float32),
                        np.minimum(count / DENSITY_SCALE, 1.0)]).reshape(len(FEATURES), len(queries), cells, cells)
    rasters = np.ascontiguousarray(rasters.transpose(1, 0, 2, 3))
    angles = np.array([elevation(q) for q in queries])
    return rasters, np.stack([np.sin(angles), np.cos(angles)], axis=1).astype(np.float32)


def build_network(config: FootprintNetConfig):
    """A stride-2 4x4 stem and two 3x3 conv + pool stages (32 -> 4 cells), then the elevation
    joins a small MLP: 4 outputs (centre offset along and across the view in cm, cos and sin of
    twice the heading in the view frame)."""
    import torch
    import torch.nn as nn

    c = config.channels

    class FootprintNet(nn.Module):
        def __init__(self) -> None:
            super().__init__()
            self.features = nn.Sequential(
                nn.Conv2d(len(FEATURES), c, 4, stride=2, padding=1), nn.ReLU(),
                nn.Conv2d(c, c, 3, padding=1), nn.ReLU(), nn.MaxPool2d(2),
                nn.Conv2d(c, c, 3, padding=1), nn.ReLU(), nn.MaxPool2d(2),
                nn.Flatten())
            flat = c * (config.cells // 8) ** 2
            self.head = nn.Sequential(nn.Linear(flat + 2, config.hidden), nn.ReLU(), nn.Linear(config.hidden, 4))

        def forward(self, raster, scalars):
            return self.head(torch.cat([self.features(raster), scalars], dim=1))

    return FootprintNet()


def decode(outputs: np.ndarray, queries: list[FootprintQuery], config: FootprintNetConfig
           ) -> list[tuple[np.ndarray, float]]:
    """Network outputs -> (centre_ab, yaw) per query, yaw in (-pi/2, pi/2]."""
    results = []
    for out, query in zip(outputs, queries):
        rotation = view_frame(query)
        offset = np.clip(out[:2] * HEIGHT_SCALE_M, -config.max_offset_m, config.max_offset_m)
        centre = np.asarray(query.centre_ab, np.float64) + rotation @ offset
        heading = math.atan2(rotation[1, 0], rotation[0, 0]) + 0.5 * math.atan2(float(out[3]), float(out[2]))
        heading = (heading + math.pi / 2) % math.pi - math.pi / 2
        results.append((centre, math.pi / 2 if heading == -math.pi / 2 else heading))
    return results


@dataclass
class LearnedFootprints:
    """A trained FootprintNet as the segmenter's FootprintRefiner."""

    network: object
    config: FootprintNetConfig = field(default_factory=FootprintNetConfig)

    def refine(self, queries: list[FootprintQuery]) -> list[tuple[np.ndarray, float]]:
        import torch

        if not queries:
            return []
        rasters, scalars = batch_features(queries, self.config)
        with torch.inference_mode():
            outputs = self.network(torch.from_numpy(rasters), torch.from_numpy(scalars)).numpy()
        return decode(outputs, queries, self.config)

    def save(self, directory: Path, metadata: dict | None = None) -> None:
        """config.json and model.safetensors in directory, written atomically file by file."""
        save_network(directory, self.network, {"footprint_net": asdict(self.config), "features": list(FEATURES),
                                                **(metadata or {})})

    @classmethod
    def load(cls, directory: Path) -> "LearnedFootprints":
        """Raises FileNotFoundError without a model, ValueError when it does not fit this code."""
        network, config = load_network(directory, "footprint", FEATURES, "footprint_net", FootprintNetConfig.from_dict, build_network)
        return cls(network=network, config=config)
