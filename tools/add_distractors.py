"""Study sessions with distractors: each session of SRC with `count` more inventory objects.

Distractors are drawn (seeded per session) from every leaf of the domain, the study's novel
concepts included (an object the robot has never been taught is a realistic distractor); a draw is
kept only when the session stays valid (`check_session`: the request not made ambiguous by the new
objects, the inventory still fitting the pick area with room for the fingers), else redrawn; a
session whose pick area cannot hold `count` more gets as many as fit. The session id gets `-d`,
its seed `seed_offset` more (another layout as well). `--props N` adds N clutter props of no domain
(hiviscont.domains.props: a can, a ball, an eraser, a marker, a box) as well, never taught to anyone.

    python tools/add_distractors.py sim_assets/study sim_assets/study_distractors --count 3
    python tools/add_distractors.py sim_assets/study sim_assets/study_clutter --count 0 --props 2
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np
import yaml

from hiviscont.domains.props import prop_types
from hiviscont.study.geometry import domain_leaves
from hiviscont.study.session import check_session, parse_session

DRAWS = 200


def with_distractors(entry: dict, count: int, seed_offset: int, props: int = 0) -> dict:
    leaves = domain_leaves(entry["domain"])
    for size in range(count + props, 0, -1):
        rng = np.random.default_rng([int(entry["seed"]), seed_offset, size])
        domain_count = max(0, size - props)
        for _ in range(DRAWS):
            extra = [str(leaf) for leaf in rng.choice(leaves, size=domain_count, replace=False)]
            extra += [str(item) for item in rng.choice(prop_types(), size=size - domain_count, replace=False)]
            candidate = dict(entry, id=f"{entry['id']}-d", seed=int(entry["seed"]) + seed_offset,
                             inventory=list(entry["inventory"]) + extra)
            if check_session(parse_session(candidate)).valid:
                return candidate
    raise ValueError(f"{entry['id']}: no valid distractor in {DRAWS} draws")


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("source", type=Path)
    parser.add_argument("out", type=Path)
    parser.add_argument("--count", type=int, default=3)
    parser.add_argument("--props", type=int, default=0, help="clutter props of no domain to add as well")
    parser.add_argument("--seed-offset", type=int, default=200)
    args = parser.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    for path in sorted(args.source.glob("*.yaml")):
        entry = yaml.safe_load(path.read_text())
        if not isinstance(entry, dict) or "inventory" not in entry:
            continue
        session = with_distractors(entry, args.count, args.seed_offset, args.props)
        (args.out / path.name).write_text(yaml.safe_dump(session, sort_keys=False))
        print(f"{session['id']}: + {', '.join(session['inventory'][len(entry['inventory']):])}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
