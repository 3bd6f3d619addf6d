"""scripts/run_nodes.sh as a person uses it: started in the background, a node killed with -9 is
restarted by --respawn (and reported on /rosout) and leaves no node behind, and SIGINT to the script stops every node
cleanly, without the SIGKILL fallback (a node whose shutdown stalls ends itself, hiviscont.process_exit)."""

from __future__ import annotations

import os
import re
import signal
import subprocess
import time
import warnings
from pathlib import Path

import pytest
from ros_helpers import REPO_ROOT, wait_until

pytestmark = pytest.mark.ros


def test_run_nodes_respawns_a_killed_node_and_stops_cleanly(ros_context, ros_executor, tmp_path):
    from rcl_interfaces.msg import Log
    from rclpy.node import Node
    from std_srvs.srv import Trigger

    log_path = tmp_path / "run_nodes.log"
    with open(log_path, "w") as log:
        script = subprocess.Popen([str(REPO_ROOT / "scripts" / "run_nodes.sh"), "--nodes", "perception,task_node",
                                   "--respawn"], stdout=log, stderr=subprocess.STDOUT, start_new_session=True,
                                  env={**os.environ, "STOP_TIMEOUT_S": "10"})
    output = lambda: log_path.read_text(errors="replace")  # noqa: E731
    try:
        node = Node("run_nodes_probe", context=ros_context)
        ros_executor.add_node(node)
        rosout: list[Log] = []
        node.create_subscription(Log, "/rosout", rosout.append, 100)
        cancel = node.create_client(Trigger, "/task/cancel_build")
        assert cancel.wait_for_service(timeout_sec=60.0), output()
        run_dir = Path(re.search(r"node pids in (\S+?)\)", output()).group(1))
        wait_until(lambda: (run_dir / "task_node.pid").exists(), 10.0, what="pid file")
        first = int((run_dir / "task_node.pid").read_text())
        first_node = _children(first)
        assert first_node, "ros2 run runs the node as its child"
        os.kill(first, signal.SIGKILL)
        wait_until(lambda: (run_dir / "task_node.pid").exists()
                   and int((run_dir / "task_node.pid").read_text()) != first, 30.0, what=f"respawn\n{output()}")
        assert "task_node exited with status 137; restarting it" in output()
        # the node of a killed `ros2 run` does not live on beside its replacement
        wait_until(lambda: not any(_alive(pid) for pid in first_node), 10.0, what="the old task node exiting")
        time.sleep(1.0)  # the restarted node leaves the graph of the old one behind
        assert cancel.wait_for_service(timeout_sec=60.0), output()
        future = cancel.call_async(Trigger.Request())
        wait_until(future.done, 15.0, what="the restarted task node answering")
        wait_until(lambda: any("restarting" in m.msg and m.name == "run_nodes" for m in rosout), 20.0,
                   what=f"the respawn reported on /rosout\n{output()}")
        started = time.monotonic()
        os.kill(script.pid, signal.SIGINT)  # as `kill -INT %1` of a backgrounded script
        script.wait(timeout=20.0)
        assert time.monotonic() - started < 12.0
        assert "[run_nodes] stopped" in output() and "killing it" not in output(), output()
        # a stalled shutdown ended by the node's own deadline (hiviscont.process_exit) or by ros2 run's
        if "shutdown did not finish" in output() or "s of SIGTERM" in output():
            warnings.warn(f"a node's shutdown stalled and was ended by its deadline:\n{output()}", stacklevel=1)
    finally:
        if script.poll() is None:
            os.killpg(script.pid, signal.SIGKILL)


def _children(pid: int) -> list[int]:
    found = subprocess.run(["pgrep", "-P", str(pid)], capture_output=True, text=True).stdout.split()
    return [int(child) for child in found]


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    return Path(f"/proc/{pid}/stat").exists() and Path(f"/proc/{pid}/stat").read_text().split()[2] != "Z"
