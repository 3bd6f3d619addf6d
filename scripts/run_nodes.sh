#!/usr/bin/env bash
# Start the whole Hi-Viscont graph, every node in its own process with `ros2 run`.
# Ctrl-C, SIGINT or SIGTERM (also when backgrounded: ./scripts/run_nodes.sh &) stops every node
# cleanly; a node still running STOP_TIMEOUT_S (10 s) later is killed.
#
#   ./scripts/run_nodes.sh [--model hull|hiviscont|falcon] [--memory PATH] [--real-time-factor X]
#                          [--no-sim] [--nodes sim_robot,perception,concept_server,task_node] [--respawn]
#                          [--record FILE.mcap] [--live-view HOST] [--sensors realistic|clean]
#
# --sensors: the simulated cameras with the RGB-D sensor model and per-scene lighting (realistic,
# the default) or as perfect renders (clean).
# --memory defaults to the study-split memory that `hiviscont train` writes for the model.
# --respawn restarts a node that exits (as launch's respawn does) and reports it on /rosout;
# without it, the graph stops as soon as any node exits, so failures are not hidden.
# --record FILE also runs the recorder (hiviscont_tasks bag_record): every topic to a ROS 2 bag
# (MCAP), finished when the graph stops; `hiviscont bag info FILE`, `hiviscont bag play FILE`.
# --live-view HOST also runs the live view (hiviscont_tasks live_view) for the Foxglove app on
# ws://HOST:8765: 127.0.0.1 for this machine only, 0.0.0.0 for every machine of the network.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
# shellcheck disable=SC1091
. "$ROOT/scripts/env.sh"

MODEL=hull  # learners.DEPLOYED_MODEL
MEMORY=""
RTF=1.0
NODES="sim_robot,perception,concept_server,task_node"
RESPAWN=0
RECORD=""
LIVE_VIEW=""
SENSORS=realistic
STOP_TIMEOUT_S="${STOP_TIMEOUT_S:-10}"
while [ $# -gt 0 ]; do
  case "$1" in
    --model) MODEL="$2"; shift 2 ;;
    --memory) MEMORY="$2"; shift 2 ;;
    --real-time-factor) RTF="$2"; shift 2 ;;
    --no-sim) NODES="${NODES/sim_robot,/}"; shift ;;
    --nodes) NODES="$2"; shift 2 ;;
    --respawn) RESPAWN=1; shift ;;
    --record) RECORD="$2"; shift 2 ;;
    --live-view) LIVE_VIEW="$2"; shift 2 ;;
    --sensors) SENSORS="$2"; shift 2 ;;
    -h|--help) sed -n '2,19p' "$0"; exit 0 ;;
    *) echo "run_nodes.sh: unknown argument $1" >&2; exit 2 ;;
  esac
done
case "$MODEL" in hiviscont|falcon|hull) ;; *) echo "run_nodes.sh: --model must be hiviscont, falcon or hull" >&2; exit 2 ;; esac
case "$SENSORS" in realistic|clean) ;; *) echo "run_nodes.sh: --sensors must be realistic or clean" >&2; exit 2 ;; esac
if [ -z "$MEMORY" ]; then
  MEMORY="$HIVISCONT_DATA/memories/study-house-$MODEL"
fi

RUN_DIR="$(mktemp -d "${TMPDIR:-/tmp}/hiviscont-run.XXXXXX")"
supervisors=()

report() {  # a line on stderr and on /rosout, as logger "run_nodes"
  echo "[run_nodes] $1" >&2
  python - "$1" <<'EOF' >/dev/null 2>&1 || true
import sys, time
import rclpy
rclpy.init()
node = rclpy.create_node("run_nodes")
# /rosout is volatile for most listeners: wait (up to 5 s, discovery is slow under load) for them to match.
deadline = time.monotonic() + 5.0
while node.count_subscribers("/rosout") == 0 and time.monotonic() < deadline:
    time.sleep(0.1)
time.sleep(0.3)
node.get_logger().warning(sys.argv[1])
time.sleep(0.5)
node.destroy_node()
rclpy.shutdown()
EOF
}

supervise() {  # NAME PACKAGE EXECUTABLE [ARGS...]: run the node, restart it with --respawn
  local name="$1"; shift
  local rc
  while :; do
    ros2 run "$@" &
    echo "$!" > "$RUN_DIR/$name.pid"
    rc=0
    wait "$!" || rc=$?
    [ -e "$RUN_DIR/stopping" ] && exit 0
    if [ "$RESPAWN" = 1 ]; then
      report "$name exited with status $rc; restarting it"
      sleep 1
      [ -e "$RUN_DIR/stopping" ] && exit 0
      continue
    fi
    echo "[run_nodes] $name exited with status $rc" >&2
    exit "$rc"
  done
}

start() {  # NAME PACKAGE EXECUTABLE [ARGS...]
  echo "[run_nodes] ros2 run ${*:2}" >&2
  supervise "$@" &
  supervisors+=($!)
}

stop_all() {
  trap - INT TERM EXIT
  touch "$RUN_DIR/stopping"
  local pids=() names=() file pid i
  for file in "$RUN_DIR"/*.pid; do
    [ -e "$file" ] || continue
    pids+=("$(cat "$file")")
    names+=("$(basename "$file" .pid)")
  done
  echo "[run_nodes] stopping ${#pids[@]} nodes" >&2
  # SIGTERM, not SIGINT: a shell's background jobs ignore SIGINT; rclpy shuts down on either.
  for pid in "${pids[@]}"; do kill -TERM "$pid" 2>/dev/null || true; done
  local waited=0 alive
  while [ "$waited" -lt $((STOP_TIMEOUT_S * 10)) ]; do
    alive=0
    for pid in "${pids[@]}"; do kill -0 "$pid" 2>/dev/null && alive=1; done
    [ "$alive" = 0 ] && break
    sleep 0.1
    waited=$((waited + 1))
  done
  for i in "${!pids[@]}"; do
    pid="${pids[$i]}"
    if kill -0 "$pid" 2>/dev/null; then
      echo "[run_nodes] ${names[$i]} (pid $pid) did not stop within ${STOP_TIMEOUT_S} s: its threads' stacks, then killing it" >&2
      pkill -USR1 -P "$pid" 2>/dev/null || true  # hiviscont.process_exit: the node prints its stacks
      sleep 0.5
      pkill -KILL -P "$pid" 2>/dev/null || true  # the node itself, a child of `ros2 run`
      kill -KILL "$pid" 2>/dev/null || true
    fi
  done
  wait 2>/dev/null || true
  rm -rf "$RUN_DIR"
  echo "[run_nodes] stopped after $((waited / 10)).$((waited % 10)) s" >&2
}
trap stop_all INT TERM EXIT

for node in ${NODES//,/ }; do
  case "$node" in
    sim_robot) start sim_robot hiviscont_robot sim_robot --ros-args -p real_time_factor:="$RTF" -p sensors:="$SENSORS" ;;
    perception) start perception hiviscont_perception perception ;;
    concept_server) start concept_server hiviscont_concepts concept_server --ros-args -p model:="$MODEL" \
                      -p memory_path:="$MEMORY" ;;
    task_node) start task_node hiviscont_tasks task_node ;;
    *) echo "run_nodes.sh: unknown node $node (sim_robot, perception, concept_server, task_node)" >&2; exit 2 ;;
  esac
done
if [ -n "$RECORD" ]; then
  mkdir -p "$(dirname "$RECORD")"
  # an existing FILE is kept: the recorder then writes FILE's stem.1.mcap (and so on)
  start recorder hiviscont_tasks bag_record --ros-args -p output:="$(cd "$(dirname "$RECORD")" && pwd)/$(basename "$RECORD")"
fi
[ -n "$LIVE_VIEW" ] && start live_view hiviscont_tasks live_view --ros-args -p host:="$LIVE_VIEW"
[ "$RESPAWN" = 1 ] && respawning=", restarting nodes that exit" || respawning=""
echo "[run_nodes] graph running (model $MODEL$respawning; node pids in $RUN_DIR); Ctrl-C to stop" >&2
# Without --respawn a supervisor exits when its node does: stop the rest.
wait -n "${supervisors[@]}" || true
echo "[run_nodes] a node exited; stopping the graph" >&2
