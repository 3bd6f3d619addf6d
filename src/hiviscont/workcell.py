"""Geometry of the tabletop work cell shared by the robot, perception and task code.

Frames (REP-103): the robot base frame has x forward (away from the robot), y left, z up, with
its origin on the table surface at the arm's base, so the table top is the plane z = 0.

The task area has its own 2-D table frame, the one study sessions speak in
(shared/study/FORMAT.md): origin at the origin marker (the paper's black tape), x = right and
y = top as seen in the task camera image. The task camera looks down with the image top pointing
away from the robot (+x base) and the image right towards -y base, hence the mapping below.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np


@dataclass(frozen=True)
class Area:
    """An axis-aligned rectangle on the table, in the base frame (metres)."""

    centre_xy: tuple[float, float]
    size_xy: tuple[float, float]

    def contains(self, x: float, y: float, margin: float = 0.0) -> bool:
        cx, cy = self.centre_xy
        hx, hy = self.size_xy[0] / 2 - margin, self.size_xy[1] / 2 - margin
        return abs(x - cx) <= hx and abs(y - cy) <= hy


@dataclass(frozen=True)
class Workcell:
    table_size_xy: tuple[float, float] = (1.2, 1.4)
    table_centre_xy: tuple[float, float] = (0.45, 0.0)
    table_rgba: tuple[float, float, float, float] = (0.36, 0.42, 0.50, 1.0)  # mono-coloured slate
    pick_area: Area = field(default_factory=lambda: Area((0.48, -0.24), (0.28, 0.30)))
    task_area: Area = field(default_factory=lambda: Area((0.45, 0.22), (0.30, 0.30)))
    # The origin marker sits at the bottom-left of the task area so structures grow top-right.
    origin_marker_xy: tuple[float, float] = (0.36, 0.30)
    origin_marker_size_xy: tuple[float, float] = (0.02, 0.02)
    # Where the person stands: beside the arm at the table's near edge, seeing the table as the
    # task camera shows it (image top away from the robot); "nearest me" is measured from here.
    person_xy: tuple[float, float] = (-0.05, 0.45)

    def task_to_base(self, x_task: float, y_task: float) -> tuple[float, float]:
        """Task-area 2-D frame (x right, y top in the task camera) -> base frame x, y."""
        ox, oy = self.origin_marker_xy
        return ox + y_task, oy - x_task

    def base_to_task(self, x_base: float, y_base: float) -> tuple[float, float]:
        ox, oy = self.origin_marker_xy
        return oy - y_base, x_base - ox

    def yaw_task_to_base(self, yaw_task: float) -> float:
        """Yaw about the vertical: 0 in the task frame lies along task x, which is base -y."""
        return float(np.arctan2(np.sin(yaw_task - np.pi / 2), np.cos(yaw_task - np.pi / 2)))

    def yaw_base_to_task(self, yaw_base: float) -> float:
        return float(np.arctan2(np.sin(yaw_base + np.pi / 2), np.cos(yaw_base + np.pi / 2)))


DEFAULT_WORKCELL = Workcell()
