"""Canonical tags appended to the classifier's inputs: every concept mention, in order, in one
fixed word per concept ("walls in blue" -> "| blue pillar"). The encoder then sees the same
tokens for all synonyms the lexicon knows (column, post, support ... -> pillar; wooden -> wood),
so the classifier learns the task instead of the synonym lists, and new synonyms only need the
lexicon."""

from __future__ import annotations

from hiviscont.language.mentions import lexicon
from hiviscont.language.vocabulary import DomainFacts, words

ROLE_TAG = {"flooring": "floor", "supporting": "pillar", "sheltering": "roof"}


def concept_tags(text: str, facts: DomainFacts) -> list[str]:
    tokens, mentions = lexicon(facts).find(text)
    tags = []
    for mention in mentions:
        if mention.kind == "affordance":
            tags.append(ROLE_TAG.get(mention.concept, words(mention.concept)))
        elif mention.kind in ("color", "shape", "object", "category"):
            tags.append(words(mention.concept))
    return tags


def annotate(text: str, facts: DomainFacts) -> str:
    tags = concept_tags(text, facts)
    return f"{text} | {' '.join(tags)}" if tags else f"{text} |"
