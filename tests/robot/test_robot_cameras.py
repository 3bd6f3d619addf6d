"""Camera model: block corners projected with the intrinsics and optical-frame pose land on the
block's pixels in MuJoCo's segmentation render; depth is metres along the optical axis."""

from __future__ import annotations

import numpy as np
import pytest

from hiviscont.robot.simulation import Simulation, SpawnRequest

CASES = [
    ("pick_camera", "red_square_block", (0.47, -0.22, 0.0), 0.4),
    ("pick_camera", "wood_long_rectangular_tile", (0.42, -0.28, 0.0), -0.9),
    ("task_camera", "blue_short_rectangular_block", (0.47, 0.20, 0.0), 0.3),
]


def box_corners(position, yaw, size) -> np.ndarray:
    c, s = np.cos(yaw), np.sin(yaw)
    rot = np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])
    signs = np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)])
    return (signs * np.asarray(size) / 2) @ rot.T + position


def project(points_base, intrinsics, camera_pose) -> np.ndarray:
    base_to_cam = np.linalg.inv(camera_pose)
    cam = points_base @ base_to_cam[:3, :3].T + base_to_cam[:3, 3]
    u = intrinsics.fx * cam[:, 0] / cam[:, 2] + intrinsics.cx
    v = intrinsics.fy * cam[:, 1] / cam[:, 2] + intrinsics.cy
    return np.column_stack([u, v])


@pytest.fixture(scope="module")
def sim():
    simulation = Simulation()
    yield simulation
    simulation.close()


@pytest.mark.parametrize("camera,object_type,position,yaw", CASES)
def test_projected_corners_match_segmentation(sim, camera, object_type, position, yaw):
    sim.reset()
    (name,) = sim.spawn([SpawnRequest("probe", object_type, position, yaw)])
    sim.step(0.2)
    pose = sim.object_pose(name)
    corners = box_corners(np.asarray(pose.position), pose.yaw, sim.object_size(name))
    pixels = project(corners, sim.camera_intrinsics(camera), sim.camera_pose(camera))
    mask = sim.render_instance_masks(camera)[name]
    rows, cols = np.nonzero(mask)
    # The silhouette of a box is the convex hull of its projected corners: compare extents.
    mask_box = np.array([cols.min(), rows.min(), cols.max() + 1, rows.max() + 1], dtype=float)
    corner_box = np.array([pixels[:, 0].min() + 0.5, pixels[:, 1].min() + 0.5,
                           pixels[:, 0].max() + 0.5, pixels[:, 1].max() + 0.5])
    assert np.abs(mask_box - corner_box).max() <= 2.0, (mask_box, corner_box)


def test_depth_is_along_optical_axis(sim):
    sim.reset()
    (name,) = sim.spawn([SpawnRequest("probe", "green_square_block", (0.45, 0.22, 0.0), 0.0)])
    sim.step(0.2)
    rgb, depth = sim.render_rgbd("task_camera")
    assert rgb.shape == (480, 640, 3) and rgb.dtype == np.uint8 and depth.dtype == np.float32
    intrinsics = sim.camera_intrinsics("task_camera")
    pose = sim.camera_pose("task_camera")
    # The block's top face is 0.03 m above the table; the camera looks straight down.
    top = np.array([[0.45, 0.22, 0.03]])
    u, v = project(top, intrinsics, pose)[0]
    expected = pose[2, 3] - 0.03
    assert abs(float(depth[int(round(v)), int(round(u))]) - expected) < 2e-3
    # The task camera's image top is +x base and image right is -y base.
    assert np.allclose(pose[:3, 0], (0, -1, 0), atol=1e-9) and np.allclose(pose[:3, 1], (-1, 0, 0), atol=1e-9)
