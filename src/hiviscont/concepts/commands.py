"""`hiviscont vqa`: the paper's VQA evaluation of the concept learners; `hiviscont report`: the
results report (docs/results/) from stored vqa.json runs; `hiviscont capture`: labelled crops of
the object in view of the running graph (the ROS side is hiviscont_concepts.capture_client)."""

from __future__ import annotations

import argparse
from pathlib import Path

from hiviscont.concepts.learners import MODEL_NAMES


def _run_vqa(args: argparse.Namespace) -> int:
    import torch

    from hiviscont.concepts.data import fold_seed_kind
    from hiviscont.concepts.evaluation import run_vqa
    from hiviscont.concepts.training import load_config

    if args.threads:
        torch.set_num_threads(args.threads)
    models = [m.strip() for m in args.models.split(",") if m.strip()]
    unknown = [m for m in models if m not in MODEL_NAMES]
    if unknown:
        print(f"vqa: unknown model(s) {unknown}; expected {MODEL_NAMES}")
        return 2
    if args.workers < 1:
        print("vqa: --workers must be >= 1")
        return 2
    config = load_config(args.config)
    if args.data_source:
        from dataclasses import replace
        config = replace(config, data_source=args.data_source)
    kind = fold_seed_kind(args.fold_seed)
    print(f"vqa: fold seed {args.fold_seed} ({kind} partition), training seed {config.seed}")
    summary = run_vqa(args.domain, models, args.folds, config, Path(args.out), progress=not args.quiet,
                      fold_seed=args.fold_seed, workers=args.workers, ray_address=args.ray, threads=args.threads)
    print((Path(args.out) / "vqa_tables.md").read_text())
    provenance = summary["provenance"]
    print(f"vqa: {args.domain}, {args.folds} fold(s), config {config.name} (digest {provenance['config_digest']}), "
          f"data {summary['data_source']}, fold seed {args.fold_seed} ({kind}), {provenance['runner']}, "
          f"{summary['seconds']:.1f} s; wrote {Path(args.out) / 'vqa.json'}")
    return 0


def _run_report(args: argparse.Namespace) -> int:
    from hiviscont.concepts.report import write_report

    written = write_report(Path(args.results), Path(args.out))
    print(f"report: {len(written['runs'])} run(s) from {args.results}; wrote {written['index']}")
    return 0


def _run_capture(args: argparse.Namespace) -> int:
    import sys

    try:
        from hiviscont_concepts.capture_client import run_capture
    except ImportError as error:
        print(f"capture: the ROS workspace is not available ({error}); source scripts/env.sh", file=sys.stderr)
        return 3
    return run_capture(args)


def register(subparsers: argparse._SubParsersAction) -> None:
    capture = subparsers.add_parser("capture", help="store labelled crops of the one object in view of the "
                                    "running graph (for `hiviscont train --images`)")
    capture.add_argument("--name", required=True, help="what the object is, e.g. red_short_rectangular_block")
    capture.add_argument("--out", required=True, help="capture folder (views are added to it)")
    capture.add_argument("--count", type=int, default=1, help="views to take of this object (default 1)")
    capture.add_argument("--interval", type=float, default=2.0,
                         help="seconds between views, to turn the object (default 2)")
    capture.add_argument("--camera", default="pick_camera", help="camera to take the views with")
    capture.add_argument("--timeout", type=float, default=30.0,
                         help="seconds to wait for exactly one object in view, per view (default 30)")
    capture.set_defaults(handler=_run_capture)
    vqa = subparsers.add_parser("vqa", help="VQA evaluation of concept learners (F1 by concept group)")
    vqa.add_argument("--domain", choices=("house", "zoo"), default="house")
    vqa.add_argument("--models", default="hiviscont,falcon", help=f"comma-separated, of {','.join(MODEL_NAMES)}")
    vqa.add_argument("--folds", type=int, default=5)
    vqa.add_argument("--fold-seed", type=int, default=0,
                     help="seed of the concept partition (the training seed is the config's): 0-2 reported, "
                          ">= 100 development")
    vqa.add_argument("--config", default="fast", help="paper | fast | tiny | path to a YAML file")
    vqa.add_argument("--data-source", default=None, choices=("auto", "rendered", "synthetic"),
                     help="override the configuration's image source")
    vqa.add_argument("--threads", type=int, default=0,
                     help="torch threads, in every worker too (0: torch default; give it for results identical "
                          "across runners)")
    vqa.add_argument("--workers", type=int, default=1,
                     help="folds in this many local processes (1: in-process); with --ray local, the CPUs of the "
                          "local Ray instance")
    vqa.add_argument("--ray", default=None, metavar="ADDRESS",
                     help="one Ray task per fold on the cluster at ADDRESS (its nodes need this checkout and "
                          "environment); 'local' starts a local instance")
    vqa.add_argument("--out", default="out/vqa")
    vqa.add_argument("--quiet", action="store_true", help="no progress bars")
    vqa.set_defaults(handler=_run_vqa)

    report = subparsers.add_parser("report", help="regenerate docs/results/ from stored vqa.json runs")
    report.add_argument("--results", default="docs/results",
                        help="directory searched (recursively) for vqa.json files")
    report.add_argument("--out", default="docs/results", help="where README.md and the PNGs go")
    report.set_defaults(handler=_run_report)
