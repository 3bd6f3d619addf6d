"""CUB-200-2011 loader and taxonomy format on a tiny fixture in the standard layout."""

from __future__ import annotations

from pathlib import Path

import cv2
import numpy as np
import pytest

from hiviscont.domains.cub import (cub_domain, cub_object_input, image_split, load_cub, load_taxonomy,
                                   write_taxonomy)
from hiviscont.domains.splits import concept_folds, fold_violations

CLASSES = ["001.Black_footed_Albatross", "002.Laysan_Albatross", "003.Sooty_Albatross",
           "004.Groove_billed_Ani"]
TAXONOMY = (
    "# species -> genus, family, order, class\n"
    "species\tgenus\tfamily\torder\tclass\n"
    "001.Black_footed_Albatross\tPhoebastria\tDiomedeidae\tProcellariiformes\tAves\n"
    "002.Laysan_Albatross\tPhoebastria\tDiomedeidae\tProcellariiformes\tAves\n"
    "003.Sooty_Albatross\tPhoebetria\tDiomedeidae\tProcellariiformes\tAves\n"
    "Groove_billed_Ani\tCrotophaga\tCuculidae\tCuculiformes\tAves\n"
)


def make_fixture(root: Path, per_class: int = 5) -> Path:
    cub = root / "CUB_200_2011"
    (cub / "images").mkdir(parents=True)
    images, labels, boxes, split = [], [], [], []
    image_id = 1
    for class_id, name in enumerate(CLASSES, start=1):
        (cub / "images" / name).mkdir()
        for k in range(per_class):
            rel = f"{name}/{name.split('.')[1]}_{k:04d}.jpg"
            rgb = np.full((60, 80, 3), 40 * class_id, np.uint8)
            cv2.rectangle(rgb, (20, 10), (50, 40), (255, 255, 255), -1)
            cv2.imwrite(str(cub / "images" / rel), rgb)
            images.append(f"{image_id} {rel}")
            labels.append(f"{image_id} {class_id}")
            boxes.append(f"{image_id} 20.0 10.0 31.0 31.0")
            split.append(f"{image_id} {1 if k % 2 == 0 else 0}")
            image_id += 1
    (cub / "images.txt").write_text("\n".join(images) + "\n")
    (cub / "classes.txt").write_text("\n".join(f"{i} {n}" for i, n in enumerate(CLASSES, start=1)) + "\n")
    (cub / "image_class_labels.txt").write_text("\n".join(labels) + "\n")
    (cub / "bounding_boxes.txt").write_text("\n".join(boxes) + "\n")
    (cub / "train_test_split.txt").write_text("\n".join(split) + "\n")
    (root / "taxonomy.tsv").write_text(TAXONOMY)
    return cub


def test_cub_loader_and_taxonomy(tmp_path: Path) -> None:
    cub = make_fixture(tmp_path)
    images = load_cub(cub)
    assert len(images) == 20
    first = images[0]
    assert first.species == "black_footed_albatross" and first.class_id == 1
    assert first.bbox_xyxy == (20, 10, 51, 41)
    assert sum(i.official_train for i in images) == 12
    assert first.load_rgb().shape == (60, 80, 3)

    taxonomy = load_taxonomy(tmp_path / "taxonomy.tsv")
    assert taxonomy["groove_billed_ani"]["family"] == "cuculidae"
    domain = cub_domain(taxonomy)
    # 4 species + 3 genera + 2 families + 2 orders + 1 class
    assert len(domain.concepts) == 12 and len(domain.leaves) == 4
    assert domain.concept_type("phoebastria") == "genus"
    assert domain.concept_type("aves") == "class"
    assert [r.target for r in domain.relations_of("laysan_albatross")] == [
        "phoebastria", "diomedeidae", "procellariiformes", "aves"]
    assert domain.depth("aves") == 0 and domain.depth("sooty_albatross") == 4
    assert set(domain.leaves_of("diomedeidae")) == {"black_footed_albatross", "laysan_albatross",
                                                   "sooty_albatross"}

    # round trip of the taxonomy format
    write_taxonomy(tmp_path / "again.tsv", taxonomy)
    assert load_taxonomy(tmp_path / "again.tsv") == taxonomy

    split = image_split(images, train_fraction=0.6, seed=0)
    for species in {i.species for i in images}:
        ids = [i.image_id for i in images if i.species == species]
        assert sum(split[i] == "train" for i in ids) == 3
    assert split == image_split(images, train_fraction=0.6, seed=0)

    crops = cub_object_input(first, size=32)
    assert crops.six_channel().shape == (6, 32, 32)
    assert crops.object_rgb.max() == 255  # the white box is inside the mask

    for fold in concept_folds(domain, n_folds=2, test_size=2, seed=0):
        assert fold_violations(domain, fold) == []


def test_cub_errors_name_the_problem(tmp_path: Path) -> None:
    cub = make_fixture(tmp_path)
    (cub / "bounding_boxes.txt").unlink()
    with pytest.raises(FileNotFoundError, match="bounding_boxes"):
        load_cub(cub)
    (tmp_path / "bad.tsv").write_text("species\tgenus\n001.X\tY\n")
    with pytest.raises(ValueError, match="header"):
        load_taxonomy(tmp_path / "bad.tsv")


def test_dataset_command_for_cub(tmp_path: Path) -> None:
    import json

    from hiviscont.cli import build_parser

    cub = make_fixture(tmp_path)
    out = tmp_path / "out"
    parser = build_parser()
    args = parser.parse_args(["dataset", "--domain", "cub", "--out", str(out), "--cub-root", str(cub),
                              "--taxonomy", str(tmp_path / "taxonomy.tsv")])
    assert args.handler(args) == 0
    report = json.loads((out / "dataset.json").read_text())
    assert report["summary"]["concepts"] == 12 and len(report["leaves"]) == 4
    assert report["images"]["total"] == 20
    assert report["images"]["train"] + report["images"]["test"] == 20
    assert len(report["splits"]) == 5
    # a missing taxonomy is an error message, not a crash
    args = parser.parse_args(["dataset", "--domain", "cub", "--out", str(out), "--cub-root", str(cub)])
    assert args.handler(args) == 2


def test_shipped_taxonomy_example_parses() -> None:
    from hiviscont.paths import sim_assets_dir

    taxonomy = load_taxonomy(sim_assets_dir() / "domains" / "cub_taxonomy_example.tsv")
    domain = cub_domain(taxonomy)
    assert len(domain.leaves) == 20
    assert domain.concept_type("passeriformes") == "order"
    assert set(domain.leaves_of("icteridae")) == {"brewer_blackbird", "red_winged_blackbird",
                                                 "rusty_blackbird", "yellow_headed_blackbird", "bobolink"}
