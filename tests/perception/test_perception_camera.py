"""Camera geometry: pixels + depth <-> optical frame <-> base frame, and pose helpers."""

from __future__ import annotations

import numpy as np
import pytest

from hiviscont.perception.camera import (CameraIntrinsics, base_to_optical, depth_to_base_image, look_at_pose,
                                         matrix_to_quaternion_wxyz, optical_to_base, pixels_to_base,
                                         pose_matrix, project_base, quaternion_wxyz_to_matrix, validate_pose)

CAM = CameraIntrinsics.from_fovy(45.0, 640, 480)


def oblique_pose() -> np.ndarray:
    return look_at_pose(eye=(0.2, -0.5, 0.42), target=(0.48, -0.24, 0.0))


def test_intrinsics_from_fovy_centre_and_focal():
    assert CAM.cx == pytest.approx(319.5) and CAM.cy == pytest.approx(239.5)
    assert CAM.fx == pytest.approx(240.0 / np.tan(np.deg2rad(22.5)))
    assert CAM.matrix()[0, 2] == pytest.approx(319.5)


def test_pixel_depth_to_base_and_back_round_trip():
    rng = np.random.default_rng(1)
    pose = oblique_pose()
    u, v = rng.uniform(0, 639, 200), rng.uniform(0, 479, 200)
    depth = rng.uniform(0.2, 2.0, 200)
    points = pixels_to_base(u, v, depth, CAM, pose)
    uv, z = project_base(points, CAM, pose)
    np.testing.assert_allclose(uv[:, 0], u, atol=1e-6)
    np.testing.assert_allclose(uv[:, 1], v, atol=1e-6)
    np.testing.assert_allclose(z, depth, atol=1e-9)
    np.testing.assert_allclose(base_to_optical(optical_to_base(points, pose), pose), points, atol=1e-12)


def test_principal_point_lies_on_the_optical_axis():
    pose = look_at_pose(eye=(0.45, 0.22, 0.55), target=(0.45, 0.22, 0.0), up=(1.0, 0.0, 0.0))
    point = pixels_to_base(np.array([CAM.cx]), np.array([CAM.cy]), np.array([0.55]), CAM, pose)[0]
    np.testing.assert_allclose(point, [0.45, 0.22, 0.0], atol=1e-12)
    # image top is +x base, image right is -y base for the task camera (workcell.py)
    right = pixels_to_base(np.array([CAM.cx + 100]), np.array([CAM.cy]), np.array([0.55]), CAM, pose)[0]
    up = pixels_to_base(np.array([CAM.cx]), np.array([CAM.cy - 100]), np.array([0.55]), CAM, pose)[0]
    assert right[1] < 0.22 and abs(right[0] - 0.45) < 1e-9
    assert up[0] > 0.45 and abs(up[1] - 0.22) < 1e-9


def test_depth_image_back_projection_matches_per_pixel_formula_and_marks_invalid():
    rng = np.random.default_rng(2)
    depth = rng.uniform(0.3, 1.0, (480, 640)).astype(np.float32)
    depth[10, 20] = 0.0
    depth[11, 21] = np.inf
    depth[12, 22] = np.nan
    pose = oblique_pose()
    image = depth_to_base_image(depth, CAM, pose)
    rows, cols = np.array([0, 100, 479]), np.array([0, 300, 639])
    expected = pixels_to_base(cols, rows, depth[rows, cols], CAM, pose)
    np.testing.assert_allclose(image[rows, cols], expected, atol=1e-5)
    assert np.isnan(image[10, 20]).all() and np.isnan(image[11, 21]).all() and np.isnan(image[12, 22]).all()
    with pytest.raises(ValueError):
        depth_to_base_image(depth[:-1], CAM, pose)


def test_quaternion_round_trip_and_pose_matrix():
    rng = np.random.default_rng(3)
    for _ in range(20):
        q = rng.normal(size=4)
        q /= np.linalg.norm(q)
        q = q if q[0] >= 0 else -q
        r = quaternion_wxyz_to_matrix(q)
        np.testing.assert_allclose(r.T @ r, np.eye(3), atol=1e-12)
        np.testing.assert_allclose(matrix_to_quaternion_wxyz(r), q, atol=1e-9)
    pose = pose_matrix((1, 2, 3), (np.cos(0.5), 0, 0, np.sin(0.5)))
    np.testing.assert_allclose(pose[:3, 3], [1, 2, 3])
    np.testing.assert_allclose(pose[:3, 0], [np.cos(1.0), np.sin(1.0), 0], atol=1e-12)


def test_look_at_is_a_proper_rotation_and_bad_poses_are_rejected():
    pose = oblique_pose()
    validate_pose(pose)
    assert np.linalg.det(pose[:3, :3]) == pytest.approx(1.0)
    bad = pose.copy()
    bad[:3, 0] *= -1  # a reflection
    with pytest.raises(ValueError):
        validate_pose(bad)
    with pytest.raises(ValueError):
        validate_pose(np.eye(3))
    with pytest.raises(ValueError):
        look_at_pose(eye=(0, 0, 1), target=(0, 0, 0), up=(0, 0, 1))
