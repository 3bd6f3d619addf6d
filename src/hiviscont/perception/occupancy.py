"""Is a footprint on the table free? Answered from one depth image, as a real arm would.

The footprint (centre, yaw, length x width, bottom height; base frame) is shrunk by a margin, every
valid depth pixel is back-projected, and the points inside it are counted: those above the
footprint's bottom by more than a clearance (and below a ceiling, which leaves out the arm above)
are occupied. Regions to ignore (the object about to be picked) are cut out first.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from hiviscont.perception.camera import CameraIntrinsics, pixel_rays, validate_pose


@dataclass(frozen=True)
class FootprintRegion:
    """A rectangle on the table in the base frame: centre, yaw of its length, length, width."""

    x: float
    y: float
    yaw: float
    length: float
    width: float

    def contains(self, px: np.ndarray, py: np.ndarray, margin: float = 0.0) -> np.ndarray:
        c, s = math.cos(self.yaw), math.sin(self.yaw)
        dx, dy = px - self.x, py - self.y
        along, across = c * dx + s * dy, -s * dx + c * dy
        return (np.abs(along) <= self.length / 2 - margin) & (np.abs(across) <= self.width / 2 - margin)


@dataclass(frozen=True)
class OccupancyConfig:
    margin_m: float = 0.003  # shrink the footprint: neighbours may stand a few millimetres away
    clearance_m: float = 0.004  # points this far above the bottom are something in the way
    ceiling_m: float = 0.15  # points higher than this above the bottom are the arm, not an obstacle
    min_seen_pixels: int = 30  # fewer points inside the footprint: this view cannot tell
    blocked_fraction: float = 0.03  # of the seen points; a few stray pixels are not an object
    ignore_margin_m: float = 0.005  # widen ignored regions by this


@dataclass(frozen=True)
class OccupancyCheck:
    seen: int  # points of the view inside the footprint
    occupied: int  # of which stand above it
    highest_m: float  # highest occupied point above the footprint's bottom (0 if none)
    config: OccupancyConfig

    @property
    def conclusive(self) -> bool:
        return self.seen >= self.config.min_seen_pixels

    @property
    def blocked(self) -> bool:
        return self.conclusive and self.occupied > max(3, self.config.blocked_fraction * self.seen)


def footprint_occupancy(depth: np.ndarray, intrinsics, camera_pose: np.ndarray, region: FootprintRegion,
                        bottom_z: float, ignore: tuple[FootprintRegion, ...] = (),
                        config: OccupancyConfig | None = None) -> OccupancyCheck:
    config = config or OccupancyConfig()
    intrinsics = CameraIntrinsics.from_any(intrinsics)
    depth = np.asarray(depth, dtype=np.float32)
    if depth.shape != (intrinsics.height, intrinsics.width):
        raise ValueError(f"depth image {depth.shape} does not match the intrinsics "
                         f"({intrinsics.height}, {intrinsics.width})")
    pose = validate_pose(camera_pose)
    x_over_z, y_over_z = pixel_rays(intrinsics)
    z = depth.reshape(-1)
    valid = np.isfinite(z) & (z > 0)
    z = z[valid]
    optical = np.stack([x_over_z.reshape(-1)[valid] * z, y_over_z.reshape(-1)[valid] * z, z], axis=1)
    points = optical @ pose[:3, :3].T + pose[:3, 3]
    inside = region.contains(points[:, 0], points[:, 1], config.margin_m)
    for other in ignore:
        inside &= ~other.contains(points[:, 0], points[:, 1], -config.ignore_margin_m)
    height = points[inside, 2] - bottom_z
    height = height[height < config.ceiling_m]
    occupied = height[height > config.clearance_m]
    return OccupancyCheck(int(height.size), int(occupied.size), float(occupied.max()) if occupied.size else 0.0,
                          config)
