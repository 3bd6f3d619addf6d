"""Neuro-symbolic program executor over soft object sets, and a parser of generated text to Program.

A soft set is one weight in [0, 1] per object. filter multiplies by P(object is concept) (from the
box embeddings), intersect/union are min/max, unique picks the heaviest object, exist is the max
weight, count the number of objects with weight > 0.5, query(attribute) the concept of that type
(e.g. color) with the highest probability for the object.

The parser covers the generated statements and questions ("There is a green curve block.",
"Is there a sheltering block?", "How many red objects are there?", "What color is the curve
block?"); descriptions become relations through hiviscont.language.description.parse_description,
with a small internal fallback used only if that module cannot be imported.
"""

from __future__ import annotations

import re
from collections.abc import Callable, Mapping
from dataclasses import dataclass

import numpy as np

from hiviscont.concepts.program import Program, Step, count_program, exist_program

# Synonyms of the issue (teaching vocabulary); the language module's lexicon supersedes these.
SYNONYMS = {"roof": "sheltering", "cover": "sheltering", "shelter": "sheltering",
            "pillar": "supporting", "column": "supporting", "wall": "supporting", "support": "supporting",
            "floor": "flooring", "base": "flooring", "foundation": "flooring", "wooden": "wood",
            "colour": "color"}
ATTRIBUTE_WORDS = {"color": "color", "colour": "color", "affordance": "affordance", "use": "affordance",
                   "property": "affordance", "kind": "non_leaf", "type": "object"}


@dataclass
class Answer:
    value: str
    confidence: float


class ProgramExecutor:
    """Runs a Program given per-object concept probabilities."""

    def __init__(self, probabilities: Callable[[str], np.ndarray], object_count: int,
                 concept_types: Mapping[str, str]) -> None:
        self.probabilities = probabilities
        self.object_count = object_count
        self.concept_types = concept_types

    def run(self, program: Program) -> Answer:
        values: list = []
        for index, step in enumerate(program.steps):
            inputs = [values[i] for i in step.inputs]
            values.append(self._step(step, inputs, index))
        result = values[-1] if values else None
        if isinstance(result, Answer):
            return result
        if isinstance(result, int):
            return Answer(f"object {result}", 1.0)
        raise ValueError("a program must end in exist, count or query")

    def _step(self, step: Step, inputs: list, index: int):
        if step.op == "scene":
            return np.ones(self.object_count)
        if step.op == "filter":
            if len(step.args) != 1 or len(inputs) != 1:
                raise ValueError(f"step {index}: filter takes one concept and one set")
            return self._as_set(inputs[0]) * self.probabilities(step.args[0])
        if step.op == "intersect":
            return np.minimum(self._as_set(inputs[0]), self._as_set(inputs[1]))
        if step.op == "union":
            return np.maximum(self._as_set(inputs[0]), self._as_set(inputs[1]))
        if step.op == "unique":
            weights = self._as_set(inputs[0])
            if weights.size == 0:
                raise ValueError("unique of an empty scene")
            return int(np.argmax(weights))
        if step.op == "exist":
            weights = self._as_set(inputs[0])
            best = float(weights.max()) if weights.size else 0.0
            return Answer("yes" if best > 0.5 else "no", best if best > 0.5 else 1.0 - best)
        if step.op == "count":
            weights = self._as_set(inputs[0])
            return Answer(str(int((weights > 0.5).sum())), 1.0)
        if step.op == "query":
            obj = inputs[0]
            if not isinstance(obj, int):
                raise ValueError(f"step {index}: query needs an object (unique) as input")
            attribute = step.args[0]
            candidates = [c for c, t in self.concept_types.items() if t == attribute]
            if not candidates:
                raise ValueError(f"no concepts of type {attribute!r} are known")
            scores = [float(self.probabilities(c)[obj]) for c in candidates]
            best = int(np.argmax(scores))
            return Answer(candidates[best], scores[best])
        raise ValueError(f"unsupported operation {step.op}")

    def _as_set(self, value) -> np.ndarray:
        if isinstance(value, int):
            one_hot = np.zeros(self.object_count)
            one_hot[value] = 1.0
            return one_hot
        if isinstance(value, np.ndarray):
            return value
        raise ValueError("expected an object set")


def normalise_name(text: str) -> str:
    return re.sub(r"[^a-z0-9]+", "_", text.strip().lower()).strip("_")


def mentioned_concepts(text: str, concepts: list[str]) -> list[str]:
    """Concepts named in text, longest match first, in order of appearance."""
    words = [SYNONYMS.get(w, w) for w in re.findall(r"[a-z0-9]+", text.lower())]
    by_words = {tuple(c.split("_")): c for c in concepts}
    longest = max((len(k) for k in by_words), default=1)
    found, i = [], 0
    while i < len(words):
        for span in range(min(longest, len(words) - i), 0, -1):
            concept = by_words.get(tuple(words[i:i + span]))
            if concept is not None:
                found.append(concept)
                i += span
                break
        else:
            i += 1
    return found


def parse_question(text: str, concepts: list[str]) -> Program:
    """A generated statement or question -> Program. Raises ValueError when no concept is named."""
    lowered = text.strip().lower()
    attribute_match = re.match(r"what (\w+)", lowered)
    mentioned = mentioned_concepts(lowered, concepts)
    if attribute_match and attribute_match.group(1) in ATTRIBUTE_WORDS:
        attribute = ATTRIBUTE_WORDS[attribute_match.group(1)]
        steps = [Step("scene")]
        for concept in mentioned:
            steps.append(Step("filter", (concept,), (len(steps) - 1,)))
        steps.append(Step("unique", (), (len(steps) - 1,)))
        steps.append(Step("query", (attribute,), (len(steps) - 1,)))
        return Program(tuple(steps))
    if not mentioned:
        raise ValueError(f"no known concept in {text!r}")
    if lowered.startswith("how many"):
        return count_program(*mentioned)
    return exist_program(*mentioned)


def parse_description_relations(text: str, domain: str, known: list[str]) -> list[tuple[str, str]]:
    """Description -> [(relation_type, concept)] over known concepts (language module's parser)."""
    try:
        from hiviscont.language.description import parse_description
    except ImportError:
        parse_description = None
    relations: list[tuple[str, str]] = []
    if parse_description is not None:
        relations = [(str(r), str(c)) for r, c in parse_description(text, domain)]
    else:  # fallback: concept mentions typed by what they are
        for concept in mentioned_concepts(text, known):
            relations.append(("is_a", concept))
    seen, unique = set(), []
    for relation in relations:
        if relation[1] in known and relation not in seen:
            seen.add(relation)
            unique.append(relation)
    return unique
