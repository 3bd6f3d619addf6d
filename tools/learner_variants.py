"""Learner variants on one stage-1 encoder: what a change of the rounds or the learner does, alone.

A five-fold `hiviscont vqa` repeats stage 1 (the encoder, most of its time) for every run, so a
change to the insertion rounds costs the whole protocol to measure. This tool pre-trains the encoder
of one (configuration, domain, fold) once, caches it (safetensors, under the data cache), and then
evaluates each variant exactly as `hiviscont.concepts.evaluation.evaluate_fold` does: a learner
trained in rounds, a fresh concept table with the training then the test concepts, and the fold's
balanced yes/no questions. The variant without overrides reproduces the vqa run's fold.

    python tools/learner_variants.py CONFIG [--domain house|zoo] [--fold K] \
        [--variant '{"models": ["hiviscont", "falcon"]}'] \
        [--variant '{"rounds": {"ancestor_positives": "taught"}}'] [--out FILE.json]

A variant is JSON: `rounds` and `learner` override fields of the configuration's RoundsConfig and
LearnerConfig (not those that change stage 1, such as rounds.unseen_images: give another CONFIG
for those), `evaluation_support_candidates` and `support_score` replace the configuration's, `models` lists the
learners (default: hiviscont). Prints a line per variant and model
(group F1 with mean precision and recall) and the learned ARGNN margin per relation type.
"""

from __future__ import annotations

import argparse
import json
import time
from dataclasses import replace
from pathlib import Path

import numpy as np
import torch
from safetensors.torch import load_file, save_file

from hiviscont.concepts.data import DomainData, load_domain_data
from hiviscont.concepts.encoder import VisualEncoder
from hiviscont.concepts.evaluation import FoldSetup, concept_groups, fold_setup, score_learner
from hiviscont.concepts.graph import RELATION_TYPES
from hiviscont.concepts.training import TrainConfig, load_config, pretrain_encoder, train_learner
from hiviscont.paths import data_dir

STAGE_ONE_FIELDS = ("unseen_images",)  # rounds fields that change what stage 1 sees


def cached_encoder(config, data, fold_index: int, domain: str, fold_seed: int) -> VisualEncoder:
    name = f"{domain}-{config.name}-{config.digest()}-seed{fold_seed}-fold{fold_index}.safetensors"
    path = data_dir() / "concepts" / "encoders" / name
    encoder = VisualEncoder(config.encoder)
    if path.exists():
        encoder.load_state_dict(load_file(str(path)))
    else:
        started = time.perf_counter()
        encoder, _ = pretrain_encoder(data, data.folds[fold_index], config, progress=True)
        print(f"stage 1: {time.perf_counter() - started:.0f} s", flush=True)
        path.parent.mkdir(parents=True, exist_ok=True)
        tmp = path.with_suffix(".tmp")
        save_file({k: v.contiguous() for k, v in encoder.state_dict().items()}, str(tmp))
        tmp.replace(path)
    return encoder.eval()


def with_variant(config: TrainConfig, variant: dict) -> TrainConfig:
    """`config` with a variant's overrides (see the module doc); stage-1 fields are refused."""
    rounds_overrides = variant.get("rounds", {})
    if set(rounds_overrides) & set(STAGE_ONE_FIELDS):
        raise SystemExit(f"{sorted(set(rounds_overrides) & set(STAGE_ONE_FIELDS))} change stage 1: "
                         "give them in another CONFIG file")
    return replace(config, rounds=replace(config.rounds, **rounds_overrides),
                   learner=replace(config.learner, **variant.get("learner", {})),
                   evaluation_support_candidates=int(variant.get("evaluation_support_candidates",
                                                                 config.evaluation_support_candidates)),
                   support_score=variant.get("support_score", config.support_score))


def add_fold_arguments(parser: argparse.ArgumentParser) -> None:
    """CONFIG, --domain, --fold and --fold-seed: what load_fold reads."""
    parser.add_argument("config", help="paper | fast | tiny | path to a YAML file")
    parser.add_argument("--domain", choices=("house", "zoo"), default="house")
    parser.add_argument("--fold", type=int, default=0)
    parser.add_argument("--fold-seed", type=int, default=100,
                        help="concept partition; variants are chosen on development ones (>= 100)")


def load_fold(args: argparse.Namespace) -> tuple[TrainConfig, DomainData, FoldSetup]:
    """The configuration, the domain's data and the fold's setup on its cached stage-1 encoder (one
    torch thread, as the five-fold runs)."""
    torch.set_num_threads(1)
    config = load_config(args.config)
    if args.fold_seed < 100:
        print(f"warning: fold seed {args.fold_seed} is a reported partition; choose nothing on it", flush=True)
    data = load_domain_data(args.domain, config.encoder.image_size, config.seed, config.data_source,
                            config.images_per_leaf, config.workcell_views, fold_seed=args.fold_seed)
    encoder = cached_encoder(config, data, args.fold, args.domain, args.fold_seed)
    return config, data, fold_setup(data, args.fold, encoder, config)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    add_fold_arguments(parser)
    parser.add_argument("--variant", action="append", default=[], help="JSON overrides (repeatable)")
    parser.add_argument("--out", default="")
    parser.add_argument("--per-concept", action="store_true", help="also print each non-leaf concept's P / R")
    args = parser.parse_args()
    config, data, setup = load_fold(args)
    fold = data.folds[args.fold]
    results = []
    for text in args.variant or ["{}"]:
        variant = json.loads(text)
        variant_config = with_variant(config, variant)
        for model in variant.get("models", ["hiviscont"]):
            started = time.perf_counter()
            learner, _ = train_learner(model, setup.train_pool, fold, variant_config, progress=False)
            per_concept, _ = score_learner(learner, data, setup, variant_config)
            groups: dict[str, list[dict[str, float]]] = {}
            for concept, scores in per_concept.items():
                for group in concept_groups(data, concept):
                    groups.setdefault(group, []).append(scores)
            summary = {group: {metric: float(np.mean([s[metric] for s in scores])) for metric in ("f1", "precision", "recall")}
                       for group, scores in sorted(groups.items())}
            margins = ({r: round(float(m), 4) for r, m in zip(RELATION_TYPES, torch.exp(learner.relation_log_margin.detach()).mean(dim=1))}
                       if model == "hull" else {})
            seconds = time.perf_counter() - started
            results.append({"variant": variant, "model": model, "groups": summary, "argnn_margins": margins,
                            "seconds": seconds, "per_concept": per_concept})
            line = "  ".join(f"{g} {s['f1']:.1f} (P {s['precision']:.0f} / R {s['recall']:.0f})" for g, s in summary.items())
            print(f"{model:9s} {text} [{seconds:.0f} s] {line}" + (f"  margins {margins}" if margins else ""), flush=True)
            if args.per_concept:
                print("    " + "  ".join(f"{c} {s['precision']:.0f}/{s['recall']:.0f}" for c, s in per_concept.items()
                                         if "leaf" not in concept_groups(data, c)), flush=True)
    if args.out:
        Path(args.out).write_text(json.dumps({"config": config.name, "domain": args.domain, "fold": args.fold,
                                              "results": results}, indent=1) + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
