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


# Words kept around the concept tags in a skeleton: negation, keeping, sides, and the words that
# give a replacement its direction ("replace A with B", "B instead of A", "B where A were").
SKELETON_WORDS = frozenset({
    "not", "no", "don't", "dont", "never", "without", "keep", "same", "stay", "stays", "leave", "as",
    "left", "right", "replace", "with", "instead", "of", "by", "for", "into", "where", "were", "was",
    "and", "but", "change", "make", "use", "swap", "exchange", "switch", "rather", "than", "place",
    "substitute", "trade", "rid", "put", "to", "only", "just", "again", "also", "plus", "exactly",
    "other", "everything", "else", "another", "second", "first", "more",
    # negation, reference by what parts look like now, positions, colours taken from other parts
    "except", "apart", "from", "but", "any", "anything", "whatever", "wherever", "every", "all", "there", "is",
    "middle", "centre", "center", "row", "layer", "level", "part", "upper", "lower", "lowest", "highest",
    "uppermost", "leftmost", "rightmost", "last", "hand", "side", "one", "ones", "piece", "pieces",
    "match", "matching", "like", "look", "color", "colour", "take", "have", "had", "now", "currently",
})


def skeleton(text: str, facts: DomainFacts) -> str:
    """The text reduced to canonical concept tags and the few words that structure them:
    "Please build a house with blue walls and a yellow roof." -> "with blue pillar and yellow roof"."""
    tokens, mentions = lexicon(facts).find(text)
    starts = {m.start: m for m in mentions}
    out, i = [], 0
    while i < len(tokens):
        mention = starts.get(i)
        if mention is not None:
            if mention.kind == "affordance":
                out.append(ROLE_TAG.get(mention.concept, words(mention.concept)))
            elif mention.kind in ("color", "shape", "object", "category"):
                out.append(words(mention.concept))
            i = mention.end
            continue
        if tokens[i] in SKELETON_WORDS:
            out.append(tokens[i])
        i += 1
    return " ".join(out)
