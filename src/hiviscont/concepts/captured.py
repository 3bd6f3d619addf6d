"""Labelled object crops captured from the robot's own camera, as a training source.

`hiviscont capture` stores what perception saw of the one object in view, under the name a person
gave it. A capture folder holds one folder per name and, per view, three files written atomically:
`NNNN_object.png` (the masked crop), `NNNN_context.png` (the same region unmasked) and `NNNN.json`
(camera, time stamp, footprint, confidence). PNG and JSON only, so a folder is safe to share.

`captured_images` reads one or more folders into the learner's six-channel input at the training
image size; `captured_domain_data` makes them (with the renders, if asked) the training images of a
domain, leaving out the concepts no captured object stands for.
"""

from __future__ import annotations

import json
import os
import re
from dataclasses import dataclass
from pathlib import Path

import cv2
import numpy as np

from hiviscont.concepts.data import DomainData, ObjectImages
from hiviscont.concepts.graph import ConceptGraph, load_graph
from hiviscont.concepts.names import TeachingRefused, concept_name, single_object_crop
from hiviscont.perception.crops import CropPair

CAPTURE_FORMAT = "hiviscont-capture-1"
_VIEW = re.compile(r"^(\d{4,})_object\.png$")


class CaptureError(ValueError):
    """A capture folder that cannot be read or written as asked; the message says why."""


@dataclass(frozen=True)
class CapturedView:
    name: str
    object_path: Path
    context_path: Path
    info: dict


def _write_atomic(path: Path, data: bytes) -> None:
    temporary = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    with open(temporary, "wb") as handle:
        handle.write(data)
        handle.flush()
        os.fsync(handle.fileno())
    temporary.replace(path)


def _png(image: np.ndarray) -> bytes:
    ok, encoded = cv2.imencode(".png", cv2.cvtColor(image, cv2.COLOR_RGB2BGR))
    if not ok:
        raise CaptureError("the crop could not be encoded as PNG")
    return encoded.tobytes()


def save_view(directory: Path, name: str, object_rgb: np.ndarray, context_rgb: np.ndarray,
              info: dict | None = None) -> CapturedView:
    """Store one view of the object called `name`; returns where it went. The name is checked as a
    taught name is (TeachingRefused), the crop must show one separated object."""
    concept = concept_name(name)
    object_rgb, context_rgb = np.asarray(object_rgb), np.asarray(context_rgb)
    single_object_crop(object_rgb)
    if object_rgb.shape != context_rgb.shape or object_rgb.dtype != np.uint8 or context_rgb.dtype != np.uint8:
        raise CaptureError(f"object crop {object_rgb.shape} {object_rgb.dtype} and context crop "
                           f"{context_rgb.shape} {context_rgb.dtype} must be uint8 RGB images of one size")
    folder = Path(directory) / concept
    folder.mkdir(parents=True, exist_ok=True)
    taken = [int(m.group(1)) for p in folder.iterdir() if (m := _VIEW.match(p.name))]
    index = max(taken, default=-1) + 1
    stem = f"{index:04d}"
    record = {"format": CAPTURE_FORMAT, "name": concept, **(info or {})}
    _write_atomic(folder / f"{stem}_context.png", _png(context_rgb))
    _write_atomic(folder / f"{stem}.json", (json.dumps(record, indent=1) + "\n").encode())
    # The object crop last: a view counts once it is there, so a stopped capture leaves no half view.
    _write_atomic(folder / f"{stem}_object.png", _png(object_rgb))
    (Path(directory) / "README.txt").write_text(
        "Object crops captured by `hiviscont capture`: one folder per name, per view NNNN_object.png "
        "(masked), NNNN_context.png (unmasked), NNNN.json (camera, stamp, footprint).\n")
    return CapturedView(concept, folder / f"{stem}_object.png", folder / f"{stem}_context.png", record)


def list_views(directory: Path) -> list[CapturedView]:
    """Every complete view under a capture folder, in name then index order."""
    root = Path(directory)
    if not root.is_dir():
        raise CaptureError(f"{root} is not a folder of captured views (make one with `hiviscont capture`)")
    views = []
    for folder in sorted(p for p in root.iterdir() if p.is_dir()):
        for path in sorted(folder.iterdir()):
            match = _VIEW.match(path.name)
            if not match:
                continue
            stem = match.group(1)
            context = folder / f"{stem}_context.png"
            if not context.exists():
                raise CaptureError(f"{path} has no context crop {context.name}")
            try:
                info = json.loads((folder / f"{stem}.json").read_text())
            except (OSError, ValueError) as error:
                raise CaptureError(f"{folder / (stem + '.json')} is missing or not JSON: {error}") from error
            try:
                name = concept_name(info.get("name", folder.name))
            except TeachingRefused as error:
                raise CaptureError(f"{path}: {error}") from error
            views.append(CapturedView(name, path, context, info))
    return views


def _read_rgb(path: Path, size: int) -> np.ndarray:
    image = cv2.imread(str(path), cv2.IMREAD_COLOR)
    if image is None:
        raise CaptureError(f"{path} is not a readable image")
    image = cv2.cvtColor(image, cv2.COLOR_BGR2RGB)
    if image.shape[:2] != (size, size):
        image = cv2.resize(image, (size, size), interpolation=cv2.INTER_AREA)
    return image


def view_input(view: CapturedView, image_size: int) -> np.ndarray:
    """(6, S, S) float32 in [0, 1], the learner's input at image_size."""
    return CropPair(_read_rgb(view.object_path, image_size), _read_rgb(view.context_path, image_size),
                    (0, 0, image_size, image_size)).six_channel()


def captured_images(directories: list[Path], image_size: int) -> ObjectImages:
    views = [view for directory in directories for view in list_views(directory)]
    if not views:
        raise CaptureError(f"no captured views in {', '.join(str(d) for d in directories)}")
    return ObjectImages(np.stack([view_input(v, image_size) for v in views]), [v.name for v in views])


def uncovered_concepts(graph: ConceptGraph, leaves_with_images: set[str]) -> list[str]:
    """Concepts nothing in the images stands for: leaves without images and concepts above none of them."""
    covered = set(leaves_with_images)
    for leaf in leaves_with_images:
        covered |= graph.ancestors(leaf)
    return [c for c in graph.concepts if c not in covered]


def captured_domain_data(domain: str, image_size: int, directories: list[Path],
                         renders: DomainData | None = None) -> DomainData:
    """The captured views (and the renders' training images, if given) as a domain's training images.
    Every captured name must be a leaf of the domain: the hierarchy says what it is."""
    graph = renders.graph if renders is not None else load_graph(domain)
    captured = captured_images(directories, image_size)
    unknown = sorted({leaf for leaf in captured.leaves if leaf not in set(graph.leaves)})
    if unknown:
        raise CaptureError(f"captured names that are not objects of the {domain} domain: {', '.join(unknown)} "
                           f"(known: {', '.join(graph.leaves)}); teach new objects with /concepts/teach")
    if renders is not None:
        images = np.concatenate([renders.train.images, captured.images])
        train = ObjectImages(images, [*renders.train.leaves, *captured.leaves])
        source = f"{renders.source}+captured"
    else:
        train, source = captured, "captured"
    empty = ObjectImages(np.zeros((0, *train.images.shape[1:]), np.float32), [])
    return DomainData(graph, train, empty, [], source)
