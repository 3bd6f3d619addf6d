"""Helpers for tests that drive real nodes: `ros2 run` processes and the `ros2` command line."""

from __future__ import annotations

import os
import shutil
import signal
import subprocess
import time
from dataclasses import dataclass, field
from pathlib import Path

REPO_ROOT = Path(__file__).resolve().parent.parent


@dataclass
class NodeProcess:
    """A node started with `ros2 run` in its own process group."""

    argv: list[str]
    process: subprocess.Popen
    log_path: Path
    env: dict = field(default_factory=dict)

    def output(self) -> str:
        return self.log_path.read_text(errors="replace") if self.log_path.exists() else ""

    def alive(self) -> bool:
        return self.process.poll() is None

    def stop(self, timeout: float = 10.0) -> int:
        if self.alive():
            os.killpg(self.process.pid, signal.SIGINT)
            try:
                self.process.wait(timeout=timeout)
            except subprocess.TimeoutExpired:
                os.killpg(self.process.pid, signal.SIGUSR1)  # hiviscont.process_exit: stacks into the log
                time.sleep(0.5)
                os.killpg(self.process.pid, signal.SIGKILL)
                self.process.wait(timeout=5.0)
        return self.process.returncode


def ros2_command() -> list[str]:
    """The `ros2` on PATH (real ros2cli or the project's shim from scripts/env.sh)."""
    shim = REPO_ROOT / "scripts" / "bin" / "ros2"
    found = shutil.which("ros2")
    return [found] if found else [str(shim)]


def run_ros2(*args: str, timeout: float = 60.0, check: bool = False) -> subprocess.CompletedProcess:
    """Run the `ros2` command line and capture its output."""
    result = subprocess.run([*ros2_command(), *args], capture_output=True, text=True,
                            timeout=timeout, env={**os.environ, "PYTHONUNBUFFERED": "1"})
    if check and result.returncode != 0:
        raise AssertionError(f"ros2 {' '.join(args)} failed ({result.returncode}):\n"
                             f"{result.stdout}\n{result.stderr}")
    return result


def wait_until(predicate, timeout: float = 20.0, period: float = 0.1, what: str = "condition") -> None:
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if predicate():
            return
        time.sleep(period)
    raise AssertionError(f"timed out after {timeout:.0f}s waiting for {what}")




def start_real_time_robot(start_node, ros_context, ros_executor, probe_name: str, blocks: list[tuple[str, float, float]]):
    """sim_robot paced at real time with small images (motions last seconds of wall clock), a probe
    node in the test's context, and red square blocks (name, x, y) spawned: (robot process, probe)."""
    from geometry_msgs.msg import Point
    from hiviscont_msgs.msg import ObjectState
    from hiviscont_msgs.srv import SpawnObjects
    from rclpy.node import Node

    robot = start_node("hiviscont_robot", "sim_robot", "--ros-args", "-p", "real_time_factor:=1.0",
                       "-p", "image_width:=160", "-p", "image_height:=120")
    node = Node(probe_name, context=ros_context)
    ros_executor.add_node(node)
    spawn = node.create_client(SpawnObjects, "/sim/spawn_objects")
    assert spawn.wait_for_service(timeout_sec=60.0), robot.output()
    objects = []
    for name, x, y in blocks:
        item = ObjectState(name=name, object_type="red_square_block")
        item.pose.position = Point(x=x, y=y, z=0.0)
        item.pose.orientation.w = 1.0
        objects.append(item)
    # The first call to a service just discovered can lose its response (the server's reply
    # writer not yet matched to this client); ask again, and "already exists" then means done.
    for attempt in range(3):
        future = spawn.call_async(SpawnObjects.Request(objects=objects))
        try:
            wait_until(future.done, 10.0, what="spawn")
            break
        except AssertionError:
            if attempt == 2:
                raise
    answer = future.result()
    assert answer.success or "already exists" in answer.message, answer.message
    return robot, node
