"""The RGB-D sensor model against the figures it is built from (Nguyen et al. 2012)."""

from __future__ import annotations

import math

import numpy as np

from hiviscont.perception.camera import CameraIntrinsics
from hiviscont.robot.sensor_model import (ColourNoise, DepthNoise, SceneCamera, SensorModel, SimulatedCamera,
                                          noisy_colour, noisy_depth, surface_incidence)

CAMERA = CameraIntrinsics(579.0, 579.0, 319.5, 239.5, 640, 480)


def test_axial_noise_matches_the_model_on_a_facing_plane():
    model = DepthNoise()
    depth = np.full((480, 640), 0.55, dtype=np.float32)
    measured = noisy_depth(depth, CAMERA, model, np.random.default_rng(0))
    valid = measured > 0
    assert 0.996 < valid.mean() < 0.9995  # random dropouts only
    expected = model.axial_sigma(np.array(0.55), np.array(0.0))
    step = 0.55 ** 2 * model.disparity_step_px / (CAMERA.fx * model.baseline_m)
    predicted = math.sqrt(float(expected) ** 2 + step ** 2 / 12)
    assert abs(float(measured[valid].std()) - predicted) < 0.15 * predicted
    assert abs(float(measured[valid].mean()) - 0.55) < 3e-4


def test_noise_grows_with_the_square_of_distance():
    model = DepthNoise()
    near, far = (noisy_depth(np.full((200, 200), z, np.float32), CameraIntrinsics(579, 579, 99.5, 99.5, 200, 200),
                             model, np.random.default_rng(1)) for z in (0.5, 1.5))
    assert far[far > 0].std() > 2.0 * near[near > 0].std()


def test_grazing_surfaces_and_the_far_side_of_edges_read_nothing():
    h, w = 240, 320
    cam = CameraIntrinsics(579.0, 579.0, (w - 1) / 2, (h - 1) / 2, w, h)
    # a plane tilted 85 degrees away from the camera along x
    u = (np.arange(w) - cam.cx) / cam.fx
    z0, slope = 0.5, math.tan(math.radians(85.0))
    tilted = np.tile((z0 / (1 - slope * u)).astype(np.float32), (h, 1))
    tilted[tilted <= 0] = 5.0
    grazing = noisy_depth(np.clip(tilted, 0.1, 5.0), cam, DepthNoise(dropout_rate=0.0), np.random.default_rng(2))
    assert (grazing[:, w // 2 - 20: w // 2 + 20] == 0).mean() > 0.95
    facing = np.degrees(surface_incidence(np.full((h, w), 0.5, np.float32), cam))
    assert float(facing[h // 2 - 5: h // 2 + 5, w // 2 - 5: w // 2 + 5].max()) < 1.0  # along the viewing ray
    assert 17.5 < float(facing[2, 2]) < 20.0  # the corner pixel's ray is 18.7 degrees off the normal
    # a 3 cm block on a table 0.5 m away: the table beside the block's edge is in shadow
    step = np.full((h, w), 0.5, np.float32)
    step[:, w // 2:] = 0.47
    edged = noisy_depth(step, cam, DepthNoise(dropout_rate=0.0, lateral_base_px=0.0, lateral_angular_px=0.0),
                        np.random.default_rng(3))
    assert (edged[10:-10, w // 2 - 2: w // 2] == 0).all() and (edged[10:-10, w // 2 + 1: w // 2 + 4] > 0).all()


def test_colour_noise_and_scene_automatics():
    rng = np.random.default_rng(4)
    grey = np.full((100, 100, 3), 128, np.uint8)
    scene = SceneCamera(1.0, (1.0, 1.0, 1.0))
    noisy = noisy_colour(grey, ColourNoise(), scene, rng).astype(float)
    assert abs(noisy.mean() - 128) < 0.5 and 1.5 < noisy.std() < 6.0
    warm = SceneCamera.draw(ColourNoise(temperature_range_k=(3500.0, 3500.0)), rng)
    assert warm.white_balance[0] > 1.0 > warm.white_balance[2]
    camera = SimulatedCamera.for_scene(SensorModel(), CAMERA, seed=5)
    again = SimulatedCamera.for_scene(SensorModel(), CAMERA, seed=5)
    depth = np.full((480, 640), 0.6, np.float32)
    rgb = np.full((480, 640, 3), 90, np.uint8)
    assert all(np.array_equal(a, b) for a, b in zip(camera.measure(rgb, depth), again.measure(rgb, depth)))
