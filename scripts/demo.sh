#!/usr/bin/env bash
# The main job: install what is missing, build, then run the ROS demo headless —
#   roslaunch legged_nmpc trot.launch duration:=20
# (MuJoCo sim + MPC + whole-body controller nodes, real-time pacing): ANYmal C stands up, trots
# at 0.5 m/s and, after 20 s of simulated time, the launch ends by itself and prints the metrics
# summary (distance, mean velocity, tracking error, solve-time p50/p99, fell yes/no).
# Extra arguments go to roslaunch, e.g.  scripts/demo.sh vx:=0.8 gait:=pace  or  rviz:=true
# (rviz needs the Debian packages rviz and librviz-dev and a display).
# The same closed loop without ROS, deterministic: scripts/scenario.sh config/scenarios/trot_forward.yaml DIR
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"
ensure_packages "${LEGGED_NMPC_PACKAGES[@]}"
colcon_build
source_install
# roslaunch starts its own master; its URI must resolve even where the hostname does not.
export ROS_HOSTNAME="${ROS_HOSTNAME:-localhost}"
exec roslaunch legged_nmpc trot.launch duration:=20 "$@"
