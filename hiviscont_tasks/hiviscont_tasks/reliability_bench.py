"""Reliability benchmark of the running graph: seeded fuzz of every service and /utterance, bursts of
sentences during a demonstration and during a build, and kill -9 of each node mid-call.

Run through `hiviscont bench reliability --out DIR` (or `python -m hiviscont_tasks.reliability_bench
--out DIR --memory MEMORY_DIR`). Every node runs in its own process (`ros2 run`); this harness is an
rclpy client. DIR/reliability.json holds, per service, {sent, errors, answered_ok, hangs, crashes},
the bursts' largest /task/* latency, and per node {error_after_s, lost_acknowledged, restarted}.
"""

from __future__ import annotations

import argparse
import hashlib
import importlib
import json
import math
import shutil
import threading
import time
from pathlib import Path

import numpy as np

from hiviscont.study.runner import GraphProcesses, NodeSpec

SERVICES = {
    "/robot/pick_place": "hiviscont_msgs/srv/PickPlace",
    "/robot/home": "std_srvs/srv/Trigger",
    "/sim/reset": "hiviscont_msgs/srv/ResetSimulation",
    "/sim/spawn_objects": "hiviscont_msgs/srv/SpawnObjects",
    "/sim/remove_objects": "hiviscont_msgs/srv/RemoveObjects",
    "/sim/ground_truth": "hiviscont_msgs/srv/GetGroundTruth",
    "/sim/camera_pose": "hiviscont_msgs/srv/GetCameraPose",
    "/sim/truth_reads": "std_srvs/srv/Trigger",
    "/perception/segment": "hiviscont_msgs/srv/SegmentView",
    "/concepts/teach": "hiviscont_msgs/srv/TeachConcept",
    "/concepts/classify": "hiviscont_msgs/srv/ClassifyDetections",
    "/concepts/query": "hiviscont_msgs/srv/QueryConcepts",
    "/concepts/list": "hiviscont_msgs/srv/ListConcepts",
    "/concepts/forget": "hiviscont_msgs/srv/ForgetConcept",
    "/concepts/history": "hiviscont_msgs/srv/ConceptHistory",
    "/concepts/revert": "hiviscont_msgs/srv/RevertMemory",
    "/task/start_demonstration": "std_srvs/srv/Trigger",
    "/task/restart_demonstration": "std_srvs/srv/Trigger",
    "/task/finish_demonstration": "std_srvs/srv/Trigger",
    "/task/cancel_build": "std_srvs/srv/Trigger",
}
NODE_OF = {"/robot": "sim_robot", "/sim": "sim_robot", "/perception": "perception", "/concepts": "concept_server",
           "/task": "task_node"}
TASK_SERVICES = ("/task/start_demonstration", "/task/finish_demonstration", "/task/cancel_build")
HANG_S = 10.0

INT_RANGES = {"int8": (-128, 127), "uint8": (0, 255), "int16": (-2**15, 2**15 - 1), "uint16": (0, 2**16 - 1),
              "int32": (-2**31, 2**31 - 1), "uint32": (0, 2**32 - 1), "int64": (-2**63, 2**63 - 1),
              "uint64": (0, 2**64 - 1), "byte": (0, 255), "char": (0, 255), "octet": (0, 255)}


def interface(name: str):
    package, kind, type_name = name.split("/")
    return getattr(importlib.import_module(f"{package}.{kind}"), type_name)


class Garbage:
    """Seeded values of the wrong kind for every field type: empty, huge, unicode, NaN, extremes."""

    def __init__(self, seed: int):
        self.rng = np.random.default_rng(seed)

    def string(self) -> str:
        choice = int(self.rng.integers(9))
        if choice == 0:
            return ""
        if choice == 1:
            return "x" * int(self.rng.choice([257, 4096, 1_000_000]))
        if choice == 2:
            return "grün Ünïcødé 🙂 名前"
        if choice == 3:
            return "../../etc/passwd\x00;rm -rf /"
        if choice == 4:
            return "pick_camera"
        if choice == 5:
            return "green_curve_block"
        letters = "abcdefghijklmnopqrstuvwxyz _-./"
        return "".join(letters[i] for i in self.rng.integers(len(letters), size=int(self.rng.integers(1, 40))))

    def number(self, kind: str):
        if kind in INT_RANGES:
            low, high = INT_RANGES[kind]
            return int(self.rng.choice([low, high, 0, 1, min(high, 3)]))
        return float(self.rng.choice([math.nan, math.inf, -math.inf, 1e308, -1e6, 0.0,
                                      float(self.rng.normal(0, 1))]))

    def value(self, kind: str, depth: int):
        if kind.startswith("sequence<"):
            inner = kind[len("sequence<"):-1].split(",")[0]
            if inner in ("uint8", "octet", "byte", "char"):
                size = int(self.rng.choice([0, 1, 17, 1000, 300_000]))
                return bytes(self.rng.integers(0, 256, size=size, dtype=np.uint8))
            count = int(self.rng.integers(0, 4 if depth < 2 else 1))
            return [self.value(inner, depth + 1) for _ in range(count)]
        if kind.endswith("]"):
            inner, size = kind[:-1].split("[")
            return [self.value(inner, depth + 1) for _ in range(int(size))]
        if kind == "string" or kind.startswith("string<"):
            return self.string()
        if kind == "boolean":
            return bool(self.rng.integers(2))
        if "/" in kind:
            package, name = kind.split("/")[0], kind.split("/")[-1]
            return self.message(interface(f"{package}/msg/{name}"), depth + 1)
        return self.number(kind)

    def message(self, cls, depth: int = 0):
        message = cls()
        if depth > 3:
            return message
        for field, kind in cls.get_fields_and_field_types().items():
            try:
                setattr(message, field, self.value(kind, depth))
            except (AssertionError, TypeError, ValueError, OverflowError):
                pass  # the message class refuses it before it is sent: keep the default
        return message


def digest(directory: Path) -> str:
    h = hashlib.sha256()
    for path in sorted(directory.glob("*")):
        if path.is_file() and not path.name.endswith(".lock"):
            h.update(path.name.encode())
            h.update(path.read_bytes())
    return h.hexdigest()


class Harness:
    def __init__(self, out_dir: Path, memory: Path, seed: int):
        import rclpy
        from rclpy.executors import MultiThreadedExecutor

        self.out_dir, self.seed = out_dir, seed
        self.memory = out_dir / "memory"
        if self.memory.exists():
            shutil.rmtree(self.memory)
        shutil.copytree(memory, self.memory)
        self.processes = GraphProcesses(out_dir / "logs")
        self.specs = {
            # real time, so that a pick-and-place is still running when it is killed
            "sim_robot": NodeSpec("hiviscont_robot", "sim_robot", {"real_time_factor": "1.0"}),
            "perception": NodeSpec("hiviscont_perception", "perception", {"max_stamp_skew_s": "5.0"}),
            "concept_server": NodeSpec("hiviscont_concepts", "concept_server",
                                       {"memory_path": str(self.memory.resolve()), "model": "hull"}),
            "task_node": NodeSpec("hiviscont_tasks", "task_node", {}),
        }
        for spec in self.specs.values():
            self.processes.start(spec)
        rclpy.init()
        self.rclpy = rclpy
        self.node = rclpy.create_node("reliability_bench")
        self.executor = MultiThreadedExecutor(num_threads=4)
        self.executor.add_node(self.node)
        threading.Thread(target=self.executor.spin, daemon=True).start()
        self.clients = {name: self.node.create_client(interface(kind), name) for name, kind in SERVICES.items()}
        from std_msgs.msg import String

        self.String = String
        self.utterance = self.node.create_publisher(String, "/utterance", 1000)

    def wait_ready(self, names=None, timeout_s: float = 180.0) -> None:
        deadline = time.monotonic() + timeout_s
        for name in names or self.clients:
            while not self.clients[name].wait_for_service(timeout_sec=0.5):
                if time.monotonic() > deadline:
                    raise RuntimeError(f"{name} did not come up within {timeout_s:.0f} s")

    def call(self, name: str, request, timeout_s: float = HANG_S):
        """(response or None, seconds, error text)."""
        from hiviscont_tasks.service_calls import ServiceCallError, call_service

        started = time.monotonic()
        try:
            return call_service(self.clients[name], request, timeout_s, wait_for_service_s=2.0), \
                time.monotonic() - started, ""
        except ServiceCallError as error:
            return None, time.monotonic() - started, str(error)

    # -------------------------------------------------------------------- fuzz
    def fuzz(self, count: int, only: list[str] | None = None) -> dict:
        garbage = Garbage(self.seed)
        results = {}
        for name, kind in SERVICES.items():
            if only and name not in only:
                continue
            request_type = interface(kind).Request
            node = NODE_OF["/" + name.split("/")[1]]
            counts = {"sent": 0, "errors": 0, "answered_ok": 0, "hangs": 0, "crashes": 0}
            teaching = name in ("/concepts/teach", "/concepts/forget")
            if teaching:
                counts["memory_identical_after_refusals"] = True
            for _ in range(count):
                before = digest(self.memory) if teaching else None
                response, _seconds, error = self.call(name, garbage.message(request_type))
                counts["sent"] += 1
                if teaching and not (response is not None and response.success) and digest(self.memory) != before:
                    counts["memory_identical_after_refusals"] = False
                if response is None:
                    counts["hangs"] += 1 if "did not answer" in error else 0
                    if not self.processes.alive(node):
                        counts["crashes"] += 1
                        self.processes.start(self.specs[node])
                        self.wait_ready([name])
                    continue
                if getattr(response, "success", True):
                    counts["answered_ok"] += 1
                else:
                    counts["errors"] += 1
                    if not getattr(response, "message", "x"):
                        counts.setdefault("errors_without_message", 0)
                        counts["errors_without_message"] += 1
            results[name] = counts
        utterances = {"sent": 0}
        for _ in range(count):
            self.utterance.publish(self.String(data=garbage.string()))
            utterances["sent"] += 1
            time.sleep(0.002)
        utterances["task_node_alive"] = self.processes.alive("task_node")
        results["/utterance"] = utterances
        return results

    # -------------------------------------------------------------------- bursts
    def burst_latency(self, sentence: str, count: int = 200, seconds: float = 2.0) -> float:
        """Largest /task/* service latency while `count` sentences arrive within `seconds`."""
        from std_srvs.srv import Trigger

        latencies: list[float] = []
        stop = threading.Event()

        def probe():
            while not stop.is_set():
                for name in ("/task/cancel_build",):
                    _, seconds_taken, _ = self.call(name, Trigger.Request(), timeout_s=HANG_S)
                    latencies.append(seconds_taken)
                time.sleep(0.05)

        thread = threading.Thread(target=probe, daemon=True)
        thread.start()
        for k in range(count):
            self.utterance.publish(self.String(data=f"{sentence} ({k})"))
            time.sleep(seconds / count)
        time.sleep(3.0)
        stop.set()
        thread.join(timeout=HANG_S + 1)
        return max(latencies) if latencies else math.inf

    def bursts(self) -> dict:
        from std_srvs.srv import Trigger

        self.call("/task/restart_demonstration", Trigger.Request())
        during_demonstration = self.burst_latency("I put a blue tile here")
        self.call("/task/finish_demonstration", Trigger.Request())
        during_build, build_state = self._burst_during_build()
        return {"during_demonstration_max_service_latency_s": round(during_demonstration, 3),
                "during_build_max_service_latency_s": round(during_build, 3), "build_state_seen": build_state,
                "max_service_latency_s": round(max(during_demonstration, during_build), 3)}

    def _burst_during_build(self) -> tuple[float, str]:
        from hiviscont_msgs.msg import BuildStatus, ObjectState
        from hiviscont_msgs.srv import ResetSimulation, SpawnObjects
        from std_srvs.srv import Trigger

        seen: list[str] = []
        self.node.create_subscription(BuildStatus, "/task/build_status", lambda m: seen.append(m.state), 100)

        def spawn(name, object_type, x, y, yaw=0.0):
            item = ObjectState(name=name, object_type=object_type)
            item.pose.position.x, item.pose.position.y = x, y
            item.pose.orientation.w, item.pose.orientation.z = math.cos(yaw / 2), math.sin(yaw / 2)
            return self.call("/sim/spawn_objects", SpawnObjects.Request(objects=[item]))[0]

        self.call("/sim/reset", ResetSimulation.Request(seed=1))
        self.call("/task/restart_demonstration", Trigger.Request())
        from hiviscont.workcell import DEFAULT_WORKCELL as workcell

        tx, ty = workcell.task_area.centre_xy
        spawn("demo1", "blue_square_tile", tx, ty)
        time.sleep(1.0)
        self.utterance.publish(self.String(data="I put a blue square tile here for the floor."))
        time.sleep(4.0)
        self.call("/task/finish_demonstration", Trigger.Request())
        px, py = workcell.pick_area.centre_xy
        spawn("inv1", "green_square_tile", px, py)
        time.sleep(1.0)
        self.utterance.publish(self.String(data="Build it with a green floor."))
        deadline = time.monotonic() + 30.0
        while "building" not in seen and "planning" not in seen and time.monotonic() < deadline:
            time.sleep(0.05)
        latency = self.burst_latency("make it red")
        self.call("/task/cancel_build", Trigger.Request())
        state = "building" if "building" in seen else ("planning" if "planning" in seen else "never started")
        return latency, state

    # -------------------------------------------------------------------- faults
    def faults(self) -> dict:
        from hiviscont_msgs.msg import ObjectState
        from hiviscont_msgs.srv import ListConcepts, SegmentView, SpawnObjects, TeachConcept
        from std_srvs.srv import Trigger

        results = {}
        # an acknowledged teach must survive a crash of the concept server
        item = ObjectState(name="fault_block", object_type="red_square_block")
        from hiviscont.workcell import DEFAULT_WORKCELL as workcell

        px, py = workcell.pick_area.centre_xy
        self.call("/sim/remove_objects", interface("hiviscont_msgs/srv/RemoveObjects").Request(all=True))
        item.pose.position.x, item.pose.position.y, item.pose.orientation.w = px, py, 1.0
        self.call("/sim/spawn_objects", SpawnObjects.Request(objects=[item]))
        time.sleep(1.5)
        taught, _, error = self.call("/concepts/teach", TeachConcept.Request(
            name="fault_probe_block", description="It is red and it can support a roof.", camera="pick_camera"),
            timeout_s=60.0)
        acknowledged = bool(taught and taught.success)
        results["acknowledged_teach"] = {"success": acknowledged,
                                         "message": taught.message if taught is not None else error}
        calls = {
            "sim_robot": ("/robot/pick_place", self._pick_request(px, py)),
            "perception": ("/perception/segment", SegmentView.Request(camera="pick_camera")),
            "concept_server": ("/concepts/teach", TeachConcept.Request(
                name="fault_probe_two", description="It is red.", camera="pick_camera")),
            "task_node": ("/task/start_demonstration", Trigger.Request()),
        }
        for node, (service, request) in calls.items():
            outcome = {}
            stop = threading.Event()

            def caller(service=service, request=request, outcome=outcome, stop=stop):
                # calls back to back, so that one is in flight when the node dies, however fast it answers
                calls = 0
                while not stop.is_set():
                    response, _, error_text = self.call(service, request, timeout_s=60.0)
                    calls += 1
                    if response is None:
                        outcome.update(at=time.monotonic(), error=error_text, calls=calls)
                        return

            thread = threading.Thread(target=caller, daemon=True)
            thread.start()
            time.sleep(0.3 if node != "sim_robot" else 1.0)
            killed_at = time.monotonic()
            self.processes.kill(node)
            thread.join(timeout=60.0)
            stop.set()
            error_after = outcome["at"] - killed_at if "at" in outcome else math.inf
            self.processes.start(self.specs[node])
            restarted = True
            try:
                self.wait_ready([service], timeout_s=120.0)
            except RuntimeError:
                restarted = False
            entry = {"error_after_s": round(max(error_after, 0.0), 3), "calls_before_error": outcome.get("calls", 0),
                     "error": outcome.get("error", "no error within 60 s"), "restarted": restarted,
                     "lost_acknowledged": 0}
            if node == "concept_server":
                # a server just restarted may miss the first call while discovery settles: ask again
                listed = None
                for _ in range(5):
                    listed, _, _ = self.call("/concepts/list", ListConcepts.Request(), timeout_s=30.0)
                    if listed is not None and listed.success:
                        break
                    time.sleep(2.0)
                entry["listed_after_restart"] = bool(listed is not None and listed.success)
                names = [c.name for c in listed.concepts] if entry["listed_after_restart"] else []
                entry["lost_acknowledged"] = int(acknowledged and "fault_probe_block" not in names)
            results[node] = entry
        return results

    @staticmethod
    def _pick_request(x: float, y: float):
        from hiviscont_msgs.msg import Footprint
        from hiviscont_msgs.srv import PickPlace

        request = PickPlace.Request(pick_footprint=Footprint(length=0.03, width=0.03, height=0.03), max_attempts=1)
        request.pick_pose.position.x, request.pick_pose.position.y, request.pick_pose.position.z = x, y, 0.015
        request.place_position.x, request.place_position.y, request.place_position.z = 0.45, 0.2, 0.015
        return request

    def close(self) -> None:
        self.executor.shutdown()
        self.node.destroy_node()
        self.rclpy.try_shutdown()
        self.processes.stop_all()


def run(out_dir: Path, memory: Path, count: int, seed: int, only: list[str] | None = None) -> dict:
    out_dir.mkdir(parents=True, exist_ok=True)
    started = time.monotonic()
    harness = Harness(out_dir, memory, seed)
    try:
        harness.wait_ready()
        services = harness.fuzz(count, only)
        bursts = harness.bursts()
        faults = harness.faults()
    finally:
        harness.close()
    totals = {key: sum(v.get(key, 0) for v in services.values()) for key in ("sent", "errors", "hangs", "crashes")}
    return {"services": services, "totals": totals, "burst": bursts, "faults": faults,
            "config": {"requests_per_service": count, "seed": seed, "hang_s": HANG_S},
            "wall_s": round(time.monotonic() - started, 1)}


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, required=True)
    parser.add_argument("--memory", type=Path, required=True, help="a concept memory directory to copy")
    parser.add_argument("--count", type=int, default=1000, help="malformed requests per service")
    parser.add_argument("--seed", type=int, default=7)
    parser.add_argument("--only", nargs="*", help="fuzz only these services (bursts and faults still run)")
    args = parser.parse_args()
    payload = run(args.out, args.memory, args.count, args.seed, args.only)
    (args.out / "reliability.json").write_text(json.dumps(payload, indent=2) + "\n")
    print(json.dumps(payload["totals"]), json.dumps(payload["burst"]))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
