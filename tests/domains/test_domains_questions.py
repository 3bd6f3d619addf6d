"""Episodes and questions: isolation of test concepts and images, balance, programs, determinism."""

from __future__ import annotations

import pytest

from hiviscont.concepts.program import Program
from hiviscont.domains.dataset import TEST, TRAIN, DatasetConfig, build_dataset
from hiviscont.domains.questions import (Question, evaluation_questions, fold_scene_questions,
                                         make_episode, novel_episodes, pretraining_batches,
                                         training_episodes)
from hiviscont.domains.splits import all_splits

SMALL = dict(images_per_leaf=3, scenes=6, width=64, height=48, scene_width=96, scene_height=72)


@pytest.fixture(scope="module", params=["house", "zoo"])
def dataset(request, tmp_path_factory):
    return build_dataset(DatasetConfig(request.param, **SMALL),
                         cache_root=tmp_path_factory.mktemp(request.param), progress=False)


def _record_leaves(dataset, image_id):
    return set(dataset.record(image_id).leaves)


def test_training_episodes_never_see_test_concepts_or_images(dataset) -> None:
    domain = dataset.domain
    for fold in all_splits(domain):
        test = set(fold.test_concepts)
        # leaves below a test non-leaf are test concepts themselves (closure), check it directly too
        below_test = {leaf for c in test for leaf in domain.leaves_of(c)}
        forbidden = test | below_test
        episodes = training_episodes(dataset, fold, seed=0)
        assert {e.concept for e in episodes} == set(fold.train_concepts)
        for episode in episodes:
            assert episode.split == TRAIN
            assert episode.concept not in forbidden
            assert all(r.target not in forbidden for r in episode.relations)
            assert not set(episode.related_questions) & forbidden
            for image_id in episode.image_ids():
                record = dataset.record(image_id)
                assert record.split == TRAIN
                assert not _record_leaves(dataset, image_id) & forbidden
            for question in [*episode.questions, *(q for qs in episode.related_questions.values() for q in qs)]:
                assert not set(question.concepts) & forbidden
                assert question.image_id != episode.support_image_id
        for batch in pretraining_batches(dataset, fold, batch_size=8, n_batches=5):
            for question in batch:
                assert not set(question.concepts) & forbidden
                assert dataset.record(question.image_id).split == TRAIN
                assert not _record_leaves(dataset, question.image_id) & forbidden
        scene_train = fold_scene_questions(dataset, fold)[TRAIN]
        for question in scene_train:
            assert dataset.record(question.image_id).split == TRAIN
            assert not set(question.concepts) & forbidden
            assert not _record_leaves(dataset, question.image_id) & forbidden


def test_question_sets_are_balanced_and_answers_correct(dataset) -> None:
    domain = dataset.domain
    fold = all_splits(domain)[0]
    for episode in training_episodes(dataset, fold) + novel_episodes(dataset, fold):
        question_sets = [episode.questions, *episode.related_questions.values()]
        assert set(episode.related_questions) == {r.target for r in episode.relations}
        for questions in question_sets:
            answers = [q.answer for q in questions]
            assert answers.count(True) == answers.count(False)
            for q in questions:
                leaf = dataset.record(q.image_id).objects[0].leaf
                assert q.answer == domain.applies(q.concepts[0], leaf)
                assert Program.from_json(q.program.to_json()) == q.program
                assert [s.op for s in q.program.steps] == ["scene", "filter", "exist"]
        support_leaf = dataset.record(episode.support_image_id).objects[0].leaf
        assert domain.applies(episode.concept, support_leaf)
        assert episode.statement.startswith("There is ")
    # leaves have 2 training images here: one is the support, so 1 yes + 1 no
    leaf_episode = [e for e in training_episodes(dataset, fold) if domain.is_leaf(e.concept)][0]
    assert len(leaf_episode.questions) == 2
    per_concept = evaluation_questions(dataset, domain.concepts, per_answer=15)
    for concept, questions in per_concept.items():
        assert all(dataset.record(q.image_id).split == TEST for q in questions)
        assert sum(q.answer for q in questions) * 2 == len(questions)


def test_novel_episodes_use_test_images_for_questions(dataset) -> None:
    fold = all_splits(dataset.domain)[1]
    episodes = novel_episodes(dataset, fold)
    assert {e.concept for e in episodes} == set(fold.test_concepts)
    for episode in episodes:
        assert episode.split == TEST
        assert dataset.record(episode.support_image_id).split == TRAIN
        assert all(dataset.record(q.image_id).split == TEST for q in episode.questions)


def test_descriptions_and_determinism(dataset) -> None:
    domain = dataset.domain
    fold = all_splits(domain)[0]
    a = training_episodes(dataset, fold, seed=5)
    b = training_episodes(dataset, fold, seed=5)
    assert [e.to_json() for e in a] == [e.to_json() for e in b]
    c = training_episodes(dataset, fold, seed=6)
    assert [e.to_json() for e in a] != [e.to_json() for e in c]
    if domain.name == "house":
        leaf = next(c for c in fold.train_concepts if c.endswith("curve_block"))
        episode = make_episode(dataset, leaf, fold, __import__("numpy").random.default_rng(0))
        color = leaf.split("_")[0]
        assert episode.description == f"It is {color}. It has the property of sheltering."
        assert episode.statement == f"There is a {domain.natural_name(leaf)}." or \
            episode.statement == f"There is an {domain.natural_name(leaf)}."
    else:
        fold = next(f for f in all_splits(domain) if "seal" in f.train_concepts)
        episode = make_episode(dataset, "seal", fold, __import__("numpy").random.default_rng(0))
        assert episode.description.startswith("A seal is a kind of ocean animal.")
        assert episode.statement == "There is a seal."


def test_scene_questions(dataset) -> None:
    domain = dataset.domain
    fold = all_splits(domain)[0]
    questions = fold_scene_questions(dataset, fold)[TEST]
    assert questions
    kinds = {q.kind for q in questions}
    assert {"exist", "count", "filter"} <= kinds
    for q in questions:
        leaves = dataset.record(q.image_id).leaves
        if q.kind == "count":
            assert q.answer == sum(domain.applies(q.concepts[0], leaf) for leaf in leaves)
        elif q.kind == "filter":
            assert q.answer == tuple(i for i, leaf in enumerate(leaves) if domain.applies(q.concepts[0], leaf))
        else:
            assert q.answer == any(all(domain.applies(c, leaf) for c in q.concepts) for leaf in leaves)
        assert Question.from_json(q.to_json()) == q
    singles = [q for q in questions if q.kind == "exist" and len(q.concepts) == 1]
    assert sum(q.answer for q in singles) * 2 == len(singles)
