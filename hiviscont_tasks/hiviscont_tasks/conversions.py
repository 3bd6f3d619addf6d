"""hiviscont_msgs <-> core task dataclasses."""

from __future__ import annotations

from geometry_msgs.msg import Point
from hiviscont_msgs.msg import Footprint as FootprintMsg
from hiviscont_msgs.msg import SceneGraph as SceneGraphMsg
from hiviscont_msgs.msg import SceneGraphNode

from hiviscont.tasks.scene_graph import Footprint, SceneGraph, SceneNode
from hiviscont.workcell import DEFAULT_WORKCELL, Workcell


def footprint_from_msg(msg: FootprintMsg) -> Footprint:
    return Footprint(length=float(msg.length), width=float(msg.width), height=float(msg.height), yaw=float(msg.yaw))


def footprint_to_msg(footprint: Footprint) -> FootprintMsg:
    return FootprintMsg(length=float(footprint.length), width=float(footprint.width),
                        height=float(footprint.height), yaw=float(footprint.yaw))


def scene_graph_to_msg(graph: SceneGraph, stamp=None, workcell: Workcell = DEFAULT_WORKCELL,
                       places: dict[int, tuple[float, float]] | None = None) -> SceneGraphMsg:
    """`places` (task frame) overrides node positions, e.g. a goal graph's reconstruction."""
    msg = SceneGraphMsg(kind=graph.kind, request=graph.request)
    msg.header.frame_id = "base"
    if stamp is not None:
        msg.header.stamp = stamp
    for node in graph.nodes:
        x_task, y_task = (places or {}).get(node.index, node.position_task)
        x, y = workcell.task_to_base(x_task, y_task)
        msg.nodes.append(SceneGraphNode(
            index=node.index, description=node.description, object_type=node.object_type,
            concepts=list(node.concepts), changed=bool(node.changed), reference=int(node.reference),
            relation=node.relation, position=Point(x=float(x), y=float(y), z=float(node.height_base)),
            footprint=footprint_to_msg(node.footprint)))
    return msg


def scene_graph_from_msg(msg: SceneGraphMsg, workcell: Workcell = DEFAULT_WORKCELL) -> SceneGraph:
    nodes = []
    for raw in msg.nodes:
        nodes.append(SceneNode(
            index=int(raw.index), description=raw.description, object_type=raw.object_type,
            position_task=workcell.base_to_task(raw.position.x, raw.position.y),
            footprint=footprint_from_msg(raw.footprint), reference=int(raw.reference),
            relation=raw.relation, height_base=float(raw.position.z), concepts=list(raw.concepts),
            changed=bool(raw.changed)))
    return SceneGraph(nodes=nodes, kind=msg.kind, request=msg.request)
