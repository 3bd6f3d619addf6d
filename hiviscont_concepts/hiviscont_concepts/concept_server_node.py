"""concept_server: one FALCON or Hi-Viscont concept memory behind /concepts/* services.

Parameters: model (hiviscont | falcon | hull), memory_path (a memory directory; empty: the study memory of
the house domain, trained with the `fast` configuration and cached), segment_timeout_s.
Services: /concepts/teach, /concepts/classify, /concepts/query, /concepts/list, /concepts/forget,
/concepts/history, /concepts/revert (every teach and forget writes a new memory version; revert goes
back to a stored one byte for byte). Teaching from the
object in view calls /perception/segment asynchronously (MultiThreadedExecutor + reentrant group).
Every request gets success + a message; bad input never changes the memory.
"""

from __future__ import annotations

import json
import threading
import time

import numpy as np
import rclpy
from rclpy.callback_groups import ReentrantCallbackGroup
from rclpy.executors import ExternalShutdownException, MultiThreadedExecutor
from rclpy.node import Node
from rclpy.time import Time

from hiviscont_msgs.msg import ConceptInfo, ConceptScores, MemoryVersion
from hiviscont_msgs.srv import (ClassifyDetections, ConceptHistory, ForgetConcept, ListConcepts, QueryConcepts,
                                RevertMemory, SegmentView, TeachConcept)

from hiviscont.concepts.learners import DEPLOYED_MODEL, MODEL_NAMES
from hiviscont.concepts.names import plausible_footprint
from hiviscont.concepts.program import Program
from hiviscont.concepts.service import (ConceptService, QueryError, TeachError, crops_to_six_channel,
                                        select_single_object)
from hiviscont.process_exit import exit_within_after_stop

DEFAULT_CAMERA = "pick_camera"


def image_to_array(msg) -> np.ndarray:
    """sensor_msgs/Image rgb8 -> (H, W, 3) uint8; other encodings are refused."""
    if msg.encoding != "rgb8":
        raise TeachError(f"crop images must be rgb8, got encoding {msg.encoding!r}")
    if msg.height == 0 or msg.width == 0:
        raise TeachError("the detection carries an empty crop image")
    data = np.frombuffer(bytes(msg.data), dtype=np.uint8)
    if msg.step < msg.width * 3 or data.size < msg.step * msg.height:
        raise TeachError(f"crop image data ({data.size} bytes) does not match {msg.width}x{msg.height} rgb8")
    rows = data[: msg.step * msg.height].reshape(msg.height, msg.step)[:, : msg.width * 3]
    return rows.reshape(msg.height, msg.width, 3).copy()


def detection_crops(detection) -> np.ndarray:
    return crops_to_six_channel(image_to_array(detection.crop_object), image_to_array(detection.crop_context))


class SegmentFailed(RuntimeError):
    pass


class ConceptServerNode(Node):
    def __init__(self) -> None:
        super().__init__("concept_server")
        self.declare_parameter("model", DEPLOYED_MODEL)
        self.declare_parameter("memory_path", "")
        self.declare_parameter("segment_timeout_s", 10.0)
        model = self.get_parameter("model").value
        memory_path = self.get_parameter("memory_path").value
        if model not in MODEL_NAMES:
            raise ValueError(f"parameter model must be one of {', '.join(MODEL_NAMES)}, got {model!r}")
        if not memory_path:
            from hiviscont.concepts.memories import train_study_memories
            self.get_logger().info("no memory_path: using the cached house study memory (training it if needed)")
            memory_path = str(train_study_memories("house", (model,), "fast", progress=False)[model])
        self.service = ConceptService(memory_path, model)
        self.get_logger().info(f"{model} memory {memory_path}: {len(self.service.memory.records)} concepts, "
                               f"version {self.service.memory.version}")
        group = ReentrantCallbackGroup()
        self.segment_client = self.create_client(SegmentView, "/perception/segment", callback_group=group)
        self.create_service(TeachConcept, "/concepts/teach", self.on_teach, callback_group=group)
        self.create_service(ClassifyDetections, "/concepts/classify", self.on_classify, callback_group=group)
        self.create_service(QueryConcepts, "/concepts/query", self.on_query, callback_group=group)
        self.create_service(ListConcepts, "/concepts/list", self.on_list, callback_group=group)
        self.create_service(ForgetConcept, "/concepts/forget", self.on_forget, callback_group=group)
        self.create_service(ConceptHistory, "/concepts/history", self.on_history, callback_group=group)
        self.create_service(RevertMemory, "/concepts/revert", self.on_revert, callback_group=group)

    # ------------------------------------------------------------------ helpers
    def segment(self, camera: str) -> list:
        """Detections of a view taken after this call began: a frame from before it can show
        objects that were removed (the pick camera also sees the task area)."""
        timeout = float(self.get_parameter("segment_timeout_s").value)
        if not self.segment_client.wait_for_service(timeout_sec=min(timeout, 2.0)):
            raise SegmentFailed("/perception/segment is not available: start the perception node, "
                                "or pass the detection to teach from")
        fresh_after = self.get_clock().now()
        deadline = time.monotonic() + timeout
        while True:
            future = self.segment_client.call_async(SegmentView.Request(camera=camera or DEFAULT_CAMERA))
            done = threading.Event()
            future.add_done_callback(lambda _: done.set())
            if not done.wait(max(0.0, deadline - time.monotonic())):
                self.segment_client.remove_pending_request(future)
                raise SegmentFailed(f"/perception/segment did not answer within {timeout:.0f} s")
            result = future.result()
            if result is None or not result.success:
                raise SegmentFailed(f"segmentation failed: {result.message if result else future.exception()}")
            if Time.from_msg(result.header.stamp) >= fresh_after:
                return list(result.detections)
            if time.monotonic() >= deadline:
                raise SegmentFailed(f"no view of {camera or DEFAULT_CAMERA} newer than the request within "
                                    f"{timeout:.0f} s (is the camera publishing?)")
            time.sleep(0.05)

    # ------------------------------------------------------------------ services
    def _memory_change(self, action: str, response, change) -> None:
        """Run change(response) (a teach, forget or revert); any failure becomes the response's message,
        and memory_version is always the version now held."""
        try:
            change(response)
            response.success = True
        except (TeachError, SegmentFailed) as error:
            response.success, response.message = False, str(error)
        except Exception as error:  # never crash the server on a request
            self.get_logger().error(f"{action} failed: {error!r}")
            response.success, response.message = False, f"{action} failed: {error}"
        if not response.success or not response.memory_version:
            response.memory_version = int(self.service.memory.version)

    def on_teach(self, request, response):
        def teach(response):
            if request.use_detection:
                detection = request.detection
                footprint = detection.footprint
                plausible_footprint(footprint.length, footprint.width, footprint.height)
            else:
                detection = select_single_object(self.segment(request.camera))
            result = self.service.teach(request.name, request.description, detection_crops(detection),
                                        update_existing=bool(request.update_existing))
            response.message = result.message
            response.relation_types = [r for r, _ in result.relations]
            response.related_concepts = [c for _, c in result.relations]
            response.memory_version = int(result.version)

        self._memory_change("teaching", response, teach)
        return response

    def on_forget(self, request, response):
        def forget(response):
            version, restored, response.message = self.service.forget(request.name)
            response.memory_version, response.restored_concepts = int(version), list(restored)

        self._memory_change("forgetting", response, forget)
        return response

    def on_revert(self, request, response):
        def revert(response):
            response.message = self.service.revert(int(request.version))
            response.memory_version = int(self.service.memory.version)

        self._memory_change("revert", response, revert)
        return response

    def on_history(self, request, response):
        try:
            response.versions = [MemoryVersion(version=int(e["version"]), change=e["change"], saved_at=e["saved_at"],
                                               concept_count=int(e["concept_count"]), current=bool(e["current"]))
                                 for e in self.service.history()]
            response.current_version = int(self.service.memory.version)
            response.success, response.message = True, f"{len(response.versions)} stored version(s)"
        except Exception as error:  # noqa: BLE001
            response.success, response.message = False, f"history unavailable: {error}"
        return response

    def on_classify(self, request, response):
        try:
            crops = np.stack([detection_crops(d) for d in request.detections]) if request.detections else np.zeros((0, 6, 8, 8), np.float32)
            names, probs = self.service.classify(crops, list(request.concepts) or None)
            response.scores = [ConceptScores(detection_id=d.id, concepts=names,
                                             probabilities=[float(p) for p in probs[i]])
                               for i, d in enumerate(request.detections)]
            response.success = True
            response.message = f"{len(request.detections)} detection(s) x {len(names)} concept(s)"
        except (TeachError, QueryError) as error:
            response.success, response.message = False, str(error)
        except Exception as error:
            self.get_logger().error(f"classify failed: {error!r}")
            response.success, response.message = False, f"classification failed: {error}"
        return response

    def on_query(self, request, response):
        try:
            detections = list(request.detections) or self.segment(request.camera)
            crops = np.stack([detection_crops(d) for d in detections]) if detections else np.zeros((0, 6, 8, 8), np.float32)
            program = Program.from_json(json.loads(request.program)) if request.program else None
            if program is None and not request.question.strip():
                raise QueryError("ask a question (e.g. 'Is there a green curve block?') or give a program")
            answer, confidence, used = self.service.query(crops, request.question, program)
            response.success = True
            response.answer = answer
            response.program = json.dumps(used.to_json())
            response.message = f"answer {answer!r} (confidence {confidence:.2f}) over {len(detections)} object(s)"
        except (TeachError, QueryError, SegmentFailed, ValueError) as error:
            response.success, response.message = False, str(error)
        except Exception as error:
            self.get_logger().error(f"query failed: {error!r}")
            response.success, response.message = False, f"query failed: {error}"
        return response

    def on_list(self, request, response):
        response.success = True
        response.model = self.service.model
        response.memory_version = int(self.service.memory.version)
        response.concepts = [ConceptInfo(name=r.name, kind=r.kind, concept_type=r.concept_type,
                                         relation_types=[a for a, _ in r.relations],
                                         related_concepts=[b for _, b in r.relations],
                                         taught_in_session=bool(r.taught_in_session))
                             for r in self.service.list_concepts()]
        response.message = f"{len(response.concepts)} concepts ({self.service.model})"
        return response


def main(args=None) -> None:
    rclpy.init(args=args)
    node = None
    try:
        node = ConceptServerNode()
        executor = MultiThreadedExecutor(num_threads=4)
        executor.add_node(node)
        # rclpy can miss waking the executor on SIGTERM: the watchdog wakes it, and ends a stalled exit
        exit_within_after_stop("concept_server", stopped=lambda: not rclpy.ok(), wake=executor.wake)
        executor.spin()
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        if node is not None:
            node.destroy_node()
        rclpy.try_shutdown()


if __name__ == "__main__":
    main()
