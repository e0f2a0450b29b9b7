#!/usr/bin/env bash
# Installs (only) the missing Debian packages this project needs. Called by demo.sh and test.sh.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"
ensure_packages "${LEGGED_NMPC_PACKAGES[@]}"
