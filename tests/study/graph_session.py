"""Helpers of the study tests that drive a whole graph (every node in its own process) through
one small session with a tiny memory."""

from __future__ import annotations

import time
from pathlib import Path

import yaml

from hiviscont.study.runner import RunnerTimeouts
from hiviscont.study.runner import demonstrate as run_demonstration
from hiviscont.study.session import Session, SessionPlan, load_sessions, plan_session


def floor_and_pillar(session_id: str, seed: int, floor: str, inventory: list[str]) -> dict:
    """A two-node session: a floor tile, a red pillar on it; the request builds it again."""
    return {
        "id": session_id, "domain": "house", "seed": seed,
        "demonstration": [
            {"object": floor, "place": {"reference": 0, "relation": "top right"},
             "say": f"This {floor.replace('_', ' ')} is the floor."},
            {"object": "red_short_rectangular_block", "place": {"reference": 1, "relation": "top", "yaw": 90},
             "say": "A red short rectangular block as a pillar."}],
        "teach": {"object": "green_curve_block", "say": "This is a green curve block, it is a green roof."},
        "request": {"say": "Build the same thing again."},
        "inventory": inventory,
        "expected": [floor, "red_short_rectangular_block"],
    }


def load(entry: dict, directory: Path) -> tuple[Session, SessionPlan]:
    (directory / "session.yaml").write_text(yaml.safe_dump(entry))
    session = load_sessions([directory / "session.yaml"])[0]
    return session, plan_session(session)


def start_graph(start_node, directory: Path, held_out: list[str], task_parameters: list[str]) -> list:
    """sim_robot, perception, task_node (with `task_parameters`, NAME:=VALUE) and a concept server
    on a tiny hull memory that does not know `held_out`."""
    import torch

    from hiviscont.concepts.memories import train_memory
    from hiviscont.concepts.training import load_config

    torch.set_num_threads(1)
    memory = train_memory("house", ("hull",), load_config("tiny"), directory / "mem", held_out, progress=False)["hull"]
    task_arguments = [part for parameter in task_parameters for part in ("-p", parameter)]
    return [start_node("hiviscont_robot", "sim_robot", "--ros-args", "-p", "real_time_factor:=0.0"),
            start_node("hiviscont_perception", "perception", "--ros-args", "-p", "max_stamp_skew_s:=5.0"),
            start_node("hiviscont_tasks", "task_node", "--ros-args", *task_arguments),
            start_node("hiviscont_concepts", "concept_server", "--ros-args", "-p", f"memory_path:={memory}",
                       "-p", "model:=hull")]


def demonstrate(driver, session: Session, plan: SessionPlan, node_timeout_s: float = 90.0) -> None:
    """The session's demonstration as the study runner does it (a sentence said again when its node
    is not recorded)."""
    driver.reset(session.seed)
    run_demonstration(driver, plan, RunnerTimeouts(scene_node_s=node_timeout_s), log=lambda _line: None)


def lay_out_inventory(driver, plan: SessionPlan) -> None:
    driver.remove_all()
    driver.spawn(plan.inventory)
    time.sleep(0.3)
