"""Training concept memories for the concept server and the study runner.

`train_memory` runs the whole protocol on a set of training concepts and writes one memory
directory per model (shared stage-1 encoder, as in the evaluation). `train_study_memories` is the
study split of the house domain: every concept except `study_novel` (which users teach in-situ).
Results are cached by configuration hash under hiviscont.paths.data_dir().
"""

from __future__ import annotations

import json
from collections import Counter
from dataclasses import replace
from pathlib import Path

import yaml

from hiviscont.concepts.captured import captured_domain_data, uncovered_concepts
from hiviscont.concepts.data import DomainData, Fold, load_domain_data
from hiviscont.concepts.memory import ConceptMemory, ConceptRecord
from hiviscont.concepts.training import (EpisodePool, TrainConfig, build_concept_table, embed, load_config,
                                         pretrain_encoder, save_model, stage_images,
                                         train_learner)
from hiviscont.paths import data_dir, sim_assets_dir


def rendered_importable() -> bool:
    try:
        import hiviscont.domains.dataset  # noqa: F401
    except ImportError:
        return False
    return True


def study_novel(domain: str = "house") -> list[str]:
    spec = yaml.safe_load((sim_assets_dir() / "domains" / "domains.yaml").read_text())[domain]
    return list(spec.get("study_novel", []))


def train_memory(domain: str, models: tuple[str, ...], config: TrainConfig, out_dir: Path,
                 held_out: list[str], progress: bool = True, data: DomainData | None = None) -> dict[str, Path]:
    """One memory per model on every concept but `held_out`; `data` (default: config's source) gives
    the training images."""
    if data is None:
        data = load_domain_data(domain, config.encoder.image_size, config.seed, config.data_source,
                                config.images_per_leaf, config.workcell_views, sensor_colour=config.sensor_colour)
    graph = data.graph
    train_concepts = [c for c in graph.concepts if c not in set(held_out)]
    fold = Fold(train_concepts, [c for c in graph.concepts if c in set(held_out)])
    encoder, pretrain_stats = pretrain_encoder(data, fold, config, progress)
    embeddings = embed(encoder, data.train.images)
    keep = [i for i, leaf in enumerate(data.train.leaves) if leaf in set(train_concepts)]
    pool = EpisodePool(embeddings[keep], [data.train.leaves[i] for i in keep], graph)
    _, rounds_keep = stage_images(data.train.leaves, train_concepts, config)
    rounds_pool = EpisodePool(embeddings[rounds_keep], [data.train.leaves[i] for i in rounds_keep], graph)
    paths = {}
    for model in models:
        learner, history = train_learner(model, rounds_pool, fold, config, progress)
        table = build_concept_table(learner, pool, graph, train_concepts, [], config.seed,
                                    support_candidates=config.memory_support_candidates,
                                    candidate_score=config.support_score)
        records = {c: ConceptRecord(c, graph.kind(c), graph.concept_types[c],
                                    [r for r in graph.relations.get(c, []) if r[1] in table])
                   for c in graph.concepts if c in table}
        memory = ConceptMemory(model, domain, records, dict(table), version=1,
                               info={"config": config.name, "config_hash": config.digest(),
                                     "data_source": data.source, "held_out": list(held_out)})
        directory = Path(out_dir) / model
        save_model(directory, encoder, learner, config,
                   info={"pretrain": pretrain_stats, "round_seconds_median":
                         sorted(history["round_seconds"])[len(history["round_seconds"]) // 2]})
        memory.save(directory)
        paths[model] = directory
    return paths


def train_memory_from_images(domain: str, models: tuple[str, ...], config: TrainConfig, out_dir: Path,
                             image_dirs: list[Path], with_renders: bool = False, held_out: list[str] = (),
                             progress: bool = True) -> dict[str, Path]:
    """Memories trained on captured views (`hiviscont capture`), with the renders too if asked.
    Concepts no captured or rendered object stands for are left out of the memory (teach them later)."""
    renders = None
    if with_renders:
        renders = load_domain_data(domain, config.encoder.image_size, config.seed, config.data_source,
                                   config.images_per_leaf, config.workcell_views, sensor_colour=config.sensor_colour)
    data = captured_domain_data(domain, config.encoder.image_size, [Path(d) for d in image_dirs], renders)
    render_count = len(renders.train) if renders is not None else 0  # the captured views follow the renders
    left_out = sorted(set(held_out) | set(uncovered_concepts(data.graph, set(data.train.leaves))))
    paths = train_memory(domain, models, config, out_dir, left_out, progress, data=data)
    manifest = {"domain": domain, "config": config.to_dict(), "config_hash": config.digest(),
                "data_source": data.source, "image_dirs": [str(d) for d in image_dirs],
                "views_per_name": dict(sorted(Counter(data.train.leaves[render_count:]).items())),
                "render_images": render_count,
                "left_out": left_out}
    (Path(out_dir) / "manifest.json").write_text(json.dumps(manifest, indent=2) + "\n")
    return paths


def study_config(config: str = "fast") -> TrainConfig:
    """The training configuration of the study memories: `config` on the renders (rendered when
    needed), since the study's robot sees the simulator's blocks, with the colour the work cell's
    simulated camera delivers (noise, exposure, white balance)."""
    train_config = replace(load_config(config), sensor_colour=True)
    if train_config.data_source == "auto":
        train_config = replace(train_config, data_source="rendered" if rendered_importable() else "synthetic")
    return train_config


def train_study_memories(domain: str = "house", models: tuple[str, ...] = ("hiviscont", "falcon"),
                         config: str = "fast", progress: bool = True) -> dict[str, Path]:
    """Memories of the study split, one per model: {model: memory directory}. Cached."""
    train_config = study_config(config)
    root = data_dir() / "concepts" / "study" / f"{domain}-{train_config.name}-{train_config.digest()}"
    missing = [m for m in models if not (root / m / "memory.json").exists()]
    if missing:
        train_memory(domain, tuple(missing), train_config, root, study_novel(domain), progress)
        (root / "manifest.json").write_text(json.dumps({"domain": domain, "config": train_config.to_dict(),
                                                        "held_out": study_novel(domain)}, indent=2) + "\n")
    return {m: root / m for m in models}
