"""The language side alone on study sessions: demonstration sentences + request -> goal graph,
scored against the truth derivable from each session's `expected` (shared/study/FORMAT.md).

Per node: the truth is "changed" when the expected object type differs from the demonstrated one,
and a changed node's extracted concepts must select the expected type among the inventory (by the
domain's ground-truth relations, objects used once, nodes in order). A node is correct when the
change decision is right and the chosen type is the expected one.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import yaml

from hiviscont.language.vocabulary import DomainFacts
from hiviscont.tasks.goals import NodeClassifierLike, choose_object, infer_goal_graph, oracle_score
from hiviscont.tasks.scene_graph import Footprint, SceneGraph, SceneNode
from hiviscont.workcell import DEFAULT_WORKCELL


def load_session_dicts(paths: list[Path]) -> list[dict]:
    """Session entries from YAML files (one session or a list per file; directories: *.yaml)."""
    files: list[Path] = []
    for path in map(Path, paths):
        files.extend(sorted(path.glob("*.yaml")) if path.is_dir() else [path])
    sessions = []
    for file in files:
        data = yaml.safe_load(file.read_text())
        for entry in data if isinstance(data, list) else [data]:
            entry = dict(entry)
            entry.setdefault("source", str(file))
            sessions.append(entry)
    return sessions


def leaf_footprint(domain: str, leaf: str, yaw_deg: float) -> Footprint:
    from hiviscont.domains.objects import object_footprint

    length, width, height = object_footprint(domain, leaf)
    yaw_base = DEFAULT_WORKCELL.yaw_task_to_base(math.radians(yaw_deg))
    return Footprint(length=length, width=width, height=height, yaw=yaw_base)


def demonstration_graph(session: dict) -> SceneGraph:
    """The demonstrated scene graph at the session's nominal layout (FORMAT.md spacing rule)."""
    graph = SceneGraph.with_origin()
    for index, step in enumerate(session["demonstration"], start=1):
        place = step.get("place", {})
        graph.nodes.append(SceneNode(index=index, description=step.get("say", ""), object_type=step["object"],
                                     footprint=leaf_footprint(session["domain"], step["object"], place.get("yaw", 0)),
                                     reference=int(place.get("reference", 0)), relation=place.get("relation", "top right")))
    places = graph.reconstruct()
    for node in graph.objects:
        node.position_task = places[node.index]
        node.height_base = node.footprint.height / 2
    return graph


@dataclass
class NodeResult:
    index: int
    demonstrated: str
    expected: str
    true_changed: bool
    predicted_changed: bool
    concepts: list[str]
    chosen: str | None
    correct: bool

    def to_dict(self) -> dict:
        return dict(self.__dict__)


def evaluate_session(session: dict, classifier: NodeClassifierLike) -> dict:
    facts = DomainFacts.load(session["domain"])
    graph = demonstration_graph(session)
    goal = infer_goal_graph(graph, session["request"]["say"], classifier, facts)
    inventory = {f"inv{i}:{leaf}": leaf for i, leaf in enumerate(session["inventory"])}
    score = oracle_score(inventory, facts)
    used: set[str] = set()
    results = []
    for node, expected in zip(goal.objects, session["expected"]):
        choice = choose_object(list(inventory), node.concepts, score, used, threshold=0.5)
        chosen = inventory[choice.detection_id] if choice.detection_id else None
        if choice.detection_id:
            used.add(choice.detection_id)
        demonstrated = graph.nodes[node.index].object_type
        true_changed = expected != demonstrated
        results.append(NodeResult(node.index, demonstrated, expected, true_changed, node.changed, node.concepts,
                                  chosen, node.changed == true_changed and chosen == expected))
    correct = sum(r.correct for r in results)
    return {"id": session.get("id", ""), "kind": session.get("kind", ""), "request": session["request"]["say"],
            "node_accuracy": correct / max(1, len(results)), "nodes": [r.to_dict() for r in results]}


def evaluate_sessions(sessions: list[dict], classifier: NodeClassifierLike) -> dict:
    per_session = [evaluate_session(s, classifier) for s in sessions]
    nodes = [n for s in per_session for n in s["nodes"]]
    by_kind: dict[str, list[dict]] = {}
    for result in per_session:
        if result["kind"]:
            by_kind.setdefault(result["kind"], []).extend(result["nodes"])
    return {"node_accuracy": sum(n["correct"] for n in nodes) / max(1, len(nodes)),
            "node_accuracy_by_kind": {k: sum(n["correct"] for n in v) / len(v) for k, v in by_kind.items()},
            "change_accuracy": sum(n["predicted_changed"] == n["true_changed"] for n in nodes) / max(1, len(nodes)),
            "sessions_all_correct": sum(s["node_accuracy"] == 1.0 for s in per_session),
            "session_count": len(per_session), "node_count": len(nodes), "sessions": per_session}
