#!/usr/bin/env bash
# The main job: install what is missing, build, then let ANYmal C trot forward at 0.5 m/s in
# MuJoCo for 12 s (the trot_forward scenario: stand, start trotting, then walk), headless and in
# lockstep, and print what happened (legged_nmpc_run's summary of metrics.json) and where the
# plots are.
#   scripts/demo.sh [OUT_DIR]        (default: build/demo)
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"
ensure_packages "${LEGGED_NMPC_PACKAGES[@]}"
colcon_build
source_install
out="$(realpath -m "${1:-$REPO_ROOT/build/demo}")"
mkdir -p "$out"
status=0
legged_nmpc_run --scenario "$REPO_ROOT/config/scenarios/trot_forward.yaml" --out "$out" || status=$?
if [ "$status" -eq 2 ]; then
  exit 2
fi
if /usr/bin/python3 "$REPO_ROOT/scripts/plot_run.py" "$out" >/dev/null; then
  echo "plots:    $out/summary.png"
fi
echo "log:      $out/log.csv"
echo "metrics:  $out/metrics.json"
exit $status
