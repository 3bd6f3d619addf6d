"""YAML <-> message conversion of the project's `ros2` command (hiviscont_ros2.convert), against
every field kind of sensor_msgs/Image, CameraInfo, JointState and our own interfaces."""

from __future__ import annotations

import array
import base64

import numpy as np
import pytest
import yaml

pytestmark = pytest.mark.ros


@pytest.fixture(scope="module")
def conv():
    from hiviscont_ros2 import convert

    return convert


def msg_class(type_name: str):
    from hiviscont_ros2.interfaces import get_message_class

    return get_message_class(type_name)


def fill(type_name: str, text: str, **kwargs):
    from hiviscont_ros2.convert import message_from_yaml

    return message_from_yaml(msg_class(type_name), text, **kwargs)


def fill_error(type_name: str, text: str) -> str:
    from hiviscont_ros2.convert import MessageValueError

    with pytest.raises(MessageValueError) as info:
        fill(type_name, text)
    return str(info.value)


# --- sensor_msgs/Image: nested Header/Time, uint32, string, uint8, uint8[] ------------------------

def test_image_every_field_kind():
    img = fill("sensor_msgs/msg/Image",
               "{header: {stamp: {sec: -3, nanosec: 7}, frame_id: cam}, height: 2, width: 3, "
               "encoding: rgb8, is_bigendian: 1, step: 9, data: [0, 1, 255]}")
    assert img.header.stamp.sec == -3 and img.header.stamp.nanosec == 7
    assert img.header.frame_id == "cam"
    assert (img.height, img.width, img.step, img.is_bigendian) == (2, 3, 9, 1)
    assert img.encoding == "rgb8"
    assert isinstance(img.data, array.array) and img.data.typecode == "B"
    assert list(img.data) == [0, 1, 255]


def test_image_data_accepts_bytes_base64_and_int_list():
    raw = bytes(range(256))
    encoded = base64.b64encode(raw).decode()
    from_b64 = fill("sensor_msgs/Image", f"{{data: {encoded}}}")
    from_binary = fill("sensor_msgs/Image", f"{{data: !!binary {encoded}}}")
    from_list = fill("sensor_msgs/Image", f"{{data: {list(raw)}}}")
    assert bytes(from_b64.data) == bytes(from_binary.data) == bytes(from_list.data) == raw


def test_image_data_errors():
    assert "data[1]" in fill_error("sensor_msgs/Image", "{data: [1, 256]}")
    assert "out of range for uint8" in fill_error("sensor_msgs/Image", "{data: [1, 256]}")
    assert "not valid base64" in fill_error("sensor_msgs/Image", "{data: 'not base64!'}")
    assert "expected a list" in fill_error("sensor_msgs/Image", "{data: 5}")
    assert "data[0]: expected an integer" in fill_error("sensor_msgs/Image", "{data: [a]}")


def test_unsigned_and_signed_integer_ranges():
    assert "out of range for uint32" in fill_error("sensor_msgs/Image", "{height: -1}")
    assert "out of range for uint32" in fill_error("sensor_msgs/Image", "{height: 4294967296}")
    assert "header.stamp.sec" in fill_error("sensor_msgs/Image", "{header: {stamp: {sec: 2147483648}}}")
    assert fill("sensor_msgs/Image", "{height: 4294967295}").height == 4294967295


def test_integer_coercion_rules():
    assert fill("sensor_msgs/Image", "{height: '12'}").height == 12          # numeric text
    assert fill("sensor_msgs/Image", "{height: 12.0}").height == 12          # integral float
    assert "expected an integer (uint32), got float 12.5" in fill_error("sensor_msgs/Image", "{height: 12.5}")
    assert "got bool True" in fill_error("sensor_msgs/Image", "{height: true}")
    assert "got str 'tall'" in fill_error("sensor_msgs/Image", "{height: tall}")


def test_string_rules():
    assert fill("sensor_msgs/Image", "{encoding: 16}").encoding == "16"    # as ros2cli's str()
    assert fill("sensor_msgs/Image", "{encoding: ''}").encoding == ""
    message = fill_error("sensor_msgs/Image", "{encoding: yes}")
    assert "expected a string, got bool True" in message and "quote" in message
    assert "expected a string" in fill_error("sensor_msgs/Image", "{encoding: [a]}")
    assert "expected a string" in fill_error("sensor_msgs/Image", "{encoding: {a: 1}}")


# --- sensor_msgs/CameraInfo: float64[] sequence, float64[9]/[12] fixed arrays, nested bool -------

def test_camera_info_arrays_and_coercion():
    info = fill("sensor_msgs/msg/CameraInfo",
                "{distortion_model: plumb_bob, d: [0, 0.5, -1, 2e-3, '1e-3'], "
                "k: [500, 0, 320, 0, 500, 240, 0, 0, 1], p: [1,0,0,0, 0,1,0,0, 0,0,1,0], "
                "binning_x: 2, roi: {x_offset: 4, do_rectify: true}}")
    assert isinstance(info.d, array.array) and info.d.typecode == "d"
    assert list(info.d) == [0.0, 0.5, -1.0, 0.002, 0.001]
    assert isinstance(info.k, np.ndarray) and info.k.dtype == np.float64 and info.k.shape == (9,)
    assert info.k[0] == 500.0 and info.k[8] == 1.0
    assert info.p.shape == (12,) and info.p[10] == 1.0
    assert np.all(info.r == 0.0)  # untouched fields keep their defaults
    assert info.roi.x_offset == 4 and info.roi.do_rectify is True
    assert info.binning_x == 2


def test_fixed_array_length_is_enforced():
    assert "exactly 9 items for float64[9], got 3" in fill_error("sensor_msgs/CameraInfo", "{k: [1, 2, 3]}")
    assert "k[1]: expected a number (float64)" in fill_error("sensor_msgs/CameraInfo",
                                                              "{k: [1, x, 0, 0, 0, 0, 0, 0, 0]}")


def test_bool_rules():
    assert fill("sensor_msgs/CameraInfo", "{roi: {do_rectify: 1}}").roi.do_rectify is True
    assert fill("sensor_msgs/CameraInfo", "{roi: {do_rectify: no}}").roi.do_rectify is False
    assert "roi.do_rectify: expected a bool" in fill_error("sensor_msgs/CameraInfo", "{roi: {do_rectify: 2}}")
    assert "expected a bool" in fill_error("sensor_msgs/CameraInfo", "{roi: {do_rectify: maybe}}")


def test_float_rules():
    info = fill("sensor_msgs/CameraInfo", "{d: [.inf, -.inf]}")
    assert list(info.d) == [float("inf"), float("-inf")]
    assert "got bool" in fill_error("sensor_msgs/CameraInfo", "{d: [true]}")
    assert "expected a number" in fill_error("sensor_msgs/CameraInfo", "{d: [[1]]}")


# --- sensor_msgs/JointState: string[] and float64[] sequences -----------------------------------

def test_joint_state_sequences():
    state = fill("sensor_msgs/msg/JointState",
                 "{header: {frame_id: base}, name: [joint1, joint2], position: [0.1, 2], velocity: [], "
                 "effort: [1, 2]}")
    assert state.name == ["joint1", "joint2"]
    assert isinstance(state.position, array.array) and list(state.position) == [0.1, 2.0]
    assert list(state.velocity) == [] and list(state.effort) == [1.0, 2.0]
    assert "name[1]: expected a string" in fill_error("sensor_msgs/JointState", "{name: [a, {b: 1}]}")
    assert "expected a list for string[]" in fill_error("sensor_msgs/JointState", "{name: joint1}")


# --- bounded sequences and strings, fixed uint8 arrays, byte and char ---------------------------

def test_bounded_sequence_and_string():
    prim = fill("shape_msgs/msg/SolidPrimitive", "{type: 1, dimensions: [1, 2, 3]}")
    assert list(prim.dimensions) == [1.0, 2.0, 3.0]
    assert "4 items exceed the bound of float64[<=3]" in fill_error("shape_msgs/SolidPrimitive",
                                                                      "{dimensions: [1, 2, 3, 4]}")
    field = fill("type_description_interfaces/msg/FieldType", "{nested_type_name: " + "a" * 255 + "}")
    assert len(field.nested_type_name) == 255
    assert "exceeds the bound string<=255" in fill_error("type_description_interfaces/FieldType",
                                                         "{nested_type_name: " + "a" * 256 + "}")


def test_fixed_uint8_array_from_bytes_and_list():
    uuid = bytes(range(16))
    from_b64 = fill("unique_identifier_msgs/msg/UUID", f"{{uuid: {base64.b64encode(uuid).decode()}}}")
    from_list = fill("unique_identifier_msgs/msg/UUID", f"{{uuid: {list(uuid)}}}")
    for msg in (from_b64, from_list):
        assert isinstance(msg.uuid, np.ndarray) and msg.uuid.dtype == np.uint8
        assert bytes(msg.uuid) == uuid
    assert "exactly 16 items" in fill_error("unique_identifier_msgs/UUID", "{uuid: [1, 2]}")


def test_byte_and_char_fields(conv):
    assert fill("std_msgs/msg/Byte", "{data: 5}").data == b"\x05"
    assert fill("std_msgs/msg/Byte", "{data: a}").data == b"a"
    assert "expected a byte" in fill_error("std_msgs/Byte", "{data: 300}")
    assert fill("std_msgs/msg/Char", "{data: 65}").data == 65  # .msg char is uint8
    multi = fill("std_msgs/msg/ByteMultiArray", "{layout: {dim: [{label: x, size: 2, stride: 2}]}, data: [1, 2]}")
    assert multi.data == [b"\x01", b"\x02"]
    assert multi.layout.dim[0].label == "x" and multi.layout.dim[0].size == 2
    assert fill("std_msgs/ByteMultiArray", "{data: AQI=}").data == [b"\x01", b"\x02"]  # base64
    assert 'data:\n- "\\x01"\n- "\\x02"\n' in conv.message_to_yaml(multi)  # bytes shown as characters


# --- our interfaces -----------------------------------------------------------------------------

def test_detection_nested_messages_and_float32():
    det = fill("hiviscont_msgs/msg/Detection",
               "{id: pick_camera/3, camera: pick_camera, box: {x_offset: 10, y_offset: 20, height: 5, width: 6}, "
               "mask: {height: 1, width: 2, encoding: mono8, step: 2, data: [0, 255]}, "
               "crop_object: {encoding: rgb8}, centroid: {x: 0.4, y: -0.1, z: 0.02}, "
               "footprint: {length: 0.05, width: 0.03, height: 0.02, yaw: 1}, confidence: 0.9}")
    assert det.box.y_offset == 20 and det.mask.encoding == "mono8" and bytes(det.mask.data) == b"\x00\xff"
    assert det.crop_object.encoding == "rgb8" and det.crop_context.encoding == ""
    assert det.centroid.y == -0.1 and det.footprint.yaw == 1.0
    assert abs(det.confidence - 0.9) < 1e-6
    assert "out of range for float32" in fill_error("hiviscont_msgs/Detection", "{confidence: 1e39}")
    assert "footprint: expected a mapping" in fill_error("hiviscont_msgs/Detection", "{footprint: 3}")
    message = fill_error("hiviscont_msgs/Detection", "{centroid: {x: 1, w: 2}}")
    assert "centroid.w" in message and "Point has no field 'w'" in message and "x, y, z" in message


def test_scene_graph_sequence_of_messages():
    graph = fill("hiviscont_msgs/msg/SceneGraph",
                 "{header: {frame_id: base}, kind: goal, request: taller, nodes: ["
                 "{index: 0}, "
                 "{index: 1, description: a red roof, object_type: red_roof, concepts: [red, roof], changed: true, "
                 "reference: 0, relation: top, position: {x: 0.5, y: 0.0, z: 0.01}, "
                 "footprint: {length: 0.1, width: 0.05, height: 0.02, yaw: 0.0}}]}")
    assert [n.index for n in graph.nodes] == [0, 1]
    node = graph.nodes[1]
    assert node.concepts == ["red", "roof"] and node.changed is True and node.relation == "top"
    assert node.position.x == 0.5 and node.footprint.length == 0.1
    assert "nodes[1].position.x: expected a number" in fill_error(
        "hiviscont_msgs/SceneGraph", "{nodes: [{index: 0}, {position: {x: left}}]}")
    assert "nodes[0]: expected a mapping" in fill_error("hiviscont_msgs/SceneGraph", "{nodes: [3]}")
    assert "expected a list" in fill_error("hiviscont_msgs/SceneGraph", "{nodes: {index: 0}}")


def test_pick_place_request():
    from hiviscont_msgs.srv import PickPlace

    from hiviscont_ros2.convert import MessageValueError, message_from_yaml

    request = message_from_yaml(PickPlace.Request,
                                "{pick_pose: {position: {x: 0.3, y: 0.1, z: 0.02}, orientation: {w: 1}}, "
                                "pick_yaw: 0.5, place_position: {x: 0.5, y: -0.2}, place_yaw: 1, "
                                "max_attempts: 2, camera: pick_camera}")
    assert request.pick_pose.position.x == 0.3 and request.pick_pose.orientation.w == 1.0
    assert request.place_position.y == -0.2 and request.place_yaw == 1.0 and isinstance(request.place_yaw, float)
    assert request.max_attempts == 2 and request.camera == "pick_camera"
    with pytest.raises(MessageValueError, match="max_attempts: -1 is out of range for uint32"):
        message_from_yaml(PickPlace.Request, "{max_attempts: -1}")


def test_spawn_objects_request():
    from hiviscont_msgs.srv import SpawnObjects

    from hiviscont_ros2.convert import message_from_yaml

    request = message_from_yaml(SpawnObjects.Request,
                                "{objects: [{name: a, object_type: red_curve_block, "
                                "pose: {position: {x: 0.4, y: 0.1, z: 0.0}}}, {object_type: lion}]}")
    assert [o.object_type for o in request.objects] == ["red_curve_block", "lion"]
    assert request.objects[0].pose.position.x == 0.4 and request.objects[1].name == ""


# --- error cases: unknown fields and types, malformed YAML ----------------------------------------

def test_unknown_field_lists_the_valid_ones():
    message = fill_error("sensor_msgs/JointState", "{names: [a]}")
    assert message.startswith("names: JointState has no field 'names'")
    assert "name, position, velocity, effort" in message


def test_unknown_message_types():
    from hiviscont_ros2.interfaces import InterfaceError, get_message_class, get_service_class

    with pytest.raises(InterfaceError, match="unknown interface package 'nope_msgs'"):
        get_message_class("nope_msgs/msg/Thing")
    with pytest.raises(InterfaceError, match="has no msg named 'Nope'"):
        get_message_class("sensor_msgs/msg/Nope")
    with pytest.raises(InterfaceError, match="not a valid interface type name"):
        get_message_class("sensor_msgs")
    with pytest.raises(InterfaceError, match="not a message type"):
        get_message_class("std_srvs/srv/Trigger")
    with pytest.raises(InterfaceError, match="not a service type"):
        get_service_class("std_msgs/msg/String")
    assert get_service_class("std_srvs/Trigger").__name__ == "Trigger"
    assert get_message_class("hiviscont_msgs/BuildStatus").__name__ == "BuildStatus"


def test_malformed_and_non_mapping_yaml(conv):
    with pytest.raises(conv.MessageValueError, match="malformed YAML"):
        conv.parse_values("{data: [1, 2")
    with pytest.raises(conv.MessageValueError, match="needs to be a dictionary"):
        conv.parse_values("[1, 2]")
    with pytest.raises(conv.MessageValueError, match="needs to be a dictionary"):
        conv.parse_values("hello")
    assert conv.parse_values("") == {} and conv.parse_values("{}") == {}


def test_header_auto_and_time_now_with_a_stamp(conv):
    from builtin_interfaces.msg import Time

    stamp = Time(sec=12, nanosec=34)
    status = fill("hiviscont_msgs/msg/BuildStatus", "{header: auto, state: idle}", stamp=stamp)
    assert status.header.stamp == stamp and status.header.frame_id == ""
    image = fill("sensor_msgs/Image", "{header: {stamp: now, frame_id: cam}}", stamp=stamp)
    assert image.header.stamp == stamp and image.header.frame_id == "cam"
    assert "expected a mapping" in fill_error("hiviscont_msgs/BuildStatus", "{header: auto}")  # no stamp given


# --- message -> YAML ------------------------------------------------------------------------------

def test_echo_yaml_is_in_field_order_with_plain_values(conv):
    info = fill("sensor_msgs/CameraInfo", "{header: {frame_id: cam}, d: [0.5], k: [1,0,0,0,1,0,0,0,1]}")
    text = conv.message_to_yaml(info, truncate_length=128)
    keys = [line.split(":")[0] for line in text.splitlines() if line and not line.startswith((" ", "-"))]
    assert keys == list(info.get_fields_and_field_types())
    assert "!!" not in text  # no numpy/python tags
    data = yaml.safe_load(text)
    assert data["header"] == {"stamp": {"sec": 0, "nanosec": 0}, "frame_id": "cam"}
    assert data["k"] == [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0] and data["d"] == [0.5]
    assert "frame_id: cam\n" in text and "d:\n- 0.5\n" in text


def test_long_arrays_are_cut_at_128_unless_full_length(conv):
    image = fill("sensor_msgs/Image", f"{{data: {list(range(200))}}}")
    cut = yaml.safe_load(conv.message_to_yaml(image, truncate_length=128))
    assert len(cut["data"]) == 129 and cut["data"][-1] == "..." and cut["data"][127] == 127
    full = yaml.safe_load(conv.message_to_yaml(image, truncate_length=None))
    assert full["data"] == list(range(200))
    long_text = fill("std_msgs/String", "{data: " + "x" * 130 + "}")
    assert yaml.safe_load(conv.message_to_yaml(long_text, truncate_length=128))["data"] == "x" * 128 + "..."


def test_no_arr_and_no_str(conv):
    image = fill("sensor_msgs/Image", "{encoding: rgb8, data: [1, 2, 3]}")
    data = yaml.safe_load(conv.message_to_yaml(image, no_arr=True, no_str=True))
    assert data["data"] == "<sequence type: uint8, length: 3>"
    assert data["encoding"] == "<string length: <4>>"
    info = yaml.safe_load(conv.message_to_yaml(fill("sensor_msgs/CameraInfo", "{}"), no_arr=True))
    assert info["k"] == "<array type: double[9]>"  # rosidl_runtime_py's labels use IDL names
    assert info["d"] == "<sequence type: double, length: 0>"


def test_yaml_round_trip_of_our_messages(conv):
    graph = fill("hiviscont_msgs/msg/SceneGraph",
                 "{kind: demonstration, nodes: [{index: 0}, {index: 1, concepts: [a], "
                 "position: {x: 0.25}, footprint: {yaw: -1.5}}]}")
    again = conv.message_from_yaml(type(graph), conv.message_to_yaml(graph))
    assert again == graph
    det = fill("hiviscont_msgs/Detection", "{mask: {data: [1, 2, 3]}, confidence: 0.5}")
    assert conv.fill_message(type(det)(), conv.message_to_ordered(det)) == det
