"""The task node's side of the repair dialogue: questions during a build and corrections.

A mixin of TaskNode (it uses the node's parameters, service clients and status publisher); what
to ask and how answers are read is hiviscont.tasks.dialogue, which has no ROS in it.
"""

from __future__ import annotations

import math
import queue
import threading
import time
from dataclasses import dataclass

from geometry_msgs.msg import Point, Pose
from hiviscont_msgs.srv import PickPlace, TeachConcept

from hiviscont.language.vocabulary import words
from hiviscont.tasks.dialogue import (Candidate, close_call, correction_kind, describe, resolve_selection,
                                      shape_of_footprint, unsure_change)
from hiviscont.tasks.scene_graph import Footprint
from hiviscont_tasks.asking import NO_ANSWER, Accept, Rephrase
from hiviscont_tasks.conversions import footprint_from_msg
from hiviscont_tasks.service_calls import ServiceCallError, call_service

class BuildCancelled(RuntimeError):
    """The person (or /task/cancel_build) stopped the build."""


SKIPPED = object()  # the person said to leave a node out
LATE_CORRECTION = object()  # "not that one" heard while the next node was being chosen
EXCLUDED_RADIUS_M = 0.02  # a detection this close to where a rejected object was put back is that object
MAX_OFFERED = 3  # objects a "which" question names


def pick_place_request(pick_xyz, pick_footprint, place_xyz, place_yaw: float, camera: str) -> PickPlace.Request:
    """Pick the object at pick_xyz (base frame, its footprint message giving size and heading) and
    set it down at place_xyz turned to place_yaw; the robot retries on its own (max_attempts 0)."""
    yaw = float(pick_footprint.yaw)
    pick_pose = Pose()
    pick_pose.position = Point(x=float(pick_xyz[0]), y=float(pick_xyz[1]), z=float(pick_xyz[2]))
    pick_pose.orientation.w = math.cos(yaw / 2)
    pick_pose.orientation.z = math.sin(yaw / 2)
    return PickPlace.Request(pick_pose=pick_pose, pick_yaw=yaw, pick_footprint=pick_footprint, keep_heading=False,
                             place_position=Point(x=float(place_xyz[0]), y=float(place_xyz[1]), z=float(place_xyz[2])),
                             place_yaw=float(place_yaw), max_attempts=0, camera=camera)


@dataclass(frozen=True)
class PlacedObject:
    detection_id: str
    source_xy: tuple[float, float]  # where it was picked (base frame)
    source_footprint: object  # hiviscont_msgs/Footprint as detected there
    seen_task: tuple[float, float]  # where the task camera sees it now (task frame)
    footprint: Footprint  # as placed


@dataclass
class BuiltStructure:
    """What the last finished build put where: its goal, the object of every built node, and
    the positions (task frame) and footprints later nodes are placed against."""
    goal: object  # SceneGraph
    placements: dict  # node index -> PlacedObject
    placed_task: dict
    placed_footprints: dict


class RepairsMixin:
    # --- "make the roof blue instead": changing a finished build ------------------------------
    def start_revision(self, text: str) -> None:
        transition = self.modes.start_build()
        if not transition.accepted:
            self.status("refused", f"{transition.message} ({text!r} ignored)")
            return
        self.cancel_event.clear()
        self.views_valid_after = self.get_clock().now()
        self.build_thread = threading.Thread(target=self.revise, args=(text,), daemon=True)
        self.build_thread.start()

    def revise(self, text: str) -> None:
        """Take down the nodes the sentence changes and build them again; the rest stays."""
        from hiviscont.tasks.goals import infer_goal_graph, revise_goal
        from hiviscont.tasks.scene_graph import SceneGraph
        from hiviscont_tasks.conversions import scene_graph_to_msg

        built = self.last_build
        try:
            self.status("planning", f"changing the finished build: {text!r}", node_count=len(built.goal.objects))
            with self.lock:
                demonstration = self.graph
            revision = infer_goal_graph(demonstration, text, self.load_classifier(), self.facts, self.known_concepts())
            goal, redo = revise_goal(built.goal, revision)
            if not redo:
                self.status("succeeded", f"nothing to change for {text!r}: every node already is what it asks for")
                return
            self.goal_pub.publish(scene_graph_to_msg(goal, self.get_clock().now().to_msg(), self.workcell))
            nodes = {n.index: n for n in goal.objects}
            placed_task, placed_footprints = dict(built.placed_task), dict(built.placed_footprints)
            replaced: dict[int, list[tuple[float, float]]] = {index: [] for index in redo}
            for index in reversed(redo):  # the last placed first: nothing rests against it
                placed = built.placements.get(index)
                if placed is not None:
                    self.check_cancel()
                    if not self.put_back(nodes[index], placed, len(redo)):
                        return
                    del built.placements[index]
                    replaced[index].append(placed.source_xy)  # asked to be something else: not it again
            subgoal = SceneGraph(nodes=[goal.nodes[0], *(nodes[i] for i in redo)], kind="goal", request=goal.request)
            for position, index in enumerate(redo):
                self.check_cancel()
                placed = self.build_node(subgoal, position, placed_task, placed_footprints, replaced[index])
                if placed is None:
                    return
                if placed is not SKIPPED:
                    built.placements[index] = placed
            self.last_build = BuiltStructure(goal, built.placements, placed_task, placed_footprints)
            self.status("succeeded", f"changed node(s) {', '.join(map(str, redo))} for {text!r}",
                        len(redo), len(redo))
        except BuildCancelled:
            self.status("cancelled", "change cancelled; the robot has stopped")
        except ServiceCallError as error:
            self.status("failed", f"could not change the build: {error}")
        except Exception as error:  # a bug must not leave the node stuck in "building"
            self.get_logger().error(f"revision crashed: {error!r}")
            self.status("failed", f"change stopped by an internal error: {error}")
        finally:
            self.end_build()

    # --- corrections heard while building --------------------------------------------------
    def take_correction(self, text: str) -> bool:
        """A sentence said during a build: "stop" cancels (always); with the dialogue on, "not that
        one" rejects the object placed last. False: not a correction."""
        kind = correction_kind(text)
        if kind == "stop":
            self.cancel_event.set()
            self.status("building", "stopping: the robot halts after its current motion")
            return True
        if kind == "reject" and self.get_parameter("dialogue").value:
            try:
                self.corrections.put_nowait(text)
            except queue.Full:
                return True  # already told
            self.status("building", f"understood ({text!r}): I will put that object back and choose again")
            return True
        return False

    def drain_corrections(self) -> None:
        while True:
            try:
                self.corrections.get_nowait()
            except queue.Empty:
                return

    def _window_left(self) -> float:
        if self.last_placed_at is None:
            return 0.0
        return self.last_placed_at + float(self.get_parameter("correction_window_s").value) - time.monotonic()

    def wait_for_correction(self) -> bool:
        """True when the person rejects the object placed last before its correction window ends."""
        try:
            self.corrections.get(timeout=max(0.0, self._window_left()))
            return True
        except queue.Empty:
            return False

    def correction_heard(self) -> bool:
        """Before the next pick: the last placement's window is waited out, then any correction taken."""
        left = self._window_left()
        if left > 0:
            time.sleep(left)
        try:
            self.corrections.get_nowait()
            return True
        except queue.Empty:
            return False

    def remember_rejection(self, node, placed: PlacedObject) -> None:
        """A rejected object's shape (measured) is avoided for nodes needing the same, this build."""
        shape = shape_of_footprint(footprint_from_msg(placed.source_footprint), self.facts)
        if shape:
            self.rejected_shapes.setdefault(tuple(node.concepts), set()).add(shape)

    def without_rejected_shapes(self, node, detections):
        """The detections less those shaped like objects the person rejected for such a node
        (all of them when nothing else is left)."""
        rejected = self.rejected_shapes.get(tuple(node.concepts))
        if not rejected:
            return detections
        kept = [d for d in detections
                if shape_of_footprint(footprint_from_msg(d.footprint), self.facts) not in rejected]
        return kept or detections

    def put_back(self, node, placed: PlacedObject, count: int) -> bool:
        """Take a rejected object from the structure back to where it was picked."""
        x, y = self.workcell.task_to_base(*placed.seen_task)
        footprint = placed.source_footprint
        picked_as = type(footprint)(length=footprint.length, width=footprint.width, height=footprint.height,
                                    yaw=float(placed.footprint.yaw))
        request = pick_place_request((x, y, footprint.height / 2), picked_as,
                                     (*placed.source_xy, footprint.height / 2), footprint.yaw, "task_camera")
        self.status("building", f"node {node.index}: putting {placed.detection_id} back where it was",
                    node.index, count, node.concepts, placed.detection_id)
        try:
            result = call_service(self.pick_place_client, request, self.get_parameter("pick_place_timeout_s").value)
        except ServiceCallError as error:
            result, reason = None, str(error)
        finally:
            self.views_valid_after = self.get_clock().now()
        if result is None or not result.success:
            reason = reason if result is None else f"{result.failure_reason or 'unknown'}: {result.message}"
            self.status("failed", f"node {node.index}: I could not put the rejected object back ({reason}); the "
                        "robot has stopped", node.index, count, node.concepts)
            return False
        return True

    # --- questions ---------------------------------------------------------------------------
    def _ask(self, kind: str, text: str, interpret, cancelled=None, **fields):
        return self.asker.ask(kind, text, interpret, timeout_s=float(self.get_parameter("answer_timeout_s").value),
                              max_rephrasings=int(self.get_parameter("max_rephrasings").value),
                              cancelled=cancelled or self.cancel_event.is_set, **fields)

    def _stop_if_told(self, decided) -> None:
        if decided == "stop":
            self.cancel_event.set()
            self.check_cancel()

    @staticmethod
    def _best_alike(selection, by_id, ranking, facts) -> str | None:
        """The robot's best-ranked of the objects an answer points at, when they all look alike."""
        if not selection.ids or len({describe(by_id[i], (), facts) for i in selection.ids if i in by_id}) != 1:
            return None
        return next((i for i, _ in ranking if i in selection.ids), selection.ids[0])

    def confirm_change(self, request: str):
        """infer_goal_graph's confirm: ask whether a node changes when the classifier is unsure."""
        margin = float(self.get_parameter("change_margin").value)

        def confirm(node, prediction, concepts):
            if not unsure_change(prediction.p_changed, margin):
                return None
            wanted = " and ".join(words(c) for c in concepts)
            shown = words(node.object_type) if node.object_type else "object"
            text = (f"For {request!r}: should node {node.index} (the {shown}) become {wanted}? "
                    "Say yes or no.")

            def interpret(answer):
                if answer.stop:
                    return Accept("stop")
                if answer.yes != answer.no:
                    return Accept(answer.yes)
                return Rephrase(f"Sorry, yes or no: should node {node.index} (the {shown}) become {wanted}?")

            decided = self._ask("change", text, interpret, node_index=node.index, answers=["yes", "no", "stop"])
            self._stop_if_told(decided)
            if decided is NO_ANSWER:
                self.status("planning", f"no answer about node {node.index}: I follow the classifier "
                            f"(P(change) = {prediction.p_changed:.2f})", node.index)
                return None
            return bool(decided)

        return confirm

    def _candidates(self, detections, score_table, extra_concepts=()) -> list[Candidate]:
        """Every detection with the colours (and `extra_concepts`) scored, for describing and resolving."""
        wanted = [c for c in dict.fromkeys([*self.facts.colors, *extra_concepts])
                  if any(c not in score_table[d.id] for d in detections)]
        if wanted:
            known = set(self.known_concepts())
            wanted = [c for c in wanted if c in known]
        if wanted:
            for detection, scores in zip(detections, self.classify(detections, wanted)):
                score_table[detection.id] = {**score_table[detection.id], **scores}
        return [Candidate(d.id, self.workcell.base_to_task(d.centroid.x, d.centroid.y),
                          footprint_from_msg(d.footprint), score_table[d.id]) for d in detections]

    def ask_which(self, node, count, detections, choice, score_table):
        """Ask which object a node should take when the best two are close or none qualifies.

        None: no question was needed (or no answer came: the robot's own choice stands, said so);
        (detection id, message); SKIPPED. A "stop" answer cancels the build."""
        ranking = list(choice.ranking)
        margin = float(self.get_parameter("ask_margin").value)
        none_qualified = choice.detection_id is None
        remembered = self.answer_for.get(tuple(node.concepts))
        if remembered is not None:  # the person already said which kind, for a node needing the same
            try:
                candidates = self._candidates(detections, score_table,
                                              [c for c in remembered.concepts if c not in self.facts.colors])
            except ServiceCallError:
                candidates = []
            selection = resolve_selection(remembered, candidates, self.facts, (), self.workcell)
            best = self._best_alike(selection, {c.id: c for c in candidates}, ranking, self.facts)
            if best is not None:
                return (best, f"chose {best}: {selection.reason}, as you said before")
        if none_qualified:
            offered = [i for i, _ in ranking[:MAX_OFFERED]]
        elif len(ranking) >= 2 and close_call(ranking[0][1], ranking[1][1], margin):
            offered = [i for i, p in ranking[:MAX_OFFERED] if close_call(ranking[0][1], p, margin)]
        else:
            return None
        try:
            candidates = self._candidates(detections, score_table)
        except ServiceCallError as error:
            self.get_logger().info(f"cannot describe the objects to ask about them: {error}")
            return None
        by_id = {c.id: c for c in candidates}
        offered_candidates = [by_id[i] for i in offered]
        choices = [describe(c, offered_candidates, self.facts) for c in offered_candidates]
        names = [describe(c, (), self.facts) for c in offered_candidates]
        if not none_qualified and len(set(names)) == 1:
            return None  # the close objects look alike: either will do
        wanted = " and ".join(words(c) for c in node.concepts)
        listed = ", ".join(choices[:-1]) + f" or {choices[-1]}" if len(choices) > 1 else choices[0]
        if none_qualified:
            text = (f"Node {node.index} needs something {wanted}, and no object looks it to me. Shall I use "
                    f"{listed}? You can also say skip it, or stop.")
        else:
            text = f"Node {node.index} needs something {wanted}: {listed}? Or say any of them, skip it, or stop."
        robot_first = None if none_qualified else choice.detection_id

        def interpret(answer):
            if answer.stop:
                return Accept("stop")
            if answer.skip:
                return Accept(SKIPPED)
            if answer.any:
                return Accept((robot_first or offered[0], "any of them, you said"))
            if answer.selects:
                extra = [c for c in answer.concepts if c not in self.facts.colors]
                try:
                    pool = self._candidates(detections, score_table, extra) if extra else candidates
                except ServiceCallError as error:
                    return Rephrase(f"I could not look at the objects again ({error}); which one: {listed}?")
                selection = resolve_selection(answer, pool, self.facts, offered, self.workcell)
                if selection.ids and answer.ordinal is None and not answer.position:
                    self.answer_for[tuple(node.concepts)] = answer  # a kind of object, not one object
                if len(selection.ids) == 1:
                    return Accept((selection.ids[0], f"chose {selection.ids[0]}: {selection.reason}, as you said"))
                if not selection.ids:
                    return Rephrase(f"I do not see {selection.reason or 'that'} here. Which one: {listed}?")
                best = self._best_alike(selection, by_id, ranking, self.facts)
                if best is not None:
                    return Accept((best, f"chose {best}: {selection.reason}, as you said"))
                matching = [by_id[i] for i in selection.ids if i in by_id]
                named = [describe(c, matching, self.facts) for c in matching[:MAX_OFFERED]]
                return Rephrase(f"Which {selection.reason} one: {', '.join(named[:-1])} or {named[-1]}?")
            return Rephrase(f"Sorry, I did not get that. For node {node.index}, which one: {listed}? "
                            "Or say any of them, skip it, or stop.")

        decided = self._ask("which", text, interpret, node_index=node.index,
                            candidates=[d for d in detections if d.id in offered], choices=choices,
                            answers=["any of them", "skip it", "stop"] if not none_qualified else ["skip it", "stop"])
        self._stop_if_told(decided)
        if decided is NO_ANSWER:
            if self.cancel_event.is_set():
                self.check_cancel()
            if none_qualified:
                return (None, f"{choice.message}; no answer to my question by the deadline")
            self.status("building", f"node {node.index}: no answer by the deadline; I take my own choice",
                        node.index, count, node.concepts)
            return None
        return decided

    # --- demonstration ------------------------------------------------------------------------
    def ask_to_teach(self, leaf: str, detection_msg, node_index: int) -> str:
        """A demonstrated object the memory lacks: ask for a description and teach it on the spot.
        What the robot says afterwards ("" if the person skipped it or did not answer)."""
        text = (f"I do not know {words(leaf)}. Tell me about it as when teaching (e.g. 'it is orange and it is "
                "used for flooring'), or say skip it and I will go by what I know of it.")

        def interpret(answer):
            if answer.skip or answer.stop:
                return Accept("")
            request = TeachConcept.Request(name=leaf, description=answer.text, use_detection=True,
                                           detection=detection_msg, camera=detection_msg.camera,
                                           update_existing=False)
            try:
                response = call_service(self.teach_client, request, 60.0)
            except ServiceCallError as error:
                return Rephrase(f"Teaching {words(leaf)} failed ({error}); tell me about it again, or say skip it.")
            if not response.success:
                return Rephrase(f"I could not learn {words(leaf)} from that ({response.message}); tell me again, "
                                "or say skip it.")
            return Accept(f"taught {leaf}: {response.message}")

        decided = self._ask("teach", text, interpret, cancelled=lambda: False, node_index=node_index,
                            answers=["skip it"])
        return "" if decided is NO_ANSWER else str(decided)
