"""The FR3 model's forward kinematics against Franka's modified DH table."""

from __future__ import annotations

import mujoco
import numpy as np

from hiviscont.robot.ik import ArmIK, pose_matrix
from hiviscont.robot.simulation import Simulation
from hiviscont.robot.world import ARM_JOINTS

A = (0.0, 0.0, 0.0, 0.0825, -0.0825, 0.0, 0.088)
D = (0.333, 0.0, 0.316, 0.0, 0.384, 0.0, 0.0)
ALPHA = (0.0, -np.pi / 2, np.pi / 2, np.pi / 2, -np.pi / 2, np.pi / 2, np.pi / 2)
FLANGE_D = 0.107


def modified_dh(a: float, d: float, alpha: float, theta: float) -> np.ndarray:
    """Craig's convention: RotX(alpha) TransX(a) RotZ(theta) TransZ(d)."""
    ca, sa, ct, st = np.cos(alpha), np.sin(alpha), np.cos(theta), np.sin(theta)
    return np.array([[ct, -st, 0, a],
                     [st * ca, ct * ca, -sa, -d * sa],
                     [st * sa, ct * sa, ca, d * ca],
                     [0, 0, 0, 1]])


def dh_frames(q) -> list[np.ndarray]:
    frames, pose = [], np.eye(4)
    for i in range(7):
        pose = pose @ modified_dh(A[i], D[i], ALPHA[i], q[i])
        frames.append(pose.copy())
    flange = pose @ modified_dh(0.0, FLANGE_D, 0.0, 0.0)
    frames.append(flange)
    return frames


def test_fk_matches_modified_dh_at_random_configurations():
    sim = Simulation()
    model, data = sim.model, sim.data
    lower = np.array([model.jnt_range[model.joint(j).id, 0] for j in ARM_JOINTS])
    upper = np.array([model.jnt_range[model.joint(j).id, 1] for j in ARM_JOINTS])
    rng = np.random.default_rng(7)
    worst = 0.0
    for _ in range(20):
        q = rng.uniform(lower, upper)
        sim.teleport_arm(q)
        frames = dh_frames(q)
        for i, expected in enumerate(frames[:7]):
            body = data.body(f"fr3_link{i + 1}")
            worst = max(worst, float(np.abs(body.xpos - expected[:3, 3]).max()))
            rot = body.xmat.reshape(3, 3)
            assert np.allclose(rot, expected[:3, :3], atol=1e-9), f"link{i + 1} orientation differs"
        flange = data.site("flange")
        worst = max(worst, float(np.abs(flange.xpos - frames[7][:3, 3]).max()))
        assert np.allclose(flange.xmat.reshape(3, 3), frames[7][:3, :3], atol=1e-9)
    assert worst < 1e-6, f"worst position difference {worst:.2e} m"


def test_known_pose_and_tcp_offset():
    sim = Simulation()
    sim.teleport_arm((0.0, 0.0, 0.0, -np.pi / 2, 0.0, np.pi / 2, -np.pi / 4))
    assert np.allclose(sim.data.site("flange").xpos, (0.5545, 0.0, 0.6245), atol=1e-9)
    tcp, rot = sim.tcp_pose()
    # TCP 0.1034 m beyond the flange along the (downward-pointing) hand z axis.
    assert np.allclose(tcp, (0.5545, 0.0, 0.6245 - 0.1034), atol=1e-9)
    assert np.allclose(rot[:, 2], (0, 0, -1), atol=1e-9)


def test_ik_reaches_pick_pose_within_limits():
    from hiviscont.robot.pick_place import tcp_down_rotation
    from hiviscont.robot.ik import pose_matrix

    ik = ArmIK(home_q=Simulation().config.home_q)
    target = pose_matrix((0.48, -0.24, 0.03), tcp_down_rotation(0.5))
    q, ok = ik.solve(target, ik.q)
    assert ok
    assert np.all(q >= ik.lower) and np.all(q <= ik.upper)
    assert np.linalg.norm(ik.tcp_pose(q)[:3, 3] - target[:3, 3]) < 2e-3


def test_free_moves_reach_poses_the_current_configuration_cannot_solve_for():
    """Differential IK from a far-turned wrist can stop at the joint limit for some hand yaws; the
    controller then solves again from home and home with the wrist turned, and the move happens."""
    import math

    from hiviscont.robot.controller import ArmController
    from hiviscont.robot.pick_place import tcp_down_rotation

    sim = Simulation()
    try:
        controller = ArmController(sim)
        stuck = None
        for start_turn in np.linspace(-3.0, 3.0, 13):
            start = np.array(sim.config.home_q, float)
            start[6] = np.clip(start[6] + start_turn, -3.0, 3.0)
            for yaw in np.linspace(-math.pi, math.pi, 13):
                goal = pose_matrix((0.399, 0.205, 0.120), tcp_down_rotation(yaw))
                if not controller.ik.solve(goal, start, tolerance=(5e-4, 5e-3))[1]:
                    stuck = start, goal
                    break
            if stuck:
                break
        assert stuck is not None, "no start configuration left the direct solve stuck: the test needs another"
        start, goal = stuck
        controller.move_joints(start)
        reached = controller.move_to(goal)
        assert np.allclose(controller.ik.tcp_pose(reached)[:3, 3], goal[:3, 3], atol=1e-3)
    finally:
        sim.close()
