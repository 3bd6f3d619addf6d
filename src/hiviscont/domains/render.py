"""A lightweight MuJoCo scene for rendering dataset images: a table, lights and objects.

The table has the work cell's slate colour (hiviscont.workcell) and its top is the plane z = 0,
as in the robot's world. Cameras are free cameras (look-at point, distance, azimuth, elevation)
placed obliquely like the robot's cameras, so that the height of an object shows: a tile and a
block of the same footprint differ only in height. The segmentation render gives each object's
visible pixels, mapped back to the object through the root body of every geom.

Shadows are off: with the software (EGL/llvmpipe) renderer, the directional light's shadow map
gave strong acne (moire) on the table under many sampled light directions, which would teach the
learner artefacts; side faces still shade differently from tops, so heights stay visible.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from hiviscont.domains.objects import object_body_xml
from hiviscont.workcell import DEFAULT_WORKCELL

FOVY_DEG = 45.0  # vertical field of view of the render cameras (the D435 colour camera is ~42)


@dataclass(frozen=True)
class PlacedObject:
    leaf: str
    position: tuple[float, float, float]  # body frame (bounding-box centre) in the table frame
    yaw: float  # radians about z

    @property
    def quat(self) -> tuple[float, float, float, float]:
        return (float(np.cos(self.yaw / 2)), 0.0, 0.0, float(np.sin(self.yaw / 2)))


@dataclass(frozen=True)
class CameraView:
    lookat: tuple[float, float, float]
    distance: float
    azimuth_deg: float
    elevation_deg: float  # negative looks down

    def to_json(self) -> dict:
        return {"lookat": list(self.lookat), "distance": self.distance,
                "azimuth_deg": self.azimuth_deg, "elevation_deg": self.elevation_deg}


@dataclass(frozen=True)
class Lighting:
    key_direction: tuple[float, float, float]  # direction the key light shines
    key_diffuse: float
    fill_diffuse: float
    ambient: float
    tint: tuple[float, float, float] = (1.0, 1.0, 1.0)

    def to_json(self) -> dict:
        return {"key_direction": list(self.key_direction), "key_diffuse": self.key_diffuse,
                "fill_diffuse": self.fill_diffuse, "ambient": self.ambient, "tint": list(self.tint)}


def scene_xml(domain: str, objects: list[PlacedObject], fovy_deg: float = FOVY_DEG,
              offscreen_wh: tuple[int, int] = (640, 480)) -> str:
    """The render scene; offscreen_wh sizes the offscreen buffer (smaller is faster to create)."""
    r, g, b, a = DEFAULT_WORKCELL.table_rgba
    bodies = "\n".join(object_body_xml(domain, o.leaf, f"obj{i}", o.position, o.quat)
                       for i, o in enumerate(objects))
    return f"""<mujoco model="dataset_scene">
  <statistic extent="1.2" center="0 0 0.03"/>
  <visual>
    <map znear="0.01" zfar="10" shadowclip="0.3"/>
    <global fovy="{fovy_deg:g}" offwidth="{offscreen_wh[0]}" offheight="{offscreen_wh[1]}"/>
    <quality shadowsize="0" offsamples="4"/>
    <headlight active="1" ambient="0.2 0.2 0.2" diffuse="0.12 0.12 0.12" specular="0 0 0"/>
  </visual>
  <worldbody>
    <geom name="table" type="box" pos="0 0 -0.02" size="1 1 0.02" rgba="{r} {g} {b} {a}"/>
    <light name="key" directional="true" pos="0 0 2" dir="0.3 0.3 -1" diffuse="0.7 0.7 0.7"
           specular="0.1 0.1 0.1" castshadow="false"/>
    <light name="fill" directional="true" pos="0 0 1" dir="-0.4 -0.2 -1" diffuse="0.3 0.3 0.3"
           specular="0 0 0" castshadow="false"/>
{bodies}
  </worldbody>
</mujoco>"""


class SceneRenderer:
    """Renders RGB and per-object masks of a set of objects resting on the table."""

    def __init__(self, domain: str, objects: list[PlacedObject], width: int, height: int) -> None:
        self.domain = domain
        self.objects = list(objects)
        self.model = mujoco.MjModel.from_xml_string(
            scene_xml(domain, self.objects, offscreen_wh=(width, height)))
        self.data = mujoco.MjData(self.model)
        mujoco.mj_forward(self.model, self.data)
        self.width, self.height = width, height
        self._renderer = mujoco.Renderer(self.model, height, width)
        # geom -> object index (-1 for the table): object bodies are the world's children in order.
        roots = [b for b in range(1, self.model.nbody) if self.model.body_parentid[b] == 0]
        self._roots = roots
        root_index = {body: i for i, body in enumerate(roots)}
        self._geom_object = np.array(
            [root_index.get(int(self.model.body_rootid[self.model.geom_bodyid[g]]), -1)
             for g in range(self.model.ngeom)], dtype=np.int64)

    def close(self) -> None:
        self._renderer.close()

    def __enter__(self) -> "SceneRenderer":
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def move_object(self, index: int, placed: PlacedObject) -> None:
        """Re-pose object `index` (same leaf) without rebuilding the model."""
        if placed.leaf != self.objects[index].leaf:
            raise ValueError(f"object {index} is a {self.objects[index].leaf}, not a {placed.leaf}")
        joint = self.model.body_jntadr[self._roots[index]]
        address = self.model.jnt_qposadr[joint]
        self.data.qpos[address:address + 3] = placed.position
        self.data.qpos[address + 3:address + 7] = placed.quat
        self.objects[index] = placed
        mujoco.mj_forward(self.model, self.data)

    def set_lighting(self, lighting: Lighting) -> None:
        m = self.model
        key = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_LIGHT, "key")
        fill = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_LIGHT, "fill")
        tint = np.array(lighting.tint)
        direction = np.array(lighting.key_direction, float)
        m.light_dir[key] = direction / np.linalg.norm(direction)
        m.light_diffuse[key] = tint * lighting.key_diffuse
        m.light_diffuse[fill] = tint * lighting.fill_diffuse
        m.vis.headlight.ambient[:] = lighting.ambient
        mujoco.mj_forward(m, self.data)

    def _camera(self, view: CameraView) -> mujoco.MjvCamera:
        camera = mujoco.MjvCamera()
        camera.type = mujoco.mjtCamera.mjCAMERA_FREE
        camera.lookat[:] = view.lookat
        camera.distance = view.distance
        camera.azimuth = view.azimuth_deg
        camera.elevation = view.elevation_deg
        return camera

    def render(self, view: CameraView) -> tuple[np.ndarray, np.ndarray]:
        """(rgb uint8 HxWx3, masks bool NxHxW in object order; a hidden object has an empty mask)."""
        camera = self._camera(view)
        self._renderer.disable_segmentation_rendering()
        self._renderer.update_scene(self.data, camera=camera)
        rgb = self._renderer.render().copy()
        self._renderer.enable_segmentation_rendering()
        self._renderer.update_scene(self.data, camera=camera)
        seg = self._renderer.render()
        self._renderer.disable_segmentation_rendering()
        ids, types = seg[..., 0], seg[..., 1]
        is_geom = (types == int(mujoco.mjtObj.mjOBJ_GEOM)) & (ids >= 0)
        owner = np.full(ids.shape, -1, dtype=np.int64)
        owner[is_geom] = self._geom_object[ids[is_geom]]
        masks = np.stack([owner == i for i in range(len(self.objects))]) if self.objects else \
            np.zeros((0, *ids.shape), dtype=bool)
        return rgb, masks


def resting_position(domain: str, leaf: str, x: float, y: float) -> tuple[float, float, float]:
    """Where the body frame sits when the object rests upright on the table at (x, y)."""
    from hiviscont.domains.objects import object_footprint

    return (float(x), float(y), object_footprint(domain, leaf)[2] / 2)
