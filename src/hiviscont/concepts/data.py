"""The images and splits concept learning trains and evaluates on.

Source "rendered": hiviscont.domains.dataset (MuJoCo renders with GT masks, the domains engineer's
splits) when importable; "synthetic": procedural stand-ins (hiviscont.concepts.synthetic) with our own
splits (70/30 images per leaf, five concept folds of leaves). "auto" prefers rendered.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from hiviscont.concepts.graph import ConceptGraph, load_graph
from hiviscont.concepts.synthetic import render_leaf_images

IMAGES_PER_LEAF = 10
TRAIN_IMAGES_PER_LEAF = 7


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


def _rendered(domain: str, image_size: int, seed: int) -> DomainData | None:
    try:
        from hiviscont.domains import dataset as rendered  # type: ignore
    except ImportError:
        return None
    loader = getattr(rendered, "concept_learning_data", None)
    if loader is None:
        return None
    return loader(domain, image_size=image_size, seed=seed)  # contract to agree with domains


def synthetic_data(domain: str, image_size: int, seed: int = 0, per_leaf: int = IMAGES_PER_LEAF,
                   train_per_leaf: int = TRAIN_IMAGES_PER_LEAF) -> DomainData:
    graph = load_graph(domain)
    images, labels = render_leaf_images(graph.leaves, per_leaf, image_size, seed)
    train_idx = [i for i in range(len(labels)) if i % per_leaf < train_per_leaf]
    test_idx = [i for i in range(len(labels)) if i % per_leaf >= train_per_leaf]
    all_images = ObjectImages(images, labels)
    return DomainData(graph, all_images.subset(train_idx), all_images.subset(test_idx),
                      concept_folds(graph, 5, seed), "synthetic")


def load_domain_data(domain: str, image_size: int, seed: int = 0, source: str = "auto") -> DomainData:
    if source in ("auto", "rendered"):
        data = _rendered(domain, image_size, seed)
        if data is not None:
            return data
        if source == "rendered":
            raise RuntimeError("rendered datasets (hiviscont.domains.dataset) are not available yet")
    return synthetic_data(domain, image_size, seed)
