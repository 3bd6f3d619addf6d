"""Concept splits: five folds that respect the hierarchy, and the house study split.

The paper splits concepts 80 / 20 in five folds, "not as random as the regular five-fold
validation" because a test non-leaf concept must make its leaves unseen too: the model could
otherwise learn "green" from the green leaves it was trained on. So a fold's test set is closed
downwards (a test concept's descendants are test concepts), which also means every relation of a
training concept points at a training concept. Test sets are disjoint across folds while there
are unused concepts left. The paper's tables give 6 test concepts per fold for house (34 / 6) and
zoo (28 / 6); in house that is exactly one colour with its five blocks.

Image splits (70 / 30 per leaf) live with the rendered records (hiviscont.domains.dataset).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from hiviscont.domains.hierarchy import Domain, load_spec

# Test concepts per fold in the paper's dataset statistics (Table: House 34/6, Zoo 28/6).
PAPER_TEST_CONCEPTS = {"house": 6, "zoo": 6}
# CUB: 58.2 test concepts of 365 on average over the five splits.
PAPER_TEST_FRACTION = {"cub": 58.2 / 365}
DEFAULT_TEST_FRACTION = 0.2
MIN_TRAIN_LEAVES_PER_CONCEPT = 2  # a training non-leaf keeps positives to learn from


@dataclass(frozen=True)
class ConceptFold:
    name: str  # "fold0".."fold4" or "study"
    train_concepts: tuple[str, ...]
    test_concepts: tuple[str, ...]

    def is_test(self, concept: str) -> bool:
        return concept in self.test_concepts

    def train_leaves(self, domain: Domain) -> tuple[str, ...]:
        test = set(self.test_concepts)
        return tuple(leaf for leaf in domain.leaves if leaf not in test)

    def test_leaves(self, domain: Domain) -> tuple[str, ...]:
        test = set(self.test_concepts)
        return tuple(leaf for leaf in domain.leaves if leaf in test)

    def to_json(self) -> dict:
        return {"name": self.name, "train_concepts": list(self.train_concepts),
                "test_concepts": list(self.test_concepts)}

    @staticmethod
    def from_json(data: dict) -> "ConceptFold":
        return ConceptFold(str(data["name"]), tuple(data["train_concepts"]), tuple(data["test_concepts"]))


def fold_violations(domain: Domain, fold: ConceptFold) -> list[str]:
    """Reasons a fold breaks the rules (empty when it is valid)."""
    problems = []
    train, test = set(fold.train_concepts), set(fold.test_concepts)
    if train & test:
        problems.append(f"concepts both train and test: {sorted(train & test)}")
    if train | test != set(domain.concepts):
        problems.append(f"concepts in neither set: {sorted(set(domain.concepts) - train - test)}")
    for concept in test:
        leaked = [d for d in domain.descendants(concept) if d in train]
        if leaked:
            problems.append(f"test concept {concept} has training descendants {leaked}")
    for concept in train:
        if not domain.is_leaf(concept):
            kept = [leaf for leaf in domain.leaves_of(concept) if leaf in train]
            if not kept:
                problems.append(f"training concept {concept} has no training leaf")
    return problems


def default_test_size(domain: Domain, test_fraction: float | None = None) -> int:
    if test_fraction is None and domain.name in PAPER_TEST_CONCEPTS:
        return PAPER_TEST_CONCEPTS[domain.name]
    if test_fraction is None and domain.name in PAPER_TEST_FRACTION:
        test_fraction = PAPER_TEST_FRACTION[domain.name]
    return max(1, int(round(len(domain.concepts) * (test_fraction or DEFAULT_TEST_FRACTION))))


def concept_folds(domain: Domain, n_folds: int = 5, test_size: int | None = None,
                  seed: int = 0) -> list[ConceptFold]:
    """Hierarchy-respecting folds. Each fold takes one non-leaf with all its descendants when one
    fits (and is still unused), then fills up with unused leaves; every training non-leaf keeps
    at least MIN_TRAIN_LEAVES_PER_CONCEPT training leaves (or all it has, if fewer)."""
    size = test_size if test_size is not None else default_test_size(domain)
    rng = np.random.default_rng(seed)
    units = []
    for concept in domain.non_leaves:
        unit = frozenset((concept, *domain.descendants(concept)))
        if len(unit) <= size:
            units.append((concept, unit))
    used: set[str] = set()
    folds = []
    unit_order = [units[i] for i in rng.permutation(len(units))] if units else []
    for index in range(n_folds):
        test: set[str] = set()
        for _, unit in unit_order:
            if unit.isdisjoint(used) and _keeps_training_leaves(domain, unit):
                test |= unit
                break
        fresh = [leaf for leaf in domain.leaves if leaf not in used and leaf not in test]
        reused = [leaf for leaf in domain.leaves if leaf in used and leaf not in test]
        for pool in (fresh, reused):
            for i in rng.permutation(len(pool)):
                if len(test) >= size:
                    break
                candidate = test | {pool[i]}
                if _keeps_training_leaves(domain, candidate):
                    test = candidate
        used |= test
        test_concepts = tuple(c for c in domain.concepts if c in test)
        train_concepts = tuple(c for c in domain.concepts if c not in test)
        fold = ConceptFold(f"fold{index}", train_concepts, test_concepts)
        problems = fold_violations(domain, fold)
        if problems:  # cannot happen by construction; keep the guard for new hierarchies
            raise RuntimeError(f"fold {index} of {domain.name} is invalid: {problems}")
        folds.append(fold)
    return folds


def _keeps_training_leaves(domain: Domain, test: set[str] | frozenset[str]) -> bool:
    for concept in domain.non_leaves:
        if concept in test:
            continue
        leaves = domain.leaves_of(concept)
        kept = sum(1 for leaf in leaves if leaf not in test)
        if kept < min(MIN_TRAIN_LEAVES_PER_CONCEPT, len(leaves)):
            return False
    return True


def study_split(domain: Domain) -> ConceptFold:
    """The interactive study (house): every concept is known except the six study_novel blocks."""
    if domain.name != "house":
        raise ValueError("the study split exists for the house domain only")
    novel = set(load_spec()["house"]["study_novel"])
    unknown = novel - set(domain.leaves)
    if unknown:
        raise KeyError(f"study_novel names that are not house leaves: {sorted(unknown)}")
    fold = ConceptFold("study", tuple(c for c in domain.concepts if c not in novel),
                       tuple(c for c in domain.concepts if c in novel))
    problems = fold_violations(domain, fold)
    if problems:
        raise RuntimeError(f"study split invalid: {problems}")
    return fold


def all_splits(domain: Domain, n_folds: int = 5, seed: int = 0) -> list[ConceptFold]:
    folds = concept_folds(domain, n_folds=n_folds, seed=seed)
    if domain.name == "house":
        folds.append(study_split(domain))
    return folds
