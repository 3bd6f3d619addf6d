"""`hiviscont study` (the simulated user study) and `hiviscont train --split study`."""

from __future__ import annotations

import argparse
import importlib
import json
import os
import shutil
import signal
import sys
import time
from pathlib import Path

from hiviscont.paths import sim_assets_dir

# the deployed model against the paper's baseline; `--models hiviscont,falcon,hull` for all three
DEFAULT_MODELS = "hull,falcon"

# Where the trainers of other areas are looked for (first one present wins). The concepts area
# trains a model's study-split memory; the language area trains the scene-graph node classifier.
STUDY_MEMORY_TRAINERS = (("hiviscont.concepts.memories", "train_study_memories"),)
# The language area's own command trains the classifier where the task node loads it from.
NODE_CLASSIFIER_COMMAND = "train-node-classifier"


def _models(text: str) -> list[str]:
    models = [name.strip() for name in text.split(",") if name.strip()]
    from hiviscont.concepts.learners import MODEL_NAMES

    unknown = [name for name in models if name not in MODEL_NAMES]
    if unknown:
        raise argparse.ArgumentTypeError(f"unknown model(s) {', '.join(unknown)} ({', '.join(MODEL_NAMES)})")
    return models


def _memory_overrides(items: list[str]) -> dict[str, Path]:
    overrides = {}
    for item in items or []:
        model, _, path = item.partition("=")
        if not path:
            raise SystemExit(f"--memory expects MODEL=PATH, got {item!r}")
        overrides[model] = Path(path)
    return overrides


def _node_parameters(items: list[str] | None) -> dict[str, dict[str, str]]:
    parameters: dict[str, dict[str, str]] = {}
    for item in items or []:
        executable, _, assignment = item.partition(":")
        name, _, value = assignment.partition("=")
        if not executable or not name or not value:
            raise SystemExit(f"--param expects EXECUTABLE:NAME=VALUE, got {item!r}")
        parameters.setdefault(executable, {})[name] = value
    return parameters


def _with_sensors(parameters: dict[str, dict[str, str]], sensors: str) -> dict[str, dict[str, str]]:
    """The simulated cameras' model for the study (an explicit --param sim_robot:sensors=... wins)."""
    robot = parameters.setdefault("sim_robot", {})
    robot.setdefault("sensors", sensors)
    return parameters


def _run_study(args: argparse.Namespace) -> int:
    from hiviscont.study.runner import (RunnerTimeouts, StudyConfig, check_entries, run_study_live,
                                        study_memory_path)
    from hiviscont.study.session import load_session_entries

    sessions = [Path(p) for p in (args.sessions or [sim_assets_dir() / "study"])]
    entries = load_session_entries(sessions)
    if not entries:
        print(f"study: no sessions found in {', '.join(map(str, sessions))}", file=sys.stderr)
        return 2
    plans, invalid = check_entries(entries, inventory=args.inventory)
    print(f"study: {len(entries)} sessions, {len(plans)} valid, {len(invalid)} invalid; models {', '.join(args.models)}")
    for report in invalid:
        print(f"  invalid {report['id']} ({report['source']}): {'; '.join(report['problems'])}")
    if args.check_only:
        for plan in plans:
            print(f"  {plan.session.id}: {plan.session.node_count} nodes, "
                  f"{len(plan.inventory)} inventory objects, teach {plan.session.teach.object_type}")
        return 0 if not invalid else 1
    out_dir = Path(args.out)
    memories = _memory_overrides(args.memory)
    for model in args.models:
        path = memories.get(model) or study_memory_path(model)
        if not Path(path).exists():
            print(f"study: no trained study memory for {model} at {path}; run "
                  f"`hiviscont train --domain house --split study --models {','.join(args.models)}`",
                  file=sys.stderr)
            return 2
    config = StudyConfig(models=args.models, out_dir=out_dir,
                         timeouts=RunnerTimeouts(build_s=args.timeout, ready_s=args.ready_timeout),
                         real_time_factor=args.real_time_factor, memory_paths=memories,
                         node_parameters=_with_sensors(_node_parameters(args.param), args.sensors),
                         dialogue=args.dialogue == "on",
                         record_dir=Path(args.record) if args.record else None, inventory=args.inventory)
    started = time.monotonic()
    # SIGTERM (kill, a CI timeout) unwinds like Ctrl-C, so the nodes the study started are stopped
    signal.signal(signal.SIGTERM, lambda _signum, _frame: sys.exit(143))
    payload = run_study_live(entries, config)
    print()
    print(payload["table_markdown"])
    for model, result in payload["models"].items():
        for session in result["sessions"]:
            status = "ok " if session["success"] else "FAIL"
            print(f"  {model:9s} {session['id']:8s} {status} node accuracy {session['node_accuracy'] * 100:5.1f}% "
                  f"{session['wall_s']:6.1f} s {session['error']}")
    print(f"study: wrote {out_dir / 'study.json'}, {out_dir / 'study_table.md'} and {out_dir / 'figures'} "
          f"in {time.monotonic() - started:.0f} s")
    if args.record:
        print(f"study: recordings in {args.record}/<model>/<session>.mcap (`hiviscont bag info FILE`)")
    return 0


def _resolve(candidates: tuple[tuple[str, str], ...]):
    for module_name, function in candidates:
        try:
            module = importlib.import_module(module_name)
        except ModuleNotFoundError as error:
            if error.name and module_name.startswith(error.name):
                continue
            raise
        if hasattr(module, function):
            return getattr(module, function)
    return None


def _memory_info(directory: Path) -> dict:
    try:
        return json.loads((directory / "memory.json").read_text()).get("info", {})
    except (OSError, ValueError):
        return {}


def _memory_is_current(directory: Path, config: str) -> bool:
    """True when the memory was trained with `config` as it is now (name and content hash), so an
    edited configuration file retrains instead of serving a memory of the old settings."""
    from hiviscont.concepts.memories import study_config

    info = _memory_info(directory)
    wanted = study_config(config)
    return info.get("config") == wanted.name and info.get("config_hash") == wanted.digest()


def install_memory(trained: Path, target: Path) -> None:
    """Put a trained memory at the study's stable path (weights hard-linked, the rest copied)."""
    from hiviscont.study.runner import fresh_memory_copy

    staging = target.parent / f".{target.name}.staging"
    if staging.exists():
        shutil.rmtree(staging)
    copied = fresh_memory_copy(trained, staging)
    if target.exists():
        shutil.rmtree(target)
    os.replace(copied, target)
    shutil.rmtree(staging, ignore_errors=True)


def _ensure_node_classifier(domain: str, force: bool) -> int | None:
    """Train the node classifier with the language area's command unless it is cached.

    Returns the command's exit code (0 when cached), or None when the command does not exist.
    """
    try:
        from hiviscont.language.commands import default_classifier_dir, trained_classifier_dir
    except ImportError:
        return None
    directory = default_classifier_dir()
    if (directory / "config.json").exists() and (directory / "model.safetensors").exists() and not force:
        print(f"train: node classifier {directory}: cached", flush=True)
        return 0
    directory = trained_classifier_dir()  # never over the shipped one
    from hiviscont.cli import main as cli_main

    print(f"train: node classifier {directory}: training (`hiviscont {NODE_CLASSIFIER_COMMAND}`)", flush=True)
    started = time.monotonic()
    code = cli_main([NODE_CLASSIFIER_COMMAND, "--domain", domain, "--out", str(directory)])
    print(f"train: node classifier done in {time.monotonic() - started:.0f} s", flush=True)
    return code


def _run_train_on_images(args: argparse.Namespace) -> int:
    """`train --images DIR`: memories from captured views (and the renders with --with-renders)."""
    from hiviscont.concepts.captured import CaptureError
    from hiviscont.concepts.memories import study_config, study_novel, train_memory_from_images
    from hiviscont.concepts.names import TeachingRefused

    if not args.out:
        print("train: --images needs --out DIR, the folder the memories go to (one per model)", file=sys.stderr)
        return 2
    import torch

    torch.set_num_threads(max(1, args.threads))
    config = study_config(args.config)
    held_out = study_novel(args.domain) if args.split == "study" else []
    started = time.monotonic()
    try:
        paths = train_memory_from_images(args.domain, tuple(args.models), config, Path(args.out),
                                         [Path(d) for d in args.images], args.with_renders, held_out)
    except (CaptureError, TeachingRefused) as error:
        print(f"train: {error}", file=sys.stderr)
        return 2
    manifest = json.loads((Path(args.out) / "manifest.json").read_text())
    views = manifest["views_per_name"]
    print(f"train: {sum(views.values())} captured views of {len(views)} objects"
          f"{' with the renders' if args.with_renders else ''}, {args.config} configuration, "
          f"{time.monotonic() - started:.0f} s")
    for model, path in paths.items():
        print(f"train: {model} memory {path} (serve it: concept_server -p memory_path:={path} -p model:={model})")
    if manifest["left_out"]:
        print(f"train: not in the memories (no image stands for them): {', '.join(manifest['left_out'])}")
    return 0


def _run_train(args: argparse.Namespace) -> int:
    if args.images:
        return _run_train_on_images(args)
    if args.split != "study":
        print(f"train: only --split study is handled here (got {args.split!r}); the concepts area trains "
              f"the VQA folds (`hiviscont vqa`)", file=sys.stderr)
        return 2
    from hiviscont.study.runner import study_memory_path

    try:
        import torch

        torch.set_num_threads(max(1, args.threads))
    except ImportError:
        pass
    missing = []
    status = 0
    train_memories = _resolve(STUDY_MEMORY_TRAINERS)
    if train_memories is None:
        missing.append("the study-memory trainer (" + " or ".join(f"{m}.{f}" for m, f in STUDY_MEMORY_TRAINERS)
                       + ") from the concepts area")
    else:
        targets = {model: study_memory_path(model, args.domain) for model in args.models}
        todo = [model for model, path in targets.items()
                if args.force or not _memory_is_current(path, args.config)]
        for model in args.models:
            state = "cached" if model not in todo else f"training ({args.config} configuration)"
            print(f"train: {model} study memory {targets[model]}: {state}", flush=True)
        if todo:
            started = time.monotonic()
            trained = train_memories(domain=args.domain, models=tuple(todo), config=args.config, progress=True)
            for model in todo:
                install_memory(Path(trained[model]), targets[model])
            print(f"train: memories for {', '.join(todo)} ready in {time.monotonic() - started:.0f} s")
        for model, path in targets.items():
            source = _memory_info(path).get("data_source")
            if source == "synthetic":
                print(f"train: WARNING {model}'s memory was trained on synthetic stand-in images, not on "
                      f"renders of the simulator's blocks; the study needs rendered data "
                      f"(retrain with --force once hiviscont.domains.dataset provides it)", file=sys.stderr)
    classifier_status = _ensure_node_classifier(args.domain, args.force)
    if classifier_status is None:
        missing.append(f"the node classifier's trainer (`hiviscont {NODE_CLASSIFIER_COMMAND}`, language area)")
    elif classifier_status != 0:
        print(f"train: `hiviscont {NODE_CLASSIFIER_COMMAND}` failed ({classifier_status})", file=sys.stderr)
        status = classifier_status
    if missing:
        print("train: not available yet: " + "; ".join(missing), file=sys.stderr)
        status = 3
    return status


def register(subparsers: argparse._SubParsersAction) -> None:
    study = subparsers.add_parser("study", help="replay the user study in simulation through the ROS 2 graph")
    study.add_argument("--sessions", nargs="+", default=None,
                       help="session files or folders (default: sim_assets/study, the public sessions)")
    study.add_argument("--models", type=_models, default=_models(DEFAULT_MODELS),
                       help="comma-separated: hiviscont,falcon,hull")
    study.add_argument("--out", default="out/study", help="output folder for study.json, the table and figures")
    study.add_argument("--timeout", type=float, default=150.0, help="seconds a build may take (default 150)")
    study.add_argument("--ready-timeout", type=float, default=120.0,
                       help="seconds for the graph to come up per session (default 120)")
    study.add_argument("--real-time-factor", type=float, default=0.0,
                       help="simulator speed: 0 as fast as possible (default), 1 wall clock")
    study.add_argument("--memory", action="append", metavar="MODEL=PATH",
                       help="use this trained memory for a model instead of the study-split default")
    study.add_argument("--param", action="append", metavar="EXECUTABLE:NAME=VALUE",
                       help="an extra ROS parameter for one node, e.g. perception:max_stamp_skew_s=2.0")
    study.add_argument("--check-only", action="store_true", help="validate the sessions and stop")
    study.add_argument("--sensors", choices=("clean", "realistic"), default="realistic",
                       help="the simulated cameras: with the RGB-D sensor model and per-session lighting "
                            "(hiviscont.robot.sensor_model; default) or perfect renders (clean)")
    study.add_argument("--inventory", choices=("spaced", "close"), default="spaced",
                       help="spaced: the inventory on a grid 0.025 m apart (FORMAT.md); close: end to end in rows, "
                            "touching or up to 5 mm apart, the rows 0.025 m apart")
    study.add_argument("--dialogue", choices=("on", "off"), default="off",
                       help="on: the robot asks when unsure and takes corrections, a scripted participant "
                            "answers (sim_assets/study_repairs/FORMAT.md); off (default): the paper's protocol")
    study.add_argument("--record", metavar="DIR", default=None,
                       help="record each session's topics (images at the camera rate) to a ROS 2 bag, "
                            "DIR/<model>/<session>.mcap; see `hiviscont bag info|play`")
    study.set_defaults(handler=_run_study)
    if "train" in subparsers.choices:  # another area owns a `train` command; do not shadow it
        return
    train = subparsers.add_parser("train", help="train the study-split concept memories and the node classifier")
    train.add_argument("--domain", default="house")
    train.add_argument("--split", default="study",
                       help="study (default): leave out the study's novel concepts, which are taught in the "
                            "session; with --images any other value keeps every concept")
    train.add_argument("--models", type=_models, default=_models(DEFAULT_MODELS))
    train.add_argument("--config", default="fast", help="fast (minutes) or paper (the full protocol)")
    train.add_argument("--force", action="store_true", help="retrain even when cached")
    train.add_argument("--threads", type=int, default=2, help="torch CPU threads (default 2)")
    train.add_argument("--images", action="append", metavar="DIR",
                       help="train on views captured with `hiviscont capture` (repeatable) instead of renders; "
                            "needs --out")
    train.add_argument("--with-renders", action="store_true",
                       help="with --images: the renders too, as one source among others")
    train.add_argument("--out", default=None, help="with --images: where the memories go (one folder per model)")
    train.set_defaults(handler=_run_train)
