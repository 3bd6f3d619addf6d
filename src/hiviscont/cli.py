"""The `hiviscont` command: datasets, training, evaluation, goals, study and benchmarks.

Each area registers its own subcommands (``register(subparsers)`` in ``hiviscont.<area>.commands``)
so this module stays a thin dispatcher and an area missing its commands does not break the rest.
Benchmarks are ``hiviscont bench <area> --out DIR``; each area implements
``hiviscont.<area>.bench.run(out_dir: Path, quick: bool) -> dict`` and the result is written to
``DIR/<area>.json``.
"""

from __future__ import annotations

import argparse
import importlib
import json
import sys
from pathlib import Path

COMMAND_MODULES = (
    "hiviscont.robot.commands",
    "hiviscont.perception.commands",
    "hiviscont.domains.commands",
    "hiviscont.concepts.commands",
    "hiviscont.language.commands",
    "hiviscont.tasks.commands",
    "hiviscont.study.commands",
    "hiviscont.recording.commands",
)
BENCH_AREAS = ("robot", "perception", "domains", "concepts", "tasks", "reliability")


def write_json_atomic(path: Path, payload: dict) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_suffix(path.suffix + ".tmp")
    tmp.write_text(json.dumps(payload, indent=2, sort_keys=False) + "\n")
    tmp.replace(path)


def _run_bench(args: argparse.Namespace) -> int:
    areas = BENCH_AREAS if args.area == "all" else (args.area,)
    out_dir = Path(args.out)
    status = 0
    for area in areas:
        try:
            module = importlib.import_module(f"hiviscont.{area}.bench")
        except ModuleNotFoundError as error:
            print(f"bench {area}: not available ({error})", file=sys.stderr)
            status = 1
            continue
        result = module.run(out_dir=out_dir, quick=args.quick)
        write_json_atomic(out_dir / f"{area}.json", result)
        print(f"bench {area}: wrote {out_dir / f'{area}.json'}")
    return status


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="hiviscont", description=__doc__.splitlines()[0])
    subparsers = parser.add_subparsers(dest="command", required=True)
    bench = subparsers.add_parser("bench", help="run a benchmark and write DIR/<area>.json")
    bench.add_argument("area", choices=(*BENCH_AREAS, "all"))
    bench.add_argument("--out", default="out/bench", help="output directory")
    bench.add_argument("--quick", action="store_true", help="a smaller configuration, for smoke runs")
    bench.set_defaults(handler=_run_bench)
    for name in COMMAND_MODULES:
        try:
            module = importlib.import_module(name)
        except ModuleNotFoundError as error:
            if error.name != name:  # a real import error inside an existing module
                raise
            continue
        module.register(subparsers)
    return parser


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    return int(args.handler(args) or 0)


if __name__ == "__main__":
    sys.exit(main())
