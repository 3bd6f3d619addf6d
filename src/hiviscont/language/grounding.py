"""Grounding the node classifier's output in the request's words.

The classifier is trained on templates; on phrasings it has not seen it can name a colour or a
shape that the person never said. A concept extracted from the request must be mentioned in it
(through the domain lexicon: synonyms, plurals, "wooden" for wood), and a request that mentions
no colour, shape or object at all changes nothing ("build it one more time").

Beyond that check, the lexicon reads what the classifier may miss, clause by clause: a colour said
as not wanted, a colour taken from another part ("match the floor", "the roof's colour"), a part
named with a colour, a side or a row, parts kept, excepted or only compared with, and "the rest".
The classifier's P(change) still drives the dialogue's questions.
"""

from __future__ import annotations

import re
from collections.abc import Sequence
from dataclasses import replace

from hiviscont.language.description import NEGATORS
from hiviscont.language.mentions import Mention, lexicon
from hiviscont.language.node_context import (NodePlace, read_leaf_and_sentence, read_place, summary_by_role,
                                             summary_colours)
from hiviscont.language.vocabulary import DomainFacts, tokenize
from hiviscont.tasks.goals import NodePrediction

CLAUSES = re.compile(r"[,.;!?]|\b(?:but|while|then|instead)\b")


# A negator this many tokens before a colour, in one clause, marks the colour as not wanted
# ("not a red one", "don't make the pillars red"); further off it negates something else.
NEGATION_REACH = 5
# Words that make a request take a colour from another part of the structure ("match the floor").
RELATIVE_CUES = re.compile(r"\bmatch(?:es|ing|ed)?\b|\bsame colou?r\b|\bcolou?r of\b|\bcolou?red like\b|"
                           r"\blike the\b|\bas the\b|\bsame as\b|\w(?:'s|s')\s+colou?rs?\b")
# "the floor's colour", "the pillars' colour": the owner is the part the colour is taken from
_POSSESSIVE_COLOUR = re.compile(r"\b(?:the\s+)?(\w+?)(?:'s|')\s+colou?rs?\b", re.IGNORECASE)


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
    request = but_as_except(request)
    asked = request_mentions(request, facts)
    relative = is_relative(request)
    sides = role_sides(request, facts)
    by_role = role_colours(request, facts)
    spared = excepted_roles(request, facts) | compared_roles(request, facts) | kept_roles(request, facts)
    out = []
    for k, prediction in enumerate(predictions):
        if not prediction.changed:
            out.append(_said_with_its_part(prediction, contexts[k], sides, by_role, spared, facts)
                       if k < len(contexts) else prediction)
            continue
        if prediction.concepts.get("affordance") in spared or (
                k < len(contexts) and not _in_a_named_place(prediction, contexts[k], sides, facts)):
            out.append(replace(prediction, changed=False))
            continue
        said = asked
        local = by_role.get(prediction.concepts.get("affordance") or "")
        if local:  # "a wooden floor and a yellow roof": the roof's colour is said with the roof
            said = {"color": local, "shape": asked["shape"]}
        if relative and k < len(contexts):
            said = {"color": said["color"] | summary_colours(contexts[k]), "shape": said["shape"]}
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
    return _colour_the_rest(out, request, facts, contexts, by_role)


def colour_the_rest(predictions: list[NodePrediction], request: str, facts: DomainFacts,
                    contexts: Sequence[str]) -> list[NodePrediction]:
    """Under "keep the pillars and make the rest green", every node not kept and not given a colour
    of its own by another clause gets the colour."""
    request = but_as_except(request)
    return _colour_the_rest(predictions, request, facts, contexts, role_colours(request, facts))


def _colour_the_rest(predictions: list[NodePrediction], request: str, facts: DomainFacts,
                     contexts: Sequence[str], by_role: dict[str, set[str]]) -> list[NodePrediction]:
    whole = whole_structure_colour(request, facts)
    if whole is None or len(contexts) != len(predictions):
        return predictions
    return [_give_whole_colour(prediction, context, whole, by_role, facts)
            for prediction, context in zip(predictions, contexts)]


def _give_whole_colour(prediction: NodePrediction, context: str, whole: tuple[str, set[str]],
                       by_role: dict[str, set[str]], facts: DomainFacts) -> NodePrediction:
    """A node under "make the rest <colour>": kept if its role is kept, left to its own clause if one
    names its role with a colour, else that colour (no change if it has it already)."""
    colour, kept = whole
    role = node_role(context, facts)
    if role in kept:
        return replace(prediction, changed=False)
    if role in by_role:
        return prediction
    if _has_colour(context, colour, facts):
        return replace(prediction, changed=False)
    return _changed_to(prediction, colour, role)


def _has_colour(context: str, colour: str, facts: DomainFacts) -> bool:
    return facts.leaf_color.get(read_leaf_and_sentence(context)[0]) == colour


def _changed_to(prediction: NodePrediction, colour: str, role: str | None) -> NodePrediction:
    """The node changed to an object of that colour in its role (any shape)."""
    return replace(prediction, changed=True, concepts={**prediction.concepts, "color": colour, "affordance": role,
                                                       "shape": None})


# Words between a part and a colour taken from elsewhere that the plain request does not need
# ("the roof should have the same colour as ..." -> "the roof <colour>").
_TRAILING = {"the", "to", "should", "have", "has", "be", "in", "with", "look", "looks", "take", "get", "a", "same"}
_CLAUSE_KEEP = re.compile(r"([,.;!?]|\band\b|\bbut\b|\bplus\b)")
_SOURCE_SPLIT = re.compile(r"\b(?:as|like)\b")
_MATCH_SOURCE_SPLIT = re.compile(r"\b(?:to|with)\b")


def resolve_relative(request: str, context: str, facts: DomainFacts) -> str:
    """A colour taken from another part, made explicit from the structure's colours in the node
    context: "make the roof match the floor" -> "make the roof blue". A clause whose source part
    has not exactly one colour (or names no part) is left as it is."""
    if not facts.colors or not is_relative(request):
        return request
    by_role = summary_by_role(context)
    pieces = _CLAUSE_KEEP.split(request)
    for k, clause in enumerate(pieces):
        possessive = _POSSESSIVE_COLOUR.search(clause)
        if possessive is not None:
            pieces[k] = _resolve_possessive(clause, possessive, by_role, facts)
            continue
        cue = RELATIVE_CUES.search(clause.lower())
        if cue is None:
            continue
        before, after = clause[: cue.start()], clause[cue.end():]
        if not _roles_in(before, facts):  # "same colour for the roof as for the pillars"
            # "match the walls to the floor": the part to change comes first after the verb
            split_at = _MATCH_SOURCE_SPLIT if cue.group(0).startswith("match") else _SOURCE_SPLIT
            parts = split_at.split(after, maxsplit=1)
            if len(parts) == 2:
                before, after = parts
        sources = _roles_in(after, facts)
        colours = {c for role in sources for c in by_role.get(role, ())}
        if len(sources) != 1 or len(colours) != 1 or not _roles_in(before, facts):
            continue
        words = before.split()
        while words and words[-1].lower() in _TRAILING:
            words.pop()
        if cue.group(0).startswith("match") and not clause[: cue.start()].strip():  # "match the walls to ..."
            words.insert(0, "make")
        pieces[k] = " ".join(words) + " " + colours.pop()
    return "".join(pieces)


def _resolve_possessive(clause: str, possessive: re.Match, by_role: dict[str, list[str]],
                        facts: DomainFacts) -> str:
    """"give the floor the roof's colour" -> "give the floor orange", when the owner is one part of
    one colour and the clause names another part."""
    sources = _roles_in(possessive.group(1), facts)
    colours = {c for role in sources for c in by_role.get(role, ())}
    rest = clause[: possessive.start()] + " " + clause[possessive.end():]
    if len(sources) != 1 or len(colours) != 1 or not set(_roles_in(rest, facts)) - set(sources):
        return clause
    before = clause[: possessive.start()]
    before = before.rstrip() + " " if before.strip() else before
    return before + colours.pop() + clause[possessive.end():]


def _roles_in(text: str, facts: DomainFacts) -> list[str]:
    _, mentions = lexicon(facts).find(text)
    return list(dict.fromkeys(m.concept for m in mentions if m.kind == "affordance"))


SIDE_WORDS = {"left": "left", "leftmost": "left", "right": "right", "rightmost": "right"}
_SIDE_CLAUSES = re.compile(r"[,.;!?]|\b(?:and|but|plus|also|while|then|instead)\b")


ROW_NOUNS = frozenset({"row", "rows", "layer", "layers", "level", "levels", "tier", "part"})
ROW_WORDS = {"bottom": ("bottom", "lowest", "lower", "first"), "middle": ("middle", "centre", "center", "second"),
             "top": ("top", "highest", "upper", "uppermost", "last")}


def role_sides(request: str, facts: DomainFacts) -> dict[str, set[str | None]]:
    """Part -> the sides the request names it with, clause by clause (None: a clause names the part
    with no side). A part is a role or, where a clause says "row" or "layer", a row ("row:top"):
    "make the left pillar red" -> {supporting: {left}}."""
    out: dict[str, set[str | None]] = {}
    for clause in _SIDE_CLAUSES.split(request.lower()):
        words = set(tokenize(clause))
        sides = {SIDE_WORDS[t] for t in words if t in SIDE_WORDS}
        parts = set(_roles_in(clause, facts)) | set(_rows_in(clause))
        for part in parts:
            out.setdefault(part, set()).update(sides or {None})
    return out


_EXCEPT = re.compile(r"\b(?:except(?: for)?|apart from|other than|but not|only not|aside from|save for)\s+([^,.;!?]+)")


# A part named right after one of these words is what another part is compared with, not a part to
# change: "not blue like the floor", "the same colour as the roof", "match the pillars".
_COMPARISON_WORDS = frozenset({"like", "as", "than", "match", "matches", "matching", "matched"})
_DETERMINERS = frozenset({"the", "a", "an", "those", "these", "that", "this", "its", "their"})


# The parts a clause's colour is for when it names none: all of them, or all but those kept.
_WHOLE = re.compile(r"\b(?:the rest|everything(?: else)?|anything else|all else|all of it|the others|"
                    r"(?:all )?(?:of )?the other (?:ones|pieces|parts|blocks|bits)|every other (?:one|piece|part|block))\b")


def whole_structure_colour(request: str, facts: DomainFacts) -> tuple[str, set[str]] | None:
    """(colour, kept roles) when a clause gives one colour to "everything" or "the rest" and names
    no part: "keep the pillars and make the rest green" -> ("green", {supporting}). Kept are the
    parts the request excepts and those it names in clauses without a colour."""
    colour, kept = None, set(excepted_roles(request, facts))
    for clause in _SIDE_CLAUSES.split(request.lower()):
        wanted = request_mentions(clause, facts)["color"]
        unexcepted = _EXCEPT.sub(" ", clause)
        if _WHOLE.search(unexcepted) and len(wanted) == 1 and not _roles_in(unexcepted, facts):
            colour = next(iter(wanted))
        elif not wanted:
            kept.update(_roles_in(clause, facts))
    return None if colour is None else (colour, kept)


def node_role(context: str, facts: DomainFacts) -> str | None:
    """The role of a node: the one its demonstration sentence names (its object's own role first),
    else its object's."""
    leaf, sentence = read_leaf_and_sentence(context)
    own = facts.leaf_affordance(leaf) if leaf in facts.leaves else None
    roles = _roles_in(sentence, facts)
    if own in roles or not roles:
        return own
    return roles[0]


def compared_roles(request: str, facts: DomainFacts) -> set[str]:
    """Roles a request names only as what something is compared with, when it names another role
    to change: "the supports should be wooden, not blue like the floor" -> {flooring}."""
    compared: set[str] = set()
    targets: set[str] = set()
    tokens, mentions = lexicon(facts).find(request.lower())
    for mention in mentions:
        if mention.kind != "affordance":
            continue
        k = mention.start - 1
        while k >= 0 and tokens[k] in _DETERMINERS:
            k -= 1
        # "as well as the roof" joins a part, it does not compare with it
        comparison = k >= 0 and tokens[k] in _COMPARISON_WORDS and not (
            tokens[k] == "as" and k >= 1 and tokens[k - 1] == "well")
        if comparison and tokens[k].startswith("match") and not targets:
            comparison = False  # "match the walls to the floor": the walls are what changes
        if k >= 0 and tokens[k] in ("to", "with") and any(t.startswith("match") for t in tokens[:k]):
            comparison = True
        (compared if comparison else targets).add(mention.concept)
    return compared - targets if targets - compared else set()


_KEEP = re.compile(r"\b(?:keep|leave|don't touch|do not touch|untouched|unchanged|as it is|as they are|alone|"
                   r"stays?|remains?)\b")
_PRONOUN = re.compile(r"\b(?:it|them|they|those|these)\b")


def kept_roles(request: str, facts: DomainFacts) -> set[str]:
    """Roles a clause says to keep, with no colour for them: "leave the roof and the floor; the
    pillars become green" -> {sheltering, flooring}. Not when a later clause gives "it" or "them" a
    colour ("keep the roof but make it red")."""
    kept: set[str] = set()
    clauses = CLAUSES.split(request.lower())
    for clause in clauses:
        if _KEEP.search(clause) and not request_mentions(clause, facts)["color"]:
            unexcepted = _EXCEPT.sub(" ", clause)
            kept.update(_roles_in(unexcepted, facts))
            excepted = {r for m in _EXCEPT.finditer(clause) for r in _roles_in(m.group(1), facts)}
            if excepted and _WHOLE.search(unexcepted):  # "keep everything except the floor": all but the floor
                kept.update(set(facts.affordances) - excepted)
    if kept and any(_PRONOUN.search(c) and request_mentions(c, facts)["color"] and not _roles_in(c, facts)
                    for c in clauses):
        return set()
    return kept


_WHOLE_BUT = re.compile(r"\b(everything|anything|all of it|all|every (?:part|piece|block|one)) but\b(?! not)",
                        re.IGNORECASE)


def but_as_except(request: str) -> str:
    """"everything but the roof" -> "everything except the roof": this "but" excepts, it does not
    begin a clause."""
    return _WHOLE_BUT.sub(r"\1 except", request)


def excepted_roles(request: str, facts: DomainFacts) -> set[str]:
    """Roles a request leaves out by name ("everything red except the roof" -> {sheltering}); not
    those excepted from what is kept ("keep everything except the floor": the floor changes)."""
    out: set[str] = set()
    for sentence in re.split(r"[.;!?]", but_as_except(request).lower()):
        for match in _EXCEPT.finditer(sentence):
            if not _KEEP.search(sentence[: match.start()]):
                out.update(_roles_in(match.group(1), facts))
    return out


def role_colours(request: str, facts: DomainFacts) -> dict[str, set[str]]:
    """Role (or row, "row:bottom") -> the wanted colours said in the clauses that name it ("wooden
    floor and a yellow roof" -> flooring: {wood}, sheltering: {yellow}); parts said with no colour
    are absent."""
    out: dict[str, set[str]] = {}
    for clause in _SIDE_CLAUSES.split(request.lower()):
        parts = _roles_in(clause, facts) + _rows_in(clause)
        colours = request_mentions(clause, facts)["color"]
        for part in parts if colours else ():
            out.setdefault(part, set()).update(colours)
    return out


def _rows_in(clause: str) -> list[str]:
    """Rows a clause names: "the bottom row" -> ["row:bottom"] (only with a word such as "row")."""
    words = set(tokenize(clause))
    if not words & ROW_NOUNS:
        return []
    return [f"row:{row}" for row, names in ROW_WORDS.items() if words & set(names)]


def _said_with_its_part(prediction: NodePrediction, context: str, sides: dict[str, set[str | None]],
                        by_role: dict[str, set[str]], spared: set[str], facts: DomainFacts) -> NodePrediction:
    """A node the classifier left as it was, whose part a clause names with one colour ("the left
    support wooden"), on the side named, takes that colour."""
    role = node_role(context, facts)
    place = read_place(context)
    colours = by_role.get(role or "") or (by_role.get(f"row:{place.row}") if place else None) or set()
    if role is None or role in spared or len(colours) != 1:
        return prediction
    colour = next(iter(colours))
    as_part = replace(prediction, concepts={**prediction.concepts, "affordance": role})
    if not _in_a_named_place(as_part, context, sides, facts) or _has_colour(context, colour, facts):
        return prediction
    return _changed_to(prediction, colour, role)


def _in_a_named_place(prediction: NodePrediction, context: str, sides: dict[str, set[str | None]],
                      facts: DomainFacts) -> bool:
    """On a side the request names for the node's part, and in a row it names, if it names rows
    and not the node's part ("the upper row green" leaves the pillars)."""
    place = read_place(context)
    if not _on_a_named_side(prediction, place, sides):
        return False
    rows = {part.removeprefix("row:") for part in sides if part.startswith("row:")}
    roles = {prediction.concepts.get("affordance"), node_role(context, facts)}
    if place is None or not rows or roles & set(sides):
        return True
    return place.row in rows


def _on_a_named_side(prediction: NodePrediction, place: NodePlace | None,
                     sides: dict[str, set[str | None]]) -> bool:
    """False when every clause that names the node's role (or row) names a side the node is not on."""
    if place is None:
        return True
    for part in (prediction.concepts.get("affordance"), f"row:{place.row}"):
        named = sides.get(part) if part else None
        if named and None not in named and place.side not in named:
            return False
    return True
