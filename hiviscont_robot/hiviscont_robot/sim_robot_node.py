"""The sim_robot node: the simulated FR3 work cell behind the project's ROS interfaces.

Publishes /joint_states, /clock (simulated time) and, per camera C, /C/image_raw (rgb8), /C/depth (32FC1 metres),
/C/camera_info and /C/pose (optical frame in "base", transient local). Serves /robot/pick_place,
/robot/home, /sim/reset, /sim/spawn_objects, /sim/remove_objects, /sim/ground_truth,
/sim/camera_pose and /sim/truth_reads (who read simulator truth, and how often); /robot/pick_place
is also an action (hiviscont_msgs/action/PickPlace: feedback per phase, cancel before a grasp). Images are
rendered at camera_rate_hz while someone subscribes to them, also while the arm moves; a frame
holds the simulation's lock only while its scene is copied.

Pick-and-place plans from the request's perceived object and the robot's own sensors: finger
opening and joint states for the grasp, /perception/segment to look again after a failed grasp,
the cameras' depth for the placement check. It reads no object state from the simulator; only
the /sim/* services do.

A pick-and-place runs in its own executor thread (reentrant callback group) while the other
services keep answering.
"""

from __future__ import annotations

import array
import json
import math
import threading
import time

import numpy as np
import rclpy
from geometry_msgs.msg import Point, Pose, PoseStamped, Quaternion
from hiviscont_msgs.msg import ObjectState
from hiviscont_msgs.srv import (GetCameraPose, GetGroundTruth, PickPlace, RemoveObjects, ResetSimulation,
                                SegmentView, SpawnObjects)
from builtin_interfaces.msg import Time as TimeMsg
from rcl_interfaces.msg import SetParametersResult
from rosgraph_msgs.msg import Clock
from hiviscont_msgs.action import PickPlace as PickPlaceAction
from rclpy.action import ActionServer, CancelResponse
from rclpy.callback_groups import MutuallyExclusiveCallbackGroup, ReentrantCallbackGroup
from rclpy.executors import ExternalShutdownException, MultiThreadedExecutor
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
from scipy.spatial.transform import Rotation
from sensor_msgs.msg import CameraInfo, Image, JointState
from std_srvs.srv import Trigger

from hiviscont.process_exit import exit_within_after_stop
from hiviscont.robot.controller import ArmController, RealTimePacer
from hiviscont.robot.pick_place import ObjectEstimate, PerceptionUnavailable, PickPlaceRequest, PickPlaceSkill
from hiviscont.robot.sensing import camera_looking_down_at, depth_occupancy, simulated_cameras
from hiviscont.robot.simulation import (GRIPPER_OPEN, CameraIntrinsics, ObjectPose, SimConfig, Simulation,
                                        SimulationError, SpawnRequest, quat_to_yaw)
from hiviscont.robot.world import WorldConfig

BASE_FRAME = "base"
DEFAULT_ATTEMPTS = 3
MAX_ATTEMPTS = 10
WORKSPACE_Z = (-0.01, 0.5)


def pose_msg_from_matrix(matrix: np.ndarray) -> Pose:
    quat = Rotation.from_matrix(matrix[:3, :3]).as_quat()  # x, y, z, w
    return Pose(position=Point(x=float(matrix[0, 3]), y=float(matrix[1, 3]), z=float(matrix[2, 3])),
                orientation=Quaternion(x=float(quat[0]), y=float(quat[1]), z=float(quat[2]), w=float(quat[3])))


def pose_msg_from_object(pose: ObjectPose) -> Pose:
    w, x, y, z = pose.quat_wxyz
    return Pose(position=Point(x=float(pose.position[0]), y=float(pose.position[1]), z=float(pose.position[2])),
                orientation=Quaternion(x=float(x), y=float(y), z=float(z), w=float(w)))


def pose_msg_from_estimate(estimate: ObjectEstimate) -> Pose:
    x, y, z = estimate.position
    return Pose(position=Point(x=float(x), y=float(y), z=float(z)),
                orientation=Quaternion(z=math.sin(estimate.yaw / 2), w=math.cos(estimate.yaw / 2)))


def camera_info_msg(intrinsics: CameraIntrinsics, frame_id: str, stamp) -> CameraInfo:
    info = CameraInfo()
    info.header.frame_id = frame_id
    info.header.stamp = stamp
    info.width, info.height = int(intrinsics.width), int(intrinsics.height)
    info.distortion_model = "plumb_bob"
    info.d = [0.0] * 5
    info.k = [float(intrinsics.fx), 0.0, float(intrinsics.cx), 0.0, float(intrinsics.fy), float(intrinsics.cy),
              0.0, 0.0, 1.0]
    info.r = [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]
    info.p = [float(intrinsics.fx), 0.0, float(intrinsics.cx), 0.0, 0.0, float(intrinsics.fy),
              float(intrinsics.cy), 0.0, 0.0, 0.0, 1.0, 0.0]
    return info


def finite(*values: float) -> bool:
    return all(math.isfinite(float(v)) for v in values)


def yaw_from_quaternion_msg(q: Quaternion) -> float:
    """Yaw of an orientation; an all-zero quaternion (unset) means no rotation."""
    values = (q.w, q.x, q.y, q.z)
    if not finite(*values):
        raise SimulationError("orientation must be finite numbers")
    norm = math.sqrt(sum(v * v for v in values))
    if norm < 1e-9:
        return 0.0
    return quat_to_yaw(tuple(v / norm for v in values))


class SimRobotNode(Node):
    def __init__(self) -> None:
        super().__init__("sim_robot")
        self.declare_parameter("real_time_factor", 1.0)
        self.declare_parameter("image_width", 640)
        self.declare_parameter("image_height", 480)
        self.declare_parameter("camera_rate_hz", 10.0)
        # Off: no frames while the arm moves (for slow machines); views are then taken at rest.
        self.declare_parameter("render_during_motion", True)
        self.declare_parameter("joint_state_rate_hz", 50.0)
        self.declare_parameter("default_max_attempts", DEFAULT_ATTEMPTS)
        self.declare_parameter("perception_timeout_s", 10.0)
        # clean: perfect renders; realistic: hiviscont.robot.sensor_model's depth and colour noise on
        # every frame, and per-scene lighting and table colour drawn from each /sim/reset seed
        self.declare_parameter("sensors", "clean")
        width = int(self.get_parameter("image_width").value)
        height = int(self.get_parameter("image_height").value)
        self.sim = Simulation(SimConfig(world=WorldConfig(image_width=width, image_height=height)))
        self.pacer = RealTimePacer(float(self.get_parameter("real_time_factor").value))
        self.controller = ArmController(self.sim, pacer=self.pacer)
        self._segment_client = self.create_client(SegmentView, "/perception/segment",
                                                  callback_group=ReentrantCallbackGroup())
        self.sensors: dict = {}  # camera -> SimulatedCamera when the sensors are realistic
        sensors = str(self.get_parameter("sensors").value)
        if sensors not in ("clean", "realistic"):
            raise ValueError(f"sensors must be clean or realistic, not {sensors!r}")
        self._draw_sensors(seed=0)
        self._camera_poses = {name: self.sim.camera_pose(name) for name in self.sim.camera_names}
        self._camera_intrinsics = {name: self.sim.camera_intrinsics(name) for name in self.sim.camera_names}
        self.skill = PickPlaceSkill(self.sim, self.controller, perceive=self._perceive_with_service,
                                    occupancy=depth_occupancy(simulated_cameras(self.sim, self.sensors.get),
                                                              self.sim.camera_names),
                                    locate_placed=self._locate_placed)
        self._motion = threading.Lock()  # held while the arm moves (pick-place, home)
        self._camera_for_perception = "pick_camera"
        self._view_requested = threading.Event()
        self._frames_rendered = 0
        self._rendered_state: np.ndarray | None = None
        self._cached_frames: dict[str, tuple[np.ndarray, np.ndarray]] = {}
        self.add_on_set_parameters_callback(self._on_parameters)

        latched = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=1, reliability=ReliabilityPolicy.RELIABLE,
                             durability=DurabilityPolicy.TRANSIENT_LOCAL)
        sensor = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=1, reliability=ReliabilityPolicy.RELIABLE)
        self.joint_pub = self.create_publisher(JointState, "/joint_states", 10)
        # simulated time, for nodes run with use_sim_time and for measuring the real-time factor
        self.clock_pub = self.create_publisher(Clock, "/clock", 10)
        self.cameras = {}
        for camera in self.sim.camera_names:
            self.cameras[camera] = {
                "image": self.create_publisher(Image, f"/{camera}/image_raw", sensor),
                "depth": self.create_publisher(Image, f"/{camera}/depth", sensor),
                "info": self.create_publisher(CameraInfo, f"/{camera}/camera_info", sensor),
                "pose": self.create_publisher(PoseStamped, f"/{camera}/pose", latched),
            }
            self._publish_camera_pose(camera)

        timers = MutuallyExclusiveCallbackGroup()
        cameras = MutuallyExclusiveCallbackGroup()
        services = ReentrantCallbackGroup()
        motion = ReentrantCallbackGroup()
        self.create_timer(1.0 / float(self.get_parameter("joint_state_rate_hz").value), self._on_joint_timer,
                          callback_group=timers)
        self.create_timer(1.0 / float(self.get_parameter("camera_rate_hz").value), self._on_camera_timer,
                          callback_group=cameras)
        self.create_service(PickPlace, "/robot/pick_place", self._on_pick_place, callback_group=motion)
        self.create_service(Trigger, "/robot/home", self._on_home, callback_group=motion)
        # the same as an action, with feedback per phase and cancel (ros2 action send_goal ...)
        self._pick_place_action = ActionServer(self, PickPlaceAction, "/robot/pick_place", self._execute_pick_place,
                                               cancel_callback=lambda _goal: CancelResponse.ACCEPT,
                                               callback_group=motion)
        for kind, name, handler in ((ResetSimulation, "/sim/reset", self._on_reset),
                                    (SpawnObjects, "/sim/spawn_objects", self._on_spawn),
                                    (RemoveObjects, "/sim/remove_objects", self._on_remove),
                                    (GetGroundTruth, "/sim/ground_truth", self._on_ground_truth),
                                    (GetCameraPose, "/sim/camera_pose", self._on_camera_pose)):
            self.create_service(kind, name, self._sim_service(name, handler), callback_group=services)
        self.create_service(Trigger, "/sim/truth_reads", self._sim_service("/sim/truth_reads", self._on_truth_reads),
                            callback_group=services)
        self.get_logger().info(f"sim_robot ready: cameras {', '.join(self.cameras)}, "
                               f"real_time_factor {self.pacer.real_time_factor:g}")

    # ---------------------------------------------------------------- parameters
    def _on_parameters(self, parameters) -> SetParametersResult:
        for parameter in parameters:
            if parameter.name == "real_time_factor":
                value = parameter.value
                if not isinstance(value, (int, float)) or not math.isfinite(float(value)) or value < 0:
                    return SetParametersResult(successful=False,
                                               reason="real_time_factor must be >= 0 (0: as fast as possible)")
                self.pacer.real_time_factor = float(value)
                self.pacer.start(self.sim.time)
        return SetParametersResult(successful=True)

    # ---------------------------------------------------------------- publishing
    def _publish_camera_pose(self, camera: str) -> None:
        message = PoseStamped()
        message.header.frame_id = BASE_FRAME
        message.header.stamp = self.get_clock().now().to_msg()
        message.pose = pose_msg_from_matrix(self.sim.camera_pose(camera))
        self.cameras[camera]["pose"].publish(message)

    def _on_joint_timer(self) -> None:
        if not self._motion.locked():
            # Idle: let the world keep settling in (roughly) real time.
            self.sim.step(0.02)
        names, position, velocity = self.sim.joint_state()
        message = JointState()
        message.header.stamp = self.get_clock().now().to_msg()
        message.name = list(names)
        message.position = [float(v) for v in position]
        message.velocity = [float(v) for v in velocity]
        self.joint_pub.publish(message)
        sim_ns = int(round(self.sim.time * 1e9))
        self.clock_pub.publish(Clock(clock=TimeMsg(sec=sim_ns // 1_000_000_000, nanosec=sim_ns % 1_000_000_000)))

    def _on_camera_timer(self) -> None:
        stamp = self.get_clock().now().to_msg()
        wanted = {}
        for camera, publishers in self.cameras.items():
            frame = f"{camera}_optical_frame"
            publishers["info"].publish(camera_info_msg(self.sim.camera_intrinsics(camera), frame, stamp))
            wants_image = publishers["image"].get_subscription_count() > 0
            wants_depth = publishers["depth"].get_subscription_count() > 0
            if wants_image or wants_depth:
                wanted[camera] = (wants_image, wants_depth)
        if not wanted:
            return
        moving = self._motion.locked()
        if moving and not self._view_requested.is_set() and not self.get_parameter("render_during_motion").value:
            return
        with self.sim.lock:
            state = np.concatenate([self.sim.data.qpos, [self.sim.model_version]])
        unchanged = (self._rendered_state is not None and state.shape == self._rendered_state.shape
                     and float(np.abs(state - self._rendered_state).max()) < 1e-5)
        if not unchanged:
            self._cached_frames = {}
        for camera in wanted:
            if camera not in self._cached_frames:
                # render_rgbd holds the simulation's lock only while it copies the scene
                self._cached_frames[camera] = self.sim.render_rgbd(camera)
        self._rendered_state = state
        for camera, (wants_image, wants_depth) in wanted.items():
            rgb, depth = self._cached_frames[camera]
            if camera in self.sensors:  # a real camera's noise is new in every frame
                rgb, depth = self.sensors[camera].measure(rgb, depth)
            frame = f"{camera}_optical_frame"
            publishers = self.cameras[camera]
            if wants_image:
                publishers["image"].publish(self._image_msg(rgb, "rgb8", 3, frame, stamp))
            if wants_depth:
                publishers["depth"].publish(self._image_msg(depth.astype(np.float32), "32FC1", 4, frame, stamp))
        self._frames_rendered += 1
        self._view_requested.clear()

    @staticmethod
    def _image_msg(pixels: np.ndarray, encoding: str, bytes_per_pixel: int, frame: str, stamp) -> Image:
        message = Image()
        message.header.frame_id = frame
        message.header.stamp = stamp
        message.height, message.width = int(pixels.shape[0]), int(pixels.shape[1])
        message.encoding = encoding
        message.is_bigendian = 0
        message.step = int(pixels.shape[1] * bytes_per_pixel)
        # array.array is what the field stores: assigning bytes costs ~50 ms per 640x480 frame
        # (a per-element conversion), an array.array of the same bytes ~0.5 ms.
        message.data = array.array("B", np.ascontiguousarray(pixels).tobytes())
        return message

    # ---------------------------------------------------------------- perception for retries
    def _locate_placed(self, target: ObjectEstimate) -> ObjectEstimate | None:
        """The placed object through /perception/segment, in the camera that sees its target most
        squarely: the detection within 3 cm of the target."""
        camera = camera_looking_down_at(target.position, self._camera_poses, self._camera_intrinsics)
        if camera is None:
            raise PerceptionUnavailable(f"no camera sees ({target.position[0]:.3f}, {target.position[1]:.3f})")
        return self._perceive_with_service(target, camera, radius=0.03)

    def _perceive_with_service(self, estimate: ObjectEstimate, camera: str | None = None,
                               radius: float = 0.08) -> ObjectEstimate | None:
        """Look again through /perception/segment, at a view taken after the arm stopped: the
        detection nearest the old estimate within radius. Raises PerceptionUnavailable when
        perception cannot answer."""
        camera = camera or self._camera_for_perception
        timeout = float(self.get_parameter("perception_timeout_s").value)
        if not self._segment_client.wait_for_service(timeout_sec=min(2.0, timeout)):
            raise PerceptionUnavailable("/perception/segment is not available")
        self._view_requested.set()
        fresh_after = self.get_clock().now()
        deadline = time.monotonic() + timeout
        while True:
            future = self._segment_client.call_async(SegmentView.Request(camera=camera))
            while not future.done() and time.monotonic() < deadline:
                time.sleep(0.02)
            response = future.result() if future.done() else None
            if response is None:
                raise PerceptionUnavailable(f"/perception/segment gave no answer within {timeout:.0f} s")
            if not response.success:
                raise PerceptionUnavailable(f"segmentation failed: {response.message}")
            if rclpy.time.Time.from_msg(response.header.stamp) >= fresh_after:
                break
            if time.monotonic() >= deadline:
                raise PerceptionUnavailable(f"no view of {camera} newer than the last "
                                            f"motion within {timeout:.0f} s")
            self._view_requested.set()
            time.sleep(0.05)
        best, best_distance = None, radius
        for detection in response.detections:
            c = detection.centroid
            distance = math.dist((c.x, c.y), estimate.position[:2])
            if distance < best_distance:
                best, best_distance = detection, distance
        if best is None:
            return None
        f = best.footprint
        return ObjectEstimate((best.centroid.x, best.centroid.y, best.centroid.z), float(f.yaw),
                              (float(f.length), float(f.width), float(f.height)))

    # ---------------------------------------------------------------- services
    def _within_table(self, x: float, y: float) -> bool:
        workcell = self.sim.config.world.workcell
        (tx, ty), (sx, sy) = workcell.table_centre_xy, workcell.table_size_xy
        return abs(x - tx) <= sx / 2 and abs(y - ty) <= sy / 2

    def _on_pick_place(self, request: PickPlace.Request, response: PickPlace.Response, on_phase=None,
                       should_cancel=None) -> PickPlace.Response:
        response.attempts = 0
        pick, place = request.pick_pose.position, request.place_position
        footprint = request.pick_footprint
        if not finite(pick.x, pick.y, pick.z, request.pick_yaw, place.x, place.y, place.z, request.place_yaw,
                      footprint.length, footprint.width, footprint.height):
            response.success, response.failure_reason = False, "invalid"
            response.message = ("pick_pose, pick_yaw, pick_footprint, place_position and place_yaw must be "
                                "finite numbers")
            return response
        if not all(0.0 < v <= 0.5 for v in (footprint.length, footprint.width, footprint.height)):
            response.success, response.failure_reason = False, "invalid"
            response.message = ("pick_footprint needs the perceived object's length, width and height "
                                "(each > 0 and <= 0.5 m), e.g. a Detection's footprint")
            return response
        for label, point in (("pick", pick), ("place", place)):
            if not self._within_table(point.x, point.y) or not WORKSPACE_Z[0] <= point.z <= WORKSPACE_Z[1]:
                response.success, response.failure_reason = False, "unreachable"
                response.message = (f"{label} position ({point.x:.3f}, {point.y:.3f}, {point.z:.3f}) is outside "
                                    f"the workspace (the table, z {WORKSPACE_Z[0]}..{WORKSPACE_Z[1]} m)")
                return response
        camera = request.camera or "pick_camera"
        if camera not in self.sim.camera_names:
            response.success, response.failure_reason = False, "invalid"
            response.message = f"unknown camera {camera!r}; cameras: {', '.join(self.sim.camera_names)}"
            return response
        if not self._motion.acquire(blocking=False):
            response.success, response.failure_reason = False, "busy"
            response.message = "the arm is busy with another motion; try again when it finishes"
            return response
        try:
            self._camera_for_perception = camera
            attempts = int(request.max_attempts) or int(self.get_parameter("default_max_attempts").value)
            attempts = min(attempts, MAX_ATTEMPTS)
            size = (float(footprint.length), float(footprint.width), float(footprint.height))
            estimate = ObjectEstimate((pick.x, pick.y, pick.z), float(request.pick_yaw), size)
            self.pacer.start(self.sim.time)
            result = self.skill.run(PickPlaceRequest(estimate, (place.x, place.y, place.z),
                                                     float(request.place_yaw), attempts,
                                                     yaw_symmetric=not request.keep_heading),
                                    on_phase=on_phase, should_cancel=should_cancel)
        except Exception as error:  # noqa: BLE001 - the node must keep serving
            self.get_logger().error(f"pick_place failed: {error!r}")
            response.success, response.failure_reason = False, "invalid"
            response.message = f"pick-and-place aborted: {error}"
            return response
        finally:
            self._motion.release()
        response.success = bool(result.success)
        response.message = result.message
        response.failure_reason = result.failure_reason
        response.attempts = int(result.attempts)
        if result.placed_pose is not None:
            response.placed_pose = pose_msg_from_estimate(result.placed_pose)
        self.get_logger().info(f"pick_place: {result.message} ({result.failure_reason or 'ok'})")
        return response

    def _execute_pick_place(self, goal_handle) -> PickPlaceAction.Result:
        goal = goal_handle.request
        request = PickPlace.Request(pick_pose=goal.pick_pose, pick_yaw=goal.pick_yaw,
                                    pick_footprint=goal.pick_footprint, keep_heading=goal.keep_heading,
                                    place_position=goal.place_position, place_yaw=goal.place_yaw,
                                    max_attempts=goal.max_attempts, camera=goal.camera)

        def feedback(phase: str, attempt: int) -> None:
            goal_handle.publish_feedback(PickPlaceAction.Feedback(phase=phase, attempt=int(attempt)))

        answer = self._on_pick_place(request, PickPlace.Response(), on_phase=feedback,
                                     should_cancel=lambda: goal_handle.is_cancel_requested)
        result = PickPlaceAction.Result(success=answer.success, message=answer.message,
                                        failure_reason=answer.failure_reason, attempts=answer.attempts,
                                        placed_pose=answer.placed_pose)
        if answer.failure_reason == "cancelled" and goal_handle.is_cancel_requested:
            goal_handle.canceled()
        elif answer.success:
            goal_handle.succeed()
        else:
            goal_handle.abort()
        return result

    def _on_home(self, request: Trigger.Request, response: Trigger.Response) -> Trigger.Response:
        if not self._motion.acquire(blocking=False):
            response.success, response.message = False, "busy: the arm is moving"
            return response
        try:
            self.controller.sync()
            self.pacer.start(self.sim.time)
            self.controller.move_joints(self.sim.config.home_q, gripper=GRIPPER_OPEN)
            response.success, response.message = True, "arm at home"
        except Exception as error:  # noqa: BLE001
            response.success, response.message = False, f"homing failed: {error}"
        finally:
            self._motion.release()
        return response

    def _busy(self) -> bool:
        return self._motion.locked()

    def _draw_sensors(self, seed: int) -> None:
        """A scene's lighting, table colour and camera automatics, from its seed (realistic sensors)."""
        if self.get_parameter("sensors").value != "realistic":
            return
        from hiviscont.robot.sensor_model import SceneAppearance, SensorModel, SimulatedCamera

        self.sim.set_appearance(SceneAppearance.draw(np.random.default_rng([seed, 1])))
        self.sensors.clear()
        for index, camera in enumerate(self.sim.camera_names):
            self.sensors[camera] = SimulatedCamera.for_scene(SensorModel(), self.sim.camera_intrinsics(camera),
                                                             [seed, 2, index])

    def _on_reset(self, request: ResetSimulation.Request, response: ResetSimulation.Response):
        if self._busy():
            response.success, response.message = False, "busy: wait for the running motion to finish"
            return response
        self.sim.reset()
        self._draw_sensors(int(request.seed))
        self.controller.sync()
        response.success, response.message = True, f"simulation reset (seed {request.seed}): no objects, arm home"
        return response

    def _on_spawn(self, request: SpawnObjects.Request, response: SpawnObjects.Response):
        if self._busy():
            response.success, response.message = False, "busy: wait for the running motion to finish"
            return response
        try:
            spawns = []
            for item in request.objects:
                p = item.pose.position
                if not finite(p.x, p.y, p.z):
                    raise SimulationError(f"{item.name or item.object_type}: position must be finite numbers")
                spawns.append(SpawnRequest(item.name, item.object_type, (p.x, p.y, p.z),
                                           yaw_from_quaternion_msg(item.pose.orientation)))
            if not spawns:
                raise SimulationError("no objects given")
            names = self.sim.spawn(spawns)
        except SimulationError as error:
            response.success, response.message = False, str(error)
            return response
        except Exception as error:  # noqa: BLE001
            response.success, response.message = False, f"spawn failed: {error}"
            return response
        response.success, response.names = True, list(names)
        response.message = f"spawned {len(names)} object(s)"
        return response

    def _on_remove(self, request: RemoveObjects.Request, response: RemoveObjects.Response):
        if self._busy():
            response.success, response.message = False, "busy: wait for the running motion to finish"
            return response
        try:
            names = self.sim.object_names() if request.all else list(request.names)
            removed = self.sim.remove(names)
        except SimulationError as error:
            response.success, response.message = False, str(error)
            return response
        response.success, response.removed = True, list(removed)
        response.message = f"removed {len(removed)} object(s)"
        return response

    def _sim_service(self, name: str, handler):
        """A /sim/* handler: its reads of simulator truth are the harness's, counted under its name."""

        def scoped(request, response):
            try:
                with self.sim.truth_scope(name):
                    return handler(request, response)
            except Exception as error:  # a request must always get an answer
                self.get_logger().error(f"{name} failed: {error!r}")
                response.success, response.message = False, f"{name} failed: {error}"
                return response

        return scoped

    def _on_truth_reads(self, request: Trigger.Request, response: Trigger.Response) -> Trigger.Response:
        """How often simulator truth was read, by whom: JSON {"/sim/ground_truth": n, ..., "unscoped": m};
        "unscoped" is everything outside the /sim/* services (the robot itself: must stay 0)."""
        with self.sim.lock:  # the counter is written under the simulation's lock
            counts = dict(self.sim.truth_reads)
        response.success, response.message = True, json.dumps(dict(sorted(counts.items())))
        return response

    def _on_ground_truth(self, request: GetGroundTruth.Request, response: GetGroundTruth.Response):
        response.objects = [ObjectState(name=pose.name, object_type=pose.object_type,
                                        pose=pose_msg_from_object(pose)) for pose in self.sim.ground_truth()]
        response.success, response.message = True, f"{len(response.objects)} object(s)"
        return response

    def _on_camera_pose(self, request: GetCameraPose.Request, response: GetCameraPose.Response):
        camera = request.camera
        if camera not in self.sim.camera_names:
            response.success = False
            response.message = f"unknown camera {camera!r}; cameras: {', '.join(self.sim.camera_names)}"
            return response
        response.pose = pose_msg_from_matrix(self.sim.camera_pose(camera))
        response.camera_info = camera_info_msg(self.sim.camera_intrinsics(camera), f"{camera}_optical_frame",
                                               self.get_clock().now().to_msg())
        response.success, response.message = True, f"{camera} optical frame in {BASE_FRAME}"
        return response

    def destroy_node(self) -> None:
        self._pick_place_action.destroy()
        self.sim.close()
        super().destroy_node()


def main(args=None) -> None:
    rclpy.init(args=args)
    node = SimRobotNode()
    executor = MultiThreadedExecutor(num_threads=6)
    executor.add_node(node)
    # rclpy can miss waking the executor on SIGTERM: the watchdog wakes it, and ends a stalled exit
    exit_within_after_stop("sim_robot", stopped=lambda: not rclpy.ok(), wake=executor.wake)
    try:
        executor.spin()
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        executor.shutdown()
        node.destroy_node()
        rclpy.try_shutdown()


if __name__ == "__main__":
    main()
