"""Saving and loading the perception networks: safetensors weights and a JSON configuration in
one directory, each file written atomically (no pickle)."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Callable


def save_network(directory: Path, network, meta: dict) -> None:
    """model.safetensors (the network's state) and config.json (meta) in directory."""
    from safetensors.torch import save_file

    directory = Path(directory)
    directory.mkdir(parents=True, exist_ok=True)
    state = {k: v.detach().contiguous() for k, v in network.state_dict().items()}
    weights = directory / "model.safetensors.tmp"
    save_file(state, str(weights))
    weights.replace(directory / "model.safetensors")
    tmp = directory / "config.json.tmp"
    tmp.write_text(json.dumps(meta, indent=2) + "\n")
    tmp.replace(directory / "config.json")


def load_network(directory: Path, what: str, features: tuple[str, ...], config_key: str,
                 config_from_dict: Callable[[dict], object], build: Callable[[object], object]):
    """(network in eval mode, its configuration) from directory. Raises FileNotFoundError without
    a model, ValueError when it reads other features or its weights do not fit its configuration."""
    from safetensors.torch import load_file

    directory = Path(directory)
    config_path, weights_path = directory / "config.json", directory / "model.safetensors"
    if not config_path.is_file() or not weights_path.is_file():
        raise FileNotFoundError(f"no {what} model in {directory} (config.json and model.safetensors)")
    meta = json.loads(config_path.read_text())
    if list(meta.get("features", [])) != list(features):
        raise ValueError(f"{what} model in {directory} reads features {meta.get('features')}, "
                         f"this code gives {list(features)}")
    config = config_from_dict(meta.get(config_key, {}))
    network = build(config)
    try:
        network.load_state_dict(load_file(str(weights_path)))
    except RuntimeError as error:
        raise ValueError(f"{what} model in {directory} does not match its configuration: {error}") from error
    network.eval()
    return network, config
