"""`hiviscont bench concepts`: latency of classify and teach, training round time, model sizes.

classify: 20 detections x 40 concepts, encoder included; teach: parse + learn + ancestor update +
persist. Goals on the 2-core machine: classify median <= 100 ms, teach median <= 300 ms.
quick: untrained weights (latency does not depend on them) and fewer repetitions; otherwise the
trained house study memory of the `fast` configuration (trained once and cached).
"""

from __future__ import annotations

import shutil
import tempfile
import time
from dataclasses import replace
from pathlib import Path

import numpy as np
import torch

from hiviscont.concepts.encoder import EncoderConfig, VisualEncoder
from hiviscont.concepts.graph import load_graph
from hiviscont.concepts.learners import make_learner
from hiviscont.concepts.memory import ConceptMemory, ConceptRecord
from hiviscont.concepts.service import ConceptService
from hiviscont.concepts.synthetic import render_leaf_images
from hiviscont.concepts.training import (EpisodePool, load_config, save_model, train_learner)
from hiviscont.concepts.data import Fold


def _stats(values: list[float]) -> dict:
    return {"median": float(np.median(values)), "p95": float(np.percentile(values, 95)), "n": len(values)}


def _untrained_memory(directory: Path, config_name: str) -> Path:
    config = load_config(config_name)
    graph = load_graph("house")
    torch.manual_seed(0)
    encoder = VisualEncoder(config.encoder)
    learner = make_learner("hiviscont", config.learner)
    records = {c: ConceptRecord(c, graph.kind(c), graph.concept_types[c], graph.relations.get(c, []))
               for c in graph.concepts}
    boxes = {c: torch.stack([torch.randn(config.encoder.dim) * 0.3, torch.full((config.encoder.dim,), 0.5)])
             for c in graph.concepts}
    save_model(directory, encoder, learner, config)
    ConceptMemory("hiviscont", "house", records, boxes, version=1).save(directory)
    return directory


def run(out_dir: Path, quick: bool) -> dict:
    torch.set_num_threads(1)  # the machine is shared: one thread gives steadier latencies
    work = Path(tempfile.mkdtemp(prefix="concepts-bench-"))
    try:
        if quick:
            source = _untrained_memory(work / "source", "fast")
        else:
            from hiviscont.concepts.memories import train_study_memories
            source = train_study_memories("house", ("hiviscont",), "fast", progress=False)["hiviscont"]
        memory_dir = work / "memory"
        shutil.copytree(source, memory_dir)
        service = ConceptService(memory_dir, "hiviscont")
        size = service.config.encoder.image_size
        graph = load_graph("house")
        crops, _ = render_leaf_images(graph.leaves[:20], 1, size, seed=11)
        while len(service.memory.records) < 40:  # the study memory holds 34: pad to 40 concepts
            name = f"bench_pad_{len(service.memory.records)}"
            service.teach(name, "It is green and it can be used as a roof.", crops[0])
        names = service.memory.names()[:40]
        service.classify(crops, names)  # warm-up
        repeats = 10 if quick else 30
        classify_ms = []
        for _ in range(repeats):
            started = time.perf_counter()
            service.classify(crops, names)
            classify_ms.append(1000 * (time.perf_counter() - started))
        teach_ms = []
        for k in range(repeats):
            started = time.perf_counter()
            service.teach(f"bench_concept_{k}", "It is wooden and it can be a pillar.", crops[k % len(crops)])
            teach_ms.append(1000 * (time.perf_counter() - started))
        memory_bytes = sum(p.stat().st_size for p in memory_dir.glob("memory.json")) + \
            sum(p.stat().st_size for p in memory_dir.glob("boxes-*.safetensors"))
        # one training round of continual insertion (frozen-encoder embeddings)
        config = load_config("fast")
        rounds = 2 if quick else 5
        config = replace(config, rounds=replace(config.rounds, count=rounds))
        train_crops, leaves = render_leaf_images(graph.leaves, 7, size, seed=3)
        with torch.no_grad():
            embeddings = service.encode(train_crops)
        pool = EpisodePool(embeddings, leaves, graph)
        _, history = train_learner("hiviscont", pool, Fold(list(graph.concepts), []), config, progress=False)
        params = {name: VisualEncoder(EncoderConfig(backbone=name)).parameter_count() / 1e6
                  for name in ("resnet34", "resnet10_small")}
        result = {
            "classify": {"latency_ms": _stats(classify_ms), "detections": len(crops), "concepts": len(names),
                         "goal_median_ms": 100},
            "teach": {"latency_ms": _stats(teach_ms), "goal_median_ms": 300},
            "train": {"round_s": _stats(history["round_seconds"]), "model": "hiviscont",
                      "insertions_per_round": len(graph.concepts)},
            "encoder": {"backbone": service.config.encoder.backbone, "image_size": size,
                        "parameters_millions": service.encoder.parameter_count() / 1e6,
                        "parameters_millions_by_backbone": params},
            "memory_file_bytes": int(memory_bytes),
            "model_file_bytes": int((memory_dir / "model.safetensors").stat().st_size),
            "weights": "untrained (quick)" if quick else "house study memory, fast config",
            "torch_threads": torch.get_num_threads(),
        }
        return result
    finally:
        shutil.rmtree(work, ignore_errors=True)
