"""The study runner's orchestration: one session through the graph, then every session per model.

This module holds no ROS code. It drives a ``StudyGraph`` (the operations the runner needs from
the ROS 2 graph); ``hiviscont_tasks.study_client`` (ROS glue, outside the core library) is the implementation and
``GraphProcesses`` starts the nodes with ``ros2 run``, every node in its own process.

Per session (shared/study/FORMAT.md "Running one session"):
 1. reset the simulator; the model's concept server is (re)started on a fresh copy of the
    trained study memory;
 2. demonstration: start it, then per node spawn the object at its nominal pose in the task
    area, say its sentence on /utterance and wait for the scene graph to grow; finish it;
 3. teaching: clear the table, spawn the taught object alone in the pick camera's view, teach it
    with its sentence;
 4. request: clear the table, spawn the inventory on its seeded grid, say the request and wait
    for the build to end (timeout: cancel and record the error);
 5. score the simulator's ground truth.
A session whose graph call fails is recorded with the error and the run goes on. With
``StudyConfig.record_dir`` a recorder node writes each session's topics to a ROS 2 bag
(``session_recorder``).
"""

from __future__ import annotations

import json
import os
import shutil
import signal
import subprocess
import tempfile
import time
from collections.abc import Callable, Sequence
from contextlib import AbstractContextManager, contextmanager, nullcontext
from dataclasses import dataclass, field
from pathlib import Path
from typing import Protocol

from hiviscont.study.figures import draw_session
from hiviscont.study.scoring import (
    PlacedObject,
    SessionRecord,
    compare_models,
    markdown_table,
    record_from_score,
    score_build,
    summarise_model,
    to_task_objects,
)
from hiviscont.study.session import (
    InventoryItem,
    LoadedSession,
    SessionPlan,
    SpawnPose,
    check_entry,
    duplicate_ids,
    plan_session,
)
from hiviscont.study.participant import ScriptedParticipant
from hiviscont.workcell import DEFAULT_WORKCELL, Workcell

TERMINAL_BUILD_STATES = ("succeeded", "failed", "cancelled", "refused")


class GraphError(RuntimeError):
    """A graph operation that failed or timed out (the message says which and why)."""


@dataclass(frozen=True)
class BuildOutcome:
    state: str  # one of TERMINAL_BUILD_STATES, or "timeout"
    message: str
    statuses: list[dict] = field(default_factory=list)  # every BuildStatus seen, oldest first


class StudyGraph(Protocol):
    """What the runner needs from the graph. Every method raises GraphError on failure."""

    def wait_until_ready(self, timeout_s: float, model: str | None = None) -> str: ...
    def reset(self, seed: int) -> None: ...
    def spawn(self, objects: Sequence[SpawnPose | InventoryItem]) -> None: ...
    def remove_all(self) -> None: ...
    def ground_truth(self) -> list[PlacedObject]: ...
    def start_demonstration(self) -> None: ...
    def finish_demonstration(self) -> None: ...
    def say(self, text: str) -> None: ...
    def wait_scene_graph_nodes(self, count: int, timeout_s: float) -> dict: ...
    def teach(self, name: str, description: str, camera: str) -> str: ...
    def request_build(self, text: str, timeout_s: float) -> BuildOutcome: ...
    def cancel_build(self) -> None: ...
    def goal_graph(self) -> dict | None: ...
    # dialogue runs only: listener(kind, payload) for every question and build status
    def listen(self, listener: Callable[[str, dict], None] | None) -> None: ...
    # optional: the next colour frame of a camera, (H, W, 3) uint8, or None (pictures only)
    def camera_image(self, camera: str): ...


@dataclass(frozen=True)
class RunnerTimeouts:
    ready_s: float = 120.0  # nodes up and services available (model loading included)
    scene_node_s: float = 30.0  # one demonstration node recorded after its sentence
    build_s: float = 150.0  # the whole build after the request
    settle_s: float = 0.3  # after spawning, so the cameras publish a frame with the new objects
    # A participant whose sentence the robot did not pair with the new object says it again.
    demonstration_repeats: int = 1


@dataclass
class SessionRun:
    """Everything one session produced for one model."""

    record: SessionRecord
    placed: list[PlacedObject] = field(default_factory=list)
    scene_graph: dict | None = None
    goal_graph: dict | None = None
    teach_message: str = ""
    build: BuildOutcome | None = None
    phases_s: dict[str, float] = field(default_factory=dict)
    demonstration_repeats: int = 0
    dialogue: list[dict] | None = None  # what the participant said, when the dialogue ran
    questions: int = 0  # distinct questions the robot asked
    recording: str = ""  # the session's ROS 2 bag, when the study was recorded
    photo: object = None  # the task camera's colour frame after the build (figures only, not saved)


def _phase(log: Callable[[str], None], session_id: str, text: str) -> None:
    log(f"[{session_id}] {text}")


def _participant_listener(graph: StudyGraph, participant: ScriptedParticipant, session_id: str,
                          log: Callable[[str], None]) -> Callable[[str, dict], None]:
    """The participant hearing the robot: it answers questions and corrects wrong placements."""

    def listener(kind: str, payload: dict) -> None:
        if kind == "question":
            _phase(log, session_id, f"  robot asks ({payload['kind']}, node {payload['node_index']}): {payload['text']}")
            reply = participant.answer(payload, graph.ground_truth())
        elif kind == "status" and payload["node_index"] and payload["message"].endswith(" placed"):
            reply = participant.after_placement(payload["node_index"], graph.ground_truth())
        else:
            return
        if reply:
            _phase(log, session_id, f"  participant: {reply!r}")
            graph.say(reply)

    return listener


@dataclass
class Demonstrated:
    scene_graph: dict | None = None  # as recorded so far
    repeats: int = 0  # sentences said again because their node was not recorded


def demonstrate(graph: StudyGraph, plan: SessionPlan, timeouts: RunnerTimeouts,
                log: Callable[[str], None] = print, progress: Demonstrated | None = None) -> Demonstrated:
    """The session's demonstration through the graph, object by object. Raises GraphError when a
    node is not recorded; `progress` then holds what was recorded before."""
    session = plan.session
    progress = progress if progress is not None else Demonstrated()
    graph.start_demonstration()
    for index, (pose, step) in enumerate(zip(plan.demonstration, session.demonstration), start=1):
        graph.spawn([pose])
        time.sleep(timeouts.settle_s)
        for attempt in range(timeouts.demonstration_repeats + 1):
            graph.say(step.say)
            try:
                progress.scene_graph = graph.wait_scene_graph_nodes(index, timeouts.scene_node_s)
                break
            except GraphError as failure:
                if attempt == timeouts.demonstration_repeats:
                    raise
                progress.repeats += 1
                _phase(log, session.id, f"  node {index}: {failure}; saying it again")
                time.sleep(timeouts.settle_s)
        node = _scene_node(progress.scene_graph, index)
        _phase(log, session.id, f"  node {index}: placed {step.object_type}, said {step.say!r} -> "
               f"recorded {node.get('object_type', '?')} {node.get('relation', '')} of "
               f"{node.get('reference', '?')}")
    graph.finish_demonstration()
    return progress


def run_session(graph: StudyGraph, plan: SessionPlan, model: str, timeouts: RunnerTimeouts,
                log: Callable[[str], None] = print, workcell: Workcell = DEFAULT_WORKCELL,
                participant: ScriptedParticipant | None = None) -> SessionRun:
    """Run one checked session through the graph and score it; never raises for graph failures.

    With a participant (the dialogue on), it answers the robot's questions and corrects it."""
    session = plan.session
    if participant is not None:
        graph.listen(_participant_listener(graph, participant, session.id, log))
    started = time.monotonic()
    phases: dict[str, float] = {}
    error = ""
    demonstrated = Demonstrated()
    goal = None
    teach_message = ""
    build = None
    reached_request = False
    mark = time.monotonic()

    def lap(name: str) -> None:
        nonlocal mark
        now = time.monotonic()
        phases[name] = round(now - mark, 3)
        mark = now

    try:
        graph.reset(session.seed)
        lap("reset")
        _phase(log, session.id, f"demonstration: {session.node_count} nodes")
        demonstrate(graph, plan, timeouts, log, demonstrated)
        lap("demonstration")

        graph.remove_all()
        graph.spawn([plan.teach])
        time.sleep(timeouts.settle_s)
        try:
            teach_message = graph.teach(session.teach.object_type, session.teach.say, "pick_camera")
            _phase(log, session.id, f"teaching {session.teach.object_type}: {teach_message}")
        except GraphError as failure:
            # The model then meets the request without the novel concept; that is scored, not hidden.
            error = f"teaching failed: {failure}"
            _phase(log, session.id, error)
        lap("teaching")

        graph.remove_all()
        graph.spawn(plan.inventory)
        time.sleep(timeouts.settle_s)
        reached_request = True
        if participant is not None:
            participant.watch(graph.ground_truth())
        _phase(log, session.id, f"request: {session.request_say!r} ({len(plan.inventory)} objects in the pick area)")
        build = graph.request_build(session.request_say, timeouts.build_s)
        goal = graph.goal_graph()
        for line in describe_build(goal, build):
            _phase(log, session.id, "  " + line)
        if build.state == "timeout":
            error = _join(error, f"build timed out after {timeouts.build_s:.0f} s ({build.message})")
            try:
                graph.cancel_build()
            except GraphError as failure:
                error = _join(error, f"cancel failed: {failure}")
        elif build.state != "succeeded":
            error = _join(error, f"build {build.state}: {build.message}")
        _phase(log, session.id, f"build {build.state}: {build.message}")
        lap("build")
    except GraphError as failure:
        error = _join(error, str(failure))
        _phase(log, session.id, f"error: {failure}")
    finally:
        if participant is not None:
            graph.listen(None)

    placed: list[PlacedObject] = []
    photo = None
    if reached_request:  # before the request the task area holds the demonstration, not a build
        try:
            placed = graph.ground_truth()
        except GraphError as failure:
            error = _join(error, f"ground truth unavailable: {failure}")
        if hasattr(graph, "camera_image"):
            photo = graph.camera_image("task_camera")
    # Only inventory objects can have been built with; anything else is not the robot's doing.
    inventory_names = {item.name for item in plan.inventory}
    score = score_build(session, [item for item in placed if item.name in inventory_names], workcell)
    record = record_from_score(score, error=error, wall_s=round(time.monotonic() - started, 2))
    _phase(log, session.id, f"{model}: {'SUCCESS' if record.success else 'failure'}, node accuracy "
           f"{record.node_accuracy * 100:.1f}%, built {record.built} ({record.wall_s:.0f} s)")
    run = SessionRun(record, placed, demonstrated.scene_graph, goal, teach_message, build, phases,
                     demonstrated.repeats)
    run.photo = photo
    if participant is not None:
        run.dialogue = [{"event": t.event, "node_index": t.node_index, "said": t.said} for t in participant.turns]
        run.questions = participant.questions
    return run


def describe_build(goal: dict | None, build: BuildOutcome) -> list[str]:
    """What the robot understood from the request and what it chose, for a person to read."""
    lines = []
    for node in (goal or {}).get("nodes", []):
        if node.get("index", 0) == 0:
            continue
        change = "CHANGED" if node.get("changed") else "kept"
        lines.append(f"goal node {node['index']}: {change}, needs {' and '.join(node.get('concepts') or ['?'])}")
    chosen: dict[int, str] = {}
    for status in build.statuses:
        if status.get("chosen_object") and status.get("node_index"):
            chosen[int(status["node_index"])] = status["chosen_object"]
    for index in sorted(chosen):
        lines.append(f"node {index}: chose {chosen[index]}")
    return lines


def _join(first: str, second: str) -> str:
    return f"{first}; {second}" if first else second


def _scene_node(scene_graph: dict | None, index: int) -> dict:
    for node in (scene_graph or {}).get("nodes", []):
        if node.get("index") == index:
            return node
    return {}


# ------------------------------------------------------------------------------------- processes

@dataclass
class NodeSpec:
    package: str
    executable: str
    parameters: dict[str, str] = field(default_factory=dict)

    def argv(self, ros2: str = "ros2") -> list[str]:
        argv = [ros2, "run", self.package, self.executable]
        if self.parameters:
            argv.append("--ros-args")
            for key, value in self.parameters.items():
                argv += ["-p", f"{key}:={value}"]
        return argv


class GraphProcesses:
    """Nodes started with `ros2 run`, each in its own process group, logs under a folder."""

    def __init__(self, log_dir: Path, env: dict[str, str] | None = None, ros2: str = "ros2") -> None:
        self.log_dir = Path(log_dir)
        self.log_dir.mkdir(parents=True, exist_ok=True)
        self.env = {**os.environ, **(env or {}), "PYTHONUNBUFFERED": "1"}
        self.ros2 = ros2
        self._running: dict[str, subprocess.Popen] = {}
        self._starts = 0

    def start(self, spec: NodeSpec) -> None:
        self.stop(spec.executable)
        self._starts += 1
        log = open(self.log_dir / f"{self._starts:03d}_{spec.executable}.log", "w")
        self._running[spec.executable] = subprocess.Popen(
            spec.argv(self.ros2), stdout=log, stderr=subprocess.STDOUT, env=self.env,
            start_new_session=True)
        log.close()  # the child holds its own descriptor

    def dead(self) -> list[str]:
        return [name for name, process in self._running.items() if process.poll() is not None]

    def alive(self, executable: str) -> bool:
        process = self._running.get(executable)
        return process is not None and process.poll() is None

    def kill(self, executable: str) -> None:
        """SIGKILL, as a crash would end the node (fault injection)."""
        process = self._running.get(executable)
        if process is not None and process.poll() is None:
            os.killpg(process.pid, signal.SIGKILL)
            process.wait(timeout=5.0)

    def stop(self, executable: str, timeout_s: float = 10.0) -> None:
        process = self._running.pop(executable, None)
        if process is None or process.poll() is not None:
            return
        for sig, wait in ((signal.SIGINT, timeout_s), (signal.SIGKILL, 5.0)):
            try:
                os.killpg(process.pid, sig)
            except ProcessLookupError:
                return
            try:
                process.wait(timeout=wait)
                return
            except subprocess.TimeoutExpired:
                continue

    def stop_all(self) -> None:
        for name in reversed(list(self._running)):
            self.stop(name)


def _link_or_copy(source: str, target: str) -> str:
    """Hard-link large read-only files (model weights), copy what a concept server rewrites."""
    name = os.path.basename(source)
    if name != "memory.json" and not name.startswith("boxes-"):
        try:
            os.link(source, target)
            return target
        except OSError:
            pass
    return shutil.copy2(source, target)


def fresh_memory_copy(memory_path: Path, into: Path) -> Path:
    """A private copy of a trained memory that a session may change (teaching persists).

    A memory directory (hiviscont.concepts.memory) is copied with its weights hard-linked (the
    server replaces files atomically, so the original stays intact); a single memory file is
    copied with its same-stem siblings.
    """
    memory_path = Path(memory_path)
    if not memory_path.exists():
        raise FileNotFoundError(f"no trained memory at {memory_path}: run `hiviscont train --domain house "
                                f"--split study --models ...` first")
    into = Path(into)
    if memory_path.is_dir():
        target = into / memory_path.name
        if target.exists():
            shutil.rmtree(target)
        into.mkdir(parents=True, exist_ok=True)
        shutil.copytree(memory_path, target, copy_function=_link_or_copy)
        return target
    into.mkdir(parents=True, exist_ok=True)
    for sibling in memory_path.parent.glob(memory_path.stem + "*"):
        if sibling.is_file():
            shutil.copy2(sibling, into / sibling.name)
    return into / memory_path.name


def study_memory_path(model: str, domain: str = "house") -> Path:
    """Where `hiviscont train --split study` leaves a model's memory directory (the server's memory_path)."""
    from hiviscont.paths import data_dir

    return data_dir() / "memories" / f"study-{domain}-{model}"


# ---------------------------------------------------------------------------------------- study

@dataclass
class StudyConfig:
    models: list[str]
    out_dir: Path
    timeouts: RunnerTimeouts = field(default_factory=RunnerTimeouts)
    real_time_factor: float = 0.0
    memory_paths: dict[str, Path] = field(default_factory=dict)
    # Extra ROS parameters per executable, e.g. {"perception": {"max_stamp_skew_s": "2.0"}}.
    node_parameters: dict[str, dict[str, str]] = field(default_factory=dict)
    # The repair dialogue: the task node asks and takes corrections, a scripted participant answers
    # (the session's own, else one with the default phrasings).
    dialogue: bool = False
    # Record every session's topics to DIR/<model>/<session>.mcap (a ROS 2 bag), None: not recorded.
    record_dir: Path | None = None
    # The inventory's layout (session.INVENTORY_LAYOUTS): "spaced" as FORMAT.md, "close" touching in rows.
    inventory: str = "spaced"


def check_entries(entries: list[LoadedSession], workcell: Workcell = DEFAULT_WORKCELL, inventory: str = "spaced"):
    """(runnable plans, invalid reports) of the loaded sessions; duplicate ids are invalid."""
    duplicates = set(duplicate_ids(entries))
    plans, invalid = [], []
    for entry in entries:
        check = check_entry(entry, workcell, inventory)
        problems = list(check.problems)
        if entry.session_id in duplicates:
            problems.append(f"duplicate session id {entry.session_id!r}")
        if problems:
            invalid.append({"id": entry.session_id, "source": entry.source, "problems": problems})
        else:
            plans.append(plan_session(entry.session, workcell, inventory))
    return plans, invalid


def write_study_results(out_dir: Path, runs_by_model: dict[str, list[SessionRun]], invalid: list[dict],
                        extra: dict | None = None) -> dict:
    """DIR/study.json, DIR/study_table.md; returns the JSON payload."""
    records = {model: [run.record for run in runs] for model, runs in runs_by_model.items()}
    summaries = {model: summarise_model(items) for model, items in records.items()}
    tests = compare_models(records)
    table = markdown_table(summaries, tests)
    def dialogue_summary(runs: list[SessionRun]) -> dict:
        talked = [run for run in runs if run.dialogue is not None]
        if not talked:
            return {}
        return {"questions_per_session": round(sum(r.questions for r in talked) / len(talked), 3),
                "participant_turns_per_session": round(sum(len(r.dialogue) for r in talked) / len(talked), 3),
                "corrections_per_session": round(sum(sum(t["event"] == "correction" for t in r.dialogue)
                                                     for r in talked) / len(talked), 3)}

    payload = {
        "models": {model: {**summaries[model], **dialogue_summary(runs_by_model[model]),
                           "sessions": [_session_json(run) for run in runs_by_model[model]]}
                   for model in runs_by_model},
        "wilcoxon": tests,
        "invalid_sessions": invalid,
        "table_markdown": table,
        **(extra or {}),
    }
    out_dir.mkdir(parents=True, exist_ok=True)
    _write_atomic(out_dir / "study_table.md", table)
    _write_atomic(out_dir / "study.json", json.dumps(payload, indent=2) + "\n")
    return payload


def _session_json(run: SessionRun) -> dict:
    record = run.record
    return {"id": record.session_id, "success": record.success, "node_accuracy": record.node_accuracy,
            "expected": record.expected, "built": record.built, "error": record.error,
            "wall_s": record.wall_s, "phases_s": run.phases_s,
            "demonstration_repeats": run.demonstration_repeats, "figure": record.figure,
            "teach_message": run.teach_message,
            "questions": run.questions, "dialogue": run.dialogue, "recording": run.recording,
            "build_state": run.build.state if run.build else None,
            "build_message": run.build.message if run.build else None,
            "scene_graph": run.scene_graph, "goal_graph": run.goal_graph,
            "build_statuses": run.build.statuses if run.build else [],
            "score": record.score,
            "ground_truth": [{"name": p.name, "object_type": p.object_type, "x": round(p.x, 4),
                              "y": round(p.y, 4), "z": round(p.z, 4), "yaw": round(p.yaw, 4)}
                             for p in run.placed]}


def _write_atomic(path: Path, text: str) -> None:
    handle, temporary = tempfile.mkstemp(dir=path.parent, prefix=path.name, suffix=".tmp")
    with os.fdopen(handle, "w") as stream:
        stream.write(text)
    os.replace(temporary, path)


def picture(run: SessionRun, plan: SessionPlan, model: str, out_dir: Path,
            workcell: Workcell = DEFAULT_WORKCELL) -> Path:
    session = plan.session
    from hiviscont.study.scoring import SessionScore, NodeScore

    score = None
    if run.record.score is not None:
        data = run.record.score
        score = SessionScore(data["session_id"], data["success"], data["node_accuracy"],
                             [NodeScore(**{**node, "nominal_xy": tuple(node["nominal_xy"])})
                              for node in data["nodes"]],
                             [tuple(item) for item in data["overlaps"]], data["unmatched_placed"])
    path = out_dir / "figures" / f"{session.id}_{model}.png"
    draw_session(session, plan.nodes, to_task_objects(session, run.placed, workcell), score, model, path,
                 error=run.record.error, photo=run.photo)
    run.record.figure = str(path.relative_to(out_dir))
    return path


def run_study_with(graph_for_model: Callable[[str, SessionPlan], StudyGraph], plans: list[SessionPlan],
                   invalid: list[dict], config: StudyConfig, log: Callable[[str], None] = print,
                   workcell: Workcell = DEFAULT_WORKCELL,
                   around_session: Callable[[str, SessionPlan], AbstractContextManager] | None = None) -> dict:
    """Every plan for every model; `graph_for_model(model, plan)` prepares the graph for a session.

    `around_session(model, plan)`, when given, is a context entered before the graph is prepared and
    left when the session has run (the recorder runs in it); what it yields, if a path, is the
    session's recording. Results are written after every session, so an interrupted study keeps
    what it measured.
    """
    runs: dict[str, list[SessionRun]] = {model: [] for model in config.models}
    started = time.monotonic()
    # Session by session, every model in turn: an interrupted study still has paired results.
    for plan in plans:
        for model in config.models:
            log(f"=== {model} / {plan.session.id} ===")
            preparing = time.monotonic()
            try:
                with around_session(model, plan) if around_session else nullcontext() as recording:
                    graph = graph_for_model(model, plan)
                    ready_s = time.monotonic() - preparing
                    participant = (ScriptedParticipant(plan.session, plan.session.participant, workcell)
                                   if config.dialogue else None)
                    run = run_session(graph, plan, model, config.timeouts, log, workcell, participant)
                if recording:
                    run.recording = str(recording)
                    log(f"[{plan.session.id}] recorded to {recording}")
            except (GraphError, OSError) as failure:
                log(f"[{plan.session.id}] could not prepare the graph: {failure}")
                score = score_build(plan.session, [], workcell)
                ready_s = time.monotonic() - preparing
                run = SessionRun(record_from_score(score, error=f"graph not ready: {failure}"))
            # The session's wall time includes bringing its concept server up.
            run.phases_s = {"graph_ready": round(ready_s, 3), **run.phases_s}
            run.record.wall_s = round(run.record.wall_s + ready_s, 2)
            picture(run, plan, model, config.out_dir, workcell)
            runs[model].append(run)
            write_study_results(config.out_dir, runs, invalid,
                                {"wall_s": round(time.monotonic() - started, 1), "complete": False})
    conditions = {"sensors": config.node_parameters.get("sim_robot", {}).get("sensors", "clean"),
                  "dialogue": "on" if config.dialogue else "off", "inventory": config.inventory}
    return write_study_results(config.out_dir, runs, invalid,
                               {"wall_s": round(time.monotonic() - started, 1), "complete": True, **conditions})


# Perception refuses a colour image and a depth image whose stamps differ by more than
# max_stamp_skew_s (0.5 s by default). On this loaded 2-core machine the two topics arrive up to
# ~4 s apart (measured in the public study runs). The study only segments still scenes (objects at
# rest after a spawn or a placement), so it allows 5 s; --param perception:max_stamp_skew_s=... overrides.
LIVE_NODES = (NodeSpec("hiviscont_perception", "perception", {"max_stamp_skew_s": "5.0"}),
              NodeSpec("hiviscont_tasks", "task_node"))


RECORDER = NodeSpec("hiviscont_tasks", "bag_record")
RECORDER_READY_S = 30.0
# The recorder writes every camera frame and can lag behind the graph on a loaded machine: the
# session's last messages may still be on their way to it when the session ends.
RECORDER_DRAIN_S = 2.0


def session_recorder(processes: GraphProcesses, record_dir: Path,
                     wait_until_recording: Callable[[float], None]) -> Callable[[str, SessionPlan], AbstractContextManager]:
    """`around_session` for run_study_with: the recorder node (its own process) writes the session's
    topics to record_dir/<model>/<session>.mcap from before the graph is prepared until the session
    has run. `wait_until_recording(timeout_s)` returns once the recorder subscribes (GraphError if not)."""

    @contextmanager
    def recording(model: str, plan: SessionPlan):
        path = (Path(record_dir) / model / f"{plan.session.id}.mcap").resolve()
        path.parent.mkdir(parents=True, exist_ok=True)
        path.unlink(missing_ok=True)  # a rerun of the session replaces its recording
        processes.start(NodeSpec(RECORDER.package, RECORDER.executable, {"output": str(path)}))
        try:
            wait_until_recording(RECORDER_READY_S)
            yield path
        finally:
            time.sleep(RECORDER_DRAIN_S)
            processes.stop(RECORDER.executable)  # SIGINT: the recorder finishes the file

    return recording


# The scripted participant answers at once; a question it leaves unanswered (turns used up)
# should not hold the build for the node's default minute.
DIALOGUE_ANSWER_TIMEOUT_S = 15.0


def run_study_live(entries: list[LoadedSession], config: StudyConfig, log: Callable[[str], None] = print,
                   workcell: Workcell = DEFAULT_WORKCELL) -> dict:
    """The study through the real graph: nodes via `ros2 run`, the runner as an rclpy client.

    sim_robot, perception and task_node run for the whole study; the concept server is restarted
    for every session and model on a fresh copy of that model's trained study memory, so what one
    session teaches never leaks into the next.
    """
    plans, invalid = check_entries(entries, workcell, config.inventory)
    for report in invalid:
        log(f"invalid session {report['id']}: {'; '.join(report['problems'])}")
    memories = {model: Path(config.memory_paths.get(model) or study_memory_path(model))
                for model in config.models}
    missing = [f"{model}: {path}" for model, path in memories.items() if not path.exists()]
    if missing:
        raise FileNotFoundError("no trained study memory for " + ", ".join(missing)
                                + " (run `hiviscont train --domain house --split study`)")
    processes = GraphProcesses(config.out_dir / "logs")

    dialogue = {"task_node": {"dialogue": "true" if config.dialogue else "false",
                              "answer_timeout_s": repr(DIALOGUE_ANSWER_TIMEOUT_S)}}

    def with_parameters(spec: NodeSpec) -> NodeSpec:
        return NodeSpec(spec.package, spec.executable,
                        {**spec.parameters, **dialogue.get(spec.executable, {}),
                         **config.node_parameters.get(spec.executable, {})})

    processes.start(with_parameters(NodeSpec("hiviscont_robot", "sim_robot",
                                             {"real_time_factor": repr(float(config.real_time_factor))})))
    for spec in LIVE_NODES:
        processes.start(with_parameters(spec))
    from hiviscont_tasks.study_client import RosStudyGraph  # ROS glue lives in the ROS package

    driver = RosStudyGraph()

    def graph_for(model: str, plan: SessionPlan) -> StudyGraph:
        copy = fresh_memory_copy(memories[model], config.out_dir / "memories" / model / plan.session.id)
        processes.start(with_parameters(NodeSpec("hiviscont_concepts", "concept_server",
                                                 {"model": model, "memory_path": str(copy.resolve())})))
        started = time.monotonic()
        try:
            ready = driver.wait_until_ready(config.timeouts.ready_s, model=model)
        except GraphError as failure:
            raise GraphError(f"{failure}; stopped nodes: {processes.dead() or 'none'} "
                             f"(logs in {processes.log_dir})") from failure
        dead = processes.dead()
        if dead:
            raise GraphError(f"nodes exited: {', '.join(dead)} (logs in {processes.log_dir})")
        log(f"[{plan.session.id}] graph ready in {time.monotonic() - started:.1f} s ({ready})")
        return driver

    around = (session_recorder(processes, config.record_dir, driver.wait_for_recorder)
              if config.record_dir is not None else None)
    try:
        return run_study_with(graph_for, plans, invalid, config, log, workcell, around)
    finally:
        driver.close()
        processes.stop_all()
