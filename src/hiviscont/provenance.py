"""Which code made an artefact: the commit of the source tree a result or a checkpoint came from."""

from __future__ import annotations

import subprocess
from pathlib import Path


def source_commit() -> str:
    """`git rev-parse HEAD` of the source tree, "-dirty" appended when `git status --porcelain`
    lists anything; "unknown" when git or the repository is unavailable."""
    where = Path(__file__).resolve().parent
    try:
        commit = subprocess.run(["git", "rev-parse", "HEAD"], cwd=where, capture_output=True, text=True,
                                timeout=30, check=True).stdout.strip()
        status = subprocess.run(["git", "status", "--porcelain"], cwd=where, capture_output=True, text=True,
                                timeout=60, check=True).stdout
    except (OSError, subprocess.SubprocessError):
        return "unknown"
    if not commit:
        return "unknown"
    return commit + ("-dirty" if status.strip() else "")
