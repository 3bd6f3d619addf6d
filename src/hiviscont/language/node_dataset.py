"""Synthetic training data for the node classifier: demonstrated houses, requests, node labels.

Each example is one node of a demonstrated structure paired with a request: the node context
(the demonstrated object's name and the sentence said with it), the request, whether the request
changes the node, and for a changed node the concepts per type (color, affordance, shape; None =
not mentioned). A node changes exactly when its demonstrated object does not satisfy what the
request asks of it, so "a green roof" leaves an already green roof alone.

Variety comes from templates, synonyms for roles, colours and objects, informal speech (no
punctuation, fillers), direct replacements, indirect requests by role, shape-only changes,
several changes at once, distractor clauses and requests that change nothing.
"""

from __future__ import annotations

import random
from dataclasses import asdict, dataclass

from hiviscont.language.mentions import lexicon
from hiviscont.language.node_context import NodePlace, compose, places_from_layout, structure_summary
from hiviscont.language.vocabulary import DomainFacts, tokenize, words

ROLE_WORDS = {
    "flooring": ["floor", "base", "foundation", "bottom", "ground floor", "floor tile", "bottom row", "platform",
                 "floor piece", "footing"],
    "supporting": ["pillar", "column", "wall", "support", "post", "leg", "side wall", "upright", "support piece",
                   "standing piece"],
    "sheltering": ["roof", "top", "cover", "rooftop", "roof piece", "roofing", "shelter", "top piece"],
}
ROLE_PLURALS = {"foundation": "foundation", "bottom": "bottom", "ground floor": "ground floor",
                "bottom row": "bottom row", "roofing": "roofing", "top": "top", "shelter": "shelter"}
PURPOSES = {
    "flooring": ["because it is good for flooring", "it makes a nice floor", "so there is something to stand on",
                 "because it is flat and good as a base", "for the flooring"],
    "supporting": ["it holds up the roof", "to support the roof", "because it can hold things up",
                   "it supports the top", "so the roof has something to rest on", "because it is good for supporting"],
    "sheltering": ["because it can shelter", "it covers the house", "it keeps the rain out",
                   "because it is good for sheltering", "to cover everything"],
}
COLOR_SAY = {"blue": ["blue"], "green": ["green"], "orange": ["orange"], "red": ["red"],
             "wood": ["wood", "wooden", "wooden", "natural wood"], "yellow": ["yellow"]}
SHAPE_SAY = {
    "curve_block": ["curve block", "curved block", "curve block", "arch"],
    "square_block": ["square block", "cube", "square block"],
    "square_tile": ["square tile", "flat square tile", "square tile"],
    "short_rectangular_block": ["short rectangular block", "rectangular block", "short block", "short rectangular block"],
    "short_rectangular_tile": ["short rectangular tile", "short tile", "short rectangular tile"],
    "long_rectangular_tile": ["long rectangular tile", "long tile", "long rectangular tile", "long plank"],
}
SHAPE_PLURAL = {"arch": "arches", "cube": "cubes", "long plank": "long planks"}
GENERIC = ["block", "piece", "one", "tile", "thing"]
FILLERS = ["um", "uh", "so", "okay", "like", "well", "alright", "hmm"]
SIDES = ["left", "right"]

NO_CHANGE_REQUESTS = [
    "Build the house again exactly like I showed you.", "Build the same house.", "Can you make it again?",
    "Do it one more time.", "Repeat the structure.", "Make me the same thing.", "Copy what I built.",
    "build it again", "please rebuild what i just showed you", "Now you build it.", "Make the same house please.",
    "Recreate the house I made.", "do exactly what i did", "Build that house for me.", "Same again please.",
    "can you build the house", "Your turn, build it just like mine.", "Build the house I demonstrated.",
    "Rebuild it the same way.", "I want the very same house.", "Build an identical house.",
]
COLOR_REQUESTS = [
    "Build me a house with {a} {c} {r}.", "Now make the house with {a} {c} {r}.",
    "I want the same house but with {c} {rs}.", "Build the same house but with {c} {rs}.",
    "can you build it with {a} {c} {r}", "make the {r} {c}", "Change the {r} to {c}.",
    "I'd like the {rs} to be {c}.", "paint the {r} {c}", "{c} {r} please", "same thing but the {r} should be {c}",
    "Keep everything else, just make the {r} {c}.", "let's do {a} {c} {r} this time",
    "Build a house with {a} {c} {r}.", "Please build a house with {c} {rs}.", "This time use {c} for the {r}.",
    "make it with {a} {c} {r} instead", "How about {a} {c} {r}?", "Give the house {a} {c} {r}.",
    "I want {c} {rs} now.", "The {r} should be {c} this time.", "Could you build it again with {c} {rs}?",
    "build the house but the {r} is {c}", "use {c} pieces for the {r}", "Make the {r} out of {c} pieces.",
    "Can I get a house with {a} {c} {r}?", "I would like a house that has {a} {c} {r}.",
    "Let's try {c} {rs} this time.", "Same structure, {c} {r}.", "Switch the {r} to {c}.",
    "Do the house again, only the {r} is {c} now.", "What about making the {r} {c}?",
    "Build it but give it {a} {c} {r}.", "Go with {a} {c} {r}.", "Turn the {r} {c}.",
    "Now I need {a} {c} {r} on the house.", "A house whose {r} is {c}, please.",
    "Could you make {a} {c} {r} version?", "Build another one with {c} {rs}.",
]
PREFIXES = ["", "", "", "", "okay ", "now ", "robot, ", "alright so ", "hey ", "next ", "so ", "ok robot "]
SUFFIXES = ["", "", "", "", " please", " thanks", " for me", " now", " this time", " if you can"]
MULTI_JOIN = [" and ", ", and ", " plus ", " with ", " and also "]
REPLACE_REQUESTS = [
    "Replace the {ref} with the {tgt}.", "Replace the {ref} with {tgts}.", "Swap the {ref} for {tgts}.",
    "Use {tgts} instead of the {ref}.", "Instead of the {ref}, use {tgts}.", "put {tgts} where the {ref} were",
    "change the {ref} into {tgts}", "Take out the {ref} and use {tgts}.", "I want {tgts} in place of the {ref}.",
    "exchange the {ref} for {tgts}", "Build it again but with {tgts} instead of {ref}.",
    "the {ref} should be {tgts}", "Same house, but replace the {ref} by {tgts}.",
    "Get rid of the {ref} and put {tgts} there.", "Where the {ref} were, use {tgts}.",
    "Substitute {tgts} for the {ref}.", "Trade the {ref} for {tgts}.", "Switch the {ref} to {tgts}.",
    "Rather than the {ref}, I want {tgts}.", "Use the {tgt} in place of the {ref}.",
]
SHAPE_REQUESTS = [
    "Use {tgts} for the {rs}.", "Make the {rs} out of {tgts}.", "I want {tgts} for the {r} instead.",
    "build it with {tgts} as the {rs}", "The {rs} should be {tgts} this time.", "Change the {rs} to {tgts}.",
]
KEEP_CLAUSES = ["keep the {r} the same", "leave the {rs} as they are", "the {r} stays as it is",
                "don't change the {r}", "the {r} can stay"]

# Request kinds and how often each is sampled.
REQUEST_KINDS = {"none": 9, "color": 24, "replace": 15, "shape": 5, "mixed": 8, "negation": 10, "attribute": 8,
                 "position": 12, "relative": 7, "combined": 10}
# Elliptic sentences for a piece like the one before ("same again, to the left").
ELLIPTIC_AGAIN = ["Same again.", "same again, to the {d}", "one more of those", "And again.", "this one too",
                  "the same thing on the {d}", "another of those, {d} side", "ditto", "and a copy of that one",
                  "one more just like it", "same piece over on the {d}", "again the same"]
# Sentences that say only what a piece does, not what it is.
ROLE_ONLY = {
    "flooring": ["This is what everything stands on.", "this goes underneath everything", "that's the ground part",
                 "This lies flat at the bottom.", "everything else sits on this one", "this one is to stand on"],
    "supporting": ["This holds the roof up.", "this keeps the top from falling", "that one carries the roof",
                   "This stands up between the bottom and the top.", "this one props things up",
                   "it bears the weight of the roof"],
    "sheltering": ["This covers it all.", "this goes on top to keep the rain out", "that one shelters the house",
                   "This closes it off at the top.", "this one keeps the weather off", "it goes over everything"],
}
# How people name a row of the structure (bottom first) and a place in a row.
ROW_SAY = {
    "bottom": ["bottom row", "lowest row", "bottom layer", "first row", "row at the bottom", "lower row",
               "bottom part", "lowest layer", "bottom level"],
    "middle": ["middle row", "middle layer", "second row", "row in the middle", "middle part", "middle level",
               "centre row"],
    "top": ["top row", "upper row", "highest row", "top layer", "last row", "upper part", "row at the top",
            "top level", "uppermost row"],
}
SIDE_SAY = {"left": ["left", "leftmost", "left hand"], "right": ["right", "rightmost", "right hand"],
            "centre": ["middle", "centre", "center"]}
NEGATION_FORMS = [
    "{a} {c} {r}, not {n}", "make the {r} {c}, not {n}", "I don't want {a} {n} {r}, make it {c}",
    "no {n} {rs} this time, {c} ones", "the {r} should not be {n}, use {c}", "{c}, not {n}, for the {r}",
    "don't use {n} for the {r}, {c} please", "{c} {rs} and no {n}", "not {n} but {c} for the {r}",
    "the {r} in {c}, definitely not {n}", "I said {c} {r} not {n}", "change the {r} to {c} and never {n}",
    "{a} {c} {r} instead, no {n} at all", "don't make the {r} {n}, make it {c}",
]
EXCEPT_FORMS = [
    "make everything {c} except the {r}", "all of it {c} apart from the {r}", "paint every part {c} but not the {r}",
    "everything in {c} except for the {rs}", "all the pieces {c}, only not the {r}",
    "use {c} for every part other than the {r}",
]
ATTRIBUTE_FORMS = [
    "swap the {o} pieces for {c} ones", "replace every {o} one with a {c} one", "make all the {o} parts {c}",
    "everything that is {o} should be {c}", "turn the {o} blocks {c}", "the {o} ones become {c}",
    "change whatever is {o} to {c}", "where there is {o}, put {c}", "all {o} pieces go {c}",
    "exchange anything {o} for {c}", "use {c} wherever you used {o}", "the {o} stuff should be {c} now",
    "I want {c} in place of all the {o}", "get rid of the {o}, use {c} instead",
]
POSITION_FORMS = [
    "make the {p} {c}", "the {p} should be {c}", "I want the {p} in {c}", "use {c} for the {p}",
    "change the {p} to {c}", "paint the {p} {c}", "{c} for the {p} please", "give the {p} a {c} colour",
    "the pieces in the {p} should be {c}", "only the {p} changes, make it {c}",
]
RELATIVE_FORMS = [
    "make the {r1} match the {r2}", "the {r1} should be the same colour as the {r2}", "paint the {r1} like the {r2}",
    "give the {r1} the colour of the {r2}", "{r1} in the same colour as the {r2}", "colour the {r1} to match the {r2}",
    "I want the {r1} to match the {r2}", "same colour for the {r1} as for the {r2}", "the {r1} matching the {r2}",
    "let the {r1} take the colour of the {r2}", "make the {r1} look like the {r2}, colour wise",
    "the {r1} should have the same colour as the {r2}",
]


@dataclass(frozen=True)
class NodeExample:
    context: str
    request: str
    changed: bool
    color: str | None
    affordance: str | None
    shape: str | None


@dataclass
class _Node:
    leaf: str
    role: str  # affordance
    side: str | None  # the side its sentence says, if any
    description: str
    place: NodePlace | None = None  # its row and side in the layout


def _plural(word: str) -> str:
    if word in ROLE_PLURALS:
        return ROLE_PLURALS[word]
    if word in SHAPE_PLURAL:
        return SHAPE_PLURAL[word]
    if word.endswith(("s", "x", "ch", "sh")):
        return word + "es"
    return word + "s"


def _article(word: str) -> str:
    return "an" if word[:1] in "aeiou" else "a"


class HouseGenerator:
    """Samples demonstrated houses and requests over the house domain."""

    def __init__(self, facts: DomainFacts, seed: int) -> None:
        self.facts = facts
        self.rng = random.Random(seed)
        self.by_role: dict[str, list[str]] = {}
        for leaf in facts.leaves:
            self.by_role.setdefault(facts.leaf_affordance(leaf), []).append(leaf)
        self.relative_source: str | None = None  # the role the last relative request took its colour from
        self.shapes_by_role: dict[str, list[str]] = {}
        for shape, affordance in facts.shapes.items():
            self.shapes_by_role.setdefault(affordance, []).append(shape)

    # --- speech -----------------------------------------------------------------------------
    def object_phrase(self, leaf: str, style: str | None = None) -> str:
        color, shape = self.facts.leaf_color[leaf], self.facts.leaf_shape[leaf]
        style = style or self.rng.choices(["full", "full", "full", "color", "shape"], k=1)[0]
        c, s = self.rng.choice(COLOR_SAY[color]), self.rng.choice(SHAPE_SAY[shape])
        if style == "full":
            return f"{c} {s}"
        if style == "color":
            return f"{c} {self.rng.choice(GENERIC[:3])}"
        return s

    def describe(self, leaf: str, role: str, side: str | None, first: bool, role_again: bool,
                 place_side: str | None = None) -> str:
        """A demonstration sentence; `side` is the side it says, `place_side` the node's side in its
        row (an elliptic "same again, to the left" may say it)."""
        rng = self.rng
        r = rng.choice(ROLE_WORDS[role])
        o = self.object_phrase(leaf)
        c = rng.choice(COLOR_SAY[self.facts.leaf_color[leaf]])
        a = _article(o)
        purpose = rng.choice(PURPOSES[role])
        s = f"{side} " if side else ""
        if role_again and rng.random() < 0.45:
            templates = ["Another {o}.", "And one more {o}.", "a second {o}", "Then another {o} next to it.",
                         "Second {c} {r}.", "and the other {c} {r}", "One more {o} to finish the {r}.",
                         "The same {o} again.", "and another one",
                         *(t for t in ELLIPTIC_AGAIN if place_side in SIDES or "{d}" not in t)]
        elif rng.random() < 0.12:
            templates = ROLE_ONLY[role]
        else:
            templates = [
                "I start the {r} with {a} {o} {p}.", "{A} {o} for the {r}.", "This {o} is {ra} {s}{r}, {p}.",
                "The {r} is made of {a} {o}.", "Then {a} {o} for the {r}.", "{A} {o} is the {s}{r}.",
                "Here goes the {s}{r}, {a} {o} {p}.", "On the {side2} I put {a} {o} as {ra} {r} {p}.",
                "This is the {r}, I build it with the {o} {p}.", "{o} for the {r}",
                "I use {a} {o} as the {s}{r}.", "{A} {o} stands here as {ra} {r}.",
                "For the {r} I use {a} {o}.", "{A} {o} as {ra} {r}.", "The {o} makes the {r}.",
                "Next {a} {o}, that's the {s}{r}.", "I put {a} {o} down for the {r}.",
                "{o} standing up as {ra} {r}", "The {s}{r} is {a} {o}, {p}.", "this {o} goes here {p}",
            ]
        if role == "sheltering":
            templates = templates + ["{o} on top for the {r}", "and {a} {o} on top as the {r}"]
        elif role == "flooring":
            templates = templates + ["{o} at the bottom for the {r}", "{A} {o} on the table as the {r}"]
        else:
            templates = templates + ["{A} {o} standing on the floor as {ra} {r}", "{o} between the floor and the roof"]
        template = rng.choice(templates)
        # an unsided node's sentence names no side: "on the left" would make it answer to "the left pillar"
        text = template.format(o=o, r=r, c=c, a=a, A=a.capitalize(), p=purpose, ra=_article(r), s=s,
                               side2=side or rng.choice(["table", "mat"]), d=side or place_side)
        if side and side not in tokenize(text):
            # every node is classified from its own context alone: a sided node whose sentence does
            # not say its side could not be told from its twin ("make the right pillar red")
            text = rng.choice([f"On the {side} {text[:1].lower() + text[1:]}", f"{text.rstrip('.')} on the {side}."])
        return self.informal(text)

    def informal(self, text: str) -> str:
        rng = self.rng
        if rng.random() < 0.3:
            text = text.lower().replace(".", "").replace(",", "").replace("?", "").replace("!", "")
        if rng.random() < 0.2:
            tokens = text.split()
            tokens.insert(rng.randrange(len(tokens) + 1), rng.choice(FILLERS))
            text = " ".join(tokens)
        return text[:1].upper() + text[1:] if rng.random() < 0.5 else text

    # --- houses ------------------------------------------------------------------------------
    def house(self) -> list[_Node]:
        rng = self.rng
        counts = {"flooring": rng.choice([1, 2, 2, 2, 3]), "supporting": rng.choice([1, 2, 2, 2, 3]),
                  # a structure without a roof has two rows: its "top row" is the supports
                  "sheltering": rng.choice([0, 1, 1, 1, 2, 2, 2, 2, 2, 2])}
        pieces: list[tuple[str, str, int, int]] = []  # leaf, role, row, index in the row
        for row, role in enumerate(("flooring", "supporting", "sheltering")):
            leaf = rng.choice(self.by_role[role])
            for k in range(counts[role]):
                if k and rng.random() < 0.15:  # a role built from mixed pieces
                    leaf = rng.choice(self.by_role[role])
                pieces.append((leaf, role, row, k))
        places = places_from_layout([row for _, _, row, _ in pieces])
        # a row's sentences say their sides together or not at all
        sided_rows = {row for row in range(3) if counts[("flooring", "supporting", "sheltering")[row]] == 2
                      and rng.random() < 0.35}
        nodes: list[_Node] = []
        for (leaf, role, row, k), place in zip(pieces, places):
            side = place.side if row in sided_rows and place.side in SIDES else None
            nodes.append(_Node(leaf, role, side, self.describe(leaf, role, side, k == 0, k > 0, place.side), place))
        return nodes

    def context(self, node: _Node, summary: str) -> str:
        # Sometimes the object's name is unknown (the learner did not recognise it), but only when
        # the sentence still names the node's role: "an object. Then another red block next to it."
        # says nothing a request could refer to, and its label would be noise.
        _, mentions = lexicon(self.facts).find(node.description)
        informative = any(m.kind == "affordance" for m in mentions)
        name = words(node.leaf) if not informative or self.rng.random() > 0.05 else "an object"
        return compose(name, node.description, node.place, summary)

    # --- requests -----------------------------------------------------------------------------
    def sample(self) -> list[NodeExample]:
        nodes = self.house()
        kinds = list(REQUEST_KINDS)
        kind = self.rng.choices(kinds, weights=[REQUEST_KINDS[k] for k in kinds])[0]
        request, targets = getattr(self, f"request_{kind}")(nodes)
        request = self.rng.choice(PREFIXES) + request.rstrip(".") + self.rng.choice(SUFFIXES) + "."
        request = self.informal(request)
        summary = structure_summary([n.leaf for n in nodes], self.facts)
        examples = []
        for index, node in enumerate(nodes):
            target = targets.get(index)
            changed = target is not None and not self.satisfies(node.leaf, target)
            color, shape = (target or {}).get("color"), (target or {}).get("shape")
            examples.append(NodeExample(self.context(node, summary), request, changed, color if changed else None,
                                        node.role if changed else None, shape if changed else None))
        return examples

    def satisfies(self, leaf: str, target: dict) -> bool:
        color, shape = target.get("color"), target.get("shape")
        return ((color is None or self.facts.leaf_color[leaf] == color)
                and (shape is None or self.facts.leaf_shape[leaf] == shape))

    def role_nodes(self, nodes: list[_Node], role: str, side: str | None = None) -> list[int]:
        return [i for i, n in enumerate(nodes) if n.role == role and (side is None or n.place.side == side)]

    def colour_of(self, nodes: list[_Node], indices: list[int]) -> str | None:
        """The one colour the given nodes share, or None."""
        colours = {self.facts.leaf_color[nodes[i].leaf] for i in indices}
        return colours.pop() if len(colours) == 1 else None

    def roles_present(self, nodes: list[_Node]) -> list[str]:
        return [r for r in ("flooring", "supporting", "sheltering") if self.role_nodes(nodes, r)]

    def request_none(self, nodes):
        rng = self.rng
        if rng.random() < 0.25:  # names a colour the role already has: still no change
            node = rng.choice(nodes)
            r = rng.choice(ROLE_WORDS[node.role])
            c = rng.choice(COLOR_SAY[self.facts.leaf_color[node.leaf]])
            roles = self.role_nodes(nodes, node.role)
            if all(self.facts.leaf_color[nodes[i].leaf] == self.facts.leaf_color[node.leaf] for i in roles):
                template = rng.choice(COLOR_REQUESTS)
                return template.format(a=_article(c), c=c, r=r, rs=_plural(r)), {}
        return rng.choice(NO_CHANGE_REQUESTS), {}

    def color_clause(self, nodes, role, exclude_colors=()):
        rng = self.rng
        current = {self.facts.leaf_color[nodes[i].leaf] for i in self.role_nodes(nodes, role)}
        options = [c for c in self.facts.colors if c not in exclude_colors]
        if rng.random() < 0.85:
            options = [c for c in options if c not in current] or options
        color = rng.choice(options)
        side = None
        sided = [n.place.side for n in nodes if n.role == role and n.place.side in SIDES]
        if sided and rng.random() < 0.3:
            side = rng.choice(sided)
        r = rng.choice(ROLE_WORDS[role])
        return color, side, r

    def request_color(self, nodes, roles=None):
        rng = self.rng
        present = self.roles_present(nodes)
        roles = roles or rng.sample(present, k=min(len(present), rng.choice([1, 1, 1, 2, 2, 3])))
        clauses, targets = [], {}
        for n, role in enumerate(roles):
            color, side, r = self.color_clause(nodes, role)
            c = rng.choice(COLOR_SAY[color])
            for i in self.role_nodes(nodes, role, side):
                targets[i] = {"color": color}
            rword = f"{side} {r}" if side else r
            plural = rword if side else _plural(r)
            if n == 0:
                if side:
                    template = rng.choice(["Make the {r} {c}.", "I want the {r} to be {c}.", "Change the {r} to {c}.",
                                           "Build it with {a} {c} {r}.", "the {r} should be {c}"])
                else:
                    template = rng.choice(COLOR_REQUESTS)
                clauses.append(template.format(a=_article(c), c=c, r=rword, rs=plural).rstrip(".?"))
            else:
                form = rng.choice(["{a} {c} {r}", "{c} {rs}", "make the {r} {c}", "the {r} {c}"])
                clauses.append(form.format(a=_article(c), c=c, r=rword, rs=plural))
        text = clauses[0]
        for clause in clauses[1:]:
            text += rng.choice(MULTI_JOIN) + clause
        untouched = [r for r in self.roles_present(nodes) if r not in roles]
        if untouched and rng.random() < 0.25:
            r = rng.choice(ROLE_WORDS[rng.choice(untouched)])
            keep = rng.choice(KEEP_CLAUSES).format(r=r, rs=_plural(r))
            text = rng.choice([f"{text}, but {keep}", f"{keep.capitalize()} but {text[:1].lower() + text[1:]}"])
        return text + ".", targets

    def reference_phrase(self, nodes, role) -> tuple[str, list[int]]:
        """A way to refer to the nodes of a role: by object name, colour, shape or role."""
        rng = self.rng
        indices = self.role_nodes(nodes, role)
        leaf = nodes[indices[0]].leaf
        style = rng.choice(["full", "full", "color", "shape", "role", "role_color"])
        color, shape = self.facts.leaf_color[leaf], self.facts.leaf_shape[leaf]
        c, s = rng.choice(COLOR_SAY[color]), rng.choice(SHAPE_SAY[shape])
        r = rng.choice(ROLE_WORDS[role])
        if style == "full":
            phrase, match = f"{c} {_plural(s)}", [i for i in indices if nodes[i].leaf == leaf]
        elif style == "color":
            phrase = f"{c} {_plural(rng.choice(['block', 'piece', 'one']))}"
            match = [i for i, n in enumerate(nodes) if self.facts.leaf_color[n.leaf] == color and n.role == role]
            if any(self.facts.leaf_color[n.leaf] == color and n.role != role for n in nodes):
                phrase, match = f"{c} {_plural(r)}", [i for i in indices if self.facts.leaf_color[nodes[i].leaf] == color]
        elif style == "shape":
            phrase, match = _plural(s), [i for i in indices if self.facts.leaf_shape[nodes[i].leaf] == shape]
            if any(self.facts.leaf_shape[n.leaf] == shape and n.role != role for n in nodes):
                phrase = f"{_plural(s)} of the {r}"
        elif style == "role":
            phrase, match = _plural(r), indices
        else:
            phrase, match = f"{c} {_plural(r)}", [i for i in indices if self.facts.leaf_color[nodes[i].leaf] == color]
        return phrase, match

    def target_phrase(self, role, exclude_leaf) -> tuple[str, dict]:
        rng = self.rng
        options = [l for l in self.by_role[role] if l != exclude_leaf]
        leaf = rng.choice(options)
        color, shape = self.facts.leaf_color[leaf], self.facts.leaf_shape[leaf]
        c, s = rng.choice(COLOR_SAY[color]), rng.choice(SHAPE_SAY[shape])
        if rng.random() < 0.7:
            return (f"{c} {s}", f"{c} {_plural(s)}"), {"color": color, "shape": shape}
        g = rng.choice(["ones", "pieces", "blocks"])
        exclude_color = self.facts.leaf_color[exclude_leaf]
        color = rng.choice([x for x in self.facts.colors if x != exclude_color])
        c = rng.choice(COLOR_SAY[color])
        return (f"{c} {g}", f"{c} {g}"), {"color": color}

    def request_replace(self, nodes, roles=None):
        rng = self.rng
        roles = roles or [rng.choice(self.roles_present(nodes))]
        clauses, targets = [], {}
        for role in roles:
            ref, match = self.reference_phrase(nodes, role)
            (tgt, tgts), target = self.target_phrase(role, nodes[match[0]].leaf if match else nodes[0].leaf)
            template = rng.choice(REPLACE_REQUESTS)
            clauses.append(template.format(ref=ref, tgt=tgt, tgts=tgts).rstrip("."))
            for i in match:
                targets[i] = target
        text = clauses[0]
        for clause in clauses[1:]:
            text += rng.choice([" and ", ", and ", ". Also "]) + clause[:1].lower() + clause[1:]
        return text + ".", targets

    def request_shape(self, nodes):
        rng = self.rng
        role = rng.choice(["flooring", "supporting"])
        current = {self.facts.leaf_shape[nodes[i].leaf] for i in self.role_nodes(nodes, role)}
        shapes = [s for s in self.shapes_by_role[role] if s not in current] or self.shapes_by_role[role]
        shape = rng.choice(shapes)
        r = rng.choice(ROLE_WORDS[role])
        tgts = _plural(rng.choice(SHAPE_SAY[shape]))
        template = rng.choice(SHAPE_REQUESTS)
        return template.format(tgts=tgts, r=r, rs=_plural(r)), {i: {"shape": shape} for i in self.role_nodes(nodes, role)}

    def request_mixed(self, nodes):
        rng = self.rng
        first, second = rng.sample(self.roles_present(nodes), k=2)
        text1, targets1 = self.request_replace(nodes, [first])
        text2, targets2 = self.request_color(nodes, [second])
        text2 = text2[:1].lower() + text2[1:]
        return f"{text1.rstrip('.')} and {text2}", {**targets1, **targets2}

    # --- requests of the kinds a lexicon cannot parse ----------------------------------------
    def other_colour(self, exclude: set[str]) -> str:
        return self.rng.choice([c for c in self.facts.colors if c not in exclude] or list(self.facts.colors))

    def say_colour(self, colour: str) -> str:
        return self.rng.choice(COLOR_SAY[colour])

    def request_negation(self, nodes):
        rng = self.rng
        if rng.random() < 0.25:  # everything but one role
            present = self.roles_present(nodes)
            spared = rng.choice(present)
            colour = self.other_colour(set())
            r = rng.choice(ROLE_WORDS[spared])
            text = rng.choice(EXCEPT_FORMS).format(c=self.say_colour(colour), r=r, rs=_plural(r))
            return text + ".", {i: {"color": colour} for i, n in enumerate(nodes) if n.role != spared}
        role = rng.choice(self.roles_present(nodes))
        indices = self.role_nodes(nodes, role)
        current = {self.facts.leaf_color[nodes[i].leaf] for i in indices}
        colour = self.other_colour(current)
        # the unwanted colour: often one the structure has, so that it cannot be read as a target
        present = {self.facts.leaf_color[n.leaf] for n in nodes} - {colour}
        unwanted = rng.choice(sorted(present)) if present and rng.random() < 0.7 else self.other_colour({colour})
        c, n = self.say_colour(colour), self.say_colour(unwanted)
        r = rng.choice(ROLE_WORDS[role])
        text = rng.choice(NEGATION_FORMS).format(a=_article(c), c=c, n=n, r=r, rs=_plural(r))
        return text + ".", {i: {"color": colour} for i in indices}

    def request_attribute(self, nodes):
        """Parts named by what they look like now: "swap the green pieces for yellow ones"."""
        rng = self.rng
        colours = sorted({self.facts.leaf_color[n.leaf] for n in nodes})
        old = rng.choice(colours)
        new = self.other_colour({old})
        text = rng.choice(ATTRIBUTE_FORMS).format(o=self.say_colour(old), c=self.say_colour(new))
        return text + ".", {i: {"color": new} for i, n in enumerate(nodes) if self.facts.leaf_color[n.leaf] == old}

    def position_phrase(self, nodes) -> tuple[str, list[int]]:
        """A way to name nodes by where they are: a row, a place in a row, or a role's side."""
        rng = self.rng
        rows = sorted({n.place.row for n in nodes}, key=["bottom", "middle", "top", "only"].index)
        row = rng.choice(rows)
        in_row = [i for i, n in enumerate(nodes) if n.place.row == row]
        sides = sorted({nodes[i].place.side for i in in_row if nodes[i].place.side != "alone"})
        say_row = rng.choice(ROW_SAY.get(row, ["row"]))
        if sides and rng.random() < 0.45:
            side = rng.choice(sides)
            chosen = [i for i in in_row if nodes[i].place.side == side]
            word = rng.choice(SIDE_SAY[side])
            role = nodes[chosen[0]].role
            r = rng.choice(ROLE_WORDS[role])
            form = rng.choice(["{w} {r}", "{r} on the {w}", "{w} piece of the {row}", "{w} one in the {row}",
                               "{w} {r} of the {row}"])
            if word.endswith("most") and "on the" in form:
                form = "{w} {r}"
            return form.format(w=word, r=r, row=say_row), chosen
        return say_row, in_row

    def request_position(self, nodes):
        rng = self.rng
        phrase, chosen = self.position_phrase(nodes)
        current = {self.facts.leaf_color[nodes[i].leaf] for i in chosen}
        colour = self.other_colour(current)
        text = rng.choice(POSITION_FORMS).format(p=phrase, c=self.say_colour(colour))
        return text + ".", {i: {"color": colour} for i in chosen}

    def request_relative(self, nodes):
        """A colour taken from another part: "make the roof match the floor"."""
        rng = self.rng
        present = self.roles_present(nodes)
        single = [r for r in present if self.colour_of(nodes, self.role_nodes(nodes, r))]
        if not single or len(present) < 2:
            return self.request_color(nodes)
        source = rng.choice(single)
        self.relative_source = source
        colour = self.colour_of(nodes, self.role_nodes(nodes, source))
        target = rng.choice([r for r in present if r != source])
        r1, r2 = rng.choice(ROLE_WORDS[target]), rng.choice(ROLE_WORDS[source])
        if rng.random() < 0.5:
            r1 = _plural(r1)
        text = rng.choice(RELATIVE_FORMS).format(r1=r1, r2=r2)
        return text + ".", {i: {"color": colour} for i in self.role_nodes(nodes, target)}

    def request_combined(self, nodes):
        """Two requests of different kinds in one sentence, on different parts."""
        rng = self.rng
        kinds = ["color", "negation", "attribute", "position", "relative", "replace"]
        for _ in range(10):
            first, second = rng.sample(kinds, k=2)
            self.relative_source = None
            text1, targets1 = getattr(self, f"request_{first}")(nodes)
            text2, targets2 = getattr(self, f"request_{second}")(nodes)
            # a colour taken from a part that the same sentence changes would be ambiguous
            source = set(self.role_nodes(nodes, self.relative_source)) if self.relative_source else set()
            if targets1 and targets2 and not set(targets1) & set(targets2) and not source & {*targets1, *targets2}:
                join = rng.choice([" and ", ", and ", ". Also ", ", plus "])
                return f"{text1.rstrip('.')}{join}{text2[:1].lower() + text2[1:]}", {**targets1, **targets2}
        return self.request_color(nodes)


def generate(facts: DomainFacts, n_examples: int, seed: int) -> list[NodeExample]:
    generator = HouseGenerator(facts, seed)
    out: list[NodeExample] = []
    while len(out) < n_examples:
        out.extend(generator.sample())
    return out[:n_examples]


def to_rows(examples: list[NodeExample]) -> list[dict]:
    return [asdict(e) for e in examples]
