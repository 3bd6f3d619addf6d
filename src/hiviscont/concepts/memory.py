"""ConceptMemory: the concepts, relations and boxes a concept server holds, plus its model weights.

On disk a memory is a directory:
  memory.json                   manifest: format, model, domain, version, concepts, relations, box file
  boxes-<version>.safetensors   the concept boxes ((2, D) each: centre, offset)
  model.json, model.safetensors the encoder and learner that fill it (training.save_model)
  versions/memory-<version>.json every version's manifest, with what made it (its history)
Every save writes the new box file and manifest under unique temporary names, fsyncs them, renames
them into place and fsyncs the directory, so a crash or power loss leaves either the old or the
new version, never a mix. A memory that does not load is refused with the last version that does.
One memory has one writer: a concept server holds MemoryLock on its directory while it runs.
Either model can load any memory: FALCON and Hi-Viscont learners have the same parameters
(Hi-Viscont uses its ARGNN, FALCON does not).
"""

from __future__ import annotations

import fcntl
import json
import math
import os
import tempfile
from dataclasses import asdict, dataclass, field
from pathlib import Path

import torch
from safetensors import SafetensorError
from safetensors.torch import load_file
from safetensors.torch import save as save_tensors

FORMAT = "hiviscont.concept_memory/1"
MANIFEST = "memory.json"
VERSIONS = "versions"
KEEP_VERSIONS = 1000  # versions kept for history and revert; older ones are pruned
LOCK = ".writer.lock"
READ_ERRORS = (ValueError, KeyError, TypeError, OSError, SafetensorError)  # what a damaged file raises


class DamagedMemory(ValueError):
    """memory.json or its box file cannot be read back; the message names the last good version."""


class MemoryInUse(RuntimeError):
    """Another process holds the memory's writer lock."""


_HELD_BY_THIS_PROCESS: dict[Path, "MemoryLock"] = {}


def _write_durably(path: Path, data: bytes) -> None:
    """Write under a unique temporary name in the same directory, fsync, rename into place."""
    handle, temporary = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(handle, "wb") as stream:
            stream.write(data)
            stream.flush()
            os.fsync(stream.fileno())
        os.replace(temporary, path)
    except BaseException:
        Path(temporary).unlink(missing_ok=True)
        raise


def _fsync_directory(directory: Path) -> None:
    handle = os.open(directory, os.O_RDONLY)
    try:
        os.fsync(handle)
    finally:
        os.close(handle)


@dataclass
class MemoryLock:
    """An exclusive advisory lock (flock) on a memory directory, held until release or exit.

    The lock is per process: services of one process share it (flock would refuse a second
    descriptor of the same process)."""

    path: Path
    handle: int

    @staticmethod
    def acquire(directory: Path) -> "MemoryLock":
        path = (Path(directory) / LOCK).resolve()
        held = _HELD_BY_THIS_PROCESS.get(path)
        if held is not None and held.handle >= 0:
            return held
        handle = os.open(path, os.O_RDWR | os.O_CREAT, 0o644)
        try:
            fcntl.flock(handle, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            holder = os.pread(handle, 32, 0).decode(errors="replace").strip() or "unknown"
            os.close(handle)
            raise MemoryInUse(f"the concept memory {directory} is in use by another process (pid {holder}); "
                              "one memory has one writer: give this server a copy of its own") from None
        os.ftruncate(handle, 0)
        os.pwrite(handle, str(os.getpid()).encode(), 0)
        lock = _HELD_BY_THIS_PROCESS[path] = MemoryLock(path, handle)
        return lock

    def release(self) -> None:
        if self.handle >= 0:
            _HELD_BY_THIS_PROCESS.pop(self.path, None)
            fcntl.flock(self.handle, fcntl.LOCK_UN)
            os.close(self.handle)
            self.handle = -1


@dataclass
class ConceptRecord:
    name: str
    kind: str  # leaf | non_leaf
    concept_type: str  # object / color / affordance (house), leaf / non_leaf (zoo)
    relations: list[tuple[str, str]] = field(default_factory=list)  # (relation_type, concept)
    taught_in_session: bool = False
    taught_from_version: int | None = None  # the memory version it was taught on top of (forget restores it)

    def to_json(self) -> dict:
        data = asdict(self)
        data["relations"] = [list(r) for r in self.relations]
        return data

    @staticmethod
    def from_json(data: dict) -> "ConceptRecord":
        taught_from = data.get("taught_from_version")
        return ConceptRecord(str(data["name"]), str(data["kind"]), str(data["concept_type"]),
                             [(str(a), str(b)) for a, b in data.get("relations", [])],
                             bool(data.get("taught_in_session", False)),
                             None if taught_from is None else int(taught_from))


@dataclass
class ConceptMemory:
    model: str
    domain: str
    records: dict[str, ConceptRecord] = field(default_factory=dict)
    boxes: dict[str, torch.Tensor] = field(default_factory=dict)
    version: int = 0
    info: dict = field(default_factory=dict)
    change: dict = field(default_factory=dict)  # what made this version: {"action", "concept", "saved_at"}

    def names(self) -> list[str]:
        return list(self.records)

    def box_tensor(self, names: list[str] | None = None) -> torch.Tensor:
        names = self.names() if names is None else names
        return torch.stack([self.boxes[n] for n in names])

    def copy(self) -> "ConceptMemory":
        return ConceptMemory(self.model, self.domain,
                             {k: ConceptRecord.from_json(v.to_json()) for k, v in self.records.items()},
                             {k: v.clone() for k, v in self.boxes.items()}, self.version, dict(self.info),
                             dict(self.change))

    def save(self, directory: Path) -> Path:
        directory = Path(directory)
        (directory / VERSIONS).mkdir(parents=True, exist_ok=True)
        box_name = f"boxes-{self.version:06d}.safetensors"
        tensors = {name: self.boxes[name].detach().contiguous().float() for name in self.records}
        _write_durably(directory / box_name, save_tensors(tensors))
        manifest = {"format": FORMAT, "model": self.model, "domain": self.domain, "version": self.version,
                    "boxes": box_name, "concepts": [r.to_json() for r in self.records.values()], "info": self.info,
                    "change": self.change}
        text = (json.dumps(manifest, indent=2) + "\n").encode()
        _write_durably(directory / VERSIONS / f"memory-{self.version:06d}.json", text)
        _write_durably(directory / MANIFEST, text)
        _fsync_directory(directory / VERSIONS)
        _fsync_directory(directory)
        kept = sorted(directory.glob(f"{VERSIONS}/memory-*.json"))[-KEEP_VERSIONS:]
        kept_boxes = {box_name} | {f"boxes-{p.stem.split('-')[1]}.safetensors" for p in kept}
        for old in directory.glob(f"{VERSIONS}/memory-*.json"):
            if old not in kept:
                old.unlink(missing_ok=True)
        for old in directory.glob("boxes-*.safetensors"):
            if old.name not in kept_boxes:
                old.unlink(missing_ok=True)
        return directory / MANIFEST

    @staticmethod
    def load(directory: Path) -> "ConceptMemory":
        directory = Path(directory)
        manifest_path = directory / MANIFEST
        if not manifest_path.exists():
            raise FileNotFoundError(f"no concept memory at {directory} (missing {MANIFEST})")
        try:
            return ConceptMemory._load_manifest(directory, manifest_path)
        except READ_ERRORS as error:
            good = ConceptMemory.last_good_version(directory)
            hint = (f"the last good version is {good[0]} ({good[1]}); copy it over {manifest_path} to go back "
                    "to it" if good else "no earlier version loads either")
            raise DamagedMemory(f"{manifest_path} is damaged ({error}); {hint}") from error

    @staticmethod
    def last_good_version(directory: Path) -> tuple[int, Path] | None:
        for path in sorted(Path(directory).glob(f"{VERSIONS}/memory-*.json"), reverse=True):
            try:
                memory = ConceptMemory._load_manifest(Path(directory), path)
            except READ_ERRORS:
                continue
            return memory.version, path
        return None

    @staticmethod
    def _load_manifest(directory: Path, manifest_path: Path) -> "ConceptMemory":
        manifest = json.loads(manifest_path.read_text())
        if manifest.get("format") != FORMAT:
            raise ValueError(f"{manifest_path}: unknown format {manifest.get('format')!r}")
        box_path = directory / Path(str(manifest["boxes"])).name
        tensors = load_file(str(box_path))
        records = {}
        for item in manifest["concepts"]:
            record = ConceptRecord.from_json(item)
            records[record.name] = record
        missing = [n for n in records if n not in tensors]
        if missing:
            raise ValueError(f"{manifest_path}: boxes missing for {missing}")
        shapes = {tuple(tensors[n].shape) for n in records}
        if len(shapes) > 1 or any(len(shape) != 2 or shape[0] != 2 for shape in shapes):
            raise ValueError(f"{box_path.name}: concept boxes must all be (2, D), got {sorted(shapes)}")
        if any(not math.isfinite(float(tensors[n].abs().sum())) for n in records):
            raise ValueError(f"{box_path.name}: non-finite box values")
        return ConceptMemory(str(manifest["model"]), str(manifest["domain"]), records,
                             {n: tensors[n] for n in records}, int(manifest["version"]), manifest.get("info", {}),
                             manifest.get("change", {}))

    # ------------------------------------------------------------------ history
    @staticmethod
    def stored_versions(directory: Path) -> list[int]:
        return sorted(int(p.stem.split("-")[1]) for p in Path(directory).glob(f"{VERSIONS}/memory-*.json"))

    @staticmethod
    def load_version(directory: Path, version: int) -> "ConceptMemory":
        path = Path(directory) / VERSIONS / f"memory-{int(version):06d}.json"
        if not path.exists():
            known = ConceptMemory.stored_versions(directory)
            raise ValueError(f"no stored version {version}; stored: {', '.join(map(str, known)) or 'none'}")
        return ConceptMemory._load_manifest(Path(directory), path)

    @staticmethod
    def restore(directory: Path, version: int) -> "ConceptMemory":
        """Make memory.json byte-identical to a stored version (its box file is kept with it)."""
        directory = Path(directory)
        memory = ConceptMemory.load_version(directory, version)  # checks it loads before touching anything
        _write_durably(directory / MANIFEST, (directory / VERSIONS / f"memory-{int(version):06d}.json").read_bytes())
        _fsync_directory(directory)
        return memory
