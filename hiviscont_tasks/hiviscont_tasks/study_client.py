"""The study runner's ROS glue: a small rclpy client of the graph (nav2_simple_commander style).

The core library (hiviscont.study) has no ROS imports; it drives any ``StudyGraph`` and gets this
one from here when it runs the study live. It implements
``hiviscont.study.runner.StudyGraph`` with the graph's fixed names (team CONTRACTS.md):
/sim/reset, /sim/spawn_objects, /sim/remove_objects, /sim/ground_truth, /task/start_demonstration,
/task/finish_demonstration, /task/cancel_build, /concepts/teach, /utterance, /task/scene_graph,
/task/goal_graph, /task/build_status.
"""

from __future__ import annotations

import math
import queue
import threading
import time
from collections.abc import Sequence

from hiviscont.study.runner import TERMINAL_BUILD_STATES, BuildOutcome, GraphError
from hiviscont.study.scoring import PlacedObject
from hiviscont.study.session import InventoryItem, SpawnPose
from hiviscont_tasks.service_calls import ServiceCallError, ServiceTimeout, call_service

SERVICE_CALL_TIMEOUT_S = 30.0
# calls that do the same when sent twice, and how long each try waits for its answer
IDEMPOTENT_SERVICES = frozenset({"/sim/reset", "/sim/remove_objects", "/sim/ground_truth", "/concepts/list"})
IDEMPOTENT_ATTEMPT_S = 10.0
CAMERAS = ("pick_camera", "task_camera")
PHOTO_CAMERAS = ("task_camera",)  # what camera_image can give: the built structure for the figures
FRESH_FRAMES = 2
FRESH_FRAME_TIMEOUT_S = 5.0
TEACH_TIMEOUT_S = 60.0
TEACH_ATTEMPTS = 3


def _yaw_of(orientation) -> float:
    w, x, y, z = orientation.w, orientation.x, orientation.y, orientation.z
    return math.atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))


def _graph_to_dict(message) -> dict:
    return {"kind": message.kind, "request": message.request, "nodes": [
        {"index": int(node.index), "description": node.description, "object_type": node.object_type,
         "concepts": list(node.concepts), "changed": bool(node.changed), "reference": int(node.reference),
         "relation": node.relation,
         "position": [round(node.position.x, 4), round(node.position.y, 4), round(node.position.z, 4)],
         "footprint": [round(node.footprint.length, 4), round(node.footprint.width, 4),
                       round(node.footprint.height, 4), round(node.footprint.yaw, 4)]}
        for node in message.nodes]}


def _status_to_dict(message) -> dict:
    return {"state": message.state, "node_index": int(message.node_index), "node_count": int(message.node_count),
            "concepts": list(message.concepts), "chosen_object": message.chosen_object,
            "attempts": int(message.attempts), "message": message.message}


class RosStudyGraph:
    """rclpy client of the running graph; its own context, executor thread and node."""

    def __init__(self, node_name: str = "study_runner") -> None:
        import rclpy
        from rclpy.callback_groups import ReentrantCallbackGroup
        from rclpy.context import Context
        from rclpy.executors import MultiThreadedExecutor
        from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy, qos_profile_sensor_data
        from sensor_msgs.msg import CameraInfo, Image
        from std_msgs.msg import String
        from std_srvs.srv import Trigger

        from hiviscont_msgs.msg import BuildStatus, Question, SceneGraph
        from hiviscont_msgs.srv import (GetGroundTruth, ListConcepts, RemoveObjects, ResetSimulation,
                                        SpawnObjects, TeachConcept)

        self._rclpy = rclpy
        self._context = Context()
        from rclpy.signals import SignalHandlerOptions

        # the study's own handlers stop its nodes on Ctrl-C and SIGTERM; rclpy's would swallow them
        rclpy.init(context=self._context, signal_handler_options=SignalHandlerOptions.NO)
        self._node = rclpy.create_node(node_name, context=self._context)
        group = ReentrantCallbackGroup()
        self._clients = {
            "/sim/reset": self._node.create_client(ResetSimulation, "/sim/reset", callback_group=group),
            "/sim/spawn_objects": self._node.create_client(SpawnObjects, "/sim/spawn_objects", callback_group=group),
            "/sim/remove_objects": self._node.create_client(RemoveObjects, "/sim/remove_objects",
                                                            callback_group=group),
            "/sim/ground_truth": self._node.create_client(GetGroundTruth, "/sim/ground_truth", callback_group=group),
            "/task/start_demonstration": self._node.create_client(Trigger, "/task/start_demonstration",
                                                                  callback_group=group),
            "/task/finish_demonstration": self._node.create_client(Trigger, "/task/finish_demonstration",
                                                                   callback_group=group),
            "/task/cancel_build": self._node.create_client(Trigger, "/task/cancel_build", callback_group=group),
            "/concepts/teach": self._node.create_client(TeachConcept, "/concepts/teach", callback_group=group),
            "/concepts/list": self._node.create_client(ListConcepts, "/concepts/list", callback_group=group),
        }
        self._types = {"ResetSimulation": ResetSimulation, "SpawnObjects": SpawnObjects,
                       "RemoveObjects": RemoveObjects, "GetGroundTruth": GetGroundTruth, "Trigger": Trigger,
                       "TeachConcept": TeachConcept, "ListConcepts": ListConcepts}
        self._utterance = self._node.create_publisher(String, "/utterance", 10)
        self._string = String
        latched = QoSProfile(depth=1, durability=DurabilityPolicy.TRANSIENT_LOCAL,
                             reliability=ReliabilityPolicy.RELIABLE)
        self._lock = threading.Condition()
        self._scene_graph: dict | None = None
        self._goal_graph: dict | None = None
        self._statuses: list[dict] = []
        self._said_at = 0  # index into _statuses when the last sentence was said
        self._node.create_subscription(SceneGraph, "/task/scene_graph", self._on_scene_graph, latched,
                                       callback_group=group)
        self._node.create_subscription(SceneGraph, "/task/goal_graph", self._on_goal_graph, latched,
                                       callback_group=group)
        self._node.create_subscription(BuildStatus, "/task/build_status", self._on_status, 50,
                                       callback_group=group)
        self._node.create_subscription(Question, "/task/question", self._on_question, latched, callback_group=group)
        self._listener = None  # (kind, payload) -> None, called in order on its own thread
        self._events: queue.Queue = queue.Queue()
        self._seen_questions: set[tuple[int, int]] = set()
        threading.Thread(target=self._deliver_events, daemon=True).start()
        # Frames published per camera, so that a spawn can wait for views that show its objects.
        self._frames = {camera: 0 for camera in CAMERAS}
        # Colour frames asked for by camera_image (None: wanted, not come yet). The subscriptions live
        # as long as the node: destroying one while the executor waits on it kills the spin thread.
        self._photo_wanted: dict = {}
        for camera in PHOTO_CAMERAS:
            self._node.create_subscription(Image, f"/{camera}/image_raw",
                                           lambda msg, camera=camera: self._on_image(camera, msg),
                                           qos_profile_sensor_data, callback_group=group)
        for camera in CAMERAS:
            self._node.create_subscription(CameraInfo, f"/{camera}/camera_info",
                                           lambda _msg, camera=camera: self._on_frame(camera),
                                           qos_profile_sensor_data, callback_group=group)
        self._executor = MultiThreadedExecutor(num_threads=3, context=self._context)
        self._executor.add_node(self._node)
        self._thread = threading.Thread(target=self._executor.spin, daemon=True)
        self._thread.start()

    # --------------------------------------------------------------------------- callbacks
    def _on_scene_graph(self, message) -> None:
        with self._lock:
            self._scene_graph = _graph_to_dict(message)
            self._lock.notify_all()

    def _on_goal_graph(self, message) -> None:
        with self._lock:
            self._goal_graph = _graph_to_dict(message)
            self._lock.notify_all()

    def _on_image(self, camera: str, message) -> None:
        with self._lock:
            if camera in self._photo_wanted and self._photo_wanted[camera] is None:
                self._photo_wanted[camera] = message
                self._lock.notify_all()

    def _on_frame(self, camera: str) -> None:
        with self._lock:
            self._frames[camera] += 1
            self._lock.notify_all()

    def camera_image(self, camera: str, timeout_s: float = FRESH_FRAME_TIMEOUT_S):
        """The next colour frame of `camera` (one of PHOTO_CAMERAS) as an (H, W, 3) uint8 array, None
        if none came in time or it could not be read."""
        from hiviscont_perception.image_conversion import colour_from_msg

        if camera not in PHOTO_CAMERAS:
            return None
        with self._lock:
            self._photo_wanted[camera] = None
            deadline = time.monotonic() + timeout_s
            while self._photo_wanted.get(camera) is None:
                left = deadline - time.monotonic()
                if left <= 0:
                    self._photo_wanted.pop(camera, None)
                    return None
                self._lock.wait(timeout=min(left, 0.2))
            message = self._photo_wanted.pop(camera)
        try:
            return colour_from_msg(message)
        except ValueError:  # an image the converter refuses: no picture, not a failed session
            return None

    def wait_fresh_frames(self, frames: int = FRESH_FRAMES, timeout_s: float = FRESH_FRAME_TIMEOUT_S) -> bool:
        """Wait until every camera has published `frames` more frames (False: a camera is silent).

        Perception segments the latest image; a sentence sent before a frame with the new object
        would be paired with an old view.
        """
        deadline = time.monotonic() + timeout_s
        with self._lock:
            target = {camera: count + frames for camera, count in self._frames.items()}
            while any(self._frames[c] < target[c] for c in target):
                left = deadline - time.monotonic()
                if left <= 0:
                    return False
                self._lock.wait(timeout=min(left, 0.2))
        return True

    def _on_status(self, message) -> None:
        status = _status_to_dict(message)
        with self._lock:
            self._statuses.append(status)
            self._lock.notify_all()
        if self._listener is not None:
            self._events.put(("status", status))

    def _on_question(self, message) -> None:
        key = (int(message.id), int(message.attempt))
        if self._listener is None or key in self._seen_questions:
            return  # a latched question seen again after a reconnect
        self._seen_questions.add(key)
        self._events.put(("question", {
            "id": int(message.id), "attempt": int(message.attempt), "kind": message.kind, "text": message.text,
            "node_index": int(message.node_index), "choices": list(message.choices),
            "candidates": [{"id": d.id, "x": d.centroid.x, "y": d.centroid.y} for d in message.candidates]}))

    def _deliver_events(self) -> None:
        while True:
            kind, payload = self._events.get()
            listener = self._listener
            if listener is None:
                continue
            try:
                listener(kind, payload)
            except Exception as error:  # a participant's failure is the session's, reported there
                self._node.get_logger().error(f"study listener failed on {kind}: {error!r}")

    def listen(self, listener) -> None:
        """Call `listener(kind, payload)` for every question ("question") and build status
        ("status") from now on, in order, on a thread of its own; None stops it."""
        self._listener = listener

    # ------------------------------------------------------------------------------ plumbing
    def close(self) -> None:
        self._executor.shutdown(timeout_sec=2.0)
        self._thread.join(timeout=5.0)
        self._node.destroy_node()
        self._rclpy.try_shutdown(context=self._context)

    def _call(self, service: str, request, timeout_s: float = SERVICE_CALL_TIMEOUT_S):
        deadline = time.monotonic() + timeout_s
        while True:
            remaining = deadline - time.monotonic()
            # a request sent while the server's endpoints are still being matched can be lost: a
            # call that may run twice is sent again rather than waited on for the whole timeout
            attempt_s = min(remaining, IDEMPOTENT_ATTEMPT_S) if service in IDEMPOTENT_SERVICES else remaining
            try:
                response = call_service(self._clients[service], request, max(0.1, attempt_s), wait_for_service_s=10.0)
                break
            except ServiceTimeout as error:
                if deadline - time.monotonic() <= 0.1:
                    raise GraphError(f"service {service} did not answer within {timeout_s:.0f} s") from error
            except ServiceCallError as error:
                raise GraphError(str(error)) from error
        if hasattr(response, "success") and not response.success:
            raise GraphError(f"{service} refused: {response.message}")
        return response

    def wait_for_services(self, services: list[str], timeout_s: float) -> None:
        deadline = time.monotonic() + timeout_s
        for service in services:
            while not self._clients[service].wait_for_service(timeout_sec=0.5):
                if time.monotonic() > deadline:
                    raise GraphError(f"{service} did not come up within {timeout_s:.0f} s")

    def wait_until_ready(self, timeout_s: float, model: str | None = None) -> str:
        """Every service up, /utterance heard, and the concept server answering for `model`.

        Asking /concepts/list (rather than only waiting for the service name) makes sure a
        restarted concept server is the new one, holding the expected model.
        """
        deadline = time.monotonic() + timeout_s
        self.wait_for_services(list(self._clients), timeout_s)
        while self._utterance.get_subscription_count() == 0:
            if time.monotonic() > deadline:
                raise GraphError("nobody subscribes to /utterance (task_node not running?)")
            time.sleep(0.1)
        last = ""
        while time.monotonic() < deadline:
            try:
                response = self._call("/concepts/list", self._types["ListConcepts"].Request(),
                                      timeout_s=max(1.0, min(10.0, deadline - time.monotonic())))
            except GraphError as failure:
                last = str(failure)
                time.sleep(0.5)
                continue
            if model is None or response.model == model:
                return f"concept server: {response.model}, {len(response.concepts)} concepts"
            last = f"concept server holds model {response.model!r}, expected {model!r}"
            time.sleep(0.5)
        raise GraphError(f"the concept server is not ready within {timeout_s:.0f} s: {last}")

    def wait_for_recorder(self, timeout_s: float, node_name: str = "bag_recorder",
                          topics: Sequence[str] = ("/utterance", "/task/build_status",
                                                   *(f"/{camera}/image_raw" for camera in CAMERAS))) -> None:
        """Until the recorder node subscribes to `topics` (it subscribes as it discovers them), so
        that a session recorded from here on misses nothing."""
        deadline = time.monotonic() + timeout_s
        missing = list(topics)
        while missing:
            missing = [topic for topic in missing
                       if not any(info.node_name == node_name
                                  for info in self._node.get_subscriptions_info_by_topic(topic))]
            if not missing:
                return
            if time.monotonic() > deadline:
                raise GraphError(f"the recorder ({node_name}) does not subscribe to {', '.join(missing)} "
                                 f"within {timeout_s:.0f} s")
            time.sleep(0.2)

    # -------------------------------------------------------------------------- StudyGraph
    def reset(self, seed: int) -> None:
        self._call("/sim/reset", self._types["ResetSimulation"].Request(seed=int(seed)))
        with self._lock:
            self._statuses.clear()
            self._said_at = 0

    def spawn(self, objects: Sequence[SpawnPose | InventoryItem]) -> None:
        from hiviscont_msgs.msg import ObjectState

        request = self._types["SpawnObjects"].Request()
        for item in objects:
            state = ObjectState(name=item.name, object_type=item.object_type)
            state.pose.position.x, state.pose.position.y, state.pose.position.z = (
                float(item.x), float(item.y), float(item.z))
            state.pose.orientation.w = math.cos(item.yaw / 2)
            state.pose.orientation.z = math.sin(item.yaw / 2)
            request.objects.append(state)
        self._call("/sim/spawn_objects", request)
        self.wait_fresh_frames()

    def remove_all(self) -> None:
        self._call("/sim/remove_objects", self._types["RemoveObjects"].Request(all=True))

    def ground_truth(self) -> list[PlacedObject]:
        response = self._call("/sim/ground_truth", self._types["GetGroundTruth"].Request())
        return [PlacedObject(item.name, item.object_type, item.pose.position.x, item.pose.position.y,
                             _yaw_of(item.pose.orientation), item.pose.position.z)
                for item in response.objects]

    def start_demonstration(self) -> None:
        with self._lock:
            self._scene_graph = None
        self._call("/task/start_demonstration", self._types["Trigger"].Request())

    def finish_demonstration(self) -> None:
        self._call("/task/finish_demonstration", self._types["Trigger"].Request())

    def say(self, text: str) -> None:
        with self._lock:
            self._said_at = len(self._statuses)
        self._utterance.publish(self._string(data=text))

    def _demonstrated_nodes(self) -> int:
        graph = self._scene_graph
        if not graph:
            return 0
        return sum(1 for node in graph["nodes"] if node["index"] > 0)

    def wait_scene_graph_nodes(self, count: int, timeout_s: float) -> dict:
        deadline = time.monotonic() + timeout_s
        with self._lock:
            while self._demonstrated_nodes() < count:
                # The task node answers a sentence it could not pair with an object with a
                # "demonstrating" status for no node (node_index 0): no need to wait it out.
                refusals = [s for s in self._statuses[self._said_at:]
                            if s["state"] == "demonstrating" and s["node_index"] == 0]
                if refusals:
                    raise GraphError(f"node {count} not recorded: {refusals[-1]['message']}")
                left = deadline - time.monotonic()
                if left <= 0:
                    statuses = [s["message"] for s in self._statuses[-2:] if s["message"]]
                    raise GraphError(f"the scene graph did not reach {count} nodes within {timeout_s:.0f} s "
                                     f"(has {self._demonstrated_nodes()})"
                                     + (f"; task node said: {' | '.join(statuses)}" if statuses else ""))
                self._lock.wait(timeout=min(left, 0.5))
            return self._scene_graph

    def teach(self, name: str, description: str, camera: str) -> str:
        request = self._types["TeachConcept"].Request(name=name, description=description,
                                                      use_detection=False, camera=camera,
                                                      update_existing=False)
        for attempt in range(TEACH_ATTEMPTS):
            try:
                response = self._call("/concepts/teach", request, timeout_s=TEACH_TIMEOUT_S)
                break
            except GraphError as failure:
                # A view taken before the table settled can show more (or fewer) objects than the
                # one being taught; look again on fresh frames, as a person would wait and retry.
                if attempt + 1 == TEACH_ATTEMPTS or "in view" not in str(failure):
                    raise
                self.wait_fresh_frames(frames=3)
        relations = ", ".join(f"{kind}({concept})" for kind, concept in
                              zip(response.relation_types, response.related_concepts))
        return f"{response.message} [{relations}]" if relations else response.message

    def request_build(self, text: str, timeout_s: float) -> BuildOutcome:
        with self._lock:
            self._statuses.clear()
            self._goal_graph = None
        self.say(text)
        deadline = time.monotonic() + timeout_s
        with self._lock:
            while True:
                # a refusal ends the wait only before the build started (a sentence refused
                # during it leaves the build running)
                started = any(s["state"] in ("planning", "building") for s in self._statuses)
                terminal = [s for s in self._statuses if s["state"] in TERMINAL_BUILD_STATES
                            and not (started and s["state"] == "refused")]
                if terminal:
                    return BuildOutcome(terminal[-1]["state"], terminal[-1]["message"], list(self._statuses))
                left = deadline - time.monotonic()
                if left <= 0:
                    last = self._statuses[-1]["message"] if self._statuses else "no build status received"
                    return BuildOutcome("timeout", last, list(self._statuses))
                self._lock.wait(timeout=min(left, 0.5))

    def cancel_build(self, wait_s: float = 60.0) -> None:
        """Cancel a running build and wait until the task node says it stopped (the arm finishes
        its current motion first), so that the next session does not meet a busy robot."""
        response = self._call("/task/cancel_build", self._types["Trigger"].Request())
        if "no build is running" in response.message:
            return
        deadline = time.monotonic() + wait_s
        with self._lock:
            while not any(s["state"] in TERMINAL_BUILD_STATES for s in self._statuses):
                left = deadline - time.monotonic()
                if left <= 0:
                    raise GraphError(f"the build did not stop within {wait_s:.0f} s of being cancelled")
                self._lock.wait(timeout=min(left, 0.5))

    def goal_graph(self) -> dict | None:
        with self._lock:
            return self._goal_graph
