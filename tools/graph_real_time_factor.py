"""Real-time factor of the running sim_robot node with both cameras streaming.

Starts sim_robot with `ros2 run` (its own process), subscribes to both cameras' RGB and depth as
the perception node does, spawns blocks and runs pick-and-place cycles through /robot/pick_place.
Reports simulated seconds (/clock) per wall second during the motions, and the frame rate each
camera delivered meanwhile. The harness places the blocks, so it gives the footprints itself.

    python tools/graph_real_time_factor.py [--real-time-factor 1.0] [--cycles 4] [--out FILE.json]
"""

from __future__ import annotations

import argparse
import json
import math
import os
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--real-time-factor", type=float, default=1.0, help="sim_robot's pacing (0: unpaced)")
    parser.add_argument("--cycles", type=int, default=4)
    parser.add_argument("--out", type=Path)
    args = parser.parse_args()

    import rclpy
    from geometry_msgs.msg import Point
    from hiviscont_msgs.msg import Footprint, ObjectState
    from hiviscont_msgs.srv import PickPlace, SpawnObjects
    from rclpy.executors import MultiThreadedExecutor
    from rosgraph_msgs.msg import Clock
    from sensor_msgs.msg import Image
    from std_srvs.srv import Trigger

    env = {**os.environ, "ROS_DOMAIN_ID": str(os.getpid() % 100 + 100), "ROS_AUTOMATIC_DISCOVERY_RANGE": "LOCALHOST"}
    os.environ.update(env)
    robot = subprocess.Popen(["ros2", "run", "hiviscont_robot", "sim_robot", "--ros-args", "-p",
                              f"real_time_factor:={args.real_time_factor}"], env=env, start_new_session=True,
                             stdout=subprocess.DEVNULL, stderr=subprocess.STDOUT)
    rclpy.init()
    node = rclpy.create_node("real_time_probe")
    executor = MultiThreadedExecutor(num_threads=3)
    executor.add_node(node)
    threading.Thread(target=executor.spin, daemon=True).start()
    state = {"clock": 0.0, "frames": {}, "counting": False}
    lock = threading.Lock()

    def on_clock(message):
        with lock:
            state["clock"] = message.clock.sec + message.clock.nanosec * 1e-9

    def on_frame(topic):
        def count(_message):
            with lock:
                if state["counting"]:
                    state["frames"][topic] = state["frames"].get(topic, 0) + 1
        return count

    node.create_subscription(Clock, "/clock", on_clock, 10)
    for camera in ("pick_camera", "task_camera"):
        for kind in ("image_raw", "depth"):
            topic = f"/{camera}/{kind}"
            node.create_subscription(Image, topic, on_frame(topic), 1)
    spawn = node.create_client(SpawnObjects, "/sim/spawn_objects")
    pick_place = node.create_client(PickPlace, "/robot/pick_place")
    home = node.create_client(Trigger, "/robot/home")

    def call(client, request, timeout=120.0):
        if not client.wait_for_service(timeout_sec=120.0):
            raise RuntimeError(f"{client.srv_name} not available")
        future = client.call_async(request)
        deadline = time.monotonic() + timeout
        while not future.done() and time.monotonic() < deadline:
            time.sleep(0.01)
        if not future.done():
            raise RuntimeError(f"{client.srv_name} gave no answer")
        return future.result()

    try:
        picks = [(0.40 + 0.05 * (i % 3), -0.30 + 0.06 * (i // 3)) for i in range(args.cycles)]
        places = [(0.40 + 0.05 * (i % 3), 0.18 + 0.06 * (i // 3)) for i in range(args.cycles)]
        objects = []
        for i, (x, y) in enumerate(picks):
            item = ObjectState(name=f"probe{i}", object_type="red_square_block")
            item.pose.position = Point(x=x, y=y, z=0.0)
            item.pose.orientation.w = 1.0
            objects.append(item)
        answer = call(spawn, SpawnObjects.Request(objects=objects))
        if not answer.success:
            raise RuntimeError(answer.message)
        call(home, Trigger.Request())
        time.sleep(2.0)  # subscriptions matched, frames flowing
        with lock:
            sim_start, state["counting"] = state["clock"], True
        wall_start = time.monotonic()
        for (x, y), (px, py) in zip(picks, places):
            request = PickPlace.Request(pick_yaw=0.0, place_yaw=0.0, max_attempts=1,
                                        pick_footprint=Footprint(length=0.03, width=0.03, height=0.03))
            request.pick_pose.position = Point(x=x, y=y, z=0.015)
            request.pick_pose.orientation.w = 1.0
            request.place_position = Point(x=px, y=py, z=0.015)
            result = call(pick_place, request)
            if not result.success:
                print(f"pick_place: {result.message}", file=sys.stderr)
        wall = time.monotonic() - wall_start
        with lock:
            simulated, state["counting"] = state["clock"] - sim_start, False
            frames = dict(state["frames"])
        report = {"real_time_factor_parameter": args.real_time_factor, "cycles": args.cycles,
                  "wall_s": round(wall, 3), "sim_s": round(simulated, 3),
                  "real_time_factor": round(simulated / wall, 3) if wall > 0 else math.nan,
                  "frames_per_s": {topic: round(count / wall, 2) for topic, count in sorted(frames.items())},
                  "cameras": "pick_camera and task_camera, RGB and depth, 640x480 at camera_rate_hz 10"}
        print(json.dumps(report, indent=2))
        if args.out:
            args.out.write_text(json.dumps(report, indent=2) + "\n")
    finally:
        executor.shutdown()
        node.destroy_node()
        rclpy.try_shutdown()
        os.killpg(robot.pid, signal.SIGINT)
        try:
            robot.wait(timeout=10)
        except subprocess.TimeoutExpired:
            os.killpg(robot.pid, signal.SIGKILL)
    return 0


if __name__ == "__main__":
    sys.exit(main())
