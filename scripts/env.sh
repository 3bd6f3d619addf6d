# Source me: `source scripts/env.sh`. Activates the project's venv and colcon install.
# Works from bash and zsh; safe to source more than once.
_hv_src="${BASH_SOURCE[0]:-${(%):-%x}}"
HIVISCONT_ROOT="$(cd "$(dirname "$_hv_src")/.." && pwd)"
export HIVISCONT_ROOT
unset _hv_src

if [ ! -x "$HIVISCONT_ROOT/.venv/bin/python" ]; then
  echo "hiviscont: no .venv yet; run ./scripts/setup.sh first" >&2
  return 1 2>/dev/null || exit 1
fi

# A real ROS 2 installation (ros2cli present) sourced before us wins: we then only add our
# overlay. Otherwise the wheels in the venv are the ROS prefix and our own `ros2` shim is used.
if [ -n "${ROS_DISTRO:-}" ] && command -v ros2 >/dev/null 2>&1 && [ "${HIVISCONT_ROS2_SHIM:-}" != 1 ]; then
  HIVISCONT_REAL_ROS2=1
else
  HIVISCONT_REAL_ROS2=0
fi
export HIVISCONT_REAL_ROS2

# shellcheck disable=SC1091
. "$HIVISCONT_ROOT/.venv/bin/activate"

# The wheels do not set AMENT_PREFIX_PATH; the ament index lives in the venv prefix.
_hv_prefix_add() {
  case ":${AMENT_PREFIX_PATH:-}:" in
    *":$1:"*) ;;
    *) AMENT_PREFIX_PATH="$1${AMENT_PREFIX_PATH:+:$AMENT_PREFIX_PATH}" ;;
  esac
}
_hv_prefix_add "$VIRTUAL_ENV"
if [ -d "$HIVISCONT_ROOT/install" ]; then
  # colcon's own setup scripts add PYTHONPATH and library paths of the interface package.
  # They reference unset variables, so relax `set -u` of a calling script while they run.
  if [ -f "$HIVISCONT_ROOT/install/local_setup.sh" ]; then
    case $- in *u*) _hv_nounset=1; set +u ;; *) _hv_nounset=0 ;; esac
    COLCON_CURRENT_PREFIX="$HIVISCONT_ROOT/install" . "$HIVISCONT_ROOT/install/local_setup.sh"
    [ "$_hv_nounset" = 1 ] && set -u
    unset _hv_nounset
  fi
fi
export AMENT_PREFIX_PATH
unset -f _hv_prefix_add

if [ "$HIVISCONT_REAL_ROS2" = 0 ]; then
  case ":$PATH:" in
    *":$HIVISCONT_ROOT/scripts/bin:"*) ;;
    *) PATH="$HIVISCONT_ROOT/scripts/bin:$PATH" ;;
  esac
  export PATH
fi

export MUJOCO_GL="${MUJOCO_GL:-egl}"
export PYOPENGL_PLATFORM="${PYOPENGL_PLATFORM:-$MUJOCO_GL}"
export ROS_AUTOMATIC_DISCOVERY_RANGE="${ROS_AUTOMATIC_DISCOVERY_RANGE:-LOCALHOST}"
export RMW_IMPLEMENTATION="${RMW_IMPLEMENTATION:-rmw_fastrtps_cpp}"
# Models are shipped in packages or trained here; never reach for a hub at run time.
export HF_HUB_OFFLINE=1
export TRANSFORMERS_OFFLINE=1
export HIVISCONT_DATA="${HIVISCONT_DATA:-$HIVISCONT_ROOT/.cache/hiviscont}"
# Short discovery lease so a dead node leaves the graph within 1.5 s (scripts/fastdds.xml).
export FASTRTPS_DEFAULT_PROFILES_FILE="${FASTRTPS_DEFAULT_PROFILES_FILE:-$HIVISCONT_ROOT/scripts/fastdds.xml}"
