"""The images and splits concept learning trains and evaluates on.

Source "rendered": hiviscont.domains.dataset (MuJoCo renders with GT masks, the domains engineer's
splits); "synthetic": procedural stand-ins (hiviscont.concepts.synthetic) with our own
splits (70/30 images per leaf, five concept folds of leaves). "auto" uses rendered when it is cached.

Two seeds: `seed` (the training seed, config.seed) draws the synthetic images, `fold_seed` chooses the
concept partition alone. The image split never depends on fold_seed. Fold seeds 0, 1 and 2 are the
reported partitions, fold seeds >= 100 the development ones (`fold_seed_kind`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from hiviscont.concepts.graph import ConceptGraph, load_graph
from hiviscont.concepts.synthetic import render_leaf_images

IMAGES_PER_LEAF = 10
TRAIN_IMAGES_PER_LEAF = 7
REPORTED_FOLD_SEEDS = (0, 1, 2)
DEVELOPMENT_FOLD_SEEDS_FROM = 100


def fold_seed_kind(fold_seed: int) -> str:
    """"reported" (the partitions results are reported on: 0-2), "development" (>= 100: for choosing
    anything), else "other"."""
    if fold_seed in REPORTED_FOLD_SEEDS:
        return "reported"
    if fold_seed >= DEVELOPMENT_FOLD_SEEDS_FROM:
        return "development"
    return "other"


@dataclass
class ObjectImages:
    images: np.ndarray  # (N, 6, S, S) float32 six-channel crops
    leaves: list[str]

    def __len__(self) -> int:
        return len(self.leaves)

    def subset(self, keep: list[int]) -> "ObjectImages":
        return ObjectImages(self.images[keep], [self.leaves[i] for i in keep])


@dataclass
class Fold:
    train_concepts: list[str]
    test_concepts: list[str]


@dataclass
class DomainData:
    graph: ConceptGraph
    train: ObjectImages  # images any phase of training may see
    test: ObjectImages   # images only evaluation sees
    folds: list[Fold]
    source: str


def concept_folds(graph: ConceptGraph, count: int = 5, seed: int = 0) -> list[Fold]:
    """Five 80/20 folds over concepts; a test concept's leaves are test concepts too."""
    rng = np.random.default_rng(seed)
    leaves = list(graph.leaves)
    rng.shuffle(leaves)
    groups = [sorted(leaves[i::count]) for i in range(count)]
    folds = []
    for group in groups:
        test = set(group)
        folds.append(Fold([c for c in graph.concepts if c not in test], [c for c in graph.concepts if c in test]))
    return folds


def rendered_available(domain: str, images_per_leaf: int = IMAGES_PER_LEAF, workcell_views: float = 0.0,
                       sensor_colour: bool = False) -> bool:
    """True when the rendered dataset is importable and already in the cache (no render needed)."""
    try:
        from hiviscont.domains.dataset import DatasetConfig, dataset_dir
    except ImportError:
        return False
    return (dataset_dir(DatasetConfig(domain, images_per_leaf=images_per_leaf, workcell_views=workcell_views,
                                      sensor_colour=sensor_colour))
            / "index.json").exists()


def rendered_data(domain: str, image_size: int, seed: int = 0, progress: bool = True,
                  images_per_leaf: int = IMAGES_PER_LEAF, workcell_views: float = 0.0,
                  fold_seed: int = 0, sensor_colour: bool = False) -> DomainData:
    """The MuJoCo renders of hiviscont.domains.dataset (rendered on first use, then cached), with the
    domains engineer's image splits (70/30 per leaf) and hierarchy-respecting concept folds drawn
    with `fold_seed` (the renders and their split do not depend on either seed)."""
    from hiviscont.domains.dataset import DatasetConfig, build_dataset, object_input
    from hiviscont.domains.splits import concept_folds as domain_folds

    dataset = build_dataset(DatasetConfig(domain, images_per_leaf=images_per_leaf, workcell_views=workcell_views,
                                          sensor_colour=sensor_colour),
                            progress=progress)
    graph = load_graph(domain)
    parts: dict[str, tuple[list[np.ndarray], list[str]]] = {"train": ([], []), "test": ([], [])}
    for record in dataset.object_records():
        images, leaves = parts[record.split]
        images.append(object_input(record, 0, size=image_size).six_channel())
        leaves.append(record.objects[0].leaf)
    folds = [Fold(list(f.train_concepts), list(f.test_concepts))
             for f in domain_folds(dataset.domain, n_folds=5, seed=fold_seed)]
    return DomainData(graph, ObjectImages(np.stack(parts["train"][0]), parts["train"][1]),
                      ObjectImages(np.stack(parts["test"][0]), parts["test"][1]), folds, "rendered")


def synthetic_data(domain: str, image_size: int, seed: int = 0, per_leaf: int = IMAGES_PER_LEAF,
                   train_per_leaf: int = TRAIN_IMAGES_PER_LEAF, fold_seed: int = 0) -> DomainData:
    """Procedural images drawn with `seed`, split by index (7 train / 3 test per leaf), and concept
    folds drawn with `fold_seed`."""
    graph = load_graph(domain)
    images, labels = render_leaf_images(graph.leaves, per_leaf, image_size, seed)
    train_idx = [i for i in range(len(labels)) if i % per_leaf < train_per_leaf]
    test_idx = [i for i in range(len(labels)) if i % per_leaf >= train_per_leaf]
    all_images = ObjectImages(images, labels)
    return DomainData(graph, all_images.subset(train_idx), all_images.subset(test_idx),
                      concept_folds(graph, 5, fold_seed), "synthetic")


def load_domain_data(domain: str, image_size: int, seed: int = 0, source: str = "auto",
                     images_per_leaf: int = IMAGES_PER_LEAF, workcell_views: float = 0.0,
                     fold_seed: int = 0, sensor_colour: bool = False) -> DomainData:
    """auto: the rendered dataset when it is already cached, else the synthetic stand-in.

    seed is the training seed (synthetic images); fold_seed chooses the concept partition.

    images_per_leaf applies to the renders (split 70/30 per leaf); the synthetic stand-in keeps its
    fixed 10 (7 train / 3 test) because it only serves tests."""
    if source == "rendered" or (source == "auto" and rendered_available(domain, images_per_leaf, workcell_views,
                                                                         sensor_colour)):
        return rendered_data(domain, image_size, seed, images_per_leaf=images_per_leaf, workcell_views=workcell_views,
                             fold_seed=fold_seed, sensor_colour=sensor_colour)
    if source not in ("auto", "synthetic"):
        raise ValueError(f"unknown data source {source!r}; expected auto, rendered or synthetic")
    return synthetic_data(domain, image_size, seed, fold_seed=fold_seed)
