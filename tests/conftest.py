"""Shared pytest fixtures: isolated rclpy contexts and node processes started with `ros2 run`.

Every test run gets its own ROS_DOMAIN_ID (from the pid) and localhost-only discovery, so runs on
one machine do not see each other. ROS_PYTHON_CHECK_FIELDS=1 makes message classes type-check.
"""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path

import pytest

REPO_ROOT = Path(__file__).resolve().parent.parent

os.environ.setdefault("ROS_DOMAIN_ID", str(10 + os.getpid() % 200))
os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
os.environ["ROS_PYTHON_CHECK_FIELDS"] = "1"
os.environ.setdefault("MUJOCO_GL", "egl")
os.environ.setdefault("HF_HUB_OFFLINE", "1")
os.environ.setdefault("TRANSFORMERS_OFFLINE", "1")


def ros_available() -> bool:
    try:
        import rclpy  # noqa: F401
        import hiviscont_msgs  # noqa: F401
    except ImportError:
        return False
    return True


def pytest_collection_modifyitems(config, items):
    if ros_available():
        return
    skip = pytest.mark.skip(reason="ROS workspace not built/sourced: run ./scripts/test.sh")
    for item in items:
        if "ros" in item.keywords:
            item.add_marker(skip)


@pytest.fixture
def ros_context():
    """A fresh rclpy Context, initialised for this test and shut down after it."""
    import rclpy
    from rclpy.context import Context

    context = Context()
    rclpy.init(context=context)
    yield context
    rclpy.try_shutdown(context=context)


@pytest.fixture
def ros_executor(ros_context):
    """A MultiThreadedExecutor bound to the test's context, spinning in a background thread."""
    import threading

    from rclpy.executors import MultiThreadedExecutor

    executor = MultiThreadedExecutor(num_threads=4, context=ros_context)
    thread = threading.Thread(target=executor.spin, daemon=True)
    thread.start()
    yield executor
    executor.shutdown(timeout_sec=2.0)
    thread.join(timeout=5.0)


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
                os.killpg(self.process.pid, signal.SIGKILL)
                self.process.wait(timeout=5.0)
        return self.process.returncode


def ros2_command() -> list[str]:
    """The `ros2` on PATH (real ros2cli or the project's shim from scripts/env.sh)."""
    shim = REPO_ROOT / "scripts" / "bin" / "ros2"
    import shutil

    found = shutil.which("ros2")
    return [found] if found else [str(shim)]


@pytest.fixture
def start_node(tmp_path) -> Iterator:
    """start_node(package, executable, *ros_args) -> NodeProcess; every node is stopped after the test."""
    started: list[NodeProcess] = []

    def _start(package: str, executable: str, *args: str, env: dict | None = None) -> NodeProcess:
        log_path = tmp_path / f"{executable}-{len(started)}.log"
        argv = [*ros2_command(), "run", package, executable, *args]
        full_env = {**os.environ, **(env or {}), "PYTHONUNBUFFERED": "1"}
        log = open(log_path, "w")
        process = subprocess.Popen(argv, stdout=log, stderr=subprocess.STDOUT, env=full_env,
                                   start_new_session=True, cwd=REPO_ROOT)
        node = NodeProcess(argv=argv, process=process, log_path=log_path, env=full_env)
        started.append(node)
        return node

    yield _start
    for node in reversed(started):
        node.stop()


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


sys.path.insert(0, str(REPO_ROOT / "tests"))
