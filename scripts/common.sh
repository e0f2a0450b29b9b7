# shellcheck shell=bash
# Shared by scripts/*.sh: install what is missing from Debian's packages, build with colcon.
# Source it; it defines REPO_ROOT, ensure_packages, colcon_build, source_install.

REPO_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
# ROS/catkin tools must run with Debian's python3 (another python3 may come first on PATH and
# lack catkin_pkg; see ENVIRONMENT.md).
export PATH="/usr/bin:/bin:/usr/sbin:/sbin:${PATH}"

# Everything the project needs to build and test, from Debian 12 (bookworm).
# shellcheck disable=SC2034  # used by the scripts that source this file
LEGGED_NMPC_PACKAGES=(
  build-essential cmake git pkg-config
  libeigen3-dev liburdfdom-dev libyaml-cpp-dev libsuitesparse-dev
  libmujoco-dev libqhull-dev
  libgtest-dev libbenchmark-dev
  ros-core-dev catkin librostest-dev python3-rostest ros-message-generation
  libtf2-ros-dev libtf2-eigen-dev ros-robot-state-publisher
  libgeometry-msgs-dev libsensor-msgs-dev libnav-msgs-dev libvisualization-msgs-dev
  libstd-msgs-dev libdiagnostic-msgs-dev
  colcon python3-colcon-ros python3-colcon-cmake python3-colcon-bash
  python3-matplotlib
  xvfb xauth libglfw3-dev libgl1-mesa-dri ffmpeg
)

_as_root() {
  if [ "$(id -u)" -eq 0 ]; then "$@"; else sudo "$@"; fi
}

# ensure_packages PKG...: installs the packages that are not installed yet (apt-get update once,
# and only if something is missing).
ensure_packages() {
  local missing=()
  local p
  for p in "$@"; do
    if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
      missing+=("$p")
    fi
  done
  if [ ${#missing[@]} -eq 0 ]; then
    return 0
  fi
  echo "== installing ${#missing[@]} missing Debian packages: ${missing[*]}"
  if ! command -v apt-get >/dev/null 2>&1; then
    echo "error: apt-get not found; this project targets Debian 12 (bookworm)" >&2
    return 1
  fi
  if [ "$(id -u)" -ne 0 ] && ! command -v sudo >/dev/null 2>&1; then
    echo "error: need root (or sudo) to install: ${missing[*]}" >&2
    return 1
  fi
  _as_root env DEBIAN_FRONTEND=noninteractive apt-get update -qq
  _as_root env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends \
    "${missing[@]}"
}

# colcon_build [extra colcon args...]: builds the package from the repository root into
# build/ install/ log/ (colcon's defaults).
colcon_build() {
  cd "$REPO_ROOT" || return
  local jobs
  jobs="$(nproc 2>/dev/null || echo 2)"
  MAKEFLAGS="-j${jobs}" colcon build \
    --base-paths "$REPO_ROOT" \
    --executor sequential \
    "$@" \
    --cmake-args -DCMAKE_BUILD_TYPE=Release -DPYTHON_EXECUTABLE=/usr/bin/python3
}

# source_install: puts the installed package on PATH / ROS_PACKAGE_PATH.
source_install() {
  set +u
  if [ -f "$REPO_ROOT/install/setup.bash" ]; then
    # shellcheck disable=SC1091
    source "$REPO_ROOT/install/setup.bash"
  else
    # colcon writes setup.bash only with python3-colcon-bash; setup.sh works from bash too.
    # shellcheck disable=SC1091
    . "$REPO_ROOT/install/setup.sh"
  fi
  set -u
}
