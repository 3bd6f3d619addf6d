"""Fold seeds, provenance and the fold runners (in-process, local processes, Ray) on the tiny
configuration with synthetic images: the runners must agree to the digit."""

import json
from dataclasses import replace

import numpy as np
import pytest
import torch

from hiviscont.concepts.data import concept_folds, fold_seed_kind, load_domain_data
from hiviscont.concepts.evaluation import fold_job, run_vqa, source_commit
from hiviscont.concepts.graph import load_graph
from hiviscont.concepts.learners import MODEL_NAMES
from hiviscont.concepts.training import load_config

FOLDS = 2


def tiny():
    return replace(load_config("tiny"), data_source="synthetic")


def test_fold_seed_chooses_the_partition_and_not_the_images():
    config = tiny()
    base = load_domain_data("house", config.encoder.image_size, config.seed, "synthetic")
    same = load_domain_data("house", config.encoder.image_size, config.seed, "synthetic", fold_seed=0)
    other = load_domain_data("house", config.encoder.image_size, config.seed, "synthetic", fold_seed=101)
    # fold seed 0 is today's seed-0 partition
    today = concept_folds(load_graph("house"), 5, 0)
    assert [f.test_concepts for f in base.folds] == [f.test_concepts for f in today]
    assert [f.test_concepts for f in same.folds] == [f.test_concepts for f in today]
    assert [f.test_concepts for f in other.folds] != [f.test_concepts for f in today]
    for split in ("train", "test"):  # the image split does not depend on the fold seed
        assert getattr(base, split).leaves == getattr(other, split).leaves
        assert np.array_equal(getattr(base, split).images, getattr(other, split).images)
    assert [fold_seed_kind(s) for s in (0, 1, 2, 3, 99, 100, 250)] == \
        ["reported"] * 3 + ["other"] * 2 + ["development"] * 2


@pytest.fixture(scope="module")
def in_process(tmp_path_factory):
    torch.set_num_threads(1)
    out = tmp_path_factory.mktemp("in_process")
    summary = run_vqa("house", list(MODEL_NAMES), FOLDS, tiny(), out, progress=False, threads=1)
    return summary, json.loads((out / "vqa.json").read_text())


def f1_by_concept(summary):
    return [{m: {c: v["f1"] for c, v in fold[m].items()} for m in fold} for fold in summary["per_concept"]]


def test_provenance_is_recorded(in_process):
    _, stored = in_process
    provenance = stored["provenance"]
    assert set(provenance) >= {"commit", "config_digest", "fold_seed", "training_seed", "threads", "wall_s"}
    assert provenance["config_digest"] == tiny().digest()
    assert provenance["fold_seed"] == 0 and provenance["training_seed"] == 0
    assert provenance["threads"] == 1 and provenance["wall_s"] > 0
    assert provenance["commit"] == source_commit() and provenance["commit"] != ""
    assert len(stored["test_concepts"]) == FOLDS and stored["concept_groups"]["blue"][0] == "all"


def test_fold_job_is_a_plain_dict_equal_to_the_in_process_fold(in_process):
    summary, _ = in_process
    record = fold_job("house", 1, list(MODEL_NAMES), tiny(), 0, threads=1)
    json.dumps(record)  # plain data
    assert record["fold"] == 1 and record["per_concept"] == summary["per_concept"][1]


def test_two_worker_processes_give_identical_results(in_process, tmp_path):
    summary, _ = in_process
    parallel = run_vqa("house", list(MODEL_NAMES), FOLDS, tiny(), tmp_path, progress=False, workers=2, threads=1)
    assert f1_by_concept(parallel) == f1_by_concept(summary)
    assert parallel["per_concept"] == summary["per_concept"]
    assert parallel["models"] == summary["models"]
    assert parallel["provenance"]["runner"] == "processes:2"


def test_ray_tasks_give_identical_results(in_process, tmp_path):
    ray = pytest.importorskip("ray")
    summary, _ = in_process
    # a new local instance, never one another process on this machine started
    ray.init(address="local", num_cpus=2, include_dashboard=False, log_to_driver=False)
    try:
        remote = run_vqa("house", list(MODEL_NAMES), FOLDS, tiny(), tmp_path, progress=False,
                         ray_address="local", threads=1)
    finally:
        ray.shutdown()
    assert f1_by_concept(remote) == f1_by_concept(summary)
    assert remote["per_concept"] == summary["per_concept"]
    assert remote["provenance"]["runner"] == "ray:local"


def test_vqa_command_names_the_partition_kind(tmp_path, capsys):
    from hiviscont.cli import main

    assert main(["vqa", "--domain", "house", "--models", MODEL_NAMES[0], "--folds", "1", "--config", "tiny",
                 "--data-source", "synthetic", "--threads", "1", "--fold-seed", "101", "--quiet",
                 "--out", str(tmp_path)]) == 0
    printed = capsys.readouterr().out
    assert "fold seed 101 (development partition)" in printed
    stored = json.loads((tmp_path / "vqa.json").read_text())
    assert stored["provenance"]["fold_seed"] == 101 and stored["provenance"]["fold_seed_kind"] == "development"
