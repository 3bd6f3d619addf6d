"""numpy <-> sensor_msgs/Image and CameraInfo/PoseStamped -> core types, with clear errors.

Image.data is an array.array: we assign an array.array("B") built from the bytes (measured here:
0.5 ms for 640x480, where assigning bytes costs 50 ms, and 180 ms with ROS_PYTHON_CHECK_FIELDS=1
which type-checks every element), and read it with numpy.frombuffer. Every check raises
ImageFormatError with a message a person can act on.
"""

from __future__ import annotations

import array

import numpy as np
from geometry_msgs.msg import Pose
from sensor_msgs.msg import CameraInfo, Image
from std_msgs.msg import Header

from hiviscont.perception.camera import CameraIntrinsics, pose_matrix

COLOUR_ENCODINGS = {"rgb8": 3, "bgr8": 3}
DEPTH_ENCODINGS = {"32FC1": np.dtype("<f4"), "16UC1": np.dtype("<u2")}  # 16UC1 is millimetres


class ImageFormatError(ValueError):
    """An image message that cannot be used as it is."""


def _rows(msg: Image, channels: int, itemsize: int) -> np.ndarray:
    if msg.height == 0 or msg.width == 0:
        raise ImageFormatError(f"image is empty ({msg.width}x{msg.height})")
    row_bytes = msg.width * channels * itemsize
    step = msg.step or row_bytes
    if step < row_bytes:
        raise ImageFormatError(f"image step {msg.step} is smaller than a row ({row_bytes} bytes)")
    buffer = np.frombuffer(msg.data, dtype=np.uint8) if len(msg.data) else np.zeros(0, np.uint8)
    if buffer.size < step * msg.height:
        raise ImageFormatError(f"image data has {buffer.size} bytes, {msg.width}x{msg.height} "
                               f"{msg.encoding} needs {step * msg.height}")
    rows = buffer[: step * msg.height].reshape(msg.height, step)[:, :row_bytes]
    return rows


def colour_from_msg(msg: Image) -> np.ndarray:
    """rgb8 (or bgr8) Image -> (H, W, 3) uint8 RGB."""
    if msg.encoding not in COLOUR_ENCODINGS:
        raise ImageFormatError(f"colour image encoding is {msg.encoding!r}; expected rgb8 (or bgr8)")
    rgb = _rows(msg, 3, 1).reshape(msg.height, msg.width, 3)
    if msg.encoding == "bgr8":
        rgb = rgb[..., ::-1]
    return np.ascontiguousarray(rgb)


def depth_from_msg(msg: Image) -> np.ndarray:
    """32FC1 metres (or 16UC1 millimetres) Image -> (H, W) float32 metres, 0/NaN = no depth."""
    if msg.encoding not in DEPTH_ENCODINGS:
        raise ImageFormatError(f"depth image encoding is {msg.encoding!r}; expected 32FC1 (metres) or "
                               f"16UC1 (millimetres)")
    dtype = DEPTH_ENCODINGS[msg.encoding]
    if msg.is_bigendian:
        dtype = dtype.newbyteorder(">")
    rows = _rows(msg, 1, dtype.itemsize)
    depth = np.ascontiguousarray(rows).view(dtype).reshape(msg.height, msg.width).astype(np.float32)
    if msg.encoding == "16UC1":
        depth = depth / 1000.0
    return depth


def pixel_bytes(values: np.ndarray) -> array.array:
    """The fastest value for Image.data: an array.array of unsigned bytes."""
    return array.array("B", np.ascontiguousarray(values).tobytes())


def image_msg(values: np.ndarray, encoding: str, header: Header | None = None) -> Image:
    """(H, W, C) uint8 or (H, W) array -> Image with the given encoding."""
    values = np.ascontiguousarray(values)
    msg = Image()
    if header is not None:
        msg.header = header
    msg.height, msg.width = int(values.shape[0]), int(values.shape[1])
    msg.encoding = encoding
    msg.is_bigendian = 0
    msg.step = int(values.strides[0])
    msg.data = pixel_bytes(values)
    return msg


def intrinsics_from_msg(msg: CameraInfo) -> CameraIntrinsics:
    k = list(msg.k)
    if len(k) != 9 or k[0] <= 0 or k[4] <= 0:
        raise ImageFormatError("camera_info has no valid camera matrix k (fx, fy must be positive)")
    return CameraIntrinsics(fx=float(k[0]), fy=float(k[4]), cx=float(k[2]), cy=float(k[5]),
                            width=int(msg.width), height=int(msg.height))


def pose_from_msg(pose: Pose) -> np.ndarray:
    q = pose.orientation
    if q.w == 0 and q.x == 0 and q.y == 0 and q.z == 0:
        raise ImageFormatError("camera pose has a zero quaternion")
    return pose_matrix((pose.position.x, pose.position.y, pose.position.z), (q.w, q.x, q.y, q.z))
