#!/usr/bin/env bash
# The whole test suite from a fresh Debian 12 machine: installs what is missing, builds, runs ctest.
set -euo pipefail
source "$(dirname "$0")/common.sh"
# the test build treats every warning as an error (the tree builds without one on Debian 12's GCC)
TUDP_CMAKE_ARGS="${TUDP_CMAKE_ARGS:-} -DTUDP_WERROR=ON" tudp_build
root=$(repo_root)
unset DISPLAY  # rendering must never need a display
ctest --test-dir "${BUILD_DIR:-$root/build}" --output-on-failure -j "${JOBS:-$(nproc)}"
