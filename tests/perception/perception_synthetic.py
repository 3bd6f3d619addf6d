"""Analytic RGB-D renders of boxes on the table plane z = 0, for perception unit tests.

Ray casting per pixel (vectorised): each pixel's ray meets the table plane and the slabs of each
yawed box; the nearest hit decides depth, colour and the instance mask. This is not the world
model (that is the robot simulator); it is a tiny exact scene with known answers.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from hiviscont.perception.camera import CameraIntrinsics, look_at_pose, pixel_rays, project_base

TABLE_RGB = np.array([92.0, 107.0, 128.0])  # the work cell's slate table, 0..255


@dataclass(frozen=True)
class Box:
    centre_xy: tuple[float, float]
    size_xyz: tuple[float, float, float]
    yaw: float
    rgb: tuple[int, int, int]

    @property
    def centroid(self) -> np.ndarray:
        return np.array([self.centre_xy[0], self.centre_xy[1], self.size_xyz[2] / 2])


def intrinsics(width: int = 640, height: int = 480, fovy_deg: float = 45.0) -> CameraIntrinsics:
    return CameraIntrinsics.from_fovy(fovy_deg, width, height)


def pick_camera_pose() -> np.ndarray:
    """Oblique, from in front of and beside the pick area (like the robot's pick camera)."""
    return look_at_pose(eye=(0.20, -0.50, 0.42), target=(0.48, -0.24, 0.0))


def task_camera_pose() -> np.ndarray:
    """Straight down over the task area, image top towards +x base."""
    return look_at_pose(eye=(0.45, 0.22, 0.62), target=(0.45, 0.22, 0.0), up=(1.0, 0.0, 0.0))


def render(boxes: list[Box], camera_pose: np.ndarray, cam: CameraIntrinsics,
           light=(0.3, -0.4, 0.85)) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """-> rgb (H, W, 3) uint8, depth (H, W) float32 metres along the optical axis, instance ids
    (H, W) int (-1 table, i = boxes[i])."""
    xz, yz = pixel_rays(cam)
    rotation, eye = camera_pose[:3, :3], camera_pose[:3, 3]
    directions = np.stack([xz, yz, np.ones_like(xz)], axis=-1).reshape(-1, 3) @ rotation.T  # t = z
    n = directions.shape[0]
    best_t = np.full(n, np.inf)
    best_id = np.full(n, -2, dtype=np.int64)
    best_normal = np.zeros((n, 3))
    with np.errstate(divide="ignore", invalid="ignore"):
        t_table = -eye[2] / directions[:, 2]
    hit = t_table > 0
    best_t[hit], best_id[hit] = t_table[hit], -1
    best_normal[hit] = (0.0, 0.0, 1.0)
    width = cam.width
    for index, box in enumerate(boxes):
        c, s = np.cos(box.yaw), np.sin(box.yaw)
        to_local = np.array([[c, s, 0.0], [-s, c, 0.0], [0.0, 0.0, 1.0]])
        half = np.asarray(box.size_xyz) / 2
        # Only the pixels inside the image box of the projected corners can see the box.
        signs = np.array(np.meshgrid([-1, 1], [-1, 1], [-1, 1])).reshape(3, -1).T
        corners = box.centroid + (signs * half) @ to_local
        uv, _ = project_base(corners, cam, camera_pose)
        u0, v0 = np.clip(np.floor(uv.min(axis=0)).astype(int) - 1, 0, [cam.width - 1, cam.height - 1])
        u1, v1 = np.clip(np.ceil(uv.max(axis=0)).astype(int) + 1, 0, [cam.width - 1, cam.height - 1])
        rows, cols = np.mgrid[v0:v1 + 1, u0:u1 + 1]
        pixels = (rows * width + cols).reshape(-1)
        origin = to_local @ (eye - box.centroid)
        d = directions[pixels] @ to_local.T
        with np.errstate(divide="ignore", invalid="ignore"):
            t1 = (-half - origin) / d
            t2 = (half - origin) / d
        t_near = np.minimum(t1, t2)
        t_enter = np.nanmax(t_near, axis=1)
        t_exit = np.nanmin(np.maximum(t1, t2), axis=1)
        hits = (t_enter <= t_exit) & (t_enter > 0) & (t_enter < best_t[pixels])
        if not hits.any():
            continue
        axis = np.nanargmax(t_near[hits], axis=1)
        k = int(hits.sum())
        local_normal = np.zeros((k, 3))
        local_normal[np.arange(k), axis] = -np.sign(d[hits][np.arange(k), axis])
        hit_pixels = pixels[hits]
        best_t[hit_pixels], best_id[hit_pixels] = t_enter[hits], index
        best_normal[hit_pixels] = local_normal @ to_local  # back to base
    light = np.asarray(light) / np.linalg.norm(light)
    shade = 0.45 + 0.55 * np.clip(best_normal @ light, 0.0, 1.0)
    colours = np.array([b.rgb for b in boxes] + [tuple(TABLE_RGB)], dtype=np.float64)
    base_colour = colours[np.where(best_id >= 0, best_id, len(boxes))]
    rgb = np.clip(base_colour * shade[:, None], 0, 255)
    rgb[best_id == -2] = 0
    depth = np.where(best_id == -2, np.inf, best_t).astype(np.float32)
    shape = (cam.height, cam.width)
    return rgb.reshape(shape + (3,)).astype(np.uint8), depth.reshape(shape), best_id.reshape(shape)


BLOCK_SIZES = [(0.03, 0.03, 0.03), (0.03, 0.03, 0.01), (0.06, 0.03, 0.03), (0.06, 0.03, 0.01),
               (0.09, 0.03, 0.01)]
BLOCK_COLOURS = [(40, 80, 200), (50, 160, 60), (235, 130, 30), (200, 40, 40), (190, 150, 100),
                 (230, 200, 40)]


def random_boxes(rng: np.random.Generator, count: int, area_centre, area_size,
                 gap: float = 0.025, tries: int = 2000) -> list[Box]:
    """Blocks at random poses whose footprints are at least gap apart (circle bound)."""
    boxes: list[Box] = []
    for _ in range(tries):
        if len(boxes) == count:
            break
        size = BLOCK_SIZES[rng.integers(len(BLOCK_SIZES))]
        radius = np.hypot(size[0], size[1]) / 2
        xy = np.asarray(area_centre) + (rng.random(2) - 0.5) * (np.asarray(area_size) - 2 * radius)
        if all(np.hypot(*(xy - b.centre_xy)) >= radius + np.hypot(*b.size_xyz[:2]) / 2 + gap for b in boxes):
            colour = BLOCK_COLOURS[rng.integers(len(BLOCK_COLOURS))]
            boxes.append(Box(tuple(xy), size, float(rng.uniform(-np.pi, np.pi)), colour))
    return boxes
