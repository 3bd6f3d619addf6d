#!/usr/bin/env bash
# Start the whole Hi-Viscont graph, every node in its own process with `ros2 run`.
# Ctrl-C (or SIGTERM) stops them all.
#
#   ./scripts/run_nodes.sh [--model hull|hiviscont|falcon] [--memory PATH] [--real-time-factor X] [--no-sim]
#
# --memory defaults to the study-split memory that `hiviscont train` writes for the model.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
# shellcheck disable=SC1091
. "$ROOT/scripts/env.sh"

MODEL=hull  # learners.DEPLOYED_MODEL
MEMORY=""
RTF=1.0
WITH_SIM=1
while [ $# -gt 0 ]; do
  case "$1" in
    --model) MODEL="$2"; shift 2 ;;
    --memory) MEMORY="$2"; shift 2 ;;
    --real-time-factor) RTF="$2"; shift 2 ;;
    --no-sim) WITH_SIM=0; shift ;;
    -h|--help) sed -n '2,8p' "$0"; exit 0 ;;
    *) echo "run_nodes.sh: unknown argument $1" >&2; exit 2 ;;
  esac
done
case "$MODEL" in hiviscont|falcon|hull) ;; *) echo "run_nodes.sh: --model must be hiviscont, falcon or hull" >&2; exit 2 ;; esac
if [ -z "$MEMORY" ]; then
  MEMORY="$HIVISCONT_DATA/memories/study-house-$MODEL"
fi

pids=()
start() {
  echo "[run_nodes] ros2 run $*" >&2
  ros2 run "$@" &
  pids+=($!)
}
stop_all() {
  trap - INT TERM EXIT
  echo "[run_nodes] stopping ${#pids[@]} nodes" >&2
  for pid in "${pids[@]}"; do kill -INT "$pid" 2>/dev/null || true; done
  for _ in $(seq 50); do
    alive=0
    for pid in "${pids[@]}"; do kill -0 "$pid" 2>/dev/null && alive=1; done
    [ "$alive" = 0 ] && break
    sleep 0.1
  done
  for pid in "${pids[@]}"; do kill -KILL "$pid" 2>/dev/null || true; done
  wait 2>/dev/null || true
}
trap stop_all INT TERM EXIT

if [ "$WITH_SIM" = 1 ]; then
  start hiviscont_robot sim_robot --ros-args -p real_time_factor:="$RTF"
fi
start hiviscont_perception perception
start hiviscont_concepts concept_server --ros-args -p model:="$MODEL" -p memory_path:="$MEMORY"
start hiviscont_tasks task_node
echo "[run_nodes] graph running (model $MODEL); Ctrl-C to stop" >&2
# Exit (and stop the rest) as soon as any node dies, so failures are not hidden.
wait -n "${pids[@]}" || true
echo "[run_nodes] a node exited; stopping the graph" >&2
