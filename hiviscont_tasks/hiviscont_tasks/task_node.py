"""The task node: records a demonstration as a scene graph and builds variants on request.

/utterance (std_msgs/String): during a demonstration every sentence records the object that
appeared since the last one; otherwise a sentence is a request that is turned into a goal graph
and built node by node through /perception/segment, /concepts/classify and /robot/pick_place.
Services /task/start_demonstration, /task/restart_demonstration, /task/finish_demonstration,
/task/cancel_build (Trigger); the action /task/build (hiviscont_msgs/action/Build: a request,
feedback per node, cancel) does what a request on /utterance does. Publishes /task/scene_graph, /task/goal_graph (transient local) and
/task/build_status.

Sentences wait in a bounded queue and are handled in order by one worker thread (a full queue
refuses a sentence with a status); builds run on their own thread. No callback waits on other
services, so every /task/* service answers at once, whatever the robot is doing. The modes are
hiviscont.tasks.modes.TaskModes: a demonstration in progress is discarded only by
/task/restart_demonstration.
"""

from __future__ import annotations

import math
import queue
import threading
import time
from pathlib import Path

import numpy as np
import rclpy
from rclpy.time import Time
from hiviscont_msgs.msg import BuildStatus, Question
from hiviscont_msgs.msg import SceneGraph as SceneGraphMsg
from hiviscont_msgs.srv import ClassifyDetections, ListConcepts, PickPlace, SegmentView, TeachConcept
from hiviscont_msgs.action import Build as BuildAction
from rclpy.action import ActionServer, CancelResponse
from rclpy.callback_groups import ReentrantCallbackGroup
from rclpy.executors import ExternalShutdownException, MultiThreadedExecutor
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from std_msgs.msg import String
from std_srvs.srv import Trigger

from hiviscont.language.requests import demonstration_command, is_intelligible_request
from hiviscont.language.vocabulary import DomainFacts
from hiviscont.language.commands import default_classifier_dir
from hiviscont.process_exit import exit_within_after_stop
from hiviscont.tasks.demonstration import TaskDetection, record_step
from hiviscont.tasks.dialogue import correction_kind
from hiviscont.tasks.goals import choose_object, infer_goal_graph, node_need, unknown_leaf_message
from hiviscont.tasks.modes import BUILDING, DEMONSTRATING, TaskModes
from hiviscont.tasks.scene_graph import Footprint, SceneGraph, offset
from hiviscont.workcell import DEFAULT_WORKCELL
from hiviscont_tasks.asking import QuestionAsker
from hiviscont_tasks.conversions import footprint_from_msg, scene_graph_to_msg
from hiviscont_tasks.repairs import (EXCLUDED_RADIUS_M, LATE_CORRECTION, SKIPPED, BuildCancelled, BuiltStructure,
                                     PlacedObject, RepairsMixin, pick_place_request)
from hiviscont_tasks.service_calls import ServiceCallError, call_service


class TaskNode(RepairsMixin, Node):
    def __init__(self) -> None:
        super().__init__("task_node")
        self.declare_parameter("domain", "house")
        # After the arm moves, a camera's latest frame may still show the scene as it was before;
        # segmentation waits up to this long for a frame taken after the motion ended.
        self.declare_parameter("fresh_view_timeout_s", 5.0)
        self.views_valid_after = None  # rclpy Time after which camera frames show the current scene
        self.declare_parameter("classifier_path", str(default_classifier_dir()))
        # learned: the trained node classifier (lexical rules when no checkpoint exists); lexical: rules
        # only; hybrid: rules where they parse the request, the learned classifier for the rest
        self.declare_parameter("node_classifier", "learned")
        self.declare_parameter("service_timeout_s", 30.0)
        self.declare_parameter("pick_place_timeout_s", 180.0)
        self.declare_parameter("max_attempts", 3)
        self.declare_parameter("placed_view_tries", 3)  # fresh task-camera views to find a placed object in
        # Least joint probability for an object to qualify for a node: below it the robot says
        # nothing qualifies rather than guess. Our own layout sessions build alike from 0.05 to 0.5
        # (recognition probe); true matches on pick-camera crops score as little as 0.2.
        self.declare_parameter("choice_threshold", 0.1)
        # rank objects whose measured footprint fits none of a node's shapes last (goals.choose_object)
        self.declare_parameter("use_footprints", True)
        self.declare_parameter("classify_demonstrated_objects", True)
        self.declare_parameter("utterance_queue_size", 16)  # sentences waiting beyond this are refused
        self.declare_parameter("max_utterance_chars", 500)
        # The repair dialogue (hiviscont.tasks.dialogue): ask on /task/question when unsure, take
        # corrections. Off: the robot guesses or stops, as the paper's system does.
        self.declare_parameter("dialogue", True)
        self.declare_parameter("ask_margin", 0.2)  # ask when the runner-up scores within this fraction of the best
        self.declare_parameter("change_margin", 0.15)  # ask when P(node changes) is within this of 0.5
        self.declare_parameter("answer_timeout_s", 60.0)
        self.declare_parameter("max_rephrasings", 2)
        # time to say "not that one" after a placement: the next pick waits this long after it, the
        # end of the build as well (a person needs a second or two to see and say it)
        self.declare_parameter("correction_window_s", 2.5)
        self.declare_parameter("max_corrections_per_node", 2)
        self.facts = DomainFacts.load(self.get_parameter("domain").value)
        self.workcell = DEFAULT_WORKCELL
        self.group = ReentrantCallbackGroup()
        latched = QoSProfile(depth=1, durability=DurabilityPolicy.TRANSIENT_LOCAL,
                             reliability=ReliabilityPolicy.RELIABLE)
        self.scene_pub = self.create_publisher(SceneGraphMsg, "/task/scene_graph", latched)
        self.goal_pub = self.create_publisher(SceneGraphMsg, "/task/goal_graph", latched)
        self.status_pub = self.create_publisher(BuildStatus, "/task/build_status", 10)
        self.question_pub = self.create_publisher(Question, "/task/question", latched)
        self.asker = QuestionAsker(self, self.question_pub, self.facts,
                                   lambda state, text, index: self.status(state, text, node_index=index))
        self.corrections: queue.Queue = queue.Queue(maxsize=4)
        self.answer_for: dict = {}  # a build's node concepts -> the person's answer about which kind of object
        self.rejected_shapes: dict = {}  # a build's node concepts -> shapes the person rejected for them
        self.last_build = None  # BuiltStructure of the last build that finished, for "... instead"
        self.last_placed_at = None  # time.monotonic() when the last object of this build went down
        self.create_subscription(String, "/utterance", self.on_utterance, 10, callback_group=self.group)
        self.create_service(Trigger, "/task/start_demonstration", self.on_start_demonstration, callback_group=self.group)
        self.create_service(Trigger, "/task/restart_demonstration", self.on_restart_demonstration,
                            callback_group=self.group)
        self.create_service(Trigger, "/task/finish_demonstration", self.on_finish_demonstration, callback_group=self.group)
        self.create_service(Trigger, "/task/cancel_build", self.on_cancel_build, callback_group=self.group)
        self.status_listeners: list = []  # the build action's view of the statuses
        self.build_action = ActionServer(self, BuildAction, "/task/build", self.execute_build,
                                         cancel_callback=lambda _goal: CancelResponse.ACCEPT,
                                         callback_group=self.group)
        self.segment_client = self.create_client(SegmentView, "/perception/segment", callback_group=self.group)
        self.classify_client = self.create_client(ClassifyDetections, "/concepts/classify", callback_group=self.group)
        self.list_client = self.create_client(ListConcepts, "/concepts/list", callback_group=self.group)
        self.pick_place_client = self.create_client(PickPlace, "/robot/pick_place", callback_group=self.group)
        self.teach_client = self.create_client(TeachConcept, "/concepts/teach", callback_group=self.group)
        self.lock = threading.Lock()  # guards the scene graph
        self.modes = TaskModes()
        self.graph = SceneGraph.with_origin()
        self.demonstrated = False
        self.cancel_event = threading.Event()
        self.build_thread: threading.Thread | None = None
        self._ended = threading.local()  # per build thread: whether it has left the building mode
        self.classifier = None
        self.utterances: queue.Queue = queue.Queue(maxsize=max(1, int(self.get_parameter("utterance_queue_size").value)))
        self.stopping = threading.Event()
        self.worker = threading.Thread(target=self.handle_queued_utterances, name="utterances", daemon=True)
        self.worker.start()
        self.publish_graph()
        self.get_logger().info("task node ready")

    @property
    def mode(self) -> str:
        return self.modes.mode

    # --- publishing -------------------------------------------------------------------------
    def status(self, state: str, message: str, node_index: int = 0, node_count: int = 0,
               concepts: list[str] | None = None, chosen: str = "", attempts: int = 0) -> None:
        if state in ("succeeded", "failed", "cancelled") and threading.current_thread() is self.build_thread:
            # the build is over before anyone hears so: whoever reacts may start the next at once
            self.end_build()
        msg = BuildStatus(state=state, node_index=node_index, node_count=node_count, concepts=list(concepts or []),
                          chosen_object=chosen, attempts=attempts, message=message)
        msg.header.stamp = self.get_clock().now().to_msg()
        self.status_pub.publish(msg)
        for listener in list(self.status_listeners):
            listener(msg)
        # rclpy loggers insist on one severity per call site, hence two calls.
        if state in ("refused", "failed"):
            self.get_logger().warning(f"[{state}] {message}")
        else:
            self.get_logger().info(f"[{state}] {message}")

    def end_build(self) -> None:
        """Leave the building mode once per build thread (a later build's mode is not touched)."""
        if getattr(self._ended, "done", False):
            return
        self._ended.done = True
        self.modes.build_ended()

    def publish_graph(self) -> None:
        self.scene_pub.publish(scene_graph_to_msg(self.graph, self.get_clock().now().to_msg(), self.workcell))

    # --- demonstration ----------------------------------------------------------------------
    def on_start_demonstration(self, request, response):
        with self.lock:
            recorded = len(self.graph.objects)
        transition = self.modes.start_demonstration(recorded)
        if not transition.accepted:
            response.success, response.message = False, transition.message
            return response
        return self._begin_demonstration(response, "demonstration started")

    def on_restart_demonstration(self, request, response):
        transition = self.modes.restart_demonstration()
        if not transition.accepted:
            response.success, response.message = False, transition.message
            return response
        with self.lock:
            discarded = len(self.graph.objects) if transition.previous == DEMONSTRATING else 0
        return self._begin_demonstration(response, f"demonstration restarted ({discarded} recorded object(s) "
                                                   "discarded)" if discarded else "demonstration started")

    def _begin_demonstration(self, response, what: str):
        with self.lock:
            self.graph = SceneGraph.with_origin()
            self.demonstrated = False
            self.last_build = None  # a new structure: nothing built from it yet to change
        self.publish_graph()
        self.status("demonstrating", f"{what}: place one object at a time and describe it")
        response.success, response.message = True, f"{what}; node 0 is the origin marker"
        return response

    def on_finish_demonstration(self, request, response):
        transition = self.modes.finish_demonstration()
        if not transition.accepted:
            response.success, response.message = False, transition.message
            return response
        with self.lock:
            count = len(self.graph.objects)
            self.demonstrated = count > 0
        self.publish_graph()
        message = (f"demonstration finished with {count} objects" if count
                   else "demonstration finished without any object: nothing to build from")
        self.status("idle", message, node_count=count)
        response.success, response.message = True, message
        return response

    def on_cancel_build(self, request, response):
        if self.mode != BUILDING:
            response.success, response.message = True, "no build is running"
            return response
        self.cancel_event.set()
        response.success, response.message = True, "cancelling: the robot stops after its current motion"
        return response

    def on_utterance(self, msg: String) -> None:
        """Queue the sentence for the worker; never waits."""
        text = msg.data if isinstance(msg.data, str) else ""
        limit = int(self.get_parameter("max_utterance_chars").value)
        if len(text) > limit:
            self.status("refused", f"that sentence is {len(text)} characters long; I take at most {limit}")
            return
        if self.asker.offer(text):  # the answer to the open question
            return
        if self.mode == BUILDING and self.take_correction(text):
            return
        try:
            self.utterances.put_nowait((text, self.modes.demonstration_id))
        except queue.Full:
            self.status("refused", f"I am busy: {self.utterances.qsize()} sentences are waiting; say it again "
                        f"when I have caught up ({text[:60]!r} not taken)")

    def handle_queued_utterances(self) -> None:
        while not self.stopping.is_set():
            try:
                text, demonstration_id = self.utterances.get(timeout=0.2)
            except queue.Empty:
                continue
            try:
                self.handle_utterance(text, demonstration_id)
            except Exception as error:  # never let one bad utterance take the node down
                self.get_logger().error(f"utterance handling crashed: {error!r}")
                self.status("failed", f"I could not handle {text!r}: {error}")

    def handle_utterance(self, text: str, demonstration_id: int | None = None) -> None:
        text = (text or "").strip()
        mode = self.mode
        if not text:
            self.status("refused", "I heard an empty utterance; please say what you want")
            return
        command = demonstration_command(text)
        if command == "start":
            answer = self.on_start_demonstration(None, Trigger.Response())
            if not answer.success:
                self.status("refused", answer.message)
            return
        if mode == DEMONSTRATING:
            if command == "finish":
                answer = self.on_finish_demonstration(None, Trigger.Response())
                if not answer.success:
                    self.status("refused", answer.message)
                return
            if demonstration_id is not None and demonstration_id != self.modes.demonstration_id:
                self.status("demonstrating", f"{text!r} was said during an earlier demonstration; not recorded")
                return
            self.record_demonstration_step(text)
            return
        if mode != BUILDING and self.get_parameter("dialogue").value and correction_kind(text) == "revise" \
                and self.last_build is not None:
            self.start_revision(text)
            return
        if mode == BUILDING:
            # not "refused": that would read as the end of the build to whoever waits for it
            self.status("building", f"I am still building; cancel the current build before asking again ({text!r} ignored)")
            return
        self.start_build(text)

    def segment_with_retries(self, camera: str, tries: int = 3):
        """Segmentation, retried: a view can be momentarily unusable (frames out of step)."""
        for attempt in range(tries):
            try:
                return self.segment(camera)
            except ServiceCallError as error:
                if attempt == tries - 1:
                    raise
                self.get_logger().info(f"segmenting {camera} again after: {error}")
                time.sleep(0.5)
        return []

    def record_demonstration_step(self, sentence: str) -> None:
        self.get_logger().info(f"demonstration sentence: {sentence!r}")
        try:
            detections_msg = self.segment_with_retries("task_camera")
        except ServiceCallError as error:
            self.status("demonstrating", f"could not see the task area, node not recorded: {error}")
            return
        detections = [self.task_detection(d) for d in detections_msg]
        object_type = None
        with self.lock:
            graph = self.graph
        from hiviscont.tasks.demonstration import find_new_detection

        found = find_new_detection(detections, graph, self.workcell)
        if found.detection is not None and self.get_parameter("classify_demonstrated_objects").value:
            object_type = self.classify_leaf(next(d for d in detections_msg if d.id == found.detection.id), sentence)
        with self.lock:
            node, message = record_step(self.graph, sentence, detections, self.facts, object_type, self.workcell)
        if node is not None and node.object_type:
            try:
                unknown = unknown_leaf_message(node.index, node.object_type, self.known_concepts(), self.facts)
            except ServiceCallError:
                unknown = ""  # the concept server is checked again when a build is asked for
            if unknown and self.get_parameter("dialogue").value:
                seen = next((d for d in detections_msg if found.detection and d.id == found.detection.id), None)
                taught = self.ask_to_teach(node.object_type, seen, node.index) if seen is not None else ""
                unknown = taught or unknown
            if unknown:
                message = f"{message}; {unknown}"
        # after any question about it: a demonstrator waiting for the node sees it once settled
        self.publish_graph()
        self.status("demonstrating", message if node else f"node not recorded: {message}",
                    node_index=node.index if node else 0, node_count=len(self.graph.objects),
                    chosen=node.object_type if node else "")

    def classify_leaf(self, detection_msg, sentence: str) -> str | None:
        """The demonstrated object's leaf concept (hiviscont.tasks.demonstration.demonstrated_leaf):
        the sentence's object name, else the concept learner among the leaves that fit what the
        sentence says and the measured footprint."""
        from hiviscont.tasks.demonstration import demonstrated_leaf

        def rank(candidates: list[str]) -> dict[str, float]:
            known = set(self.known_concepts())
            asked = [c for c in candidates if c in known]
            return self.classify([detection_msg], asked)[0] if asked else {}

        try:
            return demonstrated_leaf(sentence, footprint_from_msg(detection_msg.footprint), self.facts, rank)
        except ServiceCallError as error:
            self.get_logger().warning(f"concept server unavailable ({error}); the object stays unnamed")
            return demonstrated_leaf(sentence, footprint_from_msg(detection_msg.footprint), self.facts)

    # --- service calls ----------------------------------------------------------------------
    def segment(self, camera: str):
        deadline = time.monotonic() + float(self.get_parameter("fresh_view_timeout_s").value)
        while True:
            response = call_service(self.segment_client, SegmentView.Request(camera=camera),
                                 self.get_parameter("service_timeout_s").value)
            if not response.success:
                raise ServiceCallError(f"segmentation of {camera} failed: {response.message}")
            if self.views_valid_after is None or time.monotonic() > deadline:
                return list(response.detections)
            if Time.from_msg(response.header.stamp) >= self.views_valid_after:
                return list(response.detections)
            time.sleep(0.2)  # the view predates the last motion: wait for the next frame

    def known_concepts(self) -> list[str]:
        """The concepts the concept server holds now (a novel one only once it is taught)."""
        response = call_service(self.list_client, ListConcepts.Request(), self.get_parameter("service_timeout_s").value)
        if not response.success:
            raise ServiceCallError(f"listing concepts failed: {response.message}")
        return [c.name for c in response.concepts]

    def classify(self, detections, concepts: list[str]) -> list[dict[str, float]]:
        response = call_service(self.classify_client, ClassifyDetections.Request(detections=detections, concepts=concepts),
                             self.get_parameter("service_timeout_s").value)
        if not response.success:
            raise ServiceCallError(f"classification failed: {response.message}")
        by_id = {s.detection_id: dict(zip(s.concepts, (float(p) for p in s.probabilities))) for s in response.scores}
        return [by_id.get(d.id, {}) for d in detections]

    @staticmethod
    def task_detection(msg) -> TaskDetection:
        return TaskDetection(id=msg.id, position_base=(msg.centroid.x, msg.centroid.y, msg.centroid.z),
                             footprint=footprint_from_msg(msg.footprint), confidence=float(msg.confidence))

    # --- building ---------------------------------------------------------------------------
    def load_classifier(self):
        if self.classifier is None:
            from hiviscont.language.lexical_classifier import LexicalNodeClassifier

            if self.get_parameter("node_classifier").value == "lexical":
                self.classifier = LexicalNodeClassifier(self.facts)
                return self.classifier
            from hiviscont.language.node_classifier import NodeClassifier

            path = Path(self.get_parameter("classifier_path").value)
            try:
                self.classifier = NodeClassifier.load(path)
                self.get_logger().info(f"node classifier loaded from {path}")
                if self.get_parameter("node_classifier").value == "hybrid":
                    from hiviscont.language.hybrid_classifier import HybridNodeClassifier

                    self.classifier = HybridNodeClassifier(self.classifier, LexicalNodeClassifier(self.facts))
            except (OSError, ValueError) as error:
                self.get_logger().warning(f"no trained node classifier ({error}); using the lexical rules")
                self.classifier = LexicalNodeClassifier(self.facts)
        return self.classifier

    def start_build(self, request: str) -> threading.Thread | None:
        """The build's thread, started; None (with a refused status) when it cannot start."""
        with self.lock:
            graph, demonstrated = self.graph, self.demonstrated
        if not demonstrated or not graph.objects:
            self.status("refused", "I have not been shown a structure yet: start a demonstration first "
                        "(/task/start_demonstration), place and describe each object, then finish it")
            return None
        if not is_intelligible_request(request, self.facts):
            self.status("refused", f"I did not understand the request {request!r}; say what to build, "
                        "e.g. 'build the house with a green roof'")
            return None
        transition = self.modes.start_build()  # checked and made atomically
        if not transition.accepted:
            self.status("refused", f"{transition.message} ({request!r} ignored)")
            return None
        self.cancel_event.clear()
        # the request is about the scene as it is now: a camera frame from before it (objects
        # put out for this build not yet in view) must not be chosen from
        self.views_valid_after = self.get_clock().now()
        self.build_thread = threading.Thread(target=self.build, args=(graph, request), daemon=True)
        self.build_thread.start()
        return self.build_thread

    def execute_build(self, goal_handle) -> BuildAction.Result:
        """The /task/build action: the request built as if said, feedback from the build's statuses."""
        request = goal_handle.request.request
        statuses: list = []
        done = threading.Event()

        def listen(msg) -> None:
            statuses.append(msg)
            if msg.state in ("planning", "building"):
                goal_handle.publish_feedback(BuildAction.Feedback(state=msg.state, node_index=msg.node_index,
                                                                  node_count=msg.node_count, message=msg.message))
            if msg.state in ("succeeded", "failed", "cancelled", "refused"):
                done.set()

        self.status_listeners.append(listen)
        try:
            limit = int(self.get_parameter("max_utterance_chars").value)
            if len(request) > limit:
                self.status("refused", f"that request is {len(request)} characters long; I take at most {limit}")
                thread = None
            else:
                thread = self.start_build(request)
            while thread is not None and thread.is_alive():
                if goal_handle.is_cancel_requested:
                    self.cancel_event.set()
                thread.join(timeout=0.1)
        finally:
            self.status_listeners.remove(listen)
        final = next((m for m in reversed(statuses) if m.state in ("succeeded", "failed", "cancelled", "refused")),
                     None)
        state, message = (final.state, final.message) if final else ("failed", "the build ended without a status")
        result = BuildAction.Result(success=state == "succeeded", state=state, message=message,
                                    nodes_built=sum(1 for m in statuses if m.message.endswith(" placed")))
        if state == "succeeded":
            goal_handle.succeed()
        elif state == "cancelled" and goal_handle.is_cancel_requested:
            goal_handle.canceled()
        else:
            goal_handle.abort()
        return result

    def build(self, graph: SceneGraph, request: str) -> None:
        count = len(graph.objects)
        try:
            self.status("planning", f"inferring the goal graph for {request!r}", node_count=count)
            try:
                classifier = self.load_classifier()
            except (OSError, ValueError, KeyError) as error:
                self.status("failed", f"no node classifier available ({error}); train one with "
                            "`hiviscont train-node-classifier`", node_count=count)
                return
            try:
                known = self.known_concepts()
            except ServiceCallError as error:
                self.status("failed", f"the concept server cannot tell what I know ({error}); the robot has "
                            "not moved", node_count=count)
                return
            confirm = self.confirm_change(request) if self.get_parameter("dialogue").value else None
            goal = infer_goal_graph(graph, request, classifier, self.facts, known, confirm)
            self.goal_pub.publish(scene_graph_to_msg(goal, self.get_clock().now().to_msg(), self.workcell))
            self.build_goal(goal)
        except BuildCancelled:
            self.status("cancelled", "build cancelled; the robot has stopped", node_count=count)
        except Exception as error:  # a bug must not leave the node stuck in "building"
            self.get_logger().error(f"build crashed: {error!r}")
            self.status("failed", f"build stopped by an internal error: {error}", node_count=count)
        finally:
            self.end_build()

    def perceive_placed(self, target_task: tuple[float, float]) -> tuple[float, float] | None:
        """Where the placed object really is (task frame): the task camera's detection nearest the
        target, looked for in up to three fresh views; None when none shows it. Later nodes are
        placed relative to it."""
        tries = int(self.get_parameter("placed_view_tries").value)
        for attempt in range(tries):
            self.views_valid_after = self.get_clock().now()
            try:
                seen = [self.task_detection(d).position_task(self.workcell) for d in self.segment("task_camera")]
            except ServiceCallError as error:
                self.get_logger().info(f"could not re-perceive the task area: {error}")
                seen = []
            near = [p for p in seen if math.dist(p, target_task) < 0.03]
            if near:
                return min(near, key=lambda p: math.dist(p, target_task))
            if attempt < tries - 1:
                self.get_logger().info("the placed object is not in view yet; looking again")
                time.sleep(0.3)
        return None

    def check_cancel(self) -> None:
        if self.cancel_event.is_set():
            raise BuildCancelled()

    def build_goal(self, goal: SceneGraph) -> None:
        count = len(goal.objects)
        placed_task: dict[int, tuple[float, float]] = {0: (0.0, 0.0)}
        placed_footprints: dict[int, Footprint] = {}
        self.drain_corrections()
        self.answer_for, self.rejected_shapes, self.last_build = {}, {}, None
        self.last_placed_at = None
        placements: dict[int, PlacedObject] = {}
        placed_order: list[int] = []  # positions, in the order their objects went down
        excluded: dict[int, list[tuple[float, float]]] = {n.index: [] for n in goal.objects}
        corrections: dict[int, int] = {n.index: 0 for n in goal.objects}
        dialogue = bool(self.get_parameter("dialogue").value)
        position = 0
        while True:
            if position < count:
                self.check_cancel()
                node = goal.objects[position]
                placed = self.build_node(goal, position, placed_task, placed_footprints, excluded[node.index])
                if placed is None:
                    return  # stopped; the status says why
                if placed is SKIPPED:
                    position += 1
                    continue
                if placed is not LATE_CORRECTION:
                    placements[node.index] = placed
                    placed_order.append(position)
                    position += 1
                    continue
            elif not dialogue or not self.wait_for_correction():
                break  # the last node stood through the correction window
            # "not that one": about the object placed last
            if not placed_order:  # nothing placed yet that it could be about
                if position >= count:
                    break
                continue
            back = placed_order.pop()
            node = goal.objects[back]
            if corrections[node.index] >= int(self.get_parameter("max_corrections_per_node").value):
                self.status("building", f"node {node.index}: I have chosen again {corrections[node.index]} times; "
                            "I keep this one", node.index, count, node.concepts)
                placed_order.append(back)
                if position >= count:
                    break
                continue
            corrections[node.index] += 1
            wrong = placements.pop(node.index)
            if not self.put_back(node, wrong, count):
                return
            excluded[node.index].append(wrong.source_xy)
            self.remember_rejection(node, wrong)
            del placed_task[node.index], placed_footprints[node.index]
            position = back
        self.last_build = BuiltStructure(goal, placements, placed_task, placed_footprints)
        self.status("succeeded", f"built all {count} nodes", count, count)

    def target_task(self, node, footprint: Footprint, placed_task: dict[int, tuple[float, float]],
                    placed_footprints: dict[int, Footprint]) -> tuple[float, float]:
        """Where a node's object goes (task frame): its relation to where its reference really is."""
        ref = placed_task[node.reference]
        ref_extents = (0.0, 0.0) if node.reference == 0 else placed_footprints[node.reference].task_extents(self.workcell)
        ox, oy = offset(node.relation, ref_extents, footprint.task_extents(self.workcell))
        return ref[0] + ox, ref[1] + oy

    def build_node(self, goal: SceneGraph, position: int, placed_task: dict[int, tuple[float, float]],
                   placed_footprints: dict[int, Footprint], excluded: list[tuple[float, float]]):
        """Build one node: a PlacedObject, SKIPPED (the person said so), or None (stopped, status said)."""
        node, count = goal.objects[position], len(goal.objects)
        max_attempts = int(self.get_parameter("max_attempts").value)
        attempts, last_error = 0, ""
        while attempts < max_attempts:
            attempts += 1
            self.check_cancel()
            self.status("building", f"node {node.index}: looking for {' and '.join(node.concepts)}",
                        node.index, count, node.concepts, attempts=attempts)
            try:
                detections = [d for d in self.segment_with_retries("pick_camera")
                              if self.workcell.pick_area.contains(d.centroid.x, d.centroid.y, margin=-0.03)
                              and not any(math.dist((d.centroid.x, d.centroid.y), spot) < EXCLUDED_RADIUS_M
                                          for spot in excluded)]
            except ServiceCallError as error:
                last_error = str(error)
                continue
            if not detections:
                last_error = "the pick area is empty" if not excluded else "no object is left that you have not rejected"
                if attempts < max_attempts:
                    # an empty view right after objects were put down can be a frame from
                    # before they appeared: look again before concluding there is nothing
                    time.sleep(1.0)
                    continue
                break
            if not node.concepts:
                last_error = "I do not know which object this node needs"
                break
            detections = self.without_rejected_shapes(node, detections)
            try:
                known = self.known_concepts()
                need = node_need(node.concepts, known, self.facts)
                # the nodes still to come share the pick area's objects: this node's choice is
                # its part of the best assignment of objects to all of them (choose_object)
                later = [node_need(n.concepts, known, self.facts)
                         for n in goal.objects[position + 1:] if n.concepts]
                asked = list(dict.fromkeys(c for n in [need, *later] for c in n.concepts_to_ask()))
                scores = self.classify(detections, asked)
            except ServiceCallError as error:
                last_error = str(error)
                continue
            by_id = {d.id: d for d in detections}
            ids = [d.id for d in detections]
            score_table = {d.id: s for d, s in zip(detections, scores)}

            def score(candidates, concepts, table=score_table):
                return np.array([[table[i].get(c, 0.0) for c in concepts] for i in candidates])

            # Physical objects already placed are gone from the pick area; ids are per view.
            footprints = ({d.id: footprint_from_msg(d.footprint) for d in detections}
                          if self.get_parameter("use_footprints").value else None)
            choice = choose_object(ids, node.concepts, score, threshold=self.get_parameter("choice_threshold").value,
                                   evidence=need.evidence, later=later, footprints=footprints, sizes=need.sizes)
            chosen_id, message = choice.detection_id, choice.message
            if choice.detection_id is None and attempts < max_attempts:
                last_error = choice.message
                # one view can mislead (an object half in shadow, a frame caught mid-update;
                # full study runs under load saw a kept node score 0.00 on every object
                # whose fresh memory scores the same objects 1.00): look again first
                self.get_logger().info(f"node {node.index}: {choice.message}; looking again")
                time.sleep(1.0)
                self.views_valid_after = self.get_clock().now()
                continue
            if self.get_parameter("dialogue").value:
                decided = self.ask_which(node, count, detections, choice, score_table)
                if decided is SKIPPED:
                    self.status("building", f"node {node.index} skipped, as you said", node.index, count,
                                node.concepts)
                    placed_task[node.index] = self.target_task(node, node.footprint, placed_task, placed_footprints)
                    placed_footprints[node.index] = node.footprint
                    return SKIPPED
                if decided is not None:
                    chosen_id, message = decided
            if chosen_id is None:
                last_error = message
                break
            detection = by_id[chosen_id]
            chosen_fp = footprint_from_msg(detection.footprint)
            place_fp = node.footprint.with_size_of(chosen_fp)
            target_task = self.target_task(node, place_fp, placed_task, placed_footprints)
            x, y = self.workcell.task_to_base(*target_task)
            self.status("building", f"node {node.index}: {message}; placing it {node.relation} of node "
                        f"{node.reference}", node.index, count, node.concepts, chosen_id, attempts)
            if self.get_parameter("dialogue").value and self.correction_heard():
                return LATE_CORRECTION  # about the node placed before this one, which must come back first
            request = pick_place_request((detection.centroid.x, detection.centroid.y, detection.centroid.z),
                                         detection.footprint, (x, y, chosen_fp.height / 2), node.footprint.yaw,
                                         "pick_camera")
            try:
                result = call_service(self.pick_place_client, request, self.get_parameter("pick_place_timeout_s").value)
            except ServiceCallError as error:
                last_error = str(error)
                continue
            finally:
                self.views_valid_after = self.get_clock().now()
            if not result.success:
                if result.failure_reason == "no_object":
                    last_error = (f"the object I chose ({chosen_id}) is no longer where I saw it; "
                                  "looking again")
                else:
                    last_error = f"pick and place failed ({result.failure_reason or 'unknown'}): {result.message}"
                self.status("building", f"node {node.index}: {last_error}", node.index, count, node.concepts,
                            chosen_id, attempts)
                if result.failure_reason in ("unreachable", "invalid", "placement_blocked"):
                    break
                continue
            seen_at = self.perceive_placed(target_task)
            if seen_at is None:
                self.status("failed", f"node {node.index}: the robot reports the object placed, but the task "
                            f"camera does not see it within 3 cm of ({target_task[0]:.3f}, {target_task[1]:.3f}) "
                            "in the task frame; the robot has stopped", node.index, count, node.concepts,
                            chosen_id, attempts)
                return None
            placed_task[node.index] = seen_at
            placed_footprints[node.index] = place_fp
            self.last_placed_at = time.monotonic()
            self.status("building", f"node {node.index} placed", node.index, count, node.concepts,
                        chosen_id, attempts)
            return PlacedObject(chosen_id, (detection.centroid.x, detection.centroid.y), detection.footprint,
                                seen_at, place_fp)
        self.status("failed", f"node {node.index}: gave up after {attempts} attempts: {last_error}; "
                    "the robot has stopped", node.index, count, node.concepts, attempts=attempts)
        return None


def main(args=None) -> None:
    rclpy.init(args=args)
    node = None
    try:
        node = TaskNode()
        executor = MultiThreadedExecutor(num_threads=4)
        executor.add_node(node)
        # rclpy can miss waking the executor on SIGTERM: the watchdog wakes it, and ends a stalled exit
        exit_within_after_stop("task_node", stopped=lambda: not rclpy.ok(), wake=executor.wake)
        executor.spin()
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        if node is not None:
            node.cancel_event.set()
            node.stopping.set()
            node.destroy_node()
        rclpy.try_shutdown()


if __name__ == "__main__":
    main()
