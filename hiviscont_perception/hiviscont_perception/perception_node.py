"""The perception node: keeps each camera's latest RGB-D view and segments it on request.

Subscribes, per camera C: /C/image_raw (rgb8), /C/depth (32FC1), /C/camera_info and /C/pose
(PoseStamped, transient local). Serves /perception/segment (hiviscont_msgs/SegmentView).
Thresholds are parameters, read at every request, so `ros2 param set` takes effect at once.
"""

from __future__ import annotations

import threading
import time
from dataclasses import dataclass, fields

import cv2
import numpy as np
import rclpy
from geometry_msgs.msg import Point, PoseStamped
from hiviscont_msgs.msg import Detection, Footprint
from hiviscont_msgs.srv import SegmentView
from rclpy.callback_groups import MutuallyExclusiveCallbackGroup, ReentrantCallbackGroup
from rclpy.executors import ExternalShutdownException, MultiThreadedExecutor
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
from sensor_msgs.msg import CameraInfo, Image, RegionOfInterest

from hiviscont.perception.segmenter import (ObjectDetection, SegmentationError, SegmenterConfig, TableSegmenter,
                                            make_segmenter)
from hiviscont.process_exit import exit_within_after_stop
from hiviscont_perception.image_conversion import (ImageFormatError, colour_from_msg, depth_from_msg,
                                                   image_msg, intrinsics_from_msg, pose_from_msg)

DEFAULT_CAMERAS = ["pick_camera", "task_camera"]
# Segmenter settings exposed as parameters (name -> SegmenterConfig field of the same name).
TUNABLE = ("min_object_height_m", "rim_height_m", "max_object_height_m", "height_cap_m",
           "colour_chroma_distance", "colour_brightness_ratio", "colour_noise_floor_m", "rim_radius_px",
           "grid_cell_m", "grid_dilation_cells", "separation_m", "min_footprint_area_m2", "min_area_px",
           "table_prior_band_m", "plane_inlier_m", "height_quantile", "noisy_height_quantile", "rect_fill_min",
           "crop_size", "crop_padding", "top_median_px", "min_border_piece_m2", "regrow_cut_px",
           "level_step_m", "level_reach_cells", "low_part_reach_px", "noisy_low_part_reach_px",
           "small_piece_join_chroma", "min_joined_split_m2", "noisy_low_part_without_depth",
           "peak_prominence_m", "min_peak_m2")


@dataclass
class CameraView:
    """The latest messages of one camera."""

    image: Image | None = None
    depth: Image | None = None
    info: CameraInfo | None = None
    pose: PoseStamped | None = None


class PerceptionNode(Node):
    def __init__(self) -> None:
        super().__init__("perception")
        defaults = SegmenterConfig()
        self.declare_parameter("cameras", DEFAULT_CAMERAS)
        self.declare_parameter("max_stamp_skew_s", 0.5)
        self.declare_parameter("best_effort_images", False)
        for name in TUNABLE:
            self.declare_parameter(name, getattr(defaults, name))
        self.declare_parameter("segmenter", "table")
        self.declare_parameter("sam_model_dir", "")
        # where touching objects meet: the shipped seam network unless seam_model_dir names another
        self.declare_parameter("seams", True)
        self.declare_parameter("seam_model_dir", "")
        # where irregular objects stand: the shipped footprint network unless footprint_model_dir names another
        self.declare_parameter("footprints", True)
        self.declare_parameter("footprint_model_dir", "")
        # which pieces of a view are one object: the shipped grouper network unless grouper_model_dir
        # names another; off, the segmenter's piece rules
        self.declare_parameter("grouper", True)
        self.declare_parameter("grouper_model_dir", "")
        self._lock = threading.Lock()
        self._views: dict[str, CameraView] = {}
        self._segmenter = self._make_segmenter(defaults)

        reliability = ReliabilityPolicy.BEST_EFFORT if self.get_parameter("best_effort_images").value \
            else ReliabilityPolicy.RELIABLE
        image_qos = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=1, reliability=reliability)
        latched_qos = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=1, reliability=ReliabilityPolicy.RELIABLE,
                                 durability=DurabilityPolicy.TRANSIENT_LOCAL)
        topics = MutuallyExclusiveCallbackGroup()
        for camera in self.get_parameter("cameras").value:
            self._views[camera] = CameraView()
            self.create_subscription(Image, f"/{camera}/image_raw", self._keeper(camera, "image"), image_qos,
                                     callback_group=topics)
            self.create_subscription(Image, f"/{camera}/depth", self._keeper(camera, "depth"), image_qos,
                                     callback_group=topics)
            self.create_subscription(CameraInfo, f"/{camera}/camera_info", self._keeper(camera, "info"),
                                     image_qos, callback_group=topics)
            self.create_subscription(PoseStamped, f"/{camera}/pose", self._keeper(camera, "pose"), latched_qos,
                                     callback_group=topics)
        self.create_service(SegmentView, "/perception/segment", self._on_segment,
                            callback_group=ReentrantCallbackGroup())
        self.get_logger().info(f"perception ready for cameras: {', '.join(self._views)}")

    def _make_segmenter(self, config: SegmenterConfig) -> TableSegmenter:
        seams, footprints, grouper = self._load_seams(), self._load_footprints(), self._load_grouper()
        kind = str(self.get_parameter("segmenter").value)
        if kind == "sam":
            try:
                return make_segmenter("sam", config, model_dir=str(self.get_parameter("sam_model_dir").value),
                                      seams=seams, footprints=footprints, grouper=grouper)
            except (OSError, ValueError, ImportError) as error:
                self.get_logger().error(f"SAM segmenter unavailable ({error}); using the table segmenter")
        elif kind != "table":
            self.get_logger().error(f"unknown segmenter {kind!r} (table or sam); using the table segmenter")
        return TableSegmenter(config, seams=seams, footprints=footprints, grouper=grouper)

    def _load_seams(self):
        from hiviscont.perception.seams import LearnedSeams, shipped_model_dir

        return self._load_model("seams", "seam_model_dir", LearnedSeams, shipped_model_dir(), "seam",
                                "touching objects of one colour may merge")

    def _load_footprints(self):
        from hiviscont.perception.footprint_net import LearnedFootprints, shipped_model_dir

        return self._load_model("footprints", "footprint_model_dir", LearnedFootprints, shipped_model_dir(),
                                "footprint", "figurines keep their visible footprints")

    def _load_grouper(self):
        from hiviscont.perception.piece_grouping import LearnedPieceGrouper, shipped_model_dir

        return self._load_model("grouper", "grouper_model_dir", LearnedPieceGrouper, shipped_model_dir(),
                                "piece grouper", "pieces are joined by the segmenter's rules")

    def _load_model(self, switch: str, directory_parameter: str, model_class, shipped, what: str, without: str):
        """The model in the directory parameter (else the shipped one) when the switch is on; None
        when off or unavailable, with the error logged."""
        if not bool(self.get_parameter(switch).value):
            return None
        directory = str(self.get_parameter(directory_parameter).value) or str(shipped)
        try:
            model = model_class.load(directory)
        except (OSError, ValueError, ImportError) as error:
            self.get_logger().error(f"{what} model unavailable ({error}); {without}")
            return None
        self.get_logger().info(f"{what} model from {directory}")
        return model

    # -- topics -----------------------------------------------------------------------------

    def _keeper(self, camera: str, slot: str):
        def keep(msg) -> None:
            with self._lock:
                setattr(self._views[camera], slot, msg)
        return keep

    # -- service ----------------------------------------------------------------------------

    def _segmenter_config(self) -> SegmenterConfig:
        values = {}
        types = {f.name: f.type for f in fields(SegmenterConfig)}
        for name in TUNABLE:
            value = self.get_parameter(name).value
            kind = types[name]
            values[name] = int(value) if kind in ("int", int) else bool(value) if kind in ("bool", bool) \
                else float(value)
        if (values["min_object_height_m"] <= 0 or values["min_area_px"] < 1 or values["crop_size"] < 4
                or values["top_median_px"] not in (0, 3, 5)
                or not all(0 < values[q] <= 1 for q in ("height_quantile", "noisy_height_quantile"))
                or values["regrow_cut_px"] < 0 or values["min_border_piece_m2"] < 0
                or values["level_step_m"] < 0 or values["level_reach_cells"] < 1
                or values["low_part_reach_px"] < 0 or values["noisy_low_part_reach_px"] < 0
                or values["small_piece_join_chroma"] < 0 or values["min_joined_split_m2"] < 0
                or values["peak_prominence_m"] < 0 or values["min_peak_m2"] < 0):
            raise SegmentationError("perception parameters out of range: min_object_height_m must be > 0, "
                                    "min_area_px >= 1, crop_size >= 4, top_median_px 0, 3 or 5, the height "
                                    "quantiles in (0, 1], regrow_cut_px, min_border_piece_m2, level_step_m, "
                                    "small_piece_join_chroma, min_joined_split_m2, peak_prominence_m, "
                                    "min_peak_m2 and the low-part reaches >= 0, level_reach_cells >= 1")
        return SegmenterConfig(**values)

    def _on_segment(self, request: SegmentView.Request, response: SegmentView.Response) -> SegmentView.Response:
        camera = request.camera.strip().strip("/")
        started = time.perf_counter()
        try:
            detections, header = self._segment(camera)
        except (SegmentationError, ImageFormatError) as error:
            response.success = False
            response.message = f"{camera or '(no camera given)'}: {error}"
            self.get_logger().warning(response.message)
            return response
        except Exception as error:  # noqa: BLE001 - a service answers, it never takes the node down
            response.success = False
            response.message = f"{camera}: segmentation failed unexpectedly: {type(error).__name__}: {error}"
            self.get_logger().error(response.message)
            return response
        response.header = header
        response.detections = [self._detection_msg(camera, d, header) for d in detections]
        response.success = True
        elapsed_ms = (time.perf_counter() - started) * 1000.0
        response.message = (f"{len(detections)} objects on the table in {camera}" if detections
                            else f"the table in {camera} is empty") + f" ({elapsed_ms:.0f} ms)"
        return response

    def _segment(self, camera: str) -> tuple[list[ObjectDetection], object]:
        with self._lock:
            if camera not in self._views:
                raise SegmentationError(f"unknown camera; known cameras: {', '.join(self._views)}")
            view = CameraView(**vars(self._views[camera]))
        missing = [f"/{camera}/{topic}" for topic, msg in
                   (("image_raw", view.image), ("depth", view.depth), ("camera_info", view.info),
                    ("pose", view.pose)) if msg is None]
        if missing:
            raise SegmentationError(f"nothing received yet on {', '.join(missing)}; is the camera "
                                    f"(sim_robot) running?")
        skew = abs(_seconds(view.image.header.stamp) - _seconds(view.depth.header.stamp))
        if skew > float(self.get_parameter("max_stamp_skew_s").value):
            raise SegmentationError(f"colour and depth images are {skew:.2f} s apart; they must show the "
                                    f"same moment (raise max_stamp_skew_s to allow it)")
        rgb = colour_from_msg(view.image)
        depth = depth_from_msg(view.depth)
        if depth.shape != rgb.shape[:2]:
            raise SegmentationError(f"depth is {depth.shape[1]}x{depth.shape[0]} but colour is "
                                    f"{rgb.shape[1]}x{rgb.shape[0]}; both must come from the same camera")
        intrinsics = intrinsics_from_msg(view.info)
        pose = pose_from_msg(view.pose.pose)
        config = self._segmenter_config()
        segmenter = self._segmenter
        if config != segmenter.config:
            segmenter = self._segmenter = TableSegmenter(config, segmenter.refiner, segmenter.seams,
                                                         segmenter.footprints, segmenter.grouper)
        return segmenter.segment(rgb, depth, intrinsics, pose), view.image.header

    @staticmethod
    def _detection_msg(camera: str, detection: ObjectDetection, header) -> Detection:
        msg = Detection()
        msg.id = f"{camera}/{detection.id}"
        msg.camera = camera
        x0, y0, x1, y1 = detection.bbox_xyxy
        msg.box = RegionOfInterest(x_offset=x0, y_offset=y0, height=y1 - y0, width=x1 - x0, do_rectify=False)
        msg.mask = image_msg(detection.mask.astype(np.uint8) * np.uint8(255), "mono8", header)
        msg.crop_object = image_msg(detection.crops.object_rgb, "rgb8", header)
        msg.crop_context = image_msg(detection.crops.context_rgb, "rgb8", header)
        x, y, z = (float(v) for v in detection.centroid_base)
        msg.centroid = Point(x=x, y=y, z=z)
        fp = detection.footprint
        msg.footprint = Footprint(length=float(fp.length), width=float(fp.width), height=float(fp.height),
                                  yaw=float(fp.yaw))
        msg.confidence = float(detection.confidence)
        return msg


def _seconds(stamp) -> float:
    return stamp.sec + stamp.nanosec * 1e-9


def main(args=None) -> None:
    # Frames are small and the machine's cores are shared: OpenCV's and torch's thread pools cost
    # more than they gain.
    cv2.setNumThreads(1)
    import torch
    torch.set_num_threads(1)
    rclpy.init(args=args)
    node = None
    try:
        node = PerceptionNode()
        executor = MultiThreadedExecutor(num_threads=3)
        executor.add_node(node)
        # rclpy can miss waking the executor on SIGTERM: the watchdog wakes it, and ends a stalled exit
        exit_within_after_stop("perception", stopped=lambda: not rclpy.ok(), wake=executor.wake)
        executor.spin()
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        if node is not None:
            node.destroy_node()
        rclpy.try_shutdown()


if __name__ == "__main__":
    main()
