"""Recognition probe: how well a study memory tells the inventory's objects apart, without ROS.

For each session, the inventory is laid out as the study lays it out and rendered by the pick
camera; each object is cut with its ground-truth mask (segmentation is not what is measured), the
session's taught concept is taught from the taught object alone in view (as the study does), and
then for every leaf of the inventory the k objects scoring highest on it (k = how many of that leaf
there are) must all be of that leaf: the choice a build makes for a node that keeps its object.
Prints JSON: choice accuracy, per-object top-1 leaf accuracy, and the failures.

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
from hiviscont.perception.crops import crop_pair
from hiviscont.robot.simulation import Simulation, SpawnRequest
from hiviscont.study.runner import fresh_memory_copy
from hiviscont.study.session import inventory_layout, load_sessions, teach_spawn_pose

CROP_SIZE = 64  # as perception cuts them (SegmenterConfig.crop_size)


def render_crops(items) -> tuple[list[np.ndarray], list[str]]:
    sim = Simulation()
    sim.spawn([SpawnRequest(i.name, i.object_type, (i.x, i.y, i.z), i.yaw) for i in items])
    sim.step(0.3)
    rgb, _ = sim.render_rgbd("pick_camera")
    crops, truth = [], []
    for name, mask in sim.render_instance_masks("pick_camera").items():
        crops.append(crop_pair(rgb, mask, size=CROP_SIZE).six_channel())
        truth.append(sim.object_type(name))
    return crops, truth


def probe(memory: Path, session_paths: list[str]) -> dict:
    choices = choice_ok = objects = top1_ok = 0
    failures = []
    for session in load_sessions(session_paths):
        with tempfile.TemporaryDirectory() as scratch:
            service = ConceptService(fresh_memory_copy(memory, Path(scratch)))
            taught = service.memory.names()
            if session.teach is not None:
                crops, _ = render_crops([teach_spawn_pose(session)])
                service.teach(session.teach.object_type, session.teach.say, crops[0])
            leaves = [n for n, r in service.memory.records.items() if r.kind == "leaf"]
            crops, truth = render_crops(inventory_layout(session))
            names, probs = service.classify(np.stack(crops), leaves)
        for leaf in sorted(set(truth) & set(names)):
            k = truth.count(leaf)
            top = np.argsort(-probs[:, names.index(leaf)])[:k]
            chosen = [truth[i] for i in top]
            choices += 1
            choice_ok += all(c == leaf for c in chosen)
            if any(c != leaf for c in chosen):
                failures.append({"session": session.id, "choose": leaf, "got": chosen,
                                 "taught": leaf not in taught})
        for leaf, p in zip(truth, probs):
            if leaf in names:
                objects += 1
                top1_ok += names[int(np.argmax(p))] == leaf
    return {"memory": str(memory), "sessions": len(session_paths), "choice_accuracy": choice_ok / max(1, choices),
            "choices": choices, "top1_leaf_accuracy": top1_ok / max(1, objects), "objects": objects,
            "failures": failures}


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("memory")
    parser.add_argument("sessions", nargs="+")
    parser.add_argument("--out", default="")
    args = parser.parse_args()
    torch.set_num_threads(1)
    result = probe(Path(args.memory), args.sessions)
    text = json.dumps(result, indent=1)
    print(text)
    if args.out:
        Path(args.out).write_text(text + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
