"""A study session recorded as a ROS 2 bag and played back (every node in its own process): the
runner's recorder hook (what `hiviscont study --record DIR` uses) writes the session's topics,
images at the camera rate; `hiviscont bag info` reads it; `hiviscont bag play` republishes it onto a
graph without a task node, and the /task/build_status sequence a subscriber then receives equals
the one the study saw live."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import threading
from pathlib import Path

import pytest
from graph_session import floor_and_pillar, load, start_graph
from ros_helpers import wait_until

from hiviscont.study.runner import GraphProcesses, RunnerTimeouts, StudyConfig, run_study_with, session_recorder

pytestmark = [pytest.mark.ros, pytest.mark.slow]

# the inventory is exactly the structure's pieces, so a tiny memory's choice still builds it
SESSION = floor_and_pillar("record-test", 5, "blue_square_tile", ["blue_square_tile", "red_short_rectangular_block"])
CAMERA_RATE_HZ = 10.0  # sim_robot's camera_rate_hz default


def hiviscont(*args: str, timeout: float = 120.0) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "hiviscont.cli", *args], capture_output=True, text=True,
                          timeout=timeout, env={**os.environ, "PYTHONUNBUFFERED": "1"})


def recorded(path: Path, topic: str) -> list:
    """(log time, decoded message) of a topic, decoded with the bag's own definitions (mcap_ros2)."""
    from mcap.reader import make_reader
    from mcap_ros2.decoder import DecoderFactory

    with open(path, "rb") as stream:
        reader = make_reader(stream, decoder_factories=[DecoderFactory()])
        return [(record.log_time, message) for _s, _c, record, message in reader.iter_decoded_messages(topics=[topic])]


def as_status(message) -> dict:
    return {"state": message.state, "node_index": int(message.node_index), "node_count": int(message.node_count),
            "concepts": list(message.concepts), "chosen_object": message.chosen_object,
            "attempts": int(message.attempts), "message": message.message}


def test_a_recorded_session_replays_its_build_status_sequence(start_node, ros_context, ros_executor, tmp_path):
    import rclpy

    from hiviscont_msgs.msg import BuildStatus
    from hiviscont_tasks.study_client import RosStudyGraph

    session, plan = load(SESSION, tmp_path)
    nodes = start_graph(start_node, tmp_path, [session.teach.object_type], ["choice_threshold:=0.0", "dialogue:=false"])
    logs = lambda: "\n".join(n.output()[-3000:] for n in nodes)  # noqa: E731
    driver = RosStudyGraph("recording_test")
    processes = GraphProcesses(tmp_path / "logs")
    try:
        def graph_for(model, _plan):
            driver.wait_until_ready(180.0, model=model)
            return driver

        config = StudyConfig(models=["hull"], out_dir=tmp_path / "study", timeouts=RunnerTimeouts(build_s=300.0),
                             record_dir=tmp_path / "recordings")
        results = run_study_with(graph_for, [plan], [], config, log=lambda _line: None,
                                 around_session=session_recorder(processes, config.record_dir,
                                                                 driver.wait_for_recorder))
    finally:
        driver.close()
        processes.stop_all()
    record = results["models"]["hull"]["sessions"][0]
    assert record["build_state"] == "succeeded", (record["build_message"], record["error"], logs())
    live = record["build_statuses"]
    assert len(live) >= 3 and live[-1]["state"] == "succeeded"
    path = Path(record["recording"])
    assert path == (tmp_path / "recordings" / "hull" / "record-test.mcap").resolve() and path.exists()
    for node in nodes:  # the graph goes away: what follows comes from the bag alone
        node.stop()

    info = hiviscont("bag", "info", str(path), "--json")
    assert info.returncode == 0, info.stderr
    summary = json.loads(info.stdout)
    topics = summary["topics"]
    assert summary["complete"] and summary["profile"] == "ros2"
    for topic in ("/utterance", "/task/scene_graph", "/task/goal_graph", "/task/build_status", "/joint_states",
                  "/pick_camera/image_raw", "/pick_camera/depth", "/pick_camera/camera_info",
                  "/task_camera/image_raw", "/task_camera/depth", "/task_camera/camera_info"):
        assert topics.get(topic, {}).get("count"), (topic, sorted(topics))
    assert topics["/task/scene_graph"]["durability"] == "transient_local"
    for camera in ("pick_camera", "task_camera"):
        # not decimated: an image for (nearly) every camera_info, which the camera publishes with each
        # frame; at real_time_factor 0 on two cores the camera ticks at ~4 Hz instead of its 10 Hz
        images, infos = topics[f"/{camera}/image_raw"], topics[f"/{camera}/camera_info"]
        assert images["count"] >= 0.7 * infos["count"], (camera, images, infos)
        assert 2.0 <= images["rate_hz"] <= 1.05 * CAMERA_RATE_HZ, (camera, images)

    # the bag holds the live sequence: every status from the request's sentence on
    said = [t for t, message in recorded(path, "/utterance") if message.data == session.request_say]
    statuses = recorded(path, "/task/build_status")
    assert said, "the request's sentence is not in the bag"
    assert [as_status(m) for t, m in statuses if t > said[-1]] == live

    node = rclpy.create_node("replay_listener", context=ros_context)
    replayed: list[dict] = []
    lock = threading.Lock()

    def on_status(message) -> None:
        with lock:
            replayed.append(as_status(message))

    node.create_subscription(BuildStatus, "/task/build_status", on_status, 50)
    ros_executor.add_node(node)
    wait_until(lambda: node.count_publishers("/task/build_status") == 0, 10.0, what="no task node on the graph")
    play = hiviscont("bag", "play", str(path), "--topics", "/task/build_status", "--rate", "4", "--delay", "2.0")
    assert play.returncode == 0, play.stderr + play.stdout
    wait_until(lambda: len(replayed) >= len(statuses), 10.0, what="the replayed build statuses")
    with lock:
        assert replayed == [as_status(m) for _t, m in statuses]
        assert replayed[-len(live):] == live
