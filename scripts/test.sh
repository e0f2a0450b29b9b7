#!/usr/bin/env bash
# Runs every test suite: install what is missing, build with colcon, run ctest through colcon,
# print the summary, exit non-zero if anything failed.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"
ensure_packages "${LEGGED_NMPC_PACKAGES[@]}"
colcon_build
cd "$REPO_ROOT"
# rostests start their own master; its URI must resolve even where the hostname does not.
export ROS_HOSTNAME="${ROS_HOSTNAME:-localhost}"
jobs="$(nproc 2>/dev/null || echo 2)"
status=0
colcon test --base-paths "$REPO_ROOT" \
  --event-handlers console_direct+ \
  --return-code-on-test-failure \
  --ctest-args --output-on-failure -j"${jobs}" || status=$?
echo "== summary"
colcon test-result --all --verbose || status=1
exit $status
