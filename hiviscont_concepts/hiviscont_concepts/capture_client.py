"""`hiviscont capture`: labelled crops of the object in view, from the running graph.

A person shows objects one by one: each capture asks /perception/segment for the camera's view,
keeps the one object in it (none or several: it waits and says so) and stores its crops under the
given name with hiviscont.concepts.captured. Several shots of one object are taken `interval_s`
apart, each from a newer camera frame than the last, so the person can turn the object between them.
"""

from __future__ import annotations

import argparse
import sys
import time
from dataclasses import dataclass
from pathlib import Path

from hiviscont.concepts.captured import CaptureError, save_view
from hiviscont.concepts.names import TeachingRefused, concept_name
from hiviscont_perception.image_conversion import colour_from_msg
from hiviscont_tasks.service_calls import ServiceCallError, call_service

SEGMENT_TIMEOUT_S = 10.0


@dataclass(frozen=True)
class CaptureRequest:
    name: str
    out_dir: Path
    count: int = 1
    camera: str = "pick_camera"
    interval_s: float = 2.0
    settle_s: float = 0.3  # let the camera publish a frame of what was just put in view
    timeout_s: float = 30.0  # per shot: how long to wait for exactly one object in view


class CaptureClient:
    """rclpy client of /perception/segment with its own context and executor thread."""

    def __init__(self, node_name: str = "capture") -> None:
        import threading

        import rclpy
        from rclpy.context import Context
        from rclpy.executors import SingleThreadedExecutor

        from hiviscont_msgs.srv import SegmentView

        self._SegmentView = SegmentView
        self._context = Context()
        rclpy.init(context=self._context)
        self.node = rclpy.create_node(node_name, context=self._context)
        self._segment = self.node.create_client(SegmentView, "/perception/segment")
        self._executor = SingleThreadedExecutor(context=self._context)
        self._executor.add_node(self.node)
        self._thread = threading.Thread(target=self._executor.spin, daemon=True)
        self._thread.start()

    def segment(self, camera: str):
        return call_service(self._segment, self._SegmentView.Request(camera=camera), SEGMENT_TIMEOUT_S)

    def close(self) -> None:
        import rclpy

        self._executor.shutdown(timeout_sec=2.0)
        self._thread.join(timeout=5.0)  # a spinning thread at interpreter exit aborts the process
        self.node.destroy_node()
        rclpy.try_shutdown(context=self._context)


def _stamp(response) -> float:
    return response.header.stamp.sec + response.header.stamp.nanosec * 1e-9


def capture(client: CaptureClient, request: CaptureRequest, say=print) -> list[Path]:
    """Store `request.count` views of the one object in view; returns the object crops' paths.
    Raises CaptureError when no single object was in view within a shot's timeout."""
    saved: list[Path] = []
    last_stamp = None
    time.sleep(request.settle_s)
    for shot in range(1, request.count + 1):
        if shot > 1:
            say(f"capture: turn or move the {request.name} for view {shot} of {request.count} "
                f"({request.interval_s:.1f} s)")
            time.sleep(request.interval_s)
        deadline = time.monotonic() + request.timeout_s
        complaint = ""
        while True:
            response = client.segment(request.camera)
            fresh = response.success and (last_stamp is None or _stamp(response) > last_stamp)
            if fresh and len(response.detections) == 1:
                break
            if not response.success:  # e.g. colour and depth frames apart: the next pair may match
                now_complaint = f"perception could not segment {request.camera}: {response.message}"
            elif not fresh:
                now_complaint = "waiting for a newer camera frame"
            else:
                now_complaint = (f"{len(response.detections)} objects in view of {request.camera}; show only "
                                 f"the {request.name}")
            if now_complaint != complaint:
                say(f"capture: {now_complaint}")
                complaint = now_complaint
            if time.monotonic() >= deadline:
                raise CaptureError(f"no single object in view of {request.camera} within "
                                   f"{request.timeout_s:.0f} s ({now_complaint})")
            time.sleep(0.2)
        last_stamp = _stamp(response)
        detection = response.detections[0]
        f, c = detection.footprint, detection.centroid
        info = {"camera": request.camera, "stamp": last_stamp, "detection": detection.id,
                "centroid_m": [c.x, c.y, c.z], "footprint_m": [f.length, f.width, f.height, f.yaw],
                "confidence": float(detection.confidence)}
        view = save_view(request.out_dir, request.name, colour_from_msg(detection.crop_object),
                         colour_from_msg(detection.crop_context), info)
        say(f"capture: {view.name} view {shot} of {request.count} -> {view.object_path}")
        saved.append(view.object_path)
    return saved


def run_capture(args: argparse.Namespace) -> int:
    """The `hiviscont capture` command (arguments from hiviscont.concepts.commands)."""
    try:
        name = concept_name(args.name)
    except TeachingRefused as error:
        print(f"capture: {error}", file=sys.stderr)
        return 2
    if args.count < 1 or args.interval < 0 or args.timeout <= 0:
        print("capture: --count must be at least 1, --interval at least 0 and --timeout above 0", file=sys.stderr)
        return 2
    request = CaptureRequest(name, Path(args.out), args.count, args.camera, args.interval, timeout_s=args.timeout)
    client = CaptureClient()
    try:
        capture(client, request, say=lambda line: print(line, flush=True))
    except (CaptureError, TeachingRefused, ServiceCallError) as error:
        print(f"capture: {error}", file=sys.stderr)
        return 1
    finally:
        client.close()
    return 0
