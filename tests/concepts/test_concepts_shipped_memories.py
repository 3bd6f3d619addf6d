"""The study memories shipped in sim_assets/models/memories are the ones the current fast
configuration trains: a configuration change without retraining them fails here, not in the demo."""

from __future__ import annotations

import hashlib
import json

from hiviscont.concepts.memories import study_config
from hiviscont.domains.dataset import DatasetConfig
from hiviscont.paths import sim_assets_dir


def test_shipped_study_memories_match_the_fast_configuration():
    root = sim_assets_dir() / "models" / "memories"
    manifest = json.loads((root / "manifest.json").read_text())
    config = study_config("fast")
    assert manifest["config_digest"] == config.digest()
    data = DatasetConfig("house", images_per_leaf=config.images_per_leaf, workcell_views=config.workcell_views,
                         sensor_colour=config.sensor_colour)
    assert manifest["data_digest"] == data.config_hash()
    for model in ("hull", "hiviscont", "falcon"):
        info = json.loads((root / f"study-house-{model}" / "memory.json").read_text())["info"]
        assert info["config_hash"] == config.digest() and info["data_source"] == "rendered"
    for name, digest in manifest["files_sha256_16"].items():
        assert hashlib.sha256((root / name).read_bytes()).hexdigest()[:16] == digest, name
