"""The task node's modes as an explicit state machine, independent of ROS.

    idle --start_demonstration--> demonstrating --finish_demonstration--> idle
    demonstrating --restart_demonstration--> demonstrating (the one in progress is discarded)
    idle --start_build--> building --build_ended--> idle

Every transition is checked and made under one lock, so two callers can never both start a
build, and a demonstration in progress is discarded only by an explicit restart. A refused
transition says why and what to do instead.
"""

from __future__ import annotations

import threading
from dataclasses import dataclass

IDLE, DEMONSTRATING, BUILDING = "idle", "demonstrating", "building"


@dataclass(frozen=True)
class Transition:
    accepted: bool
    message: str
    previous: str
    mode: str


class TaskModes:
    def __init__(self) -> None:
        self._lock = threading.Lock()
        self._mode = IDLE
        self.demonstration_id = 0  # increments with every demonstration started or restarted

    @property
    def mode(self) -> str:
        with self._lock:
            return self._mode

    def _move(self, allowed: dict[str, str], refusals: dict[str, str]) -> Transition:
        with self._lock:
            previous = self._mode
            if previous not in allowed:
                return Transition(False, refusals[previous], previous, previous)
            self._mode = allowed[previous]
            if self._mode == DEMONSTRATING:
                self.demonstration_id += 1
            return Transition(True, "", previous, self._mode)

    def start_demonstration(self, objects_recorded: int = 0) -> Transition:
        return self._move({IDLE: DEMONSTRATING}, {
            DEMONSTRATING: f"a demonstration is in progress ({objects_recorded} object(s) recorded); finish it "
                           "(/task/finish_demonstration) or discard it with /task/restart_demonstration",
            BUILDING: "a build is running; cancel it first (/task/cancel_build)"})

    def restart_demonstration(self) -> Transition:
        return self._move({IDLE: DEMONSTRATING, DEMONSTRATING: DEMONSTRATING}, {
            BUILDING: "a build is running; cancel it first (/task/cancel_build)"})

    def finish_demonstration(self) -> Transition:
        return self._move({DEMONSTRATING: IDLE}, {
            IDLE: "no demonstration is running (call /task/start_demonstration)",
            BUILDING: "no demonstration is running: a build is (cancel it with /task/cancel_build)"})

    def start_build(self) -> Transition:
        return self._move({IDLE: BUILDING}, {
            DEMONSTRATING: "a demonstration is in progress; finish it before asking for a build",
            BUILDING: "I am still building; cancel the current build before asking again"})

    def build_ended(self) -> Transition:
        return self._move({BUILDING: IDLE}, {IDLE: "no build was running", DEMONSTRATING: "no build was running"})
