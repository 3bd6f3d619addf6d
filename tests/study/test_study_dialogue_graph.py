"""The repair dialogue through the running graph (sim_robot, perception, concept server and
task_node, each in its own process): a demonstrated object the memory lacks is taught on the spot
when the robot asks; during the build an answer it cannot read gets a re-phrased question with the
same id, "stop" cancels the build, and the node keeps serving."""

from __future__ import annotations

import threading
import time

import pytest
import yaml

from hiviscont.study.session import load_sessions, plan_session

pytestmark = [pytest.mark.ros, pytest.mark.slow]

SESSION = {
    "id": "dialogue-test", "domain": "house", "seed": 7,
    "demonstration": [
        {"object": "orange_square_tile", "place": {"reference": 0, "relation": "top right"},
         "say": "An orange square tile for the floor."},
        {"object": "red_short_rectangular_block", "place": {"reference": 1, "relation": "top", "yaw": 90},
         "say": "A red block as a pillar."}],
    "teach": {"object": "green_curve_block", "say": "This is a green curve block, it is a green roof."},
    "request": {"say": "Build the same thing again."},
    "inventory": ["orange_square_tile", "orange_square_block", "red_short_rectangular_block"],
    "expected": ["orange_square_tile", "red_short_rectangular_block"],
}
DESCRIPTION = "It is an orange square tile, orange and flat, used as a floor."


def test_questions_answers_rephrasing_and_stop_through_the_graph(start_node, tmp_path):
    import torch
    from hiviscont_msgs.srv import ListConcepts
    from std_srvs.srv import Trigger

    from hiviscont.concepts.memories import train_memory
    from hiviscont.concepts.training import load_config
    from hiviscont_tasks.study_client import RosStudyGraph

    torch.set_num_threads(1)
    (tmp_path / "session.yaml").write_text(yaml.safe_dump(SESSION))
    session = load_sessions([tmp_path / "session.yaml"])[0]
    plan = plan_session(session)
    memory = train_memory("house", ("hull",), load_config("tiny"), tmp_path / "mem",
                          [session.teach.object_type, "orange_square_tile"], progress=False)["hull"]
    nodes = [start_node("hiviscont_robot", "sim_robot", "--ros-args", "-p", "real_time_factor:=0.0"),
             start_node("hiviscont_perception", "perception", "--ros-args", "-p", "max_stamp_skew_s:=5.0"),
             # every runner-up counts as close (ask_margin 1): the build asks at its first node
             start_node("hiviscont_tasks", "task_node", "--ros-args", "-p", "choice_threshold:=0.0",
                        "-p", "ask_margin:=1.0", "-p", "answer_timeout_s:=40.0", "-p", "dialogue:=true"),
             start_node("hiviscont_concepts", "concept_server", "--ros-args", "-p", f"memory_path:={memory}",
                        "-p", "model:=hull")]
    logs = lambda: "\n".join(n.output()[-3000:] for n in nodes)  # noqa: E731
    driver = RosStudyGraph("dialogue_test")
    questions: list[dict] = []
    lock = threading.Lock()

    def participant(kind: str, payload: dict) -> None:
        if kind != "question":
            return
        with lock:
            questions.append(payload)
        if payload["kind"] == "teach":
            driver.say(DESCRIPTION)
        elif payload["kind"] == "which":
            driver.say("purple monkey dishwasher" if payload["attempt"] == 1 else "stop")

    try:
        driver.wait_until_ready(180.0, model="hull")
        driver.listen(participant)
        driver.reset(session.seed)
        driver.start_demonstration()
        for index, (pose, step) in enumerate(zip(plan.demonstration, session.demonstration), start=1):
            driver.spawn([pose])
            time.sleep(0.3)
            driver.say(step.say)
            driver.wait_scene_graph_nodes(index, 90.0)
        driver.finish_demonstration()
        teach = [q for q in questions if q["kind"] == "teach"]
        assert len(teach) == 1 and teach[0]["node_index"] == 1, (questions, logs())
        assert "orange square tile" in teach[0]["text"]
        listed = driver._call("/concepts/list", ListConcepts.Request())
        assert "orange_square_tile" in [c.name for c in listed.concepts], logs()

        driver.remove_all()
        driver.spawn(plan.inventory)
        time.sleep(0.3)
        outcome = driver.request_build(session.request_say, 240.0)
        assert outcome.state == "cancelled", (outcome, logs())
        which = [q for q in questions if q["kind"] == "which"]
        assert [q["attempt"] for q in which] == [1, 2], (which, logs())
        assert which[0]["id"] == which[1]["id"] and which[1]["text"].startswith("Sorry")
        assert len(which[0]["choices"]) >= 2 and len(which[0]["candidates"]) == len(which[0]["choices"])
        assert any(s["state"] == "asking" for s in outcome.statuses)
        # still serving after all of it
        answer = driver._call("/task/cancel_build", Trigger.Request())
        assert answer.success and "no build is running" in answer.message
        assert all(n.alive() for n in nodes), logs()
    finally:
        driver.listen(None)
        driver.close()
