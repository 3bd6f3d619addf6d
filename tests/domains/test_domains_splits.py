"""Concept folds respect the hierarchy; the study split holds out exactly study_novel."""

from __future__ import annotations

import pytest

from hiviscont.domains.hierarchy import load_domain, load_spec
from hiviscont.domains.splits import ConceptFold, concept_folds, fold_violations, study_split


@pytest.mark.parametrize("name,n_train,n_test", [("house", 34, 6), ("zoo", 28, 6)])
def test_folds_match_paper_sizes_and_are_closed_downwards(name: str, n_train: int, n_test: int) -> None:
    domain = load_domain(name)
    folds = concept_folds(domain, n_folds=5, seed=0)
    assert len(folds) == 5
    for fold in folds:
        assert (len(fold.train_concepts), len(fold.test_concepts)) == (n_train, n_test)
        assert fold_violations(domain, fold) == []
        for concept in fold.test_concepts:
            assert set(domain.descendants(concept)) <= set(fold.test_concepts)
        # every relation of a training concept points at a training concept
        for concept in fold.train_concepts:
            assert all(r.target in fold.train_concepts for r in domain.relations_of(concept))


def test_house_folds_are_disjoint_and_include_non_leaves() -> None:
    domain = load_domain("house")
    folds = concept_folds(domain, seed=0)
    seen: set[str] = set()
    for fold in folds:
        assert seen.isdisjoint(fold.test_concepts)
        seen |= set(fold.test_concepts)
    assert any(not domain.is_leaf(c) for f in folds for c in f.test_concepts)


def test_zoo_folds_disjoint_where_possible() -> None:
    domain = load_domain("zoo")
    folds = concept_folds(domain, seed=0)
    tests = [set(f.test_concepts) for f in folds]
    overlaps = sum(len(a & b) for i, a in enumerate(tests) for b in tests[i + 1:])
    # 28 leaves + plant over 5 folds of 6: at most a couple of leaves must repeat
    assert overlaps <= 2


def test_folds_deterministic_by_seed() -> None:
    domain = load_domain("zoo")
    assert concept_folds(domain, seed=3) == concept_folds(domain, seed=3)
    assert concept_folds(domain, seed=3) != concept_folds(domain, seed=4)


def test_fold_violations_catch_a_leaky_fold() -> None:
    domain = load_domain("house")
    test = ("green",)  # the green blocks would stay training concepts
    fold = ConceptFold("bad", tuple(c for c in domain.concepts if c not in test), test)
    assert any("training descendants" in p for p in fold_violations(domain, fold))


def test_study_split() -> None:
    domain = load_domain("house")
    fold = study_split(domain)
    assert set(fold.test_concepts) == set(load_spec()["house"]["study_novel"])
    assert len(fold.train_concepts) == 34
    with pytest.raises(ValueError):
        study_split(load_domain("zoo"))
