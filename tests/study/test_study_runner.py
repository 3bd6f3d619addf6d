"""The runner's orchestration against a scripted graph (no ROS): phases, errors, results on disk.

The scripted graph is a stand-in for the ROS graph only in these tests (it keeps a list of objects
and a scene graph, and "builds" by moving inventory objects); the live runner drives the real nodes.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from hiviscont.paths import sim_assets_dir
from hiviscont.study.runner import (
    BuildOutcome,
    GraphError,
    NodeSpec,
    RunnerTimeouts,
    StudyConfig,
    check_entries,
    fresh_memory_copy,
    run_session,
    run_study_with,
)
from hiviscont.study.scoring import PlacedObject
from hiviscont.study.session import load_session_entries, parse_session

import yaml

PUBLIC = sim_assets_dir() / "study"
FAST = RunnerTimeouts(ready_s=1, scene_node_s=1, build_s=1, settle_s=0.0)


class ScriptedGraph:
    """Records the runner's calls; `behaviour` picks how the request goes."""

    def __init__(self, plan, behaviour: str = "perfect"):
        self.plan = plan
        self.behaviour = behaviour
        self.objects: dict[str, PlacedObject] = {}
        self.calls: list[str] = []
        self.nodes: list[dict] = []
        self.demonstrating = False

    def wait_until_ready(self, timeout_s, model=None):
        return "ready"

    def reset(self, seed):
        self.calls.append(f"reset {seed}")
        self.objects.clear()

    def spawn(self, objects):
        self.calls.append(f"spawn {len(objects)}")
        for item in objects:
            self.objects[item.name] = PlacedObject(item.name, item.object_type, item.x, item.y, item.yaw, item.z)

    def remove_all(self):
        self.calls.append("remove_all")
        self.objects.clear()

    def ground_truth(self):
        return list(self.objects.values())

    def start_demonstration(self):
        self.calls.append("start_demonstration")
        self.demonstrating, self.nodes = True, [{"index": 0}]

    def finish_demonstration(self):
        self.calls.append("finish_demonstration")
        self.demonstrating = False

    def say(self, text):
        self.calls.append(f"say {text[:12]}")
        if self.demonstrating:
            step = self.plan.session.demonstration[len(self.nodes) - 1]
            self.nodes.append({"index": len(self.nodes), "object_type": step.object_type,
                               "reference": step.place.reference, "relation": step.place.relation})

    def wait_scene_graph_nodes(self, count, timeout_s):
        if self.behaviour == "deaf" or len(self.nodes) - 1 < count:
            raise GraphError(f"the scene graph did not reach {count} nodes within {timeout_s:.0f} s")
        return {"nodes": self.nodes}

    def teach(self, name, description, camera):
        self.calls.append(f"teach {name} {camera}")
        return "taught"

    def request_build(self, text, timeout_s):
        self.say(text)
        if self.behaviour == "hang":
            return BuildOutcome("timeout", "building node 1")
        wanted = list(self.plan.session.expected)
        if self.behaviour == "wrong_roof":
            wanted = [w.replace("green_curve", "yellow_curve") for w in wanted]
        for pose, leaf in zip(self.plan.demonstration, wanted):
            name = next((n for n, o in self.objects.items() if o.object_type == leaf and n.startswith("inv")), None)
            if name is None:  # nothing of that type left: the node stays empty
                continue
            self.objects[f"placed_{name}"] = PlacedObject(name, leaf, pose.x, pose.y, pose.yaw, pose.z)
            del self.objects[name]
        return BuildOutcome("succeeded", "built", [{"state": "succeeded"}])

    def cancel_build(self):
        self.calls.append("cancel_build")

    def goal_graph(self):
        return {"nodes": []}


def plans():
    found, invalid = check_entries(load_session_entries([PUBLIC / "pub-01.yaml", PUBLIC / "pub-07.yaml"]))
    assert invalid == []
    return found


def test_one_session_runs_the_phases_in_order():
    plan = plans()[0]
    graph = ScriptedGraph(plan)
    run = run_session(graph, plan, "hiviscont", FAST, log=lambda _: None)
    assert run.record.success and run.record.node_accuracy == 1.0 and run.record.error == ""
    calls = graph.calls
    assert calls[:3] == ["reset 1", "start_demonstration", "spawn 1"]
    assert calls.count("spawn 1") == 7  # six demonstration objects, then the taught one alone
    assert calls.index("finish_demonstration") < calls.index("teach green_curve_block pick_camera")
    assert calls[-2:] == ["spawn 9", "say Build me a h"]
    assert set(run.phases_s) == {"reset", "demonstration", "teaching", "build"}


def test_failures_are_recorded_and_scored():
    plan = plans()[0]
    hang = run_session(ScriptedGraph(plan, "hang"), plan, "falcon", FAST, log=lambda _: None)
    assert not hang.record.success and "build timed out after 1 s" in hang.record.error
    assert hang.record.built == [None] * 6 and hang.record.node_accuracy == 0.0
    deaf_graph = ScriptedGraph(plan, "deaf")
    deaf = run_session(deaf_graph, plan, "falcon", FAST, log=lambda _: None)
    assert "did not reach 1 nodes" in deaf.record.error and not deaf.record.success
    assert sum(call.startswith("say I start") for call in deaf_graph.calls) == 2  # said once more
    # The demonstration objects still on the table are not taken for a build.
    assert deaf.record.built == [None] * 6 and deaf.record.node_accuracy == 0.0
    wrong = run_session(ScriptedGraph(plan, "wrong_roof"), plan, "falcon", FAST, log=lambda _: None)
    assert wrong.record.error == "" and wrong.record.node_accuracy == pytest.approx(4 / 6)


def test_study_writes_json_table_and_figures(tmp_path: Path):
    found = plans()
    behaviours = {("hiviscont", "pub-01"): "perfect", ("hiviscont", "pub-07"): "perfect",
                  ("falcon", "pub-01"): "wrong_roof", ("falcon", "pub-07"): "hang"}
    config = StudyConfig(models=["hiviscont", "falcon"], out_dir=tmp_path, timeouts=FAST)
    invalid = [{"id": "bad", "source": "x", "problems": ["overlap"]}]
    payload = run_study_with(lambda model, plan: ScriptedGraph(plan, behaviours[(model, plan.session.id)]),
                             found, invalid, config, log=lambda _: None)
    on_disk = json.loads((tmp_path / "study.json").read_text())
    assert on_disk["complete"] and on_disk["invalid_sessions"] == invalid
    assert on_disk["models"]["hiviscont"]["success_rate"] == 1.0
    assert on_disk["models"]["falcon"]["success_rate"] == 0.0
    assert on_disk["models"]["falcon"]["node_accuracy"] == pytest.approx((4 / 6 + 0) / 2)
    sessions = on_disk["models"]["falcon"]["sessions"]
    assert [s["id"] for s in sessions] == ["pub-01", "pub-07"]
    assert set(sessions[0]) >= {"id", "success", "node_accuracy", "expected", "built", "error"}
    assert "timed out" in sessions[1]["error"]
    assert {t["metric"] for t in on_disk["wilcoxon"]} == {"node_accuracy", "success"}
    assert "| Success Rate(%) | $100.00\\pm0.00$ | $0.00\\pm0.00$ |" in (tmp_path / "study_table.md").read_text()
    for model in ("hiviscont", "falcon"):
        for session_id in ("pub-01", "pub-07"):
            assert (tmp_path / "figures" / f"{session_id}_{model}.png").stat().st_size > 10_000
    assert payload["models"]["hiviscont"]["sessions"][0]["figure"] == "figures/pub-01_hiviscont.png"


def test_a_graph_that_cannot_start_is_an_error_not_a_crash(tmp_path: Path):
    plan = plans()[:1]

    def broken(model, plan):
        raise GraphError("concept_server exited")

    payload = run_study_with(broken, plan, [], StudyConfig(["hiviscont"], tmp_path, FAST), log=lambda _: None)
    session = payload["models"]["hiviscont"]["sessions"][0]
    assert session["error"] == "graph not ready: concept_server exited" and not session["success"]


def test_invalid_and_duplicate_sessions_are_reported(tmp_path: Path):
    raw = yaml.safe_load((PUBLIC / "pub-01.yaml").read_text())
    overlapping = dict(raw, id="overlap")
    overlapping["demonstration"] = [dict(step) for step in raw["demonstration"]]
    overlapping["demonstration"][1] = dict(raw["demonstration"][1], place={"reference": 1, "relation": "top"})
    (tmp_path / "sessions.yaml").write_text(yaml.safe_dump([raw, raw, overlapping]))
    found, invalid = check_entries(load_session_entries([tmp_path / "sessions.yaml"]))
    assert found == []
    assert [item["id"] for item in invalid] == ["pub-01", "pub-01", "overlap"]
    assert "duplicate session id" in invalid[0]["problems"][0]
    assert "overlap" in invalid[2]["problems"][0]


def test_node_command_lines_and_memory_copies(tmp_path: Path):
    spec = NodeSpec("hiviscont_concepts", "concept_server", {"model": "falcon", "memory_path": "/m/x.json"})
    assert spec.argv() == ["ros2", "run", "hiviscont_concepts", "concept_server", "--ros-args",
                           "-p", "model:=falcon", "-p", "memory_path:=/m/x.json"]
    source = tmp_path / "trained"
    source.mkdir()
    (source / "study-house-falcon.json").write_text("{}")
    (source / "study-house-falcon.safetensors").write_bytes(b"x")
    (source / "study-house-hiviscont.json").write_text("{}")
    copy = fresh_memory_copy(source / "study-house-falcon.json", tmp_path / "fresh")
    assert copy == tmp_path / "fresh" / "study-house-falcon.json"
    assert sorted(p.name for p in (tmp_path / "fresh").iterdir()) == ["study-house-falcon.json",
                                                                      "study-house-falcon.safetensors"]
    with pytest.raises(FileNotFoundError):
        fresh_memory_copy(tmp_path / "nothing.json", tmp_path / "fresh2")
