"""Pinhole camera geometry: pixels and depth <-> the camera's optical frame <-> the robot base frame.

Conventions (the ROS ones, so sensor_msgs/CameraInfo maps one to one):
- The optical frame has z forward (along the viewing axis), x right and y down in the image.
- Pixel (u, v) = (column, row); the centre of pixel (i, j) is at u = i, v = j, so
  x / z = (u - cx) / fx and y / z = (v - cy) / fy.
- Depth images hold the distance along the optical axis (the optical-frame z), in metres, as the
  simulator and RealSense-style sensors give them; it is not the Euclidean ray length.
- camera_pose is the 4x4 homogeneous transform of the optical frame in the base frame:
  p_base = R @ p_optical + t.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class CameraIntrinsics:
    fx: float
    fy: float
    cx: float
    cy: float
    width: int
    height: int

    @classmethod
    def from_any(cls, other) -> "CameraIntrinsics":
        """Copy any object with fx, fy, cx, cy, width, height attributes (e.g. the simulator's)."""
        if isinstance(other, cls):
            return other
        return cls(fx=float(other.fx), fy=float(other.fy), cx=float(other.cx), cy=float(other.cy),
                   width=int(other.width), height=int(other.height))

    @classmethod
    def from_fovy(cls, fovy_deg: float, width: int, height: int) -> "CameraIntrinsics":
        """Square pixels, principal point at the image centre, vertical field of view fovy."""
        f = 0.5 * height / np.tan(np.deg2rad(fovy_deg) / 2.0)
        return cls(fx=f, fy=f, cx=(width - 1) / 2.0, cy=(height - 1) / 2.0, width=width, height=height)

    def matrix(self) -> np.ndarray:
        """The 3x3 camera matrix K (CameraInfo.k)."""
        return np.array([[self.fx, 0.0, self.cx], [0.0, self.fy, self.cy], [0.0, 0.0, 1.0]])


def validate_pose(camera_pose: np.ndarray) -> np.ndarray:
    pose = np.asarray(camera_pose, dtype=np.float64)
    if pose.shape != (4, 4):
        raise ValueError(f"camera_pose must be a 4x4 matrix, got shape {pose.shape}")
    rotation = pose[:3, :3]
    if not np.allclose(rotation.T @ rotation, np.eye(3), atol=1e-4) or np.linalg.det(rotation) < 0:
        raise ValueError("camera_pose rotation is not a proper rotation matrix")
    return pose


def pixel_rays(intrinsics: CameraIntrinsics) -> tuple[np.ndarray, np.ndarray]:
    """Per-pixel (x/z, y/z) of the optical frame: two (H, W) float32 arrays."""
    u = (np.arange(intrinsics.width, dtype=np.float32) - np.float32(intrinsics.cx)) / np.float32(intrinsics.fx)
    v = (np.arange(intrinsics.height, dtype=np.float32) - np.float32(intrinsics.cy)) / np.float32(intrinsics.fy)
    return np.broadcast_to(u[None, :], (intrinsics.height, intrinsics.width)), \
        np.broadcast_to(v[:, None], (intrinsics.height, intrinsics.width))


def pixels_to_optical(u: np.ndarray, v: np.ndarray, depth: np.ndarray,
                      intrinsics: CameraIntrinsics) -> np.ndarray:
    """Pixels (u, v) with depth z -> (N, 3) points in the optical frame."""
    z = np.asarray(depth, dtype=np.float64)
    x = (np.asarray(u, dtype=np.float64) - intrinsics.cx) / intrinsics.fx * z
    y = (np.asarray(v, dtype=np.float64) - intrinsics.cy) / intrinsics.fy * z
    return np.stack([x, y, z], axis=-1)


def optical_to_base(points_optical: np.ndarray, camera_pose: np.ndarray) -> np.ndarray:
    pose = np.asarray(camera_pose, dtype=np.float64)
    return np.asarray(points_optical) @ pose[:3, :3].T + pose[:3, 3]


def base_to_optical(points_base: np.ndarray, camera_pose: np.ndarray) -> np.ndarray:
    pose = np.asarray(camera_pose, dtype=np.float64)
    return (np.asarray(points_base, dtype=np.float64) - pose[:3, 3]) @ pose[:3, :3]


def pixels_to_base(u: np.ndarray, v: np.ndarray, depth: np.ndarray, intrinsics: CameraIntrinsics,
                   camera_pose: np.ndarray) -> np.ndarray:
    """Pixels with depth -> (N, 3) points in the base frame."""
    return optical_to_base(pixels_to_optical(u, v, depth, intrinsics), camera_pose)


def project_optical(points_optical: np.ndarray, intrinsics: CameraIntrinsics) -> tuple[np.ndarray, np.ndarray]:
    """(N, 3) optical-frame points -> pixel coordinates (u, v) and depth z."""
    p = np.asarray(points_optical, dtype=np.float64)
    z = p[..., 2]
    with np.errstate(divide="ignore", invalid="ignore"):
        u = intrinsics.fx * p[..., 0] / z + intrinsics.cx
        v = intrinsics.fy * p[..., 1] / z + intrinsics.cy
    return np.stack([u, v], axis=-1), z


def project_base(points_base: np.ndarray, intrinsics: CameraIntrinsics,
                 camera_pose: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(N, 3) base-frame points -> pixel coordinates (N, 2) and depth along the optical axis (N,)."""
    return project_optical(base_to_optical(points_base, camera_pose), intrinsics)


def depth_to_base_image(depth: np.ndarray, intrinsics: CameraIntrinsics, camera_pose: np.ndarray) -> np.ndarray:
    """A whole depth image -> (H, W, 3) float32 base-frame points (NaN where depth is invalid)."""
    if depth.shape != (intrinsics.height, intrinsics.width):
        raise ValueError(f"depth is {depth.shape[1]}x{depth.shape[0]} but the intrinsics are "
                         f"{intrinsics.width}x{intrinsics.height}")
    z = depth.astype(np.float32, copy=False)
    valid = np.isfinite(z) & (z > 0)
    z = np.where(valid, z, np.float32(np.nan))
    x_over_z, y_over_z = pixel_rays(intrinsics)
    pose = np.asarray(camera_pose, dtype=np.float32)
    rotation, translation = pose[:3, :3], pose[:3, 3]
    # p_base = R @ (x, y, 1) * z + t, written per output axis so numpy never builds (H, W, 3, 3).
    out = np.empty(depth.shape + (3,), dtype=np.float32)
    for axis in range(3):
        r0, r1, r2 = rotation[axis]
        out[..., axis] = (r0 * x_over_z + r1 * y_over_z + r2) * z + translation[axis]
    return out


def look_at_pose(eye: np.ndarray, target: np.ndarray, up: np.ndarray = (0.0, 0.0, 1.0)) -> np.ndarray:
    """The optical-frame pose of a camera at eye looking at target, image 'up' towards +up."""
    eye = np.asarray(eye, dtype=np.float64)
    z_axis = np.asarray(target, dtype=np.float64) - eye
    z_axis /= np.linalg.norm(z_axis)
    up = np.asarray(up, dtype=np.float64)
    x_axis = np.cross(z_axis, up)
    if np.linalg.norm(x_axis) < 1e-9:
        raise ValueError("viewing direction is parallel to up; pick another up vector")
    x_axis /= np.linalg.norm(x_axis)
    y_axis = np.cross(z_axis, x_axis)
    pose = np.eye(4)
    pose[:3, 0], pose[:3, 1], pose[:3, 2], pose[:3, 3] = x_axis, y_axis, z_axis, eye
    return pose


def quaternion_wxyz_to_matrix(quat_wxyz) -> np.ndarray:
    w, x, y, z = (float(c) for c in quat_wxyz)
    norm = np.sqrt(w * w + x * x + y * y + z * z)
    if norm < 1e-12:
        raise ValueError("zero quaternion")
    w, x, y, z = w / norm, x / norm, y / norm, z / norm
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
        [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
        [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
    ])


def matrix_to_quaternion_wxyz(rotation: np.ndarray) -> np.ndarray:
    r = np.asarray(rotation, dtype=np.float64)
    trace = np.trace(r)
    if trace > 0:
        s = 2.0 * np.sqrt(trace + 1.0)
        q = [0.25 * s, (r[2, 1] - r[1, 2]) / s, (r[0, 2] - r[2, 0]) / s, (r[1, 0] - r[0, 1]) / s]
    elif r[0, 0] > r[1, 1] and r[0, 0] > r[2, 2]:
        s = 2.0 * np.sqrt(1.0 + r[0, 0] - r[1, 1] - r[2, 2])
        q = [(r[2, 1] - r[1, 2]) / s, 0.25 * s, (r[0, 1] + r[1, 0]) / s, (r[0, 2] + r[2, 0]) / s]
    elif r[1, 1] > r[2, 2]:
        s = 2.0 * np.sqrt(1.0 + r[1, 1] - r[0, 0] - r[2, 2])
        q = [(r[0, 2] - r[2, 0]) / s, (r[0, 1] + r[1, 0]) / s, 0.25 * s, (r[1, 2] + r[2, 1]) / s]
    else:
        s = 2.0 * np.sqrt(1.0 + r[2, 2] - r[0, 0] - r[1, 1])
        q = [(r[1, 0] - r[0, 1]) / s, (r[0, 2] + r[2, 0]) / s, (r[1, 2] + r[2, 1]) / s, 0.25 * s]
    q = np.array(q)
    return q if q[0] >= 0 else -q


def pose_matrix(position_xyz, quat_wxyz) -> np.ndarray:
    pose = np.eye(4)
    pose[:3, :3] = quaternion_wxyz_to_matrix(quat_wxyz)
    pose[:3, 3] = np.asarray(position_xyz, dtype=np.float64)
    return pose
