"""The concept server's core: teach, classify, query and list over one ConceptMemory.

No ROS here; hiviscont_concepts/concept_server_node.py converts messages and calls this. Every
invalid request raises TeachError (or QueryError) with a message a person can act on, before
anything changes; a successful teach saves the memory (atomically) before it returns.
"""

from __future__ import annotations

import datetime
import threading
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import torch

from hiviscont.concepts.box import log_containment, object_box
from hiviscont.concepts.executor import ProgramExecutor, parse_description_relations, parse_question
from hiviscont.concepts.learners import examples_absorbed
from hiviscont.concepts.memory import READ_ERRORS, ConceptMemory, ConceptRecord, MemoryLock
from hiviscont.concepts.names import TeachingRefused, concept_name, description_text, single_object_crop
from hiviscont.concepts.program import Program
from hiviscont.concepts.training import load_model


# A teach request that cannot be carried out (the memory is unchanged); names.py raises it too.
TeachError = TeachingRefused


class QueryError(ValueError):
    pass


@dataclass
class TeachResult:
    name: str
    relations: list[tuple[str, str]]
    updated_ancestors: list[str]
    version: int
    seconds: float
    message: str


def crops_to_six_channel(object_rgb: np.ndarray, context_rgb: np.ndarray) -> np.ndarray:
    """Two (S, S, 3) uint8 crops -> (6, S, S) float32, as CropPair.six_channel()."""
    for label, image in (("object crop", object_rgb), ("context crop", context_rgb)):
        if image.ndim != 3 or image.shape[2] != 3 or image.dtype != np.uint8:
            raise TeachError(f"{label} must be an (H, W, 3) uint8 rgb image, got {image.shape} {image.dtype}")
    if object_rgb.shape != context_rgb.shape:
        raise TeachError(f"object crop {object_rgb.shape} and context crop {context_rgb.shape} differ in size")
    stacked = np.concatenate([object_rgb, context_rgb], axis=2)
    return np.ascontiguousarray(stacked.transpose(2, 0, 1), dtype=np.float32) / 255.0


def select_single_object(candidates: list, named: str | None = None):
    """The object to teach from: the named one, or the only one in view."""
    if named:
        return candidates[int(named)] if isinstance(named, int) else named
    if not candidates:
        raise TeachError("no object in view: put the object you are teaching in front of the camera")
    if len(candidates) > 1:
        raise TeachError(f"{len(candidates)} objects are in view and none was given: show only the one "
                         "object you are teaching, or pass its detection")
    return candidates[0]


class ConceptService:
    def __init__(self, memory_dir: Path, model: str | None = None) -> None:
        self.memory_dir = Path(memory_dir)
        self.writer_lock = MemoryLock.acquire(self.memory_dir)  # one memory, one writer
        self.memory = ConceptMemory.load(self.memory_dir)
        self.encoder, self.learner, self.config = load_model(self.memory_dir, model or self.memory.model)
        self.model = self.learner.model_name
        self._lock = threading.Lock()  # teach mutates; classify reads a consistent snapshot

    # ------------------------------------------------------------------ reading
    def list_concepts(self) -> list[ConceptRecord]:
        return list(self.memory.records.values())

    @torch.no_grad()
    def encode(self, images: np.ndarray) -> torch.Tensor:
        images = np.asarray(images, dtype=np.float32)
        if images.ndim == 3:
            images = images[None]
        if images.ndim != 4 or images.shape[1] != 6:
            raise QueryError(f"crops must be (N, 6, S, S), got {images.shape}")
        return self.encoder(torch.from_numpy(images))

    def classify(self, images: np.ndarray, concepts: list[str] | None = None) -> tuple[list[str], np.ndarray]:
        """P(object i is concept j) for the crops (N, 6, S, S): (names, (N, M) array)."""
        names, log_p = self.classify_log(images, concepts)
        return names, np.exp(log_p)

    @torch.no_grad()
    def classify_log(self, images: np.ndarray, concepts: list[str] | None = None) -> tuple[list[str], np.ndarray]:
        """log P(object i is concept j): ranks concepts even where every probability underflows."""
        with self._lock:
            names = list(concepts) if concepts else self.memory.names()
            unknown = [n for n in names if n not in self.memory.records]
            if unknown:
                raise QueryError(f"unknown concept(s) {unknown}; known: {', '.join(self.memory.names())}")
            boxes = self.memory.box_tensor(names)
        if len(images) == 0:
            return names, np.zeros((0, len(names)), np.float32)
        objects = object_box(self.encode(images))
        return names, log_containment(objects, boxes).numpy()

    def query(self, images: np.ndarray, question: str = "", program: Program | None = None
              ) -> tuple[str, float, Program]:
        if program is None:
            try:
                program = parse_question(question, self.memory.names())
            except ValueError as error:
                raise QueryError(str(error)) from error
        names, probs = self.classify(images) if len(images) else (self.memory.names(), np.zeros((0, len(self.memory.records))))
        index = {n: j for j, n in enumerate(names)}
        types = {n: r.concept_type for n, r in self.memory.records.items()}

        def probability(concept: str) -> np.ndarray:
            if concept not in index:
                raise QueryError(f"unknown concept {concept!r}")
            return probs[:, index[concept]]

        try:
            answer = ProgramExecutor(probability, len(probs), types).run(program)
        except ValueError as error:
            raise QueryError(str(error)) from error
        return answer.value, answer.confidence, program

    # ------------------------------------------------------------------ teaching
    def teach(self, name: str, description: str, image: np.ndarray, update_existing: bool = False) -> TeachResult:
        """Learn a new leaf concept from one example, or (update_existing) move a taught leaf's box.

        An update keeps the concept's type and its place in the hierarchy: the description must
        name the relations it already has, and only leaf concepts can be re-taught."""
        started = time.perf_counter()
        concept = concept_name(name)
        description = description_text(description)
        image = np.asarray(image)
        if image.shape[:1] != (6,) or image.ndim != 3 or not np.issubdtype(image.dtype, np.floating):
            raise TeachError(f"the object must be a (6, S, S) float crop pair, got {image.shape} {image.dtype}")
        if not np.isfinite(image).all():
            raise TeachError("the crop holds non-finite values")
        single_object_crop((np.transpose(image[:3], (1, 2, 0)) > 1e-6).astype(np.uint8))
        with self._lock:
            existing = self.memory.records.get(concept)
            if existing is not None and not update_existing:
                raise TeachError(f"'{concept}' is already a known concept; set update_existing to re-teach it")
            known = [n for n in self.memory.names() if n != concept]
            relations = parse_description_relations(description, self.memory.domain, known)
            if not relations:
                raise TeachError(f"the description {description!r} names no known concept; say e.g. its "
                                 f"colour or use (known: {', '.join(sorted(known)[:12])}, ...)")
            if existing is not None:
                if existing.kind != "leaf":
                    raise TeachError(f"'{concept}' is a {existing.concept_type} concept learnt from its members; only "
                                     "objects (leaf concepts) can be re-taught from an example")
                if sorted(relations) != sorted(existing.relations):
                    said = ", ".join(f"{r} {c}" for r, c in relations)
                    held = ", ".join(f"{r} {c}" for r, c in existing.relations)
                    raise TeachError(f"'{concept}' is {held}; the description says {said}. An update moves its "
                                     "box but keeps its place in the hierarchy: teach a new name for a new object")
            example = self.encode(image)[0]
            with torch.no_grad():
                box = self.learner.new_concept(example, [(r, self.memory.boxes[c]) for r, c in relations], hard=True)
                updated = {}
                if self.learner.ancestor_update:
                    known_relations = {n: list(r.relations) for n, r in self.memory.records.items() if n != concept}
                    for relation, other in relations:
                        absorbed = examples_absorbed(other, known_relations, set(known_relations))
                        updated[other] = self.learner.update_ancestor(example, relation,
                                                                      updated.get(other, self.memory.boxes[other]), absorbed)
            candidate = self.memory.copy()
            kind_type = "object" if self.memory.domain == "house" else "leaf"
            taught_from = existing.taught_from_version if existing is not None else self.memory.version
            candidate.records[concept] = ConceptRecord(concept, "leaf", kind_type, relations, taught_in_session=True,
                                                       taught_from_version=taught_from)
            candidate.boxes[concept] = box.detach().clone()
            for other, new_box in updated.items():
                candidate.boxes[other] = new_box.detach().clone()
            previous = self.memory.boxes.get(concept)
            self._save(candidate, "updated" if existing is not None else "learned", concept)
        ancestors = sorted(updated)
        if existing is None:
            message = f"learned '{concept}' ({', '.join(f'{r} {c}' for r, c in relations)})"
        else:
            moved = float(torch.linalg.vector_norm(box[0] - previous[0]))
            message = f"updated '{concept}': its box centre moved by {moved:.3f}"
        if ancestors:
            message += f"; updated {', '.join(ancestors)}"
        return TeachResult(concept, relations, ancestors, candidate.version, time.perf_counter() - started, message)

    # ------------------------------------------------------------------ history
    def _save(self, candidate: ConceptMemory, action: str, concept: str = "") -> None:
        """Write candidate as the next version (after every stored one) and hold it; persisted first."""
        stored = ConceptMemory.stored_versions(self.memory_dir)
        if self.memory.version not in stored:  # a memory saved before histories: keep its version too
            self.memory.save(self.memory_dir)
            stored.append(self.memory.version)
        candidate.version = max([self.memory.version, *stored]) + 1
        candidate.change = {"action": action, "concept": concept,
                            "saved_at": datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds")}
        candidate.save(self.memory_dir)
        self.memory = candidate

    def forget(self, name: str) -> tuple[int, list[str], str]:
        """Remove a concept taught to this memory and restore the boxes of its related concepts to the
        version it was taught on; (new version, restored concepts, message)."""
        concept = concept_name(name)
        with self._lock:
            record = self.memory.records.get(concept)
            if record is None:
                raise TeachError(f"'{concept}' is not a known concept")
            if record.taught_from_version is None:
                raise TeachError(f"'{concept}' was trained with the memory, not taught: it cannot be forgotten "
                                 "(revert to an earlier version instead)")
            dependents = sorted(n for n, r in self.memory.records.items() if any(c == concept for _, c in r.relations))
            if dependents:
                raise TeachError(f"'{concept}' is related to {', '.join(dependents)}: forget those first")
            try:
                before = ConceptMemory.load_version(self.memory_dir, record.taught_from_version)
            except (ValueError, OSError) as error:
                raise TeachError(f"the version '{concept}' was taught on is not stored: {error}") from error
            candidate = self.memory.copy()
            del candidate.records[concept]
            del candidate.boxes[concept]
            restored = sorted({c for _, c in record.relations if c in before.boxes and c in candidate.boxes})
            for other in restored:
                candidate.boxes[other] = before.boxes[other].clone()
            self._save(candidate, "forgot", concept)
        message = f"forgot '{concept}'"
        if restored:
            message += f"; restored {', '.join(restored)} to version {record.taught_from_version}"
        return candidate.version, restored, message

    def revert(self, version: int) -> str:
        """Go back to a stored version; the memory is then byte-identical to it."""
        with self._lock:
            try:
                memory = ConceptMemory.restore(self.memory_dir, int(version))
            except (ValueError, OSError) as error:
                raise TeachError(f"cannot revert to version {version}: {error}") from error
            self.memory = memory
        return f"reverted to version {memory.version} ({len(memory.records)} concepts)"

    def history(self) -> list[dict]:
        """The stored versions, oldest first: version, change, saved_at, concept_count, current."""
        entries = []
        for version in ConceptMemory.stored_versions(self.memory_dir):
            try:
                stored = ConceptMemory.load_version(self.memory_dir, version)
            except READ_ERRORS:
                continue
            change = stored.change or {}
            what = " ".join(p for p in (change.get("action", ""), change.get("concept", "")) if p) or "trained"
            entries.append({"version": version, "change": what, "saved_at": change.get("saved_at", ""),
                            "concept_count": len(stored.records), "current": version == self.memory.version})
        return entries
