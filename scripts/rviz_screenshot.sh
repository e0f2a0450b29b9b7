#!/usr/bin/env bash
# Takes a screenshot of rviz while the robot trots in the ROS demo, headless.
#
#   scripts/rviz_screenshot.sh OUT.png [SHOT_SIM_TIME_S]
#
# Assumes (does not install them): the Debian packages `rviz librviz-dev xvfb x11-apps
# imagemagick`, and the package built by scripts/demo.sh or scripts/test.sh (install/ at the
# repository root; LEGGED_NMPC_INSTALL=DIR picks another colcon install space).
# PACING=lockstep (default) or realtime: lockstep makes the simulator wait for the controllers,
# so the shot does not depend on the machine's load (realtime on 2 busy cores can starve the MPC
# and the robot falls); rviz runs on /clock either way, so the picture is the same.
#
# 1. starts Xvfb on a free display (1280x800x24);
# 2. runs `roslaunch legged_nmpc trot.launch rviz:=true duration:=… pacing:=$PACING` on a free
#    ROS master port, so it never collides with another master;
# 3. waits until /clock passes SHOT_SIM_TIME_S (default 7 s: the robot stands 0.5 s, then trots
#    at 0.5 m/s) and gives rviz a second of wall time to draw;
# 4. grabs the screen with xwd and converts it to PNG with ImageMagick (by its Debian name
#    convert-im6.q16: another `convert` may come first on PATH);
# 5. stops every process it started (also on error or Ctrl-C).
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"

if [ $# -lt 1 ] || [ $# -gt 2 ]; then
  echo "usage: $0 OUT.png [SHOT_SIM_TIME_S]" >&2
  exit 2
fi
out="$(realpath -m "$1")"
shot_time="${2:-7}"
pacing="${PACING:-lockstep}"
case "$pacing" in
  realtime | lockstep) ;;
  *) echo "error: PACING is '$pacing', expected realtime or lockstep" >&2; exit 2 ;;
esac
# The launch must outlive the shot: the run_monitor ends it `duration` s of sim time after start.
duration="$(awk -v t="$shot_time" 'BEGIN { print t + 5 }')"

for tool in Xvfb xwd convert-im6.q16 rviz; do
  command -v "$tool" > /dev/null || {
    echo "error: $tool not found; install: apt-get install rviz librviz-dev xvfb x11-apps imagemagick" >&2
    exit 1
  }
done

install_dir="${LEGGED_NMPC_INSTALL:-$REPO_ROOT/install}"
set +u
if [ -f "$install_dir/setup.bash" ]; then
  # shellcheck disable=SC1091
  source "$install_dir/setup.bash"
elif [ -f "$install_dir/setup.sh" ]; then
  # setup.bash exists only with python3-colcon-bash; setup.sh works from bash too.
  # shellcheck disable=SC1091
  . "$install_dir/setup.sh"
else
  echo "error: no colcon install space at $install_dir; run scripts/demo.sh or scripts/test.sh first" >&2
  exit 1
fi
set -u

# A free X display and a free master port (another Xvfb or roscore may be running).
display=77
while [ -e "/tmp/.X${display}-lock" ] || [ -e "/tmp/.X11-unix/X${display}" ]; do
  display=$((display + 1))
done
port=11377
while (exec 3<> "/dev/tcp/127.0.0.1/${port}") 2> /dev/null; do
  port=$((port + 1))
done

work="$(mktemp -d)"
xvfb_pid=""
launch_pid=""
cleanup() {
  # roslaunch stops its nodes (rviz included) on SIGINT; Xvfb last.
  if [ -n "$launch_pid" ] && kill -0 "$launch_pid" 2> /dev/null; then
    kill -INT "$launch_pid" 2> /dev/null || true
    for _ in $(seq 1 30); do
      kill -0 "$launch_pid" 2> /dev/null || break
      sleep 0.5
    done
    kill -KILL "$launch_pid" 2> /dev/null || true
  fi
  if [ -n "$xvfb_pid" ]; then
    kill "$xvfb_pid" 2> /dev/null || true
    wait "$xvfb_pid" 2> /dev/null || true
  fi
  rm -rf "$work"
}
trap cleanup EXIT INT TERM

Xvfb ":${display}" -screen 0 1280x800x24 -nolisten tcp > "$work/xvfb.log" 2>&1 &
xvfb_pid=$!
sleep 1

export DISPLAY=":${display}"
export ROS_MASTER_URI="http://localhost:${port}"
# The hostname may not resolve on CI machines.
export ROS_HOSTNAME=localhost
echo "Xvfb on $DISPLAY, ROS master on port $port, $pacing pacing"
roslaunch -p "$port" legged_nmpc trot.launch rviz:=true duration:="$duration" pacing:="$pacing" \
  > "$work/launch.log" 2>&1 &
launch_pid=$!

# Wait for the sim time (wall timeout: MPC and rviz share 2 cores with the simulator).
sim_time=0
deadline=$((SECONDS + 300))
while :; do
  if ! kill -0 "$launch_pid" 2> /dev/null; then
    echo "error: roslaunch ended before the shot; its log:" >&2
    tail -40 "$work/launch.log" >&2
    exit 1
  fi
  if [ "$SECONDS" -gt "$deadline" ]; then
    echo "error: sim time $sim_time s has not reached $shot_time s after 300 s wall" >&2
    tail -40 "$work/launch.log" >&2
    exit 1
  fi
  sim_time="$(timeout 5 rostopic echo -n 1 /clock 2> /dev/null |
    awk '/secs:/ && !/nsecs/ { s = $2 } /nsecs:/ { n = $2 } END { printf "%.3f", s + n * 1e-9 }')" ||
    sim_time=0
  if awk -v a="${sim_time:-0}" -v b="$shot_time" 'BEGIN { exit !(a >= b) }'; then
    break
  fi
  sleep 0.5
done
sleep 1

mkdir -p "$(dirname "$out")"
xwd -root -silent -display "$DISPLAY" | convert-im6.q16 xwd:- "png:$out"
echo "screenshot at sim time ${sim_time} s: $out"
