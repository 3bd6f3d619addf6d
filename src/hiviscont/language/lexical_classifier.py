"""A rule-based node classifier over the domain lexicon: the fallback when no trained node
classifier is available, and a baseline to compare the learned one against.

Requests are split into clauses; a replacement clause ("replace A with B", "use B instead of A")
selects nodes by A (object, colour, shape or role) and asks for B; any other clause pairs the
colours/shapes/objects it names with the role it names ("blue walls", "make the roof green").
A node changes when it is selected and its demonstrated object does not satisfy the request.
"""

from __future__ import annotations

import re
from collections.abc import Sequence
from dataclasses import dataclass

from hiviscont.language.description import NEGATORS
from hiviscont.language.grounding import colour_the_rest, compared_roles, node_role, resolve_relative
from hiviscont.language.mentions import Mention, lexicon
from hiviscont.language.node_context import read_leaf_and_sentence, read_place
from hiviscont.language.vocabulary import DomainFacts, tokenize
from hiviscont.tasks.goals import NodePrediction

CLAUSE_SPLIT = re.compile(r"\b(?:and|but|plus|also|while|then)\b|[,.;!?]")
REPLACE_PATTERNS = [  # (regex over the clause, group of the reference, group of the target)
    (re.compile(r"(?:replace|swap|exchange|trade|switch)\s+(?P<ref>.+?)\s+(?:with|by|for|to|into)\s+(?P<tgt>.+)"), None),
    (re.compile(r"(?:change|turn)\s+(?P<ref>.+?)\s+(?:into|to)\s+(?P<tgt>.+)"), None),
    (re.compile(r"(?P<tgt>.+?)\s+(?:instead of|in place of|rather than)\s+(?P<ref>.+)"), None),
    (re.compile(r"(?:instead of|rather than)\s+(?P<ref>.+?)\s+(?:use|put|i want|take|go with)\s+(?P<tgt>.+)"), None),
    (re.compile(r"(?P<tgt>.+?)\s+where\s+(?P<ref>.+?)\s+(?:were|was|are|is)\b"), None),
    (re.compile(r"substitute\s+(?P<tgt>.+?)\s+for\s+(?P<ref>.+)"), None),
    (re.compile(r"get rid of\s+(?P<ref>.+?)\s+(?:and|then)?\s*(?:put|use)\s+(?P<tgt>.+)"), None),
]


@dataclass(frozen=True)
class Requirement:
    color: str | None = None
    shape: str | None = None


@dataclass(frozen=True)
class Selector:
    role: str | None = None
    color: str | None = None
    shape: str | None = None
    side: str | None = None


class LexicalNodeClassifier:
    def __init__(self, facts: DomainFacts) -> None:
        self.facts = facts
        self.lexicon = lexicon(facts)

    # --- request analysis -------------------------------------------------------------------
    def _mentions(self, text: str) -> list[Mention]:
        tokens, mentions = self.lexicon.find(text)
        out = []
        for m in mentions:
            before = tokens[max(0, m.start - 3) : m.start]
            if any(t in NEGATORS for t in before) or m.kind == "position":
                continue
            out.append(m)
        return out

    def _requirement(self, mentions: list[Mention]) -> Requirement:
        color = shape = None
        for m in mentions:
            if m.kind == "object" and m.concept in self.facts.leaf_color:
                color, shape = self.facts.leaf_color[m.concept], self.facts.leaf_shape[m.concept]
            elif m.kind == "color" and color is None:
                color = m.concept
            elif m.kind == "shape" and shape is None:
                shape = m.concept
        return Requirement(color, shape)

    def _selector(self, text: str, mentions: list[Mention]) -> Selector:
        role = next((m.concept for m in mentions if m.kind == "affordance"), None)
        req = self._requirement(mentions)
        words = set(tokenize(text))
        side = "left" if "left" in words else "right" if "right" in words else None
        return Selector(role, req.color, req.shape, side)

    def constraints(self, request: str) -> list[tuple[Selector, Requirement]]:
        out: list[tuple[Selector, Requirement]] = []
        compared = compared_roles(request, self.facts)
        for raw in CLAUSE_SPLIT.split(request.lower()):
            clause = " ".join(tokenize(raw))
            if not clause:
                continue
            for pattern, _ in REPLACE_PATTERNS:
                match = pattern.search(clause)
                if match:
                    ref, tgt = match.group("ref"), match.group("tgt")
                    ref_mentions, tgt_mentions = self._mentions(ref), self._mentions(tgt)
                    requirement = self._requirement(tgt_mentions)
                    selector = self._selector(ref, ref_mentions)
                    if selector.role is None:  # "use cubes for the floor instead of ..." roles in the target part
                        role = next((m.concept for m in tgt_mentions if m.kind == "affordance"), None)
                        selector = Selector(role, selector.color, selector.shape, selector.side)
                    if requirement.color or requirement.shape:
                        out.append((selector, requirement))
                    break
            else:
                mentions = self._mentions(clause)
                roles = [m.concept for m in mentions if m.kind == "affordance" and m.concept not in compared]
                requirement = self._requirement(mentions)
                if roles and (requirement.color or requirement.shape):
                    words = set(clause.split())
                    side = "left" if "left" in words else "right" if "right" in words else None
                    for role in dict.fromkeys(roles):
                        out.append((Selector(role=role, side=side), requirement))
        return out

    # --- nodes ------------------------------------------------------------------------------
    def _node(self, context: str) -> tuple[str | None, str | None, set[str]]:
        """(leaf, role, words) of a node context "leaf words. sentence | place | structure": the
        words are the sentence's and the node's place (its side in its row)."""
        name, sentence = read_leaf_and_sentence(context)
        leaf = name if name in self.facts.leaves else None
        role = node_role(context, self.facts)
        place = read_place(context)
        return leaf, role, set(tokenize(sentence)) | ({place.row, place.side} if place else set())

    def _selects(self, selector: Selector, leaf: str | None, role: str | None, words: set[str]) -> bool:
        if selector.role and selector.role != role:
            return False
        if selector.side and selector.side not in words:
            return False
        if selector.color and (not leaf or self.facts.leaf_color.get(leaf) != selector.color):
            return False
        if selector.shape and (not leaf or self.facts.leaf_shape.get(leaf) != selector.shape):
            return False
        return any((selector.role, selector.color, selector.shape))

    def predict(self, contexts: Sequence[str], request: str) -> list[NodePrediction]:
        if contexts:  # "make the roof match the floor" -> "make the roof <the floor's colour>"
            request = resolve_relative(request, contexts[0], self.facts)
        constraints = self.constraints(request)
        out = []
        for context in contexts:
            leaf, role, words = self._node(context)
            prediction = NodePrediction(False, 0.0, {"color": None, "affordance": None, "shape": None})
            for selector, requirement in constraints:
                if not self._selects(selector, leaf, role, words):
                    continue
                satisfied = leaf is not None and (requirement.color in (None, self.facts.leaf_color.get(leaf))) and \
                    (requirement.shape in (None, self.facts.leaf_shape.get(leaf)))
                if not satisfied:
                    prediction = NodePrediction(True, 1.0, {"color": requirement.color, "affordance": role,
                                                            "shape": requirement.shape})
            out.append(prediction)
        return colour_the_rest(out, request, self.facts, contexts)
