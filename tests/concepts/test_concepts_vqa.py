"""The VQA evaluation end to end on the tiny configuration (synthetic images): output layout."""

import json
from dataclasses import replace

import torch

from hiviscont.concepts.evaluation import run_vqa
from hiviscont.concepts.training import load_config


def test_vqa_writes_groups_t_tests_tables_and_chart(tmp_path):
    torch.set_num_threads(1)
    config = replace(load_config("tiny"), data_source="synthetic")
    summary = run_vqa("house", ["hiviscont", "falcon"], 1, config, tmp_path, progress=False)
    data = json.loads((tmp_path / "vqa.json").read_text())
    for model in ("hiviscont", "falcon"):
        for group in ("all", "leaf", "non_leaf", "object", "color", "affordance"):
            for metric in ("precision", "recall", "f1"):
                value = data["models"][model][metric][group]
                assert 0.0 <= value["mean"] <= 100.0 and value["std"] >= 0.0
    assert set(data["t_tests"]) >= {"all", "leaf", "non_leaf"}
    assert data["t_tests"]["all"]["pairs"] == 40  # every house concept is asked about
    assert (tmp_path / "vqa_f1.png").stat().st_size > 1000
    assert "| hiviscont |" in (tmp_path / "vqa_tables.md").read_text()
    assert summary["data_source"] == "synthetic"
