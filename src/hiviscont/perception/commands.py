"""`hiviscont train-seams`, `hiviscont train-grouper` and `hiviscont train-footprints`: train the
seam network the segmenter cuts touching objects apart with, the network that joins the pieces of
one object, and the network that places irregular objects' footprints."""

from __future__ import annotations

import argparse
import json
from dataclasses import replace
from pathlib import Path


def _run_training(args: argparse.Namespace, command: str, config_class, train) -> int:
    config = config_class.tiny() if args.tiny else config_class()
    changes = {name: getattr(args, name) for name in ("scenes", "validation_scenes", "steps", "threads", "seed")
               if getattr(args, name) is not None}
    if getattr(args, "workers", None) is not None:
        if args.workers < 1:
            raise SystemExit(f"{command}: --workers must be at least 1")
        changes["workers"] = args.workers
    config = replace(config, **changes)
    if config.scenes < 1 or config.steps < 1 or config.threads < 1:
        raise SystemExit(f"{command}: --scenes, --steps and --threads must be at least 1")
    metrics = train(config, Path(args.out))
    print(json.dumps(metrics, indent=2))
    print(f"{command}: wrote {Path(args.out) / 'model.safetensors'} and config.json")
    return 0


def _train_seams(args: argparse.Namespace) -> int:
    from hiviscont.perception.seam_training import SeamTrainingConfig, train

    return _run_training(args, "train-seams", SeamTrainingConfig, train)


def _train_grouper(args: argparse.Namespace) -> int:
    from hiviscont.perception.piece_grouping_training import GrouperTrainingConfig, train

    return _run_training(args, "train-grouper", GrouperTrainingConfig, train)


def _train_footprints(args: argparse.Namespace) -> int:
    from hiviscont.perception.footprint_training import FootprintTrainingConfig, train

    return _run_training(args, "train-footprints", FootprintTrainingConfig, train)


def _add_training_arguments(parser) -> None:
    parser.add_argument("--out", required=True, help="directory for config.json, model.safetensors, training_loss.png")
    parser.add_argument("--scenes", type=int, help="training scenes (two views each)")
    parser.add_argument("--validation-scenes", dest="validation_scenes", type=int, help="held-out scenes")
    parser.add_argument("--steps", type=int, help="optimiser steps")
    parser.add_argument("--threads", type=int, help="torch threads")
    parser.add_argument("--seed", type=int, help="scene seed (the benchmarks use 2024)")
    parser.add_argument("--tiny", action="store_true", help="a few scenes and steps, for smoke runs")


def register(subparsers) -> None:
    parser = subparsers.add_parser("train-seams", help="train the network that finds where touching objects meet")
    _add_training_arguments(parser)
    parser.set_defaults(handler=_train_seams)
    parser = subparsers.add_parser("train-grouper", help="train the network that joins the pieces of one object")
    _add_training_arguments(parser)
    parser.add_argument("--workers", type=int, help="processes rendering the scenes (1: this one)")
    parser.set_defaults(handler=_train_grouper)
    parser = subparsers.add_parser("train-footprints",
                                   help="train the network that places irregular objects' footprints")
    _add_training_arguments(parser)
    parser.add_argument("--workers", type=int, help="processes rendering the scenes (1: this one)")
    parser.set_defaults(handler=_train_footprints)
