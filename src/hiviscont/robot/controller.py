"""Arm motion: min-jerk Cartesian (and joint) trajectories tracked by IK + position servos.

Each control step (default 100 Hz) sets the FrameTask target to the interpolated pose, steps the
IK configuration (which holds the commanded joint angles) and sends those to the position
actuators, then steps physics. Only one control step at a time holds the simulation lock, so
other threads can read or render the simulation during a motion.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
from scipy.spatial.transform import Rotation, Slerp

from hiviscont.robot.ik import ArmIK, pose_matrix
from hiviscont.robot.simulation import Simulation
from hiviscont.robot.world import ARM_VELOCITY_LIMITS


def min_jerk(tau: float) -> float:
    tau = min(max(tau, 0.0), 1.0)
    return tau**3 * (10 - 15 * tau + 6 * tau * tau)


@dataclass(frozen=True)
class MotionConfig:
    control_hz: float = 100.0
    linear_speed: float = 0.35  # mean Cartesian speed of a free move (m/s)
    slow_linear_speed: float = 0.12  # descents, lifts and retreats near objects
    angular_speed: float = 2.0  # mean rotation speed (rad/s)
    min_duration: float = 0.3
    settle_position_tolerance: float = 5e-4
    settle_timeout: float = 0.6
    joint_speed_fraction: float = 0.5  # joint moves run at this fraction of the FR3 limits


@dataclass
class MotionLog:
    """Commanded joint path and timing of everything done since the last reset()."""

    joint_path: list[np.ndarray] = field(default_factory=list)
    sim_time: float = 0.0

    def lower_bound_s(self) -> float:
        """Least time the same joint path takes when each segment runs at the FR3 velocity limits."""
        if len(self.joint_path) < 2:
            return 0.0
        path = np.array(self.joint_path)
        steps = np.abs(np.diff(path, axis=0)) / np.asarray(ARM_VELOCITY_LIMITS)
        return float(steps.max(axis=1).sum())


class RealTimePacer:
    """Sleeps so simulated time advances at real_time_factor x wall clock (0: no pacing)."""

    def __init__(self, real_time_factor: float = 0.0):
        self.real_time_factor = real_time_factor
        self._wall0 = None
        self._sim0 = 0.0

    def start(self, sim_time: float) -> None:
        self._wall0, self._sim0 = time.monotonic(), sim_time

    def pace(self, sim_time: float) -> None:
        rtf = self.real_time_factor
        if rtf <= 0 or self._wall0 is None:
            return
        ahead = (sim_time - self._sim0) / rtf - (time.monotonic() - self._wall0)
        if ahead > 0:
            time.sleep(ahead)


class ArmController:
    def __init__(self, sim: Simulation, ik: ArmIK | None = None, config: MotionConfig | None = None,
                 on_step: Callable[[], None] | None = None, pacer: RealTimePacer | None = None):
        self.sim = sim
        self.config = config or MotionConfig()
        self.ik = ik or ArmIK(home_q=sim.config.home_q)
        self.ik.set_posture(sim.config.home_q)
        self.on_step = on_step
        self.pacer = pacer or RealTimePacer(0.0)
        self.log = MotionLog()
        self.sync()

    @property
    def dt(self) -> float:
        return 1.0 / self.config.control_hz

    def sync(self) -> None:
        """Start commanding from the simulation's current servo targets (after a teleport/reset)."""
        self.ik.reset(self.sim.arm_targets())

    def _control_step(self, q_cmd: np.ndarray, gripper: float | None = None) -> None:
        with self.sim.lock:
            self.sim.set_arm_targets(q_cmd)
            if gripper is not None:
                self.sim.set_gripper_target(gripper)
            self.sim.step(self.dt)
            sim_time = self.sim.time
        self.log.joint_path.append(np.array(q_cmd))
        self.log.sim_time += self.dt
        if self.on_step is not None:
            self.on_step()
        self.pacer.pace(sim_time)

    def tcp_target_pose(self) -> np.ndarray:
        return self.ik.tcp_pose()

    def duration_for(self, start: np.ndarray, goal: np.ndarray, linear_speed: float) -> float:
        distance = float(np.linalg.norm(goal[:3, 3] - start[:3, 3]))
        relative = Rotation.from_matrix(start[:3, :3].T @ goal[:3, :3])
        angle = float(np.linalg.norm(relative.as_rotvec()))
        return max(distance / linear_speed, angle / self.config.angular_speed, self.config.min_duration)

    def move_to(self, goal: np.ndarray, linear_speed: float | None = None,
                gripper: float | None = None, settle: bool = True) -> float:
        """Min-jerk Cartesian move of the TCP to goal (4x4); returns the final TCP position error.

        settle=False for via points: the next move starts while the servos still catch up."""
        start = self.ik.tcp_pose()
        duration = self.duration_for(start, goal, linear_speed or self.config.linear_speed)
        slerp = Slerp([0.0, 1.0], Rotation.from_matrix(np.stack([start[:3, :3], goal[:3, :3]])))
        steps = max(1, int(np.ceil(duration / self.dt)))
        for k in range(1, steps + 1):
            s = min_jerk(k / steps)
            target = pose_matrix(start[:3, 3] + s * (goal[:3, 3] - start[:3, 3]), slerp(s).as_matrix())
            self._control_step(self.ik.step_towards(target, self.dt), gripper)
        if not settle:
            return float(np.linalg.norm(self.sim.tcp_pose()[0] - goal[:3, 3]))
        return self.settle(goal, gripper)

    def settle(self, goal: np.ndarray, gripper: float | None = None) -> float:
        """Hold the goal until the measured TCP is within tolerance (or the timeout)."""
        error = np.inf
        for _ in range(int(self.config.settle_timeout / self.dt)):
            self._control_step(self.ik.step_towards(goal, self.dt), gripper)
            error = float(np.linalg.norm(self.sim.tcp_pose()[0] - goal[:3, 3]))
            if error < self.config.settle_position_tolerance:
                break
        return error

    def move_joints(self, goal_q, gripper: float | None = None) -> None:
        """Min-jerk joint-space move (e.g. home), at a fraction of the FR3 velocity limits."""
        start_q = self.ik.q
        goal_q = np.asarray(goal_q, dtype=float)
        ratio = np.abs(goal_q - start_q) / (np.asarray(ARM_VELOCITY_LIMITS) * self.config.joint_speed_fraction)
        duration = max(float(ratio.max()) * 1.875, self.config.min_duration)  # 1.875: min-jerk peak/mean
        steps = max(1, int(np.ceil(duration / self.dt)))
        for k in range(1, steps + 1):
            q = start_q + min_jerk(k / steps) * (goal_q - start_q)
            self._control_step(q, gripper)
        self.ik.reset(goal_q)
        for _ in range(int(0.2 / self.dt)):
            self._control_step(goal_q, gripper)

    def hold(self, seconds: float, gripper: float | None = None) -> None:
        q = self.ik.q
        for _ in range(max(1, int(round(seconds / self.dt)))):
            self._control_step(q, gripper)
