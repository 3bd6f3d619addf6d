"""Robot benchmark: seeded, perception-driven pick-and-place trials, IK timing and simulation speed.

`hiviscont bench robot --out DIR` writes DIR/robot.json (and DIR/robot_errors.png).
Each trial: reset, spawn one object (cycling through every house block and zoo figurine in a
seeded order) at a random pose in the pick area, segment the pick camera's rendered frame with
the project's segmenter and pick what it found (its centroid and footprint; the simulator is not
asked), place it at a random task-area pose. The skill's own hooks see only camera frames. After
the trial the simulator's ground truth scores it: distance between the placed object's centre
(the centre of its tight box as it lies, which is the body origin for an upright block but not
for a figurine resting tilted) and the target, and yaw difference modulo 180 degrees (a
footprint has no front), 90 for square blocks, and none for the round flora (a square footprint
without an axis). With the placement check on, a placed object seen off its target is put down
again (`place_correction_rate`).
"""

from __future__ import annotations

import math
import threading
import time
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np

from hiviscont.domains.blocks import house_leaves, is_block
from hiviscont.domains.figurines import figurine_leaves
from hiviscont.perception.shipped import shipped_segmenter
from hiviscont.robot.controller import ArmController
from hiviscont.robot.ik import pose_matrix
from hiviscont.robot.pick_place import (PickPlaceRequest, PickPlaceSkill, is_square, tcp_down_rotation,
                                        wrap_angle)
from hiviscont.robot.sensing import (camera_looking_down_at, depth_occupancy, estimate_from_footprint,
                                     placement_locator, segmenter_perceiver, simulated_cameras)
from hiviscont.robot.sensor_model import SceneAppearance, SensorModel, SimulatedCamera
from hiviscont.robot.simulation import Simulation, SpawnRequest, object_size

AREA_MARGIN = 0.05
SUCCESS_POSITION_M = 0.01
SUCCESS_YAW_DEG = 10.0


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
    message: str
    attempts: int
    position_error_m: float
    yaw_error_deg: float
    # centres are the objects' tight-box centres as they lie (Simulation.object_box_centre)
    estimate_error_m: float  # perceived centre vs the true one, before the pick
    sim_time_s: float
    wall_time_s: float
    time_optimal_s: float
    body_origin_error_m: float = math.inf  # the body frame's origin instead of the box centre
    place_corrections: int = 0  # put down again after the camera saw it off its target


def bench_object_types() -> list[str]:
    return [*house_leaves(), *figurine_leaves()]


def make_trials(count: int, seed: int, controller: ArmController, workcell) -> list[Trial]:
    rng = np.random.default_rng(seed)
    types = bench_object_types()
    order = [types[i] for i in rng.permutation(len(types))]
    trials = []
    while len(trials) < count:
        object_type = order[len(trials) % len(order)]
        pick_xy = _sample_in(rng, workcell.pick_area)
        place_xy = _sample_in(rng, workcell.task_area)
        pick_yaw = float(rng.uniform(-math.pi, math.pi))
        place_yaw = float(rng.choice([0.0, math.pi / 2]))
        # Reachable: the grasp pose has an IK solution (checked, not assumed).
        height = object_size(object_type)[2]
        grasp = pose_matrix((*pick_xy, max(height - 0.01, 0.011)), tcp_down_rotation(pick_yaw))
        _, ok = controller.ik.solve(grasp, np.asarray(controller.sim.config.home_q))
        if ok:
            trials.append(Trial(len(trials), object_type, pick_xy, pick_yaw, place_xy, place_yaw))
    return trials


def _sample_in(rng, area) -> tuple[float, float]:
    (cx, cy), (sx, sy) = area.centre_xy, area.size_xy
    return (float(cx + rng.uniform(-1, 1) * (sx / 2 - AREA_MARGIN)),
            float(cy + rng.uniform(-1, 1) * (sy / 2 - AREA_MARGIN)))


class PerceptionBench:
    """The skill wired to camera frames only, as the sim_robot node wires it."""

    def __init__(self, sim: Simulation, controller: ArmController, camera: str = "pick_camera",
                 sensor_model=None):
        self.sim, self.controller, self.camera = sim, controller, camera
        # realistic sensors (a robot.sensor_model.SensorModel): each trial's lighting, table and camera
        # automatics drawn from its index, fresh noise in every frame
        self.sensor_model = sensor_model
        self.sensors: dict = {}
        self.frames = simulated_cameras(sim, self.sensors.get)
        self.segmenter = shipped_segmenter()
        poses = {name: sim.camera_pose(name) for name in sim.camera_names}
        intrinsics = {name: sim.camera_intrinsics(name) for name in sim.camera_names}
        locate = placement_locator(self.frames, self.segmenter,
                                   lambda point: camera_looking_down_at(point, poses, intrinsics))
        self.skill = PickPlaceSkill(sim, controller, segmenter_perceiver(self.frames, self.segmenter, camera),
                                    depth_occupancy(self.frames, sim.camera_names), locate_placed=locate)

    def perceive(self, near_xy: tuple[float, float]):
        """The segmenter's detection nearest near_xy in a fresh pick-camera frame (None if none)."""
        frame = self.frames(self.camera)
        detections = self.segmenter.segment(frame.rgb, frame.depth, frame.intrinsics, frame.pose)
        if not detections:
            return None
        best = min(detections, key=lambda d: math.dist(d.centroid_base[:2], near_xy))
        return estimate_from_footprint(best.centroid_base, best.footprint)


    def new_scene(self, seed: int) -> None:
        if self.sensor_model is None:
            return
        self.sim.set_appearance(SceneAppearance.draw(np.random.default_rng([seed, 1])))
        self.sensors.clear()
        for number, camera in enumerate(self.sim.camera_names):
            self.sensors[camera] = SimulatedCamera.for_scene(self.sensor_model, self.sim.camera_intrinsics(camera),
                                                             [seed, 2, number])


def run_trial(bench: PerceptionBench, trial: Trial) -> TrialResult:
    sim = bench.sim
    sim.reset()
    bench.new_scene(trial.index)
    bench.controller.sync()
    (name,) = sim.spawn([SpawnRequest("", trial.object_type, (*trial.pick_xy, 0.0), trial.pick_yaw)])
    sim.step(0.2)
    truth = sim.object_box_centre(name)  # scoring only
    estimate = bench.perceive(trial.pick_xy)
    if estimate is None:
        return TrialResult(trial, False, "perception", "the segmenter found nothing", 0, math.inf, math.inf,
                           math.inf, 0.0, 0.0, 0.0)
    estimate_error = math.dist(estimate.position, truth)
    target = (*trial.place_xy, estimate.size[2] / 2)
    result = bench.skill.run(PickPlaceRequest(estimate, target, trial.place_yaw))
    placed = sim.object_pose(name)  # scoring only
    true_target = (*trial.place_xy, sim.object_size(name)[2] / 2)
    position_error = math.dist(sim.object_box_centre(name), true_target)
    yaw_error = yaw_error_deg(placed.yaw, trial.place_yaw, sim.object_size(name), trial.object_type)
    yaw_ok = math.isnan(yaw_error) or yaw_error <= SUCCESS_YAW_DEG
    success = result.success and position_error <= SUCCESS_POSITION_M and yaw_ok
    return TrialResult(trial, success, result.failure_reason, result.message, result.attempts, position_error,
                       yaw_error, estimate_error, result.sim_time_s, result.wall_time_s, result.time_optimal_s,
                       math.dist(placed.position, true_target), result.place_corrections)


def yaw_error_deg(yaw: float, target: float, size, object_type: str) -> float:
    """Yaw difference modulo the footprint's symmetry: a half turn, a quarter turn for square blocks;
    NaN (not scored) for figurines with a square footprint (the round flora), which have no axis."""
    if is_square(size) and not is_block(object_type):
        return math.nan
    fold = 4 if is_square(size) else 2
    return math.degrees(abs(wrap_angle(fold * (yaw - target))) / fold)


def _percentiles(values, *qs) -> dict:
    array = np.asarray([v for v in values if math.isfinite(v)], dtype=float)
    if array.size == 0:
        return {name: None for name, _ in qs}
    return {name: float(np.percentile(array, q)) for name, q in qs}


def real_time_factor(bench: PerceptionBench, cameras_on: bool, trials: list[Trial], camera_hz: float = 10.0,
                     ) -> float:
    """Simulated seconds per wall second over pick-and-place cycles run as fast as the machine
    allows, with (cameras_on) a second thread rendering both cameras' RGB-D at camera_hz of wall
    time meanwhile, as the sim_robot node's camera timer does."""
    stop = threading.Event()

    def render_cameras() -> None:
        period = 1.0 / camera_hz
        next_frame = time.monotonic()
        while not stop.is_set():
            for camera in bench.sim.camera_names:
                bench.sim.render_rgbd(camera)
            next_frame += period
            stop.wait(max(0.0, next_frame - time.monotonic()))

    renderer = threading.Thread(target=render_cameras, daemon=True) if cameras_on else None
    sim_total, wall_total = 0.0, 0.0
    if renderer is not None:
        renderer.start()
    try:
        for trial in trials:
            result = run_trial(bench, trial)
            sim_total += result.sim_time_s
            wall_total += result.wall_time_s
    finally:
        stop.set()
        if renderer is not None:
            renderer.join()
    return sim_total / max(wall_total, 1e-9)


def summarise(results: list[TrialResult]) -> dict:
    """Success, accuracy and failures of a set of trials (the pick_place section of robot.json)."""
    ok = [r for r in results if r.success]
    placed = [r for r in results if r.failure_reason == ""]
    timed = [r for r in results if r.failure_reason == "" and r.time_optimal_s > 0]
    return {
        "trials": len(results),
        "estimate_source": "perception",
        "object_types": sorted({r.trial.object_type for r in results}),
        "success_rate": len(ok) / len(results),
        "first_attempt_rate": sum(1 for r in ok if r.attempts == 1) / len(results),
        "position_error_m": _percentiles([r.position_error_m for r in placed], ("median", 50), ("p95", 95)),
        "yaw_error_deg": _percentiles([r.yaw_error_deg for r in placed], ("median", 50), ("p95", 95)),
        "position_error_body_origin_m": _percentiles([r.body_origin_error_m for r in placed], ("median", 50),
                                                     ("p95", 95)),
        "position_error_m_by_kind": {
            kind: _percentiles([r.position_error_m for r in placed if is_block(r.trial.object_type) == block],
                               ("median", 50), ("p95", 95))
            for kind, block in (("blocks", True), ("figurines", False))},
        "estimate_error_m": _percentiles([r.estimate_error_m for r in results], ("median", 50), ("p95", 95)),
        "cycle_time_s": {"sim_median": float(np.median([r.sim_time_s for r in results])),
                         "wall_median": float(np.median([r.wall_time_s for r in results]))},
        "cycle_time_lower_bound_s": float(np.median([r.time_optimal_s for r in timed])) if timed else None,
        "attempts_mean": float(np.mean([r.attempts for r in results])),
        "place_correction_rate": sum(1 for r in results if r.place_corrections) / len(results),
        "success_rule": f"placed, centre within {SUCCESS_POSITION_M * 1000:.0f} mm and yaw within "
                        f"{SUCCESS_YAW_DEG:.0f} degrees of the target (mod 180, mod 90 for square blocks; "
                        "not scored for figurines with a square footprint, which have no axis)",
        "failures": [{"trial": asdict(r.trial), "reason": r.failure_reason, "message": r.message,
                      "position_error_m": r.position_error_m, "yaw_error_deg": r.yaw_error_deg}
                     for r in results if not r.success],
    }


def run(out_dir: Path, quick: bool = False, trials: int | None = None, seed: int = 2024) -> dict:
    from tqdm import tqdm

    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    count = trials or (12 if quick else 100)
    sim = Simulation()
    controller = ArmController(sim)
    bench = PerceptionBench(sim, controller)
    plan = make_trials(count, seed, controller, sim.config.world.workcell)
    controller.ik.stats.solve_times_ms.clear()
    results = [run_trial(bench, trial) for trial in tqdm(plan, desc="robot bench", unit="trial")]
    ik_times = list(controller.ik.stats.solve_times_ms)
    speed_trials = plan[:4 if quick else 10]
    rtf_off = real_time_factor(bench, False, speed_trials)
    rtf_on = real_time_factor(bench, True, speed_trials)
    timed = [r for r in results if r.failure_reason == "" and r.time_optimal_s > 0]
    ratios = [r.sim_time_s / r.time_optimal_s for r in timed]
    realistic_bench = PerceptionBench(sim, controller, sensor_model=SensorModel())
    realistic = [run_trial(realistic_bench, trial) for trial in tqdm(plan, desc="robot bench (realistic sensors)",
                                                                        unit="trial")]
    sim.set_appearance(None)
    payload = {
        "pick_place": summarise(results),
        "cycle": {
            "sim_s": {"median": float(np.median([r.sim_time_s for r in timed])) if timed else None},
            "time_optimal_s": {"median": float(np.median([r.time_optimal_s for r in timed])) if timed else None},
            "ratio": {"median": float(np.median(ratios)) if ratios else None,
                      "p95": float(np.percentile(ratios, 95)) if ratios else None},
            "bound": "the cycle's own joint waypoints visited rest to rest, each joint on its time-optimal "
                     "profile under the FR3's velocity, acceleration and jerk limits (ruckig); gripper "
                     "actuation and convergence checks are in the cycle, not in the bound",
        },
        "ik": {"solve_time_ms": _percentiles(ik_times, ("median", 50), ("p99", 99)), "solves": len(ik_times),
               "solve_ms": _percentiles(ik_times, ("median", 50), ("p99", 99))},
        "sim": {"real_time_factor": {"cameras_off": rtf_off, "cameras_on": rtf_on},
                "camera_setup": "both cameras RGB-D 640x480 at 10 Hz of wall time, on a second thread",
                "physics_timestep_s": sim.timestep, "control_hz": controller.config.control_hz},
        "real_time_factor": {"cameras_off": rtf_off, "cameras_on": rtf_on},
        # the same trials with the RGB-D sensor model: each trial's lighting, table and camera automatics
        "realistic": {"description": "the same trials with the RGB-D sensor model (robot.sensor_model): "
                                     "lighting, table colour and camera automatics drawn per trial, fresh "
                                     "depth and colour noise in every frame",
                      **summarise(realistic)},
        "config": {"seed": seed, "quick": quick},
    }
    _plot(results, out_dir / "robot_errors.png")
    sim.close()
    return payload


def _plot(results: list[TrialResult], path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    placed = [r for r in results if math.isfinite(r.position_error_m)]
    figure, axes = plt.subplots(1, 3, figsize=(12, 3.5))
    axes[0].hist([r.position_error_m * 1000 for r in placed], bins=20)
    axes[0].set_xlabel("position error (mm)")
    axes[1].hist([r.yaw_error_deg for r in placed if math.isfinite(r.yaw_error_deg)], bins=20)
    axes[1].set_xlabel("yaw error (deg, mod 180)")
    axes[2].hist([r.sim_time_s / r.time_optimal_s for r in placed if r.time_optimal_s > 0], bins=20)
    axes[2].set_xlabel("cycle time / time-optimal bound")
    figure.suptitle(f"perception-driven pick-and-place, {len(results)} trials")
    figure.tight_layout()
    tmp = path.with_suffix(".tmp.png")
    figure.savefig(tmp, dpi=100)
    plt.close(figure)
    tmp.replace(path)
