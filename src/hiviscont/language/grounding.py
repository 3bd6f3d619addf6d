"""Grounding the node classifier's output in the request's words.

The classifier is trained on templates; on phrasings it has not seen it can name a colour or a
shape that the person never said. A concept extracted from the request must be mentioned in it
(through the domain lexicon: synonyms, plurals, "wooden" for wood), and a request that mentions
no colour, shape or object at all changes nothing ("build it one more time").
"""

from __future__ import annotations

import re
from collections.abc import Sequence
from dataclasses import replace

from hiviscont.language.description import NEGATORS
from hiviscont.language.mentions import Mention, lexicon
from hiviscont.language.node_context import summary_colours
from hiviscont.language.vocabulary import DomainFacts
from hiviscont.tasks.goals import NodePrediction

CLAUSES = re.compile(r"[,.;!?]|\b(?:but|while|then|instead)\b")


# A negator this many tokens before a colour, in one clause, marks the colour as not wanted
# ("not a red one", "don't make the pillars red"); further off it negates something else.
NEGATION_REACH = 5
# Words that make a request take a colour from another part of the structure ("match the floor").
RELATIVE_CUES = re.compile(r"\bmatch(?:es|ing|ed)?\b|\bsame colou?r\b|\bcolou?r of\b|\bcolou?red like\b|"
                           r"\blike the\b|\bas the\b|\bsame as\b")


def request_mentions(request: str, facts: DomainFacts) -> dict[str, set[str]]:
    """Colours and shapes the request names and wants (an object name names both); a colour
    named as not wanted ("a green roof, not a red one") is left out."""
    colors: set[str] = set()
    shapes: set[str] = set()
    for clause in CLAUSES.split(request.lower()):
        tokens, mentions = lexicon(facts).find(clause)
        negators = [i for i, t in enumerate(tokens) if t in NEGATORS]
        for mention in mentions:
            if mention.kind in ("color", "object") and _negated(mention, negators, mentions):
                continue
            if mention.kind == "color":
                colors.add(mention.concept)
            elif mention.kind == "shape":
                shapes.add(mention.concept)
            elif mention.kind == "object" and mention.concept in facts.leaf_color:
                colors.add(facts.leaf_color[mention.concept])
                shapes.add(facts.leaf_shape[mention.concept])
    return {"color": colors, "shape": shapes}


def _negated(mention: Mention, negators: list[int], mentions: list[Mention]) -> bool:
    """A negator shortly before the mention, with no other colour or object named in between."""
    for n in negators:
        if 0 < mention.start - n <= NEGATION_REACH and not any(
                m.kind in ("color", "object") and n < m.start < mention.start for m in mentions):
            return True
    return False


def is_relative(request: str) -> bool:
    """Whether the request takes an attribute from another part ("make the roof match the floor")."""
    return bool(RELATIVE_CUES.search(request.lower()))


def named_leaf(sentence: str, facts: DomainFacts) -> str | None:
    """The leaf a demonstration sentence names, also where its colour and shape stand apart ("a
    green pillar, a short rectangular block") or a colour word sits inside the shape's name ("a long
    wooden tile"): one object named, or exactly one colour and one shape. None when unclear."""
    vocabulary = lexicon(facts)
    tokens, mentions = vocabulary.find(sentence)
    objects = {m.concept for m in mentions if m.kind == "object" and m.concept in facts.leaves}
    if len(objects) == 1:
        return objects.pop()
    if objects:
        return None
    colors = {m.concept for m in mentions if m.kind == "color"}
    shapes = {m.concept for m in mentions if m.kind == "shape"}
    if not shapes:  # read the shape again without the colour words inside it
        colour_tokens = {i for m in mentions if m.kind == "color" for i in range(m.start, m.end)}
        _, again = vocabulary.find([t for i, t in enumerate(tokens) if i not in colour_tokens])
        shapes = {m.concept for m in again if m.kind == "shape"}
    if len(colors) == 1 and len(shapes) == 1:
        return facts.leaf_of(colors.pop(), shapes.pop())
    return None


def ground_predictions(predictions: list[NodePrediction], request: str, facts: DomainFacts,
                       contexts: Sequence[str] = ()) -> list[NodePrediction]:
    """Each changed node's colour and shape checked against what the request asks for; a request
    that takes a colour from another part may ask for the colours the node's context names."""
    if not facts.colors:  # only the house vocabulary has colours and shapes to check
        return predictions
    asked = request_mentions(request, facts)
    relative = is_relative(request)
    out = []
    for k, prediction in enumerate(predictions):
        if not prediction.changed:
            out.append(prediction)
            continue
        said = asked
        if relative and k < len(contexts):
            said = {"color": asked["color"] | summary_colours(contexts[k], facts), "shape": asked["shape"]}
        if not said["color"] and not said["shape"]:
            out.append(replace(prediction, changed=False))
            continue
        concepts = dict(prediction.concepts)
        for concept_type in ("color", "shape"):
            value = concepts.get(concept_type)
            if value is not None and value not in said[concept_type]:
                only = said[concept_type]
                concepts[concept_type] = next(iter(only)) if len(only) == 1 else None
        if concepts.get("color") is None and concepts.get("shape") is None:
            out.append(replace(prediction, changed=False, concepts=concepts))
        else:
            out.append(replace(prediction, concepts=concepts))
    return out
