"""Episodes and questions, generated from ground truth and the hierarchy (FALCON's protocol,
extended as in Hi-Viscont).

An episode inserts one concept:
- a support image (one object) with its statement, "There is a green curve block.";
- a description with its relations, "It is green. It has the property of sheltering." or
  "A seal is a kind of ocean animal. A seal is a kind of animal. ...";
- validation questions on *other* images about the new concept, balanced yes / no
  ("Is there a green curve block?" with exist(filter(green_curve_block, scene))), and, for
  Hi-Viscont's ancestor GNN, balanced questions about each related concept.

Isolation of concepts and images. A training episode (concept of the fold's training set) only
uses training-split images of training leaves: no test concept and no leaf below a test
non-leaf ever appears in it. A test episode takes its support image from the training split of
its own (unseen) leaves and asks its questions on test-split images, which no training phase
uses. Scene questions (exist / count / filter) use multi-object scenes whose objects are all
allowed. Stage-1 pretraining batches for the visual encoder ask about training concepts only.
Every question carries its Program (hiviscont.concepts.program).
"""

from __future__ import annotations

from collections.abc import Iterator, Sequence
from dataclasses import dataclass, field

import numpy as np

from hiviscont.concepts.program import Program, Step, count_program, exist_program
from hiviscont.domains.dataset import TEST, TRAIN, ImageRecord, RenderedDataset
from hiviscont.domains.hierarchy import HAS_AFFORDANCE, HAS_COLOR, IS_A, Domain, Relation
from hiviscont.domains.splits import ConceptFold

DEFAULT_QUESTIONS_PER_ANSWER = 15  # 15 yes + 15 no per concept, when the images allow


# ------------------------------------------------------------------ language
def _article(words: str) -> str:
    return "an" if words[:1].lower() in "aeiou" else "a"


def noun_phrase(domain: Domain, concept: str) -> str:
    """'a green curve block', 'a green object', 'an object with the property of sheltering'."""
    name = domain.natural_name(concept)
    kind = domain.concept_type(concept)
    if kind == "color":
        return f"{_article(name)} {name} object"
    if kind == "affordance":
        return f"an object with the property of {name}"
    return f"{_article(name)} {name}"


def statement_text(domain: Domain, concept: str) -> str:
    return f"There is {noun_phrase(domain, concept)}."


def question_text(domain: Domain, *concepts: str) -> str:
    if len(concepts) == 1:
        return f"Is there {noun_phrase(domain, concepts[0])}?"
    return f"Is there an object that is {' and '.join(_adjective(domain, c) for c in concepts)}?"


def count_text(domain: Domain, concept: str) -> str:
    name = domain.natural_name(concept)
    kind = domain.concept_type(concept)
    if kind == "color":
        return f"How many {name} objects are there?"
    if kind == "affordance":
        return f"How many objects have the property of {name}?"
    return f"How many {name}{'' if name.endswith('s') else 's'} are there?"


def filter_text(domain: Domain, concept: str) -> str:
    return f"Which objects are {_adjective(domain, concept)}?"


def _adjective(domain: Domain, concept: str) -> str:
    kind = domain.concept_type(concept)
    if kind == "color":
        return domain.natural_name(concept)
    if kind == "affordance":
        return f"for {domain.natural_name(concept)}"
    return noun_phrase(domain, concept)


def relation_sentence(domain: Domain, relation: Relation) -> str:
    target = domain.natural_name(relation.target)
    if relation.relation == HAS_COLOR:
        return f"It is {target}."
    if relation.relation == HAS_AFFORDANCE:
        return f"It has the property of {target}."
    if relation.relation == IS_A:
        subject = domain.natural_name(relation.subject)
        return f"{_article(subject).capitalize()} {subject} is a kind of {target}."
    raise ValueError(f"no sentence for relation {relation.relation}")


def description_text(domain: Domain, relations: Sequence[Relation]) -> str:
    return " ".join(relation_sentence(domain, r) for r in relations)


def filter_program(*concepts: str) -> Program:
    steps = [Step("scene")]
    for concept in concepts:
        steps.append(Step("filter", (concept,), (len(steps) - 1,)))
    return Program(tuple(steps))


# ------------------------------------------------------------------ data types
@dataclass(frozen=True)
class Question:
    image_id: str
    text: str
    program: Program
    answer: bool | int | tuple[int, ...]
    kind: str  # exist | count | filter
    concepts: tuple[str, ...]  # what it asks about
    object_index: int | None = None  # the object of an object-centric image (always 0 there)

    def to_json(self) -> dict:
        answer = list(self.answer) if isinstance(self.answer, tuple) else self.answer
        return {"image_id": self.image_id, "text": self.text, "program": self.program.to_json(),
                "answer": answer, "kind": self.kind, "concepts": list(self.concepts),
                "object_index": self.object_index}

    @staticmethod
    def from_json(data: dict) -> "Question":
        answer = data["answer"]
        if isinstance(answer, list):
            answer = tuple(int(v) for v in answer)
        return Question(str(data["image_id"]), str(data["text"]), Program.from_json(data["program"]),
                        answer, str(data["kind"]), tuple(data["concepts"]), data.get("object_index"))


@dataclass(frozen=True)
class Episode:
    concept: str
    split: str  # train (a fold's training concept) | test (a novel concept)
    support_image_id: str
    support_object_index: int
    statement: str
    statement_program: Program
    description: str
    relations: tuple[Relation, ...]
    questions: tuple[Question, ...]  # about the new concept
    related_questions: dict[str, tuple[Question, ...]] = field(default_factory=dict)

    def image_ids(self) -> set[str]:
        ids = {self.support_image_id, *(q.image_id for q in self.questions)}
        for questions in self.related_questions.values():
            ids.update(q.image_id for q in questions)
        return ids

    def to_json(self) -> dict:
        return {"concept": self.concept, "split": self.split,
                "support": {"image_id": self.support_image_id, "object_index": self.support_object_index},
                "statement": self.statement, "statement_program": self.statement_program.to_json(),
                "description": self.description, "relations": [r.to_json() for r in self.relations],
                "questions": [q.to_json() for q in self.questions],
                "related_questions": {c: [q.to_json() for q in qs]
                                      for c, qs in self.related_questions.items()}}


# ------------------------------------------------------------------ object-centric questions
def _holds(domain: Domain, concept: str, record: ImageRecord) -> bool:
    return any(domain.applies(concept, leaf) for leaf in record.leaves)


def _verify_question(domain: Domain, record: ImageRecord, concept: str) -> Question:
    """'Is there a <concept>?' on an image; object-centric images name their one object."""
    object_index = 0 if record.kind == "object" else None
    return Question(record.id, question_text(domain, concept), exist_program(concept),
                    _holds(domain, concept, record), "exist", (concept,), object_index)


def balanced_questions(domain: Domain, concept: str, pool: Sequence[ImageRecord],
                       rng: np.random.Generator, per_answer: int = DEFAULT_QUESTIONS_PER_ANSWER,
                       exclude: set[str] | None = None) -> tuple[Question, ...]:
    """Yes/no questions about `concept` on the images of `pool`: as many yes as no
    (min(per_answer, available yes, available no) each), shuffled."""
    exclude = exclude or set()
    candidates = [r for r in pool if r.id not in exclude]
    positives = [r for r in candidates if _holds(domain, concept, r)]
    negatives = [r for r in candidates if not _holds(domain, concept, r)]
    n = min(per_answer, len(positives), len(negatives))
    chosen = [positives[i] for i in rng.choice(len(positives), n, replace=False)] if n else []
    chosen += [negatives[i] for i in rng.choice(len(negatives), n, replace=False)] if n else []
    order = rng.permutation(len(chosen))
    return tuple(_verify_question(domain, chosen[i], concept) for i in order)


def insertion_order(domain: Domain, concepts: Sequence[str], rng: np.random.Generator) -> list[str]:
    """Parents before children (so a description refers to known concepts), random within a depth."""
    concepts = list(concepts)
    keys = rng.permutation(len(concepts))
    return [c for _, c in sorted(zip(keys, concepts), key=lambda kv: (domain.depth(kv[1]), kv[0]))]


def _support_pool(dataset: RenderedDataset, concept: str, split: str, allowed_leaves: set[str]):
    domain = dataset.domain
    return [r for r in dataset.object_records(split)
            if r.objects[0].leaf in allowed_leaves and domain.applies(concept, r.objects[0].leaf)]


def make_episode(dataset: RenderedDataset, concept: str, fold: ConceptFold, rng: np.random.Generator,
                 per_answer: int = DEFAULT_QUESTIONS_PER_ANSWER, related: bool = True,
                 include_scenes: bool = False) -> Episode:
    """One insertion episode for `concept` under `fold` (a training or a test concept).

    With 10 images per leaf a leaf has 7 training images (6 besides the support), so its
    questions are 6 yes + 6 no; include_scenes adds the split's multi-object scenes (whose objects
    are all allowed) to the question images, which gives more of both answers."""
    domain = dataset.domain
    is_test = fold.is_test(concept)
    if is_test:
        support_leaves = set(fold.test_leaves(domain)) | set(fold.train_leaves(domain))
        question_split, question_leaves = TEST, set(domain.leaves)
    else:
        support_leaves = set(fold.train_leaves(domain))
        question_split, question_leaves = TRAIN, set(fold.train_leaves(domain))
    support_pool = _support_pool(dataset, concept, TRAIN, support_leaves)
    if not support_pool:
        raise ValueError(f"no training-split image of {concept} to show as support")
    support = support_pool[int(rng.integers(len(support_pool)))]
    pool = [r for r in dataset.object_records(question_split) if r.objects[0].leaf in question_leaves]
    if include_scenes:
        pool += [r for r in dataset.scene_records(question_split) if set(r.leaves) <= question_leaves]
    relations = domain.relations_of(concept)
    questions = balanced_questions(domain, concept, pool, rng, per_answer, exclude={support.id})
    related_questions = {}
    if related:
        for relation in relations:
            related_questions[relation.target] = balanced_questions(
                domain, relation.target, pool, rng, per_answer, exclude={support.id})
    return Episode(concept=concept, split=TEST if is_test else TRAIN, support_image_id=support.id,
                   support_object_index=0, statement=statement_text(domain, concept),
                   statement_program=exist_program(concept),
                   description=description_text(domain, relations), relations=relations,
                   questions=questions, related_questions=related_questions)


def training_episodes(dataset: RenderedDataset, fold: ConceptFold, seed: int = 0,
                      per_answer: int = DEFAULT_QUESTIONS_PER_ANSWER,
                      include_scenes: bool = False) -> list[Episode]:
    """One round of insertions: every training concept once, parents first (new draws per seed)."""
    rng = np.random.default_rng([seed, 11])
    order = insertion_order(dataset.domain, fold.train_concepts, rng)
    return [make_episode(dataset, c, fold, rng, per_answer, include_scenes=include_scenes) for c in order]


def novel_episodes(dataset: RenderedDataset, fold: ConceptFold, seed: int = 0,
                  per_answer: int = DEFAULT_QUESTIONS_PER_ANSWER,
                  include_scenes: bool = False) -> list[Episode]:
    """Insertions of the fold's novel concepts, questions on test-split images."""
    rng = np.random.default_rng([seed, 13])
    order = insertion_order(dataset.domain, fold.test_concepts, rng)
    return [make_episode(dataset, c, fold, rng, per_answer, include_scenes=include_scenes) for c in order]


def evaluation_questions(dataset: RenderedDataset, concepts: Sequence[str], seed: int = 0,
                         per_answer: int = DEFAULT_QUESTIONS_PER_ANSWER) -> dict[str, tuple[Question, ...]]:
    """Balanced questions about each concept (leaf and non-leaf) on test-split images."""
    rng = np.random.default_rng([seed, 17])
    pool = dataset.object_records(TEST)
    return {c: balanced_questions(dataset.domain, c, pool, rng, per_answer) for c in concepts}


# ------------------------------------------------------------------ stage-1 pretraining
def pretraining_batches(dataset: RenderedDataset, fold: ConceptFold, batch_size: int = 10,
                        n_batches: int = 100, seed: int = 0) -> Iterator[list[Question]]:
    """Yes/no questions for the visual encoder's pretraining (stage 1) over the fold's training
    concepts, on training-split images of training leaves; half of the answers are yes."""
    domain = dataset.domain
    rng = np.random.default_rng([seed, 19])
    train_leaves = set(fold.train_leaves(domain))
    records = [r for r in dataset.object_records(TRAIN) if r.objects[0].leaf in train_leaves]
    concepts = list(fold.train_concepts)
    if not records:
        raise ValueError("no training images for pretraining")
    for _ in range(n_batches):
        batch = []
        for _ in range(batch_size):
            record = records[int(rng.integers(len(records)))]
            leaf = record.objects[0].leaf
            want_yes = bool(rng.uniform() < 0.5)
            matching = [c for c in concepts if domain.applies(c, leaf) == want_yes]
            concept = matching[int(rng.integers(len(matching)))]
            batch.append(_verify_question(domain, record, concept))
        yield batch


# ------------------------------------------------------------------ multi-object scenes
def scene_questions(dataset: RenderedDataset, split: str, concepts: Sequence[str],
                    allowed_leaves: Sequence[str] | None = None, seed: int = 0,
                    pairs_per_scene: int = 2) -> list[Question]:
    """exist / count / filter questions over scene images of `split` whose objects are all in
    `allowed_leaves`. Exist questions come in yes/no pairs per scene (balanced overall)."""
    domain = dataset.domain
    rng = np.random.default_rng([seed, 23])
    allowed = set(allowed_leaves) if allowed_leaves is not None else set(domain.leaves)
    concepts = list(concepts)
    out: list[Question] = []
    for record in dataset.scene_records(split):
        leaves = record.leaves
        if not set(leaves) <= allowed:
            continue
        present = [c for c in concepts if any(domain.applies(c, leaf) for leaf in leaves)]
        absent = [c for c in concepts if c not in present]
        n = min(pairs_per_scene, len(present), len(absent))
        for concept in [present[i] for i in rng.choice(len(present), n, replace=False)] + \
                       [absent[i] for i in rng.choice(len(absent), n, replace=False)]:
            out.append(Question(record.id, question_text(domain, concept), exist_program(concept),
                                concept in present, "exist", (concept,)))
        for concept in [concepts[i] for i in rng.choice(len(concepts), min(2, len(concepts)), replace=False)]:
            count = sum(domain.applies(concept, leaf) for leaf in leaves)
            out.append(Question(record.id, count_text(domain, concept), count_program(concept),
                                int(count), "count", (concept,)))
        if present:
            concept = present[int(rng.integers(len(present)))]
            members = tuple(i for i, leaf in enumerate(leaves) if domain.applies(concept, leaf))
            out.append(Question(record.id, filter_text(domain, concept), filter_program(concept),
                                members, "filter", (concept,)))
        # a conjunction (house: colour and affordance) when the scene has one
        colors = [c for c in present if domain.concept_type(c) == "color"]
        affordances = [c for c in present if domain.concept_type(c) == "affordance"]
        if colors and affordances:
            a, b = colors[int(rng.integers(len(colors)))], affordances[int(rng.integers(len(affordances)))]
            answer = any(domain.applies(a, leaf) and domain.applies(b, leaf) for leaf in leaves)
            out.append(Question(record.id, question_text(domain, a, b), exist_program(a, b), answer,
                                "exist", (a, b)))
    return out


def fold_scene_questions(dataset: RenderedDataset, fold: ConceptFold, seed: int = 0) -> dict[str, list[Question]]:
    """Training scenes hold only training leaves and ask about training concepts; test scenes
    ask about every concept."""
    domain = dataset.domain
    return {TRAIN: scene_questions(dataset, TRAIN, fold.train_concepts, fold.train_leaves(domain), seed),
            TEST: scene_questions(dataset, TEST, domain.concepts, None, seed)}
