"""Which leaves a non-leaf concept's box wrongly holds, before and after the test concepts arrive.

For one (configuration, domain, fold) it trains the learner as `hiviscont vqa` does (stage-1 encoder
cached as in tools/learner_variants.py), builds the concept memory twice, with the training concepts
only and then with the test concepts inserted too, and prints for each asked concept the false
positives per leaf over all the fold's test images ("n/m": n of the leaf's m test images inside
the box; * marks a test leaf) and the false negatives.

    python tools/ancestor_false_positives.py CONFIG [--domain house|zoo] [--fold K] \
        [--model hiviscont|falcon] [--concepts flooring,sheltering,supporting] [--variant JSON]
"""

from __future__ import annotations

import argparse
import collections
import json

import numpy as np
import torch

from learner_variants import add_fold_arguments, load_fold, with_variant

from hiviscont.concepts.box import membership_logits, object_box
from hiviscont.concepts.evaluation import fold_concept_table
from hiviscont.concepts.learners import MODEL_NAMES
from hiviscont.concepts.training import train_learner


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    add_fold_arguments(parser)
    parser.add_argument("--model", choices=MODEL_NAMES, default="hull")
    parser.add_argument("--concepts", default="", help="comma-separated (default: every non-leaf concept)")
    parser.add_argument("--variant", default="{}", help="JSON overrides, as tools/learner_variants.py takes them")
    args = parser.parse_args()
    config, data, setup = load_fold(args)
    config = with_variant(config, json.loads(args.variant))
    graph, fold = data.graph, data.folds[args.fold]
    learner, _ = train_learner(args.model, setup.train_pool, fold, config, progress=False)
    asked = args.concepts.split(",") if args.concepts else [c for c in graph.concepts if graph.kind(c) != "leaf"]
    unknown = sorted(set(asked) - set(graph.concepts))
    if unknown:
        raise SystemExit(f"unknown concepts {unknown}")
    test = set(fold.test_concepts)
    objects = object_box(setup.test_embeddings)
    for stage, test_concepts in (("training concepts only", []), ("with the test concepts", fold.test_concepts)):
        table = fold_concept_table(learner, data, setup, config, test_concepts)
        print(f"== memory with {stage}")
        for concept in asked:
            if concept not in table:
                print(f"{concept}: not in this memory")
                continue
            with torch.no_grad():
                said = (membership_logits(objects, table[concept][None])[:, 0] > 0).numpy()
            truth = setup.truth[:, graph.concepts.index(concept)]
            negatives = collections.Counter(data.test.leaves[i] for i in np.flatnonzero(~truth))
            wrong = collections.Counter(data.test.leaves[i] for i in np.flatnonzero(said & ~truth))
            missed = collections.Counter(data.test.leaves[i] for i in np.flatnonzero(~said & truth))
            mark = lambda leaf: leaf + ("*" if leaf in test else "")  # noqa: E731
            print(f"{concept}: false positives " + ", ".join(f"{mark(l)} {n}/{negatives[l]}" for l, n in wrong.most_common()))
            print(f"{' ' * len(concept)}  false negatives " + ", ".join(f"{mark(l)} {n}" for l, n in missed.most_common()))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
