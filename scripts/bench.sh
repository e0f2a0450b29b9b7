#!/usr/bin/env bash
# Builds in Release and runs every benchmark under bench/ (one Google Benchmark binary).
#   scripts/bench.sh [OUT.json] [extra Google Benchmark flags, e.g. --benchmark_filter=Riccati]
# Prints the table and writes Google Benchmark's JSON to OUT.json (default build/bench.json).
# Pin to one core with e.g. `taskset -c 1 scripts/bench.sh` for the single-core numbers.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"
ensure_packages "${LEGGED_NMPC_PACKAGES[@]}"
out="${1:-$REPO_ROOT/build/bench.json}"
shift || true
build_dir="$REPO_ROOT/build/bench-release"
cmake -S "$REPO_ROOT" -B "$build_dir" -DCMAKE_BUILD_TYPE=Release \
  -DLEGGED_NMPC_BUILD_TESTS=OFF -DLEGGED_NMPC_BUILD_BENCHMARKS=ON -DLEGGED_NMPC_WITH_ROS=OFF >/dev/null
cmake --build "$build_dir" --target legged_nmpc_bench -j"$(nproc 2>/dev/null || echo 2)"
mkdir -p "$(dirname "$out")"
"$build_dir/legged_nmpc_bench" --benchmark_out="$out" --benchmark_out_format=json "$@"
echo "== JSON written to $out"
