"""Asking the person a question on /task/question and waiting for the answer on /utterance.

One question is open at a time. While it is open, the task node hands every sentence it hears to
``QuestionAsker.offer`` instead of treating it as a request; ``ask`` reads it with
hiviscont.tasks.dialogue.parse_answer and lets the caller's interpreter accept it or re-phrase.
"""

from __future__ import annotations

import queue
import threading
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass

from hiviscont_msgs.msg import Detection, Question
from rclpy.duration import Duration

from hiviscont.language.vocabulary import DomainFacts
from hiviscont.tasks.dialogue import Answer, parse_answer


@dataclass(frozen=True)
class Accept:
    value: object


@dataclass(frozen=True)
class Rephrase:
    text: str


NO_ANSWER = object()  # the deadline passed (or the build was cancelled) without an accepted answer


def light_copy(detection: Detection) -> Detection:
    """The detection without its images: a question names objects, it does not ship their pixels."""
    return Detection(id=detection.id, camera=detection.camera, box=detection.box, centroid=detection.centroid,
                     footprint=detection.footprint, confidence=detection.confidence)


class QuestionAsker:
    def __init__(self, node, publisher, facts: DomainFacts, on_status: Callable[[str, str, int], None]) -> None:
        self._node = node
        self._publisher = publisher
        self._facts = facts
        self._on_status = on_status  # (state, message, node_index)
        self._lock = threading.Lock()
        self._answers: queue.Queue | None = None
        self._next_id = 1
        self.asked = 0  # questions asked since start (re-phrasings not counted)

    @property
    def open(self) -> bool:
        with self._lock:
            return self._answers is not None

    def offer(self, text: str) -> bool:
        """Give a sentence to the open question; False when none is open."""
        with self._lock:
            if self._answers is None:
                return False
            try:
                self._answers.put_nowait(text)
            except queue.Full:
                pass  # an earlier sentence is still being read; this one would answer nothing new
            return True

    def ask(self, kind: str, text: str, interpret: Callable[[Answer], Accept | Rephrase], *, node_index: int = 0,
            candidates: Sequence[Detection] = (), choices: Sequence[str] = (), answers: Sequence[str] = (),
            timeout_s: float = 60.0, max_rephrasings: int = 2,
            cancelled: Callable[[], bool] = lambda: False) -> object:
        """The accepted answer's value, or NO_ANSWER once the deadline passes (or `cancelled`)."""
        with self._lock:
            question_id, self._next_id = self._next_id, self._next_id + 1
            self._answers = queue.Queue(maxsize=4)
            self.asked += 1
        deadline = time.monotonic() + timeout_s
        try:
            for attempt in range(1, max_rephrasings + 2):
                self._publish(question_id, attempt, kind, text, node_index, candidates, choices, answers,
                              deadline - time.monotonic())
                self._on_status("asking", text, node_index)
                sentence = self._wait(deadline, cancelled)
                if sentence is None:
                    return NO_ANSWER
                outcome = interpret(parse_answer(sentence, self._facts))
                if isinstance(outcome, Accept):
                    return outcome.value
                text = outcome.text
            return NO_ANSWER
        finally:
            with self._lock:
                self._answers = None

    def _wait(self, deadline: float, cancelled: Callable[[], bool]) -> str | None:
        while not cancelled():
            left = deadline - time.monotonic()
            if left <= 0:
                return None
            try:
                return self._answers.get(timeout=min(left, 0.2))
            except queue.Empty:
                continue
        return None

    def _publish(self, question_id: int, attempt: int, kind: str, text: str, node_index: int,
                 candidates: Sequence[Detection], choices: Sequence[str], answers: Sequence[str],
                 left_s: float) -> None:
        now = self._node.get_clock().now()
        msg = Question(id=question_id, attempt=attempt, kind=kind, text=text, node_index=int(node_index),
                       candidates=[light_copy(d) for d in candidates], choices=list(choices), answers=list(answers))
        msg.header.stamp = now.to_msg()
        msg.deadline = (now + Duration(seconds=max(0.0, left_s))).to_msg()
        self._publisher.publish(msg)
