"""Arm motion: jerk-limited joint trajectories (ruckig) tracked by the FR3's position servos.

Two kinds of move. Free moves (`move_joints`, `move_to`) go in joint space on a time-optimal
trajectory under the FR3's velocity, acceleration and jerk limits (scaled by a fraction). Moves
near objects (`move_line`) keep the tool centre point on a straight line: the line is sampled,
solved by IK into a joint path q(s), and the path parameter s is time-parametrised by ruckig
under limits that keep every joint within its own. Each move ends with a convergence check on
the measured joints rather than a fixed wait. Only one control step at a time holds the
simulation lock, so other threads can read or render during a motion.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
from ruckig import InputParameter, Result, Ruckig, Synchronization, Trajectory
from scipy.spatial.transform import Rotation, Slerp

from hiviscont.robot.ik import ArmIK, pose_matrix
from hiviscont.robot.simulation import Simulation
from hiviscont.robot.world import ARM_ACCELERATION_LIMITS, ARM_JERK_LIMITS, ARM_VELOCITY_LIMITS

VELOCITY = np.asarray(ARM_VELOCITY_LIMITS)
ACCELERATION = np.asarray(ARM_ACCELERATION_LIMITS)
JERK = np.asarray(ARM_JERK_LIMITS)


class MotionError(RuntimeError):
    """A move that cannot be planned (no IK solution along it, or the trajectory generator failed)."""


@dataclass(frozen=True)
class MotionConfig:
    control_hz: float = 100.0
    free_fraction: float = 0.9  # free moves: this fraction of the FR3's velocity/acceleration/jerk limits
    line_fraction: float = 0.5  # straight lines near objects: gentler, the hand is among the blocks
    line_step_m: float = 0.005  # IK sample spacing along a straight line
    converge_position_rad: float = 2e-3  # a move has ended when every measured joint is this close...
    converge_velocity_rad_s: float = 0.05  # ...and this slow
    converge_timeout_s: float = 0.5
    gripper_timeout_s: float = 0.6  # the fingers stop (on an object or at the target) within this
    gripper_still_m_s: float = 0.002  # finger speed below which the fingers count as stopped


def _limits(fraction: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    return VELOCITY * fraction, ACCELERATION * fraction, JERK * fraction


def rest_to_rest_s(start_q, goal_q, fraction: float = 1.0) -> float:
    """Time-optimal duration of a rest-to-rest joint move under the FR3's limits (each joint on its
    own optimal profile: the least time any controller can take between the two configurations)."""
    start_q, goal_q = np.asarray(start_q, float), np.asarray(goal_q, float)
    if np.allclose(start_q, goal_q, atol=1e-9):
        return 0.0
    dofs = len(start_q)
    otg, inp, trajectory = Ruckig(dofs), InputParameter(dofs), Trajectory(dofs)
    v, a, j = _limits(fraction)
    inp.current_position, inp.target_position = start_q.tolist(), goal_q.tolist()
    inp.max_velocity, inp.max_acceleration, inp.max_jerk = v.tolist(), a.tolist(), j.tolist()
    inp.synchronization = Synchronization.No
    if otg.calculate(inp, trajectory) not in (Result.Working, Result.Finished):
        raise MotionError("ruckig could not compute a bound")
    return float(max(trajectory.independent_min_durations))


@dataclass
class MotionLog:
    """Commanded joint path, the configurations each move ended at, and gripper time."""

    joint_path: list[np.ndarray] = field(default_factory=list)
    waypoints: list[np.ndarray] = field(default_factory=list)
    sim_time: float = 0.0

    def time_optimal_s(self, start: int = 0) -> float:
        """Least time to visit the same waypoints (from index start) at rest at each, under the FR3's
        velocity, acceleration and jerk limits."""
        points = self.waypoints[start:]
        return float(sum(rest_to_rest_s(a, b) for a, b in zip(points, points[1:])))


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
        q = self.sim.arm_targets()
        self.ik.reset(q)
        self._q, self._dq, self._ddq = q.copy(), np.zeros(len(q)), np.zeros(len(q))
        self.log.waypoints.append(q.copy())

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
        return self.ik.tcp_pose(self._q)

    # ------------------------------------------------------------------ execution
    def _run(self, trajectory: Trajectory, sample: Callable[[float], np.ndarray], gripper: float | None) -> None:
        duration = float(trajectory.duration)
        steps = max(1, int(math.ceil(duration / self.dt)))
        for k in range(1, steps + 1):
            self._control_step(sample(min(k * self.dt, duration)), gripper)

    def _converge(self, goal_q: np.ndarray, gripper: float | None) -> float:
        """Hold goal_q until the measured joints are on it and still; returns the largest joint error."""
        error = float(np.abs(self.sim.arm_q() - goal_q).max())
        for _ in range(int(self.config.converge_timeout_s / self.dt)):
            if (error < self.config.converge_position_rad
                    and float(np.abs(self.sim.arm_qvel()).max()) < self.config.converge_velocity_rad_s):
                break
            self._control_step(goal_q, gripper)
            error = float(np.abs(self.sim.arm_q() - goal_q).max())
        return error

    def _finish(self, goal_q: np.ndarray, gripper: float | None, converge: bool) -> None:
        self._q, self._dq, self._ddq = goal_q.copy(), np.zeros(len(goal_q)), np.zeros(len(goal_q))
        self.ik.reset(goal_q)
        if converge:
            self._converge(goal_q, gripper)
        self.log.waypoints.append(goal_q.copy())

    # ------------------------------------------------------------------ moves
    def move_joints(self, goal_q, gripper: float | None = None, fraction: float | None = None,
                    converge: bool = True) -> None:
        """Time-optimal, jerk-limited joint move to goal_q (at rest there)."""
        goal_q = np.asarray(goal_q, dtype=float)
        dofs = len(goal_q)
        otg, inp, trajectory = Ruckig(dofs), InputParameter(dofs), Trajectory(dofs)
        v, a, j = _limits(fraction or self.config.free_fraction)
        inp.current_position, inp.current_velocity = self._q.tolist(), self._dq.tolist()
        inp.current_acceleration = self._ddq.tolist()
        inp.target_position = goal_q.tolist()
        inp.max_velocity, inp.max_acceleration, inp.max_jerk = v.tolist(), a.tolist(), j.tolist()
        if otg.calculate(inp, trajectory) not in (Result.Working, Result.Finished):
            raise MotionError(f"no joint trajectory to {np.round(goal_q, 3).tolist()}")
        self._run(trajectory, lambda t: np.asarray(trajectory.at_time(t)[0]), gripper)
        self._finish(goal_q, gripper, converge)

    def move_to(self, goal: np.ndarray, gripper: float | None = None, fraction: float | None = None,
                converge: bool = True) -> np.ndarray:
        """Free move of the TCP to goal (4x4) through joint space; returns the goal configuration."""
        tolerance = (5e-4, 5e-3)
        goal_q, ok = self.ik.solve(goal, self._q, tolerance=tolerance)
        # Differential IK from where the arm is can end against a joint limit (the wrist turned far
        # for the hand's yaw); from home, or home with the wrist turned, it usually reaches.
        for start in ([] if ok else self._restart_configurations()):
            goal_q, ok = self.ik.solve(goal, start, tolerance=tolerance)
            if ok:
                break
        if not ok:
            p = goal[:3, 3]
            raise MotionError(f"no IK solution at ({p[0]:.3f}, {p[1]:.3f}, {p[2]:.3f})")
        self.move_joints(goal_q, gripper, fraction, converge)
        return goal_q

    def _restart_configurations(self) -> list[np.ndarray]:
        home = np.asarray(self.sim.config.home_q, dtype=float)
        turned = []
        for quarter in (0.5, -0.5, 1.0, -1.0):
            q = home.copy()
            q[6] = float(np.clip(q[6] + quarter * np.pi, -2.9, 2.9))  # the FR3 wrist turns +-3.0159 rad
            turned.append(q)
        return [home, *turned]

    def line_path(self, goal: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(s samples in [0, 1], joint configurations) of the TCP's straight line to goal."""
        start = self.ik.tcp_pose(self._q)
        distance = float(np.linalg.norm(goal[:3, 3] - start[:3, 3]))
        angle = float(np.linalg.norm(Rotation.from_matrix(start[:3, :3].T @ goal[:3, :3]).as_rotvec()))
        count = max(2, int(math.ceil(max(distance / self.config.line_step_m, angle / 0.05))) + 1)
        slerp = Slerp([0.0, 1.0], Rotation.from_matrix(np.stack([start[:3, :3], goal[:3, :3]])))
        s = np.linspace(0.0, 1.0, count)
        path = [self._q.copy()]
        for value in s[1:]:
            target = pose_matrix(start[:3, 3] + value * (goal[:3, 3] - start[:3, 3]), slerp(value).as_matrix())
            q, ok = self.ik.solve(target, path[-1], tolerance=(3e-4, 3e-3))
            if not ok:
                p = target[:3, 3]
                raise MotionError(f"the straight line leaves the arm's reach at ({p[0]:.3f}, {p[1]:.3f}, {p[2]:.3f})")
            path.append(q)
        return s, np.array(path)

    def move_line(self, goal: np.ndarray, gripper: float | None = None, fraction: float | None = None,
                  converge: bool = True) -> np.ndarray:
        """Straight-line TCP move to goal (4x4), every joint within the scaled FR3 limits."""
        s, path = self.line_path(goal)
        # |dq/ds| bounds how fast s may move: s' * |dq/ds| <= v for every joint (the same for the
        # acceleration and jerk of s, conservative for the short, nearly straight joint paths here).
        slope = np.abs(np.diff(path, axis=0)) / np.diff(s)[:, None]
        steepest = np.maximum(slope.max(axis=0), 1e-9)
        v, a, j = _limits(fraction or self.config.line_fraction)
        otg, inp, trajectory = Ruckig(1), InputParameter(1), Trajectory(1)
        inp.current_position, inp.target_position = [0.0], [1.0]
        inp.max_velocity = [float((v / steepest).min())]
        inp.max_acceleration = [float((a / steepest).min())]
        inp.max_jerk = [float((j / steepest).min())]
        if otg.calculate(inp, trajectory) not in (Result.Working, Result.Finished):
            raise MotionError("no trajectory along the straight line")

        def sample(t: float) -> np.ndarray:
            value = float(np.clip(trajectory.at_time(t)[0][0], 0.0, 1.0))
            return np.array([np.interp(value, s, path[:, i]) for i in range(path.shape[1])])

        self._run(trajectory, sample, gripper)
        self._finish(path[-1], gripper, converge)
        return path[-1]

    # ------------------------------------------------------------------ gripper
    def actuate_gripper(self, opening: float, min_s: float = 0.05) -> float:
        """Drive the fingers to opening (per finger) until they stop, on an object or at the target;
        returns the measured opening. The arm holds its commanded configuration meanwhile."""
        start_time = self.sim.time
        previous = self.sim.gripper_opening()
        for _ in range(max(1, int(self.config.gripper_timeout_s / self.dt))):
            self._control_step(self._q, opening)
            current = self.sim.gripper_opening()
            moving = abs(current - previous) / self.dt > self.config.gripper_still_m_s
            previous = current
            if self.sim.time - start_time >= min_s and not moving:
                break
        return previous

    def hold(self, seconds: float, gripper: float | None = None) -> None:
        for _ in range(max(1, int(round(seconds / self.dt)))):
            self._control_step(self._q, gripper)
