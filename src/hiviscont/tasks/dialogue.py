"""The repair dialogue: what the robot asks when it is unsure, and how it reads the answers.

The task node asks three kinds of question (QUESTION_KINDS):
- "which": two objects suit a node almost equally (``close_call``), or none qualifies;
- "change": the node classifier is unsure whether the request changes a node (``unsure_change``);
- "teach": a demonstrated object is one the concept memory does not hold.

An answer is read by ``parse_answer`` into an ``Answer`` (yes / no, concepts and a shape named,
a position, an ordinal, "any of them", "skip it", "stop") and a "which" answer is resolved against
the objects in view by ``resolve_selection``. Positions are words of the task camera's image, the
frame demonstrations speak in (x right, y top); "me" is the person at ``Workcell.person_xy``.
Corrections said during or after a build ("no, not that one", "make the roof blue instead") are
recognised by ``correction_kind``.
"""

from __future__ import annotations

import math
import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field

from hiviscont.language.mentions import lexicon
from hiviscont.language.vocabulary import DomainFacts, tokenize, words
from hiviscont.tasks.scene_graph import Footprint, footprint_fits_shape
from hiviscont.workcell import DEFAULT_WORKCELL, Workcell

QUESTION_KINDS = ("which", "change", "teach")

_YES = ("yes", "yeah", "yep", "yup", "sure", "correct", "exactly", "please do", "do it", "it should", "ok", "okay",
        "affirmative", "of course", "that's right", "thats right", "right one")
_NO = ("no", "nope", "nah", "don't", "do not", "dont", "keep it", "leave it as", "not change", "no change",
       "it should not", "negative", "as it was", "same as before")
_ANY = ("any of them", "any one", "anyone", "any", "either", "whichever", "doesn't matter", "does not matter",
        "doesnt matter", "you choose", "you pick", "your choice", "up to you", "either one", "both are fine")
_SKIP = ("skip", "skip it", "leave it out", "leave that out", "never mind", "nevermind", "forget that node",
         "leave this one out", "drop it")
_STOP = ("stop", "halt", "abort", "freeze", "stop it", "cancel")
_REJECT = ("not that one", "wrong one", "wrong", "not this one", "the other one", "not the one", "that's not it",
           "thats not it", "that is not it", "put it back", "put that back", "take it back", "take that back",
           "take it away", "not what i wanted", "not what i meant", "incorrect", "not right", "mistake")
# what follows one of these in an answer is what the person does not want ("the tiles, not the cubes")
_NEGATIONS = ("not", "no", "nor", "except", "without", "never")
_REVISE = ("instead", "rather", "actually make", "change the", "swap the", "replace the")

# phrase -> position word; longest first so "top left" beats "top"
_POSITIONS = {
    "nearest to me": "nearest_person", "closest to me": "nearest_person", "nearest me": "nearest_person",
    "closest me": "nearest_person", "near me": "nearest_person", "by me": "nearest_person",
    "next to me": "nearest_person",
    "farthest from me": "farthest_person", "furthest from me": "farthest_person", "far from me": "farthest_person",
    "nearest to you": "nearest_robot", "closest to you": "nearest_robot", "nearest you": "nearest_robot",
    "near you": "nearest_robot", "by you": "nearest_robot",
    "top left": "top_left", "upper left": "top_left", "top right": "top_right", "upper right": "top_right",
    "bottom left": "bottom_left", "lower left": "bottom_left", "bottom right": "bottom_right",
    "lower right": "bottom_right",
    "leftmost": "left", "left": "left", "rightmost": "right", "right": "right",
    "topmost": "top", "top": "top", "upper": "top", "far": "top", "back": "top",
    "bottom": "bottom", "lower": "bottom", "front": "bottom",
    "middle": "middle", "center": "middle", "centre": "middle", "central": "middle",
}
_POSITION_PHRASES = sorted(_POSITIONS, key=len, reverse=True)
_ORDINALS = {"first": 0, "1st": 0, "second": 1, "2nd": 1, "third": 2, "3rd": 2, "fourth": 3, "4th": 3,
             "last": -1}


@dataclass(frozen=True)
class Answer:
    """What a sentence said, read independently of the question it answers."""

    text: str
    yes: bool = False
    no: bool = False
    any: bool = False
    skip: bool = False
    stop: bool = False
    concepts: tuple[str, ...] = ()  # colours, affordances and leaves named ("the green one")
    shape: str | None = None
    position: str | None = None  # a _POSITIONS value
    ordinal: int | None = None  # index into the question's listed choices (-1: the last)

    @property
    def selects(self) -> bool:
        return bool(self.concepts or self.shape or self.position or self.ordinal is not None)


def _contains(flat: str, phrases: Sequence[str]) -> bool:
    return any(re.search(rf"(^| ){re.escape(p)}($| )", flat) for p in phrases)


def parse_answer(text: str, facts: DomainFacts) -> Answer:
    tokens = tokenize(text)
    flat = " ".join(tokens)
    stop = _contains(flat, _STOP)
    skip = _contains(flat, _SKIP)
    any_ = _contains(flat, _ANY)
    position = None
    for phrase in _POSITION_PHRASES:
        if _contains(flat, (phrase,)):
            position = _POSITIONS[phrase]
            flat = re.sub(rf"(^| ){re.escape(phrase)}($| )", " ", flat).strip()
            break
    rest = flat.split()
    ordinal = next((_ORDINALS[t] for t in rest if t in _ORDINALS), None)
    _, mentions = lexicon(facts).find(rest)
    negated_from = next((i for i, t in enumerate(rest) if t in _NEGATIONS
                         and any(m.end <= i for m in mentions)), None)
    if negated_from is not None:
        mentions = [m for m in mentions if m.start < negated_from]
    concepts: list[str] = []
    shape = None
    for mention in mentions:
        if mention.kind == "object" and mention.concept in facts.leaf_shape:
            # a named block also says its colour and its shape, which the footprint checks
            shape = facts.leaf_shape[mention.concept]
            concepts.extend([facts.leaf_color[mention.concept], mention.concept])
        elif mention.kind in ("color", "affordance", "object", "category") and mention.concept:
            concepts.append(mention.concept)
        elif mention.kind == "shape":
            shape = mention.concept
    no = _contains(flat, _NO)
    # "right" was taken as a position above; "that's right" / "yes" say yes
    yes = _contains(" ".join(tokens), _YES) and not no
    return Answer(text, yes=yes, no=no, any=any_, skip=skip, stop=stop, concepts=tuple(dict.fromkeys(concepts)),
                  shape=shape, position=position, ordinal=ordinal)


def correction_kind(text: str) -> str | None:
    """"stop", "reject" (the last placed object is wrong), "revise" (a change to the finished
    build, "make the roof blue instead") or None."""
    flat = " ".join(tokenize(text))
    if _contains(flat, _STOP):
        return "stop"
    if _contains(flat, _REJECT):
        return "reject"
    if _contains(flat, _REVISE):
        return "revise"
    return None


# --- when to ask ---------------------------------------------------------------------------------
def close_call(best: float, runner_up: float, margin: float) -> bool:
    """Two objects suit a node almost equally: the runner-up's score is within `margin` (a
    fraction of the best) of the best's."""
    return best > 0 and runner_up >= best * (1.0 - margin)


def unsure_change(p_changed: float, margin: float) -> bool:
    """The node classifier's change probability lies within `margin` of 0.5."""
    return abs(p_changed - 0.5) < margin


# --- objects in view ----------------------------------------------------------------------------
@dataclass(frozen=True)
class Candidate:
    """An object in view as the dialogue sees it: where it is and what the concept learner says."""

    id: str
    task_xy: tuple[float, float]
    footprint: Footprint = field(default_factory=Footprint)
    scores: Mapping[str, float] = field(default_factory=dict)  # concept -> probability


def _colour_of(candidate: Candidate, facts: DomainFacts) -> str | None:
    colours = {c: candidate.scores[c] for c in facts.colors if c in candidate.scores}
    return max(colours, key=colours.get) if colours else None


def shape_of_footprint(footprint: Footprint, facts: DomainFacts) -> str | None:
    """The one shape whose nominal size the footprint fits (None: none, or several alike)."""
    fits = [s for s, size in facts.shape_sizes.items() if footprint_fits_shape(footprint, size)]
    return fits[0] if len(fits) == 1 else None



def _relative_place(candidate: Candidate, others: Sequence[Candidate]) -> str:
    """Where a candidate is among the others, in words of the task camera's image."""
    if len(others) < 2:
        return ""
    xs = [c.task_xy[0] for c in others]
    ys = [c.task_xy[1] for c in others]
    spread_x, spread_y = max(xs) - min(xs), max(ys) - min(ys)
    x, y = candidate.task_xy
    horizontal = "left" if x == min(xs) else "right" if x == max(xs) else ""
    vertical = "top" if y == max(ys) else "bottom" if y == min(ys) else ""
    if spread_x >= 2 * spread_y or not vertical:
        return f"on the {horizontal}" if horizontal else "in the middle"
    if spread_y >= 2 * spread_x or not horizontal:
        return f"at the {vertical}"
    return f"at the {vertical} {horizontal}"


def describe(candidate: Candidate, others: Sequence[Candidate], facts: DomainFacts) -> str:
    """"the green curve block on the left": colour and shape as perceived, and where it is."""
    colour, shape = _colour_of(candidate, facts), shape_of_footprint(candidate.footprint, facts)
    name = " ".join(x for x in (colour, words(shape) if shape else "one") if x)
    place = _relative_place(candidate, others)
    return f"the {name}{' ' + place if place else ''}"


# --- resolving a "which" answer ------------------------------------------------------------------
CONCEPT_MATCH = 0.5  # an object "is" the named concept at this probability


@dataclass(frozen=True)
class Selection:
    ids: tuple[str, ...]  # exactly one: resolved; several: still ambiguous; none: nothing matches
    reason: str


def _extreme(candidates: Sequence[Candidate], position: str, workcell: Workcell) -> Candidate:
    def person_distance(c: Candidate) -> float:
        return math.dist(workcell.task_to_base(*c.task_xy), workcell.person_xy)

    def robot_distance(c: Candidate) -> float:
        return math.hypot(*workcell.task_to_base(*c.task_xy))

    centre = (sum(c.task_xy[0] for c in candidates) / len(candidates),
              sum(c.task_xy[1] for c in candidates) / len(candidates))
    keys = {
        "left": lambda c: c.task_xy[0], "right": lambda c: -c.task_xy[0],
        "top": lambda c: -c.task_xy[1], "bottom": lambda c: c.task_xy[1],
        "top_left": lambda c: c.task_xy[0] - c.task_xy[1], "top_right": lambda c: -c.task_xy[0] - c.task_xy[1],
        "bottom_left": lambda c: c.task_xy[0] + c.task_xy[1], "bottom_right": lambda c: -c.task_xy[0] + c.task_xy[1],
        "middle": lambda c: math.dist(c.task_xy, centre),
        "nearest_person": person_distance, "farthest_person": lambda c: -person_distance(c),
        "nearest_robot": robot_distance,
    }
    return min(candidates, key=keys[position])


def resolve_selection(answer: Answer, candidates: Sequence[Candidate], facts: DomainFacts,
                      listed: Sequence[str] = (), workcell: Workcell = DEFAULT_WORKCELL) -> Selection:
    """The object(s) an answer points at among `candidates` (every object in view), `listed` the
    ids the question offered in order (for "the first one")."""
    pool = list(candidates)
    if answer.ordinal is not None and listed:
        index = answer.ordinal if answer.ordinal >= 0 else len(listed) - 1
        if index >= len(listed):
            return Selection((), f"I offered only {len(listed)} objects")
        return Selection((listed[index],), f"the {['first', 'second', 'third', 'fourth'][min(index, 3)]} one offered")
    said = []
    if answer.shape and answer.shape in facts.shape_sizes:  # measured to a millimetre: checked first
        fitting = [c for c in pool if footprint_fits_shape(c.footprint, facts.shape_sizes[answer.shape])]
        if not fitting:
            return Selection((), f"any {words(answer.shape)}")
        pool = fitting
    # colours and roles before leaves: a leaf's score is the least certain of them
    for concept in sorted(answer.concepts, key=lambda c: c in facts.leaves):
        scored = [c for c in pool if concept in c.scores]
        if not scored:
            continue
        matching = [c for c in scored if c.scores[concept] >= CONCEPT_MATCH]
        if not matching:  # nothing clearly is it: the most likely ones
            best = max(c.scores[concept] for c in scored)
            matching = [c for c in scored if c.scores[concept] >= best - 0.1]
        pool = matching
        if not any(words(concept) in w or w in words(concept) for w in said):
            said = [w for w in said if w not in words(concept)] + [words(concept)]
    if answer.shape and not any(words(answer.shape) in w for w in said):
        said.append(words(answer.shape))
    if answer.position and pool:
        pool = [_extreme(pool, answer.position, workcell)]
        said.append(answer.position.replace("_", " "))
    if not pool:
        return Selection((), "nothing in view matches")
    return Selection(tuple(c.id for c in pool), " ".join(said))
