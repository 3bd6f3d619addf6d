"""`ros2 interface show` text (hiviscont_ros2.interfaces.show_interface), in-process: nested types
expanded one tab deeper without comments, constants and primitive arrays never expanded."""

from __future__ import annotations

import pytest
from ros_helpers import REPO_ROOT

pytestmark = pytest.mark.ros


def show(type_name: str, **kwargs) -> list[str]:
    from hiviscont_ros2.interfaces import show_interface

    return show_interface(type_name, **kwargs).splitlines()


def test_top_level_text_is_verbatim_and_nested_types_are_expanded():
    lines = show("sensor_msgs/msg/Image")
    assert lines[0] == "# This message contains an uncompressed image"
    header = lines.index("std_msgs/Header header # Header timestamp should be acquisition time of image")
    assert lines[header + 1:header + 5] == ["\tbuiltin_interfaces/Time stamp", "\t\tint32 sec",
                                            "\t\tuint32 nanosec", "\tstring frame_id"]
    assert "uint8[] data          # actual matrix data, size is (step * rows)" in lines
    assert not any(line.startswith("\t") and "#" in line for line in lines)  # nested: no comments


def test_constants_and_sequences_of_messages():
    lines = show("visualization_msgs/msg/Marker")
    assert "int32 ARROW=0" in lines
    arrow = lines.index("int32 ARROW=0")
    assert not lines[arrow + 1].startswith("\t")
    points = next(i for i, line in enumerate(lines) if line.startswith("geometry_msgs/Point[] points"))
    assert lines[points + 1:points + 4] == ["\tfloat64 x", "\tfloat64 y", "\tfloat64 z"]


def test_service_with_same_package_types_and_bounded_fields():
    lines = show("hiviscont_msgs/srv/SpawnObjects")
    assert lines.count("---") == 1
    objects = lines.index("ObjectState[] objects")
    assert lines[objects + 1:objects + 4] == ["\tstring name", "\tstring object_type", "\tgeometry_msgs/Pose pose"]
    assert "\t\tPoint position" in lines and "\t\t\tfloat64 x" in lines  # geometry_msgs/Pose's own Point
    bounded = show("type_description_interfaces/msg/FieldType")
    assert any(line.startswith("string<=255 nested_type_name") for line in bounded)


def test_comment_options_and_short_names():
    plain = show("hiviscont_msgs/msg/Footprint", no_comments=True)
    assert plain == ["float64 length", "float64 width", "float64 height", "float64 yaw"]
    assert show("std_srvs/Trigger")[0] == "---"  # pkg/Name finds the srv
    with_comments = show("hiviscont_msgs/msg/ObjectState", all_comments=True)
    assert any(line.lstrip("\t").startswith("#") and line.startswith("\t") for line in with_comments)
    assert not any(line.startswith("\t") and "#" in line for line in show("hiviscont_msgs/msg/ObjectState"))


def test_unknown_interfaces():
    from hiviscont_ros2.interfaces import InterfaceError

    with pytest.raises(InterfaceError, match="Unknown package 'no_such_msgs'"):
        show("no_such_msgs/msg/X")
    with pytest.raises(InterfaceError, match="no msg, srv or action of that name"):
        show("hiviscont_msgs/NoSuchThing")
    with pytest.raises(InterfaceError, match="not a valid interface type name"):
        show("hiviscont_msgs/foo/Bar")


def test_interface_package_and_list():
    from hiviscont_ros2.interfaces import InterfaceError, all_interfaces, package_interfaces

    ours = package_interfaces("hiviscont_msgs")
    assert [n for n in ours if "/srv/" in n] == [f"hiviscont_msgs/srv/{s}" for s in (
        "ClassifyDetections", "ConceptHistory", "ForgetConcept", "GetCameraPose", "GetGroundTruth", "ListConcepts",
        "PickPlace", "QueryConcepts", "RemoveObjects", "ResetSimulation", "RevertMemory", "SegmentView",
        "SpawnObjects", "TeachConcept")]
    package = REPO_ROOT / "hiviscont_msgs"
    defined = sorted(f"hiviscont_msgs/{path.parent.name}/{path.stem}"
                     for kind in ("msg", "srv", "action") for path in (package / kind).glob(f"*.{kind}"))
    assert "hiviscont_msgs/msg/SceneGraphNode" in ours and sorted(ours) == defined
    assert [n for n in ours if "/action/" in n] == ["hiviscont_msgs/action/Build", "hiviscont_msgs/action/PickPlace"]
    everything = all_interfaces()
    assert "sensor_msgs/msg/Image" in everything["msg"] and "std_srvs/srv/Trigger" in everything["srv"]
    with pytest.raises(InterfaceError, match="Unknown package"):
        package_interfaces("no_such_msgs")
