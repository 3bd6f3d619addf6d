"""The MuJoCo simulation of the work cell: arm, hand, table, cameras and spawned objects.

Thread safety: every public method takes `self.lock` (re-entrant), so a node may render or read
ground truth from one thread while a pick-and-place steps physics from another; the skill holds
the lock only for one control step at a time.

Frames: the world frame is the robot base frame (x forward, y left, z up, table top z = 0).
Object positions are the centres of their bounding boxes.
"""

from __future__ import annotations

import collections
import concurrent.futures
import contextlib
import importlib
import math
import threading
from dataclasses import dataclass, field

import mujoco
import numpy as np

from hiviscont.domains import blocks, props
from hiviscont.domains.figurines import geom_half_extents
from hiviscont.perception.camera import CameraIntrinsics  # one camera model for the simulator and perception
from hiviscont.robot.world import (ARM_ACTUATORS, ARM_JOINTS, FINGER_JOINTS, GRIPPER_ACTUATOR,
                                   TCP_SITE, WorldConfig, world_xml)

# A home pose that keeps the hand high and out of both camera views; hand x along base x.
HOME_Q = (0.0, -0.5, 0.0, -2.3, 0.0, 1.8, math.pi / 4)
GRIPPER_OPEN = 0.04
SPAWN_CLEARANCE = 0.0001  # minimum gap between spawned footprints (metres): objects may touch
SPAWN_Z_MAX = 0.5
MAX_NAME_CHARS = 64  # object names and types
MAX_SPAWN_OBJECTS = 200


class SimulationError(ValueError):
    """A request the simulation cannot honour; the message says why (safe to show to a person)."""


@dataclass(frozen=True)
class SpawnRequest:
    name: str
    object_type: str
    position_xyz: tuple[float, float, float]
    yaw: float = 0.0


@dataclass(frozen=True)
class ObjectPose:
    name: str
    object_type: str
    position: tuple[float, float, float]
    quat_wxyz: tuple[float, float, float, float]
    yaw: float


@dataclass(frozen=True)
class SimConfig:
    world: WorldConfig = field(default_factory=WorldConfig)
    home_q: tuple[float, ...] = HOME_Q


@dataclass
class _SpawnedObject:
    name: str
    object_type: str
    size_xyz: tuple[float, float, float]
    xml: str  # body fragment as first spawned (pose is overwritten from the state on rebuild)


_GEOM_KINDS = {int(mujoco.mjtGeom.mjGEOM_SPHERE): "sphere", int(mujoco.mjtGeom.mjGEOM_CAPSULE): "capsule",
               int(mujoco.mjtGeom.mjGEOM_ELLIPSOID): "ellipsoid", int(mujoco.mjtGeom.mjGEOM_CYLINDER): "cylinder",
               int(mujoco.mjtGeom.mjGEOM_BOX): "box"}


def yaw_to_quat(yaw: float) -> tuple[float, float, float, float]:
    return (math.cos(yaw / 2), 0.0, 0.0, math.sin(yaw / 2))


def quat_to_yaw(quat_wxyz) -> float:
    w, x, y, z = quat_wxyz
    return math.atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))


def object_size(object_type: str) -> tuple[float, float, float]:
    """(length, width, height) of an object type, blocks from blocks.py, clutter props from props.py,
    others from domains.objects."""
    if blocks.is_block(object_type):
        return blocks.block_geometry(object_type).size_xyz
    if props.is_prop(object_type):
        return props.prop(object_type).size_xyz
    objects = _objects_module()
    return tuple(float(v) for v in objects.object_footprint("zoo", object_type))


def object_body_xml(object_type: str, name: str, pos, quat) -> str:
    if blocks.is_block(object_type):
        return blocks.block_body_xml(object_type, name, pos, quat)
    if props.is_prop(object_type):
        return props.prop_body_xml(object_type, name, pos, quat)
    return _objects_module().object_body_xml("zoo", object_type, name, pos, quat)


def _objects_module():
    try:
        module = importlib.import_module("hiviscont.domains.objects")
    except ImportError as error:
        raise SimulationError(
            f"unknown object type: not a house block, and zoo objects need hiviscont.domains.objects ({error})"
        ) from error
    if not hasattr(module, "object_body_xml") or not hasattr(module, "object_footprint"):
        raise SimulationError("hiviscont.domains.objects lacks object_body_xml/object_footprint")
    return module


def _known_type(object_type: str) -> bool:
    if blocks.is_block(object_type) or props.is_prop(object_type):
        return True
    try:
        module = _objects_module()
    except SimulationError:
        return False
    try:
        module.object_footprint("zoo", object_type)
    except Exception:  # noqa: BLE001 - any failure means the type is not known there
        return False
    return True


def footprint_corners(x: float, y: float, yaw: float, length: float, width: float) -> np.ndarray:
    c, s = math.cos(yaw), math.sin(yaw)
    local = np.array([[1, 1], [-1, 1], [-1, -1], [1, -1]]) * [length / 2, width / 2]
    return local @ np.array([[c, s], [-s, c]]) + [x, y]


def rectangles_overlap(a: np.ndarray, b: np.ndarray, margin: float = 0.0) -> bool:
    """Separating-axis test for two convex quadrilaterals (4x2 corners), shrunk by nothing."""
    for poly in (a, b):
        for i in range(4):
            edge = poly[(i + 1) % 4] - poly[i]
            axis = np.array([-edge[1], edge[0]]) / (np.linalg.norm(edge) + 1e-12)
            pa, pb = a @ axis, b @ axis
            if pa.max() + margin <= pb.min() or pb.max() + margin <= pa.min():
                return False
    return True


class RgbdRenderer:
    """RGB and depth of one camera from one OpenGL pass (mujoco.Renderer draws the scene twice).

    `update` copies the scene out of MjData (the caller holds the simulation lock); `draw` renders
    and reads back without it, so physics runs on while a frame is drawn. Render thread only."""

    def __init__(self, model: mujoco.MjModel, height: int, width: int):
        self._model = model
        self._gl = mujoco.GLContext(width, height)
        self._gl.make_current()
        self._context = mujoco.MjrContext(model, mujoco.mjtFontScale.mjFONTSCALE_150.value)
        mujoco.mjr_setBuffer(mujoco.mjtFramebuffer.mjFB_OFFSCREEN.value, self._context)
        self._scene = mujoco.MjvScene(model, maxgeom=10000)
        self._option = mujoco.MjvOption()
        self._camera = mujoco.MjvCamera()
        self._camera.type = mujoco.mjtCamera.mjCAMERA_FIXED.value
        self._rect = mujoco.MjrRect(0, 0, width, height)
        extent = model.stat.extent
        self._near = model.vis.map.znear * extent
        self._far = model.vis.map.zfar * extent
        # Frames updated but not yet drawn; a renderer retired (the model was rebuilt) while one
        # is pending is closed by its last draw. Touched only on the render thread.
        self.pending = 0
        self.retired = False

    def update(self, data: mujoco.MjData, camera_id: int) -> None:
        self.pending += 1
        self._camera.fixedcamid = camera_id
        mujoco.mjv_updateScene(self._model, data, self._option, None, self._camera,
                               mujoco.mjtCatBit.mjCAT_ALL.value, self._scene)

    def draw(self) -> tuple[np.ndarray, np.ndarray]:
        self._gl.make_current()
        rect = self._rect
        rgb = np.empty((rect.height, rect.width, 3), dtype=np.uint8)
        z_buffer = np.empty((rect.height, rect.width), dtype=np.float32)
        mujoco.mjr_render(rect, self._scene, self._context)
        mujoco.mjr_readPixels(rgb, z_buffer, rect, self._context)
        # The colour pass's depth buffer (OpenGL's standard mapping) to metres along the optical
        # axis; it matches MuJoCo's depth pass to 1e-6 m except at edges, where multisampling
        # mixes object and background as a real sensor's flying pixels do.
        near, far = float(self._near), float(self._far)
        depth = (near / (1.0 - z_buffer.astype(np.float64) * (1.0 - near / far))).astype(np.float32)
        return np.flipud(rgb).copy(), np.flipud(depth).copy()

    def draw_and_release(self) -> tuple[np.ndarray, np.ndarray]:
        try:
            return self.draw()
        finally:
            self.pending -= 1
            if self.retired and self.pending == 0:
                self.close()

    def retire(self) -> None:
        """Close now, or after the pending draws when frames are still to be drawn."""
        self.retired = True
        if self.pending == 0:
            self.close()

    def close(self) -> None:
        self._context.free()
        self._gl.free()


class Simulation:
    def __init__(self, config: SimConfig | None = None):
        self.config = config or SimConfig()
        self.lock = threading.RLock()
        self._objects: dict[str, _SpawnedObject] = {}
        self._renderer: mujoco.Renderer | None = None  # segmentation (benchmarks' ground truth)
        self._rgbd_renderers: dict[int, RgbdRenderer] = {}  # per camera: scenes stay apart
        # An OpenGL (EGL) context may be current in one thread only: all rendering runs on this
        # single worker thread, while the calling thread holds the lock.
        self._render_thread = concurrent.futures.ThreadPoolExecutor(max_workers=1, thread_name_prefix="render")
        self._name_counter = 0
        self.model_version = 0  # increments whenever objects are spawned or removed
        self.appearance = None  # sensor_model.SceneAppearance of the current scenes, None: the world's own
        # Reads of object state (truth) by scope: a harness marks its own reads with truth_scope,
        # so that a test can show that nothing else reads the truth.
        self.truth_reads: collections.Counter = collections.Counter()
        self._scope = threading.local()
        self._build(keep_state=False)
        self.teleport_arm(self.config.home_q, gripper=GRIPPER_OPEN)

    # ----------------------------------------------------------------- model building
    @contextlib.contextmanager
    def truth_scope(self, name: str):
        """Reads of object state inside this block count under name (per thread)."""
        previous = getattr(self._scope, "name", None)
        self._scope.name = name
        try:
            yield
        finally:
            self._scope.name = previous

    def _read_truth(self) -> None:
        with self.lock:
            self.truth_reads[getattr(self._scope, "name", None) or "unscoped"] += 1

    def _build(self, keep_state: bool) -> None:
        self.model_version += 1
        saved = self._save_state() if keep_state else None
        xml = world_xml(self.config.world, [o.xml for o in self._objects.values()])
        model = mujoco.MjModel.from_xml_string(xml)
        data = mujoco.MjData(model)
        self.model, self.data = model, data
        self._arm_qadr = np.array([model.jnt_qposadr[model.joint(j).id] for j in ARM_JOINTS])
        self._arm_dadr = np.array([model.jnt_dofadr[model.joint(j).id] for j in ARM_JOINTS])
        self._finger_qadr = np.array([model.jnt_qposadr[model.joint(j).id] for j in FINGER_JOINTS])
        self._arm_act = np.array([model.actuator(a).id for a in ARM_ACTUATORS])
        self._gripper_act = model.actuator(GRIPPER_ACTUATOR).id
        self._tcp_site = model.site(TCP_SITE).id
        finger_bodies = {model.body(n).id for n in ("fr3_left_finger", "fr3_right_finger")}
        self._pad_geoms = {g for g in range(model.ngeom) if model.geom_bodyid[g] in finger_bodies}
        self._hand_bodies = {model.body(n).id for n in ("fr3_hand", "fr3_left_finger", "fr3_right_finger")}
        if self.appearance is not None:
            self.appearance.apply(model)
        if saved is not None:
            self._restore_state(saved)
        mujoco.mj_forward(model, data)
        self._close_renderer()

    def set_appearance(self, appearance) -> None:
        """Lighting and table colour for the scenes from now on (a sensor_model.SceneAppearance; None:
        the world's own). Takes effect at once and survives spawns and removals."""
        with self.lock:
            self.appearance = appearance
            self._build(keep_state=True)

    def _close_renderer(self) -> None:
        rgbd = list(self._rgbd_renderers.values())
        self._rgbd_renderers = {}
        for renderer in rgbd:  # a frame updated before the rebuild may still be waiting to be drawn
            self._render_thread.submit(renderer.retire).result()
        if self._renderer is not None:
            renderer, self._renderer = self._renderer, None
            self._render_thread.submit(renderer.close).result()

    def _on_render_thread(self, function):
        return self._render_thread.submit(function).result()

    def _save_state(self) -> dict:
        m, d = self.model, self.data
        joints = {}
        for j in range(m.njnt):
            name = m.joint(j).name
            qadr, dadr = m.jnt_qposadr[j], m.jnt_dofadr[j]
            kind = int(m.jnt_type[j])
            nq = {int(mujoco.mjtJoint.mjJNT_FREE): 7, int(mujoco.mjtJoint.mjJNT_BALL): 4}.get(kind, 1)
            nv = {int(mujoco.mjtJoint.mjJNT_FREE): 6, int(mujoco.mjtJoint.mjJNT_BALL): 3}.get(kind, 1)
            joints[name] = (d.qpos[qadr:qadr + nq].copy(), d.qvel[dadr:dadr + nv].copy())
        ctrl = {m.actuator(a).name: float(d.ctrl[a]) for a in range(m.nu)}
        return {"joints": joints, "ctrl": ctrl, "time": float(d.time)}

    def _restore_state(self, saved: dict) -> None:
        m, d = self.model, self.data
        for j in range(m.njnt):
            name = m.joint(j).name
            if name in saved["joints"]:
                qpos, qvel = saved["joints"][name]
                qadr, dadr = m.jnt_qposadr[j], m.jnt_dofadr[j]
                d.qpos[qadr:qadr + len(qpos)] = qpos
                d.qvel[dadr:dadr + len(qvel)] = qvel
        for a in range(m.nu):
            d.ctrl[a] = saved["ctrl"].get(m.actuator(a).name, 0.0)
        d.time = saved["time"]

    # ----------------------------------------------------------------- objects
    def object_names(self) -> list[str]:
        with self.lock:
            self._read_truth()
            return list(self._objects)

    def object_type(self, name: str) -> str:
        with self.lock:
            self._read_truth()
            return self._objects[name].object_type

    def object_size(self, name: str) -> tuple[float, float, float]:
        with self.lock:
            self._read_truth()
            return self._objects[name].size_xyz

    def _new_name(self, object_type: str) -> str:
        while True:
            self._name_counter += 1
            name = f"{object_type}_{self._name_counter}"
            if name not in self._objects:
                return name

    def validate_spawn(self, objects: list[SpawnRequest]) -> list[tuple[SpawnRequest, tuple, float]]:
        """Check requests; returns (request, size, resting z). Raises SimulationError."""
        wc = self.config.world.workcell
        tx, ty = wc.table_centre_xy
        sx, sy = wc.table_size_xy
        placed = []
        for pose in self.ground_truth():
            size = self._objects[pose.name].size_xyz
            x, y, z = pose.position
            placed.append((pose.name, footprint_corners(x, y, pose.yaw, size[0], size[1]),
                           z - size[2] / 2, z + size[2] / 2))
        checked = []
        seen_names = set()
        if len(objects) > MAX_SPAWN_OBJECTS:
            raise SimulationError(f"{len(objects)} objects in one request; at most {MAX_SPAWN_OBJECTS}")
        for request in objects:
            for label, text in (("object name", request.name), ("object type", request.object_type)):
                if len(text) > MAX_NAME_CHARS:
                    raise SimulationError(f"{label} of {len(text)} characters; at most {MAX_NAME_CHARS}")
                if not text.isascii():
                    raise SimulationError(f"{label} {text[:40]!r}: use ASCII letters, digits, _ - . only")
            values = (*request.position_xyz, request.yaw)
            if len(request.position_xyz) != 3 or not all(math.isfinite(float(v)) for v in values):
                raise SimulationError(f"{request.name or request.object_type}: position/yaw must be finite numbers")
            if not request.object_type or not _known_type(request.object_type):
                raise SimulationError(f"unknown object type {request.object_type[:64]!r} (house blocks are "
                                      f"<color>_<shape>, e.g. red_square_block; clutter props: {', '.join(props.prop_types())})")
            if request.name and (request.name in self._objects or request.name in seen_names):
                raise SimulationError(f"an object named {request.name!r} already exists")
            if request.name and not all(ch.isalnum() or ch in "_-." for ch in request.name):
                raise SimulationError(f"object name {request.name!r}: use letters, digits, _ - . only")
            seen_names.add(request.name)
            size = object_size(request.object_type)
            x, y, z = (float(v) for v in request.position_xyz)
            corners = footprint_corners(x, y, request.yaw, size[0], size[1])
            if not all(abs(cx - tx) <= sx / 2 - 0.01 and abs(cy - ty) <= sy / 2 - 0.01 for cx, cy in corners):
                raise SimulationError(f"{request.object_type} at ({x:.3f}, {y:.3f}) is off the table")
            if z > SPAWN_Z_MAX:
                raise SimulationError(f"{request.object_type}: z={z:.3f} m is above {SPAWN_Z_MAX} m")
            rest_z = max(z, size[2] / 2 + 0.0002)  # z below resting height means "on the table"
            bottom, top = rest_z - size[2] / 2, rest_z + size[2] / 2
            for other_name, other_corners, other_bottom, other_top in placed:
                if (bottom < other_top - 0.001 and other_bottom < top - 0.001
                        and rectangles_overlap(corners, other_corners, margin=SPAWN_CLEARANCE)):
                    raise SimulationError(f"{request.object_type} at ({x:.3f}, {y:.3f}) overlaps {other_name}")
            placed.append((request.name or request.object_type, corners, bottom, top))
            checked.append((request, size, rest_z))
        return checked

    def spawn(self, objects: list[SpawnRequest]) -> list[str]:
        """Add objects (all or none); empty names are filled in. Returns the instance names."""
        with self.lock:
            checked = self.validate_spawn(list(objects))
            names = []
            for request, size, rest_z in checked:
                name = request.name or self._new_name(request.object_type)
                pos = (float(request.position_xyz[0]), float(request.position_xyz[1]), rest_z)
                xml = object_body_xml(request.object_type, name, pos, yaw_to_quat(float(request.yaw)))
                self._objects[name] = _SpawnedObject(name, request.object_type, tuple(size), xml)
                names.append(name)
            try:
                self._build(keep_state=True)
            except Exception as error:
                for name in names:
                    self._objects.pop(name, None)
                self._build(keep_state=True)
                raise SimulationError(f"could not build the world with the new objects: {error}") from error
            return names

    def remove(self, names: list[str]) -> list[str]:
        with self.lock:
            unknown = [n for n in names if n not in self._objects]
            if unknown:
                shown = ", ".join(repr(n[:MAX_NAME_CHARS]) for n in unknown[:5])
                more = f" and {len(unknown) - 5} more" if len(unknown) > 5 else ""
                raise SimulationError(f"no such objects: {shown}{more}")
            for name in names:
                del self._objects[name]
            self._build(keep_state=True)
            return list(names)

    def reset(self) -> None:
        with self.lock:
            self._objects.clear()
            self._build(keep_state=False)
            self.teleport_arm(self.config.home_q, gripper=GRIPPER_OPEN)

    def set_object_pose(self, name: str, position, yaw: float) -> None:
        """Move an object instantly (used to disturb a scene, e.g. in tests)."""
        with self.lock:
            joint = self.model.joint(f"{name}/free")
            qadr, dadr = joint.qposadr[0], joint.dofadr[0]
            self.data.qpos[qadr:qadr + 3] = position
            self.data.qpos[qadr + 3:qadr + 7] = yaw_to_quat(yaw)
            self.data.qvel[dadr:dadr + 6] = 0.0
            mujoco.mj_forward(self.model, self.data)

    def ground_truth(self) -> list[ObjectPose]:
        with self.lock:
            self._read_truth()
            poses = []
            for name, obj in self._objects.items():
                body = self.data.body(name)
                quat = tuple(float(v) for v in body.xquat)
                poses.append(ObjectPose(name, obj.object_type, tuple(float(v) for v in body.xpos), quat,
                                        quat_to_yaw(quat)))
            return poses

    def object_pose(self, name: str) -> ObjectPose:
        for pose in self.ground_truth():
            if pose.name == name:
                return pose
        raise SimulationError(f"no such object {name!r}")

    def object_box_centre(self, name: str) -> tuple[float, float, float]:
        """Centre of the object's tight box as it lies now: along its heading (yaw), across it and
        vertically, over all its geoms. Where a camera or a person says the object stands; it
        differs from the body origin when the object rests tilted (a rolled dolphin)."""
        with self.lock:
            self._read_truth()
            if name not in self._objects:
                raise SimulationError(f"no such object {name!r}")
            m, d = self.model, self.data
            body = m.body(name).id
            yaw = quat_to_yaw(d.xquat[body])
            c, s = math.cos(yaw), math.sin(yaw)
            heading = np.array([[c, s, 0.0], [-s, c, 0.0], [0.0, 0.0, 1.0]])  # base -> heading frame
            lows, highs = [], []
            for g in np.flatnonzero(m.geom_bodyid == body):
                rot = heading @ d.geom_xmat[g].reshape(3, 3)
                kind = _GEOM_KINDS.get(int(m.geom_type[g]))
                if kind is None:  # meshes and others: their local box turned with them
                    half, offset = np.abs(rot) @ m.geom_aabb[g, 3:], rot @ m.geom_aabb[g, :3]
                else:
                    half, offset = geom_half_extents(kind, m.geom_size[g], rot), np.zeros(3)
                centre = heading @ d.geom_xpos[g] + offset
                lows.append(centre - half)
                highs.append(centre + half)
            middle = (np.min(lows, axis=0) + np.max(highs, axis=0)) / 2
            return tuple(float(v) for v in heading.T @ middle)

    # ----------------------------------------------------------------- physics and the arm
    @property
    def time(self) -> float:
        return float(self.data.time)

    @property
    def timestep(self) -> float:
        return float(self.model.opt.timestep)

    def step(self, seconds: float) -> None:
        with self.lock:
            steps = max(1, int(round(seconds / self.model.opt.timestep)))
            mujoco.mj_step(self.model, self.data, steps)

    def arm_q(self) -> np.ndarray:
        with self.lock:
            return self.data.qpos[self._arm_qadr].copy()

    def arm_qvel(self) -> np.ndarray:
        with self.lock:
            return self.data.qvel[self._arm_dadr].copy()

    def arm_targets(self) -> np.ndarray:
        with self.lock:
            return self.data.ctrl[self._arm_act].copy()

    def set_arm_targets(self, q) -> None:
        with self.lock:
            self.data.ctrl[self._arm_act] = q

    def set_gripper_target(self, opening: float) -> None:
        """Target opening of each finger (0 closed .. 0.04 m open); the servo is force-limited."""
        with self.lock:
            self.data.ctrl[self._gripper_act] = float(np.clip(opening, 0.0, GRIPPER_OPEN))

    def gripper_opening(self) -> float:
        with self.lock:
            return float(self.data.qpos[self._finger_qadr].mean())

    def finger_positions(self) -> np.ndarray:
        with self.lock:
            return self.data.qpos[self._finger_qadr].copy()

    def teleport_arm(self, q, gripper: float = GRIPPER_OPEN) -> None:
        with self.lock:
            self.data.qpos[self._arm_qadr] = q
            self.data.qvel[self._arm_dadr] = 0.0
            self.data.qpos[self._finger_qadr] = gripper
            self.data.ctrl[self._arm_act] = q
            self.data.ctrl[self._gripper_act] = gripper
            mujoco.mj_forward(self.model, self.data)

    def tcp_pose(self) -> tuple[np.ndarray, np.ndarray]:
        """(position, 3x3 rotation) of the tool centre point in the base frame."""
        with self.lock:
            return (self.data.site_xpos[self._tcp_site].copy(),
                    self.data.site_xmat[self._tcp_site].reshape(3, 3).copy())

    def objects_touching_fingers(self) -> dict[str, set[str]]:
        """Object instance -> which fingers ("left", "right") touch it now."""
        with self.lock:
            self._read_truth()
            m, d = self.model, self.data
            touching: dict[str, set[str]] = {}
            for i in range(d.ncon):
                contact = d.contact[i]
                g1, g2 = contact.geom1, contact.geom2
                for finger_geom, other in ((g1, g2), (g2, g1)):
                    if finger_geom in self._pad_geoms:
                        root = m.body_rootid[m.geom_bodyid[other]]
                        name = m.body(root).name
                        if name in self._objects:
                            side = "left" if m.body(m.geom_bodyid[finger_geom]).name == "fr3_left_finger" else "right"
                            touching.setdefault(name, set()).add(side)
            return touching

    def joint_state(self) -> tuple[list[str], np.ndarray, np.ndarray]:
        with self.lock:
            names = [*ARM_JOINTS, *FINGER_JOINTS]
            ids = [self.model.joint(n).id for n in names]
            qpos = np.array([self.data.qpos[self.model.jnt_qposadr[i]] for i in ids])
            qvel = np.array([self.data.qvel[self.model.jnt_dofadr[i]] for i in ids])
            return names, qpos, qvel

    # ----------------------------------------------------------------- cameras
    @property
    def camera_names(self) -> list[str]:
        return list(self.config.world.cameras)

    def _check_camera(self, camera: str) -> int:
        if camera not in self.config.world.cameras:
            raise SimulationError(f"unknown camera {camera!r}; cameras: {', '.join(self.camera_names)}")
        return self.model.camera(camera).id

    def camera_intrinsics(self, camera: str) -> CameraIntrinsics:
        with self.lock:
            cam_id = self._check_camera(camera)
            width, height = self.config.world.image_width, self.config.world.image_height
            fovy = math.radians(float(self.model.cam_fovy[cam_id]))
            focal = (height / 2) / math.tan(fovy / 2)
            # Pixel centres at integer coordinates (the ROS convention): the optical axis passes
            # through the middle of the image, (W - 1) / 2 and (H - 1) / 2.
            return CameraIntrinsics(focal, focal, (width - 1) / 2, (height - 1) / 2, width, height)

    def camera_pose(self, camera: str) -> np.ndarray:
        """4x4 pose of the camera's optical frame (z forward, x right, y down) in the base frame."""
        with self.lock:
            cam_id = self._check_camera(camera)
            rot = self.data.cam_xmat[cam_id].reshape(3, 3)  # columns: right, up, backward
            pose = np.eye(4)
            pose[:3, :3] = np.column_stack([rot[:, 0], -rot[:, 1], -rot[:, 2]])
            pose[:3, 3] = self.data.cam_xpos[cam_id]
            return pose

    def _get_renderer(self) -> mujoco.Renderer:
        # Called on the render thread only.
        if self._renderer is None:
            world = self.config.world
            self._renderer = mujoco.Renderer(self.model, world.image_height, world.image_width)
        return self._renderer

    def render_rgbd(self, camera: str) -> tuple[np.ndarray, np.ndarray]:
        """RGB (H, W, 3 uint8) and depth (H, W float32, metres along the optical axis) of a camera.

        The lock is held only while the scene is copied out of the simulation, not while drawing."""
        with self.lock:
            cam_id = self._check_camera(camera)
            model, data = self.model, self.data

            def update() -> RgbdRenderer:
                renderer = self._rgbd_renderers.get(cam_id)
                if renderer is None:
                    world = self.config.world
                    renderer = self._rgbd_renderers[cam_id] = RgbdRenderer(model, world.image_height,
                                                                           world.image_width)
                renderer.update(data, cam_id)
                return renderer

            renderer = self._on_render_thread(update)
        return self._on_render_thread(renderer.draw_and_release)

    def render_instance_masks(self, camera: str) -> dict[str, np.ndarray]:
        """Instance name -> boolean mask of its visible pixels (objects with no pixels are left out)."""
        with self.lock:
            self._read_truth()
            cam_id = self._check_camera(camera)

            def render():
                renderer = self._get_renderer()
                renderer.disable_depth_rendering()
                renderer.enable_segmentation_rendering()
                renderer.update_scene(self.data, camera=cam_id)
                seg = renderer.render().copy()
                renderer.disable_segmentation_rendering()
                return seg

            seg = self._on_render_thread(render)
            m = self.model
            geom_to_instance = np.full(m.ngeom + 1, -1, dtype=np.int64)
            names = list(self._objects)
            index = {name: i for i, name in enumerate(names)}
            for g in range(m.ngeom):
                root_name = m.body(m.body_rootid[m.geom_bodyid[g]]).name
                if root_name in index:
                    geom_to_instance[g] = index[root_name]
            ids, types = seg[..., 0], seg[..., 1]
            is_geom = (types == int(mujoco.mjtObj.mjOBJ_GEOM)) & (ids >= 0)
            instance = np.where(is_geom, geom_to_instance[np.clip(ids, 0, m.ngeom)], -1)
            masks = {}
            for name, i in index.items():
                mask = instance == i
                if mask.any():
                    masks[name] = mask
            return masks

    def close(self) -> None:
        with self.lock:
            self._close_renderer()
            self._render_thread.shutdown(wait=True)
