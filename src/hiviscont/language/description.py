"""The teaching-description parser: what a person says about a new object -> typed relations.

"This is a green curve block. It is green and it has the property of sheltering, so it can be a
roof." -> name green_curve_block, relations [(has_color, green), (has_affordance, sheltering)].

Handles informal speech-to-text (no punctuation, fillers), synonyms (roof/cover/shelter ->
sheltering, pillar/column/wall/hold up -> supporting, floor/base/foundation -> flooring,
wooden -> wood), several relations in one sentence, negation ("it is not red"), the zoo's
"a kind of X" (is_a X and X's ancestors) and "the same ... as X" forms (same colour / use / kind
as a known object).
"""

from __future__ import annotations

from dataclasses import dataclass

from hiviscont.language.mentions import Mention, lexicon
from hiviscont.language.vocabulary import DomainFacts

NEGATORS = frozenset({
    "not", "no", "isn't", "isnt", "never", "can't", "cant", "cannot", "don't", "dont", "doesn't",
    "doesnt", "aren't", "arent", "without", "nor", "wasn't", "won't", "shouldn't",
})
# A negation reaches the next mention unless a clause boundary comes first.
CLAUSE_BREAKS = frozenset({"but", "and", "so", "it", "it's", "its", "this", "because", "though",
                           "however", "also", "plus", "although", "while"})
SAME_ASPECTS = {
    "color": "color", "shade": "color", "paint": "color",
    "use": "affordance", "job": "affordance", "purpose": "affordance", "function": "affordance",
    "role": "affordance", "property": "affordance", "properties": "affordance",
    "affordance": "affordance", "way": "affordance", "work": "affordance",
    "kind": "category", "type": "category", "sort": "category", "category": "category",
    "family": "category", "group": "category", "class": "category",
}
NAME_CUES = frozenset({"this", "that", "here", "it", "it's", "its", "called", "named", "one"})


@dataclass(frozen=True)
class TeachingParse:
    name: str | None
    relations: list[tuple[str, str]]


def _load(domain: str | DomainFacts) -> DomainFacts:
    return domain if isinstance(domain, DomainFacts) else DomainFacts.load(domain)


def _negated(tokens: list[str], mentions: list[Mention]) -> set[int]:
    """Indices of mentions that a preceding negator reaches."""
    out: set[int] = set()
    for index, mention in enumerate(mentions):
        previous_end = mentions[index - 1].end if index else 0
        for position in range(mention.start - 1, previous_end - 1, -1):
            token = tokens[position]
            if token in CLAUSE_BREAKS:
                break
            if token in NEGATORS:
                out.add(index)
                break
    return out


def _same_as_referents(tokens: list[str], mentions: list[Mention]) -> dict[int, str]:
    """Mentions that are the X of "the same <aspect> as X" / "like X", with the aspect meant."""
    out: dict[int, str] = {}
    by_start = {m.start: i for i, m in enumerate(mentions)}
    for position, token in enumerate(tokens):
        aspect, after = None, None
        if token == "same":
            for look in range(position + 1, min(position + 7, len(tokens))):
                if tokens[look] == "as":
                    between = tokens[position + 1 : look]
                    aspect = next((SAME_ASPECTS[t] for t in between if t in SAME_ASPECTS), "all")
                    after = look + 1
                    break
        elif token == "like" or (token == "similar" and position + 1 < len(tokens)
                                 and tokens[position + 1] == "to"):
            aspect, after = "all", position + (2 if token == "similar" else 1)
            aspect = "like"
        if after is None:
            continue
        for look in range(after, min(after + 4, len(tokens))):
            if look in by_start:
                index = by_start[look]
                kind = mentions[index].kind
                # "like a roof" is a plain mention; only known objects/categories are referents.
                if aspect != "like" or kind in ("object", "category"):
                    out[index] = "all" if aspect == "like" else aspect
                break
    return out


def _name_index(tokens: list[str], mentions: list[Mention], skip: set[int]) -> int | None:
    """The object mention that names the taught concept: one after a cue ("this is a ..."), or
    the first object mention at all."""
    objects = [i for i, m in enumerate(mentions) if m.kind == "object" and i not in skip]
    for index in objects:
        before = tokens[max(0, mentions[index].start - 4) : mentions[index].start]
        if any(t in NAME_CUES for t in before):
            return index
    return objects[0] if objects else None


def parse_teaching(text: str, domain: str | DomainFacts) -> TeachingParse:
    facts = _load(domain)
    tokens, mentions = lexicon(facts).find(text)
    negated = _negated(tokens, mentions)
    referents = _same_as_referents(tokens, mentions)
    name_index = _name_index(tokens, mentions, skip=set(referents) | negated)
    relations: list[tuple[str, str]] = []

    def add(relation: str, concept: str | None) -> None:
        if concept and (relation, concept) not in relations:
            relations.append((relation, concept))

    def add_category(concept: str) -> None:
        for ancestor in (concept, *facts.ancestors(concept)):
            add("is_a", ancestor)

    explicit_colors = {
        m.concept for i, m in enumerate(mentions)
        if m.kind == "color" and i not in negated and i not in referents
    }
    for index, mention in enumerate(mentions):
        if index in negated:
            continue
        if index in referents:
            aspect = referents[index]
            if mention.kind == "object":
                leaf = mention.concept
                if aspect in ("color", "all") and not (aspect == "all" and explicit_colors):
                    add("has_color", facts.leaf_color.get(leaf))
                if aspect in ("affordance", "all"):
                    add("has_affordance", facts.leaf_affordance(leaf))
                if aspect in ("category", "all"):
                    for ancestor in facts.ancestors(leaf):
                        add("is_a", ancestor)
            elif mention.kind == "category":
                add_category(mention.concept)
            elif mention.kind == "color":
                add("has_color", mention.concept)
            elif mention.kind == "affordance":
                add("has_affordance", mention.concept)
            continue
        if mention.kind == "color":
            add("has_color", mention.concept)
        elif mention.kind == "affordance":
            add("has_affordance", mention.concept)
        elif mention.kind == "category":
            add_category(mention.concept)
        elif mention.kind == "object" and index == name_index:
            # The name itself says the colour ("a green curve block").
            add("has_color", facts.leaf_color.get(mention.concept))
    name = mentions[name_index].concept if name_index is not None else None
    return TeachingParse(name=name, relations=relations)


def parse_description(text: str, domain: str | DomainFacts) -> list[tuple[str, str]]:
    """Typed relations (has_color, has_affordance, is_a) stated in a teaching description."""
    return parse_teaching(text, domain).relations


def parse_concept_name(text: str, domain: str | DomainFacts) -> str | None:
    """The leaf the description names ("This is a green curve block" -> green_curve_block)."""
    return parse_teaching(text, domain).name
