"""Recognition probe: how well a study memory picks the inventory's objects, without ROS.

For each session, the inventory is laid out as the study lays it out and rendered by the pick
camera; each object is cut with its ground-truth mask (segmentation is not what is measured), the
session's taught concept is taught from the taught object alone in view (as the study does). Then
the build's own choice (hiviscont.tasks.goals.choose_object, with the leaf evidence the task node
asks for) is made for two kinds of node:
  * `leaf`: a node that keeps its object, concepts [leaf], for every known leaf of the inventory;
  * `colour_affordance`: a changed node asking for a colour and an affordance ("a red roof"), for
    every pair that some inventory object satisfies.
Each is chosen k times (k = how many objects qualify), removing the chosen object each time, as a
build uses up objects; a choice is right when all k chosen objects qualify.
And the session's own build (`build`): the goal graph the shipped node classifier infers from the
request, its nodes chosen in order as the task node chooses them (each with the nodes still to
come, `later`), against the session's expected objects; `build_greedy` chooses each node alone.
Objects' footprints are their nominal sizes (perception measures them to a millimetre), used as
the task node uses them (hiviscont.tasks.goals.node_need; --no-footprints: concepts alone).
--crosswise lays every inventory crosswise where that fits (the study lays it lengthwise where it fits).
Prints JSON: choice accuracy per kind, build accuracy per node and per session, per-object top-1
leaf accuracy, and the failures.

    python tools/recognition_probe.py MEMORY_DIR SESSION.yaml... [--out FILE.json]
"""

from __future__ import annotations

import argparse
import json
import tempfile
from pathlib import Path

import numpy as np
import torch

from hiviscont.concepts.service import ConceptService
from hiviscont.language.vocabulary import DomainFacts
from hiviscont.perception.crops import crop_pair
from hiviscont.robot.simulation import Simulation, SpawnRequest
from hiviscont.study.runner import fresh_memory_copy
from hiviscont.study.session import inventory_layout, load_sessions, teach_spawn_pose
from hiviscont.language.commands import default_classifier_dir
from hiviscont.language.node_classifier import NodeClassifier
from hiviscont.tasks.goals import choose_object, infer_goal_graph, node_need
from hiviscont.tasks.scene_graph import Footprint
from hiviscont.tasks.session_goals import demonstration_graph, load_session_dicts

CROP_SIZE = 64  # as perception cuts them (SegmenterConfig.crop_size)
CHOICE_THRESHOLD = 0.1  # the task node's choice_threshold default


def render_crops(items) -> tuple[list[np.ndarray], list[str]]:
    sim = Simulation()
    sim.spawn([SpawnRequest(i.name, i.object_type, (i.x, i.y, i.z), i.yaw) for i in items])
    sim.step(0.3)
    rgb, _ = sim.render_rgbd("pick_camera")
    crops, truth = [], []
    masks = sim.render_instance_masks("pick_camera")
    for name, mask in masks.items():
        others = np.zeros_like(mask)
        for other, other_mask in masks.items():
            if other != name:
                others |= other_mask
        crops.append(crop_pair(rgb, mask, size=CROP_SIZE, others=others).six_channel())
        truth.append(sim.object_type(name))
    return crops, truth


def node_queries(truth: list[str], known: list[str], facts: DomainFacts) -> list[tuple[str, list[str]]]:
    """(kind, concepts) of the nodes a build could ask this inventory for."""
    queries = [("leaf", [leaf]) for leaf in sorted(set(truth) & set(known))]
    pairs = {(facts.leaf_color[leaf], facts.leaf_affordance(leaf)) for leaf in truth
             if leaf in facts.leaf_color and facts.leaf_affordance(leaf)}
    queries += [("colour_affordance", [c, a]) for c, a in sorted(pairs) if c in known and a in known]
    return queries


def nominal_footprints(truth: list[str], facts: DomainFacts) -> dict[str, Footprint]:
    """Each object's footprint as perception measures it (to a millimetre): its nominal size."""
    out = {}
    for index, leaf in enumerate(truth):
        size = facts.shape_sizes.get(facts.leaf_shape.get(leaf, ""))
        if size:
            out[str(index)] = Footprint(length=size[0], width=size[1], height=size[2])
    return out


def build_choices(goal, known: list[str], facts: DomainFacts, ids: list[str], score, plan: bool,
                  footprints: dict[str, Footprint]) -> list[str | None]:
    """The detection chosen for every node of the goal, in order, as the task node chooses."""
    needs = [node_need(n.concepts, known, facts) for n in goal.objects]
    used: set[str] = set()
    chosen: list[str | None] = []
    for index, need in enumerate(needs):
        later = [n for n in needs[index + 1:] if n.concepts] if plan else []
        choice = choose_object(ids, need.concepts, score, used, CHOICE_THRESHOLD, need.evidence, later,
                               footprints, need.sizes)
        chosen.append(choice.detection_id)
        if choice.detection_id is not None:
            used.add(choice.detection_id)
    return chosen


def _layout(session, crosswise: bool | None):
    """The study's inventory layout; with crosswise, turned crosswise wherever that fits."""
    if crosswise:
        try:
            return inventory_layout(session, crosswise=True)
        except ValueError:
            pass  # too long to lie crosswise with the minimum gap: as the study lays it
    return inventory_layout(session)


def probe(memory: Path, session_paths: list[str], use_footprints: bool = True,
          crosswise: bool | None = None) -> dict:
    classifier = NodeClassifier.load(default_classifier_dir())
    session_dicts = {d["id"]: d for d in load_session_dicts([Path(p) for p in session_paths])}
    builds: dict[str, list[int]] = {}
    counts: dict[str, list[int]] = {}
    objects = top1_ok = 0
    failures = []
    for session in load_sessions(session_paths):
        facts = DomainFacts.load(session.domain)
        with tempfile.TemporaryDirectory() as scratch:
            service = ConceptService(fresh_memory_copy(memory, Path(scratch)))
            taught = service.memory.names()
            if session.teach is not None:
                crops, _ = render_crops([teach_spawn_pose(session)])
                service.teach(session.teach.object_type, session.teach.say, crops[0])
            known = service.memory.names()
            crops, truth = render_crops(_layout(session, crosswise))
            names, probs = service.classify(np.stack(crops))
        ids = [str(i) for i in range(len(truth))]
        column = {n: j for j, n in enumerate(names)}

        def score(candidates, concepts):
            return np.array([[probs[int(i), column[c]] for c in concepts] for i in candidates])

        footprints = nominal_footprints(truth, facts) if use_footprints else {}
        for kind, concepts in node_queries(truth, known, facts):
            qualifies = [set(concepts) <= facts.leaf_concepts(t) for t in truth]
            used: set[str] = set()
            chosen = []
            need = node_need(concepts, known, facts)
            for _ in range(sum(qualifies)):
                choice = choose_object(ids, concepts, score, used, CHOICE_THRESHOLD, need.evidence,
                                       footprints=footprints, sizes=need.sizes)
                if choice.detection_id is None:
                    chosen.append("(none)")
                    break
                used.add(choice.detection_id)
                chosen.append(truth[int(choice.detection_id)])
            ok = len(chosen) == sum(qualifies) and all(set(concepts) <= facts.leaf_concepts(c) for c in chosen)
            tally = counts.setdefault(kind, [0, 0])
            tally[0] += ok
            tally[1] += 1
            if not ok:
                failures.append({"session": session.id, "choose": concepts, "got": chosen,
                                 "taught": any(c not in taught for c in concepts)})
        raw = session_dicts[session.id]
        goal = infer_goal_graph(demonstration_graph(raw), raw["request"]["say"], classifier, facts)
        for kind, plan in (("build", True), ("build_greedy", False)):
            chosen = [truth[int(c)] if c is not None else "(none)"
                      for c in build_choices(goal, known, facts, ids, score, plan, footprints)]
            right = [c == e for c, e in zip(chosen, raw["expected"])]
            tally = builds.setdefault(kind, [0, 0, 0, 0])
            tally[0] += sum(right)
            tally[1] += len(right)
            tally[2] += all(right)
            tally[3] += 1
            if not all(right):
                failures.append({"session": session.id, "kind": kind, "expected": raw["expected"], "got": chosen})
        leaves = [n for n in names if service.memory.records[n].kind == "leaf"]
        for leaf, p in zip(truth, probs):
            if leaf in leaves:
                objects += 1
                top1_ok += leaves[int(np.argmax([p[column[n]] for n in leaves]))] == leaf
    right = sum(c[0] for c in counts.values())
    total = sum(c[1] for c in counts.values())
    return {"memory": str(memory), "sessions": len(session_paths), "threshold": CHOICE_THRESHOLD,
            "choice_accuracy": right / max(1, total),
            "choices": total, "by_kind": {k: {"accuracy": c[0] / c[1], "choices": c[1]} for k, c in counts.items()},
            "builds": {k: {"node_accuracy": b[0] / max(1, b[1]), "success_rate": b[2] / max(1, b[3]),
                           "sessions": b[3]} for k, b in builds.items()},
            "top1_leaf_accuracy": top1_ok / max(1, objects), "objects": objects, "failures": failures}


def main() -> int:
    global CHOICE_THRESHOLD
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("memory")
    parser.add_argument("sessions", nargs="+")
    parser.add_argument("--out", default="")
    parser.add_argument("--no-footprints", action="store_true",
                        help="choose by the concepts alone, as the task node with use_footprints:=false")
    parser.add_argument("--threshold", type=float, default=CHOICE_THRESHOLD,
                        help=f"least joint probability for an object to qualify (the task node's choice_threshold, "
                             f"default {CHOICE_THRESHOLD})")
    parser.add_argument("--crosswise", action="store_true",
                        help="lay every inventory crosswise where it fits (seen end-on by the pick camera), the hard case")
    args = parser.parse_args()
    CHOICE_THRESHOLD = args.threshold
    torch.set_num_threads(1)
    result = probe(Path(args.memory), args.sessions, not args.no_footprints, True if args.crosswise else None)
    text = json.dumps(result, indent=1)
    print(text)
    if args.out:
        Path(args.out).write_text(text + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
