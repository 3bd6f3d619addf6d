"""Memory round trip, training a tiny memory, teach/classify/query through the core API, bad input."""

import json
import os

import numpy as np
import pytest
import torch

from hiviscont.concepts.executor import parse_question
from hiviscont.concepts.memories import train_memory
from hiviscont.concepts.memory import ConceptMemory, ConceptRecord
from hiviscont.concepts.program import exist_program
from hiviscont.concepts.service import ConceptService, TeachError, crops_to_six_channel, select_single_object
from hiviscont.concepts.synthetic import render_leaf_images
from hiviscont.concepts.training import load_config

HELD_OUT = ["green_curve_block", "red_square_block"]


@pytest.fixture(scope="module")
def tiny_memories(tmp_path_factory):
    torch.set_num_threads(1)
    root = tmp_path_factory.mktemp("memories")
    return train_memory("house", ("hiviscont", "falcon"), load_config("tiny"), root, HELD_OUT, progress=False)


@pytest.fixture(scope="module")
def crops():
    images, _ = render_leaf_images(HELD_OUT, 2, 32, seed=7)
    return images


def test_memory_save_load_round_trip(tmp_path):
    records = {"green": ConceptRecord("green", "non_leaf", "color"),
               "green_curve_block": ConceptRecord("green_curve_block", "leaf", "object",
                                                  [("has_color", "green")], taught_in_session=True)}
    boxes = {n: torch.randn(2, 100).abs() for n in records}
    memory = ConceptMemory("hiviscont", "house", records, boxes, version=3, info={"config": "tiny"})
    memory.save(tmp_path)
    loaded = ConceptMemory.load(tmp_path)
    assert loaded.model == "hiviscont" and loaded.domain == "house" and loaded.version == 3
    assert loaded.records["green_curve_block"].relations == [("has_color", "green")]
    assert loaded.records["green_curve_block"].taught_in_session
    for name in records:
        assert torch.equal(loaded.boxes[name], boxes[name])
    memory.version = 4
    memory.save(tmp_path)
    assert json.loads((tmp_path / "memory.json").read_text())["version"] == 4
    for version in range(5, 12):
        memory.version = version
        memory.save(tmp_path)
    # every version is kept for the history; no temporary file is left behind
    assert len(list(tmp_path.glob("boxes-*.safetensors"))) == 9
    assert sorted(p.name for p in (tmp_path / "versions").iterdir())[0] == "memory-000003.json"
    assert not [p for p in tmp_path.rglob("*.tmp")]


def test_a_damaged_memory_is_refused_naming_the_last_good_version(tmp_path):
    import pytest

    from hiviscont.concepts.memory import DamagedMemory

    records = {"green": ConceptRecord("green", "non_leaf", "color")}
    memory = ConceptMemory("hull", "house", records, {"green": torch.ones(2, 8)}, version=1)
    memory.save(tmp_path)
    memory.version = 2
    memory.save(tmp_path)
    (tmp_path / "boxes-000002.safetensors").write_bytes(b"torn write")
    with pytest.raises(DamagedMemory, match=r"last good version is 1 .*memory-000001.json"):
        ConceptMemory.load(tmp_path)
    (tmp_path / "memory.json").write_text("{ not json")
    with pytest.raises(DamagedMemory, match="last good version is 1"):
        ConceptMemory.load(tmp_path)


def test_one_memory_has_one_writer(tmp_path):
    import pytest

    from hiviscont.concepts.memory import MemoryLock

    import subprocess
    import sys

    first = MemoryLock.acquire(tmp_path)
    assert MemoryLock.acquire(tmp_path) is first  # services of one process share it
    probe = ("import sys; from hiviscont.concepts.memory import MemoryLock, MemoryInUse\n"
             "try:\n    MemoryLock.acquire(sys.argv[1])\nexcept MemoryInUse as e:\n    print(e)\n")
    refused = subprocess.run([sys.executable, "-c", probe, str(tmp_path)], capture_output=True, text=True).stdout
    assert f"in use by another process (pid {os.getpid()})" in refused
    first.release()
    accepted = subprocess.run([sys.executable, "-c", probe, str(tmp_path)], capture_output=True, text=True).stdout
    assert accepted == ""


def test_trained_memory_is_loadable_as_its_model_or_as_falcon_never_with_untrained_parts(tiny_memories):
    import pytest

    for trained_as in ("hiviscont", "falcon"):
        for model in {trained_as, "falcon"}:
            service = ConceptService(tiny_memories[trained_as], model)
            assert service.model == model
            assert len(service.memory.records) == 38  # 40 house concepts minus the two held out
    with pytest.raises(ValueError, match="lacks the hiviscont learner's weights"):
        ConceptService(tiny_memories["falcon"], "hiviscont")  # FALCON was never trained with an ARGNN


def test_classify_gives_probabilities_for_every_concept(tiny_memories, crops):
    service = ConceptService(tiny_memories["hiviscont"])
    names, probs = service.classify(crops)
    assert probs.shape == (len(crops), len(names))
    assert np.all((probs >= 0) & (probs <= 1))


def test_teach_persists_and_updates_ancestors_only_for_hiviscont(tiny_memories, crops, tmp_path):
    for model in ("hiviscont", "falcon"):
        target = tmp_path / model
        ConceptMemory.load(tiny_memories[model]).save(target)
        (target / "model.json").write_text((tiny_memories[model] / "model.json").read_text())
        (target / "model.safetensors").write_bytes((tiny_memories[model] / "model.safetensors").read_bytes())
        service = ConceptService(target, model)
        green_before = service.memory.boxes["green"].clone()
        result = service.teach("green curve block", "It is green and it can be used as a roof.", crops[0])
        assert result.relations == [("has_color", "green"), ("has_affordance", "sheltering")]
        reloaded = ConceptMemory.load(target)
        assert "green_curve_block" in reloaded.records and reloaded.version == 2
        moved = not torch.allclose(reloaded.boxes["green"], green_before)
        assert moved == (model == "hiviscont")
        assert (result.updated_ancestors == ["green", "sheltering"]) == (model == "hiviscont")


@pytest.mark.parametrize("case", ["no_object", "several_objects", "unknown_description", "existing_name",
                                  "wrong_encoding"])
def test_bad_teach_input_is_refused_and_memory_unchanged(tiny_memories, crops, tmp_path, case):
    target = tmp_path / "memory"
    for name in ("memory.json", "model.json", "model.safetensors"):
        (target).mkdir(exist_ok=True)
        (target / name).write_bytes((tiny_memories["hiviscont"] / name).read_bytes())
    for box_file in tiny_memories["hiviscont"].glob("boxes-*.safetensors"):
        (target / box_file.name).write_bytes(box_file.read_bytes())
    service = ConceptService(target)
    before = (target / "memory.json").read_text()
    with pytest.raises(TeachError) as error:
        if case == "no_object":
            select_single_object([])
        elif case == "several_objects":
            select_single_object([crops[0], crops[1]])
        elif case == "unknown_description":
            service.teach("green curve block", "It is very nice.", crops[0])
        elif case == "existing_name":
            service.teach("green", "It is green.", crops[0])
        elif case == "wrong_encoding":
            bgr_float = np.zeros((32, 32, 3), np.float32)
            crops_to_six_channel(bgr_float, bgr_float)
    assert str(error.value)
    assert (target / "memory.json").read_text() == before
    assert "green_curve_block" not in ConceptService(target).memory.records


def _private_copy(source, tmp_path):
    import shutil

    target = tmp_path / "memory"
    shutil.copytree(source, target, ignore=shutil.ignore_patterns(".writer.lock"))
    return target


def _digest(directory):
    import hashlib

    return hashlib.sha256(b"".join(p.name.encode() + p.read_bytes() for p in sorted(directory.rglob("*"))
                                   if p.is_file() and p.name != ".writer.lock")).hexdigest()


def test_update_moves_a_taught_leaf_but_never_changes_type_or_place(tiny_memories, crops, tmp_path):
    """Reproduction: update_existing with the name `green` and "It is blue ..." used to turn the
    colour concept into a leaf under blue, and the reply said "updated" for a new concept."""
    target = _private_copy(tiny_memories["falcon"], tmp_path)
    service = ConceptService(target)
    before = _digest(target)
    with pytest.raises(TeachError, match="colou?r concept learnt from its members"):
        service.teach("green", "It is blue, a kind of flooring.", crops[0], update_existing=True)
    assert _digest(target) == before and service.memory.records["green"].kind == "non_leaf"
    first = service.teach("green curve block", "It is green and it can shelter.", crops[0], update_existing=True)
    assert first.message.startswith("learned 'green_curve_block'")  # new, though the flag was set
    moved = service.teach("green curve block", "It is green and it can shelter.", crops[1], update_existing=True)
    assert moved.message.startswith("updated 'green_curve_block': its box centre moved by")
    assert service.memory.records["green_curve_block"].relations == first.relations
    before = _digest(target)
    with pytest.raises(TeachError, match="keeps its place in the hierarchy"):
        service.teach("green curve block", "It is blue and it can shelter.", crops[1], update_existing=True)
    assert _digest(target) == before


def test_names_descriptions_and_crops_are_checked_before_anything_is_learnt(tiny_memories, crops, tmp_path):
    """Reproductions: a 1 MB name was accepted; grün became gr_n; a noise crop was learnt."""
    target = _private_copy(tiny_memories["falcon"], tmp_path)
    service = ConceptService(target)
    before = _digest(target)
    refusals = [
        ("x" * 1_000_000, "It is green.", crops[0], "at most 64 characters"),
        ("grün block", "It is green.", crops[0], "'ü' is not one"),
        ("名前", "It is green.", crops[0], "is not one"),
        ("3d block", "It is green.", crops[0], "starts with a letter"),
        ("green thing", "It is green. " * 60, crops[0], "at most 500 characters"),
        ("green thing", "It is green.", np.random.default_rng(0).random(crops[0].shape).astype(np.float32),
         "does not show one separated object"),
    ]
    for name, description, crop, words in refusals:
        with pytest.raises(TeachError, match=words):
            service.teach(name, description, crop)
        assert _digest(target) == before


def test_parser_and_query(tiny_memories, crops):
    service = ConceptService(tiny_memories["hiviscont"])
    concepts = service.memory.names()
    assert parse_question("Is there a green sheltering block?", concepts) == exist_program("green", "sheltering")
    assert [s.op for s in parse_question("How many red objects are there?", concepts).steps] == ["scene", "filter", "count"]
    assert parse_question("What colour is the block?", concepts).steps[-1].args == ("color",)
    answer, _, _ = service.query(crops[2:3], "What color is the block?")
    assert answer in {"blue", "green", "orange", "red", "wood", "yellow"}
    count, _, _ = service.query(crops, "How many red things are there?")
    assert 0 <= int(count) <= len(crops)
