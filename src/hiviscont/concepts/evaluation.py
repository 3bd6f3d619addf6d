"""VQA evaluation as the paper: every concept (leaf and non-leaf) asked on test images no model saw.

Per fold: one shared stage-1 encoder (paired comparison), a learner per model, a fresh concept table
with training then test concepts inserted, then yes/no questions "is this object a <c>?".

The question set is balanced per concept, as the generated question-answer pairs of the paper (and
FALCON's protocol; domains.questions.evaluation_questions draws the same balance): every test image
of which the concept holds, and as many test images of which it does not (seeded). That is the
headline `models.<name>.{precision,recall,f1}`. The exhaustive variant, every concept asked of every
test image (a leaf is then 1 yes per ~30 no, so precision dominates), is kept beside it under
`exhaustive` with the same layout, so both readings can be compared.

Per-concept precision/recall/F1 are averaged within groups (all, leaf, non_leaf and the domain's
concept types); mean and std over folds; paired t-tests between the models per group over
(fold, concept) pairs and over per-fold group means.

Folds are independent jobs (`fold_job`: loads its data, returns a plain dict): run in-process, in
local worker processes (`workers`) or as Ray tasks (`ray_address`), with identical results for the
same seeds and torch thread count. `fold_seed` chooses the concept partition, config.seed the
training; every vqa.json records its `provenance` (commit, config digest, both seeds, threads, wall
time). Stored runs and the report built from them: docs/results/ (`hiviscont report`).
"""

from __future__ import annotations

import json
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import torch
from scipy import stats

from hiviscont.concepts.box import membership_logits, object_box
from hiviscont.concepts.data import DomainData, fold_seed_kind, load_domain_data
from hiviscont.concepts.training import (EpisodePool, TrainConfig, build_concept_table, embed,
                                         pretrain_encoder, stage_images, train_learner)
from hiviscont.provenance import source_commit

METRICS = ("precision", "recall", "f1")


def concept_scores(predicted: np.ndarray, truth: np.ndarray) -> dict[str, float]:
    tp = float((predicted & truth).sum())
    precision = tp / predicted.sum() if predicted.sum() else (1.0 if not truth.sum() else 0.0)
    recall = tp / truth.sum() if truth.sum() else 1.0
    f1 = 2 * precision * recall / (precision + recall) if precision + recall else 0.0
    return {"precision": 100 * precision, "recall": 100 * recall, "f1": 100 * f1}


def concept_groups(data: DomainData, concept: str) -> list[str]:
    graph = data.graph
    groups = ["all", graph.kind(concept)]
    kind_named = graph.concept_types[concept]
    if kind_named not in groups:
        groups.append(kind_named)
    return groups


@dataclass
class FoldResult:
    per_concept: dict[str, dict[str, dict[str, float]]]  # model -> concept -> metric -> value (balanced)
    seconds: dict[str, float]
    exhaustive: dict[str, dict[str, dict[str, float]]] = field(default_factory=dict)  # every image asked


def balanced_questions(truth: np.ndarray, rng: np.random.Generator) -> list[np.ndarray]:
    """Per concept (column of `truth`, images x concepts): the test images asked about, all the
    positives and as many negatives drawn without replacement (all of them where fewer)."""
    asked = []
    for column in truth.T:
        positives, negatives = np.flatnonzero(column), np.flatnonzero(~column)
        count = min(len(positives), len(negatives))
        picked = rng.choice(negatives, size=count, replace=False) if count else negatives[:0]
        asked.append(np.sort(np.concatenate([positives, picked])) if len(positives) else negatives)
    return asked


@dataclass
class FoldSetup:
    """What a fold's evaluation shares between its models: pools from one stage-1 encoder, the test
    embeddings, and the same questions for every model (a paired comparison)."""
    fold_index: int
    train_pool: EpisodePool    # the rounds' images (stage_images)
    support_pool: EpisodePool  # every training image: the one example of each concept of the table
    test_embeddings: torch.Tensor
    truth: np.ndarray          # test images x data.graph.concepts
    asked: list[np.ndarray]    # per concept, the test images asked about (balanced_questions)


def fold_setup(data: DomainData, fold_index: int, encoder, config: TrainConfig) -> FoldSetup:
    fold = data.folds[fold_index]
    train_embeddings = embed(encoder, data.train.images)
    _, keep = stage_images(data.train.leaves, fold.train_concepts, config)
    truth = np.array(data.graph.label_matrix(data.test.leaves, data.graph.concepts)) > 0.5
    return FoldSetup(fold_index,
                     EpisodePool(train_embeddings[keep], [data.train.leaves[i] for i in keep], data.graph),
                     EpisodePool(train_embeddings, data.train.leaves, data.graph),
                     embed(encoder, data.test.images), truth,
                     balanced_questions(truth, np.random.default_rng([config.seed, fold_index, 29])))


def fold_concept_table(learner, data: DomainData, setup: FoldSetup, config: TrainConfig,
                       test_concepts: list[str] | None = None) -> dict[str, torch.Tensor]:
    """The fold's fresh table from `learner`: its training concepts, then `test_concepts` (default:
    the fold's), each from one example of the support pool (known concepts: the best of
    config.evaluation_support_candidates)."""
    fold = data.folds[setup.fold_index]
    return build_concept_table(learner, setup.support_pool, data.graph, fold.train_concepts,
                               fold.test_concepts if test_concepts is None else test_concepts,
                               config.seed + setup.fold_index, config.rounds.hard_inference,
                               support_candidates=config.evaluation_support_candidates,
                               candidate_rng=np.random.default_rng([config.seed, setup.fold_index, 31]),
                               candidate_score=config.support_score)


def score_learner(learner, data: DomainData, setup: FoldSetup, config: TrainConfig
                  ) -> tuple[dict[str, dict[str, float]], dict[str, dict[str, float]]]:
    """A fresh table (training then test concepts) from `learner`, scored per concept on the
    balanced questions and on every test image: (balanced, exhaustive)."""
    table = fold_concept_table(learner, data, setup, config)
    names = [c for c in data.graph.concepts if c in table]
    with torch.no_grad():
        boxes = torch.stack([table[c] for c in names])
        predicted = (membership_logits(object_box(setup.test_embeddings), boxes) > 0).numpy()
    balanced, exhaustive = {}, {}
    for j, concept in enumerate(names):
        column = data.graph.concepts.index(concept)
        truth = setup.truth[:, column]
        rows = setup.asked[column]
        balanced[concept] = concept_scores(predicted[rows, j], truth[rows])
        exhaustive[concept] = concept_scores(predicted[:, j], truth)
    return balanced, exhaustive


def evaluate_fold(data: DomainData, fold_index: int, models: list[str], config: TrainConfig,
                  progress: bool = True) -> FoldResult:
    fold = data.folds[fold_index]
    started = time.perf_counter()
    encoder, _ = pretrain_encoder(data, fold, config, progress)
    seconds = {"pretrain": time.perf_counter() - started}
    setup = fold_setup(data, fold_index, encoder, config)
    per_concept: dict[str, dict[str, dict[str, float]]] = {}
    exhaustive: dict[str, dict[str, dict[str, float]]] = {}
    for model in models:
        started = time.perf_counter()
        learner, _ = train_learner(model, setup.train_pool, fold, config, progress)
        per_concept[model], exhaustive[model] = score_learner(learner, data, setup, config)
        seconds[model] = time.perf_counter() - started
    return FoldResult(per_concept, seconds, exhaustive)


def load_fold_data(domain: str, config: TrainConfig, fold_seed: int = 0) -> DomainData:
    """The domain's images (config.seed, config.data_source) and the concept folds of `fold_seed`."""
    return load_domain_data(domain, config.encoder.image_size, config.seed, config.data_source,
                            config.images_per_leaf, config.workcell_views, fold_seed=fold_seed,
                            sensor_colour=config.sensor_colour)


def fold_record(result: FoldResult, data: DomainData, fold_index: int) -> dict:
    """A fold's result as a plain dict (what a job returns and vqa.json stores per fold)."""
    return {"fold": fold_index, "per_concept": result.per_concept, "exhaustive": result.exhaustive,
            "seconds": result.seconds, "test_concepts": list(data.folds[fold_index].test_concepts),
            "threads": torch.get_num_threads()}


def fold_job(domain: str, fold_index: int, models: list[str], config: TrainConfig, fold_seed: int = 0,
             threads: int = 0, progress: bool = False) -> dict:
    """One fold as an independent job (a worker process or a Ray task): sets the torch threads (0:
    leave the process's default), loads the data itself (the renders are cached on disk), trains
    and scores every model, and returns fold_record's plain dict."""
    if threads:
        torch.set_num_threads(threads)
    data = load_fold_data(domain, config, fold_seed)
    return fold_record(evaluate_fold(data, fold_index, models, config, progress), data, fold_index)


def _fold_bar(total: int, progress: bool):
    from tqdm import tqdm
    return tqdm(total=total, desc="folds", unit="fold", disable=not progress)


def run_folds(domain: str, models: list[str], folds: int, config: TrainConfig, fold_seed: int = 0,
              data: DomainData | None = None, workers: int = 1, ray_address: str | None = None,
              threads: int = 0, progress: bool = True) -> list[dict]:
    """Folds 0..folds-1 as fold_job results, in fold order. workers = 1 and no ray_address:
    in-process on `data` (today's behaviour); workers > 1: that many local processes ("spawn");
    ray_address: one Ray task per fold on the cluster at that address ("local": a local instance;
    an already initialised Ray is used as it is)."""
    jobs = [(domain, k, list(models), config, fold_seed, threads) for k in range(folds)]
    results: list[dict | None] = [None] * folds
    if ray_address:
        import ray
        started_here = not ray.is_initialized()
        if started_here:
            if ray_address == "local":  # a local instance with `workers` CPUs (default: all)
                ray.init(address="local", num_cpus=workers if workers > 1 else None, include_dashboard=False,
                         log_to_driver=progress)
            else:
                ray.init(address=ray_address, log_to_driver=progress)
        try:
            remote = ray.remote(num_cpus=max(threads, 1))(fold_job)
            pending = {remote.remote(*job): job[1] for job in jobs}
            with _fold_bar(folds, progress) as bar:
                while pending:
                    done, _ = ray.wait(list(pending), num_returns=1)
                    for ref in done:
                        results[pending.pop(ref)] = ray.get(ref)
                        bar.update(1)
        finally:
            if started_here:
                ray.shutdown()
    elif workers > 1:
        import multiprocessing
        from concurrent.futures import ProcessPoolExecutor, as_completed
        with ProcessPoolExecutor(max_workers=min(workers, folds),
                                 mp_context=multiprocessing.get_context("spawn")) as pool:
            futures = {pool.submit(fold_job, *job): job[1] for job in jobs}
            with _fold_bar(folds, progress) as bar:
                for future in as_completed(futures):
                    results[futures[future]] = future.result()
                    bar.update(1)
    else:
        if threads:
            torch.set_num_threads(threads)
        data = data if data is not None else load_fold_data(domain, config, fold_seed)
        with _fold_bar(folds, progress) as bar:
            for k in range(folds):
                results[k] = fold_record(evaluate_fold(data, k, models, config, progress), data, k)
                bar.update(1)
    return results  # type: ignore[return-value]


def summarise(data: DomainData, folds: list[FoldResult], models: list[str]) -> dict:
    """Group means, std and t-tests of the balanced questions, and the same under `exhaustive`."""
    result = summarise_scores(data, [fold.per_concept for fold in folds], models)
    if all(fold.exhaustive for fold in folds):
        result["exhaustive"] = summarise_scores(data, [fold.exhaustive for fold in folds], models)
    return result


def summarise_scores(data: DomainData, folds: list[dict], models: list[str]) -> dict:
    groups = ["all", "leaf", "non_leaf"] + [g for g in data.graph.type_groups() if g not in ("leaf", "non_leaf")]
    result: dict = {"models": {}, "t_tests": {}}
    paired: dict[str, dict[str, list[float]]] = {m: {g: [] for g in groups} for m in models}
    for model in models:
        entry: dict = {m: {} for m in METRICS}
        for group in groups:
            for metric in METRICS:
                per_fold = []
                for fold in folds:
                    values = [v[metric] for c, v in fold[model].items() if group in concept_groups(data, c)]
                    if values:
                        per_fold.append(float(np.mean(values)))
                if per_fold:
                    entry[metric][group] = {"mean": float(np.mean(per_fold)), "std": float(np.std(per_fold)),
                                            "folds": per_fold}
            for fold in folds:
                for c in sorted(fold[model]):
                    if group in concept_groups(data, c):
                        paired[model][group].append(fold[model][c]["f1"])
        result["models"][model] = entry
    if len(models) == 2:
        a, b = models
        for group in groups:
            x, y = np.array(paired[a][group]), np.array(paired[b][group])
            if len(x) >= 2 and np.any(x != y):
                t, p = stats.ttest_rel(x, y)
                result["t_tests"][group] = {"models": [a, b], "t": float(t), "p": float(p), "pairs": int(len(x)),
                                            "mean_difference_f1": float(np.mean(x - y))}
            else:
                result["t_tests"][group] = {"models": [a, b], "t": None, "p": None, "pairs": int(len(x)),
                                            "mean_difference_f1": float(np.mean(x - y)) if len(x) else None}
        # the paper's unit: one F1 per fold and group (needs at least two folds)
        result["t_tests_folds"] = {}
        for group in groups:
            x = result["models"][a]["f1"].get(group, {}).get("folds", [])
            y = result["models"][b]["f1"].get(group, {}).get("folds", [])
            if len(x) >= 2 and len(x) == len(y) and np.any(np.array(x) != np.array(y)):
                t, p = stats.ttest_rel(x, y)
                result["t_tests_folds"][group] = {"models": [a, b], "t": float(t), "p": float(p), "pairs": len(x)}
    result["groups"] = groups
    return result


def markdown_tables(summary: dict, domain: str) -> str:
    groups = summary["groups"]
    lines = [f"## VQA F1 by concept group ({domain}; balanced yes/no questions per concept)", "",
             "| model | " + " | ".join(groups) + " |", "|---|" + "---|" * len(groups)]
    for model, entry in summary["models"].items():
        cells = [f"{entry['f1'][g]['mean']:.2f} ± {entry['f1'][g]['std']:.2f}" if g in entry["f1"] else "-" for g in groups]
        lines.append(f"| {model} | " + " | ".join(cells) + " |")
    lines += ["", "## Precision / recall", "", "| model | " + " | ".join(f"{g}-P | {g}-R" for g in groups) + " |",
              "|---|" + "---|---|" * len(groups)]
    for model, entry in summary["models"].items():
        cells = []
        for g in groups:
            for metric in ("precision", "recall"):
                cells.append(f"{entry[metric][g]['mean']:.2f} ± {entry[metric][g]['std']:.2f}" if g in entry[metric] else "-")
        lines.append(f"| {model} | " + " | ".join(cells) + " |")
    if summary["t_tests"]:
        lines += ["", "## Paired t-tests on F1 (pairs: fold x concept)", "", "| group | mean diff | t | p | pairs |",
                  "|---|---|---|---|---|"]
        for g, test in summary["t_tests"].items():
            t = "-" if test["t"] is None else f"{test['t']:.3f}"
            p = "-" if test["p"] is None else f"{test['p']:.4g}"
            d = "-" if test["mean_difference_f1"] is None else f"{test['mean_difference_f1']:.2f}"
            lines.append(f"| {g} | {d} | {t} | {p} | {test['pairs']} |")
    if summary.get("t_tests_folds"):
        lines += ["", "## Paired t-tests on per-fold group F1 (pairs: folds)", "", "| group | t | p | folds |",
                  "|---|---|---|---|"]
        for g, test in summary["t_tests_folds"].items():
            lines.append(f"| {g} | {test['t']:.3f} | {test['p']:.4g} | {test['pairs']} |")
    return "\n".join(lines) + "\n"


def bar_chart(summary: dict, path: Path, domain: str) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    groups = summary["groups"]
    models = list(summary["models"])
    fig, ax = plt.subplots(figsize=(1.4 * len(groups) + 2, 3.5))
    width = 0.8 / max(len(models), 1)
    for k, model in enumerate(models):
        f1 = summary["models"][model]["f1"]
        means = [f1.get(g, {"mean": 0})["mean"] for g in groups]
        stds = [f1.get(g, {"std": 0})["std"] for g in groups]
        ax.bar(np.arange(len(groups)) + k * width, means, width, yerr=stds, label=model, capsize=3)
    ax.set_xticks(np.arange(len(groups)) + width * (len(models) - 1) / 2)
    ax.set_xticklabels(groups)
    ax.set_ylabel("F1")
    ax.set_ylim(0, 105)
    ax.set_title(f"VQA F1 by concept group: {domain}")
    ax.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def run_vqa(domain: str, models: list[str], folds: int, config: TrainConfig, out_dir: Path,
            progress: bool = True, fold_seed: int = 0, workers: int = 1, ray_address: str | None = None,
            threads: int = 0) -> dict:
    """Folds 0..folds-1 of the partition `fold_seed`, each model trained with config.seed; writes
    out_dir/vqa.json (with `provenance`), vqa_tables.md and vqa_f1.png. workers / ray_address /
    threads: run_folds."""
    started = time.perf_counter()
    commit = source_commit()  # before the run: the code it ran
    data = load_fold_data(domain, config, fold_seed)
    if folds < 1 or folds > len(data.folds):
        raise ValueError(f"folds must be 1..{len(data.folds)}")
    records = run_folds(domain, models, folds, config, fold_seed, data, workers, ray_address, threads, progress)
    results = [FoldResult(r["per_concept"], r["seconds"], r["exhaustive"]) for r in records]
    summary = summarise(data, results, models)
    thread_counts = [r["threads"] for r in records]
    runner = f"ray:{ray_address}" if ray_address else (f"processes:{workers}" if workers > 1 else "in-process")
    summary.update({"domain": domain, "config": config.to_dict(), "data_source": data.source,
                    "folds": folds, "seconds": time.perf_counter() - started,
                    "fold_seconds": [r["seconds"] for r in records],
                    "per_concept": [r["per_concept"] for r in records],
                    "per_concept_exhaustive": [r["exhaustive"] for r in records],
                    "test_concepts": [r["test_concepts"] for r in records],
                    "concept_groups": {c: concept_groups(data, c) for c in data.graph.concepts}})
    summary["provenance"] = {"commit": commit, "config_digest": config.digest(), "fold_seed": fold_seed,
                             "fold_seed_kind": fold_seed_kind(fold_seed), "training_seed": config.seed,
                             "threads": thread_counts[0] if len(set(thread_counts)) == 1 else thread_counts,
                             "runner": runner, "wall_s": time.perf_counter() - started}
    out_dir.mkdir(parents=True, exist_ok=True)
    tmp = out_dir / "vqa.json.tmp"
    tmp.write_text(json.dumps(summary, indent=2) + "\n")
    tmp.replace(out_dir / "vqa.json")
    tables = markdown_tables(summary, domain)
    if "exhaustive" in summary:
        tables += ("\n# Exhaustive variant: every concept asked of every test image\n\n"
                   + markdown_tables(summary["exhaustive"], domain))
    (out_dir / "vqa_tables.md").write_text(tables)
    bar_chart(summary, out_dir / "vqa_f1.png", domain)
    return summary
