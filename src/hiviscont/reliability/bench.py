"""`hiviscont bench reliability --out DIR`: fuzz, bursts and kill -9 faults against the running graph.

The harness is an rclpy client and lives with the ROS glue (hiviscont_tasks.reliability_bench);
this module chooses its memory and runs it in a process of its own. Full: 1000 malformed requests
per service on the deployed study memory (a tiny memory is trained when none exists); quick
(CI): 20 per service on a tiny memory. The graph runs on a DDS domain of its own.
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path


def _memory(out_dir: Path, quick: bool) -> Path:
    from hiviscont.study.runner import study_memory_path

    study = study_memory_path("hull")
    if not quick and (study / "memory.json").exists():
        return study
    tiny = out_dir / "tiny_memory" / "hull"
    if not (tiny / "memory.json").exists():
        from hiviscont.concepts.memories import train_memory
        from hiviscont.concepts.training import load_config

        train_memory("house", ("hull",), load_config("tiny"), out_dir / "tiny_memory", [], progress=False)
    return tiny


def run(out_dir: Path, quick: bool = False, seed: int = 7) -> dict:
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    memory = _memory(out_dir, quick)
    # the run's memory copy and node logs stay out of the results; logs are kept when it fails
    work = Path(tempfile.mkdtemp(prefix="hiviscont-reliability-"))
    command = [sys.executable, "-m", "hiviscont_tasks.reliability_bench", "--out", str(work),
               "--memory", str(memory), "--count", "20" if quick else "1000", "--seed", str(seed)]
    # its own graph on its own DDS domain, apart from any graph running on this machine
    env = {**os.environ, "ROS_DOMAIN_ID": str(101 + os.getpid() % 100)}
    try:
        subprocess.run(command, check=True, env=env)
    except subprocess.CalledProcessError:
        shutil.copytree(work / "logs", out_dir / "reliability_logs", dirs_exist_ok=True)
        raise
    payload = json.loads((work / "reliability.json").read_text())
    shutil.rmtree(work, ignore_errors=True)
    payload["config"]["memory"] = str(memory)
    return payload
