"""`hiviscont vqa`: the paper's VQA evaluation of FALCON and Hi-Viscont."""

from __future__ import annotations

import argparse
from pathlib import Path

from hiviscont.concepts.learners import MODEL_NAMES


def _run_vqa(args: argparse.Namespace) -> int:
    import torch

    from hiviscont.concepts.evaluation import run_vqa
    from hiviscont.concepts.training import load_config

    if args.threads:
        torch.set_num_threads(args.threads)
    models = [m.strip() for m in args.models.split(",") if m.strip()]
    unknown = [m for m in models if m not in MODEL_NAMES]
    if unknown:
        print(f"vqa: unknown model(s) {unknown}; expected {MODEL_NAMES}")
        return 2
    config = load_config(args.config)
    if args.data_source:
        from dataclasses import replace
        config = replace(config, data_source=args.data_source)
    summary = run_vqa(args.domain, models, args.folds, config, Path(args.out), progress=not args.quiet)
    print((Path(args.out) / "vqa_tables.md").read_text())
    print(f"vqa: {args.domain}, {args.folds} fold(s), config {config.name}, data {summary['data_source']}, "
          f"{summary['seconds']:.1f} s; wrote {Path(args.out) / 'vqa.json'}")
    return 0


def register(subparsers: argparse._SubParsersAction) -> None:
    vqa = subparsers.add_parser("vqa", help="VQA evaluation of concept learners (F1 by concept group)")
    vqa.add_argument("--domain", choices=("house", "zoo"), default="house")
    vqa.add_argument("--models", default="hiviscont,falcon", help="comma-separated: hiviscont,falcon")
    vqa.add_argument("--folds", type=int, default=5)
    vqa.add_argument("--config", default="fast", help="paper | fast | tiny | path to a YAML file")
    vqa.add_argument("--data-source", default=None, choices=("auto", "rendered", "synthetic"),
                     help="override the configuration's image source")
    vqa.add_argument("--threads", type=int, default=0, help="torch threads (0: torch default)")
    vqa.add_argument("--out", default="out/vqa")
    vqa.add_argument("--quiet", action="store_true", help="no progress bars")
    vqa.set_defaults(handler=_run_vqa)
