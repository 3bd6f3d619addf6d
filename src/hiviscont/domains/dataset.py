"""Rendered image datasets of the house and zoo domains, with ground-truth masks and leaf labels.

For every leaf, `images_per_leaf` object-centric images (10 in the paper: house 310, zoo 280),
each a single object on the table with its own pose, yaw, position, lighting and camera
viewpoint (oblique, like the robot's cameras, so heights show); plus multi-object scene images
(3-6 objects) for exist / filter / count questions. Masks come from MuJoCo's segmentation render.

On disk (cached under data_dir()/datasets/<domain>/<config hash>/):
    index.json                 config, records (objects with leaf, bbox, area, pose), splits
    images/<id>.png            RGB
    masks/<id>.npz             `masks`: bool (N, H, W) in object order (allow_pickle=False)
    grid.png                   sample grid, one tile per leaf
The hash covers the config, the renderer version and the MJCF of every object type, so a change
to a block or a figurine renders afresh. Images are deterministic: image k of leaf L depends only
on (seed, L, k), so a subset of leaves renders exactly the same images as the full set.

Image splits: 70 / 30 train / test per leaf (house 217 / 93, zoo 196 / 84), scenes 70 / 30.
Learners take an object's input with `object_input(record, i, size)`, which uses THE crop
function (hiviscont.perception.crops.crop_pair).
"""

from __future__ import annotations

import hashlib
import json
import os
import re
import shutil
import time
import zlib
from dataclasses import asdict, dataclass, field
from functools import cached_property
from pathlib import Path

import cv2
import numpy as np
from tqdm import tqdm

from hiviscont.domains.hierarchy import Domain, load_domain
from hiviscont.domains.objects import object_body_xml, object_footprint
from hiviscont.domains.render import (FOVY_DEG, CameraView, Lighting, PlacedObject, RenderContext,
                                      SceneRenderer, resting_position)
from hiviscont.paths import data_dir
from hiviscont.perception.crops import CropPair, bbox_of_mask, crop_pair

RENDER_VERSION = 4  # bump when sampling or the render scene changes
OBJECT_KIND, SCENE_KIND = "object", "scene"
TRAIN, TEST = "train", "test"
SCENE_SEED_OFFSET = 1_000_003


@dataclass(frozen=True)
class DatasetConfig:
    domain: str
    images_per_leaf: int = 10
    scenes: int = 60
    scene_objects: tuple[int, int] = (3, 6)
    width: int = 320
    height: int = 240
    scene_width: int = 480
    scene_height: int = 360
    seed: int = 0
    train_fraction: float = 0.7
    leaves: tuple[str, ...] | None = None  # a subset (tests); None = every leaf of the domain
    # Fraction of object images seen as the work cell's pick camera sees its inventory: about 47
    # degrees down, at its pixel scale, the object turned square to the camera (the inventory grid
    # turns every object by 0 or 90 degrees), so that a curve block is often seen end-on as
    # a striped box. Random views alone rarely show that, and the study's recognition failed on it.
    workcell_views: float = 0.0
    # Colour as the work cell's simulated RGB-D camera delivers it (robot.sensor_model): per-image
    # exposure and white balance, shot and read noise. The masks stay the renderer's.
    sensor_colour: bool = False

    def to_json(self) -> dict:
        data = asdict(self)
        data["scene_objects"] = list(self.scene_objects)
        data["leaves"] = list(self.leaves) if self.leaves is not None else None
        return data

    @staticmethod
    def from_json(data: dict) -> "DatasetConfig":
        data = dict(data)
        data["scene_objects"] = tuple(data["scene_objects"])
        data["leaves"] = tuple(data["leaves"]) if data.get("leaves") is not None else None
        return DatasetConfig(**data)

    def leaf_list(self) -> tuple[str, ...]:
        domain = load_domain(self.domain)
        if self.leaves is None:
            return domain.leaves
        unknown = [leaf for leaf in self.leaves if leaf not in domain.leaves]
        if unknown:
            raise KeyError(f"not leaves of {self.domain}: {unknown}")
        return tuple(self.leaves)

    def config_hash(self) -> str:
        """Config + renderer version + every object's MJCF: a new hash when anything visible changes."""
        digest = hashlib.sha256()
        described = self.to_json()
        for key in ("workcell_views", "sensor_colour"):
            if not described[key]:
                del described[key]  # caches rendered before the field existed stay valid
        digest.update(json.dumps(described, sort_keys=True).encode())
        digest.update(f"render-v{RENDER_VERSION}".encode())
        for leaf in load_domain(self.domain).leaves:
            digest.update(_visual_xml(object_body_xml(self.domain, leaf, "x", (0, 0, 0))).encode())
        return digest.hexdigest()[:12]


# Contact and inertia attributes do not change a render: a physics tweak keeps the cache.
_PHYSICS_ATTRIBUTES = re.compile(
    r'\s(?:friction|condim|solref|solimp|density|mass|contype|conaffinity|margin|gap|priority)="[^"]*"')


def _visual_xml(xml: str) -> str:
    return _PHYSICS_ATTRIBUTES.sub("", xml)


@dataclass(frozen=True)
class ObjectAnnotation:
    leaf: str
    bbox_xyxy: tuple[int, int, int, int]
    area: int  # visible pixels
    position: tuple[float, float, float]
    yaw: float

    def to_json(self) -> dict:
        return {"leaf": self.leaf, "bbox_xyxy": list(self.bbox_xyxy), "area": self.area,
                "position": list(self.position), "yaw": self.yaw}

    @staticmethod
    def from_json(data: dict) -> "ObjectAnnotation":
        return ObjectAnnotation(str(data["leaf"]), tuple(int(v) for v in data["bbox_xyxy"]),
                                int(data["area"]), tuple(float(v) for v in data["position"]),
                                float(data["yaw"]))


@dataclass(frozen=True)
class ImageRecord:
    id: str
    kind: str  # object | scene
    image_path: Path
    mask_path: Path
    objects: tuple[ObjectAnnotation, ...]
    split: str  # train | test
    camera: dict = field(default_factory=dict)
    lighting: dict = field(default_factory=dict)

    @property
    def leaves(self) -> tuple[str, ...]:
        return tuple(o.leaf for o in self.objects)

    def load_rgb(self) -> np.ndarray:
        bgr = cv2.imread(str(self.image_path), cv2.IMREAD_COLOR)
        if bgr is None:
            raise FileNotFoundError(self.image_path)
        return cv2.cvtColor(bgr, cv2.COLOR_BGR2RGB)

    def load_masks(self) -> np.ndarray:
        with np.load(self.mask_path, allow_pickle=False) as data:
            return data["masks"].astype(bool)

    def to_json(self, root: Path) -> dict:
        return {"id": self.id, "kind": self.kind,
                "image": str(self.image_path.relative_to(root)),
                "masks": str(self.mask_path.relative_to(root)),
                "objects": [o.to_json() for o in self.objects], "split": self.split,
                "camera": self.camera, "lighting": self.lighting}

    @staticmethod
    def from_json(data: dict, root: Path) -> "ImageRecord":
        return ImageRecord(str(data["id"]), str(data["kind"]), root / data["image"], root / data["masks"],
                           tuple(ObjectAnnotation.from_json(o) for o in data["objects"]),
                           str(data["split"]), dict(data.get("camera", {})), dict(data.get("lighting", {})))


@dataclass(frozen=True)
class RenderedDataset:
    config: DatasetConfig
    root: Path
    records: tuple[ImageRecord, ...]
    render_seconds: float = 0.0

    @cached_property
    def domain(self) -> Domain:
        return load_domain(self.config.domain)

    @property
    def grid_path(self) -> Path:
        return self.root / "grid.png"

    def object_records(self, split: str | None = None, leaves=None) -> list[ImageRecord]:
        wanted = set(leaves) if leaves is not None else None
        return [r for r in self.records if r.kind == OBJECT_KIND and (split is None or r.split == split)
                and (wanted is None or r.objects[0].leaf in wanted)]

    def scene_records(self, split: str | None = None) -> list[ImageRecord]:
        return [r for r in self.records if r.kind == SCENE_KIND and (split is None or r.split == split)]

    def by_leaf(self, split: str | None = None) -> dict[str, list[ImageRecord]]:
        out: dict[str, list[ImageRecord]] = {leaf: [] for leaf in self.config.leaf_list()}
        for record in self.object_records(split):
            out[record.objects[0].leaf].append(record)
        return out

    @cached_property
    def _by_id(self) -> dict[str, ImageRecord]:
        return {r.id: r for r in self.records}

    def record(self, record_id: str) -> ImageRecord:
        try:
            return self._by_id[record_id]
        except KeyError:
            raise KeyError(f"no image {record_id!r} in the {self.config.domain} dataset") from None


def object_input(record: ImageRecord, object_index: int = 0, size: int = 64,
                 padding: float = 0.15) -> CropPair:
    """The learner's input for one object of an image: THE crop pair (object masked + context)."""
    rgb = record.load_rgb()
    masks = record.load_masks()
    if not 0 <= object_index < len(masks):
        raise IndexError(f"{record.id} has {len(masks)} objects, not {object_index + 1}")
    return crop_pair(rgb, masks[object_index], size=size, padding=padding)


# ------------------------------------------------------------------ sampling
def _leaf_seed(config: DatasetConfig, leaf: str, index: int) -> np.random.Generator:
    return np.random.default_rng([config.seed, zlib.crc32(leaf.encode()), index])


def _lighting(rng: np.random.Generator) -> Lighting:
    azimuth = rng.uniform(0, 2 * np.pi)
    elevation = np.radians(rng.uniform(55, 85))  # grazing light gives shadow acne
    direction = (-np.cos(elevation) * np.cos(azimuth), -np.cos(elevation) * np.sin(azimuth), -np.sin(elevation))
    warm = rng.uniform(-0.06, 0.06)
    # total light stays below ~1.2 so light colours (wood) do not clip to white-yellow
    return Lighting(tuple(float(v) for v in direction), float(rng.uniform(0.45, 0.75)),
                    float(rng.uniform(0.1, 0.25)), float(rng.uniform(0.12, 0.28)),
                    (1.0 + warm, 1.0, 1.0 - warm))


def _inside(mask: np.ndarray, margin: int) -> bool:
    if not mask.any():
        return False
    x0, y0, x1, y1 = bbox_of_mask(mask)
    h, w = mask.shape
    return x0 >= margin and y0 >= margin and x1 <= w - margin and y1 <= h - margin


def _annotations(objects: list[PlacedObject], masks: np.ndarray) -> tuple[ObjectAnnotation, ...]:
    return tuple(ObjectAnnotation(o.leaf, bbox_of_mask(m), int(m.sum()), o.position, o.yaw)
                 for o, m in zip(objects, masks))


def _render_object_image(config: DatasetConfig, leaf: str, index: int, renderer: SceneRenderer):
    """Image `index` of `leaf`, drawn only from (seed, leaf, index); `renderer` holds one `leaf`."""
    rng = _leaf_seed(config, leaf, index)
    length, width, height = object_footprint(config.domain, leaf)
    placed = PlacedObject(leaf, resting_position(config.domain, leaf, *rng.uniform(-0.03, 0.03, 2)),
                          float(rng.uniform(0, 2 * np.pi)))
    lighting = _lighting(rng)
    extent = float(np.linalg.norm([length, width, height]))
    # a generator of its own: images of configurations without work-cell views stay as they were
    workcell_rng = np.random.default_rng([config.seed, zlib.crc32(leaf.encode()), index, 17])
    renderer.set_lighting(lighting)
    if workcell_rng.random() < config.workcell_views:
        view, turned = _workcell_view(placed, workcell_rng)
        renderer.move_object(0, turned)
        rgb, masks = renderer.render(view)
        if _inside(masks[0], margin=3):
            return rgb, masks, [turned], view, lighting
    renderer.move_object(0, placed)
    for attempt in range(12):
        # object extent / view height: from about the robot pick camera's scale (a 3 cm cube is
        # ~30 px of its 480) up to close-ups, so crops are sometimes upsampled, sometimes not
        fill = rng.uniform(0.25, 0.6) * (0.85 ** attempt)
        distance = max(0.1, extent / (2 * np.tan(np.radians(FOVY_DEG) / 2)) / fill)
        view = CameraView(
            lookat=(placed.position[0] + float(rng.normal(0, 0.004)),
                    placed.position[1] + float(rng.normal(0, 0.004)), placed.position[2]),
            distance=float(distance), azimuth_deg=float(rng.uniform(0, 360)),
            elevation_deg=float(rng.uniform(-75, -30)))
        rgb, masks = renderer.render(view)
        if _inside(masks[0], margin=3):
            return rgb, masks, [placed], view, lighting
    raise RuntimeError(f"could not frame {leaf} image {index} inside the view")


# The pick camera (robot/world.py): 0.54 m from the pick area's centre, 47 degrees down, 640 x 480
# at a 45-degree field of view; the object images are 320 x 240, so half the distance gives the same
# pixels per metre. Elevation and distance spread over where the inventory lies in the pick area.
WORKCELL_ELEVATION_DEG = (-56.0, -38.0)
WORKCELL_DISTANCE_M = (0.23, 0.32)


def _workcell_view(placed: PlacedObject, rng: np.random.Generator) -> tuple[CameraView, PlacedObject]:
    azimuth = float(rng.uniform(0, 360))
    # square to the camera, as the inventory grid lays objects out, within a few degrees
    yaw = np.radians(azimuth) + int(rng.integers(4)) * np.pi / 2 + float(rng.normal(0, np.radians(4)))
    turned = PlacedObject(placed.leaf, placed.position, float(yaw % (2 * np.pi)))
    view = CameraView(lookat=(placed.position[0] + float(rng.normal(0, 0.006)),
                              placed.position[1] + float(rng.normal(0, 0.006)), placed.position[2]),
                      distance=float(rng.uniform(*WORKCELL_DISTANCE_M)), azimuth_deg=azimuth,
                      elevation_deg=float(rng.uniform(*WORKCELL_ELEVATION_DEG)))
    return view, turned


def _scene_leaves(rng: np.random.Generator, leaves: tuple[str, ...], count: int) -> list[str]:
    chosen = list(rng.choice(leaves, size=count, replace=True))
    if count >= 2 and rng.uniform() < 0.4:  # deliberate duplicates make count questions non-trivial
        chosen[-1] = chosen[0]
    return [str(leaf) for leaf in chosen]


def _render_scene_image(config: DatasetConfig, index: int, leaves: tuple[str, ...],
                        context: RenderContext):
    rng = np.random.default_rng([config.seed, SCENE_SEED_OFFSET, index])
    lo, hi = config.scene_objects
    # every object keeps a usable crop: 60 visible pixels at 480 x 360, in proportion otherwise
    min_area = max(6.0, 60.0 * config.scene_width * config.scene_height / (480 * 360))
    for attempt in range(20):
        count = int(rng.integers(lo, hi + 1))
        chosen = _scene_leaves(rng, leaves, count)
        placed: list[PlacedObject] = []
        for leaf in chosen:
            length, width, _ = object_footprint(config.domain, leaf)
            radius = 0.5 * float(np.hypot(length, width))
            for _ in range(200):
                x, y = rng.uniform(-0.11, 0.11), rng.uniform(-0.08, 0.08)
                ok = all(np.hypot(x - p.position[0], y - p.position[1]) >
                         radius + 0.5 * np.hypot(*object_footprint(config.domain, p.leaf)[:2]) + 0.012
                         for p in placed)
                if ok:
                    placed.append(PlacedObject(leaf, resting_position(config.domain, leaf, x, y),
                                               float(rng.uniform(0, 2 * np.pi))))
                    break
        if len(placed) < lo:
            continue
        lighting = _lighting(rng)
        view = CameraView(lookat=(float(rng.normal(0, 0.01)), float(rng.normal(0, 0.01)), 0.02),
                          distance=float(rng.uniform(0.40, 0.48)),
                          azimuth_deg=float(rng.uniform(0, 360)),
                          elevation_deg=float(rng.uniform(-80, -45)))
        with SceneRenderer(config.domain, placed, config.scene_width, config.scene_height,
                           context=context) as renderer:
            renderer.set_lighting(lighting)
            rgb, masks = renderer.render(view)
        if all(_inside(m, margin=2) and m.sum() >= min_area for m in masks):
            return rgb, masks, placed, view, lighting
    raise RuntimeError(f"could not lay out scene {index} with every object visible")


def _train_indices(rng: np.random.Generator, n: int, fraction: float) -> set[int]:
    order = rng.permutation(n)
    return set(int(i) for i in order[: int(round(n * fraction))])


# ------------------------------------------------------------------ build / load
def _sensor_colour(rgb: np.ndarray, rng: np.random.Generator) -> np.ndarray:
    from hiviscont.robot.sensor_model import ColourNoise, SceneCamera, noisy_colour

    model = ColourNoise()
    return noisy_colour(rgb, model, SceneCamera.draw(model, rng), rng)


def dataset_dir(config: DatasetConfig, cache_root: Path | None = None) -> Path:
    root = cache_root if cache_root is not None else data_dir() / "datasets"
    return root / config.domain / config.config_hash()


def _write_png(path: Path, rgb: np.ndarray) -> None:
    ok, buf = cv2.imencode(".png", cv2.cvtColor(rgb, cv2.COLOR_RGB2BGR))
    if not ok:
        raise RuntimeError(f"PNG encoding failed for {path}")
    path.write_bytes(buf.tobytes())


def build_dataset(config: DatasetConfig, cache_root: Path | None = None, progress: bool = True,
                  force: bool = False) -> RenderedDataset:
    """Render the dataset (or reuse the cache) and return it."""
    target = dataset_dir(config, cache_root)
    if (target / "index.json").exists() and not force:
        return load_dataset(target)
    target.parent.mkdir(parents=True, exist_ok=True)
    staging = target.parent / f".{target.name}.tmp-{os.getpid()}"
    if staging.exists():
        shutil.rmtree(staging)
    (staging / "images").mkdir(parents=True)
    (staging / "masks").mkdir()
    leaves = config.leaf_list()
    records: list[ImageRecord] = []
    started = time.perf_counter()
    jobs = [(leaf, k) for leaf in leaves for k in range(config.images_per_leaf)]
    jobs += [(None, k) for k in range(config.scenes)]
    train_sets = {leaf: _train_indices(np.random.default_rng([config.seed, zlib.crc32(leaf.encode()), 7]),
                                       config.images_per_leaf, config.train_fraction) for leaf in leaves}
    scene_train = _train_indices(np.random.default_rng([config.seed, SCENE_SEED_OFFSET, 7]),
                                 config.scenes, config.train_fraction)
    renderer: SceneRenderer | None = None
    context = RenderContext(max(config.width, config.scene_width), max(config.height, config.scene_height))
    for leaf, k in tqdm(jobs, desc=f"render {config.domain}", unit="img", disable=not progress):
        if leaf is not None:
            if renderer is None or renderer.objects[0].leaf != leaf:
                if renderer is not None:
                    renderer.close()
                renderer = SceneRenderer(config.domain, [PlacedObject(leaf, resting_position(
                    config.domain, leaf, 0.0, 0.0), 0.0)], config.width, config.height, context=context)
            rgb, masks, placed, view, lighting = _render_object_image(config, leaf, k, renderer)
            record_id, kind = f"{leaf}_{k:03d}", OBJECT_KIND
            split = TRAIN if k in train_sets[leaf] else TEST
        else:
            if renderer is not None:
                renderer.close()
                renderer = None
            rgb, masks, placed, view, lighting = _render_scene_image(config, k, leaves, context)
            record_id, kind = f"scene_{k:04d}", SCENE_KIND
            split = TRAIN if k in scene_train else TEST
        if config.sensor_colour:
            rgb = _sensor_colour(rgb, np.random.default_rng([config.seed, zlib.crc32(record_id.encode()), 29]))
        image_path = staging / "images" / f"{record_id}.png"
        mask_path = staging / "masks" / f"{record_id}.npz"
        _write_png(image_path, rgb)
        np.savez_compressed(mask_path, masks=masks.astype(bool))
        records.append(ImageRecord(record_id, kind, target / "images" / image_path.name,
                                   target / "masks" / mask_path.name, _annotations(placed, masks),
                                   split, view.to_json(), lighting.to_json()))
    if renderer is not None:
        renderer.close()
    context.close()
    seconds = time.perf_counter() - started
    dataset = RenderedDataset(config, target, tuple(records), seconds)
    index = {"format": "hiviscont-rendered-dataset/1", "config": config.to_json(),
             "config_hash": config.config_hash(), "render_seconds": seconds,
             "records": [r.to_json(target) for r in records]}
    (staging / "index.json").write_text(json.dumps(index, indent=1))
    write_sample_grid(RenderedDataset(config, staging, tuple(
        ImageRecord.from_json(r.to_json(target), staging) for r in records)), staging / "grid.png")
    if target.exists():  # a forced build, or another process finished first: replace it
        shutil.rmtree(target, ignore_errors=True)
    try:
        os.replace(staging, target)
    except OSError:  # another process put its (identical, same seed) render there meanwhile
        shutil.rmtree(staging, ignore_errors=True)
        return load_dataset(target)
    return dataset


def load_dataset(path: Path) -> RenderedDataset:
    index = json.loads((Path(path) / "index.json").read_text())
    root = Path(path)
    config = DatasetConfig.from_json(index["config"])
    records = tuple(ImageRecord.from_json(r, root) for r in index["records"])
    return RenderedDataset(config, root, records, float(index.get("render_seconds", 0.0)))


# ------------------------------------------------------------------ sample grid
def write_sample_grid(dataset: RenderedDataset, path: Path, per_leaf: int = 3, tile: int = 112,
                      columns: int = 4) -> Path:
    """One cell per leaf: `per_leaf` context crops (via crop_pair) of different images, labelled."""
    cells = []
    for leaf, records in dataset.by_leaf().items():
        crops = []
        for record in records[:per_leaf]:
            crops.append(object_input(record, 0, size=tile, padding=0.25).context_rgb)
        while len(crops) < per_leaf:
            crops.append(np.zeros((tile, tile, 3), np.uint8))
        cell = np.concatenate(crops, axis=1)
        label = np.full((18, cell.shape[1], 3), 255, np.uint8)
        cv2.putText(label, dataset.domain.natural_name(leaf), (3, 13), cv2.FONT_HERSHEY_SIMPLEX, 0.42,
                    (0, 0, 0), 1, cv2.LINE_AA)
        cell = np.concatenate([label, cell], axis=0)
        cells.append(np.pad(cell, ((2, 2), (2, 2), (0, 0)), constant_values=255))
    scenes = dataset.scene_records()[:columns]
    rows = []
    while len(cells) % columns:
        cells.append(np.full_like(cells[0], 255))
    for i in range(0, len(cells), columns):
        rows.append(np.concatenate(cells[i:i + columns], axis=1))
    grid = np.concatenate(rows, axis=0)
    if scenes:  # a strip of scene images with their instance outlines
        strip = []
        cell_w = grid.shape[1] // len(scenes)
        for record in scenes:
            rgb = record.load_rgb().copy()
            for mask in record.load_masks():
                contours, _ = cv2.findContours(mask.astype(np.uint8), cv2.RETR_EXTERNAL, cv2.CHAIN_APPROX_SIMPLE)
                cv2.drawContours(rgb, contours, -1, (255, 255, 255), 1)
            h = int(rgb.shape[0] * cell_w / rgb.shape[1])
            strip.append(cv2.resize(rgb, (cell_w, h), interpolation=cv2.INTER_AREA))
        strip_img = np.concatenate(strip, axis=1)
        pad = grid.shape[1] - strip_img.shape[1]
        strip_img = np.pad(strip_img, ((0, 0), (0, pad), (0, 0)), constant_values=255)
        grid = np.concatenate([grid, strip_img], axis=0)
    path.parent.mkdir(parents=True, exist_ok=True)
    _write_png(path, grid)
    return path
