"""The running perception node: RGB-D views published from the test (exact synthetic scenes and the
robot's Simulation renders), /perception/segment answers compared with the ground truth, and every
bad input answered with a clear message while the node stays up."""

from __future__ import annotations

import numpy as np
import pytest
from perception_synthetic import Box, intrinsics, pick_camera_pose, random_boxes, render, task_camera_pose
from ros_helpers import wait_until

pytestmark = pytest.mark.ros

CAMERAS = ("pick_camera", "task_camera")


class CameraPublisher:
    """Publishes one camera's image_raw, depth, camera_info and pose like sim_robot does."""

    def __init__(self, node, camera: str):
        from geometry_msgs.msg import PoseStamped
        from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
        from sensor_msgs.msg import CameraInfo, Image

        qos = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE)
        latched = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                             durability=DurabilityPolicy.TRANSIENT_LOCAL)
        self.node, self.camera = node, camera
        self.image = node.create_publisher(Image, f"/{camera}/image_raw", qos)
        self.depth = node.create_publisher(Image, f"/{camera}/depth", qos)
        self.info = node.create_publisher(CameraInfo, f"/{camera}/camera_info", qos)
        self.pose = node.create_publisher(PoseStamped, f"/{camera}/pose", latched)

    def wait_matched(self) -> None:
        wait_until(lambda: all(p.get_subscription_count() > 0 for p in (self.image, self.depth, self.info, self.pose)),
                   30.0, what=f"perception subscribed to /{self.camera}/*")

    def publish(self, rgb, depth, cam, pose, rgb_encoding="rgb8", depth_encoding="32FC1") -> None:
        from geometry_msgs.msg import PoseStamped
        from sensor_msgs.msg import CameraInfo, Image

        from hiviscont_perception.image_conversion import pixel_bytes

        from hiviscont.perception.camera import matrix_to_quaternion_wxyz

        stamp = self.node.get_clock().now().to_msg()
        rgb = np.ascontiguousarray(rgb)
        depth = np.ascontiguousarray(depth)
        image = Image(height=rgb.shape[0], width=rgb.shape[1], encoding=rgb_encoding,
                      step=int(rgb.strides[0]), data=pixel_bytes(rgb))
        depth_msg = Image(height=depth.shape[0], width=depth.shape[1], encoding=depth_encoding,
                          step=int(depth.strides[0]), data=pixel_bytes(depth))
        image.header.stamp = depth_msg.header.stamp = stamp
        image.header.frame_id = depth_msg.header.frame_id = f"{self.camera}_optical"
        info = CameraInfo(width=cam.width, height=cam.height,
                          k=[cam.fx, 0.0, cam.cx, 0.0, cam.fy, cam.cy, 0.0, 0.0, 1.0])
        info.header = image.header
        pose_msg = PoseStamped()
        pose_msg.header.frame_id = "base"
        pose_msg.header.stamp = stamp
        w, x, y, z = matrix_to_quaternion_wxyz(pose[:3, :3])
        pose_msg.pose.position.x, pose_msg.pose.position.y, pose_msg.pose.position.z = (float(v) for v in pose[:3, 3])
        pose_msg.pose.orientation.w, pose_msg.pose.orientation.x = float(w), float(x)
        pose_msg.pose.orientation.y, pose_msg.pose.orientation.z = float(y), float(z)
        self.pose.publish(pose_msg)
        self.info.publish(info)
        self.depth.publish(depth_msg)
        self.image.publish(image)
        return stamp


@pytest.fixture
def perception(ros_context, ros_executor, start_node):
    from hiviscont_msgs.srv import SegmentView
    from rcl_interfaces.srv import SetParameters
    from rclpy.node import Node
    from rclpy.parameter import Parameter

    process = start_node("hiviscont_perception", "perception")
    node = Node("perception_probe", context=ros_context)
    ros_executor.add_node(node)
    client = node.create_client(SegmentView, "/perception/segment")
    assert client.wait_for_service(timeout_sec=60.0), f"/perception/segment missing\n{process.output()}"
    publishers = {camera: CameraPublisher(node, camera) for camera in CAMERAS}

    def call(camera: str):
        future = client.call_async(SegmentView.Request(camera=camera))
        wait_until(future.done, 30.0, what=f"/perception/segment\n{process.output()}")
        return future.result()

    def call_until(camera: str, predicate, what: str):
        """Publishing is asynchronous: ask until the answer reflects what was just published."""
        answers = []

        def ok():
            answers.append(call(camera))
            return predicate(answers[-1])
        try:
            wait_until(ok, 20.0, period=0.2, what=what)
        except AssertionError as error:
            last = answers[-1] if answers else None
            raise AssertionError(f"{error}; last answer: success={getattr(last, 'success', None)} "
                                 f"{getattr(last, 'message', None)!r}") from None
        return answers[-1]

    parameters = node.create_client(SetParameters, "/perception/set_parameters")

    def set_parameter(name: str, value: float) -> None:
        assert parameters.wait_for_service(timeout_sec=30.0)
        request = SetParameters.Request(parameters=[Parameter(name, value=value).to_parameter_msg()])
        future = parameters.call_async(request)
        wait_until(future.done, 30.0, what=f"set {name}")
        assert all(r.successful for r in future.result().results), future.result()

    call.set_parameter = set_parameter
    yield process, publishers, call, call_until
    assert process.alive(), process.output()


def _image_array(msg, channels: int) -> np.ndarray:
    return np.frombuffer(msg.data, dtype=np.uint8).reshape(msg.height, msg.width, channels)


def test_segment_synthetic_views_on_both_cameras(perception):
    process, publishers, call, call_until = perception
    cam = intrinsics()
    scenes = {"pick_camera": (pick_camera_pose(), ((0.48, -0.24), (0.28, 0.30))),
              "task_camera": (task_camera_pose(), ((0.45, 0.22), (0.30, 0.30)))}
    for seed, (camera, (pose, area)) in enumerate(scenes.items()):
        boxes = random_boxes(np.random.default_rng(seed + 11), 7, *area)
        rgb, depth, ids = render(boxes, pose, cam)
        publishers[camera].wait_matched()
        stamp = publishers[camera].publish(rgb, depth, cam, pose)
        answer = call_until(camera, lambda a: a.success and a.header.stamp == stamp, f"the view of {camera}")
        assert len(answer.detections) == len(boxes), answer.message
        assert f"{len(boxes)} objects" in answer.message
        assert answer.header.frame_id == f"{camera}_optical"
        for k, det in enumerate(answer.detections):
            assert det.id == f"{camera}/{k}" and det.camera == camera
            centroid = np.array([det.centroid.x, det.centroid.y, det.centroid.z])
            errors = [np.linalg.norm(centroid - b.centroid) for b in boxes]
            index = int(np.argmin(errors))
            assert errors[index] < 0.001
            box = boxes[index]
            assert det.footprint.height == pytest.approx(box.size_xyz[2], abs=0.001)
            assert det.footprint.length == pytest.approx(max(box.size_xyz[:2]), abs=0.002)
            assert det.mask.encoding == "mono8" and (det.mask.width, det.mask.height) == (cam.width, cam.height)
            mask = np.frombuffer(det.mask.data, dtype=np.uint8).reshape(cam.height, cam.width) == 255
            truth = ids == index
            assert (mask & truth).sum() / (mask | truth).sum() > 0.98
            ys, xs = np.nonzero(mask)
            assert (det.box.x_offset, det.box.y_offset) == (xs.min(), ys.min())
            assert (det.box.width, det.box.height) == (xs.max() + 1 - xs.min(), ys.max() + 1 - ys.min())
            for crop in (det.crop_object, det.crop_context):
                assert crop.encoding == "rgb8" and crop.width == crop.height == 64
            context = _image_array(det.crop_context, 3)
            obj = _image_array(det.crop_object, 3)
            assert obj.sum() < context.sum() and obj.any()
            assert 0.0 < det.confidence <= 1.0

    # An empty table is a successful answer with no detections.
    pose, _ = scenes["task_camera"]
    rgb, depth, _ = render([], pose, cam)
    publishers["task_camera"].publish(rgb, depth, cam, pose)
    empty = call_until("task_camera", lambda a: a.success and not a.detections, "an empty table")
    assert "empty" in empty.message


def test_bad_inputs_are_answered_not_crashed_on(perception):
    process, publishers, call, call_until = perception
    unknown = call("kitchen_camera")
    assert not unknown.success and "unknown camera" in unknown.message and "pick_camera" in unknown.message
    nothing = call("pick_camera")
    assert not nothing.success and "nothing received yet" in nothing.message and "image_raw" in nothing.message

    cam = intrinsics()
    pose = pick_camera_pose()
    rgb, depth, _ = render([Box((0.48, -0.24), (0.06, 0.03, 0.03), 0.3, (200, 40, 40))], pose, cam)
    pub = publishers["pick_camera"]
    pub.wait_matched()
    cases = [
        (dict(rgb=rgb[..., 0].copy(), rgb_encoding="mono8"), "encoding is 'mono8'"),
        (dict(depth=(depth * 1000).astype(np.float32), depth_encoding="rgb8"), "depth image encoding"),
        (dict(depth=depth[:, :320].copy()), "same camera"),
        (dict(rgb=rgb[:240].copy(), depth=depth[:240].copy()), "camera info"),
        (dict(depth=np.full_like(depth, np.inf)), "no table"),
    ]
    for changes, words in cases:
        args = dict(rgb=rgb, depth=depth, cam=cam, pose=pose)
        args.update(changes)
        pub.publish(**args)
        answer = call_until("pick_camera", lambda a: (not a.success) and words in a.message, words)
        assert not answer.detections
        assert process.alive(), process.output()
    # Recovers as soon as a good view arrives; a bgr8 camera and 16UC1 millimetre depth are fine.
    pub.publish(rgb[..., ::-1].copy(), np.round(depth * 1000).astype(np.uint16), cam, pose,
                rgb_encoding="bgr8", depth_encoding="16UC1")
    good = call_until("pick_camera", lambda a: a.success and len(a.detections) == 1, "one detection")
    assert good.detections[0].footprint.length == pytest.approx(0.06, abs=0.003)

    # Thresholds are parameters, read at every request.
    call.set_parameter("max_object_height_m", 0.02)
    short = call("pick_camera")
    assert short.success and not short.detections, short.message
    call.set_parameter("min_object_height_m", -1.0)
    refused = call("pick_camera")
    assert not refused.success and "out of range" in refused.message
    call.set_parameter("min_object_height_m", 0.004)
    call.set_parameter("noisy_height_quantile", 1.5)
    refused = call("pick_camera")
    assert not refused.success and "quantiles" in refused.message
    call.set_parameter("noisy_height_quantile", 0.9)
    call.set_parameter("level_reach_cells", 0)
    refused = call("pick_camera")
    assert not refused.success and "level_reach_cells" in refused.message


def test_segment_simulated_scenes_against_ground_truth(perception):
    """Seeded scenes rendered by the robot's Simulation, published to the node, scored against its
    instance masks and object positions."""
    from hiviscont.domains import blocks
    from hiviscont.perception.evaluation import sample_layout, score_frame, yaw_error_deg
    from hiviscont.robot.simulation import Simulation, SpawnRequest, object_size

    process, publishers, call, call_until = perception
    sim = Simulation()
    types = list(blocks.house_leaves())
    sizes = {t: object_size(t) for t in types}
    areas = {"pick_camera": ((0.48, -0.24), (0.28, 0.30)), "task_camera": ((0.45, 0.22), (0.30, 0.30))}
    from hiviscont.workcell import Area
    try:
        for seed in (3, 4):
            rng = np.random.default_rng(seed)
            sim.reset()
            requests = []
            for camera, (centre, size) in areas.items():
                chosen = [types[i] for i in rng.integers(0, len(types), size=6)]
                requests += [SpawnRequest("", p.object_type, (p.x, p.y, 0.0), p.yaw)
                             for p in sample_layout(rng, chosen, sizes, Area(centre, size))]
            sim.spawn(requests)
            truth = {p.name: p for p in sim.ground_truth()}
            for camera in CAMERAS:
                rgb, depth = sim.render_rgbd(camera)
                masks = sim.render_instance_masks(camera)
                publishers[camera].wait_matched()
                stamp = publishers[camera].publish(rgb, depth, sim.camera_intrinsics(camera),
                                                   sim.camera_pose(camera))
                answer = call_until(camera, lambda a: a.success and a.header.stamp == stamp,
                                    f"the view of {camera} published for seed {seed}")
                assert float(answer.message.split("(")[-1].split(" ms")[0]) < 1000.0, answer.message
                det_masks = [np.frombuffer(d.mask.data, np.uint8).reshape(rgb.shape[:2]) == 255
                             for d in answer.detections]
                score = score_frame(det_masks, masks)
                assert score.true_positives == score.ground_truth == score.detections
                for match in score.matches:
                    det, pose = answer.detections[match.detection], truth[match.name]
                    assert match.iou > 0.9
                    centroid = np.array([det.centroid.x, det.centroid.y, det.centroid.z])
                    assert np.linalg.norm(centroid - np.asarray(pose.position)) < 0.002
                    length, width, _ = sim.object_size(match.name)
                    if length > 1.25 * width:
                        assert yaw_error_deg(det.footprint.yaw, pose.yaw) < 2.0
    finally:
        sim.close()
