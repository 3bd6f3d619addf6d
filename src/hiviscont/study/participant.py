"""The scripted study participant of dialogue sessions (sim_assets/study_repairs/FORMAT.md).

It answers the robot's questions and corrects wrong placements as the person who wants the
session's `expected` structure would: it looks at the table (the simulator's ground truth, which
is the harness's view, never the robot's) and names the object it wants by what sets it apart, its
colour, else its colour and shape, else also where it lies. It says at most `max_turns`
sentences beyond the request, in the session's phrasings.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

from hiviscont.language.vocabulary import words
from hiviscont.study.geometry import house_leaf_parts
from hiviscont.study.scoring import PlacedObject
from hiviscont.study.session import DEFAULT_PHRASINGS, ParticipantSpec, Session
from hiviscont.workcell import DEFAULT_WORKCELL, Workcell

@dataclass
class Turn:
    event: str  # question kind or "correction"
    node_index: int
    said: str


class ScriptedParticipant:
    def __init__(self, session: Session, spec: ParticipantSpec | None = None,
                 workcell: Workcell = DEFAULT_WORKCELL) -> None:
        self.session = session
        self.spec = spec or ParticipantSpec()
        self.workcell = workcell
        self.turns: list[Turn] = []
        self.question_ids: set[int] = set()
        self._in_structure: set[str] = set()

    @property
    def questions(self) -> int:
        return len(self.question_ids)

    def _say(self, key: str, **values: str) -> str:
        return self.spec.say.get(key, DEFAULT_PHRASINGS[key]).format(**values)

    def _speak(self, event: str, node_index: int, text: str | None) -> str | None:
        if text is None or len(self.turns) >= self.spec.max_turns:
            return None
        self.turns.append(Turn(event, node_index, text))
        return text

    def _wanted(self, node_index: int) -> str | None:
        if 1 <= node_index <= len(self.session.expected):
            return self.session.expected[node_index - 1]
        return None

    def _in_pick_area(self, truth: Sequence[PlacedObject]) -> list[PlacedObject]:
        return [p for p in truth if self.workcell.pick_area.contains(p.x, p.y, margin=-0.03)]

    # --- questions -----------------------------------------------------------------------------
    def answer(self, question: Mapping, truth: Sequence[PlacedObject]) -> str | None:
        """What the participant says to a question (a dict of the Question message's fields)."""
        self.question_ids.add(int(question["id"]))
        node_index, kind = int(question.get("node_index", 0)), question.get("kind", "")
        if kind == "change":
            wanted = self._wanted(node_index)
            shown = self.session.demonstration[node_index - 1].object_type if wanted else None
            return self._speak(kind, node_index, self._say("yes" if wanted and wanted != shown else "no"))
        if kind == "teach":
            description = self.spec.describe.get(node_index)
            return self._speak(kind, node_index, description or self._say("skip"))
        if kind != "which":
            return None
        return self._speak(kind, node_index, self._which(node_index, truth, int(question.get("attempt", 1))))

    def _which(self, node_index: int, truth: Sequence[PlacedObject], attempt: int) -> str:
        wanted = self._wanted(node_index)
        pool = self._in_pick_area(truth)
        targets = [p for p in pool if p.object_type == wanted]
        if not targets:
            return self._say("skip")
        if all(p.object_type == wanted for p in pool):
            return self._say("any")
        colour = house_leaf_parts(wanted)[0] if self.session.domain == "house" else None
        same_colour = [p for p in pool if colour and house_leaf_parts(p.object_type)[0] == colour]
        if attempt == 1:
            if colour and all(p.object_type == wanted for p in same_colour):
                return self._say("colour", colour=colour)
            return self._say("object", object=words(wanted))
        # asked again: also say where one of the wanted objects lies among those like it
        for target in targets:
            place = self._unique_place(target, same_colour or pool)
            if place:
                return self._say("place", object=words(wanted), place=place)
        return self._say("object", object=words(wanted))

    def _unique_place(self, target: PlacedObject, others: Sequence[PlacedObject]) -> str | None:
        task = {p.name: self.workcell.base_to_task(p.x, p.y) for p in others}
        if len(task) < 2:
            return None
        x, y = task[target.name]
        xs = sorted(v[0] for v in task.values())
        ys = sorted(v[1] for v in task.values())
        if x == xs[0] and xs[1] - x > 0.01:
            return "on the left"
        if x == xs[-1] and x - xs[-2] > 0.01:
            return "on the right"
        if y == ys[-1] and y - ys[-2] > 0.01:
            return "at the top"
        if y == ys[0] and ys[1] - y > 0.01:
            return "at the bottom"
        return None

    # --- corrections ---------------------------------------------------------------------------
    def watch(self, truth: Sequence[PlacedObject]) -> None:
        """Remember what already stands in the task area (before the build)."""
        self._in_structure = {p.name for p in truth if self.workcell.task_area.contains(p.x, p.y)}

    def after_placement(self, node_index: int, truth: Sequence[PlacedObject]) -> str | None:
        """A correction when the object just put into the structure is not the one wanted."""
        now = {p.name: p for p in truth if self.workcell.task_area.contains(p.x, p.y)}
        new = [now[name] for name in now if name not in self._in_structure]
        self._in_structure = set(now)
        wanted = self._wanted(node_index)
        if len(new) != 1 or wanted is None or new[0].object_type == wanted:
            return None
        if not any(p.object_type == wanted for p in self._in_pick_area(truth)):
            return None  # nothing better is left: a person would let it be
        return self._speak("correction", node_index, self._say("reject"))
