"""Rendered datasets (tiny configs): masks and labels, splits, caching and determinism by seed."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from hiviscont.cli import build_parser
from hiviscont.domains.dataset import (TEST, TRAIN, DatasetConfig, build_dataset, load_dataset,
                                       object_input)
from hiviscont.domains.objects import object_body_xml, object_footprint
from hiviscont.domains.hierarchy import load_domain

TINY = dict(images_per_leaf=2, scenes=3, width=96, height=72, scene_width=128, scene_height=96)
SOME_ZOO = ("giraffe", "zebra", "shark", "blue_flora", "red_short_rectangular_block")


@pytest.fixture(scope="module")
def zoo_subset(tmp_path_factory):
    cache = tmp_path_factory.mktemp("cache")
    return build_dataset(DatasetConfig("zoo", leaves=SOME_ZOO, **TINY), cache_root=cache, progress=False)


def test_every_leaf_has_an_object_model() -> None:
    for name in ("house", "zoo"):
        for leaf in load_domain(name).leaves:
            length, width, height = object_footprint(name, leaf)
            assert 0.005 <= height and max(length, width, height) <= 0.09, leaf
            xml = object_body_xml(name, leaf, "inst7", (0, 0, height / 2))
            assert '<body name="inst7"' in xml and 'name="inst7/' in xml
    with pytest.raises(KeyError):
        object_body_xml("house", "giraffe", "x", (0, 0, 0))


def test_records_masks_and_labels(zoo_subset) -> None:
    ds = zoo_subset
    objects, scenes = ds.object_records(), ds.scene_records()
    assert len(objects) == 2 * len(SOME_ZOO) and len(scenes) == 3
    for record in objects + scenes:
        rgb, masks = record.load_rgb(), record.load_masks()
        assert masks.shape[0] == len(record.objects)
        assert masks.dtype == bool and masks.shape[1:] == rgb.shape[:2]
        for annotation, mask in zip(record.objects, masks):
            assert annotation.leaf in SOME_ZOO
            assert mask.sum() == annotation.area > 0
            x0, y0, x1, y1 = annotation.bbox_xyxy
            assert mask[y0:y1, x0:x1].sum() == mask.sum()
        if record.kind == "scene":
            assert 3 <= len(record.objects) <= 6
            # instance masks do not overlap
            assert (masks.sum(axis=0) <= 1).all()
    crops = object_input(objects[0], 0, size=32)
    assert crops.six_channel().shape == (6, 32, 32)
    assert (crops.object_rgb.reshape(-1, 3).max(axis=1) == 0).any()  # background masked out


def test_image_split_is_disjoint_and_70_30(tmp_path: Path) -> None:
    ds = build_dataset(DatasetConfig("house", images_per_leaf=10, scenes=0, width=64, height=48,
                                     leaves=("green_curve_block", "red_square_tile")),
                       cache_root=tmp_path, progress=False)
    train, test = ds.object_records(TRAIN), ds.object_records(TEST)
    assert {r.id for r in train}.isdisjoint({r.id for r in test})
    for leaf, records in ds.by_leaf().items():
        assert sum(r.split == TRAIN for r in records) == 7
        assert sum(r.split == TEST for r in records) == 3


def test_cache_and_determinism(zoo_subset, tmp_path: Path) -> None:
    config = zoo_subset.config
    again = build_dataset(config, cache_root=tmp_path, progress=False)  # a fresh render elsewhere
    assert again.root != zoo_subset.root
    for a, b in zip(zoo_subset.records, again.records):
        assert a.id == b.id and a.objects == b.objects and a.split == b.split
        assert np.array_equal(a.load_rgb(), b.load_rgb())
        assert np.array_equal(a.load_masks(), b.load_masks())
    # image k of a leaf depends only on (seed, leaf, k): a smaller subset renders the same image
    single = build_dataset(DatasetConfig("zoo", leaves=("zebra",), **{**TINY, "scenes": 0}),
                           cache_root=tmp_path, progress=False)
    zebra = [r for r in zoo_subset.object_records() if r.id == single.records[0].id][0]
    assert np.array_equal(zebra.load_rgb(), single.records[0].load_rgb())
    # another seed gives other images; the cache is reused for the same config
    other = build_dataset(DatasetConfig("zoo", leaves=("zebra",), **{**TINY, "scenes": 0}, seed=1),
                          cache_root=tmp_path, progress=False)
    assert not np.array_equal(other.records[0].load_rgb(), single.records[0].load_rgb())
    loaded = load_dataset(single.root)
    assert loaded.records == single.records
    assert (zoo_subset.root / "grid.png").exists()
    index = json.loads((zoo_subset.root / "index.json").read_text())
    assert index["config_hash"] == config.config_hash()


def test_dataset_command_writes_dataset_json(tmp_path: Path) -> None:
    parser = build_parser()
    out = tmp_path / "out"
    args = parser.parse_args(["dataset", "--domain", "house", "--out", str(out), "--images-per-leaf", "1",
                              "--scenes", "1", "--width", "64", "--height", "48",
                              "--cache", str(tmp_path / "cache"), "--no-progress"])
    assert args.handler(args) == 0
    report = json.loads((out / "dataset.json").read_text())
    assert report["summary"]["concepts"] == 40 and report["summary"]["leaves"] == 31
    assert report["images"]["object_images"] == 31
    assert report["counts"] == {"concepts": 40, "leaves": 31, "images": 31, "scene_images": 1}
    assert [s["name"] for s in report["splits"]] == [f"fold{i}" for i in range(5)] + ["study"]
    assert all(s["n_test_concepts"] == 6 for s in report["splits"])
    assert Path(report["sample_grid"]).exists()


def test_cache_key_ignores_physics_only_attributes() -> None:
    from hiviscont.domains.dataset import _visual_xml

    a = '<geom name="x/body" type="box" size="0.1 0.1 0.1" rgba="1 0 0 1" friction="1 0.02 0.0001" condim="4"/>'
    b = '<geom name="x/body" type="box" size="0.1 0.1 0.1" rgba="1 0 0 1" friction="0.5 0.01 0.0001" condim="6"/>'
    c = '<geom name="x/body" type="box" size="0.1 0.1 0.2" rgba="1 0 0 1" friction="1 0.02 0.0001" condim="4"/>'
    assert _visual_xml(a) == _visual_xml(b) != _visual_xml(c)


def test_workcell_views_face_the_camera_at_the_pick_cameras_angle(tmp_path: Path) -> None:
    from hiviscont.domains.dataset import WORKCELL_DISTANCE_M, WORKCELL_ELEVATION_DEG

    leaves = ("green_curve_block", "red_square_tile")
    plain = DatasetConfig("house", images_per_leaf=4, scenes=0, width=96, height=72, leaves=leaves)
    turned = DatasetConfig("house", images_per_leaf=4, scenes=0, width=96, height=72, leaves=leaves,
                           workcell_views=1.0)
    assert plain.config_hash() != turned.config_hash()
    ds = build_dataset(turned, cache_root=tmp_path, progress=False)
    for record in ds.object_records():
        view = record.camera
        assert WORKCELL_ELEVATION_DEG[0] <= view["elevation_deg"] <= WORKCELL_ELEVATION_DEG[1]
        assert WORKCELL_DISTANCE_M[0] <= view["distance"] <= WORKCELL_DISTANCE_M[1]
        # the object is turned square to the viewing direction, within the few degrees of jitter
        relative = (np.degrees(record.objects[0].yaw) - view["azimuth_deg"]) % 90.0
        assert min(relative, 90.0 - relative) < 15.0, (record.id, relative)
    # without work-cell views the object is turned at random: not all square to the camera
    plain_ds = build_dataset(plain, cache_root=tmp_path, progress=False)
    offsets = [(np.degrees(r.objects[0].yaw) - r.camera["azimuth_deg"]) % 90.0 for r in plain_ds.object_records()]
    assert max(min(o, 90.0 - o) for o in offsets) > 15.0
