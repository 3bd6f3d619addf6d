"""The MJCF of the work cell: table, origin marker, cameras, the FR3 arm and spawned objects.

The world is regenerated as XML whenever objects are spawned or removed (the Simulation keeps the
state of everything that persists by joint name), so object bodies are plain XML fragments.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from hiviscont.paths import sim_assets_dir
from hiviscont.workcell import DEFAULT_WORKCELL, Workcell

ARM_JOINTS = tuple(f"fr3_joint{i}" for i in range(1, 8))
FINGER_JOINTS = ("fr3_finger_joint1", "fr3_finger_joint2")
ARM_ACTUATORS = tuple(f"fr3_act{i}" for i in range(1, 8))
GRIPPER_ACTUATOR = "fr3_gripper"
TCP_SITE = "tcp"
# FR3 joint limits from Franka's datasheet: velocity (rad/s, also the IK's VelocityLimit),
# acceleration (rad/s^2) and jerk (rad/s^3); trajectories and the time-optimal bound use all three.
ARM_VELOCITY_LIMITS = (2.62, 2.62, 2.62, 2.62, 5.26, 4.18, 5.26)
ARM_ACCELERATION_LIMITS = (10.0, 10.0, 10.0, 10.0, 10.0, 10.0, 10.0)
ARM_JERK_LIMITS = (5000.0, 5000.0, 5000.0, 5000.0, 5000.0, 5000.0, 5000.0)
TABLE_THICKNESS = 0.04


@dataclass(frozen=True)
class CameraSpec:
    """A camera placed by its position and the point it looks at (base frame, metres)."""

    position: tuple[float, float, float]
    target: tuple[float, float, float]
    up_hint: tuple[float, float, float]  # image up is the part of this orthogonal to the view axis
    fovy_deg: float = 45.0


def default_cameras(workcell: Workcell = DEFAULT_WORKCELL) -> dict[str, CameraSpec]:
    px, py = workcell.pick_area.centre_xy
    tx, ty = workcell.task_area.centre_xy
    return {
        # Oblique from the robot's right (-y side), about 50 degrees down, so block heights show.
        "pick_camera": CameraSpec(position=(px, py - 0.36, 0.40), target=(px, py + 0.01, 0.0),
                                  up_hint=(0.0, 0.0, 1.0), fovy_deg=45.0),
        # Straight down; image top = +x base, image right = -y base (workcell.py's task frame).
        "task_camera": CameraSpec(position=(tx, ty, 0.55), target=(tx, ty, 0.0),
                                  up_hint=(1.0, 0.0, 0.0), fovy_deg=45.0),
    }


@dataclass(frozen=True)
class WorldConfig:
    workcell: Workcell = DEFAULT_WORKCELL
    cameras: dict[str, CameraSpec] = field(default_factory=default_cameras)
    image_width: int = 640
    image_height: int = 480
    timestep: float = 0.002
    arm_xml: Path | None = None  # default: sim_assets/fr3/fr3.xml


def camera_axes(spec: CameraSpec) -> tuple[np.ndarray, np.ndarray]:
    """MuJoCo camera x (image right) and y (image up) axes in the base frame."""
    forward = np.subtract(spec.target, spec.position).astype(float)
    forward /= np.linalg.norm(forward)
    up = np.asarray(spec.up_hint, dtype=float)
    up = up - forward * float(up @ forward)
    if np.linalg.norm(up) < 1e-9:
        raise ValueError("camera up_hint is parallel to the view direction")
    up /= np.linalg.norm(up)
    right = np.cross(forward, up)
    return right, up


def _fmt(values) -> str:
    return " ".join(f"{float(v):.9g}" for v in values)


def arm_xml_path(config: WorldConfig) -> Path:
    return config.arm_xml or sim_assets_dir() / "fr3" / "fr3.xml"


def world_xml(config: WorldConfig, object_bodies: list[str]) -> str:
    """The full MJCF: options, visuals, the arm merged from fr3.xml, the table and objects."""
    arm = ET.parse(arm_xml_path(config)).getroot()
    wc = config.workcell
    root = ET.Element("mujoco", model="hiviscont_workcell")
    ET.SubElement(root, "compiler", angle="radian", autolimits="true")
    # Elliptic cones with a high impratio hold blocks in the grasp. No noslip iterations: measured
    # here, noslip made a held block turn in the jaws during transport (2.5 deg per 0.4 m move),
    # without it the block turned 0.05 deg and did not creep during a 2 s hold.
    ET.SubElement(root, "option", timestep=f"{config.timestep:g}", integrator="implicitfast",
                  cone="elliptic", impratio="10", noslip_iterations="0")
    size = max(config.image_width, config.image_height, 1280)
    visual = ET.SubElement(root, "visual")
    ET.SubElement(visual, "global", offwidth=str(size), offheight=str(size))
    ET.SubElement(visual, "quality", shadowsize="2048")
    ET.SubElement(visual, "headlight", ambient="0.30 0.30 0.30", diffuse="0.25 0.25 0.25",
                  specular="0.05 0.05 0.05")
    ET.SubElement(visual, "map", znear="0.01", zfar="20")
    for section in ("default",):
        for child in arm.findall(section):
            root.append(child)
    asset = ET.SubElement(root, "asset")
    ET.SubElement(asset, "texture", name="sky", type="skybox", builtin="flat", rgb1="0.85 0.86 0.88",
                  rgb2="0.85 0.86 0.88", width="32", height="32")
    ET.SubElement(asset, "material", name="table", rgba=_fmt(wc.table_rgba), specular="0.05",
                  shininess="0.05")
    ET.SubElement(asset, "material", name="floor", rgba="0.55 0.53 0.50 1")

    world = ET.SubElement(root, "worldbody")
    # No shadows: the arm's shadow over the areas would only confuse table segmentation.
    ET.SubElement(world, "light", name="key", pos="0.4 0 2.2", dir="0 0 -1", directional="false",
                  diffuse="0.35 0.35 0.35", specular="0.05 0.05 0.05", castshadow="false")
    ET.SubElement(world, "light", name="fill", pos="1.2 -0.8 1.6", dir="-0.5 0.4 -0.8",
                  diffuse="0.15 0.15 0.15", specular="0 0 0", castshadow="false")
    ET.SubElement(world, "geom", name="floor", type="plane", pos="0 0 -0.75", size="3 3 0.1",
                  material="floor", contype="1", conaffinity="1")
    tx, ty = wc.table_centre_xy
    sx, sy = wc.table_size_xy
    ET.SubElement(world, "geom", name="table", type="box",
                  pos=_fmt((tx, ty, -TABLE_THICKNESS / 2)),
                  size=_fmt((sx / 2, sy / 2, TABLE_THICKNESS / 2)), material="table",
                  contype="1", conaffinity="1", condim="3", friction="0.6 0.005 0.0001")
    mx, my = wc.origin_marker_xy
    msx, msy = wc.origin_marker_size_xy
    # The black tape: flush with the table (0.2 mm) and without contacts so blocks sit flat on it.
    ET.SubElement(world, "geom", name="origin_marker", type="box", pos=_fmt((mx, my, 0.0001)),
                  size=_fmt((msx / 2, msy / 2, 0.0001)), rgba="0.02 0.02 0.02 1",
                  contype="0", conaffinity="0")
    for name, spec in config.cameras.items():
        right, up = camera_axes(spec)
        ET.SubElement(world, "camera", name=name, pos=_fmt(spec.position),
                      xyaxes=_fmt((*right, *up)), fovy=f"{spec.fovy_deg:g}")
    for child in arm.find("worldbody"):
        world.append(child)
    for fragment in object_bodies:
        world.append(ET.fromstring(fragment))
    for section in ("contact", "tendon", "equality", "actuator"):
        for child in arm.findall(section):
            root.append(child)
    return ET.tostring(root, encoding="unicode")
