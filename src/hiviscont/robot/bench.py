"""Robot benchmark: seeded pick-and-place trials, IK timing and simulation speed.

`hiviscont bench robot --out DIR` writes DIR/robot.json (and DIR/robot_errors.png).
Each trial: reset, spawn one block of a shape (cycling through the six, random colour) at a random
pose in the pick area, pick it with its ground-truth pose (perception is benchmarked elsewhere),
place it at a random task-area pose with yaw 0 or 90 degrees. Errors: distance between the placed
block's centre and the target, and yaw difference modulo 180 degrees (blocks are symmetric).
"""

from __future__ import annotations

import math
import time
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np

from hiviscont.domains.blocks import block_geometry, house_leaves, house_shapes
from hiviscont.robot.controller import ArmController
from hiviscont.robot.ik import pose_matrix
from hiviscont.robot.pick_place import (ObjectEstimate, PickPlaceRequest, PickPlaceSkill,
                                        tcp_down_rotation, wrap_angle)
from hiviscont.robot.simulation import Simulation, SpawnRequest

AREA_MARGIN = 0.05


@dataclass(frozen=True)
class Trial:
    index: int
    object_type: str
    pick_xy: tuple[float, float]
    pick_yaw: float
    place_xy: tuple[float, float]
    place_yaw: float


@dataclass
class TrialResult:
    trial: Trial
    success: bool
    failure_reason: str
    attempts: int
    position_error_m: float
    yaw_error_deg: float
    sim_time_s: float
    wall_time_s: float
    lower_bound_s: float


def make_trials(count: int, seed: int, sim: Simulation, controller: ArmController) -> list[Trial]:
    rng = np.random.default_rng(seed)
    wc = sim.config.world.workcell
    shapes = house_shapes()
    leaves = house_leaves()
    trials = []
    while len(trials) < count:
        shape = shapes[len(trials) % len(shapes)]
        colours = [leaf for leaf in leaves if leaf.endswith("_" + shape)]
        object_type = colours[int(rng.integers(len(colours)))]
        pick_xy = _sample_in(rng, wc.pick_area)
        place_xy = _sample_in(rng, wc.task_area)
        pick_yaw = float(rng.uniform(-math.pi, math.pi))
        place_yaw = float(rng.choice([0.0, math.pi / 2]))
        # Reachable: the grasp pose has an IK solution (checked, not assumed).
        height = block_geometry(object_type).size_xyz[2]
        grasp = pose_matrix((*pick_xy, max(height - 0.01, 0.011)), tcp_down_rotation(pick_yaw))
        _, ok = controller.ik.solve(grasp, np.asarray(sim.config.home_q))
        if ok:
            trials.append(Trial(len(trials), object_type, pick_xy, pick_yaw, place_xy, place_yaw))
    return trials


def _sample_in(rng, area) -> tuple[float, float]:
    (cx, cy), (sx, sy) = area.centre_xy, area.size_xy
    return (float(cx + rng.uniform(-1, 1) * (sx / 2 - AREA_MARGIN)),
            float(cy + rng.uniform(-1, 1) * (sy / 2 - AREA_MARGIN)))


def run_trial(sim: Simulation, skill: PickPlaceSkill, trial: Trial) -> TrialResult:
    sim.reset()
    skill.controller.sync()
    (name,) = sim.spawn([SpawnRequest("", trial.object_type, (*trial.pick_xy, 0.0), trial.pick_yaw)])
    sim.step(0.1)
    pose = sim.object_pose(name)
    size = sim.object_size(name)
    target = (*trial.place_xy, size[2] / 2)
    result = skill.run(PickPlaceRequest(ObjectEstimate(pose.position, pose.yaw, size), target, trial.place_yaw))
    placed = sim.object_pose(name)
    position_error = math.dist(placed.position, target)
    yaw_error = math.degrees(abs(wrap_angle(2 * (placed.yaw - trial.place_yaw))) / 2)
    success = result.success and position_error <= 0.01 and yaw_error <= 10.0
    return TrialResult(trial, success, result.failure_reason, result.attempts, position_error, yaw_error,
                       result.sim_time_s, result.wall_time_s, result.lower_bound_s)


def _percentiles(values, *qs) -> dict:
    array = np.asarray(values, dtype=float)
    if array.size == 0:
        return {name: None for name, _ in qs}
    return {name: float(np.percentile(array, q)) for name, q in qs}


def real_time_factor(sim: Simulation, controller: ArmController, cameras_on: bool,
                     camera_hz: float = 10.0, seconds: float = 3.0) -> float:
    """Simulated seconds per wall second while the arm moves back and forth for `seconds` of
    simulated time (cameras on: both render RGB-D at camera_hz of simulated time)."""
    state = {"next": 0.0}

    def render_cameras():
        if sim.time >= state["next"]:
            state["next"] = sim.time + 1.0 / camera_hz
            for camera in sim.camera_names:
                sim.render_rgbd(camera)

    sim.reset()
    controller.sync()
    controller.on_step = render_cameras if cameras_on else None
    poses = [pose_matrix((0.45, -0.20, 0.15), tcp_down_rotation(0.3)),
             pose_matrix((0.45, 0.20, 0.15), tcp_down_rotation(-0.3))]
    sim_start, wall_start = sim.time, time.perf_counter()
    try:
        index = 0
        while sim.time - sim_start < seconds:
            controller.move_to(poses[index % 2])
            index += 1
    finally:
        controller.on_step = None
    return (sim.time - sim_start) / max(time.perf_counter() - wall_start, 1e-9)


def run(out_dir: Path, quick: bool = False, trials: int | None = None, seed: int = 2024) -> dict:
    from tqdm import tqdm

    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    count = trials or (12 if quick else 60)
    sim = Simulation()
    controller = ArmController(sim)
    skill = PickPlaceSkill(sim, controller)
    plan = make_trials(count, seed, sim, controller)
    controller.ik.stats.solve_times_ms.clear()
    results = [run_trial(sim, skill, trial) for trial in tqdm(plan, desc="robot bench", unit="trial")]
    ik_times = list(controller.ik.stats.solve_times_ms)
    rtf_off = real_time_factor(sim, controller, cameras_on=False)
    rtf_on = real_time_factor(sim, controller, cameras_on=True)
    ok = [r for r in results if r.success]
    placed = [r for r in results if r.failure_reason == ""]
    payload = {
        "pick_place": {
            "trials": len(results),
            "success_rate": len(ok) / len(results),
            "position_error_m": _percentiles([r.position_error_m for r in placed], ("median", 50), ("p95", 95)),
            "yaw_error_deg": _percentiles([r.yaw_error_deg for r in placed], ("median", 50), ("p95", 95)),
            "cycle_time_s": {"sim_median": float(np.median([r.sim_time_s for r in results])),
                             "wall_median": float(np.median([r.wall_time_s for r in results]))},
            "cycle_time_lower_bound_s": float(np.median([r.lower_bound_s for r in results])),
            "attempts_mean": float(np.mean([r.attempts for r in results])),
            "failures": [{"trial": asdict(r.trial), "reason": r.failure_reason,
                          "position_error_m": r.position_error_m, "yaw_error_deg": r.yaw_error_deg}
                         for r in results if not r.success],
        },
        "ik": {"solve_time_ms": _percentiles(ik_times, ("median", 50), ("p99", 99)), "solves": len(ik_times)},
        "sim": {"real_time_factor": {"cameras_off": rtf_off, "cameras_on": rtf_on},
                "camera_setup": "both cameras RGB-D 640x480 at 10 Hz of simulated time",
                "physics_timestep_s": sim.timestep, "control_hz": controller.config.control_hz},
        "config": {"seed": seed, "quick": quick},
    }
    _plot(results, out_dir / "robot_errors.png")
    sim.close()
    return payload


def _plot(results: list[TrialResult], path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    figure, axes = plt.subplots(1, 2, figsize=(9, 3.5))
    axes[0].hist([r.position_error_m * 1000 for r in results], bins=20)
    axes[0].set_xlabel("position error (mm)")
    axes[1].hist([r.yaw_error_deg for r in results], bins=20)
    axes[1].set_xlabel("yaw error (deg, mod 180)")
    figure.suptitle(f"pick-and-place, {len(results)} trials")
    figure.tight_layout()
    tmp = path.with_suffix(".tmp.png")
    figure.savefig(tmp, dpi=100)
    plt.close(figure)
    tmp.replace(path)
