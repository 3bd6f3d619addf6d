"""ConceptMemory: the concepts, relations and boxes a concept server holds, plus its model weights.

On disk a memory is a directory:
  memory.json                   manifest: format, model, domain, version, concepts, relations, box file
  boxes-<version>.safetensors   the concept boxes ((2, D) each: centre, offset)
  model.json, model.safetensors the encoder and learner that fill it (training.save_model)
Every save writes a new versioned box file, then replaces memory.json atomically (temp + os.replace),
so a crash leaves the previous version intact. Either model can load any memory: FALCON and
Hi-Viscont learners have the same parameters (Hi-Viscont uses its ARGNN, FALCON does not).
"""

from __future__ import annotations

import json
import os
from dataclasses import asdict, dataclass, field
from pathlib import Path

import torch
from safetensors.torch import load_file, save_file

FORMAT = "hiviscont.concept_memory/1"
MANIFEST = "memory.json"


@dataclass
class ConceptRecord:
    name: str
    kind: str  # leaf | non_leaf
    concept_type: str  # object / color / affordance (house), leaf / non_leaf (zoo)
    relations: list[tuple[str, str]] = field(default_factory=list)  # (relation_type, concept)
    taught_in_session: bool = False

    def to_json(self) -> dict:
        data = asdict(self)
        data["relations"] = [list(r) for r in self.relations]
        return data

    @staticmethod
    def from_json(data: dict) -> "ConceptRecord":
        return ConceptRecord(str(data["name"]), str(data["kind"]), str(data["concept_type"]),
                             [(str(a), str(b)) for a, b in data.get("relations", [])],
                             bool(data.get("taught_in_session", False)))


@dataclass
class ConceptMemory:
    model: str
    domain: str
    records: dict[str, ConceptRecord] = field(default_factory=dict)
    boxes: dict[str, torch.Tensor] = field(default_factory=dict)
    version: int = 0
    info: dict = field(default_factory=dict)

    def names(self) -> list[str]:
        return list(self.records)

    def box_tensor(self, names: list[str] | None = None) -> torch.Tensor:
        names = self.names() if names is None else names
        return torch.stack([self.boxes[n] for n in names])

    def copy(self) -> "ConceptMemory":
        return ConceptMemory(self.model, self.domain,
                             {k: ConceptRecord.from_json(v.to_json()) for k, v in self.records.items()},
                             {k: v.clone() for k, v in self.boxes.items()}, self.version, dict(self.info))

    def save(self, directory: Path) -> Path:
        directory = Path(directory)
        directory.mkdir(parents=True, exist_ok=True)
        box_name = f"boxes-{self.version:06d}.safetensors"
        tmp_boxes = directory / (box_name + ".tmp")
        tensors = {name: self.boxes[name].detach().contiguous().float() for name in self.records}
        save_file(tensors, str(tmp_boxes))
        os.replace(tmp_boxes, directory / box_name)
        manifest = {"format": FORMAT, "model": self.model, "domain": self.domain, "version": self.version,
                    "boxes": box_name, "concepts": [r.to_json() for r in self.records.values()], "info": self.info}
        tmp = directory / (MANIFEST + ".tmp")
        tmp.write_text(json.dumps(manifest, indent=2) + "\n")
        os.replace(tmp, directory / MANIFEST)
        for old in directory.glob("boxes-*.safetensors"):  # older versions are no longer referenced
            if old.name != box_name:
                old.unlink(missing_ok=True)
        return directory / MANIFEST

    @staticmethod
    def load(directory: Path) -> "ConceptMemory":
        directory = Path(directory)
        manifest_path = directory / MANIFEST
        if not manifest_path.exists():
            raise FileNotFoundError(f"no concept memory at {directory} (missing {MANIFEST})")
        manifest = json.loads(manifest_path.read_text())
        if manifest.get("format") != FORMAT:
            raise ValueError(f"{manifest_path}: unknown format {manifest.get('format')!r}")
        tensors = load_file(str(directory / manifest["boxes"]))
        records = {}
        for item in manifest["concepts"]:
            record = ConceptRecord.from_json(item)
            records[record.name] = record
        missing = [n for n in records if n not in tensors]
        if missing:
            raise ValueError(f"{manifest_path}: boxes missing for {missing}")
        return ConceptMemory(str(manifest["model"]), str(manifest["domain"]), records,
                             {n: tensors[n] for n in records}, int(manifest["version"]), manifest.get("info", {}))
