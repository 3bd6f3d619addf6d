"""Simulation bookkeeping: spawning keeps states, validation errors, instance masks, blocks."""

from __future__ import annotations

import math

import numpy as np
import pytest

from hiviscont.domains.blocks import block_geometry, block_parts, house_leaves
from hiviscont.robot.simulation import Simulation, SimulationError, SpawnRequest


def test_31_blocks_with_domain_sizes():
    leaves = house_leaves()
    assert len(leaves) == 31 and len(set(leaves)) == 31
    arch = block_geometry("green_curve_block")
    assert arch.size_xyz == (0.06, 0.03, 0.03)
    parts = block_parts(arch)
    bottoms = [p.centre[2] - p.half_size[2] for p in parts]
    assert min(bottoms) == pytest.approx(-0.015) and max(bottoms) > -0.015 + 0.015  # concave underside
    assert block_geometry("wood_square_tile").size_xyz == (0.03, 0.03, 0.01)
    with pytest.raises(KeyError):
        block_geometry("red_curve_block")  # no red arch in the domain


def test_spawn_keeps_arm_and_object_states():
    sim = Simulation()
    sim.spawn([SpawnRequest("a", "red_square_block", (0.45, -0.25, 0.0), 0.7)])
    sim.step(0.3)
    q = np.array(sim.config.home_q) + 0.05
    sim.teleport_arm(q)
    before = sim.object_pose("a")
    sim.spawn([SpawnRequest("", "blue_long_rectangular_tile", (0.45, 0.20, 0.0), 0.0)])
    assert np.allclose(sim.arm_q(), q)
    after = sim.object_pose("a")
    assert np.allclose(after.position, before.position) and after.yaw == pytest.approx(0.7, abs=1e-6)
    names = sim.object_names()
    assert names[0] == "a" and names[1].startswith("blue_long_rectangular_tile")
    sim.remove(["a"])
    assert [p.name for p in sim.ground_truth()] == names[1:]
    sim.reset()
    assert sim.ground_truth() == []
    sim.close()


def test_spawn_validation_is_all_or_nothing():
    sim = Simulation()
    sim.spawn([SpawnRequest("a", "red_square_block", (0.45, -0.25, 0.0), 0.0)])
    bad = [
        [SpawnRequest("n", "red_square_block", (math.nan, 0.0, 0.0), 0.0)],
        [SpawnRequest("u", "unicorn", (0.45, 0.2, 0.0), 0.0)],
        [SpawnRequest("o", "red_square_tile", (0.46, -0.25, 0.0), 0.0)],
        [SpawnRequest("ok", "red_square_tile", (0.45, 0.2, 0.0), 0.0),
         SpawnRequest("o2", "red_square_tile", (0.455, 0.2, 0.0), 0.0)],
    ]
    for requests in bad:
        with pytest.raises(SimulationError):
            sim.spawn(requests)
    assert sim.object_names() == ["a"]
    # Stacking is allowed: a tile on top of the block does not overlap it.
    sim.spawn([SpawnRequest("top", "red_square_tile", (0.45, -0.25, 0.0355), 0.0)])
    sim.step(0.5)
    assert sim.object_pose("top").position[2] == pytest.approx(0.035, abs=1e-3)
    sim.close()


def test_instance_masks_name_visible_objects():
    sim = Simulation()
    sim.spawn([SpawnRequest("arch", "yellow_curve_block", (0.45, -0.22, 0.0), 0.3),
               SpawnRequest("tile", "orange_square_tile", (0.50, -0.30, 0.0), 0.0),
               SpawnRequest("behind", "green_square_block", (0.45, -0.66, 0.0), 0.0)])  # behind the camera
    masks = sim.render_instance_masks("pick_camera")
    assert set(masks) == {"arch", "tile"}
    assert not (masks["arch"] & masks["tile"]).any()
    rgb, _ = sim.render_rgbd("pick_camera")
    # The arch renders in its own colour (yellow: red and green high, blue low).
    mean = rgb[masks["arch"]].mean(axis=0)
    assert mean[0] > 1.5 * mean[2] and mean[1] > 1.5 * mean[2]
    sim.close()
