"""`hiviscont train-node-classifier`: generate the synthetic dataset and train the node classifier."""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

from hiviscont.paths import data_dir, sim_assets_dir


def trained_classifier_dir() -> Path:
    """Where `hiviscont train-node-classifier` writes by default."""
    return data_dir() / "node_classifier"


def default_classifier_dir() -> Path:
    """The node classifier to use: one trained here, else the one shipped in sim_assets/models."""
    trained = trained_classifier_dir()
    if (trained / "config.json").exists():
        return trained
    return sim_assets_dir() / "models" / "node_classifier"


def _train(args: argparse.Namespace) -> int:
    import torch

    from hiviscont.language.node_classifier import house_candidates, save, train
    from hiviscont.language.node_dataset import generate
    from hiviscont.language.vocabulary import DomainFacts

    torch.set_num_threads(args.threads)
    facts = DomainFacts.load(args.domain)
    started = time.monotonic()
    source = _source_state()  # the code that generates the data, as it is now
    train_set = generate(facts, args.train, seed=args.seed)
    val_set = generate(facts, args.val, seed=args.seed + 1000)
    model, result = train(train_set, val_set, house_candidates(facts),
                          encoder_path=Path(args.encoder) if args.encoder else None, epochs=args.epochs,
                          batch_size=args.batch_size, lr=args.lr, head_lr=10 * args.lr, trainable_layers=args.trainable_layers,
                          use_layers=args.use_layers, seed=args.seed,
                          max_steps=args.max_steps, init_dir=Path(args.init) if args.init else None)
    model.config.metrics["wall_seconds_with_data"] = time.monotonic() - started
    out = Path(args.out)
    save(model, out)
    _write_manifest(out, args, source, train_set, val_set, model.config.metrics)
    _plot(result.history, out / "training_loss.png")
    print(json.dumps(model.config.metrics, indent=2))
    return 0


def _source_state() -> tuple[str, bool]:
    """(commit, whether the tree differs from it); ("", False) outside a git checkout."""
    from hiviscont.provenance import source_commit

    commit = source_commit()
    if commit == "unknown":
        return "", False
    return commit.removesuffix("-dirty"), commit.endswith("-dirty")


def _write_manifest(out: Path, args: argparse.Namespace, source: tuple[str, bool], train_set, val_set,
                    metrics: dict) -> None:
    """What made the checkpoint: the code's commit when the data was generated, a digest of that
    data, the settings and the validation figures."""
    import hashlib

    from hiviscont.language.node_dataset import to_rows
    from hiviscont.tasks.scene_graph import write_text_atomic

    digest = hashlib.sha256()
    for row in to_rows(train_set) + to_rows(val_set):
        digest.update(json.dumps(row, sort_keys=True).encode())
    settings = {k: v for k, v in vars(args).items() if k != "handler"}
    manifest = {"command": "hiviscont train-node-classifier", "settings": settings, "commit": source[0],
                "source_modified": source[1], "data_sha256": digest.hexdigest(),
                "train_examples": len(train_set), "validation_examples": len(val_set), "metrics": metrics}
    write_text_atomic(out / "manifest.json", json.dumps(manifest, indent=2) + "\n")


def _plot(history: list[dict], path: Path) -> None:
    if not history:
        return
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(5, 3))
    ax.plot([h["step"] for h in history], [h["loss"] for h in history])
    ax.set_xlabel("step")
    ax.set_ylabel("loss")
    ax.set_title("node classifier training")
    fig.tight_layout()
    tmp = path.with_suffix(".tmp.png")
    fig.savefig(tmp)
    plt.close(fig)
    tmp.replace(path)


def register(subparsers) -> None:
    parser = subparsers.add_parser("train-node-classifier", help="train the scene-graph node classifier")
    parser.add_argument("--out", default=str(trained_classifier_dir()), help="checkpoint directory")
    parser.add_argument("--encoder", default="", help="local Hugging Face BERT directory (default: packaged MiniLM)")
    parser.add_argument("--domain", default="house")
    # 28800 distinct examples seen twice beat 7200 seen eight times in the same 1800 steps
    # (validation 98.37% against 97.70%): the errors were generalisation, not fit
    parser.add_argument("--train", type=int, default=28800, help="training examples (nodes)")
    parser.add_argument("--val", type=int, default=3000, help="validation examples (nodes)")
    parser.add_argument("--epochs", type=int, default=2)
    parser.add_argument("--batch-size", type=int, default=32)
    parser.add_argument("--use-layers", type=int, default=3, help="lower encoder layers kept")
    parser.add_argument("--trainable-layers", type=int, default=2, help="top kept layers fine-tuned")
    parser.add_argument("--max-steps", type=int, default=None)
    parser.add_argument("--threads", type=int, default=1, help="torch threads (more than 1 was 5x slower on the shared 2-core machine)")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--init", default="", help="continue training from this checkpoint directory")
    parser.add_argument("--lr", type=float, default=3e-4, help="encoder learning rate (heads: 10x)")
    parser.set_defaults(handler=_train)
