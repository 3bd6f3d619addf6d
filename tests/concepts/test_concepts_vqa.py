"""The VQA evaluation end to end on the tiny configuration (synthetic images): output layout."""

import json
from dataclasses import replace

import numpy as np
import torch

from hiviscont.concepts.evaluation import balanced_questions, run_vqa
from hiviscont.concepts.training import load_config


def test_vqa_writes_groups_t_tests_tables_and_chart(tmp_path):
    torch.set_num_threads(1)
    config = replace(load_config("tiny"), data_source="synthetic")
    summary = run_vqa("house", ["hiviscont", "falcon"], 1, config, tmp_path, progress=False)
    data = json.loads((tmp_path / "vqa.json").read_text())
    for model in ("hiviscont", "falcon"):
        for group in ("all", "leaf", "non_leaf", "object", "color", "affordance"):
            for metric in ("precision", "recall", "f1"):
                for summary_block in (data, data["exhaustive"]):
                    value = summary_block["models"][model][metric][group]
                    assert 0.0 <= value["mean"] <= 100.0 and value["std"] >= 0.0
    assert set(data["t_tests"]) >= {"all", "leaf", "non_leaf"}
    assert data["t_tests"]["all"]["pairs"] == 40  # every house concept is asked about
    assert (tmp_path / "vqa_f1.png").stat().st_size > 1000
    tables = (tmp_path / "vqa_tables.md").read_text()
    assert "| hiviscont |" in tables and "Exhaustive variant" in tables
    assert summary["data_source"] == "synthetic"
    provenance = data["provenance"]
    assert {"commit", "config_digest", "fold_seed", "training_seed", "threads", "wall_s"} <= set(provenance)
    assert provenance["fold_seed"] == 0 and provenance["config_digest"] == config.digest()
    assert provenance["runner"] == "in-process" and provenance["threads"] == 1
    assert data["test_concepts"][0] and set(data["concept_groups"]) == set(data["per_concept"][0]["hiviscont"])


def test_balanced_questions_ask_every_positive_and_as_many_negatives():
    truth = np.zeros((50, 3), bool)
    truth[:5, 0] = True  # a rare concept: 5 yes, 45 no
    truth[:40, 1] = True  # a common one: more yes than no
    asked = balanced_questions(truth, np.random.default_rng(0))
    assert truth[asked[0], 0].sum() == 5 and (~truth[asked[0], 0]).sum() == 5
    assert truth[asked[1], 1].sum() == 40 and (~truth[asked[1], 1]).sum() == 10
    assert len(asked[2]) == 50 and not truth[asked[2], 2].any()  # no positives: every image, all "no"
    assert all(len(set(a.tolist())) == len(a) for a in asked)  # no image asked twice
