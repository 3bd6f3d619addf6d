"""`hiviscont robot ...`: export the work-cell MJCF and render camera snapshots of all 31 blocks."""

from __future__ import annotations

import argparse
import os
from pathlib import Path


def _export_world(args: argparse.Namespace) -> int:
    from hiviscont.robot.world import WorldConfig, world_xml

    out = Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    tmp = out.with_suffix(out.suffix + ".tmp")
    tmp.write_text(world_xml(WorldConfig(), []))
    os.replace(tmp, out)
    print(f"wrote {out} (open it with `python -m mujoco.viewer --mjcf {out}`)")
    return 0


def _snapshot(args: argparse.Namespace) -> int:
    import cv2
    import numpy as np

    from hiviscont.domains.blocks import house_leaves
    from hiviscont.robot.simulation import Simulation, SpawnRequest

    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    sim = Simulation()
    leaves = house_leaves()
    columns = 8
    requests = []
    for index, leaf in enumerate(leaves):
        row, column = divmod(index, columns)
        # Lengths along y (yaw 90 degrees) on a 0.08 m x 0.10 m grid in front of the arm.
        requests.append(SpawnRequest("", leaf, (0.36 + 0.08 * row, -0.35 + 0.10 * column, 0.0), 1.5708))
    sim.spawn(requests)
    sim.step(0.5)
    for camera in sim.camera_names:
        rgb, depth = sim.render_rgbd(camera)
        cv2.imwrite(str(out / f"{camera}.png"), rgb[..., ::-1])
        scaled = np.clip((depth - depth.min()) / max(float(np.ptp(depth)), 1e-6) * 255, 0, 255).astype(np.uint8)
        cv2.imwrite(str(out / f"{camera}_depth.png"), scaled)
    sim.close()
    print(f"wrote camera snapshots of {len(leaves)} blocks to {out}")
    return 0


def register(subparsers) -> None:
    robot = subparsers.add_parser("robot", help="simulated FR3 work cell utilities")
    commands = robot.add_subparsers(dest="robot_command", required=True)
    export = commands.add_parser("export-world", help="write the work-cell MJCF (no objects)")
    export.add_argument("--out", default="out/robot/workcell.xml")
    export.set_defaults(handler=_export_world)
    snapshot = commands.add_parser("snapshot", help="render both cameras with all 31 blocks on the table")
    snapshot.add_argument("--out", default="out/robot/snapshot")
    snapshot.set_defaults(handler=_snapshot)
