"""Rendered views for training the perception networks: scenes like the perception benchmark's,
drawn from a training seed of their own, with the simulator's instance masks."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable, Iterator

import numpy as np


@dataclass
class RenderedView:
    rgb: np.ndarray          # (H, W, 3) uint8, through the sensor model unless clean
    depth: np.ndarray        # (H, W) metres
    intrinsics: object
    pose: np.ndarray         # camera pose (4 x 4)
    instances: np.ndarray    # (H, W) int32: 0 = no object, 1.. one per simulated object
    clean: bool              # exact depth and the default light


@dataclass(frozen=True)
class SceneMix:
    """Which scenes of a run are zoo, clean or laid out apart: scene % every == every - 1."""

    seed: int
    zoo_every: int = 2
    clean_every: int = 4
    apart_every: int = 4


def render_in_runs(render_run: Callable, config, scenes: int, seed_offset: int, progress=None) -> list:
    """render_run(config, seed_offset, first, count) -> list, for scenes 0 .. scenes - 1 in runs of
    config.scenes_per_process, shared by config.workers processes or all in this one, each run
    with one torch thread; the runs' lists joined in scene order. A run starts its own
    simulation and segmenter, so the result does not depend on config.workers."""
    from contextlib import ExitStack

    runs = [(first, min(config.scenes_per_process, scenes - first))
            for first in range(0, scenes, config.scenes_per_process)]
    results: list = []
    with ExitStack() as stack:
        if config.workers > 1 and len(runs) > 1:
            import multiprocessing
            from concurrent.futures import ProcessPoolExecutor

            pool = stack.enter_context(ProcessPoolExecutor(config.workers,
                                                           mp_context=multiprocessing.get_context("spawn")))
            futures = [pool.submit(_single_threaded, render_run, config, seed_offset, first, count)
                       for first, count in runs]
            outputs = (future.result() for future in futures)
        else:
            outputs = (_single_threaded(render_run, config, seed_offset, first, count) for first, count in runs)
        for (_, count), output in zip(runs, outputs):
            results.extend(output)
            if progress is not None:
                progress.update(count)
    return results


def _single_threaded(render_run: Callable, config, seed_offset: int, first: int, count: int) -> list:
    import torch

    threads = torch.get_num_threads()
    torch.set_num_threads(1)
    try:
        return render_run(config, seed_offset, first, count)
    finally:
        torch.set_num_threads(threads)


def rendered_views(mix: SceneMix, scenes: int, seed_offset: int, progress=None, first: int = 0
                   ) -> Iterator[RenderedView]:
    """Both cameras' views of scenes first .. first + scenes - 1, drawn from [mix.seed, seed_offset, scene]."""
    from hiviscont.domains.props import prop_types
    from hiviscont.perception.bench import CAMERA_AREAS, _house_types, _zoo_types, scene_requests
    from hiviscont.robot.sensor_model import SceneAppearance, SensorModel, SimulatedCamera
    from hiviscont.robot.simulation import Simulation, object_size

    house, zoo = _house_types(), _zoo_types()
    sizes = {t: tuple(float(v) for v in object_size(t)) for t in [*house, *zoo, *prop_types()]}
    sensor = SensorModel()
    sim = Simulation()
    try:
        for scene in range(first, first + scenes):
            rng = np.random.default_rng([mix.seed, seed_offset, scene])
            is_zoo = scene % mix.zoo_every == mix.zoo_every - 1
            clean = scene % mix.clean_every == mix.clean_every - 1
            sim.reset()
            sim.set_appearance(None if clean else SceneAppearance.draw(np.random.default_rng([mix.seed, seed_offset, scene, 1])))
            sim.spawn(scene_requests(rng, zoo if is_zoo else house, sizes, (5, 8 if is_zoo else 12), 0.025,
                                     clutter_key=[mix.seed, seed_offset, scene, 3],
                                     close=scene % mix.apart_every != mix.apart_every - 1))
            for index, camera in enumerate(CAMERA_AREAS):
                rgb, depth = sim.render_rgbd(camera)
                intrinsics, pose = sim.camera_intrinsics(camera), sim.camera_pose(camera)
                if not clean:
                    rgb, depth = SimulatedCamera.for_scene(sensor, intrinsics,
                                                           [mix.seed, seed_offset, scene, 2, index]).measure(rgb, depth)
                instances = np.zeros(rgb.shape[:2], dtype=np.int32)
                for number, mask in enumerate(sim.render_instance_masks(camera).values(), start=1):
                    instances[mask] = number
                yield RenderedView(rgb, depth, intrinsics, pose, instances, clean)
            if progress is not None:
                progress.update(1)
    finally:
        sim.set_appearance(None)
        sim.close()
