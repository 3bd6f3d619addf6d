"""Finding mentions of domain concepts in informal text (longest phrase match over tokens).

Shared by the teaching parser and the node classifier's tools: one lexicon per domain maps word
sequences (synonyms, plurals, speech-to-text spellings) to (kind, concept).
Kinds: object (a leaf), color, affordance, shape (house), category (zoo general concepts),
position (where a piece sits, e.g. "on the floor": read so that its role word is not a role).
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

from hiviscont.language.vocabulary import (
    AFFORDANCE_WORDS,
    POSITION_PHRASES,
    COLOR_HOMOPHONES,
    COLOR_WORDS,
    SHAPE_WORDS,
    ZOO_WORDS,
    DomainFacts,
    singular,
    tokenize,
    words,
)


@dataclass(frozen=True)
class Mention:
    start: int  # token index, inclusive
    end: int  # token index, exclusive
    kind: str
    concept: str


@dataclass(frozen=True)
class Lexicon:
    phrases: dict[tuple[str, ...], tuple[str, str]]
    vocabulary: frozenset[str]
    longest: int

    def normalise(self, tokens: list[str]) -> list[str]:
        out = []
        for token in tokens:
            if token in self.vocabulary:
                out.append(token)
            else:
                single = singular(token)
                out.append(single if single in self.vocabulary else token)
        return out

    def find(self, text_or_tokens: str | list[str]) -> tuple[list[str], list[Mention]]:
        tokens = tokenize(text_or_tokens) if isinstance(text_or_tokens, str) else text_or_tokens
        tokens = self.normalise(tokens)
        mentions: list[Mention] = []
        i = 0
        while i < len(tokens):
            for length in range(min(self.longest, len(tokens) - i), 0, -1):
                hit = self.phrases.get(tuple(tokens[i : i + length]))
                if hit:
                    mentions.append(Mention(i, i + length, hit[0], hit[1]))
                    i += length
                    break
            else:
                i += 1
        return tokens, mentions


def _phrase(text: str) -> tuple[str, ...]:
    return tuple(singular(t) for t in tokenize(text))


@functools.lru_cache(maxsize=8)
def _lexicon(facts: DomainFacts) -> Lexicon:
    entries: dict[tuple[str, ...], tuple[str, str]] = {}

    def add(text: str, kind: str, concept: str, overwrite: bool = False) -> None:
        key = _phrase(text)
        if key and (overwrite or key not in entries):
            entries[key] = (kind, concept)

    for color in facts.colors:
        for word in COLOR_WORDS.get(color, (color,)):
            add(word, "color", color)
    for affordance in facts.affordances:
        add(affordance, "affordance", affordance)
        for word in AFFORDANCE_WORDS.get(affordance, ()):
            add(word, "affordance", affordance)
    if facts.affordances:
        for text in POSITION_PHRASES:
            add(text, "position", "")
    for shape in facts.shapes:
        for word in (words(shape), *SHAPE_WORDS.get(shape, ())):
            add(word, "shape", shape)
    for leaf in facts.leaves:
        color, shape = facts.leaf_color.get(leaf), facts.leaf_shape.get(leaf)
        add(words(leaf), "object", leaf, overwrite=True)
        if color and shape:
            color_words = (*COLOR_WORDS.get(color, (color,)), *COLOR_HOMOPHONES.get(color, ()))
            for color_word in color_words:
                for shape_word in (words(shape), *SHAPE_WORDS.get(shape, ())):
                    add(f"{color_word} {shape_word}", "object", leaf, overwrite=True)
        for word in ZOO_WORDS.get(leaf, ()):
            add(word, "object", leaf, overwrite=True)
    for concept in facts.general:
        for word in (words(concept), *ZOO_WORDS.get(concept, ())):
            add(word, "category", concept)
    vocabulary = frozenset(t for key in entries for t in key)
    return Lexicon(entries, vocabulary, max(len(k) for k in entries))


def lexicon(facts: DomainFacts) -> Lexicon:
    return _lexicon(facts)
