"""What the pick-and-place skill may know about the world: camera frames, nothing else.

A `FrameSource` gives a fresh RGB-D frame of a named camera with its calibration (intrinsics and
pose). The simulated cameras are one source; a driver of real cameras is another. From frames the
skill gets its hooks: re-perception after a failed grasp (the segmenter's detection nearest the
old estimate), the check that the place is free (depth inside the target footprint) and the look
at a placed object (the detection nearest the target, in the camera that sees it most squarely).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from hiviscont.perception.occupancy import FootprintRegion, OccupancyConfig, footprint_occupancy
from hiviscont.robot.pick_place import ObjectEstimate, PerceptionUnavailable


@dataclass(frozen=True)
class CameraFrame:
    camera: str
    rgb: np.ndarray
    depth: np.ndarray
    intrinsics: object  # fx, fy, cx, cy, width, height
    pose: np.ndarray  # optical frame in the base frame


FrameSource = Callable[[str], CameraFrame]


def simulated_cameras(sim, sensors=None) -> FrameSource:
    """The simulator's cameras as sensors: a render of the scene as it is now. `sensors` (a callable
    camera -> robot.sensor_model.SimulatedCamera or None) adds a real camera's noise."""

    def frame(camera: str) -> CameraFrame:
        rgb, depth = sim.render_rgbd(camera)
        sensor = sensors(camera) if sensors is not None else None
        if sensor is not None:
            rgb, depth = sensor.measure(rgb, depth)
        return CameraFrame(camera, rgb, depth, sim.camera_intrinsics(camera), sim.camera_pose(camera))

    return frame


def estimate_from_footprint(centroid, footprint) -> ObjectEstimate:
    return ObjectEstimate((float(centroid[0]), float(centroid[1]), float(centroid[2])), float(footprint.yaw),
                          (float(footprint.length), float(footprint.width), float(footprint.height)))


def segmenter_perceiver(frames: FrameSource, segmenter, camera: str, radius: float = 0.08):
    """Re-perception: segment a fresh frame, take the detection nearest the old estimate."""

    def perceive(estimate: ObjectEstimate) -> ObjectEstimate | None:
        frame = frames(camera)
        try:
            detections = segmenter.segment(frame.rgb, frame.depth, frame.intrinsics, frame.pose)
        except ValueError as error:
            raise PerceptionUnavailable(f"segmentation of {camera} failed: {error}") from error
        best, best_distance = None, radius
        for detection in detections:
            distance = math.dist(detection.centroid_base[:2], estimate.position[:2])
            if distance < best_distance:
                best, best_distance = detection, distance
        return None if best is None else estimate_from_footprint(best.centroid_base, best.footprint)

    return perceive


def camera_looking_down_at(point, poses: dict[str, np.ndarray], intrinsics: dict, margin_px: int = 40
                           ) -> str | None:
    """The camera that has point (base frame) in its image, margin_px inside the border, and looks at
    it most nearly straight down (the least hidden by the object's own sides); None if none does."""
    best, best_cos = None, -1.0
    for camera, pose in poses.items():
        k = intrinsics[camera]
        ray = np.asarray(point, float) - pose[:3, 3]
        in_camera = pose[:3, :3].T @ ray
        if in_camera[2] <= 0:
            continue
        u = k.fx * in_camera[0] / in_camera[2] + k.cx
        v = k.fy * in_camera[1] / in_camera[2] + k.cy
        if not (margin_px <= u < k.width - margin_px and margin_px <= v < k.height - margin_px):
            continue
        down = -ray[2] / np.linalg.norm(ray)
        if down > best_cos:
            best, best_cos = camera, down
    return best


def placement_locator(frames: FrameSource, segmenter, camera_for: Callable[[tuple], "str | None"],
                      radius: float = 0.03):
    """The look at a placed object: the detection nearest the target in the camera camera_for(target)
    names. Raises PerceptionUnavailable when no camera sees the target."""

    def locate(target: ObjectEstimate) -> ObjectEstimate | None:
        camera = camera_for(target.position)
        if camera is None:
            raise PerceptionUnavailable(f"no camera sees ({target.position[0]:.3f}, {target.position[1]:.3f})")
        return segmenter_perceiver(frames, segmenter, camera, radius)(target)

    return locate


def depth_occupancy(frames: FrameSource, cameras: Sequence[str], config: OccupancyConfig | None = None):
    """Placement check: the target footprint is blocked when a camera's depth shows something in it."""

    def blocked(position, yaw: float, size, pick: ObjectEstimate | None) -> str:
        region = FootprintRegion(float(position[0]), float(position[1]), float(yaw), float(size[0]), float(size[1]))
        ignore = ()
        if pick is not None and pick.size is not None:
            ignore = (FootprintRegion(pick.position[0], pick.position[1], pick.yaw, pick.size[0], pick.size[1]),)
        bottom = float(position[2]) - float(size[2]) / 2
        for camera in cameras:
            frame = frames(camera)
            check = footprint_occupancy(frame.depth, frame.intrinsics, frame.pose, region, bottom, ignore, config)
            if check.blocked:
                return (f"{check.occupied} of {check.seen} depth points of {camera} inside the footprint stand "
                        f"up to {check.highest_m * 1000:.0f} mm above its bottom")
        return ""

    return blocked
