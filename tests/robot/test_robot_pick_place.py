"""Pick-and-place in simulation: a short seeded benchmark and an injected grasp failure."""

from __future__ import annotations

import math

import pytest

from hiviscont.robot.bench import make_trials, run_trial
from hiviscont.robot.controller import ArmController
from hiviscont.robot.pick_place import ObjectEstimate, PickPlaceRequest, PickPlaceSkill
from hiviscont.robot.simulation import Simulation, SpawnRequest


@pytest.fixture(scope="module")
def robot():
    sim = Simulation()
    controller = ArmController(sim)
    yield sim, controller, PickPlaceSkill(sim, controller)
    sim.close()


def test_six_seeded_trials_all_succeed(robot):
    sim, controller, skill = robot
    trials = make_trials(6, seed=11, sim=sim, controller=controller)
    assert {t.object_type.split("_", 1)[1] for t in trials} == {
        "curve_block", "square_block", "square_tile", "short_rectangular_block",
        "short_rectangular_tile", "long_rectangular_tile"}
    results = [run_trial(sim, skill, trial) for trial in trials]
    for result in results:
        assert result.success, result
        assert result.attempts == 1
        assert result.position_error_m < 0.005
        assert result.yaw_error_deg < 5.0
        assert result.lower_bound_s < result.sim_time_s


def test_block_moved_after_perception_succeeds_on_a_later_attempt(robot):
    sim, controller, skill = robot
    sim.reset()
    controller.sync()
    (name,) = sim.spawn([SpawnRequest("moved", "green_square_block", (0.46, -0.22, 0.0), 0.2)])
    perceived = sim.object_pose(name)
    estimate = ObjectEstimate(perceived.position, perceived.yaw, sim.object_size(name))

    def move_block_once(attempt: int) -> None:
        if attempt == 1:  # after perception, before the first grasp: someone nudges the block
            sim.set_object_pose(name, (0.51, -0.19, perceived.position[2]), -0.3)

    skill.before_grasp = move_block_once
    try:
        result = skill.run(PickPlaceRequest(estimate, (0.42, 0.20, 0.015), 0.0))
    finally:
        skill.before_grasp = None
    assert result.success, result
    assert result.attempts == 2
    assert "attempt 1" in result.attempt_log[0] and "nothing" in result.attempt_log[0]
    placed = sim.object_pose(name)
    assert math.dist(placed.position, (0.42, 0.20, 0.015)) < 0.005


def test_failure_reasons(robot):
    sim, controller, skill = robot
    sim.reset()
    controller.sync()
    sim.spawn([SpawnRequest("a", "red_square_block", (0.46, -0.22, 0.0), 0.0),
               SpawnRequest("b", "blue_square_block", (0.42, 0.20, 0.0), 0.0)])
    a = sim.object_pose("a")
    estimate = ObjectEstimate(a.position, a.yaw, (0.03, 0.03, 0.03))
    blocked = skill.run(PickPlaceRequest(estimate, (0.425, 0.205, 0.015), 0.0))
    assert not blocked.success and blocked.failure_reason == "placement_blocked" and "b" in blocked.message
    far = skill.run(PickPlaceRequest(estimate, (1.2, 0.0, 0.015), 0.0))
    assert not far.success and far.failure_reason == "unreachable"
    nothing = skill.run(PickPlaceRequest(ObjectEstimate((0.40, -0.33, 0.015), 0.0, (0.03, 0.03, 0.03)),
                                         (0.50, 0.25, 0.015), 0.0))
    assert not nothing.success and nothing.failure_reason == "no_object" and nothing.attempts == 1
    bad = skill.run(PickPlaceRequest(estimate, (math.nan, 0.0, 0.015), 0.0))
    assert bad.failure_reason == "invalid"


def test_grasp_between_neighbours_one_inch_away_leaves_them_in_place(robot):
    """The study's inventory and structures are one inch (25 mm) apart: the fingers open only as
    wide as the object needs, so a tile between two others comes out without touching them."""
    sim, controller, skill = robot
    sim.reset()
    controller.sync()
    gap = 0.025
    sim.spawn([SpawnRequest("middle", "red_square_tile", (0.44, -0.22, 0.0), 0.0),
               SpawnRequest("below", "yellow_curve_block", (0.44, -0.22 - 0.03 - gap, 0.0), 0.0),
               SpawnRequest("above", "blue_square_block", (0.44, -0.22 + 0.03 + gap, 0.0), 0.0)])
    before = {name: sim.object_pose(name) for name in ("below", "above")}
    middle = sim.object_pose("middle")
    result = skill.run(PickPlaceRequest(ObjectEstimate(middle.position, middle.yaw, sim.object_size("middle")),
                                        (0.46, 0.20, 0.005), 0.0))
    assert result.success and result.attempts == 1, result
    for name, pose in before.items():
        after = sim.object_pose(name)
        assert math.dist(after.position, pose.position) < 0.001, (name, pose, after)
        assert abs(after.yaw - pose.yaw) < math.radians(1.0), name
