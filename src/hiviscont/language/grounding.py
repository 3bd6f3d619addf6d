"""Grounding the node classifier's output in the request's words.

The classifier is trained on templates; on phrasings it has not seen it can name a colour or a
shape that the person never said. A concept extracted from the request must be mentioned in it
(through the domain lexicon: synonyms, plurals, "wooden" for wood), and a request that mentions
no colour, shape or object at all changes nothing ("build it one more time").
"""

from __future__ import annotations

from dataclasses import replace

from hiviscont.language.mentions import lexicon
from hiviscont.language.vocabulary import DomainFacts
from hiviscont.tasks.goals import NodePrediction


def request_mentions(request: str, facts: DomainFacts) -> dict[str, set[str]]:
    """Colours and shapes the request names (an object name names both)."""
    _, mentions = lexicon(facts).find(request)
    colors: set[str] = set()
    shapes: set[str] = set()
    for mention in mentions:
        if mention.kind == "color":
            colors.add(mention.concept)
        elif mention.kind == "shape":
            shapes.add(mention.concept)
        elif mention.kind == "object" and mention.concept in facts.leaf_color:
            colors.add(facts.leaf_color[mention.concept])
            shapes.add(facts.leaf_shape[mention.concept])
    return {"color": colors, "shape": shapes}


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


def ground_predictions(predictions: list[NodePrediction], request: str, facts: DomainFacts) -> list[NodePrediction]:
    if not facts.colors:  # only the house vocabulary has colours and shapes to check
        return predictions
    said = request_mentions(request, facts)
    out = []
    for prediction in predictions:
        if not prediction.changed:
            out.append(prediction)
            continue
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
