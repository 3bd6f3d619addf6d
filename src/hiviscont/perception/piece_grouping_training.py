"""Training PieceGrouperNet on the project's own renders (`hiviscont train-grouper`).

Scenes like the perception benchmark's, from seeds of their own (hiviscont.perception.training_scenes):
house blocks or zoo figurines with clutter props, three in four laid out touching, three in four
seen through the RGB-D sensor model. The segmenter, with the shipped SeamNet, cuts each view into
pieces as it does at run time; every pair of neighbouring pieces it would hand a grouper is one
example. The target is whether both pieces belong mostly to the same simulated object; pairs
where a piece is mostly table or mixes objects (less than min_purity of one) are left out. The
loss is binary cross-entropy; held-out scenes give the precision and recall of joining.
"""

from __future__ import annotations

import time
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np

from hiviscont.perception.piece_grouping import (FEATURES, LearnedPieceGrouper, PieceGraph, PieceGrouperConfig,
                                                 build_network)


@dataclass(frozen=True)
class GrouperTrainingConfig:
    scenes: int = 3200
    validation_scenes: int = 40
    zoo_every: int = 2            # every other scene is a zoo scene, the rest house
    clean_every: int = 4          # every fourth scene with exact depth
    apart_every: int = 4          # every fourth scene laid out apart
    min_purity: float = 0.6       # of a piece's seeds on its object, for its pairs to count
    steps: int = 20000
    batch_size: int = 256
    learning_rate: float = 2e-3
    threads: int = 2
    workers: int = 1              # processes rendering scenes (the examples do not depend on it)
    scenes_per_process: int = 20  # scenes rendered in one run (the examples depend on it)
    seed: int = 53                # scenes are drawn from [seed, ...]; the benchmarks use others
    network: PieceGrouperConfig = PieceGrouperConfig(hidden=256)

    @classmethod
    def tiny(cls) -> "GrouperTrainingConfig":
        return cls(scenes=2, validation_scenes=1, steps=20, batch_size=32)


class _RecordingGrouper:
    """Keeps the graphs the segmenter builds and joins nothing."""

    def __init__(self, contact_px: int, reach_cells: int) -> None:
        self.contact_px, self.reach_cells = contact_px, reach_cells
        self.graphs: list[PieceGraph] = []

    def group(self, graph: PieceGraph) -> np.ndarray:
        self.graphs.append(graph)
        return np.arange(int(graph.pieces.max()) + 1 if graph.pieces.size else 1)


def pair_targets(graph: PieceGraph, instances: np.ndarray, min_purity: float) -> tuple[np.ndarray, np.ndarray]:
    """(counted, same) per pair: counted where both pieces lie mostly (min_purity) on one object,
    same where that is the same object."""
    truth = instances.reshape(-1)[graph.seed_index].astype(np.int64)
    if not len(graph.pairs):
        return np.zeros(0, bool), np.zeros(0, bool)
    objects = int(truth.max()) + 1
    pieces = int(graph.pieces.max()) + 1
    tally = np.bincount(graph.pieces.astype(np.int64) * objects + truth, minlength=pieces * objects).reshape(pieces, objects)
    owner = tally.argmax(axis=1)
    purity = tally.max(axis=1) / np.maximum(tally.sum(axis=1), 1)
    clear = (owner > 0) & (purity >= min_purity)
    a, b = graph.pairs[:, 0], graph.pairs[:, 1]
    return clear[a] & clear[b], owner[a] == owner[b]


def render_examples(config: GrouperTrainingConfig, scenes: int, seed_offset: int, progress=None
                    ) -> tuple[np.ndarray, np.ndarray]:
    """(features (M, len(FEATURES)), same (M,)) of the counted pairs of scenes 0 .. scenes - 1,
    rendered in runs (training_scenes.render_in_runs: the pairs do not depend on config.workers)."""
    from hiviscont.perception.training_scenes import render_in_runs

    views = render_in_runs(_render_scenes, config, scenes, seed_offset, progress)
    return (np.concatenate([np.zeros((0, len(FEATURES)), np.float32), *(f for f, _ in views)]),
            np.concatenate([np.zeros(0, bool), *(t for _, t in views)]))


def _render_scenes(config: GrouperTrainingConfig, seed_offset: int, first: int, scenes: int
                   ) -> list[tuple[np.ndarray, np.ndarray]]:
    """(features, same) of each view of scenes first .. first + scenes - 1."""
    from hiviscont.perception.seams import LearnedSeams, shipped_model_dir
    from hiviscont.perception.segmenter import TableSegmenter
    from hiviscont.perception.training_scenes import SceneMix, rendered_views

    recorder = _RecordingGrouper(config.network.contact_px, config.network.reach_cells)
    segmenter = TableSegmenter(seams=LearnedSeams.load(shipped_model_dir()), grouper=recorder)
    mix = SceneMix(config.seed, config.zoo_every, config.clean_every, config.apart_every)
    views = []
    for view in rendered_views(mix, scenes, seed_offset, first=first):
        recorder.graphs.clear()
        segmenter.segment(view.rgb, view.depth, view.intrinsics, view.pose)
        for graph in recorder.graphs:
            counted, same = pair_targets(graph, view.instances, config.min_purity)
            views.append((graph.features[counted], same[counted]))
    return views


def join_scores(grouper: LearnedPieceGrouper, features: np.ndarray, same: np.ndarray) -> dict:
    """Precision and recall of joining (pairs of one object) at the configured threshold."""
    join = grouper.probabilities(features) >= grouper.config.threshold
    hits = int((join & same).sum())
    return {"pairs": int(len(same)), "one_object": int(same.sum()),
            "precision": hits / int(join.sum()) if join.any() else None,
            "recall": hits / int(same.sum()) if same.any() else None,
            "accuracy": float((join == same).mean()) if len(same) else None}


def train(config: GrouperTrainingConfig, out_dir: Path) -> dict:
    """Render, train, score on held-out scenes, save the model and a loss plot to out_dir."""
    from hiviscont.perception.seam_training import render_training_sets

    training, held_out, _, render_seconds = render_training_sets(config, render_examples, "grouper training scenes")
    return fit(config, training, held_out, out_dir, render_seconds)


def fit(config: GrouperTrainingConfig, training: tuple[np.ndarray, np.ndarray],
        held_out: tuple[np.ndarray, np.ndarray], out_dir: Path, render_seconds: float = 0.0) -> dict:
    """Train on (features, same) pairs (render_examples' output), score on the held-out pairs, save
    the model and a loss plot to out_dir. Torch is seeded and threaded from config here, so pairs
    rendered once give the same model whenever they are fitted."""
    import torch

    from hiviscont.perception.seam_training import optimise, plot_losses
    from hiviscont.provenance import source_commit

    out_dir = Path(out_dir)
    started = time.perf_counter()
    torch.manual_seed(config.seed)
    torch.set_num_threads(config.threads)
    (features, same), (held_features, held_same) = training, held_out
    if len(same) == 0 or same.all() or not same.any():
        raise ValueError(f"the training scenes gave {len(same)} pairs, {int(same.sum())} of one object: "
                         "both kinds are needed")
    network = build_network(config.network)
    network.mean.copy_(torch.from_numpy(features.mean(axis=0)))
    network.scale.copy_(torch.from_numpy(np.maximum(features.std(axis=0), 1e-3)))
    criterion = torch.nn.BCEWithLogitsLoss()
    x, y = torch.from_numpy(features), torch.from_numpy(same.astype(np.float32))

    def batch_loss(rng):
        chosen = torch.from_numpy(rng.integers(0, len(y), size=config.batch_size))
        return criterion(network(x[chosen]), y[chosen])

    losses = optimise(network, config, batch_loss, "grouper training steps")
    grouper = LearnedPieceGrouper(network=network, config=config.network)
    metrics = {
        "train_seconds": time.perf_counter() - started,
        "render_seconds": render_seconds,
        "final_loss": float(np.mean(losses[-max(1, len(losses) // 20):])),
        "validation": join_scores(grouper, held_features, held_same),
        "training": join_scores(grouper, features, same),
    }
    grouper.save(out_dir, {"training": {"settings": asdict(config), "commit": source_commit(), "metrics": metrics}})
    plot_losses(out_dir / "training_loss.png", losses, "PieceGrouperNet training", "BCE")
    return metrics
