"""Differential inverse kinematics of the FR3 with mink (FrameTask on the TCP + PostureTask).

The IK runs on its own arm-only model (sim_assets/fr3/fr3.xml), so spawning objects in the
simulation never touches it. Limits: FR3 joint ranges (ConfigurationLimit, kept a little inside
them) and FR3 joint velocity limits (VelocityLimit), solved with daqp.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import mink
import mujoco
import numpy as np

from hiviscont.paths import sim_assets_dir
from hiviscont.robot.world import ARM_JOINTS, ARM_VELOCITY_LIMITS, FINGER_JOINTS, TCP_SITE


@dataclass(frozen=True)
class IKConfig:
    solver: str = "daqp"
    position_cost: float = 1.0
    orientation_cost: float = 1.0
    frame_lm_damping: float = 1.0
    posture_cost: float = 1e-3
    damping: float = 1e-3
    limit_margin: float = 0.01  # rad kept from joint limits so integration never ends past them


def pose_matrix(position, rotation) -> np.ndarray:
    pose = np.eye(4)
    pose[:3, :3] = rotation
    pose[:3, 3] = position
    return pose


@dataclass
class IKStats:
    solve_times_ms: list[float] = field(default_factory=list)


class ArmIK:
    def __init__(self, config: IKConfig | None = None, home_q=None):
        self.config = config or IKConfig()
        self.model = mujoco.MjModel.from_xml_path(str(sim_assets_dir() / "fr3" / "fr3.xml"))
        self.configuration = mink.Configuration(self.model)
        self._arm_qadr = np.array([self.model.jnt_qposadr[self.model.joint(j).id] for j in ARM_JOINTS])
        self._finger_qadr = np.array([self.model.jnt_qposadr[self.model.joint(j).id] for j in FINGER_JOINTS])
        self.frame_task = mink.FrameTask(TCP_SITE, "site", position_cost=self.config.position_cost,
                                         orientation_cost=self.config.orientation_cost,
                                         lm_damping=self.config.frame_lm_damping)
        self.posture_task = mink.PostureTask(self.model, cost=self.config.posture_cost)
        self.tasks = [self.frame_task, self.posture_task]
        self.limits = [
            mink.ConfigurationLimit(self.model, min_distance_from_limits=self.config.limit_margin),
            mink.VelocityLimit(self.model, dict(zip(ARM_JOINTS, ARM_VELOCITY_LIMITS))),
        ]
        self.stats = IKStats()
        q_full = np.zeros(self.model.nq)
        if home_q is not None:
            q_full[self._arm_qadr] = home_q
        self.set_posture(q_full[self._arm_qadr])
        self.reset(q_full[self._arm_qadr])

    @property
    def lower(self) -> np.ndarray:
        return self.model.jnt_range[[self.model.joint(j).id for j in ARM_JOINTS], 0].copy()

    @property
    def upper(self) -> np.ndarray:
        return self.model.jnt_range[[self.model.joint(j).id for j in ARM_JOINTS], 1].copy()

    def _full(self, arm_q) -> np.ndarray:
        q = np.zeros(self.model.nq)
        q[self._arm_qadr] = arm_q
        return q

    def set_posture(self, arm_q) -> None:
        self.posture_task.set_target(self._full(arm_q))

    def reset(self, arm_q) -> None:
        self.configuration.update(self._full(arm_q))

    @property
    def q(self) -> np.ndarray:
        return self.configuration.q[self._arm_qadr].copy()

    def tcp_pose(self, arm_q=None) -> np.ndarray:
        if arm_q is not None:
            self.configuration.update(self._full(arm_q))
        return self.configuration.get_transform_frame_to_world(TCP_SITE, "site").as_matrix()

    def step_towards(self, target_pose: np.ndarray, dt: float, iterations: int = 2,
                     record: bool = True) -> np.ndarray:
        """Move the IK configuration towards target_pose for dt seconds; returns the arm q.

        record: keep each QP solve's time in self.stats."""
        target = mink.SE3.from_matrix(target_pose)
        self.frame_task.set_target(target)
        sub_dt = dt / iterations
        for _ in range(iterations):
            start = time.perf_counter()
            velocity = mink.solve_ik(self.configuration, self.tasks, sub_dt, self.config.solver,
                                     damping=self.config.damping, limits=self.limits)
            if record:
                self.stats.solve_times_ms.append((time.perf_counter() - start) * 1e3)
            self.configuration.integrate_inplace(velocity, sub_dt)
        return self.q

    def pose_error(self, target_pose: np.ndarray) -> tuple[float, float]:
        """(position error m, rotation error rad) of the IK configuration's TCP."""
        current = self.configuration.get_transform_frame_to_world(TCP_SITE, "site").as_matrix()
        position_error = float(np.linalg.norm(current[:3, 3] - target_pose[:3, 3]))
        relative = current[:3, :3].T @ target_pose[:3, :3]
        angle = float(np.arccos(np.clip((np.trace(relative) - 1) / 2, -1.0, 1.0)))
        return position_error, angle

    def solve(self, target_pose: np.ndarray, start_q, max_iterations: int = 400, dt: float = 0.02,
              tolerance: tuple[float, float] = (2e-3, 2e-2)) -> tuple[np.ndarray, bool]:
        """Static IK from start_q (restores the running configuration afterwards)."""
        saved = self.configuration.q.copy()
        self.configuration.update(self._full(start_q))
        ok = False
        for _ in range(max_iterations):
            self.step_towards(target_pose, dt, iterations=1)
            pos_err, rot_err = self.pose_error(target_pose)
            if pos_err < tolerance[0] and rot_err < tolerance[1]:
                ok = True
                break
        solution = self.q
        self.configuration.update(saved)
        return solution, ok
