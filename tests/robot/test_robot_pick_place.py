"""Pick-and-place in simulation from camera frames only: seeded trials, retries, failure reasons,
and a count of every read of simulator truth during the skill (there must be none)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from hiviscont.domains.blocks import is_block
from hiviscont.robot.bench import PerceptionBench, make_trials, run_trial
from hiviscont.robot.controller import ArmController
from hiviscont.robot.pick_place import ObjectEstimate, PerceptionUnavailable, PickPlaceRequest, PickPlaceSkill
from hiviscont.robot.simulation import Simulation, SpawnRequest

TRUTH_READS = ("ground_truth", "object_pose", "object_size", "objects_touching_fingers", "object_type",
               "object_names", "render_instance_masks", "object_box_centre")


@pytest.fixture(scope="module")
def bench():
    sim = Simulation()
    controller = ArmController(sim)
    yield PerceptionBench(sim, controller)
    sim.close()


@pytest.fixture
def truth_reads(bench, monkeypatch):
    """Counts calls of the simulator's object-state readers while armed."""
    counts = {"armed": False, "reads": []}
    for name in TRUTH_READS:
        original = getattr(bench.sim, name)

        def counted(*args, _original=original, _name=name, **kwargs):
            if counts["armed"]:
                counts["reads"].append(_name)
            return _original(*args, **kwargs)

        monkeypatch.setattr(bench.sim, name, counted)
    return counts


def fresh_scene(bench, *spawns: SpawnRequest) -> None:
    """An empty table with the arm at home, then the given objects, settled."""
    bench.sim.reset()
    bench.controller.sync()
    if spawns:
        bench.sim.spawn(list(spawns))
        bench.sim.step(0.2)


def perceived(bench, xy):
    estimate = bench.perceive(xy)
    assert estimate is not None, f"the segmenter found nothing near {xy}"
    return estimate


def test_seeded_trials_over_blocks_and_figurines_succeed(bench):
    trials = make_trials(6, seed=11, controller=bench.controller, workcell=bench.sim.config.world.workcell)
    results = [run_trial(bench, trial) for trial in trials]
    for result in results:
        assert result.success, result
        assert result.attempts == 1
        assert result.position_error_m < 0.005
        assert result.estimate_error_m < 0.01
        assert 0 < result.time_optimal_s < result.sim_time_s <= 2.0 * result.time_optimal_s


def test_the_skill_reads_no_simulator_truth(bench, truth_reads):
    sim = bench.sim
    fresh_scene(bench, SpawnRequest("target", "orange_short_rectangular_block", (0.46, -0.24, 0.0), 0.5))
    estimate = perceived(bench, (0.46, -0.24))
    truth_reads["armed"] = True
    result = bench.skill.run(PickPlaceRequest(estimate, (0.44, 0.22, estimate.size[2] / 2), 0.0))
    truth_reads["armed"] = False
    assert result.success, result
    assert truth_reads["reads"] == []
    placed = sim.object_pose("target")
    # the reported pose comes from the joints at release, and agrees with the truth
    assert math.dist(result.placed_pose.position[:2], placed.position[:2]) < 0.003


def test_block_moved_after_perception_is_found_again_and_picked(bench):
    sim = bench.sim
    fresh_scene(bench, SpawnRequest("moved", "green_square_block", (0.46, -0.22, 0.0), 0.2))
    estimate = perceived(bench, (0.46, -0.22))

    def move_block_once(attempt: int) -> None:
        if attempt == 1:  # after perception, before the first grasp: someone nudges the block
            sim.set_object_pose("moved", (0.51, -0.19, estimate.position[2]), -0.3)

    bench.skill.before_grasp = move_block_once
    try:
        result = bench.skill.run(PickPlaceRequest(estimate, (0.42, 0.20, 0.015), 0.0))
    finally:
        bench.skill.before_grasp = None
    assert result.success, result
    assert result.attempts == 2
    assert "attempt 1" in result.attempt_log[0] and "nothing" in result.attempt_log[0]
    assert math.dist(sim.object_pose("moved").position, (0.42, 0.20, 0.015)) < 0.005


def test_an_object_pushed_off_its_target_is_seen_there_and_put_down_again(bench):
    sim = bench.sim
    fresh_scene(bench, SpawnRequest("pushed", "red_short_rectangular_block", (0.47, -0.25, 0.0), 0.4))
    estimate = perceived(bench, (0.47, -0.25))
    locate = bench.skill.locate_placed
    looks = []

    def push_then_look(target):
        if not looks:  # before the first look someone pushes the placed block 6 mm
            pose = sim.object_pose("pushed")
            sim.set_object_pose("pushed", (pose.position[0] + 0.006, pose.position[1], pose.position[2]), pose.yaw)
            sim.step(0.1)
        looks.append(target)
        return locate(target)

    bench.skill.locate_placed = push_then_look
    try:
        result = bench.skill.run(PickPlaceRequest(estimate, (0.45, 0.21, estimate.size[2] / 2), 0.0))
    finally:
        bench.skill.locate_placed = locate
    assert result.success and result.place_corrections == 1, result
    assert len(looks) == 3 and result.attempt_log[-1] == "correction 1: ok"  # two looks agree, one after
    assert "after 1 correction" in result.message
    assert math.dist(sim.object_pose("pushed").position[:2], (0.45, 0.21)) < 0.002
    assert math.dist(result.placement_seen.position[:2], (0.45, 0.21)) <= bench.skill.config.place_tolerance_m


def test_an_object_lost_from_the_fingers_on_the_way_fails_as_dropped(bench):
    sim = bench.sim
    fresh_scene(bench, SpawnRequest("lost", "blue_square_block", (0.47, -0.25, 0.0), 0.1))
    estimate = perceived(bench, (0.47, -0.25))

    def lose_it(phase: str, attempt: int) -> None:
        if phase == "transporting":  # lifted and held: it slips out and lands back in the pick area
            sim.set_object_pose("lost", (0.52, -0.30, estimate.position[2]), 0.0)

    result = bench.skill.run(PickPlaceRequest(estimate, (0.45, 0.21, estimate.size[2] / 2), 0.0), on_phase=lose_it)
    assert not result.success and result.failure_reason == "dropped", result
    assert "fell from the fingers" in result.message


def test_failure_reasons(bench):
    fresh_scene(bench, SpawnRequest("a", "red_square_block", (0.46, -0.22, 0.0), 0.0),
                SpawnRequest("b", "blue_square_block", (0.42, 0.20, 0.0), 0.0))
    estimate = perceived(bench, (0.46, -0.22))
    blocked = bench.skill.run(PickPlaceRequest(estimate, (0.425, 0.205, 0.015), 0.0))
    assert not blocked.success and blocked.failure_reason == "placement_blocked", blocked
    assert "depth points" in blocked.message
    free = bench.skill.occupancy((0.42, 0.30, 0.015), 0.0, (0.03, 0.03, 0.03), estimate)
    assert free == ""
    far = bench.skill.run(PickPlaceRequest(estimate, (1.2, 0.0, 0.015), 0.0))
    assert not far.success and far.failure_reason == "unreachable"
    nothing = bench.skill.run(PickPlaceRequest(ObjectEstimate((0.40, -0.33, 0.015), 0.0, (0.03, 0.03, 0.03)),
                                               (0.50, 0.25, 0.015), 0.0))
    assert not nothing.success and nothing.failure_reason == "no_object" and nothing.attempts == 1
    bad = bench.skill.run(PickPlaceRequest(estimate, (math.nan, 0.0, 0.015), 0.0))
    assert bad.failure_reason == "invalid"
    sizeless = bench.skill.run(PickPlaceRequest(ObjectEstimate(estimate.position, 0.0, None), (0.42, 0.3, 0.015), 0.0))
    assert sizeless.failure_reason == "invalid" and "footprint" in sizeless.message


def test_perception_that_cannot_answer_fails_with_its_reason(bench):
    sim = bench.sim
    fresh_scene(bench)

    def unavailable(estimate):
        raise PerceptionUnavailable("camera driver stopped")

    skill = PickPlaceSkill(sim, bench.controller, unavailable, bench.skill.occupancy)
    result = skill.run(PickPlaceRequest(ObjectEstimate((0.40, -0.30, 0.015), 0.0, (0.03, 0.03, 0.03)),
                                        (0.45, 0.25, 0.015), 0.0))
    assert result.failure_reason == "perception_failed" and "camera driver stopped" in result.message


def test_grasp_between_neighbours_one_inch_away_leaves_them_in_place(bench):
    """The study's inventory and structures are one inch (25 mm) apart: the fingers open only as
    wide as the object needs, so a tile between two others comes out without touching them."""
    sim = bench.sim
    gap = 0.025
    fresh_scene(bench, SpawnRequest("middle", "red_square_tile", (0.44, -0.22, 0.0), 0.0),
                SpawnRequest("below", "yellow_curve_block", (0.44, -0.22 - 0.03 - gap, 0.0), 0.0),
                SpawnRequest("above", "blue_square_block", (0.44, -0.22 + 0.03 + gap, 0.0), 0.0))
    before = {name: sim.object_pose(name) for name in ("below", "above")}
    result = bench.skill.run(PickPlaceRequest(perceived(bench, (0.44, -0.22)), (0.46, 0.20, 0.005), 0.0))
    assert result.success and result.attempts == 1, result
    for name, pose in before.items():
        after = sim.object_pose(name)
        assert math.dist(after.position, pose.position) < 0.001, (name, pose, after)
        assert abs(after.yaw - pose.yaw) < math.radians(1.0), name


def test_square_tile_touching_its_row_is_gripped_across_the_row(bench):
    """A square looks the same turned by 90 degrees, so its perceived yaw may put the jaws along a
    row of touching objects; the finger zones seen in depth turn the grip across the row."""
    sim = bench.sim
    x, y = 0.50, -0.22
    fresh_scene(bench, SpawnRequest("tile", "blue_square_tile", (x, y, 0.0), 0.0),
                SpawnRequest("left", "green_curve_block", (x - 0.015 - 0.001 - 0.03, y, 0.0), 0.0),
                SpawnRequest("right", "red_short_rectangular_block", (x + 0.015 + 0.002 + 0.03, y, 0.0), 0.0))
    before = {name: sim.object_pose(name) for name in ("left", "right")}
    seen = perceived(bench, (x, y))
    length, width, height = seen.size
    along_row = ObjectEstimate(seen.position, seen.yaw + math.pi / 2, (width, length, height))
    assert bench.skill._finger_zones_blocked(along_row, turned=False)
    assert not bench.skill._finger_zones_blocked(along_row, turned=True)
    result = bench.skill.run(PickPlaceRequest(along_row, (0.46, 0.20, 0.005), 0.0))
    assert result.success and result.attempts == 1, result
    for name, pose in before.items():  # 1-2 mm away: nudged at most, never gripped or dragged
        assert math.dist(sim.object_pose(name).position, pose.position) < 0.003, name


def test_moves_stay_within_the_fr3_limits_and_lines_stay_straight(bench):
    from hiviscont.robot.ik import pose_matrix
    from hiviscont.robot.pick_place import tcp_down_rotation
    from hiviscont.robot.world import ARM_ACCELERATION_LIMITS, ARM_VELOCITY_LIMITS

    sim, controller = bench.sim, bench.controller
    fresh_scene(bench)
    start = len(controller.log.joint_path)
    controller.move_to(pose_matrix((0.45, -0.2, 0.15), tcp_down_rotation(0.4)))
    line_start = len(controller.log.joint_path)
    goal = pose_matrix((0.45, -0.2, 0.03), tcp_down_rotation(0.4))
    controller.move_line(goal)
    path = np.array(controller.log.joint_path[start:])
    velocity = np.diff(path, axis=0) * controller.config.control_hz
    acceleration = np.diff(velocity, axis=0) * controller.config.control_hz
    assert (np.abs(velocity) <= np.asarray(ARM_VELOCITY_LIMITS) * 1.001).all()
    assert (np.abs(acceleration) <= np.asarray(ARM_ACCELERATION_LIMITS) * 1.05).all()
    deviations = [np.linalg.norm(controller.ik.tcp_pose(q)[:2, 3] - goal[:2, 3])
                  for q in controller.log.joint_path[line_start:]]
    assert max(deviations) < 0.001
    assert np.linalg.norm(sim.tcp_pose()[0] - goal[:3, 3]) < 0.001


def test_trials_with_the_sensor_model_see_noisy_frames_and_still_place(bench):
    """The benchmark's realistic trials: the skill works from frames with the sensor model's noise
    (a trial's lighting and camera automatics drawn from its index), and a house block is placed."""
    from hiviscont.robot.sensor_model import SensorModel

    realistic = PerceptionBench(bench.sim, bench.controller, sensor_model=SensorModel())
    try:
        trials = [t for t in make_trials(8, seed=5, controller=bench.controller,
                                         workcell=bench.sim.config.world.workcell) if is_block(t.object_type)][:2]
        for trial in trials:
            result = run_trial(realistic, trial)
            assert result.success, (trial, result.message, result.position_error_m)
            assert result.position_error_m < 0.005
        clean_depth = bench.sim.render_rgbd("pick_camera")[1]
        noisy_depth = realistic.frames("pick_camera").depth
        assert np.nanmean(np.abs(noisy_depth - clean_depth)) > 1e-4
    finally:
        bench.sim.set_appearance(None)
