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
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent))
from ros_helpers import NodeProcess, ros2_command  # noqa: E402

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

