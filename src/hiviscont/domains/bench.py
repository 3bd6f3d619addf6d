"""Rendering throughput: the house dataset from scratch (goal: at most 5 minutes on the dev box)."""

from __future__ import annotations

import os
import tempfile
import time
from pathlib import Path

from hiviscont.domains.dataset import DatasetConfig, build_dataset

HOUSE_BUDGET_SECONDS = 300.0


def run(out_dir: Path, quick: bool) -> dict:
    """Render house (10 images per leaf + 60 scenes; quick: 2 + 4) into a fresh temporary cache."""
    config = DatasetConfig("house", images_per_leaf=2 if quick else 10, scenes=4 if quick else 60)
    with tempfile.TemporaryDirectory(prefix="hiviscont-domains-bench-") as tmp:
        started, cpu_started = time.perf_counter(), time.process_time()
        dataset = build_dataset(config, cache_root=Path(tmp), progress=False)
        total = time.perf_counter() - started
        cpu = time.process_time() - cpu_started  # all threads (llvmpipe too): less load-dependent
    n_objects = len(dataset.object_records())
    n_scenes = len(dataset.scene_records())
    return {
        "area": "domains",
        "quick": quick,
        "config": config.to_json(),
        "object_images": n_objects,
        "scene_images": n_scenes,
        "seconds_total": round(total, 2),
        "seconds_rendering": round(dataset.render_seconds, 2),
        "cpu_seconds": round(cpu, 2),
        "load_average_1min": round(os.getloadavg()[0], 2),
        "images_per_second": round((n_objects + n_scenes) / max(total, 1e-9), 2),
        "house_budget_seconds": HOUSE_BUDGET_SECONDS,
        "within_budget": (not quick) and total <= HOUSE_BUDGET_SECONDS,
    }
