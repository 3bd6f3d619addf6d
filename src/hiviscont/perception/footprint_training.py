"""Training FootprintNet on the project's own renders (`hiviscont train-footprints`).

Scenes like the perception benchmark's, from seeds of their own: zoo figurines or house blocks
with clutter props in both areas, every other scene laid out touching, three in four seen through
the RGB-D sensor model (the rest with exact depth). House scenes teach it the blocks whose noisy
outline reads as irregular and the props. The segmenter runs as it does at run time; each of its
irregular footprints that matches a simulated object (mask IoU, as the benchmark scores) gives one
example: the raster of its visible points, and as targets the object's box centre and heading
from the simulator. The heading counts only for elongated objects (a ball has none). Mirroring
across the viewing direction doubles the examples. Held-out scenes give the centre and heading
errors before and after refinement.
"""

from __future__ import annotations

import math
import time
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np

from hiviscont.perception.footprint_net import (HEIGHT_SCALE_M, FootprintNetConfig, FootprintQuery, LearnedFootprints,
                                                build_network, context_reach_m, footprint_features, view_frame)


@dataclass(frozen=True)
class FootprintTrainingConfig:
    scenes: int = 2000
    validation_scenes: int = 40
    house_every: int = 2          # every other scene is a house scene, the rest zoo
    clean_every: int = 4          # every fourth scene with exact depth
    apart_every: int = 2          # every other scene laid out apart, the rest touching
    steps: int = 12000
    batch_size: int = 64
    learning_rate: float = 2e-3
    heading_weight: float = 1.0
    threads: int = 2
    workers: int = 1              # processes rendering scenes (the examples do not depend on it)
    scenes_per_process: int = 20  # scenes rendered in one run (the examples depend on it)
    seed: int = 43                # scenes are drawn from [seed, ...]; the benchmarks use others
    network: FootprintNetConfig = FootprintNetConfig()

    @classmethod
    def tiny(cls) -> "FootprintTrainingConfig":
        return cls(scenes=3, validation_scenes=1, steps=20, batch_size=8)


@dataclass
class FootprintExample:
    raster: np.ndarray     # (len(FEATURES), cells, cells) float32
    scalars: np.ndarray    # (SCALARS,) float32
    target: np.ndarray     # (5,) offset along / across the view (cm), cos and sin of twice the heading,
                           # the box top's offset from the measured top (cm)
    heading_counts: bool   # elongated: the heading is scored
    visible: tuple[float, float, float]   # the visible footprint's centre error (m), heading error
                                          # (deg) and the measured top's error (m)


class _RecordingRefiner:
    """Keeps the segmenter's queries (with their context) and leaves its footprints as they are."""

    def __init__(self, network: FootprintNetConfig) -> None:
        self.queries: list[FootprintQuery] = []
        self.context_cell_m = network.cell_m if network.context else None
        self.context_reach_m = context_reach_m(network)

    def refine(self, queries: list[FootprintQuery]) -> list[tuple[np.ndarray, float, float]]:
        self.queries.extend(queries)
        return [(q.centre_ab, q.yaw, q.top_m) for q in queries]


def render_examples(config: FootprintTrainingConfig, scenes: int, seed_offset: int, progress=None
                    ) -> list[FootprintExample]:
    """Examples of scenes 0 .. scenes - 1, in scene order. Scenes go in runs of
    config.scenes_per_process, each with a fresh simulation and segmenter (whose table plane
    carries over from frame to frame) and one torch thread, so the examples are the same whether
    config.workers processes share the runs or this one renders them all."""
    from hiviscont.perception.training_scenes import render_in_runs

    return render_in_runs(_render_scenes, config, scenes, seed_offset, progress)


def _render_scenes(config: FootprintTrainingConfig, seed_offset: int, first: int, scenes: int) -> list[FootprintExample]:
    from hiviscont.domains.props import prop_types
    from hiviscont.perception.bench import CAMERA_AREAS, _house_types, _is_elongated, _zoo_types, scene_requests
    from hiviscont.perception.evaluation import score_frame, yaw_error_deg
    from hiviscont.perception.shipped import shipped_segmenter
    from hiviscont.robot.sensor_model import SceneAppearance, SensorModel, SimulatedCamera
    from hiviscont.robot.simulation import Simulation, object_size

    zoo, house = _zoo_types(), _house_types()
    sizes = {t: tuple(float(v) for v in object_size(t)) for t in [*zoo, *house, *prop_types()]}
    recorder = _RecordingRefiner(config.network)
    segmenter = shipped_segmenter(footprints=recorder)
    sensor = SensorModel()
    examples: list[FootprintExample] = []
    sim = Simulation()
    try:
        for scene in range(first, first + scenes):
            rng = np.random.default_rng([config.seed, seed_offset, scene])
            is_house = scene % config.house_every == config.house_every - 1
            # counted within each domain's scenes, so both get clean and touching ones
            number = scene // config.house_every
            clean = number % config.clean_every == config.clean_every - 1
            sim.reset()
            sim.set_appearance(None if clean else SceneAppearance.draw(np.random.default_rng([config.seed, seed_offset, scene, 1])))
            sim.spawn(scene_requests(rng, house if is_house else zoo, sizes, (3, 8 if is_house else 6), 0.025,
                                     clutter_key=[config.seed, seed_offset, scene, 3],
                                     close=number % config.apart_every != config.apart_every - 1))
            poses = {p.name: p for p in sim.ground_truth()}
            centres = {name: np.asarray(sim.object_box_centre(name)) for name in poses}
            for index, camera in enumerate(CAMERA_AREAS):
                rgb, depth = sim.render_rgbd(camera)
                intrinsics, pose = sim.camera_intrinsics(camera), sim.camera_pose(camera)
                if not clean:
                    rgb, depth = SimulatedCamera.for_scene(sensor, intrinsics,
                                                           [config.seed, seed_offset, scene, 2, index]).measure(rgb, depth)
                recorder.queries.clear()
                detections = segmenter.segment(rgb, depth, intrinsics, pose)
                if not recorder.queries:
                    continue
                table = segmenter.last_table
                origin, e1, e2 = table.in_plane_axes()
                query_centres = np.array([q.centre_ab for q in recorder.queries])
                score = score_frame([d.mask for d in detections], sim.render_instance_masks(camera))
                for match in score.matches:
                    c = detections[match.detection].centroid_base - origin
                    distances = np.linalg.norm(query_centres - [c @ e1, c @ e2], axis=1)
                    nearest = int(np.argmin(distances))
                    if distances[nearest] > 1e-5:
                        continue  # a box-like footprint: not refined
                    query = recorder.queries[nearest]
                    truth = centres[match.name] - origin
                    truth_ab = np.array([truth @ e1, truth @ e2])
                    truth_top = 2.0 * float(truth @ table.normal)   # the box stands on the table
                    rotation = view_frame(query)
                    offset = (truth_ab - np.asarray(query.centre_ab)) @ rotation / HEIGHT_SCALE_M
                    alpha = math.atan2(rotation[1, 0], rotation[0, 0])
                    relative = 2.0 * (poses[match.name].yaw - alpha)
                    raster, scalars = footprint_features(query, config.network)
                    elongated = bool(_is_elongated(sim.object_size(match.name)))
                    examples.append(FootprintExample(
                        raster, scalars, np.array([*offset, math.cos(relative), math.sin(relative),
                                                   (truth_top - query.top_m) / HEIGHT_SCALE_M], np.float32),
                        elongated, (float(np.linalg.norm(truth_ab - query.centre_ab)),
                                    yaw_error_deg(query.yaw, poses[match.name].yaw), abs(truth_top - query.top_m))))
    finally:
        sim.set_appearance(None)
        sim.close()
    return examples


def _batch(examples: list[FootprintExample], chosen: np.ndarray, mirror: np.ndarray):
    raster = np.stack([examples[i].raster for i in chosen])
    target = np.stack([examples[i].target for i in chosen]).copy()
    raster[mirror] = raster[mirror][:, :, ::-1, :]   # rows run across the view
    target[mirror, 1] *= -1.0                        # across-view offset
    target[mirror, 3] *= -1.0                        # the heading turns the other way
    scalars = np.stack([examples[i].scalars for i in chosen])
    weight = np.array([examples[i].heading_counts for i in chosen], dtype=np.float32)
    return np.ascontiguousarray(raster), scalars, target, weight


def footprint_errors(footprints: LearnedFootprints, examples: list[FootprintExample]) -> dict:
    """Centre error (mm) and heading error of elongated objects (deg), visible rectangle vs refined."""
    import torch

    if not examples:
        return {}
    with torch.inference_mode():
        out = footprints.network(torch.from_numpy(np.stack([e.raster for e in examples])),
                                 torch.from_numpy(np.stack([e.scalars for e in examples]))).numpy()
    offset = np.clip(out[:, :2] * HEIGHT_SCALE_M, -footprints.config.max_offset_m, footprints.config.max_offset_m)
    targets = np.stack([e.target for e in examples])
    centre = np.linalg.norm(offset - targets[:, :2] * HEIGHT_SCALE_M, axis=1) * 1000.0
    visible_centre = np.array([e.visible[0] for e in examples]) * 1000.0
    elongated = np.array([e.heading_counts for e in examples])
    predicted = 0.5 * np.arctan2(out[:, 3], out[:, 2])
    truth = 0.5 * np.arctan2(targets[:, 3], targets[:, 2])
    heading = np.abs(np.degrees((predicted - truth + np.pi / 2) % np.pi - np.pi / 2))[elongated]
    visible_heading = np.array([e.visible[1] for e in examples])[elongated]
    top_offset = np.clip(out[:, 4] * HEIGHT_SCALE_M, -footprints.config.max_top_offset_m, footprints.config.max_top_offset_m)
    top = np.abs(top_offset - targets[:, 4] * HEIGHT_SCALE_M) * 1000.0
    visible_top = np.array([e.visible[2] for e in examples]) * 1000.0

    def summary(values: np.ndarray) -> dict:
        return {"median": float(np.median(values)), "p95": float(np.quantile(values, 0.95))} if values.size else {}

    return {"objects": len(examples),
            "centre_error_mm": {"visible": summary(visible_centre), "refined": summary(centre)},
            "heading_error_deg": {"visible": summary(visible_heading), "refined": summary(heading)},
            "top_error_mm": {"visible": summary(visible_top), "refined": summary(top)}}


def train(config: FootprintTrainingConfig, out_dir: Path) -> dict:
    """Render, train, score on held-out scenes, save the model and a loss plot to out_dir."""
    import torch

    from hiviscont.perception.seam_training import optimise, plot_losses, render_training_sets
    from hiviscont.provenance import source_commit

    out_dir = Path(out_dir)
    examples, held_out, started, render_seconds = render_training_sets(config, render_examples,
                                                                       "footprint training scenes")
    if not examples:
        raise ValueError("no irregular footprints matched in the training scenes")
    network = build_network(config.network)

    def batch_loss(rng):
        chosen = rng.integers(0, len(examples), size=config.batch_size)
        raster, scalars, target, weight = _batch(examples, chosen, rng.random(config.batch_size) < 0.5)
        out = network(torch.from_numpy(raster), torch.from_numpy(scalars))
        target_t, weight_t = torch.from_numpy(target), torch.from_numpy(weight)
        centre_loss = torch.nn.functional.smooth_l1_loss(out[:, :2], target_t[:, :2])
        heading_loss = (((out[:, 2:4] - target_t[:, 2:4]) ** 2).sum(dim=1) * weight_t).sum() / weight_t.sum().clamp(min=1.0)
        top_loss = torch.nn.functional.smooth_l1_loss(out[:, 4], target_t[:, 4])
        return centre_loss + config.heading_weight * heading_loss + top_loss

    losses = optimise(network, config, batch_loss, "footprint training steps")
    footprints = LearnedFootprints(network=network, config=config.network)
    metrics = {
        "train_seconds": time.perf_counter() - started - render_seconds,
        "render_seconds": render_seconds,
        "final_loss": float(np.mean(losses[-max(1, len(losses) // 20):])),
        "validation": footprint_errors(footprints, held_out),
        "training": footprint_errors(footprints, examples[: max(1, len(examples) // 4)]),
    }
    footprints.save(out_dir, {"training": {"settings": asdict(config), "commit": source_commit(), "metrics": metrics}})
    plot_losses(out_dir / "training_loss.png", losses, "FootprintNet training", "smooth L1 + heading")
    return metrics
