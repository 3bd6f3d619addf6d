"""The repair dialogue through the running graph (sim_robot, perception, concept server and
task_node, each in its own process): a demonstrated object the memory lacks is taught on the spot
when the robot asks; during the build an answer it cannot read gets a re-phrased question with the
same id, "stop" cancels the build, and the node keeps serving."""

from __future__ import annotations

import threading

import pytest

from graph_session import demonstrate, floor_and_pillar, lay_out_inventory, load, start_graph

pytestmark = [pytest.mark.ros, pytest.mark.slow]

SESSION = floor_and_pillar("dialogue-test", 7, "orange_square_tile",
                           ["orange_square_tile", "orange_square_block", "red_short_rectangular_block"])
DESCRIPTION = "It is an orange square tile, orange and flat, used as a floor."


def test_questions_answers_rephrasing_and_stop_through_the_graph(start_node, tmp_path):
    from hiviscont_msgs.srv import ListConcepts
    from std_srvs.srv import Trigger

    from hiviscont_tasks.study_client import RosStudyGraph

    session, plan = load(SESSION, tmp_path)
    # every runner-up counts as close (ask_margin 1): the build asks at its first node
    nodes = start_graph(start_node, tmp_path, [session.teach.object_type, "orange_square_tile"],
                        ["choice_threshold:=0.0", "ask_margin:=1.0", "answer_timeout_s:=40.0", "dialogue:=true"])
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
        demonstrate(driver, session, plan)
        teach = [q for q in questions if q["kind"] == "teach"]
        assert len(teach) == 1 and teach[0]["node_index"] == 1, (questions, logs())
        assert "orange square tile" in teach[0]["text"]
        listed = driver._call("/concepts/list", ListConcepts.Request())
        assert "orange_square_tile" in [c.name for c in listed.concepts], logs()

        lay_out_inventory(driver, plan)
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
