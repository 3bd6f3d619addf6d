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

OWN_FEATURES = ("occupied", "top_height", "point_density")      # the object's own visible points
FEATURES = (*OWN_FEATURES, "table_seen", "raised_top")          # and, with context, the view around it
HEIGHT_SCALE_M = 0.01    # heights and offsets enter and leave the network in centimetres
DENSITY_SCALE = 20.0     # points per cell at which the density channel reads 1
SCALARS = 3              # sine and cosine of the camera's elevation, the measured top
OUTPUTS = 5              # centre offset (2), doubled heading (2), top offset


@dataclass(frozen=True)
class FootprintNetConfig:
    cells: int = 32               # raster side
    cell_m: float = 0.003         # raster cell (the raster spans cells * cell_m)
    channels: int = 32
    hidden: int = 96
    max_offset_m: float = 0.03    # predicted centre offsets are clipped to this
    max_top_offset_m: float = 0.02   # and corrections of the measured top to this
    context: bool = False         # also read the table and raised points around the object (FEATURES)

    @property
    def features(self) -> tuple[str, ...]:
        return FEATURES if self.context else OWN_FEATURES

    @classmethod
    def from_dict(cls, values: dict) -> "FootprintNetConfig":
        return cls(**{k: v for k, v in dict(values).items() if k in cls.__dataclass_fields__})


@dataclass(frozen=True)
class FootprintContext:
    """What else one view saw around its irregular objects, on a top-down grid of the table plane.

    Table seen in a cell means no object stands there; a raised point is any object's (this
    one's, a neighbour's that may hide it); a cell with neither was not seen, where a hidden
    part can be."""

    lo_ab: np.ndarray        # (2,) table-plane coordinates of the grid's corner
    cell_m: float
    table_seen: np.ndarray   # (rows, cols) float32: 1 where table points fell in the cell (rows: b, cols: a)
    raised_top: np.ndarray   # (rows, cols) float32: the highest raised point in the cell (m), 0 without

    @classmethod
    def from_points(cls, table_ab: np.ndarray, raised_ab: np.ndarray, raised_heights: np.ndarray,
                    lo_ab: np.ndarray, hi_ab: np.ndarray, cell_m: float) -> "FootprintContext":
        lo = np.asarray(lo_ab, np.float64)
        shape = tuple(int(v) for v in np.ceil((np.asarray(hi_ab, np.float64) - lo) / cell_m)[::-1] + 1)
        table_seen = np.zeros(shape, dtype=np.float32)
        raised_top = np.zeros(shape, dtype=np.float32)
        for points, grid, values in ((table_ab, table_seen, None), (raised_ab, raised_top, raised_heights)):
            points = np.asarray(points).reshape(-1, 2)
            # cell coordinates column by column; truncation is the floor once they are >= 0
            u = (points[:, 0].astype(np.float64) - lo[0]) / cell_m
            v = (points[:, 1].astype(np.float64) - lo[1]) / cell_m
            inside = (u >= 0) & (v >= 0) & (u < shape[1]) & (v < shape[0])
            flat = v[inside].astype(np.int64) * shape[1] + u[inside].astype(np.int64)
            if values is None:
                grid.reshape(-1)[flat] = 1.0
            else:
                np.maximum.at(grid.reshape(-1), flat, np.clip(np.asarray(values, np.float32)[inside], 0.0, None))
        return cls(lo, float(cell_m), table_seen, raised_top)

    def sample(self, ab: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(table_seen, raised_top) of the cells holding the points ab (..., 2); 0 outside the grid."""
        ij = np.floor((np.asarray(ab, np.float64) - self.lo_ab) / self.cell_m).astype(np.int64)
        rows, cols = self.table_seen.shape
        inside = (ij[..., 0] >= 0) & (ij[..., 1] >= 0) & (ij[..., 0] < cols) & (ij[..., 1] < rows)
        flat = np.where(inside, ij[..., 1] * cols + ij[..., 0], 0)
        return (np.where(inside, self.table_seen.reshape(-1)[flat], 0.0),
                np.where(inside, self.raised_top.reshape(-1)[flat], 0.0))


@dataclass(frozen=True)
class FootprintQuery:
    """One irregular object as a refiner sees it (table-plane coordinates, metres)."""

    points_ab: np.ndarray    # (N, 2) visible points projected onto the table plane
    heights: np.ndarray      # (N,) their heights above it
    centre_ab: np.ndarray    # (2,) centre of the visible footprint rectangle
    yaw: float               # its heading, radians
    camera_ab: np.ndarray    # (2,) the camera's position projected onto the table plane
    camera_height_m: float   # the camera's height above the table
    top_m: float = 0.0       # the top the segmenter measured (a quantile of the visible heights)
    context: FootprintContext | None = None   # the view around it; None reads as nothing seen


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


def context_reach_m(config: FootprintNetConfig) -> float:
    """How far from a query's centre its raster reaches in any direction (the raster turns)."""
    return 0.5 * config.cells * config.cell_m * math.sqrt(2.0) + config.cell_m


def footprint_features(query: FootprintQuery, config: FootprintNetConfig) -> tuple[np.ndarray, np.ndarray]:
    """(5, cells, cells) raster in the view frame around the visible centre and (3,) scalars
    (sine and cosine of the camera's elevation, the measured top in cm)."""
    rasters, scalars = batch_features([query], config)
    return rasters[0], scalars[0]


def batch_features(queries: list[FootprintQuery], config: FootprintNetConfig) -> tuple[np.ndarray, np.ndarray]:
    """footprint_features of many queries at once: (n, 5, cells, cells) and (n, 3)."""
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
    own = np.stack([(count > 0).astype(np.float32), (top / HEIGHT_SCALE_M).astype(np.float32),
                    np.minimum(count / DENSITY_SCALE, 1.0)]).reshape(3, len(queries), cells, cells)
    rasters = np.zeros((len(queries), len(config.features), cells, cells), dtype=np.float32)
    rasters[:, :3] = own.transpose(1, 0, 2, 3)
    if not config.context:
        return rasters, _scalars(queries)
    # cell centres in the view frame: columns along the view, rows across it
    offsets = (np.arange(cells) - cells // 2 + 0.5) * config.cell_m
    local_grid = np.stack(np.broadcast_arrays(offsets[None, :], offsets[:, None]), axis=-1)
    for number, query in enumerate(queries):
        if query.context is not None:
            ab = local_grid @ view_frame(query).T + np.asarray(query.centre_ab, np.float64)
            table_seen, raised_top = query.context.sample(ab)
            rasters[number, 3] = table_seen
            rasters[number, 4] = raised_top / HEIGHT_SCALE_M
    return rasters, _scalars(queries)


def _scalars(queries: list[FootprintQuery]) -> np.ndarray:
    angles = np.array([elevation(q) for q in queries])
    tops = np.array([q.top_m for q in queries]) / HEIGHT_SCALE_M
    return np.stack([np.sin(angles), np.cos(angles), tops], axis=1).astype(np.float32)


def build_network(config: FootprintNetConfig):
    """A stride-2 4x4 stem and two 3x3 conv + pool stages (32 -> 4 cells), then the elevation
    and the measured top join a small MLP: 5 outputs (centre offset along and across the view in
    cm, cos and sin of twice the heading in the view frame, the top's offset from the measured
    one in cm)."""
    import torch
    import torch.nn as nn

    c = config.channels

    class FootprintNet(nn.Module):
        def __init__(self) -> None:
            super().__init__()
            self.features = nn.Sequential(
                nn.Conv2d(len(config.features), c, 4, stride=2, padding=1), nn.ReLU(),
                nn.Conv2d(c, c, 3, padding=1), nn.ReLU(), nn.MaxPool2d(2),
                nn.Conv2d(c, c, 3, padding=1), nn.ReLU(), nn.MaxPool2d(2),
                nn.Flatten())
            flat = c * (config.cells // 8) ** 2
            self.head = nn.Sequential(nn.Linear(flat + SCALARS, config.hidden), nn.ReLU(), nn.Linear(config.hidden, OUTPUTS))

        def forward(self, raster, scalars):
            return self.head(torch.cat([self.features(raster), scalars], dim=1))

    return FootprintNet()


def decode(outputs: np.ndarray, queries: list[FootprintQuery], config: FootprintNetConfig
           ) -> list[tuple[np.ndarray, float, float]]:
    """Network outputs -> (centre_ab, yaw, top_m) per query, yaw in (-pi/2, pi/2]."""
    results = []
    for out, query in zip(outputs, queries):
        rotation = view_frame(query)
        offset = np.clip(out[:2] * HEIGHT_SCALE_M, -config.max_offset_m, config.max_offset_m)
        centre = np.asarray(query.centre_ab, np.float64) + rotation @ offset
        heading = math.atan2(rotation[1, 0], rotation[0, 0]) + 0.5 * math.atan2(float(out[3]), float(out[2]))
        heading = (heading + math.pi / 2) % math.pi - math.pi / 2
        top = query.top_m + float(np.clip(out[4] * HEIGHT_SCALE_M, -config.max_top_offset_m, config.max_top_offset_m))
        results.append((centre, math.pi / 2 if heading == -math.pi / 2 else heading, max(top, 0.0)))
    return results


@dataclass
class LearnedFootprints:
    """A trained FootprintNet as the segmenter's FootprintRefiner."""

    network: object
    config: FootprintNetConfig = field(default_factory=FootprintNetConfig)

    @property
    def context_cell_m(self) -> float | None:
        """The context grid's cell the segmenter builds for this network; None: it reads none."""
        return self.config.cell_m if self.config.context else None

    @property
    def context_reach_m(self) -> float:
        return context_reach_m(self.config)

    def refine(self, queries: list[FootprintQuery]) -> list[tuple[np.ndarray, float, float]]:
        import torch

        if not queries:
            return []
        rasters, scalars = batch_features(queries, self.config)
        with torch.inference_mode():
            outputs = self.network(torch.from_numpy(rasters), torch.from_numpy(scalars)).numpy()
        return decode(outputs, queries, self.config)

    def save(self, directory: Path, metadata: dict | None = None) -> None:
        """config.json and model.safetensors in directory, written atomically file by file."""
        save_network(directory, self.network, {"footprint_net": asdict(self.config), "features": list(self.config.features),
                                                **(metadata or {})})

    @classmethod
    def load(cls, directory: Path) -> "LearnedFootprints":
        """Raises FileNotFoundError without a model, ValueError when it does not fit this code."""
        import json

        config_path = Path(directory) / "config.json"
        declared = json.loads(config_path.read_text()).get("footprint_net", {}) if config_path.is_file() else {}
        features = FootprintNetConfig.from_dict(declared).features if isinstance(declared, dict) else FEATURES
        network, config = load_network(directory, "footprint", features, "footprint_net", FootprintNetConfig.from_dict, build_network)
        return cls(network=network, config=config)
