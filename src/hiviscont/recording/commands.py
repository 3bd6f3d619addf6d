"""`hiviscont bag info|play|record`: inspect, replay and record runs as ROS 2 bags (MCAP)."""

from __future__ import annotations

import argparse
import importlib
import json
import sys

# The recorder and player are ROS glue, outside the core library.
ROS_MODULE = "hiviscont_tasks.bag"


def _ros_bag():
    try:
        return importlib.import_module(ROS_MODULE)
    except ImportError as error:
        raise SystemExit(f"bag: needs the ROS workspace ({error}); run `source scripts/env.sh` "
                         f"(after ./scripts/setup.sh)") from None


def _info(args: argparse.Namespace) -> int:
    from hiviscont.recording.bag import format_summary, summarise

    summary = summarise(args.file)
    print(json.dumps(summary.as_dict(), indent=2) if args.json else format_summary(summary))
    return 0


def _play(args: argparse.Namespace) -> int:
    return _ros_bag().play(args.file, rate=args.rate, topics=args.topics, delay_s=args.delay)


def _record(args: argparse.Namespace) -> int:
    from pathlib import Path

    if Path(args.file).exists() and not args.overwrite:
        print(f"bag record: {args.file} exists (--overwrite to replace it)", file=sys.stderr)
        return 2
    return _ros_bag().record(args.file, topics=args.topics or (), duration_s=args.duration,
                             include_hidden=args.include_hidden, overwrite=args.overwrite)


def _guarded(handler):
    def run(args: argparse.Namespace) -> int:
        from hiviscont.recording.bag import BagError

        try:
            return handler(args)
        except BagError as error:
            print(f"bag {args.bag_command}: {error}", file=sys.stderr)
            return 2
    return run


def register(subparsers: argparse._SubParsersAction) -> None:
    bag = subparsers.add_parser("bag", help="record, inspect and replay runs as ROS 2 bags (MCAP)")
    verbs = bag.add_subparsers(dest="bag_command", required=True)
    info = verbs.add_parser("info", help="duration, and per topic its type, message count, rate and QoS")
    info.add_argument("file", help="an .mcap file (or a rosbag2 folder holding one)")
    info.add_argument("--json", action="store_true", help="print the summary as JSON")
    info.set_defaults(handler=_guarded(_info))
    play = verbs.add_parser("play", help="republish a bag's messages on the graph at their recorded timing")
    play.add_argument("file")
    play.add_argument("--rate", type=float, default=1.0, help="speed relative to the recording (default 1)")
    play.add_argument("--topics", nargs="+", default=None, help="only these topics (default: all)")
    play.add_argument("--delay", type=float, default=1.0,
                      help="seconds between creating the publishers and the first message, for discovery")
    play.set_defaults(handler=_guarded(_play))
    record = verbs.add_parser("record", help="record the graph's topics until Ctrl-C")
    record.add_argument("file")
    record.add_argument("--topics", nargs="+", default=None, help="only these topics (default: every topic)")
    record.add_argument("--include-hidden", action="store_true", help="also topics with a part starting with _")
    record.add_argument("--duration", type=float, default=None, help="stop after this many seconds")
    record.add_argument("--overwrite", action="store_true", help="replace an existing file")
    record.set_defaults(handler=_guarded(_record))
