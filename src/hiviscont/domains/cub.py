"""CUB-200-2011 where a user has it, and its bird taxonomy as a concept hierarchy.

The standard layout (CUB_200_2011/):
    images.txt              <image_id> <relative path under images/>
    classes.txt             <class_id> <class name, e.g. 001.Black_footed_Albatross>
    image_class_labels.txt  <image_id> <class_id>
    bounding_boxes.txt      <image_id> <x> <y> <width> <height>   (pixels, floats)
    train_test_split.txt    <image_id> <1 = train, 0 = test>      (the official split)
    images/<class name>/<file>.jpg

The taxonomy file (we cannot ship eBird's; the user provides one) is tab-separated with a header:
    species<TAB>genus<TAB>family<TAB>order<TAB>class
    001.Black_footed_Albatross<TAB>Phoebastria<TAB>Diomedeidae<TAB>Procellariiformes<TAB>Aves
`species` is the CUB class name, with or without its "001." prefix. Concept names are lower
case with underscores ("black_footed_albatross", "phoebastria", ..., "aves"); concept types are
the ranks, and relations are is_a to every ancestor (the paper follows dense graph propagation).
Lines starting with # are comments.

The paper splits CUB's images 70 / 30 per species (8232 / 3556), not by the official split; both
are available (`image_split` and CubImage.official_train).
"""

from __future__ import annotations

import csv
import re
from dataclasses import dataclass
from pathlib import Path

import cv2
import numpy as np

from hiviscont.domains.hierarchy import Domain, domain_from_taxonomy
from hiviscont.perception.crops import CropPair, crop_pair

TAXONOMY_RANKS = ("species", "genus", "family", "order", "class")


@dataclass(frozen=True)
class CubImage:
    image_id: int
    path: Path
    class_id: int
    class_name: str  # as in classes.txt
    species: str  # the concept name
    bbox_xywh: tuple[float, float, float, float]
    official_train: bool

    @property
    def bbox_xyxy(self) -> tuple[int, int, int, int]:
        x, y, w, h = self.bbox_xywh
        return int(round(x)), int(round(y)), int(round(x + w)), int(round(y + h))

    def load_rgb(self) -> np.ndarray:
        bgr = cv2.imread(str(self.path), cv2.IMREAD_COLOR)
        if bgr is None:
            raise FileNotFoundError(self.path)
        return cv2.cvtColor(bgr, cv2.COLOR_BGR2RGB)


def concept_name(text: str) -> str:
    """'001.Black_footed_Albatross' -> 'black_footed_albatross'; 'Procellariiformes' -> lower."""
    text = re.sub(r"^\d+\.", "", text.strip())
    return re.sub(r"[^0-9a-z]+", "_", text.lower()).strip("_")


def _rows(path: Path) -> list[list[str]]:
    if not path.exists():
        raise FileNotFoundError(f"CUB file missing: {path}")
    rows = []
    for line in path.read_text(encoding="utf-8").splitlines():
        line = line.strip()
        if line:
            rows.append(line.split())
    return rows


def load_cub(root: Path) -> list[CubImage]:
    """Every image of a CUB-200-2011 directory (the folder holding images.txt)."""
    root = Path(root)
    paths = {int(i): p for i, p in _rows(root / "images.txt")}
    classes = {int(i): name for i, name in _rows(root / "classes.txt")}
    labels = {int(i): int(c) for i, c in _rows(root / "image_class_labels.txt")}
    boxes = {int(r[0]): tuple(float(v) for v in r[1:5]) for r in _rows(root / "bounding_boxes.txt")}
    train = {int(i): flag == "1" for i, flag in _rows(root / "train_test_split.txt")}
    images = []
    for image_id in sorted(paths):
        for table, what in ((labels, "image_class_labels"), (boxes, "bounding_boxes"),
                            (train, "train_test_split")):
            if image_id not in table:
                raise ValueError(f"image {image_id} missing from {what}.txt")
        class_id = labels[image_id]
        images.append(CubImage(image_id, root / "images" / paths[image_id], class_id, classes[class_id],
                               concept_name(classes[class_id]), boxes[image_id], train[image_id]))
    return images


def load_taxonomy(path: Path) -> dict[str, dict[str, str]]:
    """species concept -> {genus, family, order, class} concept names."""
    lines = [line for line in Path(path).read_text(encoding="utf-8").splitlines()
             if line.strip() and not line.lstrip().startswith("#")]
    reader = csv.DictReader(lines, delimiter="\t")
    missing = [rank for rank in TAXONOMY_RANKS if rank not in (reader.fieldnames or [])]
    if missing:
        raise ValueError(f"taxonomy {path}: header lacks {missing}; expected {'<TAB>'.join(TAXONOMY_RANKS)}")
    lineages: dict[str, dict[str, str]] = {}
    for number, row in enumerate(reader, start=2):
        species = concept_name(row["species"])
        if species in lineages:
            raise ValueError(f"taxonomy {path}:{number}: species {species} listed twice")
        lineages[species] = {rank: concept_name(row[rank]) for rank in TAXONOMY_RANKS[1:]}
    return lineages


def write_taxonomy(path: Path, lineages: dict[str, dict[str, str]]) -> None:
    lines = ["\t".join(TAXONOMY_RANKS)]
    for species, lineage in lineages.items():
        lines.append("\t".join([species, *(lineage[r] for r in TAXONOMY_RANKS[1:])]))
    Path(path).write_text("\n".join(lines) + "\n", encoding="utf-8")


def cub_domain(taxonomy: dict[str, dict[str, str]], species: list[str] | None = None) -> Domain:
    """The CUB hierarchy (species leaves); `species` restricts it to the classes present."""
    if species is not None:
        unknown = sorted(set(species) - set(taxonomy))
        if unknown:
            raise KeyError(f"species without a taxonomy entry: {unknown[:5]}")
        taxonomy = {s: taxonomy[s] for s in species}
    return domain_from_taxonomy("cub", taxonomy, TAXONOMY_RANKS)


def image_split(images: list[CubImage], train_fraction: float = 0.7, seed: int = 0) -> dict[int, str]:
    """image_id -> 'train' | 'test', 70 / 30 within each species, deterministic by seed."""
    by_species: dict[str, list[int]] = {}
    for image in images:
        by_species.setdefault(image.species, []).append(image.image_id)
    split: dict[int, str] = {}
    for species in sorted(by_species):
        ids = sorted(by_species[species])
        rng = np.random.default_rng([seed, *species.encode()[:16]])
        order = rng.permutation(len(ids))
        n_train = int(round(len(ids) * train_fraction))
        for rank, index in enumerate(order):
            split[ids[index]] = "train" if rank < n_train else "test"
    return split


def cub_object_input(image: CubImage, size: int = 64, padding: float = 0.15) -> CropPair:
    """The learner's input for a CUB bird: the bounding box as the mask, through crop_pair."""
    rgb = image.load_rgb()
    mask = np.zeros(rgb.shape[:2], dtype=bool)
    x0, y0, x1, y1 = image.bbox_xyxy
    h, w = mask.shape
    mask[max(0, y0):min(h, max(y1, y0 + 1)), max(0, x0):min(w, max(x1, x0 + 1))] = True
    if not mask.any():
        raise ValueError(f"CUB image {image.image_id}: bounding box outside the image")
    return crop_pair(rgb, mask, size=size, padding=padding)
