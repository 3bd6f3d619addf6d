"""`hiviscont bench perception`: TableSegmenter against the simulator's ground truth.

Seeded scenes of 5-12 house blocks (and, separately, zoo figurines) at least 0.025 m apart are
spawned in the pick and task areas of the robot's Simulation and seen by both cameras at 640x480.
Scores: mask IoU of matched objects, recall, precision, centroid error against the centre of
the object's tight box as it lies (Simulation.object_box_centre), yaw error of non-square
objects (modulo 180 degrees) and the segmenter's wall-clock latency per frame.
"""

from __future__ import annotations

import json
import math
import os
import time
from dataclasses import asdict, dataclass
from pathlib import Path

import cv2
import numpy as np
import torch
from tqdm import tqdm

from hiviscont.perception.evaluation import (sample_layout, sample_touching_layout, score_frame, summary,
                                             yaw_error_deg)
from hiviscont.perception.shipped import shipped_segmenter
from hiviscont.perception.segmenter import SegmenterConfig, TableSegmenter
from hiviscont.workcell import DEFAULT_WORKCELL

CAMERA_AREAS = {"pick_camera": DEFAULT_WORKCELL.pick_area, "task_camera": DEFAULT_WORKCELL.task_area}
GOALS = {  # metric path -> (comparison, target)
    "mask_iou.mean": (">=", 0.90),
    "recall": (">=", 0.99),
    "precision": (">=", 0.99),
    "centroid_error_m.p95": ("<=", 0.005),
    "yaw_error_deg.p95": ("<=", 5.0),
    "latency_ms.median": ("<=", 50.0),
}
# a real RGB-D camera's noise, light and touching objects (issue 25): 98 % found and right
REALISTIC_GOALS = {**GOALS, "recall": (">=", 0.98), "precision": (">=", 0.98)}


@dataclass(frozen=True)
class BenchConfig:
    house_scenes: int = 50
    zoo_scenes: int = 20
    min_objects: int = 5
    max_objects: int = 12
    max_figurines: int = 8
    gap_m: float = 0.025
    latency_repeats: int = 3
    seed: int = 2024

    @classmethod
    def quick(cls) -> "BenchConfig":
        return cls(house_scenes=4, zoo_scenes=2)


def _house_types() -> list[str]:
    from hiviscont.domains import blocks
    return list(blocks.house_leaves())


def _zoo_types() -> list[str]:
    from hiviscont.domains import blocks
    from hiviscont.domains.hierarchy import load_domain
    return [leaf for leaf in load_domain("zoo").leaves if not blocks.is_block(leaf)]


def _is_elongated(size_xyz, ratio: float = 1.25) -> bool:
    length, width = max(size_xyz[0], size_xyz[1]), min(size_xyz[0], size_xyz[1])
    return length >= ratio * width


class _Collector:
    def __init__(self) -> None:
        self.ious: list[float] = []
        self.centroid_errors: list[float] = []
        self.yaw_errors: list[float] = []
        self.latencies_ms: list[float] = []
        self.first_run_ms: list[float] = []
        self.cpu_ms: list[float] = []
        self.truth = 0
        self.detections = 0
        self.true_positives = 0
        self.frames = 0
        self.ignored = 0

    def metrics(self) -> dict:
        return {
            "frames": self.frames,
            "objects": self.truth,
            "ignored_border_objects": self.ignored,
            "mask_iou": summary(self.ious, {"mean": -1, "p05": 0.05}),
            "recall": self.true_positives / self.truth if self.truth else None,
            "precision": self.true_positives / self.detections if self.detections else None,
            "centroid_error_m": summary(self.centroid_errors, {"median": 0.5, "p95": 0.95, "max": 1.0}),
            "yaw_error_deg": summary(self.yaw_errors, {"median": 0.5, "p95": 0.95, "max": 1.0}),
            "yaw_objects": len(self.yaw_errors),
            "latency_ms": summary(self.latencies_ms, {"median": 0.5, "p95": 0.95}),
            "latency_first_run_ms": summary(self.first_run_ms, {"median": 0.5, "p95": 0.95}),
            "cpu_ms": summary(self.cpu_ms, {"median": 0.5, "p95": 0.95}),
        }


def _lookup(metrics: dict, path: str):
    value = metrics
    for key in path.split("."):
        value = value.get(key) if isinstance(value, dict) else None
    return value


def _goals(metrics: dict, goals: dict = GOALS) -> dict:
    out = {}
    for path, (comparison, target) in goals.items():
        value = _lookup(metrics, path)
        met = value is not None and (value >= target if comparison == ">=" else value <= target)
        out[path] = {"target": f"{comparison} {target}", "value": value, "met": bool(met)}
    return out


def _plot(out_dir: Path, collector: _Collector, example) -> list[str]:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    written = []
    fig, axes = plt.subplots(1, 4, figsize=(16, 3.5))
    axes[0].hist(collector.ious, bins=40, color="tab:blue")
    axes[0].set_title("mask IoU")
    axes[1].hist(np.asarray(collector.centroid_errors) * 1000, bins=40, color="tab:green")
    axes[1].set_title("centroid error (mm)")
    axes[2].hist(collector.yaw_errors, bins=40, color="tab:orange")
    axes[2].set_title("yaw error (deg, non-square)")
    axes[3].hist(collector.latencies_ms, bins=40, color="tab:red")
    axes[3].set_title("latency (ms / frame)")
    fig.tight_layout()
    path = out_dir / "perception_errors.png"
    fig.savefig(path, dpi=90)
    plt.close(fig)
    written.append(path.name)
    if example is not None:
        rgb, detections = example
        overlay = rgb.astype(np.float32).copy()
        colours = plt.get_cmap("tab20")(np.arange(20))[:, :3] * 255
        for k, det in enumerate(detections):
            overlay[det.mask] = 0.45 * overlay[det.mask] + 0.55 * colours[k % 20]
        fig, ax = plt.subplots(figsize=(8, 6))
        ax.imshow(overlay.astype(np.uint8))
        for det in detections:
            x0, y0, x1, y1 = det.bbox_xyxy
            ax.add_patch(plt.Rectangle((x0, y0), x1 - x0, y1 - y0, fill=False, color="white", lw=1))
            c = det.centroid_base
            ax.text(x0, y0 - 2, f"{det.id}: ({c[0]:.3f}, {c[1]:.3f}) yaw {math.degrees(det.footprint.yaw):.0f}",
                    color="white", fontsize=6)
        ax.set_axis_off()
        path = out_dir / "perception_example.png"
        fig.savefig(path, dpi=100, bbox_inches="tight")
        plt.close(fig)
        written.append(path.name)
    return written


def scene_requests(rng: np.random.Generator, types: list[str], sizes: dict[str, tuple[float, float, float]],
                   count_range: tuple[int, int], gap_m: float, clutter_key: list[int] | None = None,
                   close: bool = False) -> list:
    """SpawnRequests for one scene: in each camera's area, count_range objects of types drawn by
    rng; with clutter_key, up to two props of no domain per area (a lab table's clutter, drawn
    from their own generator); close: objects touching or up to 5 mm apart (the simulator spawns
    footprints no closer than SPAWN_CLEARANCE), else at least gap_m apart."""
    from hiviscont.domains.props import prop_types
    from hiviscont.robot.simulation import SPAWN_CLEARANCE, SpawnRequest

    requests = []
    for area in CAMERA_AREAS.values():
        count = int(rng.integers(count_range[0], count_range[1] + 1))
        chosen = [types[i] for i in rng.integers(0, len(types), size=count)]
        if clutter_key is not None:
            clutter = np.random.default_rng([*clutter_key, len(requests)])
            chosen += [str(t) for t in clutter.choice(prop_types(), size=int(clutter.integers(0, 3)))]
        layout = (sample_touching_layout(rng, chosen, sizes, area, min_gap=SPAWN_CLEARANCE + 0.0001) if close
                  else sample_layout(rng, chosen, sizes, area, gap=gap_m))
        requests += [SpawnRequest("", placed.object_type, (placed.x, placed.y, 0.0), placed.yaw) for placed in layout]
    return requests


def _run_scenes(sim, segmenter: TableSegmenter, domain: str, scenes: int, config: BenchConfig,
                collectors: dict[str, _Collector], seed_offset: int, progress, sensor=None) -> tuple | None:
    """`sensor` (a robot.sensor_model.SensorModel): each scene gets its own lighting and table
    colour, and every frame the camera's noise, before the segmenter sees it."""
    from hiviscont.robot.sensor_model import SceneAppearance, SimulatedCamera
    from hiviscont.robot.simulation import object_size

    from hiviscont.domains.props import prop_types

    types = _house_types() if domain == "house" else _zoo_types()
    sizes = {t: tuple(float(v) for v in object_size(t)) for t in [*types, *prop_types()]}
    most = config.max_objects if domain == "house" else config.max_figurines
    example = None
    for scene in range(scenes):
        rng = np.random.default_rng([config.seed, seed_offset, scene])
        sim.reset()
        if sensor is not None:
            sim.set_appearance(SceneAppearance.draw(np.random.default_rng([config.seed, seed_offset, scene, 1])))
        # realistic scenes: clutter, and every other one laid out close
        sim.spawn(scene_requests(rng, types, sizes, (config.min_objects, most), config.gap_m,
                                 clutter_key=[config.seed, seed_offset, scene, 3] if sensor is not None else None,
                                 close=sensor is not None and scene % 2 == 1))
        truth_poses = {pose.name: pose for pose in sim.ground_truth()}
        # where each object stands: its tight box's centre (a tilted figurine's body origin is not)
        truth_centres = {name: sim.object_box_centre(name) for name in truth_poses}
        for camera in CAMERA_AREAS:
            rgb, depth = sim.render_rgbd(camera)
            truth_masks = sim.render_instance_masks(camera)
            intrinsics, pose = sim.camera_intrinsics(camera), sim.camera_pose(camera)
            if sensor is not None:
                seed = [config.seed, seed_offset, scene, 2, list(CAMERA_AREAS).index(camera)]
                rgb, depth = SimulatedCamera.for_scene(sensor, intrinsics, seed).measure(rgb, depth)
            # Best of a few runs per frame: the machine is shared, and another process taking the
            # core mid-frame measures that process, not the segmenter. The first run and the CPU
            # time are recorded too.
            walls, cpus = [], []
            for _ in range(config.latency_repeats):
                start, start_cpu = time.perf_counter(), time.process_time()
                detections = segmenter.segment(rgb, depth, intrinsics, pose)
                walls.append((time.perf_counter() - start) * 1000.0)
                cpus.append((time.process_time() - start_cpu) * 1000.0)
            latency_ms = min(walls)
            score = score_frame([d.mask for d in detections], truth_masks)
            for key in (f"{domain}", f"{domain}/{camera}"):
                c = collectors.setdefault(key, _Collector())
                c.frames += 1
                c.latencies_ms.append(latency_ms)
                c.first_run_ms.append(walls[0])
                c.cpu_ms.append(min(cpus))
                c.truth += score.ground_truth
                c.detections += score.detections
                c.true_positives += score.true_positives
                c.ignored += len(score.ignored)
                for match in score.matches:
                    detection, truth = detections[match.detection], truth_poses[match.name]
                    c.ious.append(match.iou)
                    c.centroid_errors.append(float(np.linalg.norm(detection.centroid_base
                                                                  - np.asarray(truth_centres[match.name]))))
                    if _is_elongated(sim.object_size(match.name)):
                        c.yaw_errors.append(yaw_error_deg(detection.footprint.yaw, truth.yaw))
            if example is None and camera == "pick_camera":
                example = (rgb, detections)
        progress.update(1)
    return example


def machine_reference_ms(repeats: int = 7) -> float:
    """Best-of-`repeats` milliseconds of a fixed workload like a frame's, on the threads set now: a
    5x5 median filter of a 640x480 depth image, a 16-channel 3x3 convolution over a 120x160 map
    and a sort of 300k values. The segmenter's code is not in it, so the ratio of latency to it
    compares machines."""
    rng = np.random.default_rng(0)
    depth = rng.uniform(0.4, 0.9, (480, 640)).astype(np.float32)
    values = rng.random(300_000)
    conv = torch.nn.Conv2d(16, 16, 3, padding=1).eval()
    features = torch.from_numpy(rng.random((1, 16, 120, 160), dtype=np.float32))
    best = math.inf
    with torch.inference_mode():
        for _ in range(repeats):
            start = time.perf_counter()
            cv2.medianBlur(depth, 5)
            conv(features)
            np.sort(values)
            best = min(best, time.perf_counter() - start)
    return best * 1000.0


def run(out_dir: Path, quick: bool = False) -> dict:
    from hiviscont.robot.sensor_model import SensorModel
    from hiviscont.robot.simulation import Simulation

    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    config = BenchConfig.quick() if quick else BenchConfig()
    segmenter = shipped_segmenter(SegmenterConfig())
    sim = Simulation()
    # Measure as the perception node runs: OpenCV and torch single-threaded (perception_node.main
    # does the same).
    cv2_threads, torch_threads = cv2.getNumThreads(), torch.get_num_threads()
    cv2.setNumThreads(1)
    torch.set_num_threads(1)
    reference_before_ms = machine_reference_ms()
    collectors: dict[str, _Collector] = {}
    zoo_available = True
    try:
        zoo_types = _zoo_types()
    except Exception:  # noqa: BLE001 - the zoo is optional for this benchmark
        zoo_types, zoo_available = [], False
    total = config.house_scenes + (config.zoo_scenes if zoo_available and zoo_types else 0)
    with tqdm(total=total, desc="perception bench (scenes)") as progress:
        # Warm-up frame: the first render creates the GL context; the first segment call fills caches.
        example = _run_scenes(sim, segmenter, "house", config.house_scenes, config, collectors, 0, progress)
        if zoo_available and zoo_types:
            _run_scenes(sim, segmenter, "zoo", config.zoo_scenes, config, collectors, 1, progress)
    realistic: dict[str, _Collector] = {}
    with tqdm(total=total, desc="perception bench (realistic sensors)") as progress:
        _run_scenes(sim, segmenter, "house", config.house_scenes, config, realistic, 0, progress, SensorModel())
        if zoo_available and zoo_types:
            _run_scenes(sim, segmenter, "zoo", config.zoo_scenes, config, realistic, 1, progress, SensorModel())
    reference_after_ms = machine_reference_ms()
    sim.set_appearance(None)
    sim.close()
    cv2.setNumThreads(cv2_threads)
    torch.set_num_threads(torch_threads)

    house = collectors["house"].metrics()
    result = {
        "benchmark": "perception",
        "description": "TableSegmenter vs the simulator's instance masks and object poses, 640x480, "
                       "headline figures over house-block scenes on both cameras; zoo figurine scenes "
                       "under 'zoo', everything together under 'all_objects'",
        "config": asdict(config),
        "segmenter": asdict(segmenter.config),
        "scenes": config.house_scenes,
        **{k: v for k, v in house.items()},
        "goals": _goals(house),
        "by_camera": {name.split("/")[1]: c.metrics() for name, c in collectors.items()
                      if name.startswith("house/")},
    }
    if "zoo" in collectors:
        result["zoo"] = {"scenes": config.zoo_scenes, **collectors["zoo"].metrics(),
                         "by_camera": {name.split("/")[1]: c.metrics() for name, c in collectors.items()
                                       if name.startswith("zoo/")}}
    everything = _Collector()
    for name in ("house", "zoo"):
        if name in collectors:
            for attr in ("ious", "centroid_errors", "yaw_errors", "latencies_ms", "first_run_ms", "cpu_ms"):
                getattr(everything, attr).extend(getattr(collectors[name], attr))
            for attr in ("truth", "detections", "true_positives", "frames", "ignored"):
                setattr(everything, attr, getattr(everything, attr) + getattr(collectors[name], attr))
    result["all_objects"] = everything.metrics()
    # the same scenes through robot.sensor_model (depth and colour noise, per-scene light and table)
    realistic_house = realistic["house"].metrics()
    result["realistic"] = {
        "description": "the same scenes with the RGB-D sensor model (hiviscont.robot.sensor_model) and per-scene "
                       "lighting and table colour, up to two clutter props of no domain per area "
                       "(hiviscont.domains.props, scored as objects); every other scene laid out close "
                       "(sides 0.2-5 mm apart: touching, as far as a camera can tell)",
        **realistic_house, "goals": _goals(realistic_house, REALISTIC_GOALS),
        "by_camera": {name.split("/")[1]: c.metrics() for name, c in realistic.items() if name.startswith("house/")},
    }
    if "zoo" in realistic:
        realistic_zoo = realistic["zoo"].metrics()
        result["realistic"]["zoo"] = {**realistic_zoo, "goals": _goals(realistic_zoo, REALISTIC_GOALS)}
    result["machine"] = {"cpus": os.cpu_count(), "load_average_1_5_15": [round(v, 2) for v in os.getloadavg()],
                         "reference_ms": {"before": round(reference_before_ms, 3), "after": round(reference_after_ms, 3)},
                         "latency_note": "latency_ms = best of latency_repeats runs per frame (wall clock), "
                                         "median/p95 over frames; cpu_ms = process CPU time of the best run; "
                                         "OpenCV single-threaded as in the node; reference_ms = a fixed "
                                         "workload (machine_reference_ms) before and after the scenes: "
                                         "latency / reference_ms compares machines"}
    result["plots"] = _plot(out_dir, collectors["house"], example)
    result["all_goals_met"] = all(goal["met"] for goal in result["goals"].values())
    return json.loads(json.dumps(result))  # plain JSON types only
