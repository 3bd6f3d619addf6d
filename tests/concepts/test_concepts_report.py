"""`hiviscont report` on small hand-built vqa.json inputs: two reported fold seeds and one
development seed, three models; a t-test and table rows checked against figures worked by hand."""

import json
import math

import numpy as np

from hiviscont.concepts.learners import MODEL_NAMES
from hiviscont.concepts.report import PAPER_F1, load_runs, write_report

MODELS = (list(MODEL_NAMES) + ["third_model"])[:3]
CONCEPT_GROUPS = {"a": ["all", "leaf", "object"], "b": ["all", "leaf", "object"], "red": ["all", "non_leaf", "color"]}
GROUPS = ["all", "leaf", "non_leaf", "color", "object"]
OFFSETS = {"a": 0.0, "b": 4.0, "red": -4.0}
# model -> (base, slope): concept c's F1 in overall fold k is base + slope * k + OFFSETS[c]
LINES = {MODELS[0]: (80.0, 1.0), MODELS[1]: (70.0, 0.0), MODELS[2]: (75.0, 0.5)}


def run_json(fold_seed: int, first_fold: int, folds: int = 3, shift: float = 0.0) -> dict:
    per_concept, tests = [], []
    for k in range(first_fold, first_fold + folds):
        per_concept.append({m: {c: {"f1": base + slope * k + OFFSETS[c] + shift} for c in OFFSETS}
                            for m, (base, slope) in LINES.items()})
        tests.append(["a"] if k % 2 == 0 else ["a", "red"])
    models = {}
    for m in MODELS:
        f1 = {}
        for g in GROUPS:
            values = [float(np.mean([fold[m][c]["f1"] for c in OFFSETS if g in CONCEPT_GROUPS[c]]))
                      for fold in per_concept]
            f1[g] = {"mean": float(np.mean(values)), "std": float(np.std(values)), "folds": values}
        models[m] = {"f1": f1}
    return {"domain": "house", "config": {"name": "tiny", "seed": 0}, "folds": folds, "groups": GROUPS,
            "models": models, "per_concept": per_concept, "test_concepts": tests, "concept_groups": CONCEPT_GROUPS,
            "seconds": 60.0,
            "provenance": {"commit": "abc123", "config_digest": "d1g35t", "fold_seed": fold_seed,
                           "training_seed": 0, "threads": 1, "wall_s": 120.0}}


def test_report_tables_and_t_tests_match_hand_figures(tmp_path):
    results = tmp_path / "results"
    for seed, first, shift in ((0, 0, 0.0), (1, 3, 0.0), (100, 0, -50.0)):
        path = results / "runs" / f"house_tiny_seed{seed}" / "vqa.json"
        path.parent.mkdir(parents=True)
        path.write_text(json.dumps(run_json(seed, first, shift=shift)))
    assert [r.kind for r in load_runs(results)] == ["reported", "reported", "development"]
    out = tmp_path / "out"
    written = write_report(results, out)
    text = written["index"].read_text()
    assert (out / "house_tiny_f1.png").stat().st_size > 1000
    headline, development = text.split("# Development runs")
    a, b = MODELS[0], MODELS[1]

    # all concepts, pooled over the six folds of fold seeds 0 and 1: first model 80 + k, k = 0..5
    assert f"| {a} | 82.50 ± 1.71 |" in headline  # mean 82.5, std sqrt(17.5 / 6) = 1.708
    assert f"| {b} | 70.00 ± 0.00 |" in headline
    # the paper's Table 3 beside ours: colour and object (no affordance column in these inputs)
    hv_colour, hv_object = PAPER_F1["house"]["hiviscont"]["color"], PAPER_F1["house"]["hiviscont"]["object"]
    assert f"| paper Hi-Viscont |  |  |  | {hv_colour[0]:.2f} ± {hv_colour[1]:.2f} | {hv_object[0]:.2f} ± " in headline

    # Table 1, test concepts only. First model: fold k tests "a" (80 + k) and, k odd, "red" (76 + k):
    # per fold 80, 79, 82, 81, 84, 83 -> 81.5 ± sqrt(17.5 / 6); leaf 80..85 -> 82.5 ± 1.71;
    # non-leaf (folds 1, 3, 5) 77, 79, 81 -> 79 ± sqrt(8 / 3) = 1.63
    assert f"| {a} | 81.50 ± 1.71 | 82.50 ± 1.71 | 79.00 ± 1.63 (3 of 6 folds) |" in headline
    assert f"| paper Hi-Viscont | {PAPER_F1['test_concepts']['house']['hiviscont'][0]:.2f} ±" in headline

    # per fold seed: fold seed 1 holds folds 3, 4, 5 -> 84 ± sqrt(2 / 3) = 0.82
    assert f"| 1 | 3 | {a} | 84.00 ± 0.82 |" in headline

    # paired t-test on "all", first minus second model: differences 10 + k.
    # fold seed 0 (k = 0, 1, 2): mean 11, sd 1 -> t = 11 / (1 / sqrt 3) = 19.053;
    # pooled (k = 0..5): mean 12.5, sd sqrt(3.5) -> t = 12.5 / sqrt(3.5 / 6) = 16.366
    t_seed0 = 11 / (1 / math.sqrt(3))
    t_pooled = 12.5 / math.sqrt(3.5 / 6)
    row = next(line for line in headline.splitlines() if line.startswith(f"| all | {a} vs {b} |"))
    cells = [c.strip() for c in row.strip("|").split("|")]
    assert cells[2].startswith(f"+11.00, t = {t_seed0:.3f}, p = ") and cells[2].endswith("(n = 3)")
    assert cells[4].startswith(f"+12.50, t = {t_pooled:.3f}, p = ") and cells[4].endswith("(n = 6)")
    assert f"{a} vs {MODELS[2]}" in headline and f"{b} vs {MODELS[2]}" in headline  # every pair

    # the development run is reported apart, never in the headline
    assert "fold seeds 0, 1 (6 folds)" in headline and "fold seeds 100 (3 folds)" in development
    assert f"| {a} | 31.00 ± 0.82 |" in development  # its first model: 30 + k, k = 0..2
    assert "31.00 ± 0.82" not in headline
    # provenance per run
    runs_table = headline.split("# Reported results")[0]  # every run, development too
    assert runs_table.count("`abc123`") == 3 and "`d1g35t`" in runs_table and "2.0 min" in runs_table
    assert "| `runs/house_tiny_seed100` | house | tiny | 100 | development |" in runs_table
