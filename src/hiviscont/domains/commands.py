"""`hiviscont dataset`: render (or reuse) a domain's dataset and describe it in DIR/dataset.json."""

from __future__ import annotations

import argparse
import json
import os
import shutil
from pathlib import Path

from hiviscont.domains.dataset import TEST, TRAIN, DatasetConfig, RenderedDataset, build_dataset
from hiviscont.domains.hierarchy import Domain
from hiviscont.domains.splits import all_splits


def _write_json(path: Path, payload: dict) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_suffix(path.suffix + ".tmp")
    tmp.write_text(json.dumps(payload, indent=2) + "\n")
    os.replace(tmp, path)


def _splits_json(domain: Domain, folds, image_counts: dict | None = None) -> list[dict]:
    out = []
    for fold in folds:
        entry = fold.to_json()
        entry["n_train_concepts"] = len(fold.train_concepts)
        entry["n_test_concepts"] = len(fold.test_concepts)
        entry["test_non_leaves"] = [c for c in fold.test_concepts if not domain.is_leaf(c)]
        out.append(entry)
    return out


def describe_dataset(dataset: RenderedDataset, grid_copy: Path | None, seed: int) -> dict:
    domain = dataset.domain
    objects = dataset.object_records()
    scenes = dataset.scene_records()
    per_leaf = {leaf: len(records) for leaf, records in dataset.by_leaf().items()}
    folds = all_splits(domain, seed=seed)
    return {
        "domain": domain.name,
        "summary": domain.summary(),
        "counts": {"concepts": len(domain.concepts), "leaves": len(domain.leaves),
                   "images": len(objects), "scene_images": len(scenes)},
        "concepts": domain.to_json()["concepts"],
        "leaves": list(domain.leaves),
        "relations": [r.to_json() for r in domain.relations],
        "images": {
            "object_images": len(objects),
            "object_train": sum(r.split == TRAIN for r in objects),
            "object_test": sum(r.split == TEST for r in objects),
            "scene_images": len(scenes),
            "scene_train": sum(r.split == TRAIN for r in scenes),
            "scene_test": sum(r.split == TEST for r in scenes),
            "per_leaf": per_leaf,
            "resolution": [dataset.config.width, dataset.config.height],
            "scene_resolution": [dataset.config.scene_width, dataset.config.scene_height],
        },
        "splits": _splits_json(domain, folds),
        "config": dataset.config.to_json(),
        "config_hash": dataset.config.config_hash(),
        "cache_dir": str(dataset.root),
        "render_seconds": round(dataset.render_seconds, 2),
        "sample_grid": str(grid_copy) if grid_copy else str(dataset.grid_path),
    }


def _cub(args: argparse.Namespace, out: Path) -> int:
    from hiviscont.domains.cub import cub_domain, image_split, load_cub, load_taxonomy
    from hiviscont.domains.splits import concept_folds

    if not args.cub_root or not args.taxonomy:
        print("dataset --domain cub needs --cub-root (the folder with images.txt) and --taxonomy (TSV)")
        return 2
    try:
        images = load_cub(Path(args.cub_root))
        taxonomy = load_taxonomy(Path(args.taxonomy))
        domain = cub_domain(taxonomy, sorted({i.species for i in images}))
    except (FileNotFoundError, ValueError, KeyError) as error:
        print(f"dataset: cannot read CUB: {error}")
        return 1
    split = image_split(images, seed=args.seed)
    folds = concept_folds(domain, seed=args.seed)
    payload = {"domain": "cub", "summary": domain.summary(), "concepts": domain.to_json()["concepts"],
               "leaves": list(domain.leaves),
               "images": {"total": len(images), "train": sum(s == TRAIN for s in split.values()),
                          "test": sum(s == TEST for s in split.values()),
                          "official_train": sum(i.official_train for i in images)},
               "splits": _splits_json(domain, folds), "cub_root": str(args.cub_root),
               "sample_grid": None}
    _write_json(out / "dataset.json", payload)
    print(f"dataset cub: {len(domain.concepts)} concepts, {len(domain.leaves)} species, "
          f"{len(images)} images -> {out / 'dataset.json'}")
    return 0


def _run(args: argparse.Namespace) -> int:
    out = Path(args.out)
    if args.domain == "cub":
        return _cub(args, out)
    config = DatasetConfig(args.domain, images_per_leaf=args.images_per_leaf, scenes=args.scenes,
                           width=args.width, height=args.height, seed=args.seed,
                           workcell_views=args.workcell_views)
    cache_root = Path(args.cache) if args.cache else None
    dataset = build_dataset(config, cache_root=cache_root, progress=not args.no_progress, force=args.force)
    out.mkdir(parents=True, exist_ok=True)
    grid_copy = out / f"{args.domain}_grid.png"
    shutil.copyfile(dataset.grid_path, grid_copy)
    payload = describe_dataset(dataset, grid_copy, args.seed)
    _write_json(out / "dataset.json", payload)
    images = payload["images"]
    print(f"dataset {args.domain}: {payload['summary']['concepts']} concepts, "
          f"{payload['summary']['leaves']} leaves, {images['object_images']} object images "
          f"({images['object_train']} train / {images['object_test']} test), "
          f"{images['scene_images']} scenes; cache {dataset.root}; -> {out / 'dataset.json'}")
    return 0


def register(subparsers) -> None:
    parser = subparsers.add_parser("dataset", help="render a domain dataset (cached) and write DIR/dataset.json")
    parser.add_argument("--domain", required=True, choices=("house", "zoo", "cub"))
    parser.add_argument("--out", required=True, help="output directory for dataset.json and the grid")
    parser.add_argument("--images-per-leaf", type=int, default=10)
    parser.add_argument("--scenes", type=int, default=60, help="multi-object scene images")
    parser.add_argument("--width", type=int, default=320)
    parser.add_argument("--height", type=int, default=240)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--workcell-views", type=float, default=0.0,
                        help="fraction of object images seen as the pick camera sees the inventory (fast/paper: 0.5)")
    parser.add_argument("--cache", default=None, help="cache root (default: data_dir()/datasets)")
    parser.add_argument("--force", action="store_true", help="render again even if cached")
    parser.add_argument("--no-progress", action="store_true")
    parser.add_argument("--cub-root", default=None, help="CUB_200_2011 folder (with images.txt)")
    parser.add_argument("--taxonomy", default=None, help="species->genus/family/order/class TSV")
    parser.set_defaults(handler=_run)
