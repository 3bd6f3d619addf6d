#!/usr/bin/env bash
# The main job: set up, train what is missing (fast configuration), start the whole ROS 2 graph
# and replay study session pub-01 on identical input for the deployed model (hull, ours), the
# paper's Hi-Viscont and its baseline FALCON.
#
#   ./scripts/demo.sh [SESSION.yaml] [--config fast|paper] [--out DIR]
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
SESSION="$ROOT/sim_assets/study/pub-01.yaml"
CONFIG=fast
OUT="$ROOT/out/demo"
while [ $# -gt 0 ]; do
  case "$1" in
    --config) CONFIG="$2"; shift 2 ;;
    --out) OUT="$2"; shift 2 ;;
    -h|--help) sed -n '2,6p' "$0"; exit 0 ;;
    *) SESSION="$1"; shift ;;
  esac
done
start=$(date +%s)
phase() { echo; echo "=== [$(( $(date +%s) - start )) s] $* ==="; }

phase "setup"
"$ROOT/scripts/setup.sh"
# shellcheck disable=SC1091
. "$ROOT/scripts/env.sh"
cd "$ROOT"

# setup seeded the cache with the study memories shipped in sim_assets/models (the node classifier is
# read from there too), so this trains only what a changed configuration needs.
phase "train what is still missing (fast configuration; cached after the first run)"
hiviscont train --domain house --split study --models hull,hiviscont,falcon --config "$CONFIG"

phase "replay $(basename "$SESSION") through the graph (sim_robot, perception, concept_server, task_node), three models"
hiviscont study --sessions "$SESSION" --models hull,hiviscont,falcon --out "$OUT"

phase "results"
python - "$OUT" <<'PY'
import json, sys
from pathlib import Path
out = Path(sys.argv[1])
study = json.loads((out / "study.json").read_text())
for name, model in study["models"].items():
    print(f"{name:>10}: success rate {model['success_rate']:.2f}, node accuracy {model['node_accuracy']:.3f}")
    for session in model["sessions"]:
        status = "built correctly" if session.get("success") else "NOT fully correct"
        print(f"{'':>12}{session['id']}: {status}; expected {session.get('expected')}")
        print(f"{'':>12}{'':>{len(session['id'])}}  built    {session.get('built')}")
        if session.get("error"):
            print(f"{'':>12}error: {session['error']}")
print(f"\npictures and tables: {out}")
for path in sorted(out.rglob("*.png"))[:8]:
    print("  ", path)
for path in sorted(out.glob("*.md")):
    print("  ", path)
PY
phase "done"
