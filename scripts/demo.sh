#!/usr/bin/env bash
# The main job: install what is missing, build, run the demo.
# Today the demo is the model report of urdf/anymal_c.urdf (mass, CoM, inertia, nominal foot
# positions, joint limits); the closed-loop trot demo replaces it when it lands.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"
ensure_packages "${LEGGED_NMPC_PACKAGES[@]}"
colcon_build
source_install
legged_nmpc_model_report "$@"
