"""Task-side latencies: goal inference over a 7-node graph, one demonstration step.

goal_inference: both classifier steps for every node of a 7-node house graph for one request
(one batched pass: the change decision and the candidate scores come from the same encoding),
plus goal-graph assembly. demonstration_step: recording one new node from the task camera's
detections (perception excluded).
"""

from __future__ import annotations

import statistics
import time
from pathlib import Path

import numpy as np

from hiviscont.language.vocabulary import DomainFacts
from hiviscont.tasks.demonstration import TaskDetection, record_step
from hiviscont.tasks.goals import infer_goal_graph
from hiviscont.tasks.scene_graph import SceneGraph
from hiviscont.tasks.session_goals import demonstration_graph
from hiviscont.workcell import DEFAULT_WORKCELL

SEVEN_NODE_SESSION = {
    "id": "bench-7", "domain": "house",
    "demonstration": [
        {"object": "blue_square_tile", "place": {"reference": 0, "relation": "top right"},
         "say": "I start the floor with a blue square tile because it is good for flooring."},
        {"object": "blue_square_tile", "place": {"reference": 1, "relation": "right"}, "say": "Another blue square tile for the floor."},
        {"object": "blue_square_tile", "place": {"reference": 2, "relation": "right"}, "say": "and a third floor tile"},
        {"object": "red_short_rectangular_block", "place": {"reference": 1, "relation": "top", "yaw": 90},
         "say": "On the left I put a red short rectangular block as a pillar to support the roof."},
        {"object": "red_short_rectangular_block", "place": {"reference": 3, "relation": "top", "yaw": 90},
         "say": "And the same red block on the right for the second pillar."},
        {"object": "yellow_curve_block", "place": {"reference": 4, "relation": "top"},
         "say": "This is the roof, I build it with the yellow curve block because it can shelter."},
        {"object": "yellow_curve_block", "place": {"reference": 6, "relation": "right"}, "say": "One more yellow curve block to finish the roof."},
    ],
    "request": {"say": "Build me a house with a green roof."},
}
REQUESTS = ["Build me a house with a green roof.", "Replace the blue square tiles with the red square block.",
            "Please build a house with blue walls and a yellow roof.", "Build the house again exactly like I showed you."]


def _percentiles(samples: list[float]) -> dict:
    return {"median": float(statistics.median(samples)), "p95": float(np.percentile(samples, 95)),
            "mean": float(statistics.fmean(samples)), "n": len(samples)}


def _classifier():
    """The trained checkpoint when present; else an untrained model of the same size (same cost)."""
    from hiviscont.language.commands import default_classifier_dir
    from hiviscont.language.node_classifier import ClassifierConfig, NodeClassifier, NodeClassifierModel, default_encoder_path, house_candidates

    try:
        return NodeClassifier.load(default_classifier_dir()), "trained"
    except (FileNotFoundError, ValueError):
        config = ClassifierConfig(encoder_path=str(default_encoder_path()), candidates=house_candidates(DomainFacts.load("house")))
        model = NodeClassifierModel(config)
        model.encode_candidates()
        return NodeClassifier(model), "untrained (no checkpoint)"


def run(out_dir: Path, quick: bool) -> dict:
    import torch

    torch.set_num_threads(1)
    facts = DomainFacts.load("house")
    graph = demonstration_graph(SEVEN_NODE_SESSION)
    classifier, which = _classifier()
    repeats = 8 if quick else 40
    infer_goal_graph(graph, REQUESTS[0], classifier, facts)  # warm-up
    goal_ms = []
    for k in range(repeats):
        start = time.perf_counter()
        infer_goal_graph(graph, REQUESTS[k % len(REQUESTS)], classifier, facts)
        goal_ms.append(1000 * (time.perf_counter() - start))
    step_ms = []
    for _ in range(20 if quick else 100):
        recorded = SceneGraph.with_origin()
        detections = []
        for node in graph.objects:
            x, y = DEFAULT_WORKCELL.task_to_base(*node.position_task)
            detections.append(TaskDetection(f"task_camera/{node.index}", (x, y, node.height_base), node.footprint))
            start = time.perf_counter()
            record_step(recorded, node.description, list(detections), facts)
            step_ms.append(1000 * (time.perf_counter() - start))
    result = {
        "goal_inference": {"latency_ms": _percentiles(goal_ms), "nodes": len(graph.objects), "classifier": which,
                           "threads": 1, "goal_ms": 200.0},
        "demonstration_step": {"latency_ms": _percentiles(step_ms), "goal_ms": 50.0,
                               "note": "one new node from task-camera detections; perception excluded"},
    }
    result["goals_met"] = {"goal_inference_median_le_200ms": result["goal_inference"]["latency_ms"]["median"] <= 200.0,
                           "demonstration_step_median_le_50ms": result["demonstration_step"]["latency_ms"]["median"] <= 50.0}
    return result
