"""Training SeamNet on the project's own renders (`hiviscont train-seams`).

Scenes like the perception benchmark's, from seeds of their own: house blocks or zoo figurines
with clutter props in both areas, most laid out touching, three in four seen through the RGB-D
sensor model (the rest with exact depth). For each view the segmenter computes its height image
and seeds as it does at run time; the target is every object pixel that touches another object
in the simulator's instance masks. The loss (binary cross-entropy, positives weighted by their
rarity) counts seed pixels only: the cut applies to seeds. A held-out set of scenes gives the
boundary precision and recall at the configured threshold.
"""

from __future__ import annotations

import time
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np
from tqdm import tqdm

from hiviscont.perception.seams import (LearnedSeams, SeamNetConfig, boundary_targets, build_network, seam_features,
                                        seed_regions)


@dataclass(frozen=True)
class SeamTrainingConfig:
    scenes: int = 240
    validation_scenes: int = 24
    zoo_every: int = 2            # every other scene is a zoo scene, the rest house
    clean_every: int = 4          # every fourth scene with exact depth
    apart_every: int = 4          # every fourth scene laid out apart (boundaries of lone objects are no seams)
    steps: int = 4000
    batch_size: int = 16
    patch_px: int = 96
    learning_rate: float = 3e-3
    max_positive_weight: float = 20.0
    threads: int = 2
    seed: int = 31                # scenes are drawn from [seed, ...]; the benchmarks use others
    network: SeamNetConfig = SeamNetConfig()

    @classmethod
    def tiny(cls) -> "SeamTrainingConfig":
        return cls(scenes=4, validation_scenes=2, steps=30, batch_size=4, patch_px=64)


@dataclass
class ViewExample:
    features: np.ndarray   # (6, h, w) float16
    target: np.ndarray     # (h, w) bool
    counted: np.ndarray    # (h, w) bool: pixels the loss counts


def render_examples(config: SeamTrainingConfig, scenes: int, seed_offset: int, progress=None) -> list[ViewExample]:
    """Views of `scenes` scenes cut into seed regions (hiviscont.perception.seams.seed_regions)."""
    from hiviscont.perception.segmenter import TableSegmenter
    from hiviscont.perception.training_scenes import SceneMix, rendered_views

    segmenter = TableSegmenter()
    net = config.network
    examples: list[ViewExample] = []
    mix = SceneMix(config.seed, config.zoo_every, config.clean_every, config.apart_every)
    for view in rendered_views(mix, scenes, seed_offset, progress):
        height, seeds = segmenter.heights_and_seeds(view.rgb, view.depth, view.intrinsics, view.pose)
        features, target = seam_features(view.rgb, height, seeds), boundary_targets(view.instances)
        counted = seeds.copy()
        for x0, y0, x1, y1 in seed_regions(seeds, net.min_region_px, net.margin_px):
            examples.append(ViewExample(features[:, y0:y1, x0:x1].astype(np.float16),
                                        target[y0:y1, x0:x1].copy(), counted[y0:y1, x0:x1].copy()))
    return examples


def _patch(example: ViewExample, size: int, rng: np.random.Generator, flip: bool) -> tuple[np.ndarray, ...]:
    """A size x size window of the example (zero-padded where it is smaller), at a random place."""
    _, h, w = example.features.shape
    features = np.zeros((example.features.shape[0], size, size), dtype=np.float32)
    target = np.zeros((size, size), dtype=np.float32)
    counted = np.zeros((size, size), dtype=np.float32)
    y = int(rng.integers(0, max(h - size, 0) + 1))
    x = int(rng.integers(0, max(w - size, 0) + 1))
    ph, pw = min(size, h), min(size, w)
    features[:, :ph, :pw] = example.features[:, y:y + ph, x:x + pw]
    target[:ph, :pw] = example.target[y:y + ph, x:x + pw]
    counted[:ph, :pw] = example.counted[y:y + ph, x:x + pw]
    if flip:  # mirror left-right (the cameras look along image columns, so up-down stays)
        features, target, counted = features[:, :, ::-1], target[:, ::-1], counted[:, ::-1]
    return np.ascontiguousarray(features), np.ascontiguousarray(target), np.ascontiguousarray(counted)


def boundary_scores(seams: LearnedSeams, examples: list[ViewExample]) -> dict:
    """Pixel precision and recall of boundaries on counted pixels, at the configured threshold."""
    import torch

    true_positive = predicted = actual = 0
    with torch.inference_mode():
        for example in examples:
            logits = seams.network(torch.from_numpy(example.features.astype(np.float32))[None])[0, 0]
            cut = torch.sigmoid(logits).numpy() > seams.config.threshold
            counted = example.counted
            true_positive += int((cut & example.target & counted).sum())
            predicted += int((cut & counted).sum())
            actual += int((example.target & counted).sum())
    return {"precision": true_positive / predicted if predicted else None,
            "recall": true_positive / actual if actual else None,
            "boundary_pixels": actual}


def render_training_sets(config, render, description: str) -> tuple[list, list, float, float]:
    """Torch seeded and threaded from config; render(config, scenes, seed_offset, progress) for
    config.scenes training and config.validation_scenes held-out scenes. Returns (training,
    held-out, start time, seconds spent rendering)."""
    import torch

    torch.manual_seed(config.seed)
    torch.set_num_threads(config.threads)
    started = time.perf_counter()
    with tqdm(total=config.scenes + config.validation_scenes, desc=description) as progress:
        examples = render(config, config.scenes, 0, progress)
        held_out = render(config, config.validation_scenes, 1, progress)
    return examples, held_out, started, time.perf_counter() - started


def optimise(network, config, batch_loss, description: str) -> list[float]:
    """config.steps steps of Adam with a one-cycle schedule to config.learning_rate on
    batch_loss(rng) (rng drawn from [config.seed, 2]); the network is left in eval mode. Returns
    the losses."""
    import torch

    optimiser = torch.optim.Adam(network.parameters(), lr=config.learning_rate)
    schedule = torch.optim.lr_scheduler.OneCycleLR(optimiser, max_lr=config.learning_rate, total_steps=config.steps)
    rng = np.random.default_rng([config.seed, 2])
    losses = []
    network.train()
    for _ in tqdm(range(config.steps), desc=description):
        loss = batch_loss(rng)
        optimiser.zero_grad()
        loss.backward()
        optimiser.step()
        schedule.step()
        losses.append(loss.item())
    network.eval()
    return losses


def train(config: SeamTrainingConfig, out_dir: Path) -> dict:
    """Render, train, score on held-out scenes, save the model and a loss plot to out_dir."""
    import torch

    from hiviscont.provenance import source_commit

    out_dir = Path(out_dir)
    examples, held_out, started, render_seconds = render_training_sets(config, render_examples, "seam training scenes")
    if not examples:
        raise ValueError("no seed regions in the training scenes")
    positives = sum(int((e.target & e.counted).sum()) for e in examples)
    counted = sum(int(e.counted.sum()) for e in examples)
    positive_weight = float(np.clip((counted - positives) / max(positives, 1), 1.0, config.max_positive_weight))
    areas = np.array([e.target.size for e in examples], dtype=np.float64)
    pick = areas / areas.sum()

    network = build_network(config.network)
    criterion = torch.nn.BCEWithLogitsLoss(pos_weight=torch.tensor(positive_weight), reduction="none")

    def batch_loss(rng):
        chosen = rng.choice(len(examples), size=config.batch_size, p=pick)
        batch = [_patch(examples[i], config.patch_px, rng, bool(rng.integers(2))) for i in chosen]
        features = torch.from_numpy(np.stack([b[0] for b in batch]))
        target = torch.from_numpy(np.stack([b[1] for b in batch]))
        weight = torch.from_numpy(np.stack([b[2] for b in batch]))
        logits = network(features)[:, 0]
        return (criterion(logits, target) * weight).sum() / weight.sum().clamp(min=1.0)

    losses = optimise(network, config, batch_loss, "seam training steps")
    seams = LearnedSeams(network=network, config=config.network)
    metrics = {
        "train_seconds": time.perf_counter() - started - render_seconds,
        "render_seconds": render_seconds,
        "training_regions": len(examples),
        "validation_regions": len(held_out),
        "positive_weight": positive_weight,
        "final_loss": float(np.mean(losses[-max(1, len(losses) // 20):])),
        "validation": boundary_scores(seams, held_out),
        "training": boundary_scores(seams, examples[: max(1, len(examples) // 4)]),
    }
    settings = asdict(config)
    seams.save(out_dir, {"training": {"settings": settings, "commit": source_commit(), "metrics": metrics}})
    plot_losses(out_dir / "training_loss.png", losses)
    return metrics


def plot_losses(path: Path, losses: list[float], title: str = "SeamNet training", ylabel: str = "weighted BCE") -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    window = max(1, len(losses) // 50)
    smooth = np.convolve(losses, np.ones(window) / window, mode="valid") if len(losses) >= window else losses
    fig, ax = plt.subplots(figsize=(6, 3.5))
    ax.plot(losses, color="tab:blue", alpha=0.3, lw=0.8, label="batch")
    ax.plot(np.arange(len(smooth)) + window - 1, smooth, color="tab:blue", label=f"mean of {window}")
    ax.set_xlabel("step")
    ax.set_ylabel(ylabel)
    ax.set_yscale("log" if min(losses) > 0 and max(losses) / max(min(losses), 1e-9) > 20 else "linear")
    ax.set_title(title)
    ax.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)
