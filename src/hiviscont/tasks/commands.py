"""`hiviscont goals`: the language side alone on study sessions, written to DIR/goals.json."""

from __future__ import annotations

import argparse
import json
from pathlib import Path


def _goals(args: argparse.Namespace) -> int:
    import torch

    from hiviscont.language.commands import default_classifier_dir
    from hiviscont.language.node_classifier import NodeClassifier
    from hiviscont.tasks.scene_graph import write_text_atomic
    from hiviscont.tasks.session_goals import evaluate_sessions, load_session_dicts

    torch.set_num_threads(args.threads)
    classifier_dir = Path(args.classifier) if args.classifier else default_classifier_dir()
    if args.lexical:
        from hiviscont.language.lexical_classifier import LexicalNodeClassifier
        from hiviscont.language.vocabulary import DomainFacts

        classifier, classifier_dir = LexicalNodeClassifier(DomainFacts.load("house")), Path("lexical")
    else:
        classifier = None
    try:
        if classifier is not None:
            raise LookupError
        classifier = NodeClassifier.load(classifier_dir, Path(args.encoder) if args.encoder else None,
                                         ground=not args.no_grounding)
        if args.hybrid:
            from hiviscont.language.hybrid_classifier import HybridNodeClassifier
            from hiviscont.language.lexical_classifier import LexicalNodeClassifier
            from hiviscont.language.vocabulary import DomainFacts

            classifier = HybridNodeClassifier(classifier, LexicalNodeClassifier(DomainFacts.load("house")))
    except LookupError:
        pass
    except (FileNotFoundError, ValueError) as error:
        print(f"goals: {error}")
        return 2
    sessions = load_session_dicts([Path(p) for p in args.sessions])
    if not sessions:
        print("goals: no sessions found in " + " ".join(args.sessions))
        return 2
    result = evaluate_sessions(sessions, classifier)
    result["classifier"] = _shown(classifier_dir)
    result["grounding"] = not args.no_grounding
    result["mode"] = "lexical" if args.lexical else "hybrid" if args.hybrid else "learned"
    out = Path(args.out)
    write_text_atomic(out / "goals.json", json.dumps(result, indent=2) + "\n")
    for session in result["sessions"]:
        wrong = [n["index"] for n in session["nodes"] if not n["correct"]]
        print(f"{session['id']}: node accuracy {session['node_accuracy']:.2f}" + (f" (wrong nodes {wrong})" if wrong else ""))
    for kind, accuracy in result["node_accuracy_by_kind"].items():
        print(f"  {kind}: node accuracy {accuracy:.3f}")
    if result["node_accuracy_by_kind"]:
        _plot_by_kind(result, out / "goals_by_kind.png")
    print(f"node_accuracy {result['node_accuracy']:.4f} over {result['node_count']} nodes -> {out / 'goals.json'}")
    return 0


def _shown(path: Path) -> str:
    """A path as the reader's checkout names it (relative to the repository when inside it)."""
    from hiviscont.paths import repo_root

    try:
        return str(Path(path).resolve().relative_to(repo_root()))
    except ValueError:
        return str(path)


def _plot_by_kind(result: dict, path: Path) -> None:
    """Node accuracy per request kind, one bar each."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    kinds = list(result["node_accuracy_by_kind"])
    fig, ax = plt.subplots(figsize=(5, 3))
    ax.bar(range(len(kinds)), [result["node_accuracy_by_kind"][k] for k in kinds], color="#4c72b0")
    ax.set_xticks(range(len(kinds)), [k.replace("_", "\n") for k in kinds], fontsize=8)
    ax.set_ylim(0, 1.05)
    ax.set_ylabel("node accuracy")
    ax.set_title(f"goal graphs by request kind ({result['mode']}, {result['node_count']} nodes)", fontsize=9)
    fig.tight_layout()
    tmp = path.with_suffix(".tmp.png")
    fig.savefig(tmp)
    plt.close(fig)
    tmp.replace(path)


def register(subparsers) -> None:
    parser = subparsers.add_parser("goals", help="goal graphs of study sessions from language alone")
    parser.add_argument("--sessions", nargs="+", required=True, help="session YAML files or directories")
    parser.add_argument("--out", required=True, help="output directory for goals.json")
    parser.add_argument("--classifier", default="", help="node classifier checkpoint directory")
    parser.add_argument("--encoder", default="", help="override the encoder directory of the checkpoint")
    parser.add_argument("--threads", type=int, default=1)
    parser.add_argument("--lexical", action="store_true", help="the rule-based lexical baseline instead of the classifier")
    parser.add_argument("--hybrid", action="store_true", help="lexical rules first, the classifier for the rest")
    parser.add_argument("--no-grounding", action="store_true",
                        help="the classifier's raw output, without checking concepts against the request's words")
    parser.set_defaults(handler=_goals)
