"""What a real RGB-D camera does to a perfect render: depth noise, invalid and flying pixels, and
colour noise, exposure and white balance.

Depth follows the structured-light noise model of Nguyen, Izadi and Lovell ("Modeling Kinect
sensor noise for improved 3D reconstruction and tracking", 3DIMPVT 2012), measured on a Kinect:
- axial: sigma_z(z, theta) = 0.0012 + 0.0019 (z - 0.4)^2 + 0.0001 / sqrt(z) * theta^2 / (pi/2 - theta)^2  [m]
  (z in metres, theta the angle between the surface normal and the optical axis);
- lateral: sigma_L(theta) = 0.8 + 0.035 * theta / (pi/2 - theta)  [pixels];
- quantisation of disparity: a triangulating camera of baseline b and focal length f measures
  disparity d = f b / z in steps of 1/8 pixel (Kinect: b = 0.075 m, f = 580 px at 640 x 480);
- no depth where the surface is seen at grazing angles (theta > 78 degrees here, where the
  model's axial error passes a centimetre at half a metre), in the projector's shadow beside a depth
  edge (the far side of a discontinuity), and at a small rate of random dropouts.
Flying pixels (values between object and table at edges) come from the renderer's multisampling and
are kept, as are the lateral offsets, which smear edges over about a pixel.

Colour: per-pixel shot and read noise, and per-scene exposure gain and white balance (a colour
temperature between 3500 K and 6500 K moves the red and blue gains as a camera's auto white
balance leaves them). Light placement, intensity and table colour vary per scene in the world
(``SceneVariation``), not here.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from hiviscont.perception.camera import CameraIntrinsics


@dataclass(frozen=True)
class DepthNoise:
    axial_base_m: float = 0.0012
    axial_quadratic: float = 0.0019  # per (z - axial_reference_m)^2
    axial_reference_m: float = 0.4
    axial_angular: float = 0.0001
    lateral_base_px: float = 0.8
    lateral_angular_px: float = 0.035
    baseline_m: float = 0.075
    disparity_step_px: float = 1.0 / 8.0
    max_incidence_deg: float = 78.0
    edge_jump_m: float = 0.008  # a step this large between neighbours is a depth edge
    shadow_width_px: int = 2  # projector shadow beside an edge (on the far surface)
    dropout_rate: float = 0.002

    def axial_sigma(self, z: np.ndarray, theta: np.ndarray) -> np.ndarray:
        theta = np.minimum(theta, math.radians(89.0))
        return (self.axial_base_m + self.axial_quadratic * (z - self.axial_reference_m) ** 2
                + self.axial_angular / np.sqrt(np.maximum(z, 1e-3)) * theta ** 2 / (math.pi / 2 - theta) ** 2)

    def lateral_sigma(self, theta: np.ndarray) -> np.ndarray:
        theta = np.minimum(theta, math.radians(89.0))
        return self.lateral_base_px + self.lateral_angular_px * theta / (math.pi / 2 - theta)


@dataclass(frozen=True)
class ColourNoise:
    shot: float = 0.02  # std of the shot noise per unit intensity, sqrt-scaled
    read_noise: float = 1.5  # std, 8-bit levels
    exposure_range: tuple[float, float] = (0.85, 1.15)
    temperature_range_k: tuple[float, float] = (3500.0, 6500.0)


@dataclass(frozen=True)
class SensorModel:
    depth: DepthNoise = DepthNoise()
    colour: ColourNoise = ColourNoise()


@dataclass(frozen=True)
class SceneAppearance:
    """Per-scene lighting and table colour: a lab's lamps and table are not the renderer's defaults.

    The key light moves up to 0.3 m sideways and changes intensity by up to 30 %; the lights take
    a tint of their colour temperature; the table's colour moves by up to 0.04 per channel."""

    key_offset_xy: tuple[float, float] = (0.0, 0.0)
    key_gain: float = 1.0
    fill_gain: float = 1.0
    tint: tuple[float, float, float] = (1.0, 1.0, 1.0)
    table_shift: tuple[float, float, float] = (0.0, 0.0, 0.0)

    @staticmethod
    def draw(rng: np.random.Generator) -> SceneAppearance:
        warmth = float(rng.uniform(-1.0, 1.0))
        return SceneAppearance(key_offset_xy=tuple(float(v) for v in rng.uniform(-0.3, 0.3, 2)),
                               key_gain=float(rng.uniform(0.7, 1.3)), fill_gain=float(rng.uniform(0.5, 1.5)),
                               tint=(1.0 + 0.08 * warmth, 1.0, 1.0 - 0.08 * warmth),
                               table_shift=tuple(float(v) for v in rng.uniform(-0.04, 0.04, 3)))

    def apply(self, model) -> None:
        """Change a compiled world model (hiviscont.robot.world) in place; `apply` again after a rebuild."""
        tint = np.asarray(self.tint)
        key, fill = model.light("key").id, model.light("fill").id
        model.light_pos[key, :2] += np.asarray(self.key_offset_xy)
        model.light_diffuse[key] = np.clip(model.light_diffuse[key] * self.key_gain * tint, 0.0, 1.0)
        model.light_diffuse[fill] = np.clip(model.light_diffuse[fill] * self.fill_gain * tint, 0.0, 1.0)
        table = model.material("table").id
        model.mat_rgba[table, :3] = np.clip(model.mat_rgba[table, :3] + np.asarray(self.table_shift), 0.0, 1.0)


@dataclass(frozen=True)
class SceneCamera:
    """Per-scene settings a camera's automatics left where they are (drawn once per scene)."""

    exposure: float = 1.0
    white_balance: tuple[float, float, float] = (1.0, 1.0, 1.0)

    @staticmethod
    def draw(model: ColourNoise, rng: np.random.Generator) -> SceneCamera:
        exposure = float(rng.uniform(*model.exposure_range))
        kelvin = float(rng.uniform(*model.temperature_range_k))
        # Below the 5500 K the renders are balanced for the scene looks warmer (more red, less
        # blue), above it cooler; 20 % per 3000 K, as uncorrected indoor light shifts a camera.
        warmth = (5500.0 - kelvin) / 3000.0
        return SceneCamera(exposure, (1.0 + 0.2 * warmth, 1.0, 1.0 - 0.2 * warmth))


def surface_incidence(depth: np.ndarray, intrinsics: CameraIntrinsics) -> np.ndarray:
    """Angle (rad) between each pixel's surface normal and its viewing ray, from depth gradients.

    For z(u, v) seen through a pinhole, the normal is (-z_u fx, -z_v fy, z_u x fx + z_v y fy + z)
    with x = (u - cx) / fx, y = (v - cy) / fy, and its dot product with the ray (x, y, 1) is z."""
    import cv2

    depth = depth.astype(np.float32, copy=False)
    kernel = np.array([[-0.5, 0.0, 0.5]], dtype=np.float32)
    z_u = cv2.filter2D(depth, -1, kernel, borderType=cv2.BORDER_REPLICATE)
    z_v = cv2.filter2D(depth, -1, kernel.T, borderType=cv2.BORDER_REPLICATE)
    h, w = depth.shape
    x = ((np.arange(w, dtype=np.float32) - intrinsics.cx) / intrinsics.fx)[None, :]
    y = ((np.arange(h, dtype=np.float32) - intrinsics.cy) / intrinsics.fy)[:, None]
    gx, gy = z_u * np.float32(intrinsics.fx), z_v * np.float32(intrinsics.fy)
    nz = gx * x + gy * y + depth
    normal = np.sqrt(gx * gx + gy * gy + nz * nz)
    ray = np.sqrt(1.0 + x * x + y * y)
    cosine = np.abs(depth) / np.maximum(normal * ray, np.float32(1e-12))
    return np.arccos(np.clip(cosine, 0.0, 1.0))


def _depth_edges(depth: np.ndarray, jump: float, width: int) -> np.ndarray:
    """Pixels on the far side of a depth discontinuity, up to `width` pixels from it."""
    far = np.zeros(depth.shape, dtype=bool)
    for axis in (0, 1):
        step = np.diff(depth, axis=axis)
        for shift in range(width):
            # the farther of two neighbours across a jump is in the shadow
            if axis == 1:
                right_far = np.zeros_like(far)
                right_far[:, 1 + shift:] = (step > jump)[:, : step.shape[1] - shift]
                left_far = np.zeros_like(far)
                left_far[:, : step.shape[1] - shift] = (step < -jump)[:, shift:]
            else:
                right_far = np.zeros_like(far)
                right_far[1 + shift:, :] = (step > jump)[: step.shape[0] - shift, :]
                left_far = np.zeros_like(far)
                left_far[: step.shape[0] - shift, :] = (step < -jump)[shift:, :]
            far |= right_far | left_far
    return far


def noisy_depth(depth: np.ndarray, intrinsics: CameraIntrinsics, model: DepthNoise,
                rng: np.random.Generator) -> np.ndarray:
    """The depth image (metres, 0 = no reading) as the modelled camera would measure it."""
    import cv2

    depth = depth.astype(np.float32)
    valid = np.isfinite(depth) & (depth > 0)
    theta = surface_incidence(np.where(valid, depth, 0.0).astype(np.float32), intrinsics)
    # lateral error: each pixel reads the depth a little beside it
    sigma_l = model.lateral_sigma(theta).astype(np.float32)
    h, w = depth.shape
    grid_x, grid_y = np.meshgrid(np.arange(w, dtype=np.float32), np.arange(h, dtype=np.float32))
    map_x = grid_x + rng.standard_normal((h, w), dtype=np.float32) * sigma_l * (2 ** -0.5)
    map_y = grid_y + rng.standard_normal((h, w), dtype=np.float32) * sigma_l * (2 ** -0.5)
    shifted = cv2.remap(depth, map_x, map_y, interpolation=cv2.INTER_NEAREST, borderMode=cv2.BORDER_REPLICATE)
    # axial error, then quantised disparity (the focal length scaled to this image's)
    z = shifted + rng.standard_normal((h, w), dtype=np.float32) * model.axial_sigma(shifted, theta).astype(np.float32)
    fb = intrinsics.fx * model.baseline_m  # the simulated camera triangulates with its own focal length
    disparity = fb / np.maximum(z, 1e-3)
    disparity = np.round(disparity / model.disparity_step_px) * model.disparity_step_px
    z = (fb / np.maximum(disparity, 1e-6)).astype(np.float32)
    invalid = ~valid | (theta > math.radians(model.max_incidence_deg))
    invalid |= _depth_edges(np.where(valid, depth, 0.0), model.edge_jump_m, model.shadow_width_px)
    invalid |= rng.random((h, w)) < model.dropout_rate
    return np.where(invalid, 0.0, z).astype(np.float32)


def noisy_colour(rgb: np.ndarray, model: ColourNoise, scene: SceneCamera, rng: np.random.Generator) -> np.ndarray:
    """The colour image with exposure, white balance, shot and read noise (uint8)."""
    image = rgb.astype(np.float32) * scene.exposure * np.asarray(scene.white_balance, dtype=np.float32)
    shot = np.sqrt(np.maximum(image, 0.0) * 255.0) * model.shot
    image = image + rng.standard_normal(image.shape, dtype=np.float32) * (shot + model.read_noise)
    return np.clip(np.rint(image), 0, 255).astype(np.uint8)


@dataclass
class SimulatedCamera:
    """One camera's sensor: a model, this scene's automatics, and its own random stream."""

    model: SensorModel
    intrinsics: CameraIntrinsics
    scene: SceneCamera
    rng: np.random.Generator

    @staticmethod
    def for_scene(model: SensorModel, intrinsics: CameraIntrinsics, seed: int) -> SimulatedCamera:
        rng = np.random.default_rng(seed)
        return SimulatedCamera(model, intrinsics, SceneCamera.draw(model.colour, rng), rng)

    def measure(self, rgb: np.ndarray, depth: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        return (noisy_colour(rgb, self.model.colour, self.scene, self.rng),
                noisy_depth(depth, self.intrinsics, self.model.depth, self.rng))
