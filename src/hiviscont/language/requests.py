"""Recognising what kind of utterance the task node heard, before any model runs."""

from __future__ import annotations

from hiviscont.language.mentions import lexicon
from hiviscont.language.vocabulary import DomainFacts, tokenize

# Verbs that make an utterance a building request even without a concept in it ("do it again").
BUILD_VERBS = frozenset({"build", "make", "construct", "create", "assemble", "rebuild", "recreate", "remake",
                         "again", "replace", "copy", "repeat", "redo", "swap", "change", "do", "turn",
                         "same", "stack", "put", "place", "use"})
START_PHRASES = ("start demonstration", "start the demonstration", "let me show you", "watch me",
                 "i will show you", "i'll show you", "begin demonstration")
FINISH_PHRASES = ("finish demonstration", "end demonstration", "that's it", "thats it", "i am done",
                  "i'm done", "im done", "done showing", "finished the demonstration", "that is all")


def is_intelligible_request(text: str, facts: DomainFacts) -> bool:
    """True when the utterance names a concept of the domain or asks for a build at all."""
    tokens = tokenize(text)
    if not tokens:
        return False
    _, mentions = lexicon(facts).find(tokens)
    if any(m.kind != "position" for m in mentions):
        return True
    return any(t in BUILD_VERBS for t in tokens)


def demonstration_command(text: str) -> str | None:
    """"start" / "finish" when the utterance asks to begin or end a demonstration."""
    flat = " ".join(tokenize(text))
    if any(p in flat for p in START_PHRASES):
        return "start"
    if any(p in flat for p in FINISH_PHRASES):
        return "finish"
    return None
