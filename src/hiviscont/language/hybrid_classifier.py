"""Rules first, the learned classifier for what the rules cannot parse.

When the lexical classifier finds constraints in the request (role + colour/shape pairs or a
replacement), or the request names no concept at all, its per-node decisions are used; otherwise
(a phrasing the rules do not parse) the learned node classifier decides.
"""

from __future__ import annotations

from collections.abc import Sequence

from hiviscont.language.grounding import request_mentions
from hiviscont.language.lexical_classifier import LexicalNodeClassifier
from hiviscont.tasks.goals import NodeClassifierLike, NodePrediction


class HybridNodeClassifier:
    def __init__(self, learned: NodeClassifierLike, lexical: LexicalNodeClassifier) -> None:
        self.learned, self.lexical = learned, lexical

    def predict(self, contexts: Sequence[str], request: str) -> list[NodePrediction]:
        said = request_mentions(request, self.lexical.facts)
        if self.lexical.constraints(request) or not (said["color"] or said["shape"]):
            return self.lexical.predict(contexts, request)
        return self.learned.predict(contexts, request)
