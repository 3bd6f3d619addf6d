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
    depends on: a sided pillar says its side, and an unnamed object has an informative sentence."""
    from hiviscont.language.mentions import lexicon

    generator = HouseGenerator(facts, seed=5)
    sided = 0
    for _ in range(300):
        house = generator.house()
        supports = [n for n in house if n.role == "supporting"]
        # a pair of supports is sided together or not at all
        assert len({n.side is None for n in supports}) == 1, [(n.side, n.description) for n in supports]
        for node in house:
            words = node.description.lower().replace(",", " ").replace(".", " ").split()
            if node.side:
                sided += 1
                assert node.side in node.description.lower(), node.description
            else:
                assert "left" not in words and "right" not in words, node.description
    assert sided > 50
    unnamed = [e for e in generate(facts, 3000, seed=6) if e.context.startswith("an object.")]
    assert unnamed
    for example in unnamed:  # the sentence of an unnamed object still names its role
        _, mentions = lexicon(facts).find(example.context)
        assert any(m.kind == "affordance" for m in mentions), example.context


def test_generator_covers_request_kinds(facts):
    generator = HouseGenerator(facts, seed=0)
    nodes = generator.house()
    assert {n.role for n in nodes} == {"flooring", "supporting", "sheltering"}
    text, targets = generator.request_replace(nodes)
    assert targets and text
    text, targets = generator.request_none(nodes)
    assert not targets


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
