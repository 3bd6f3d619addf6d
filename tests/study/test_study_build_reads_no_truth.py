"""A whole study session through the running graph (sim_robot, perception, task_node and the
concept server, each in its own process): during the demonstration and the build nothing reads
simulator truth; the only reads are the harness's /sim/* calls, and /sim/ground_truth is called
once, by the runner's scoring after the build."""

from __future__ import annotations

import json

import pytest
import yaml
from graph_session import start_graph
from ros_helpers import wait_until

from hiviscont.paths import sim_assets_dir
from hiviscont.study.runner import RunnerTimeouts, StudyConfig, run_study_with
from hiviscont.study.session import load_sessions, plan_session

pytestmark = [pytest.mark.ros, pytest.mark.slow]


def test_a_whole_build_reads_no_simulator_truth(start_node, tmp_path):
    from std_srvs.srv import Trigger

    from hiviscont_tasks.study_client import RosStudyGraph

    # pub-01 with an inventory of exactly the structure's pieces: whichever the tiny memory below
    # picks for a node, its footprint (which the robot measures) keeps the demonstrated layout
    source = yaml.safe_load((sim_assets_dir() / "study" / "pub-01.yaml").read_text())
    source["inventory"] = list(source["expected"])
    (tmp_path / "session.yaml").write_text(yaml.safe_dump(source))
    session = load_sessions([tmp_path / "session.yaml"])[0]
    # a tiny memory ranks objects poorly: choose the best one whatever its score, since this test
    # is about what the robot reads, not about what it recognises
    nodes = start_graph(start_node, tmp_path, [session.teach.object_type], ["choice_threshold:=0.0", "dialogue:=false"])
    logs = lambda: "\n".join(n.output()[-3000:] for n in nodes)  # noqa: E731
    driver = RosStudyGraph("truth_read_test")
    try:
        reads_client = driver._node.create_client(Trigger, "/sim/truth_reads")
        assert reads_client.wait_for_service(timeout_sec=120.0), logs()

        def graph_for(model, plan):
            driver.wait_until_ready(180.0, model=model)
            return driver

        config = StudyConfig(models=["hull"], out_dir=tmp_path / "study",
                             timeouts=RunnerTimeouts(build_s=300.0))
        results = run_study_with(graph_for, [plan_session(session)], [], config, log=lambda line: None)
        record = results["models"]["hull"]["sessions"][0]
        assert record["build_state"] == "succeeded", (record["build_message"], record["error"], logs())

        future = reads_client.call_async(Trigger.Request())
        wait_until(future.done, 30.0, what="/sim/truth_reads")
        reads = json.loads(future.result().message)

        # the same request as the /task/build action: the pick area is empty now, so the build
        # plans, looks, and fails with the reason, reported as the action's result
        from hiviscont_msgs.action import Build
        from rclpy.action import ActionClient

        build = ActionClient(driver._node, Build, "/task/build")
        assert build.wait_for_server(timeout_sec=30.0)
        feedback = []
        sent = build.send_goal_async(Build.Goal(request=session.request_say),
                                     feedback_callback=lambda m: feedback.append(m.feedback.state))
        wait_until(sent.done, 30.0, what="build goal accepted")
        outcome = sent.result().get_result_async()
        wait_until(outcome.done, 120.0, what=f"build action result\n{logs()}")
        result = outcome.result().result
        assert not result.success and result.state == "failed" and "pick area is empty" in result.message, result
        assert "planning" in feedback and "building" in feedback
    finally:
        driver.close()
    assert reads.get("unscoped", 0) == 0, reads
    assert reads.get("/sim/ground_truth") == 1, reads  # the runner's scoring, after the build
    assert set(reads) <= {"/sim/ground_truth", "/sim/spawn_objects", "/sim/reset", "/sim/remove_objects"}, reads
    for node in nodes:
        assert node.alive(), node.output()[-3000:]
