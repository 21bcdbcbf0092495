#!/usr/bin/env bash
# The whole test suite from a fresh Debian 12 machine: installs what is missing, builds, runs ctest.
set -euo pipefail
source "$(dirname "$0")/common.sh"
tudp_build
root=$(repo_root)
unset DISPLAY  # rendering must never need a display
ctest --test-dir "${BUILD_DIR:-$root/build}" --output-on-failure -j "${JOBS:-$(nproc)}"
