#!/usr/bin/env bash
# Idempotent setup: venv, pinned requirements, wheel CMake fix, core library, colcon build.
# A second run with nothing changed only checks stamps and finishes in seconds.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"
# One setup at a time per checkout (tests and users may start it concurrently).
exec 9>"$ROOT/.setup.lock"
flock 9
STAMPS="$ROOT/.venv/.hiviscont-stamps"
# One line per step with its time; pip and colcon write to logs here, shown only when they fail.
LOG_DIR="$ROOT/build/setup-logs"
mkdir -p "$LOG_DIR"
now() { date +%s.%N; }
finish_step() {
  [ -n "${CURRENT_STEP:-}" ] || return 0
  echo "[setup] $CURRENT_STEP ($(awk -v a="$STEP_START" -v b="$(now)" 'BEGIN { printf "%.1f", b - a }') s${STEP_NOTE:+, $STEP_NOTE})" >&2
}
step() { finish_step; CURRENT_STEP="$1"; STEP_START="$(now)"; STEP_NOTE=""; }
fail() { echo "[setup] FAILED at step: ${CURRENT_STEP:-start}${1:+: $1}" >&2; exit 1; }
quietly() {  # LOG_NAME COMMAND...: run with its output in $LOG_DIR/LOG_NAME.log, shown if it fails
  local log="$LOG_DIR/$1.log"; shift
  STEP_NOTE=""
  if ! "$@" >"$log" 2>&1; then
    tail -n 40 "$log" >&2
    fail "$(basename "$log" .log) failed (full output: $log)"
  fi
}
trap 'fail "command exited with status $?"' ERR

hash_of() { cat "$@" 2>/dev/null | sha256sum | cut -c1-16; }

step "check system tools"
PYTHON="${HIVISCONT_PYTHON:-}"
if [ -z "$PYTHON" ]; then
  for candidate in python3.11 python3; do
    if command -v "$candidate" >/dev/null 2>&1 && "$candidate" -c 'import sys; sys.exit(sys.version_info[:2] != (3, 11))'; then
      PYTHON="$(command -v "$candidate")"; break
    fi
  done
fi
[ -n "$PYTHON" ] || fail "Python 3.11 not found (the ROS 2 Jazzy wheels are built for CPython 3.11)"
missing=()
for tool in cmake make gcc g++ git; do command -v "$tool" >/dev/null 2>&1 || missing+=("$tool"); done
if [ ${#missing[@]} -gt 0 ]; then
  if [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null 2>&1; then
    step "install system tools with apt-get: ${missing[*]}"
    apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq cmake build-essential git >/dev/null
  else
    fail "missing system tools: ${missing[*]} (install cmake, make, gcc, g++ and git)"
  fi
fi

# MuJoCo renders headless through EGL (Mesa on the CPU); Debian ships it as libegl1 + Mesa.
if ! ldconfig -p 2>/dev/null | grep -q 'libEGL.so.1'; then
  if [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null 2>&1; then
    step "install EGL (Mesa) for headless MuJoCo rendering"
    apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq libegl1 libegl-mesa0 libgl1-mesa-dri >/dev/null
  else
    fail "libEGL.so.1 not found: install libegl1, libegl-mesa0 and libgl1-mesa-dri (headless rendering)"
  fi
fi

step "create .venv"
if [ ! -x .venv/bin/python ]; then
  "$PYTHON" -m venv .venv
  quietly pip-upgrade .venv/bin/python -m pip install --upgrade "pip>=24"
  mkdir -p "$STAMPS"
else
  STEP_NOTE="already done"
fi
mkdir -p "$STAMPS"
VPY="$ROOT/.venv/bin/python"

step "install pinned requirements"
req_hash="$(hash_of requirements.txt requirements.lock)"
if [ "$(cat "$STAMPS/requirements" 2>/dev/null)" != "$req_hash" ]; then
  # torch first, alone: pinned to the CPU build this machine carries on disk, so that no other
  # package's loose torch requirement pulls a multi-GB CUDA build from the index.
  quietly pip-torch "$VPY" -m pip install --disable-pip-version-check torch==2.13.0
  quietly pip-requirements "$VPY" -m pip install --disable-pip-version-check -r requirements.txt -c requirements.lock
  echo "$req_hash" > "$STAMPS/requirements"
else
  STEP_NOTE="already done"
fi

step "fix the ROS wheels' CMake paths"
# The ros-jazzy wheels were built in a manylinux container; their exported CMake targets point
# at that container's Python (/opt/python/cp311-cp311/...), which does not exist here, so CMake's
# generate step fails for any interface package. Point them at this venv's interpreter and numpy.
py_include="$("$VPY" -c 'import sysconfig; print(sysconfig.get_paths()["include"])')"
np_include="$("$VPY" -c 'import numpy; print(numpy.get_include())')"
broken="$(grep -l '/opt/python/cp311-cp311' .venv/share/*/cmake/*.cmake 2>/dev/null || true)"
if [ -n "$broken" ]; then
  # numpy's path first: it is longer and starts with the same prefix as the include path.
  echo "$broken" | xargs sed -i \
    -e "s#/opt/python/cp311-cp311/lib/python3.11/site-packages/numpy/_core/include#${np_include}#g" \
    -e "s#/opt/python/cp311-cp311/include/python3.11#${py_include}#g"
fi
if grep -q '/opt/python/cp311-cp311' .venv/share/*/cmake/*.cmake 2>/dev/null; then
  fail "CMake files still reference /opt/python/cp311-cp311 after the fix"
fi

step "install the core library and the ros2 command shim (editable)"
core_hash="$(hash_of pyproject.toml tools/hiviscont_ros2/pyproject.toml)"
if [ "$(cat "$STAMPS/core" 2>/dev/null)" != "$core_hash" ]; then
  quietly pip-editable "$VPY" -m pip install --disable-pip-version-check --no-deps --no-build-isolation \
    -e . -e tools/hiviscont_ros2
  echo "$core_hash" > "$STAMPS/core"
else
  STEP_NOTE="already done"
fi

step "colcon build"
ROS_PACKAGES=(hiviscont_msgs hiviscont_robot hiviscont_perception hiviscont_concepts hiviscont_tasks)
ws_hash="$( (find "${ROS_PACKAGES[@]}" colcon.meta -type f -not -name '*.pyc' -print0 | sort -z | xargs -0 sha256sum) | sha256sum | cut -c1-16)"
if [ "$(cat "$STAMPS/colcon" 2>/dev/null)" != "$ws_hash" ] || [ ! -f install/local_setup.sh ]; then
  colcon_build() {
    # shellcheck disable=SC1091
    . .venv/bin/activate
    export AMENT_PREFIX_PATH="$VIRTUAL_ENV" CMAKE_PREFIX_PATH="$VIRTUAL_ENV"
    # Explicit base paths: the venv holds a whole ROS prefix that colcon must not crawl.
    colcon --log-base log build --base-paths "${ROS_PACKAGES[@]}" --metas colcon.meta \
      --symlink-install \
      --cmake-args -DPython3_EXECUTABLE="$VPY" -DPYTHON_EXECUTABLE="$VPY" -G "Unix Makefiles"
  }
  quietly colcon-build colcon_build
  echo "$ws_hash" > "$STAMPS/colcon"
else
  STEP_NOTE="already done"
fi

step "seed the cache with the shipped study memories (sim_assets/models)"
# shellcheck disable=SC1091
. scripts/env.sh
# Trained by `hiviscont train` (sim_assets/models/README.md): every command works right after setup,
# and a first demo does not train. A cached memory is never overwritten; `hiviscont train --force` retrains.
mkdir -p "$HIVISCONT_DATA/memories"
seeded=()
for shipped in sim_assets/models/memories/study-house-*; do
  [ -f "$shipped/memory.json" ] || continue
  target="$HIVISCONT_DATA/memories/$(basename "$shipped")"
  if [ ! -f "$target/memory.json" ]; then
    rm -rf "$target" && cp -r "$shipped" "$target" && seeded+=("$(basename "$shipped")")
  fi
done
STEP_NOTE="${seeded[*]:-already there}"

step "check the environment"
python - <<'PY' || fail "import check"
import rclpy, mujoco, mink, torch, transformers, cv2, hiviscont  # noqa: F401
from hiviscont_msgs.srv import TeachConcept  # noqa: F401
PY
STEP_NOTE=""
finish_step
trap - ERR
echo "[setup] ready: source scripts/env.sh" >&2
