"""Node classifier: synthetic data labels, a few training steps, checkpoint round trip, inference."""

from __future__ import annotations

from pathlib import Path

import pytest
import torch

from hiviscont.language.node_classifier import NodeClassifier, house_candidates, save, train
from hiviscont.language.node_dataset import HouseGenerator, generate
from hiviscont.language.requests import is_intelligible_request
from hiviscont.language.vocabulary import DomainFacts


@pytest.fixture(scope="module")
def facts() -> DomainFacts:
    return DomainFacts.load("house")


def test_dataset_is_deterministic_and_labels_are_consistent(facts):
    first = generate(facts, 600, seed=3)
    assert first == generate(facts, 600, seed=3)
    assert first != generate(facts, 600, seed=4)
    changed = [e for e in first if e.changed]
    unchanged = [e for e in first if not e.changed]
    assert 0.2 < len(changed) / len(first) < 0.7
    assert all(e.affordance in facts.affordances for e in changed)  # a changed node keeps its role
    assert all(e.color is None and e.shape is None and e.affordance is None for e in unchanged)
    assert all(e.color is not None or e.shape is not None for e in changed)
    # a node changes only when its demonstrated object does not already satisfy the request
    for e in changed:
        leaf = e.context.split(".")[0].replace(" ", "_")
        if leaf in facts.leaves and e.color and not e.shape:
            assert facts.leaf_color[leaf] != e.color
    requests = {e.request for e in first}
    assert len(requests) > 60


def test_every_label_is_decidable_from_the_node_context(facts):
    """Each node is classified from its own context, so that context must carry what its label
    depends on: its place in the structure, a side its sentence says is its place's side, and an
    unnamed object has an informative sentence."""
    from hiviscont.language.mentions import lexicon

    generator = HouseGenerator(facts, seed=5)
    sided = 0
    for _ in range(300):
        house = generator.house()
        for row in {n.place.row for n in house}:
            members = [n for n in house if n.place.row == row]
            # a row's sentences say their sides together or not at all
            assert len({n.side is None for n in members}) == 1, [(n.side, n.description) for n in members]
        for node in house:
            words = node.description.lower().replace(",", " ").replace(".", " ").split()
            if node.side:
                sided += 1
                assert node.side == node.place.side and node.side in words, node.description
            for side in ("left", "right"):
                if side in words:
                    assert node.place.side == side, (node.description, node.place)
    assert sided > 50
    unnamed = [e for e in generate(facts, 3000, seed=6) if e.context.startswith("an object.")]
    assert unnamed
    for example in unnamed:  # the sentence of an unnamed object still names its role
        _, mentions = lexicon(facts).find(example.context)
        assert any(m.kind == "affordance" for m in mentions), example.context


def test_generator_covers_request_kinds(facts):
    generator = HouseGenerator(facts, seed=0)
    nodes = generator.house()
    assert {"flooring", "supporting"} <= {n.role for n in nodes}  # a roof is optional
    text, targets = generator.request_replace(nodes)
    assert targets and text
    text, targets = generator.request_none(nodes)
    assert not targets


def test_generator_labels_the_four_request_kinds_from_the_structure(facts):
    """Negation, reference by current colour, position words and colours taken from another part:
    each kind's targets follow from the demonstrated structure, not from words of the request."""
    generator = HouseGenerator(facts, seed=21)
    seen = {"negation": 0, "attribute": 0, "position": 0, "relative": 0}
    for _ in range(200):
        nodes = generator.house()
        colour = {i: facts.leaf_color[n.leaf] for i, n in enumerate(nodes)}
        text, targets = generator.request_attribute(nodes)
        old = {colour[i] for i in targets}
        assert len(old) == 1 and set(targets) == {i for i in colour if colour[i] in old}, text
        seen["attribute"] += 1
        text, targets = generator.request_position(nodes)
        assert len({nodes[i].place.row for i in targets}) == 1, text
        seen["position"] += 1
        text, targets = generator.request_negation(nodes)
        assert targets and all(len(t) == 1 and "color" in t for t in targets.values()), text
        seen["negation"] += 1
        generator.relative_source = None
        text, targets = generator.request_relative(nodes)
        if generator.relative_source:
            source = generator.role_nodes(nodes, generator.relative_source)
            source_colours = {colour[i] for i in source}
            assert len(source_colours) == 1 and {t["color"] for t in targets.values()} == source_colours, text
            assert not set(source) & set(targets)
            seen["relative"] += 1
    assert min(seen.values()) > 100, seen
    contexts = [e.context for e in generate(facts, 400, seed=22)]
    assert all(" row " in c.split(" | ")[1] for c in contexts)  # every context says its place


def test_few_training_steps_save_load_predict(tmp_path: Path, facts):
    torch.set_num_threads(1)
    data = generate(facts, 48, seed=1)
    model, result = train(data, data[:16], house_candidates(facts), epochs=1, batch_size=16, max_steps=2,
                          use_layers=2, trainable_layers=1, progress=False)
    assert result.config.metrics["steps"] == 2
    assert 0.0 <= result.config.metrics["validation"]["accuracy"] <= 1.0
    save(model, tmp_path / "clf")
    assert (tmp_path / "clf" / "model.safetensors").exists() and (tmp_path / "clf" / "config.json").exists()
    loaded = NodeClassifier.load(tmp_path / "clf")
    contexts = ["yellow curve block. This is the roof.", "blue square tile. the floor"]
    before = NodeClassifier(model).predict(contexts, "a green roof")
    after = loaded.predict(contexts, "a green roof")
    assert [p.p_changed for p in before] == pytest.approx([p.p_changed for p in after], abs=1e-5)
    assert set(after[0].concepts) == {"color", "affordance", "shape"}


def test_intelligible_requests(facts):
    assert is_intelligible_request("can you build it with a green top", facts)
    assert is_intelligible_request("Build the house again exactly like I showed you.", facts)
    assert not is_intelligible_request("", facts)
    assert not is_intelligible_request("asdf qwerty zxcv", facts)
    assert not is_intelligible_request("the weather is nice today", facts)
