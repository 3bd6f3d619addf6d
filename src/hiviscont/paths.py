"""Where the project keeps its assets and caches. Explicit, overridable, no absolute paths."""

from __future__ import annotations

import os
from pathlib import Path

# src/hiviscont/paths.py -> repository root is two levels above the package.
_PACKAGE_DIR = Path(__file__).resolve().parent


def repo_root() -> Path:
    """Repository root (HIVISCONT_ROOT when set, else the checkout this package lives in)."""
    env = os.environ.get("HIVISCONT_ROOT")
    if env:
        return Path(env)
    return _PACKAGE_DIR.parent.parent


def sim_assets_dir() -> Path:
    return repo_root() / "sim_assets"


def shared_dir() -> Path:
    """The read-only ../shared folder beside the checkout (paper, specs, study sessions)."""
    env = os.environ.get("HIVISCONT_SHARED")
    if env:
        return Path(env)
    return repo_root().parent / "shared"


def data_dir() -> Path:
    """Cache for rendered datasets, trained models and concept memories."""
    env = os.environ.get("HIVISCONT_DATA")
    path = Path(env) if env else repo_root() / ".cache" / "hiviscont"
    path.mkdir(parents=True, exist_ok=True)
    return path
