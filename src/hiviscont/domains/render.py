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


class RenderContext:
    """One offscreen OpenGL context for many SceneRenderers: creating a context costs ~0.2 s,
    a renderer on an existing one ~0.03 s. Pass it explicitly; close it when done."""

    def __init__(self, max_width: int = 640, max_height: int = 480) -> None:
        self.max_width, self.max_height = max_width, max_height
        self._gl = mujoco.GLContext(max_width, max_height)
        self._gl.make_current()

    def make_current(self) -> None:
        self._gl.make_current()

    def close(self) -> None:
        if self._gl is not None:
            self._gl.free()
            self._gl = None

    def __enter__(self) -> "RenderContext":
        return self

    def __exit__(self, *exc) -> None:
        self.close()


class SceneRenderer:
    """Renders RGB and per-object masks of a set of objects resting on the table."""

    def __init__(self, domain: str, objects: list[PlacedObject], width: int, height: int,
                 context: RenderContext | None = None) -> None:
        self.domain = domain
        self.objects = list(objects)
        self.model = mujoco.MjModel.from_xml_string(
            scene_xml(domain, self.objects, offscreen_wh=(width, height)))
        self.data = mujoco.MjData(self.model)
        mujoco.mj_forward(self.model, self.data)
        self.width, self.height = width, height
        self._owns_context = context is None
        self._context = context if context is not None else RenderContext(width, height)
        if width > self._context.max_width or height > self._context.max_height:
            raise ValueError(f"{width}x{height} exceeds the render context "
                             f"{self._context.max_width}x{self._context.max_height}")
        self._context.make_current()
        self._mjr = mujoco.MjrContext(self.model, mujoco.mjtFontScale.mjFONTSCALE_150.value)
        self._scene = mujoco.MjvScene(self.model, maxgeom=10000)
        self._option = mujoco.MjvOption()
        self._rect = mujoco.MjrRect(0, 0, width, height)
        # geom -> object index (-1 for the table): object bodies are the world's children in order.
        roots = [b for b in range(1, self.model.nbody) if self.model.body_parentid[b] == 0]
        self._roots = roots
        root_index = {body: i for i, body in enumerate(roots)}
        self._geom_object = np.array(
            [root_index.get(int(self.model.body_rootid[self.model.geom_bodyid[g]]), -1)
             for g in range(self.model.ngeom)], dtype=np.int64)

    def close(self) -> None:
        if self._mjr is not None:
            self._context.make_current()
            self._mjr.free()
            self._mjr = None
        if self._owns_context:
            self._context.close()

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

    def _draw(self, segmentation: bool) -> np.ndarray:
        self._scene.flags[mujoco.mjtRndFlag.mjRND_SEGMENT] = segmentation
        self._scene.flags[mujoco.mjtRndFlag.mjRND_IDCOLOR] = segmentation
        mujoco.mjr_setBuffer(mujoco.mjtFramebuffer.mjFB_OFFSCREEN.value, self._mjr)
        mujoco.mjr_render(self._rect, self._scene, self._mjr)
        pixels = np.empty((self.height, self.width, 3), dtype=np.uint8)
        mujoco.mjr_readPixels(pixels, None, self._rect, self._mjr)
        return np.flipud(pixels)

    def render(self, view: CameraView) -> tuple[np.ndarray, np.ndarray]:
        """(rgb uint8 HxWx3, masks bool NxHxW in object order; a hidden object has an empty mask)."""
        if self._mjr is None:
            raise RuntimeError("render after close")
        self._context.make_current()
        mujoco.mjv_updateScene(self.model, self.data, self._option, None, self._camera(view),
                               mujoco.mjtCatBit.mjCAT_ALL.value, self._scene)
        rgb = np.ascontiguousarray(self._draw(segmentation=False))
        ids = self._draw(segmentation=True).astype(np.int64)
        segment = ids[..., 0] + ids[..., 1] * 256 + ids[..., 2] * 65536  # segid + 1, 0 = none
        # segment id -> model geom id of the visible scene geoms
        lookup = np.full(self._scene.ngeom + 1, -1, dtype=np.int64)
        for g in self._scene.geoms[: self._scene.ngeom]:
            if g.segid != -1 and g.objtype == int(mujoco.mjtObj.mjOBJ_GEOM):
                lookup[g.segid + 1] = g.objid
        segment[segment > self._scene.ngeom] = 0
        geom = lookup[segment]
        owner = np.where(geom >= 0, self._geom_object[np.clip(geom, 0, None)], -1)
        masks = np.stack([owner == i for i in range(len(self.objects))]) if self.objects else \
            np.zeros((0, *owner.shape), dtype=bool)
        return rgb, masks


def resting_position(domain: str, leaf: str, x: float, y: float) -> tuple[float, float, float]:
    """Where the body frame sits when the object rests upright on the table at (x, y)."""
    from hiviscont.domains.objects import object_footprint

    return (float(x), float(y), object_footprint(domain, leaf)[2] / 2)
