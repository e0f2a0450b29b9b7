#!/usr/bin/env bash
# Runs one closed-loop scenario headless: scripts/scenario.sh FILE.yaml DIR
# Builds the package first if legged_nmpc_run is not installed yet or the sources are newer
# (colcon, as scripts/demo.sh does), then writes DIR/metrics.json and DIR/log.csv, prints a
# summary and the path of DIR/summary.png (scripts/plot_run.py). Exit status: 0 no fall, 1 the
# robot fell, 2 bad arguments or configuration.
set -euo pipefail
if [ $# -ne 2 ]; then
  echo "usage: scripts/scenario.sh FILE.yaml DIR" >&2
  exit 2
fi
scenario="$(realpath "$1")"
out="$(realpath -m "$2")"
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"
# colcon installs merged (install/bin) or isolated (install/legged_nmpc/bin); accept either.
binary="$(find "$REPO_ROOT/install" -path '*/bin/legged_nmpc_run' -type f 2>/dev/null | head -n 1 || true)"
if [ -z "$binary" ] || [ -n "$(find "$REPO_ROOT/include" "$REPO_ROOT/src" "$REPO_ROOT/config" \
    "$REPO_ROOT/urdf" -newer "$binary" -print -quit)" ]; then
  ensure_packages "${LEGGED_NMPC_PACKAGES[@]}"
  colcon_build
fi
source_install
status=0
legged_nmpc_run --scenario "$scenario" --out "$out" || status=$?
# The plot of the run (velocity vs command, base height, gait diagram, solve times), also when
# the robot fell (status 1); not when the run never started (status 2).
if [ "$status" -le 1 ]; then
  if python3 "$REPO_ROOT/scripts/plot_run.py" "$out" >/dev/null; then
    echo "  plot: $out/summary.png"
  else
    echo "  (no plot: scripts/plot_run.py failed; it needs Debian's python3-matplotlib)" >&2
  fi
fi
exit "$status"
