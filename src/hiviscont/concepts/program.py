"""Neuro-symbolic programs: the shared representation of statements, descriptions and questions.

A program is a list of steps evaluated in order; a step names an operation, its literal
arguments (concept names or an attribute type) and the indices of earlier steps it consumes.
Question generation (hiviscont.domains), the language parser and the executor
(hiviscont.concepts.executor) all speak this form; it serialises to plain JSON.

Operations
- scene()                      -> every object in the image (a soft set: one weight per object)
- filter(concept)[set]         -> objects of the set that are the concept
- intersect()[set, set], union()[set, set]
- unique()[set]                -> the single object of the set
- exist()[set] -> bool, count()[set] -> int
- query(attribute)[object]     -> the concept of type `attribute` (e.g. color) the object is
"""

from __future__ import annotations

from dataclasses import dataclass, field

OPERATIONS = ("scene", "filter", "intersect", "union", "unique", "exist", "count", "query")


@dataclass(frozen=True)
class Step:
    op: str
    args: tuple[str, ...] = ()
    inputs: tuple[int, ...] = ()

    def __post_init__(self) -> None:
        if self.op not in OPERATIONS:
            raise ValueError(f"unknown program operation {self.op!r}; expected one of {OPERATIONS}")


@dataclass(frozen=True)
class Program:
    steps: tuple[Step, ...] = field(default_factory=tuple)

    def to_json(self) -> list[dict]:
        return [{"op": s.op, "args": list(s.args), "inputs": list(s.inputs)} for s in self.steps]

    @staticmethod
    def from_json(data: list[dict]) -> "Program":
        steps = []
        for index, item in enumerate(data):
            step = Step(str(item["op"]), tuple(map(str, item.get("args", ()))),
                        tuple(int(i) for i in item.get("inputs", ())))
            if any(i < 0 or i >= index for i in step.inputs):
                raise ValueError(f"step {index} ({step.op}) consumes a step that is not before it")
            steps.append(step)
        return Program(tuple(steps))

    def __str__(self) -> str:
        parts = []
        for i, s in enumerate(self.steps):
            inner = ", ".join([*s.args, *(f"#{j}" for j in s.inputs)])
            parts.append(f"#{i} {s.op}({inner})")
        return "; ".join(parts)


def exist_program(*concepts: str) -> Program:
    """'Is there a <c1> <c2> ...?': scene, filter by each concept, exist."""
    steps = [Step("scene")]
    for concept in concepts:
        steps.append(Step("filter", (concept,), (len(steps) - 1,)))
    steps.append(Step("exist", (), (len(steps) - 1,)))
    return Program(tuple(steps))


def count_program(*concepts: str) -> Program:
    steps = [Step("scene")]
    for concept in concepts:
        steps.append(Step("filter", (concept,), (len(steps) - 1,)))
    steps.append(Step("count", (), (len(steps) - 1,)))
    return Program(tuple(steps))
